"""pomcpe-experiment --json lines as a Markdown table (scripts/results-table)."""

import sys

from pomcpe_results import read


def table(files):
    """pomcpe-experiment --json lines of `files` ("-": stdin) as a Markdown
    table, the form docs/pomcpe.md quotes them in."""
    out = []
    out.append("| domain | params | algorithm | variant | c | e | lambda | gate | K | decay | recommend | discounted | cumulative | success | steps | sims/s |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for f in files:
        for r in read.jsonl(f):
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
