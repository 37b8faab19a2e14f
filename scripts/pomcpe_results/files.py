"""The .pomdp experiments beside SARSOP, one row per file (scripts/pomdp-files-table)."""

import os
import sys

from pomcpe_results import read


def main(argv):
    args = argv[1:]
    rollout = args and args[0] == "--rollout"
    if rollout:
        args = args[1:]
    ref = read.reference_values()
    rows = {}
    order = []
    for path in args:
        for r in read.jsonl(path):
            params = dict(kv.split("=", 1) for kv in r["params"].split(","))
            name = os.path.basename(params["path"])
            if name not in rows:
                rows[name] = {}
                order.append(name)
            key = params.get("rollout", "mdp") if rollout else (r["algorithm"], int(r["sims_per_step"]))
            rows[name][key] = r
    def cell(r):
        return "%.2f ± %.2f" % (r["mean_discounted"], r["se_discounted"]) if r else "-"
    def bounds(name):
        f = ref[name]
        return "%s / %s" % (f[6], f[7]) if f[6] != "-" else f[9]
    if rollout:
        print("| file | steps | POMCP, random rollout | POMCP, MDP rollout | SARSOP lower / upper |")
        print("|---|---|---|---|---|")
        for name in order:
            d = rows[name]
            any_r = next(iter(d.values()))
            print("| %s | %d | %s | %s | %s |" % (name, any_r["max_steps"], cell(d.get("random")),
                                                  cell(d.get("mdp")), bounds(name)))
    else:
        print("| file | S / A / O | γ | steps | POMCP 1k | POMCP 10k | POMCPe 1k | POMCPe 10k | SARSOP lower / upper |")
        print("|---|---|---|---|---|---|---|---|---|")
        for name in order:
            d = rows[name]
            f = ref[name]
            any_r = next(iter(d.values()))
            print("| %s | %s / %s / %s | %s | %d | %s | %s | %s | %s | %s |" % (
                name, f[1], f[2], f[3], f[4], any_r["max_steps"],
                cell(d.get(("pomcp", 1000))), cell(d.get(("pomcp", 10000))),
                cell(d.get(("pomcpe", 1000))), cell(d.get(("pomcpe", 10000))), bounds(name)))


if __name__ == "__main__":
    main(sys.argv)
