"""pomcpe-experiment --json lines as a Markdown table (scripts/results-table)."""

import sys

from pomcpe_results import read


def widened_table(rows):
    """Runs that widen observations (k_observation > 0): the widening and the
    budget instead of POMCPe's entropy settings, which they do not use."""
    out = ["| domain | params | algorithm | c | k_o | alpha_o | recommend | budget | discounted | success | steps | sims/step |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        budget = ("%g ms" % r["time_per_step_ms"]) if r.get("time_per_step_ms") else "%d sims" % r["sims_per_step"]
        alpha = r.get("alpha_observation", 0)
        out.append("| %s | %s | %s | %g | %g | %s | %s | %s | %.2f ± %.2f | %.1f%% | %.1f | %.0f |" % (
            r["domain"], r["params"] or "-", r["algorithm"], r["c"], r.get("k_observation", 0),
            ("1/%g" % round(1 / alpha, 2)) if alpha > 0 else "0", r["recommendation"], budget,
            r["mean_discounted"], r["se_discounted"], 100 * r["success_rate"], r["mean_steps"],
            r["mean_sims_per_step"]))
    return "\n".join(out)


def table(files):
    """pomcpe-experiment --json lines of `files` ("-": stdin) as a Markdown
    table, the form docs/pomcpe.md quotes them in (docs/continuous.md's for
    runs that widen observations)."""
    rows = [r for f in files for r in read.jsonl(f)]
    if rows and all(r.get("k_observation", 0) > 0 for r in rows):
        return widened_table(rows)
    out = []
    out.append("| domain | params | algorithm | variant | c | e | lambda | gate | K | decay | recommend | discounted | cumulative | success | steps | sims/s |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        pomcpe = r["algorithm"] == "pomcpe"
        dash = lambda v: v if pomcpe else "-"
        out.append("| %s | %s | %s | %s | %g | %s | %s | %s | %s | %s | %s | %.2f ± %.2f | %.1f ± %.1f | %.1f%% | %.1f | %.0f |" % (
            r["domain"], r["params"] or "-", r["algorithm"], r["variant"] or "-", r["c"],
            dash("%g" % r["e"]), dash("%g" % r["entropy_discount"]), dash(("%g" % r["entropy_gate"]) + (" hard" if r.get("entropy_gate_hard") else "")),
            dash(r["k_threshold"]), dash(r["entropy_decay"]), r["recommendation"],
            r["mean_discounted"], r["se_discounted"], r["mean_cumulative"], r["se_cumulative"],
            100 * r["success_rate"], r["mean_steps"], r["sims_per_sec"]))
    return "\n".join(out)


if __name__ == "__main__":
    print(table(sys.argv[1:] or ["-"]))
