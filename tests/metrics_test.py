#!/usr/bin/python3
"""pomcpe-server's Prometheus metrics against a live server on loopback: the
page at /metrics parses with prometheus_client's own parser, and after a
known set of calls every counter has moved by exactly what was done, the
session store's (SQLite) included.
Bounded: every call has a timeout and the server is stopped."""

import os
import subprocess
import sys
import tempfile
import unittest
import urllib.request

BIN, SOURCE = sys.argv[1], sys.argv[2]
sys.argv = sys.argv[:1]
sys.path.insert(0, os.path.join(BIN, "..", "python"))

import grpc  # noqa: E402
from prometheus_client.parser import text_string_to_metric_families  # noqa: E402
from pomcpe import PomcpeClient  # noqa: E402


def scrape(url):
    """{(sample name, sorted labels): value} and {family name: type}."""
    with urllib.request.urlopen(url, timeout=10) as page:
        text = page.read().decode()
    samples, types = {}, {}
    for family in text_string_to_metric_families(text):
        types[family.name] = family.type
        for s in family.samples:
            samples[(s.name, tuple(sorted(s.labels.items())))] = s.value
    return samples, types


def value(samples, name, **labels):
    return samples.get((name, tuple(sorted(labels.items()))), 0.0)


class MetricsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.server = subprocess.Popen(
            [os.path.join(BIN, "pomcpe-server"), "--address=127.0.0.1:0",
             "--metrics_address=127.0.0.1:0", "--state_dir=" + os.path.join(cls.dir.name, "state")],
            stdout=subprocess.PIPE, text=True, cwd=cls.dir.name)
        listening = cls.server.stdout.readline()
        assert listening.startswith("listening on "), listening
        metrics = cls.server.stdout.readline()
        assert metrics.startswith("metrics on http://127.0.0.1:"), metrics
        cls.url = metrics.split()[-1]
        cls.client = PomcpeClient(listening.split()[-1], timeout_s=30)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.terminate()
        assert cls.server.wait(timeout=20) == 0
        cls.dir.cleanup()

    def test_counters_move_by_exactly_what_was_done(self):
        before, _ = scrape(self.url)
        session = self.client.create_session("tiger", seed=3)
        simulations = 0
        for sims in (100, 250, 400):
            simulations += self.client.plan(session.session_id, max_simulations=sims).simulations
        self.assertEqual(simulations, 750)
        timed = self.client.plan(session.session_id, time_budget_ms=30)
        simulations += timed.simulations
        with self.assertRaises(grpc.RpcError) as caught:
            self.client.plan("no-such-session", max_simulations=10)
        self.assertEqual(caught.exception.code(), grpc.StatusCode.NOT_FOUND)
        after, types = scrape(self.url)

        def moved(name, **labels):
            return value(after, name, **labels) - value(before, name, **labels)

        self.assertEqual(moved("pomcpe_rpcs_total", method="CreateSession", code="OK"), 1)
        self.assertEqual(moved("pomcpe_rpcs_total", method="Plan", code="OK"), 4)
        self.assertEqual(moved("pomcpe_rpcs_total", method="Plan", code="NOT_FOUND"), 1)
        self.assertEqual(moved("pomcpe_rpc_duration_seconds_count", method="Plan"), 5)
        self.assertGreater(moved("pomcpe_rpc_duration_seconds_sum", method="Plan"), 0.03)
        self.assertEqual(moved("pomcpe_simulations_total"), simulations)
        self.assertEqual(moved("pomcpe_plan_overshoot_seconds_count"), 1)  # the timed Plan
        self.assertEqual(moved("pomcpe_search_slot_wait_seconds_count"), 4)
        self.assertEqual(value(after, "pomcpe_sessions"), 1)
        self.assertGreater(value(after, "pomcpe_tree_nodes"), 0)
        self.assertEqual(value(after, "pomcpe_models"), 1)
        self.assertGreater(value(after, "process_resident_memory_bytes"), 1e6)
        self.assertGreater(value(after, "process_cpu_seconds_total"), 0)
        self.assertEqual(moved("pomcpe_store_operations_total", operation="insert", code="OK"), 1)
        self.assertEqual(moved("pomcpe_store_operation_duration_seconds_count", operation="insert"), 1)
        self.assertEqual(types["pomcpe_rpcs"], "counter")
        self.assertEqual(types["pomcpe_rpc_duration_seconds"], "histogram")
        self.assertEqual(types["pomcpe_sessions"], "gauge")

        self.client.delete_session(session.session_id)
        gone, _ = scrape(self.url)
        self.assertEqual(value(gone, "pomcpe_sessions"), 0)
        self.assertEqual(value(gone, "pomcpe_tree_nodes"), 0)
        self.assertEqual(value(gone, "pomcpe_models"), 0)
        self.assertEqual(value(gone, "pomcpe_store_operations_total", operation="delete", code="OK")
                         - value(after, "pomcpe_store_operations_total", operation="delete",
                                 code="OK"), 1)


    def test_the_dashboard_asks_only_for_metrics_the_server_has(self):
        import json
        import re
        with open(os.path.join(SOURCE, "docker", "grafana", "pomcpe.json")) as f:
            dashboard = json.load(f)
        exprs = [t["expr"] for p in dashboard["panels"] for t in p["targets"]]
        asked = {m for e in exprs for m in re.findall(r"\b((?:pomcpe|process)_[a-z_]+)", e)}
        session = self.client.create_session("tiger", seed=4)
        self.client.plan(session.session_id, time_budget_ms=5)
        samples, _ = scrape(self.url)
        self.client.delete_session(session.session_id)
        served = {name for name, _ in samples}
        self.assertGreaterEqual(len(asked), 10)
        self.assertEqual(asked - served, set())


if __name__ == "__main__":
    unittest.main()
