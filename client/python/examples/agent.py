#!/usr/bin/python3
"""Plays Long Hallway episodes against a running pomcpe-server.

The agent keeps its own tiny copy of the world (the hallway's rooms and
walls, as domains/long_hallway.h lays them out), asks the server for an action, acts in its world,
and reports the action and the observation it perceived by name. It checks
its observation names against the server's DescribeDomain.

    /usr/bin/python3 client/python/examples/agent.py --server=127.0.0.1:50051 \
        --episodes=5 --k1=1 --k2=1 --budget_ms=100
"""

import argparse
import os
import random
import sys

try:
    from pomcpe import PomcpeClient  # installed: cmake --install
except ImportError:
    # In the source tree: the package as the build assembles it.
    HERE = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "build", "python"))
    from pomcpe import PomcpeClient  # noqa: E402

NORTH, EAST, SOUTH, WEST = range(4)
DX = (0, 1, 0, -1)
DY = (1, 0, -1, 0)


class Hallway:
    """One of the two hallways; `left` says which (the star is west in L)."""

    def __init__(self, k1, k2, left):
        self.left = left
        y_top = k2 + k1 + 2
        self.rooms = {(0, y) for y in range(0, y_top + 1)}
        self.rooms |= {(1, k2 + 1), (2, k2 + 1)}
        self.rooms |= {(-1, y_top), (-2, y_top), (1, y_top), (2, y_top)}
        self.room_f = (2, k2 + 1)
        self.star = (-2, y_top) if left else (2, y_top)
        self.trap = (2, y_top) if left else (-2, y_top)

    def observe(self, pos, heading):
        sides = [("front", heading), ("back", (heading + 2) % 4),
                 ("left", (heading + 3) % 4), ("right", (heading + 1) % 4)]
        walls = [name for name, d in sides
                 if (pos[0] + DX[d], pos[1] + DY[d]) not in self.rooms]
        name = "walls_" + ("_".join(walls) if walls else "none")
        if pos == self.room_f:
            name += "_left_room" if self.left else "_right_room"
        return name

    def step(self, pos, heading, action):
        """Returns (pos, heading, reward, terminal, success)."""
        if action in ("forward", "backward"):
            d = heading if action == "forward" else (heading + 2) % 4
            nxt = (pos[0] + DX[d], pos[1] + DY[d])
            if nxt in self.rooms:
                pos = nxt
        elif action == "turn_left":
            heading = (heading + 3) % 4
        elif action == "turn_right":
            heading = (heading + 1) % 4
        if pos == self.star:
            return pos, heading, 100.0, True, True
        if pos == self.trap:
            return pos, heading, -100.0, True, False
        return pos, heading, -1.0, False, False


def print_tree(tree, step):
    """The root's actions as the search left them: why this action."""
    print(f"step {step}: root n={tree.nodes[0].visits}, H={tree.nodes[0].belief_entropy:.3f}")
    for n in tree.nodes:
        if n.parent == 0:
            print(f"  {n.name:12s} n={n.visits:6d}  Q={n.q:9.3f}  DH={n.dh:.3f}"
                  f"  maxDH={n.max_dh:.3f}  entropy term={n.entropy_term:.3f}")


def play(client, args, episode, names):
    rng = random.Random(args.seed * 1000 + episode)
    world = Hallway(args.k1, args.k2, left=rng.random() < 0.5)
    pos, heading = ((1, args.k2 + 1), WEST) if args.start == "E" else ((0, 0), NORTH)
    params = f"k1={args.k1},k2={args.k2},start={args.start}"
    session = client.create_session("long_hallway", params, algorithm=args.algorithm,
                                    seed=args.seed + episode)
    discounted, cumulative, discount, success = 0.0, 0.0, 1.0, False
    try:
        for step in range(args.max_steps):
            plan = client.plan(session.session_id, time_budget_ms=args.budget_ms,
                               max_simulations=args.sims)
            action = plan.best_action_name
            if args.show_tree:
                print_tree(client.get_tree(session.session_id, max_depth=1), step)
            pos, heading, reward, terminal, success = world.step(pos, heading, action)
            discounted += discount * reward
            cumulative += reward
            discount *= 0.95
            if terminal:
                break
            observation = world.observe(pos, heading)
            if observation not in names:
                raise SystemExit(f"observation {observation} unknown to the server")
            client.advance(session.session_id, action, observation)
    finally:
        client.delete_session(session.session_id)
    return discounted, cumulative, step + 1, success


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--server", default="127.0.0.1:50051")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--k1", type=int, default=1)
    parser.add_argument("--k2", type=int, default=1)
    parser.add_argument("--start", choices=("A", "E"), default="A")
    parser.add_argument("--algorithm", choices=("POMCP", "POMCPE"), default="POMCPE")
    parser.add_argument("--budget_ms", type=int, default=0)
    parser.add_argument("--sims", type=int, default=10000)
    parser.add_argument("--max_steps", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--show_tree", action="store_true",
                        help="print the root's actions (GetTree) before each step")
    args = parser.parse_args()
    if args.budget_ms <= 0 and args.sims <= 0:
        parser.error("give --budget_ms and/or --sims")

    client = PomcpeClient(args.server)
    described = client.describe_domain("long_hallway", f"k1={args.k1},k2={args.k2}")
    names = set(described.observation_names)
    results = [play(client, args, e, names) for e in range(args.episodes)]
    for e, (d, c, steps, star) in enumerate(results):
        print(f"episode {e}: discounted {d:8.3f}  cumulative {c:6.1f}  steps {steps:3d}"
              f"  {'star' if star else 'no star'}")
    n = len(results)
    print(f"mean discounted {sum(r[0] for r in results) / n:.3f}, "
          f"star in {sum(r[3] for r in results)}/{n}")
    # Every session is deleted after its episode; the server lists a client's own.
    print(f"sessions left: {len(client.list_sessions())}")


if __name__ == "__main__":
    main()
