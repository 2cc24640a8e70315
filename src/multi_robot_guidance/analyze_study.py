"""analyze_study: the paper's Experiment-2 results from a study database (docs/study.md#analysis).

    analyze_study.py --db FILE|URL --out-dir DIR [--include-timeouts] [--model exp2]

Writes into DIR:
  experiment2.md, experiment2.csv   mean normalised distance (distance walked / shortest path)
                                    per robot count and policy, with standard errors and n, and
                                    Welch's t-test between the first two policies per robot count
  experiment2.png                   the means against the robot count, one line per policy,
                                    error bars of one standard error
  trajectories/PID.png              each participant's walks drawn over the study map
  decisions.csv                     every decision taken on the study map (participant, node,
                                    dir, vis_robot, point_to, goal, next: the state in force
                                    when the participant left the node and the node reached)
  human_model/                      what fit_human_model makes of decisions.csv under --model
                                    (human_model.md, human_model.csv, fitted_model.yaml);
                                    skipped, saying so, when the tool is not built
The practice walk (trial 0) is left out; walks that ended by timeout too unless
--include-timeouts (decisions are taken from every walk). Exit status 1 (nothing written) when
the database has no finished walk; 1 also when fit_human_model fails.
"""
import argparse
import csv
import io
import os
import subprocess
import sys

import numpy as np

from multi_robot_guidance.files import write_atomically, write_with
from multi_robot_guidance.sample_stats import mean_se
from multi_robot_guidance.programs import find_program
from multi_robot_guidance.study_db import DatabaseError, StudyDB, is_postgres_url


def walks(db, include_timeouts=False):
    outcomes = ("goal", "timeout") if include_timeouts else ("goal",)
    rows = db.query("SELECT pid, trial, policy, robots, distance, shortest, outcome, map "
                    "FROM trials WHERE trial > 0 AND ended IS NOT NULL")
    return [r for r in rows if r["outcome"] in outcomes and r["shortest"] and r["shortest"] > 0]


def summary(rows):
    """{(robots, policy): (mean, standard error, n, values)} of the normalised distances."""
    groups = {}
    for r in rows:
        groups.setdefault((int(r["robots"]), r["policy"]), []).append(r["distance"] / r["shortest"])
    out = {}
    for key, values in groups.items():
        mean, se = mean_se(values)
        out[key] = (mean, se, len(values), np.asarray(values, float))
    return out


def welch(a, b):
    """(t, p) of Welch's two-sided t-test; NaN when either group has fewer than two values."""
    if len(a) < 2 or len(b) < 2:
        return float("nan"), float("nan")
    from scipy import stats
    t, p = stats.ttest_ind(a, b, equal_var=False)
    return float(t), float(p)


def table(stats_by_group):
    robots = sorted({k[0] for k in stats_by_group})
    policies = sorted({k[1] for k in stats_by_group}, key=lambda p: (p != "vi", p))
    lines = ["| robots | " + " | ".join("%s mean +- SE (n)" % p for p in policies) +
             (" | Welch t | p |" if len(policies) >= 2 else " |"),
             "|---|" + "---|" * len(policies) + ("---|---|" if len(policies) >= 2 else "")]
    records = []
    for k in robots:
        cells = []
        for p in policies:
            if (k, p) in stats_by_group:
                mean, se, n, _ = stats_by_group[(k, p)]
                cells.append("%.3f +- %.3f (%d)" % (mean, se, n))
                records.append([k, p, "%.6f" % mean, "%.6f" % se, n])
            else:
                cells.append("-")
        line = "| %d | %s |" % (k, " | ".join(cells))
        if len(policies) >= 2:
            a, b = (stats_by_group.get((k, p), (0, 0, 0, []))[3] for p in policies[:2])
            t, p_value = welch(a, b)
            line += " %.2f | %.3g |" % (t, p_value)
        lines.append(line)
    return "\n".join(lines) + "\n", records, robots, policies


