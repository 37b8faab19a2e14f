"""Every model before and after the belief bound, POMCP and POMCPe, beside
its reference (scripts/before-after says which runs and references)."""

import json
import os
import re
import sys

from pomcpe_results import read


def key(r):
    params = r["params"].split(",rollout=")[0]
    return (r["domain"], params, r["algorithm"])


def pick(rows, want):
    """The last row per (domain, params, algorithm) that passes want."""
    out = {}
    for r in rows:
        if want(r):
            out[key(r)] = r
    return out


def cell(r, ref, ref_se=None):
    """ref_se given (a published figure's standard error): ✓ when the mean is
    at least that figure within the two standard errors; otherwise ✓ at 90 %
    of ref, or ref inside the 95 % interval."""
    if r is None:
        return "not run"
    m, se = r["mean_discounted"], r["se_discounted"]
    text = "%.3f ± %.3f" % (m, se)
    if ref is not None:
        if ref_se is not None:
            ok = m + se >= ref - ref_se
        else:
            ok = m >= 0.9 * ref if ref > 0 else m >= ref / 0.9
            ok = ok or abs(m - ref) <= 1.96 * se
        pct = " (%d %%)" % round(100 * m / ref) if ref > 0 and m > 0 else ""
        text += pct + (" ✓" if ok else " ✗")
    return text


