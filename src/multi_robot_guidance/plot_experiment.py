"""Fig. 4-style plot of Experiment 1: per robot count, a heuristic and a VI bar (mean normalised
distance) with standard-error whiskers, and the heuristic/VI ratio above each pair, bold where
Student's t-test gives p < 0.05.

  plot_experiment.py --summary DIR_OR_CSV [--summary ...] [--label NAME ...]
                     [--reference CSV ...] [--title TEXT] --out FILE.png

Each --summary is a summary.csv written by `evaluate` (or the folder holding one) and makes one
panel; --label names the panels (default: the folder name). --reference (one per panel, in the
same column layout, optional) draws another run's means with their whiskers as black diamonds
beside each bar (--reference-label names them in the legend), for comparisons such as ours vs
the paper's. Needs matplotlib (Agg backend, no display).
"""
import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from multi_robot_guidance.files import read_table, write_with  # noqa: E402  (after matplotlib.use)

HEURISTIC_COLOUR = "#d95f02"
VI_COLOUR = "#1b9e77"


def read_summary(path):
    rows = read_table(path, "summary.csv", {"robots", "heuristic_mean", "heuristic_se", "vi_mean", "vi_se", "p"},
                      "plot_experiment", "an Experiment-1 summary")

    def number(row, key):
        try:
            return float(row.get(key, "nan"))
        except ValueError:
            return math.nan

    return [{key: number(row, key) for key in
             ("robots", "heuristic_mean", "heuristic_se", "vi_mean", "vi_se", "p", "ratio")}
            for row in rows]


def draw_panel(ax, rows, label, reference=None, reference_label="reference"):
    width = 0.38
    xs = list(range(len(rows)))
    heuristic = [r["heuristic_mean"] for r in rows]
    vi = [r["vi_mean"] for r in rows]
    ax.bar([x - width / 2 for x in xs], heuristic, width, yerr=[r["heuristic_se"] for r in rows],
           capsize=3, color=HEURISTIC_COLOUR, label="heuristic")
    ax.bar([x + width / 2 for x in xs], vi, width, yerr=[r["vi_se"] for r in rows], capsize=3,
           color=VI_COLOUR, label="VI")
    if reference:
        ref_by_k = {int(r["robots"]): r for r in reference}
        first = True
        for x, r in zip(xs, rows):
            ref = ref_by_k.get(int(r["robots"]))
            if not ref:
                continue
            for offset, key in ((-width / 2, "heuristic"), (width / 2, "vi")):
                # beside the bar's own whisker, so both stay readable
                ax.errorbar([x + offset + width / 4], [ref[key + "_mean"]], yerr=[ref[key + "_se"]],
                            fmt="D", color="black", markersize=4, capsize=2, linewidth=1,
                            label=reference_label if first else None)
                first = False
    top = 0.0
    for r in rows:
        for key in ("heuristic", "vi"):
            value = r[key + "_mean"] + (r[key + "_se"] if not math.isnan(r[key + "_se"]) else 0)
            if not math.isnan(value):
                top = max(top, value)
    for x, r in zip(xs, rows):
        ratio = r["ratio"] if not math.isnan(r.get("ratio", math.nan)) else (
            r["heuristic_mean"] / r["vi_mean"] if r["vi_mean"] else math.nan)
        if math.isnan(ratio):
            continue
        bold = not math.isnan(r["p"]) and r["p"] < 0.05
        peak = max(r["heuristic_mean"] + r["heuristic_se"], r["vi_mean"] + r["vi_se"])
        ax.text(x, peak + 0.03 * top, "%.2f" % ratio, ha="center", va="bottom",
                fontweight="bold" if bold else "normal", fontsize=9)
    ax.set_xticks(xs)
    ax.set_xticklabels([str(int(r["robots"])) for r in rows])
    ax.set_xlabel("robots available")
    ax.set_ylabel("normalised distance")
    ax.set_ylim(0, top * 1.15 if top > 0 else 1)
    ax.axhline(1.0, color="grey", linewidth=0.6, linestyle=":")
    ax.set_title(label)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--summary", action="append", required=True,
                        help="summary.csv of evaluate, or its folder (one panel each)")
    parser.add_argument("--label", action="append", default=[], help="panel titles")
    parser.add_argument("--reference", action="append", default=[],
                        help="summary-format CSV drawn as black ticks (one per panel)")
    parser.add_argument("--reference-label", default="reference",
                        help="legend entry of the --reference markers")
    parser.add_argument("--title", default="", help="figure title")
    parser.add_argument("--out", required=True, help="PNG to write")
    args = parser.parse_args(argv)

    panels = [read_summary(p) for p in args.summary]
    labels = list(args.label) + [os.path.basename(os.path.normpath(p)) for p in
                                 args.summary[len(args.label):]]
    references = [read_summary(p) for p in args.reference] + [None] * len(panels)
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6), squeeze=False)
    for ax, rows, label, ref in zip(axes[0], panels, labels, references):
        draw_panel(ax, rows, label, ref, args.reference_label)
    axes[0][0].legend(loc="upper right", fontsize=8)
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    out_dir = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(out_dir, exist_ok=True)
    write_with(args.out, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    print("plot_experiment: wrote %s" % args.out)
    return 0
