"""The PNG figures of the README and docs/ from the results (scripts/plot lists them)."""

import contextlib
import io
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

from pomcpe_results import before_after, read  # noqa: E402


def main(argv):
    results, out = argv[1], argv[2]
    os.makedirs(out, exist_ok=True)
    # Optimal discounted returns of Long Hallway (its moves are deterministic
    # and F reveals the hallway: the shortest path through F to the star,
    # checked by tests/long_hallway_test.cc); the target is 90 % of them.
    HALLWAY = [("k1=1,k2=1", "k1 = k2 = 1, from A", 44.8432),
               ("k1=1,k2=1,start=E", "k1 = k2 = 1, from E", 59.6105),
               ("k1=2,k2=2", "k1 = k2 = 2, from A", 38.5210)]
    FILES = ["tiger.95", "4x3.95", "paint.95", "hallway"]
    STYLE = {"pomcp": dict(color="#1f77b4", marker="o", label="POMCP"),
             "pomcpe": dict(color="#d62728", marker="s", label="POMCPe")}
    made = []


    def lines(path):
        full = os.path.join(results, path)
        return read.jsonl(full) if os.path.exists(full) else None


    def skip(name, why):
        print(f"scripts/plot: {name} skipped: {why}", file=sys.stderr)


    def save(fig, name):
        path = os.path.join(out, name)
        fig.savefig(path, dpi=100, bbox_inches="tight")
        plt.close(fig)
        made.append(path)


    def curve(ax, rows, x_key, algorithm):
        pts = sorted((r[x_key], r["mean_discounted"], r["se_discounted"]) for r in rows
                     if r["algorithm"] == algorithm)
        if not pts:
            return
        xs, ys, es = zip(*pts)
        ax.errorbar(xs, ys, yerr=[1.96 * e for e in es], capsize=3, linewidth=1.5,
                    markersize=4, **STYLE[algorithm])


    def return_figure(rows, panels, x_key, x_label, title, name):
        columns = len(panels) if len(panels) <= 3 else 2
        lines_of_panels = math.ceil(len(panels) / columns)
        fig, axes = plt.subplots(lines_of_panels, columns,
                                 figsize=(4.2 * columns, 3.3 * lines_of_panels + 0.6), squeeze=False)
        for ax, (select, label, best, best_label) in zip(axes.flat, panels):
            mine = [r for r in rows if select(r)]
            for algorithm in ("pomcp", "pomcpe"):
                curve(ax, mine, x_key, algorithm)
            if isinstance(best, list):  # several reference lines: (value, label) pairs
                for (value, text), style in zip(best, ["--", ":", "-."]):
                    ax.axhline(value, color="black", linestyle=style, linewidth=1, label=text)
            elif best is not None:
                ax.axhline(best, color="black", linestyle="--", linewidth=1, label=best_label)
                if best_label == "optimum":
                    ax.axhline(0.9 * best, color="gray", linestyle=":", linewidth=1,
                               label="90 % of optimum")
            ax.set_xscale("log")
            ax.set_title(label, fontsize=10)
            ax.set_xlabel(x_label)
            ax.grid(True, alpha=0.3)
        for row in axes:
            row[0].set_ylabel("mean discounted return")
        handles, labels = [], []
        for ax in axes.flat:
            for h, l in zip(*ax.get_legend_handles_labels()):
                if l not in labels:
                    handles.append(h)
                    labels.append(l)
        fig.suptitle(title + " (error bars: 95 % interval)", fontsize=11)
        fig.tight_layout(rect=(0, 0.07, 1, 1))
        fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=9, frameon=False)
        save(fig, name)


    def hallway_panels():
        return [(lambda r, p=p: r["domain"] == "long_hallway" and r["params"] == p, label, best,
                 "optimum") for p, label, best in HALLWAY]


    def sarsop_lower():
        bounds = {}
        for name, cols in read.reference_values().items():
            try:
                bounds[name] = float(cols[6])
            except (IndexError, ValueError):
                pass
        return bounds


    rows = lines("curves/hallway-sims.jsonl")
    if rows:
        return_figure(rows, hallway_panels(), "sims_per_step", "simulations per step",
                      "Long Hallway, default parameters", "hallway-return-vs-sims.png")
    else:
        skip("hallway-return-vs-sims.png", "no curves/hallway-sims.jsonl (scripts/reproduce curves)")

    rows = lines("curves/hallway-time.jsonl")
    if rows:
        return_figure(rows, hallway_panels(), "time_per_step_ms", "planning time per step (ms)",
                      "Long Hallway, default parameters, one search thread",
                      "hallway-return-vs-time.png")
    else:
        skip("hallway-return-vs-time.png", "no curves/hallway-time.jsonl (scripts/reproduce curves)")

    # Sunberg & Kochenderfer's table (ICAPS 2018), 1 s per step: POMCPOW's
    # figure and the best in each row.
    CONTINUOUS = [("light_dark", "Light Dark", [(56.11, "POMCPOW (paper, 1 s)"),
                                                (61.06, "best in the paper's row (1 s)")])]
    rows = [r for r in (lines("continuous/light_dark.jsonl") or []) +
            (lines("continuous/light_dark-time.jsonl") or [])
            if r.get("time_per_step_ms") and 0 < r.get("k_observation", 0) < 1e6]
    if rows:
        panels = [(lambda r, d=d: r["domain"] == d, label, refs, None)
                  for d, label, refs in CONTINUOUS if any(r["domain"] == d for r in rows)]
        return_figure(rows, panels, "time_per_step_ms", "planning time per step (ms)",
                      "Continuous observations, default parameters, one search thread",
                      "continuous-return-vs-time.png")
    else:
        skip("continuous-return-vs-time.png",
             "no continuous/light_dark*.jsonl (scripts/reproduce continuous)")

    rows = lines("curves/files-sims.jsonl")
    if rows:
        bounds = sarsop_lower()
        panels = [(lambda r, f=f: r["params"].startswith(f"path=models/{f}.pomdp"), f + ".pomdp",
                   bounds.get(f + ".pomdp"), "SARSOP lower bound") for f in FILES]
        return_figure(rows, panels, "sims_per_step", "simulations per step",
                      "Classic .pomdp files, default parameters, 90 steps",
                      "files-return-vs-sims.png")
    else:
        skip("files-return-vs-sims.png", "no curves/files-sims.jsonl (scripts/reproduce curves)")

    rows = [r for r in (lines("bench/load.jsonl") or []) if r.get("overshoot_ms")]
    if rows:
        fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
        for ax, (slots, title) in zip(axes, [(0, "admission control on (default)"),
                                             (-1, "admission control off")]):
            for r in rows:
                if r.get("search_slots") != slots:
                    continue
                xs = sorted(r["overshoot_ms"])
                ys = [(i + 1) / len(xs) for i in range(len(xs))]
                ax.step(xs, ys, where="post", linewidth=1.5,
                        label=f'{r["sessions"]} session{"s" if r["sessions"] > 1 else ""} '
                              f'(p99 {r["overshoot_p99_ms"]:.1f} ms)')
            ax.set_title(title, fontsize=10)
            ax.set_xlabel(f"answer time past the {rows[0]['budget_ms']} ms budget (ms)")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8, loc="lower right")
        axes[0].set_ylabel("share of Plans answered")
        fig.suptitle("Plan overshoot, Long Hallway, pomcpe-load on the server's 2 cores", fontsize=11)
        fig.tight_layout()
        save(fig, "plan-overshoot.png")
    else:
        skip("plan-overshoot.png", "no bench/load.jsonl with overshoot_ms (scripts/bench load)")

    rows = lines("bench/parallel.jsonl")
    if rows and all("search_threads" in r for r in rows):
        domains = []
        for r in rows:
            key = (r["domain"], r["params"])
            if key not in domains:
                domains.append(key)
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
        width = 0.8 / 4
        for d, key in enumerate(domains):
            mine = [r for r in rows if (r["domain"], r["params"]) == key]
            for i, r in enumerate(mine):
                label = (f'{r["search_threads"]} thread{"s" if r["search_threads"] > 1 else ""}, '
                         f'{r["parallel_search"]}, {r["time_per_step_ms"]:g} ms')
                color = plt.cm.tab10(i)
                x = d + (i - 1.5) * width
                axes[0].bar(x, r["sims_per_sec"] / 1e6, width, color=color,
                            label=label if d == 0 else None)
                axes[1].bar(x, r["mean_discounted"], width, yerr=1.96 * r["se_discounted"],
                            capsize=3, color=color)
        for ax in axes:
            ax.set_xticks(range(len(domains)))
            ax.set_xticklabels([f"{dom}\n{params}" for dom, params in domains], fontsize=8)
            ax.grid(True, axis="y", alpha=0.3)
        axes[0].set_ylabel("simulations per second (millions)")
        axes[1].set_ylabel("mean discounted return (95 % interval)")
        axes[0].legend(fontsize=8)
        fig.suptitle("search_threads on 2 cores: POMCPe, default parameters, fixed time per step",
                     fontsize=11)
        fig.tight_layout()
        save(fig, "search-threads.png")
    else:
        skip("search-threads.png", "no bench/parallel.jsonl naming search_threads (scripts/bench parallel)")

    # scripts/before-after chooses the rows; this draws them.
    # before_after's JSON lines, from the module itself.
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        before_after.main(["before_after", results, "--json"])
    table = [json.loads(l) for l in printed.getvalue().splitlines() if l.strip()]
    # A share of a negative reference reads backwards (tagavoid): the table has it.
    table = [t for t in table if t["reference"] and t["reference"] > 0]
    if table and any(t[k] for t in table for k in ("pomcp_after", "pomcpe_after")):
        floor = -50  # a share below this is drawn at it, its value written beside
        bars = [("pomcp_before", "POMCP before", "#9ecae1"), ("pomcp_after", "POMCP after", "#1f77b4"),
                ("pomcpe_before", "POMCPe before", "#fcae91"),
                ("pomcpe_after", "POMCPe after", "#d62728")]
        fig, ax = plt.subplots(figsize=(8, 0.42 * len(table) + 1.4))
        height = 0.8 / len(bars)
        for i, t in enumerate(table):
            for j, (k, label, color) in enumerate(bars):
                y = i + (j - 1.5) * height
                if t[k] is None:
                    ax.text(floor + 2, y, "not run", va="center", fontsize=6, color="grey")
                    continue
                share = 100 * t[k][0] / t["reference"]
                error = 100 * 1.96 * t[k][1] / t["reference"]
                ax.barh(y, max(share, floor) - floor, height, left=floor, color=color,
                        xerr=error if share > floor else None, error_kw=dict(lw=0.8, capsize=1.5),
                        label=label if i == 0 else None)
                if share < floor:
                    ax.text(floor + 2, y, "%d %%" % round(share), va="center", fontsize=6)
        ax.axvline(90, color="black", linestyle="--", linewidth=1, label="90 % of the reference")
        ax.axvline(100, color="black", linewidth=0.6)
        ax.set_yticks(range(len(table)))
        ax.set_yticklabels([t["model"] for t in table], fontsize=8)
        ax.invert_yaxis()
        ax.set_xlim(floor, 130)
        ax.set_xlabel("mean discounted return, % of SARSOP's lower bound or the optimum\n"
                      "(at 1 s per step: of the published POMCP); 95 % interval", fontsize=9)
        ax.grid(True, axis="x", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.4, -0.045), ncol=3)
        ax.set_title("Default parameters, 10 000 simulations per step (RockSample also 1 s per "
                     "step): rollouts (before) and the\ndefaults now (after: the belief bound where "
                     "auto takes it; POMCPe's information capped at H(b))", fontsize=8)
        fig.tight_layout()
        save(fig, "before-after.png")
    else:
        skip("before-after.png", "no belief-bound results (scripts/reproduce belief-bound)")

    for path in made:
        print("wrote", path)


if __name__ == "__main__":
    main(sys.argv)
