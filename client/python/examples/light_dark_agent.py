#!/usr/bin/python3
"""Plays Light Dark episodes against a pomcpe-server that loaded the
light_dark plugin (--domain_plugins=.../light_dark.so).

The agent keeps its own world: an integer position in [-30, 30] that moves
by -10, -1, +1 or +10 (clamped), and a sensor that reads the position with
Gaussian noise of deviation |position - 10| + 0.0001. It asks the server
for an action, acts, and reports what its sensor read as a list of floats
(the domain's observations are vectors of one value). Stopping at 0 earns
+100, anywhere else -100; each move costs 1.

    /usr/bin/python3 client/python/examples/light_dark_agent.py \\
        --server=127.0.0.1:50051 --episodes=5 --sims=2000
"""

import argparse
import os
import random
import sys

try:
    from pomcpe import PomcpeClient  # installed: cmake --install
except ImportError:
    HERE = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "build", "python"))
    from pomcpe import PomcpeClient  # noqa: E402

MOVES = {"move-10": -10, "move-1": -1, "move+1": 1, "move+10": 10}


def play(client, args, episode):
    rng = random.Random(args.seed * 1000 + episode)
    position = rng.randint(-30, 30)
    session = client.create_session("light_dark", "", seed=args.seed + episode)
    discounted, discount, home = 0.0, 1.0, False
    try:
        for step in range(args.max_steps):
            plan = client.plan(session.session_id, time_budget_ms=args.budget_ms,
                               max_simulations=args.sims)
            action = plan.best_action_name
            if action == "stop":
                home = position == 0
                discounted += discount * (100.0 if home else -100.0)
                break
            position = max(-30, min(30, position + MOVES[action]))
            discounted += discount * -1.0
            discount *= 0.95
            reading = rng.gauss(position, abs(position - 10) + 0.0001)
            client.advance(session.session_id, action, [reading])
    finally:
        client.delete_session(session.session_id)
    return discounted, step + 1, home


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--server", default="127.0.0.1:50051")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--budget_ms", type=int, default=0)
    parser.add_argument("--sims", type=int, default=2000)
    parser.add_argument("--max_steps", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if args.budget_ms <= 0 and args.sims <= 0:
        parser.error("give --budget_ms and/or --sims")

    client = PomcpeClient(args.server)
    described = client.describe_domain("light_dark", "")
    if described.observation_dimensions != 1:
        raise SystemExit("the server's light_dark does not observe one value")
    results = [play(client, args, e) for e in range(args.episodes)]
    for e, (d, steps, home) in enumerate(results):
        print(f"episode {e}: discounted {d:8.3f}  steps {steps:3d}"
              f"  {'stopped at 0' if home else 'not home'}")
    n = len(results)
    print(f"mean discounted {sum(r[0] for r in results) / n:.3f}, "
          f"home in {sum(r[2] for r in results)}/{n}")


if __name__ == "__main__":
    main()
