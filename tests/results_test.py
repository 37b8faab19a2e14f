"""The results package (scripts/pomcpe_results) on rows of known value: the
shared reader, the pass rule of the before-after table, and the tables the
scripts print, so that a change to what they compute or print is caught
here and not in a document.

    /usr/bin/python3 tests/results_test.py SOURCE_DIR
"""

import contextlib
import io
import json
import os
import sys
import tempfile
import unittest

SOURCE = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else ".")
sys.path.insert(0, os.path.join(SOURCE, "scripts"))

from pomcpe_results import before_after, bench, experiments, files, read  # noqa: E402


def row(**over):
    r = {"domain": "long_hallway", "params": "k1=1,k2=1", "algorithm": "pomcpe", "variant": "",
         "c": 200, "e": 50, "entropy_discount": 0.7, "entropy_gate": 30, "k_threshold": 20,
         "entropy_decay": "log", "recommendation": "visits", "mean_discounted": 44.5,
         "se_discounted": 0.25, "mean_cumulative": 80.0, "se_cumulative": 1.0,
         "success_rate": 1.0, "mean_steps": 12.0, "sims_per_sec": 500000, "max_steps": 90,
         "sims_per_step": 1000}
    r.update(over)
    return r


def printed(f, *args):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        f(*args)
    return out.getvalue()


class ReadTest(unittest.TestCase):
    def test_json_lines_skip_blank_lines_and_a_missing_file_may_be_empty(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "x.jsonl")
            with open(path, "w") as f:
                f.write('{"a": 1}\n\n{"a": 2}\n')
            self.assertEqual(read.jsonl(path), [{"a": 1}, {"a": 2}])
            self.assertEqual(read.jsonl(os.path.join(d, "none.jsonl"), missing_ok=True), [])
            with self.assertRaises(OSError):
                read.jsonl(os.path.join(d, "none.jsonl"))

    def test_reference_values_are_keyed_by_file_with_sarsops_bounds(self):
        ref = read.reference_values(os.path.join(SOURCE, "models/reference-values.tsv"))
        self.assertEqual(ref["tiger.95.pomdp"][6], "19.3711")
        self.assertEqual(ref["tiger.95.pomdp"][7], "19.3721")


class BeforeAfterCellTest(unittest.TestCase):
    def test_ninety_percent_of_a_positive_reference_passes_and_less_fails(self):
        self.assertTrue(before_after.cell(row(mean_discounted=18.0, se_discounted=0.1), 20.0)
                        .endswith("(90 %) ✓"))
        self.assertTrue(before_after.cell(row(mean_discounted=17.0, se_discounted=0.1), 20.0)
                        .endswith("✗"))

    def test_a_reference_inside_the_95_percent_interval_passes(self):
        self.assertTrue(before_after.cell(row(mean_discounted=10.0, se_discounted=6.0), 19.37)
                        .endswith("✓"))

    def test_a_published_figure_passes_within_both_standard_errors(self):
        self.assertTrue(before_after.cell(row(mean_discounted=20.3, se_discounted=0.2), 20.71,
                                          0.21).endswith("✓"))
        self.assertTrue(before_after.cell(row(mean_discounted=20.2, se_discounted=0.2), 20.71,
                                          0.21).endswith("✗"))

    def test_a_negative_reference_is_met_by_at_most_its_ninth_more(self):
        self.assertTrue(before_after.cell(row(mean_discounted=-10.5, se_discounted=0.01), -10.0)
                        .endswith("✓"))
        self.assertTrue(before_after.cell(row(mean_discounted=-12.0, se_discounted=0.01), -10.0)
                        .endswith("✗"))
        self.assertEqual(before_after.cell(None, 1.0), "not run")


class TablesTest(unittest.TestCase):
    def test_an_experiment_row_prints_its_return_and_dashes_pomcps_entropy_columns(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "r.jsonl")
            with open(path, "w") as f:
                f.write(json.dumps(row()) + "\n" + json.dumps(row(algorithm="pomcp")) + "\n")
            lines = experiments.table([path]).splitlines()
        self.assertEqual(len(lines), 4)
        self.assertIn("| 44.50 ± 0.25 | 80.0 ± 1.0 | 100.0% | 12.0 | 500000 |", lines[2])
        self.assertIn("| pomcpe | - | 200 | 50 | 0.7 | 30 | 20 | log |", lines[2])
        self.assertIn("| pomcp | - | 200 | - | - | - | - | - |", lines[3])

    def test_a_files_row_sits_beside_sarsops_bounds(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "f.jsonl")
            with open(path, "w") as f:
                f.write(json.dumps(row(domain="pomdp_file", algorithm="pomcp",
                                       params="path=models/tiger.95.pomdp")) + "\n")
            here = os.getcwd()
            os.chdir(SOURCE)
            try:
                out = printed(files.main, ["files", path])
            finally:
                os.chdir(here)
        line = out.splitlines()[2]
        self.assertTrue(line.startswith("| tiger.95.pomdp | 2 / 3 / 2 | 0.95 | 90 | 44.50 ± 0.25 | - |"),
                        line)
        self.assertTrue(line.endswith("| 19.3711 / 19.3721 |"), line)

    def test_bench_compare_takes_each_sides_median_over_the_rounds(self):
        with tempfile.TemporaryDirectory() as d:
            for side, rates in (("ref", (100e3, 300e3, 200e3)), ("here", (110e3, 330e3, 220e3))):
                for i, rate in enumerate(rates):
                    with open(os.path.join(d, "%s-%d.json" % (side, i)), "w") as f:
                        json.dump({"benchmarks": [{"run_name": "BM_Plan/x", "aggregate_name":
                                                   "median", "sims/s": rate}]}, f)
            out = printed(bench.main, ["bench", d, "abc"])
        self.assertIn("| BM_Plan/x | 200k | 220k | 1.10 |", out)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=1)
