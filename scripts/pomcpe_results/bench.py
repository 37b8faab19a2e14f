"""The medians of scripts/bench-compare's rounds: each benchmark's
simulations per second in both builds and their ratio (this tree over REF)."""

import glob
import json
import statistics
import sys


def main(argv):
    out, ref = argv[1], argv[2]
    rates = {}
    for path in sorted(glob.glob(out + "/*.json")):
        side = path.rsplit("/", 1)[1].split("-")[0]
        with open(path) as f:
            benchmarks = json.load(f)["benchmarks"]
        for b in benchmarks:
            if b.get("aggregate_name") == "median" and "sims/s" in b:
                rates.setdefault(b["run_name"], {}).setdefault(side, []).append(b["sims/s"])
    print(f"| benchmark | {ref} sims/s | this tree sims/s | ratio |")
    print("|---|---|---|---|")
    for name, sides in rates.items():
        a, b = statistics.median(sides["ref"]), statistics.median(sides["here"])
        print(f"| {name} | {a / 1e3:.0f}k | {b / 1e3:.0f}k | {b / a:.2f} |")


if __name__ == "__main__":
    main(sys.argv)