def main(argv):
    results = argv[1]
    as_json = argv[2:] == ["--json"]

    def lines(path):
        return read.jsonl(os.path.join(results, path), missing_ok=True)

    ref = {}
    # The files on which auto keeps rollouts: over kAutomaticBoundMaxStates
    # states (read from the header that defines it, so that the table follows a
    # change of the limit) or a discount of 1, and mit, whose bound is 0 at the
    # start (decision 0013).
    with open("planner/belief_bound_cache.h") as f:
        max_states = int(re.search(r"kAutomaticBoundMaxStates = (\d+);", f.read()).group(1))
    keeps_rollouts = {"path=models/mit.pomdp"}
    with open("models/reference-values.tsv") as f:
        for line in f:
            if line.startswith("#"):
                continue
            fields = line.rstrip("\n").split("\t")
            if fields[6] != "-":
                ref["path=models/" + fields[0]] = float(fields[6])
            if int(fields[1]) > max_states or float(fields[4]) >= 1:
                keeps_rollouts.add("path=models/" + fields[0])
    with open("models/corridors/optima.tsv") as f:
        for line in f:
            if line.startswith("#"):
                continue
            fields = line.split("\t")
            ref["path=models/corridors/" + fields[0]] = float(fields[4])
    optimum = {"k1=1,k2=1": 44.8432, "k1=1,k2=1,start=E": 59.6105, "k1=2,k2=2": 38.5210}
    # SARSOP on RockSample as Silver & Veness (NIPS 2010, Table 1) report it.
    ref.update({"n=7,k=8": 21.39, "n=11,k=11": 21.56})

    # Under the bound auto recommends by Q for both planners (decision 0013).
    bound = lambda r: (r.get("leaf_value") == "belief_bound" and r["sims_per_step"] == 10000
                       and r["recommendation"] == "q")
    rollout = lambda r: r.get("leaf_value", "rollout") == "rollout" and r["sims_per_step"] == 10000
    bound_rows = (lines("files/classic-belief-bound.jsonl") + lines("files/corridors-belief-bound.jsonl")
                  + lines("planner/belief-bound.jsonl") + lines("files/pomcpe-e0.jsonl")
                  + lines("files/tagavoid-bound.jsonl") + lines("files/tagavoid-e.jsonl")
                  + lines("planner/rocksample-small.jsonl"))
    # POMCPe under the bound: e = 0 is the default (decision 0014); e > 0 the
    # rows of decision 0013, when R / 4 was.
    after = pick(bound_rows, lambda r: bound(r) and (r["algorithm"] == "pomcp" or r["e"] == 0))
    # (c is R in every row here, so e = R / 4 is e = c / 4.)
    quarter = pick(bound_rows, lambda r: bound(r) and r["algorithm"] == "pomcpe"
                   and r["e"] > 0 and abs(r["e"] - r["c"] / 4) <= 1e-9 * r["c"])
    # Where POMCPe at e = 0 was not run under the bound, POMCP's row stands for
    # it: the two search alike, bit for bit (tests/planner_test.cc,
    # UnderTheBoundPomcpeDefaultsSearchAsPomcp); the cell is marked.
    borrowed = set()
    for (domain, params, algorithm), r in list(after.items()):
        twin = (domain, params, "pomcpe")
        if algorithm == "pomcp" and twin not in after:
            after[twin] = r
            borrowed.add(twin)
    # Before: the file's default rollout; POMCP's best c of the grid where a
    # grid was run (Long Hallway), POMCPe's default c.
    before = pick(lines("files/classic.jsonl"), rollout)
    before.update(pick([r for r in lines("files/corridors.jsonl") if ",rollout=" not in r["params"]
                        or r["params"].endswith("rollout=mdp")], rollout))
    before.update(pick(lines("planner/hallway.jsonl"),
                       lambda r: r["algorithm"] == "pomcpe" or r["c"] == 200))
    # 100-episode runs with rollouts at a later commit, where 20 episodes could
    # not tell before from after: they are the before, and where auto keeps
    # rollouts also the after.
    later = pick(lines("files/classic-rollout-100.jsonl") + lines("planner/rocksample-small.jsonl"),
                 rollout)
    before.update(later)
    for k, r in before.items():
        if k[1] in keeps_rollouts:
            after[k] = r
            quarter[k] = r if k[2] == "pomcpe" else None
    # POMCPe with rollouts since decision 0016 (its information capped at H(b),
    # the default): the after where auto keeps rollouts. Rows made before the
    # cap have no entropy_cap field.
    capped = pick(lines("files/entropy-cap.jsonl"),
                  lambda r: rollout(r) and r.get("entropy_cap") and r["episodes"] >= 100)
    for k, r in capped.items():
        if k[1] in keeps_rollouts and k[2] == "pomcpe":
            after[k] = r
    # RockSample (7,8), (11,11), (15,15), where auto keeps rollouts (over 1 000
    # states): POMCP's search with rollouts there is the one before decisions
    # 0013 - 0016 (tests/golden/planner.tsv's RockSample lines, recorded before
    # them, still hold), so its row is before and after;
    # POMCPe's before is its information uncapped, the default until 0016.
    for r in lines("planner/rocksample.jsonl"):
        if not rollout(r):
            continue
        k = key(r)
        if k[2] == "pomcp":
            before[k] = after[k] = r
        elif r.get("entropy_cap"):
            after[k] = r
        else:
            before[k] = quarter[k] = r

    # RockSample at 1 s per step (scripts/reproduce rocksample-timed) against
    # Silver & Veness's published POMCP (NIPS 2010, Table 1): the target is at
    # least that figure, within its standard error and the run's. After: the
    # group's runs (100 episodes each), one file per run; before: the samples of its
    # earlier form (20 or 8 episodes, POMCPe's information uncapped).
    published = {"n=7,k=8": (20.71, 0.21), "n=11,k=11": (20.01, 0.23), "n=15,k=15": (15.32, 0.28)}
    published_se = {}
    def timed_key(r):
        ms = r["time_per_step_ms"]
        per_step = "%g s" % (ms / 1000) if ms >= 1000 else "%g ms" % ms
        params = "%s, %s per step, search_threads=%d" % (r["params"], per_step,
                                                        r.get("search_threads", 1))
        ref[params], published_se[params] = published[r["params"]]
        return (r["domain"], params, r["algorithm"])
    for size in ("7-8", "11-11", "15-15"):
        for threads in (1, 2):
            for algorithm in ("pomcp", "pomcpe"):
                for r in lines("planner/rocksample-timed/%s-t%d-%s.jsonl" % (size, threads, algorithm)):
                    after[timed_key(r)] = r
        for r in lines("planner/rocksample-timed-%s.jsonl" % size):
            before[timed_key(r)] = r

    models = []
    seen = set()
    for k in list(after) + list(before):
        if k[:2] not in seen:
            seen.add(k[:2])
            models.append(k[:2])
    if not as_json:
        print("| model | reference | POMCP before | POMCP after | POMCPe before | POMCPe after |"
              " POMCPe, 0013's default (e = R / 4) |")
        print("|---|---|---|---|---|---|---|")
    for domain, params in models:
        r = ref.get(params, optimum.get(params, 19.37 if domain == "tiger" else None))
        name = params.replace("path=models/", "") if domain == "pomdp_file" else \
            (domain + (" " + params if params else ""))
        if as_json:
            row = {"model": name, "reference": r}
            for a in ("pomcp", "pomcpe"):
                for when, table in (("before", before), ("after", after)):
                    got = table.get((domain, params, a))
                    row[a + "_" + when] = None if got is None else \
                        [got["mean_discounted"], got["se_discounted"]]
            print(json.dumps(row))
            continue
        cells = [cell(table.get((domain, params, a)), r, published_se.get(params))
                 for a in ("pomcp", "pomcpe") for table in (before, after)]
        if (domain, params, "pomcpe") in borrowed:
            cells[3] += " (a)"
        cells.append("-" if params in published_se else
                     cell(quarter.get((domain, params, "pomcpe")), r))
        print("| %s | %s | %s |" % (name, "-" if r is None else "%.4g" % r, " | ".join(cells)))
    if not as_json and borrowed:
        print()
        print("(a) POMCP's run: under the bound POMCPe's default e = 0 searches as POMCP, "
              "bit for bit (Planner.UnderTheBoundPomcpeDefaultsSearchAsPomcp; "
              "files/pomcpe-e0.jsonl has the models run both ways).")
    if not as_json and published_se:
        print()
        print("At a time per step the reference is Silver & Veness's published POMCP at 1 s per "
              "step (NIPS 2010, Table 1; standard errors %s), ✓ at least that within its standard "
              "error and the run's; after: the group's runs, 100 episodes each; before: the samples "
              "of 20 or 8 episodes made before POMCPe's information was capped "
              "(planner/rocksample-timed-*.jsonl)." % ", ".join("%.2f" % se for _, se in published.values()))


if __name__ == "__main__":
    main(sys.argv)
