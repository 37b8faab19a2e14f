#!/usr/bin/python3
"""The Python client against a real pomcpe-server on a free loopback port:
health and reflection answer (reflection lists pomcpe.v1.Planner), errors
arrive as grpc.RpcError with the right code, and examples/agent.py plays
episodes. Bounded: every call has a timeout and the server is stopped."""

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest

BIN, SOURCE = sys.argv[1], sys.argv[2]
sys.argv = sys.argv[:1]
LIGHT_DARK = os.path.join(BIN, "..", "examples", "plugins", "light_dark", "light_dark.so")
sys.path.insert(0, os.path.join(BIN, "..", "python"))  # the package as the build assembles it

import grpc  # noqa: E402
from grpc_health.v1 import health_pb2, health_pb2_grpc  # noqa: E402
from grpc_reflection.v1alpha import reflection_pb2, reflection_pb2_grpc  # noqa: E402
from pomcpe import PomcpeClient  # noqa: E402


class PythonClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = subprocess.Popen([os.path.join(BIN, "pomcpe-server"), "--address=127.0.0.1:0",
                                       "--models_dir=" + os.path.join(SOURCE, "models"),
                                       "--session_store=memory",
                                       "--domain_plugins=" + LIGHT_DARK],
                                      stdout=subprocess.PIPE, text=True)
        line = cls.server.stdout.readline()
        assert line.startswith("listening on "), line
        cls.address = line.split()[-1]
        cls.client = PomcpeClient(cls.address, timeout_s=30)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.terminate()
        assert cls.server.wait(timeout=20) == 0

    def test_health_reports_serving(self):
        health = health_pb2_grpc.HealthStub(self.client.channel)
        reply = health.Check(health_pb2.HealthCheckRequest(), timeout=10)
        self.assertEqual(reply.status, health_pb2.HealthCheckResponse.SERVING)

    def test_reflection_lists_the_planner_service(self):
        reflection = reflection_pb2_grpc.ServerReflectionStub(self.client.channel)
        replies = reflection.ServerReflectionInfo(
            iter([reflection_pb2.ServerReflectionRequest(list_services="")]), timeout=10)
        names = [s.name for r in replies for s in r.list_services_response.service]
        self.assertIn("pomcpe.v1.Planner", names)
        self.assertIn("grpc.health.v1.Health", names)

    def test_errors_carry_codes(self):
        with self.assertRaises(grpc.RpcError) as caught:
            self.client.plan("no-such-session", time_budget_ms=10)
        self.assertEqual(caught.exception.code(), grpc.StatusCode.NOT_FOUND)
        session = self.client.create_session("tiger", seed=3)
        with self.assertRaises(grpc.RpcError) as caught:
            self.client.advance(session.session_id, "dance", "tiger_left")
        self.assertEqual(caught.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("listen, open_left, open_right", caught.exception.details())
        self.client.delete_session(session.session_id)

    def test_pomdp_models_inline_and_by_path(self):
        with open(os.path.join(SOURCE, "models", "tiger.95.pomdp")) as f:
            text = f.read()
        inline = self.client.create_session("pomdp_file", model_text=text, seed=2)
        self.assertEqual(list(inline.domain.state_names), ["tiger-left", "tiger-right"])
        by_path = self.client.create_session("pomdp_file", params="path=tiger.95.pomdp", seed=2)
        self.assertEqual(list(by_path.domain.action_names), ["listen", "open-left", "open-right"])
        planned = [self.client.plan(s.session_id, max_simulations=500).best_action_name
                   for s in (inline, by_path)]
        self.assertEqual(planned[0], planned[1])  # same file, same seed
        with self.assertRaises(grpc.RpcError) as caught:
            self.client.create_session("pomdp_file", params="path=../README.md")
        self.assertEqual(caught.exception.code(), grpc.StatusCode.PERMISSION_DENIED)
        for s in (inline, by_path):
            self.client.delete_session(s.session_id)

    def test_agent_plays_long_hallway_episodes(self):
        out = subprocess.run(
            [sys.executable, os.path.join(SOURCE, "client", "python", "examples", "agent.py"),
             "--server=" + self.address, "--episodes=2", "--sims=3000", "--start=E",
             "--show_tree"],
            capture_output=True, text=True, timeout=120,
            env=dict(os.environ, PYTHONPATH=os.path.join(BIN, "..", "python")))
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertIn("star in 2/2", out.stdout)
        self.assertIn("sessions left: 0", out.stdout)  # the agent cleaned up
        self.assertIn("step 0: root n=3000", out.stdout)  # --show_tree
        self.assertIn("entropy term=", out.stdout)

    def test_light_dark_agent_reports_observations_as_floats(self):
        described = self.client.describe_domain("light_dark", "")
        self.assertEqual(described.observation_dimensions, 1)
        session = self.client.create_session("light_dark", "", seed=3)
        try:
            self.client.plan(session.session_id, max_simulations=500)
            moved = self.client.advance(session.session_id, "move+1", [10.0])
            self.assertEqual(moved.belief.top[0].name, "at 10")
            with self.assertRaises(grpc.RpcError) as refused:
                self.client.advance(session.session_id, "move+1", [1.0, 2.0])
            self.assertEqual(refused.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        finally:
            self.client.delete_session(session.session_id)
        out = subprocess.run(
            [sys.executable,
             os.path.join(SOURCE, "client", "python", "examples", "light_dark_agent.py"),
             "--server=" + self.address, "--episodes=3", "--sims=2000"],
            capture_output=True, text=True, timeout=120,
            env=dict(os.environ, PYTHONPATH=os.path.join(BIN, "..", "python")))
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertIn("home in 3/3", out.stdout)

    def test_get_tree_returns_the_top_of_the_search_tree(self):
        session = self.client.create_session("tiger", seed=6)
        planned = self.client.plan(session.session_id, max_simulations=500)
        tree = self.client.get_tree(session.session_id, max_depth=1)
        self.assertEqual(tree.nodes[0].parent, -1)
        self.assertEqual(tree.nodes[0].visits, 500)
        actions = {n.name: n.visits for n in tree.nodes if n.parent == 0}
        self.assertEqual(actions, {a.name: a.visits for a in planned.actions if a.visits > 0})
        self.client.delete_session(session.session_id)

    def test_a_session_is_only_its_creators(self):
        session = self.client.create_session("tiger", seed=4)
        stranger = PomcpeClient(self.address, timeout_s=30)
        with self.assertRaises(grpc.RpcError) as caught:
            stranger.plan(session.session_id, max_simulations=10)
        self.assertEqual(caught.exception.code(), grpc.StatusCode.UNAUTHENTICATED)
        self.assertEqual(len(stranger.list_sessions()), 0)
        self.assertEqual([s.session_id for s in self.client.list_sessions()], [session.session_id])
        stranger.close()
        self.client.delete_session(session.session_id)

    def test_a_retried_advance_is_answered_not_applied_twice(self):
        session = self.client.create_session("tiger", seed=5)
        sid = session.session_id
        first = self.client.advance(sid, "listen", 0)
        self.assertEqual(first.steps, 1)
        self.client._steps[sid] = 0  # as if the answer had been lost
        again = self.client.advance(sid, "listen", 0)
        self.assertEqual(again.steps, 1)
        self.assertEqual(again.belief, first.belief)
        self.client._steps[sid] = 0
        with self.assertRaises(grpc.RpcError) as caught:
            self.client.advance(sid, "listen", 1)  # step 0 was heard otherwise
        self.assertEqual(caught.exception.code(), grpc.StatusCode.FAILED_PRECONDITION)
        self.client.delete_session(sid)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class RestartTest(unittest.TestCase):
    """A server SIGKILLed and started again on its SQLite file, at the same
    address, while the client calls: the calls are retried and the session
    goes on where it was."""

    def start(self):
        server = subprocess.Popen([os.path.join(BIN, "pomcpe-server"),
                                   "--address=" + self.address, "--state_dir=" + self.state],
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        assert server.stdout.readline().startswith("listening on ")
        return server

    def test_calls_ride_through_a_restart(self):
        self.state = tempfile.mkdtemp()
        self.address = "127.0.0.1:%d" % free_port()
        server = self.start()
        try:
            client = PomcpeClient(self.address, timeout_s=10, retry_for_s=20)
            session = client.create_session("tiger", seed=6)
            sid = session.session_id
            client.advance(sid, "listen", 0)
            before = client.belief(sid, top_k=2)
            server.kill()
            server.wait()
            restarted = []
            threading.Thread(target=lambda: (time.sleep(0.5), restarted.append(self.start()))
                             ).start()
            # The server is down: these are retried until it is back.
            after = client.belief(sid, top_k=2)
            self.assertEqual(after, before)
            self.assertEqual(client.advance(sid, "listen", 1).steps, 2)
            client.close()
            server = restarted[0]
        finally:
            server.kill()
            server.wait()
            shutil.rmtree(self.state, ignore_errors=True)


def redis_cli(port, *args):
    done = subprocess.run(["redis-cli", "-p", str(port), *args], capture_output=True, text=True,
                          timeout=5)
    return done.stdout


def until(condition, seconds=20):
    give_up = time.monotonic() + seconds
    while time.monotonic() < give_up:
        if condition():
            return True
        time.sleep(0.05)
    return False


class SentinelFailoverTest(unittest.TestCase):
    """A server on a Redis primary, two replicas and three sentinels (all on
    loopback, started here): the primary SIGKILLed between two steps, the
    client's default retry carries its calls through the failover and the
    session goes on at its step."""

    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.processes = []

    def tearDown(self):
        for p in reversed(self.processes):
            p.kill()
            p.wait()
            if p.stdout is not None:
                p.stdout.close()
        shutil.rmtree(self.dir, ignore_errors=True)

    def spawn(self, argv, name):
        with open(os.path.join(self.dir, name + ".log"), "w") as log:
            p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, cwd=self.dir)
        self.processes.append(p)
        return p

    def redis(self, name, *extra):
        port = free_port()
        os.mkdir(os.path.join(self.dir, name))
        p = self.spawn(["redis-server", "--port", str(port), "--bind", "127.0.0.1", "--dir",
                        os.path.join(self.dir, name), "--save", "", "--appendonly", "yes",
                        *extra], name)
        self.assertTrue(until(lambda: redis_cli(port, "ping").strip() == "PONG"))
        return p, port

    def test_calls_ride_through_a_failover(self):
        primary, primary_port = self.redis("primary")
        for name in ("replica1", "replica2"):
            self.redis(name, "--replicaof", "127.0.0.1", str(primary_port))
        self.assertTrue(until(lambda: redis_cli(primary_port, "info", "replication")
                              .count("state=online") == 2))
        sentinels = []
        for i in range(3):
            port = free_port()
            config = os.path.join(self.dir, "sentinel%d.conf" % i)
            with open(config, "w") as f:
                f.write("port %d\nbind 127.0.0.1\ndir %s\n"
                        "sentinel monitor pomcpe 127.0.0.1 %d 2\n"
                        "sentinel down-after-milliseconds pomcpe 1000\n"
                        "sentinel failover-timeout pomcpe 5000\n" % (port, self.dir, primary_port))
            self.spawn(["redis-sentinel", config], "sentinel%d" % i)
            sentinels.append(port)
        for port in sentinels:
            self.assertTrue(until(lambda: "num-other-sentinels\n2\n" in
                                  redis_cli(port, "sentinel", "master", "pomcpe")), port)
        url = "redis-sentinel://%s/pomcpe" % ",".join("127.0.0.1:%d" % p for p in sentinels)
        server = subprocess.Popen([os.path.join(BIN, "pomcpe-server"), "--address=127.0.0.1:0",
                                   "--session_store=" + url],
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        self.processes.append(server)
        line = server.stdout.readline()
        self.assertTrue(line.startswith("listening on "), line)
        client = PomcpeClient(line.split()[-1], timeout_s=10)  # the default retry
        try:
            sid = client.create_session("tiger", seed=8).session_id
            client.advance(sid, "listen", 0)
            before = client.belief(sid, top_k=2)
            primary.kill()
            primary.wait()
            killed = time.monotonic()
            # No primary for a few seconds: retried until one is promoted.
            self.assertEqual(client.advance(sid, "listen", 1).steps, 2)
            print("an Advance sent at the primary's kill was applied %.1f s later"
                  % (time.monotonic() - killed), file=sys.stderr)
            self.assertNotEqual(before, client.belief(sid, top_k=2))
            self.assertEqual(client.advance(sid, "listen", 0).steps, 3)
        finally:
            client.close()


if __name__ == "__main__":
    unittest.main()