def plot(stats_by_group, robots, policies, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for p in policies:
        ks = [k for k in robots if (k, p) in stats_by_group]
        ax.errorbar(ks, [stats_by_group[(k, p)][0] for k in ks],
                    yerr=[stats_by_group[(k, p)][1] for k in ks], marker="o", capsize=3, label=p)
    ax.set_xlabel("robots")
    ax.set_ylabel("normalised distance")
    ax.set_xticks(robots)
    ax.legend()
    fig.tight_layout()
    write_with(path, lambda tmp: fig.savefig(tmp, format="png", dpi=100))
    plt.close(fig)


def trajectories(db, rows, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from multi_robot_guidance import human_model as hm
    os.makedirs(out_dir, exist_ok=True)
    grids = {}
    written = []
    for pid in sorted({r["pid"] for r in rows}):
        mine = sorted((r for r in rows if r["pid"] == pid), key=lambda r: r["trial"])
        fig, ax = plt.subplots(figsize=(6, 6))
        map_file = mine[0]["map"]
        if map_file not in grids:
            grids[map_file] = hm.load_map_yaml(map_file) if os.path.isfile(map_file) else None
        g = grids[map_file]
        if g is not None:
            ax.imshow(g.cells != hm.CELL_FREE, cmap="Greys", origin="lower", vmin=0, vmax=1.5,
                      extent=(g.origin_x, g.origin_x + g.width * g.resolution,
                              g.origin_y, g.origin_y + g.height * g.resolution))
        for r in mine:
            pts = db.query("SELECT x, y FROM samples WHERE pid = ? AND trial = ? ORDER BY seq",
                           (pid, r["trial"]))
            if pts:
                ax.plot([p["x"] for p in pts], [p["y"] for p in pts], linewidth=1.5,
                        label="trial %d: %s, %d robots" % (r["trial"], r["policy"], r["robots"]))
        ax.set_aspect("equal")
        ax.set_title(pid)
        ax.legend(fontsize=7, loc="upper right")
        safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in pid)
        path = os.path.join(out_dir, safe + ".png")
        write_with(path, lambda tmp: fig.savefig(tmp, format="png", dpi=80))
        plt.close(fig)
        written.append(path)
    return written


DECISION_COLUMNS = ["participant", "node", "dir", "vis_robot", "point_to", "goal", "next"]


def decisions(db):
    """(map file, graph file, rows of DECISION_COLUMNS, rows left out) of the decisions on the
    study map (trial > 0), in the order taken. Left out: a move to a node that is not adjacent
    (the controller re-synchronised after a jump of the poses) and an arrow that is not to an
    adjacent node (the human model has no move for either), when the graph file is readable."""
    from multi_robot_guidance import human_model as hm
    files = db.query("SELECT map, graph FROM trials WHERE trial > 0 ORDER BY started LIMIT 1")
    if not files:
        return None, None, [], 0
    map_file, graph_file = files[0]["map"], files[0]["graph"]
    graph = hm.load_graph_yaml(graph_file) if os.path.isfile(graph_file) else None
    found = db.query("SELECT pid, node, dir, vis_robot, point_to, goal, next FROM decisions "
                     "WHERE trial > 0 ORDER BY pid, trial, t")
    kept = []
    for r in found:
        if graph is not None:
            n = graph.num_vertices()
            if not (0 <= r["node"] < n and 0 <= r["next"] < n):
                continue
            adjacent = graph.adjacent(r["node"])
            if r["next"] not in adjacent or (r["point_to"] != hm.POINT_NONE and
                                             r["point_to"] not in adjacent):
                continue
        kept.append([r["pid"]] + [int(r[c]) for c in DECISION_COLUMNS[1:]])
    return map_file, graph_file, kept, len(found) - len(kept)


def write_decisions(path, rows):
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(DECISION_COLUMNS)
    writer.writerows(rows)
    write_atomically(path, buf.getvalue())


def fit(map_file, graph_file, decisions_file, model, out_dir):
    """Runs fit_human_model on the decisions; False when it failed (its output is printed),
    None when it is not built."""
    program = find_program("fit_human_model")
    if program is None:
        print("fit_human_model is not built (build the workspace): the human model is not fitted")
        return None
    done = subprocess.run([program, "--map", map_file, "--graph", graph_file, "--decisions",
                           decisions_file, "--model", model, "--out-dir", out_dir],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if done.returncode != 0:
        sys.stderr.write("analyze_study: fit_human_model exited with status %d:\n%s"
                         % (done.returncode, done.stdout))
        return False
    print("the human model fitted to the decisions: %s" % os.path.join(out_dir, "human_model.md"))
    return True


def main(argv=None):
    parser = argparse.ArgumentParser(prog="analyze_study", description=__doc__.split("\n")[0])
    parser.add_argument("--db", required=True, help="SQLite file or postgresql:// URL")
    parser.add_argument("--out-dir", required=True)
    parser.add_argument("--include-timeouts", action="store_true",
                        help="count walks that ended by timeout (their distance so far)")
    parser.add_argument("--model", default="exp2",
                        help="the study's model preset, the hand-coded model the fit starts from "
                             "and compares with (default exp2)")
    args = parser.parse_args(argv)
    if not is_postgres_url(args.db) and not os.path.isfile(args.db):
        sys.stderr.write("analyze_study: %s: no such study database file\n" % args.db)
        return 1
    try:
        db = StudyDB(args.db)
    except DatabaseError as e:
        sys.stderr.write("analyze_study: %s\n" % e)
        return 1
    try:
        rows = walks(db, args.include_timeouts)
        if not rows:
            sys.stderr.write("analyze_study: %s has no finished walk (trial > 0) to analyse\n" % args.db)
            return 1
        os.makedirs(args.out_dir, exist_ok=True)
        stats_by_group = summary(rows)
        text, records, robots, policies = table(stats_by_group)
        write_atomically(os.path.join(args.out_dir, "experiment2.md"), text)
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(["robots", "policy", "mean_normalised_distance", "standard_error", "n"])
        writer.writerows(records)
        write_atomically(os.path.join(args.out_dir, "experiment2.csv"), buf.getvalue())
        plot(stats_by_group, robots, policies, os.path.join(args.out_dir, "experiment2.png"))
        written = trajectories(db, rows, os.path.join(args.out_dir, "trajectories"))
        map_file, graph_file, taken, left_out = decisions(db)
        decisions_file = os.path.join(args.out_dir, "decisions.csv")
        write_decisions(decisions_file, taken)
    finally:
        db.close()
    sys.stdout.write(text)
    print("%d walks of %d participants; trajectories in %s" % (len(rows), len(written),
                                                              os.path.join(args.out_dir, "trajectories")))
    print("%d decisions in %s%s" % (len(taken), decisions_file,
                                    " (%d left out: a move or an arrow to a node that is not adjacent)"
                                    % left_out if left_out else ""))
    if taken and fit(map_file, graph_file, decisions_file, args.model,
                     os.path.join(args.out_dir, "human_model")) is False:
        return 1
    return 0
