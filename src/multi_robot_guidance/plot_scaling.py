"""Plot bench_scale's CSV (bench_scale --csv FILE): solve time of one goal (thread CPU time when
the CSV has it), state backups and peak memory against the state count, one colour per
visibility range, one marker per building.

Usage:
    plot_scaling.py BENCH.csv OUT.png

Writes OUT.png atomically (a temporary file renamed into place). Needs matplotlib and numpy.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from multi_robot_guidance.files import write_with  # noqa: E402  (after matplotlib.use)

RANGE_COLOURS = {"15": "tab:blue", "30": "tab:orange", "inf": "tab:green"}
MARKERS = ["o", "s", "^", "D", "v", "P", "X"]


def range_key(text):
    if text in ("inf", "unlimited"):
        return "inf"
    return str(int(round(float(text))))


def range_label(key):
    return "unlimited range" if key == "inf" else f"{key} m range"


def read_rows(path):
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    needed = {"vertices", "range_m", "robots", "states", "solve_seconds", "backups", "peak_mib"}
    if not rows:
        raise ValueError(f"{path}: no rows")
    missing = needed - set(rows[0])
    if missing:
        raise ValueError(f"{path}: missing columns {', '.join(sorted(missing))}")
    return rows


def plot(rows, out_path):
    vertices = sorted({int(r["vertices"]) for r in rows})
    marker_of = {v: MARKERS[i % len(MARKERS)] for i, v in enumerate(vertices)}
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    # The thread CPU time when the CSV has it (less disturbed by other load than wall time).
    time_column = "solve_cpu_seconds" if "solve_cpu_seconds" in rows[0] else "solve_seconds"
    panels = [
        (time_column, ("CPU " if time_column == "solve_cpu_seconds" else "") + "time to solve one goal [s]"),
        ("backups", "state backups per solve"),
        ("peak_mib", "peak resident memory [MiB]"),
    ]
    for ax, (column, label) in zip(axes, panels):
        for key in ("15", "30", "inf"):
            for v in vertices:
                pts = [r for r in rows if range_key(r["range_m"]) == key and int(r["vertices"]) == v]
                if not pts:
                    continue
                pts.sort(key=lambda r: int(r["robots"]))
                ax.plot([float(r["states"]) for r in pts], [float(r[column]) for r in pts],
                        marker=marker_of[v], color=RANGE_COLOURS[key], linestyle="-", linewidth=0.8,
                        markersize=5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("states (all robotsLeft levels)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", linewidth=0.3)
    # Legends: colours = ranges, markers = buildings.
    handles = [plt.Line2D([], [], color=RANGE_COLOURS[k], linewidth=2, label=range_label(k))
               for k in ("15", "30", "inf")]
    handles += [plt.Line2D([], [], color="grey", marker=marker_of[v], linestyle="", label=f"{v} vertices")
                for v in vertices]
    axes[0].legend(handles=handles, fontsize=8, loc="upper left")
    fig.suptitle("bench_scale: one value-iteration solve per goal; each line runs over robots 1..10")
    fig.tight_layout()
    write_with(out_path, lambda tmp: fig.savefig(tmp, dpi=80, format="png"))
    plt.close(fig)


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__, file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 0 if len(argv) == 2 else 1
    try:
        rows = read_rows(argv[1])
    except (OSError, ValueError) as err:
        print(f"plot_scaling: {err}", file=sys.stderr)
        return 1
    plot(rows, argv[2])
    return 0
