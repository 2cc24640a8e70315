"""Plots of the fleet experiment (evaluate_fleet's summary.csv): mean normalised time and mean
utility loss against robot speed, one line per planner and utility weight, with standard-error
whiskers.

  plot_fleet.py --summary DIR_OR_CSV [--summary DIR_OR_CSV ...] [--title TEXT] --out FILE.png

Several --summary (e.g. runs at different robot speeds, with different instance counts) are
drawn together; a (planner, robot speed, utility weight) in two of them is refused.

Needs matplotlib (Agg backend, no display). Exit status 0, 1 for an unreadable or foreign
summary, 2 for a bad command line.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from multi_robot_guidance.files import read_table, write_with  # noqa: E402  (after matplotlib.use)

NEEDED = {"planner", "robot_speed", "utility_weight", "normalised_time_mean", "normalised_time_se",
          "utility_loss_mean", "utility_loss_se"}


def read_summary(path):
    """The rows of a summary.csv as dicts of floats (planner kept as text)."""
    rows = read_table(path, "summary.csv", NEEDED, "plot_fleet", "an evaluate_fleet summary")
    out = []
    for row in rows:
        try:
            out.append({key: (row[key] if key == "planner" else float(row[key])) for key in NEEDED})
        except ValueError as e:
            raise SystemExit("plot_fleet: %s: %s" % (path, e))
    return out


def read_summaries(paths):
    """The rows of several summaries; exits naming both files when a setting is in two."""
    rows, seen = [], {}
    for path in paths:
        for row in read_summary(path):
            key = (row["planner"], row["robot_speed"], row["utility_weight"])
            if key in seen:
                raise SystemExit("plot_fleet: %s: %s at robot speed %g, utility weight %g is also in %s"
                                 % (path, key[0], key[1], key[2], seen[key]))
            seen[key] = path
            rows.append(row)
    return rows


def plot(rows, title, out):
    """Two panels (normalised time, utility loss) against robot speed."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    series = sorted({(r["planner"], r["utility_weight"]) for r in rows})
    for planner, weight in series:
        points = sorted((r for r in rows if r["planner"] == planner and r["utility_weight"] == weight),
                        key=lambda r: r["robot_speed"])
        speeds = [r["robot_speed"] for r in points]
        label = "%s, weight %g" % (planner, weight)
        style = "-" if weight > 0 else "--"
        for ax, column in zip(axes, ("normalised_time", "utility_loss")):
            ax.errorbar(speeds, [r[column + "_mean"] for r in points], yerr=[r[column + "_se"] for r in points],
                        linestyle=style, marker="o", capsize=3, label=label)
    axes[0].set_ylabel("normalised time (time / shortest-path time)")
    axes[1].set_ylabel("utility lost by the robots' tasks")
    for ax in axes:
        ax.set_xlabel("robot speed (m/s)")
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    write_with(out, lambda tmp: fig.savefig(tmp, format="png", dpi=110))
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--summary", required=True, action="append",
                        help="evaluate_fleet's summary.csv or its folder (repeatable)")
    parser.add_argument("--title", default="Fleet guidance")
    parser.add_argument("--out", required=True, help="PNG to write")
    args = parser.parse_args(argv)
    plot(read_summaries(args.summary), args.title, args.out)
    return 0
