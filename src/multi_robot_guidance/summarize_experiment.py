"""Summaries of Experiment-1 runs of `evaluate` (their summary.csv / instances.csv folders).

  summarize_experiment.py tables --run NAME=DIR [--run ...] [--out FILE.md]
      one Markdown table of every run: per map and robot count, both policies' mean normalised
      distance +- s.e., ratio, t-test p (bold < 0.05), capped episodes.

  summarize_experiment.py compare --reference-readme README.md --run MAP=DIR [--run ...]
                                  [--reference-instances MAP=CSV ...] [--out FILE.md]
                                  [--reference-summary-dir DIR] [--min-agree N]
      ours vs the paper's Experiment-1 table (parsed from the reference README at run time, never
      copied): per map, robot count and policy, |ours - reference| / sqrt(se_ours^2 + se_ref^2);
      a cell agrees when that is <= 3. Counts the agreeing cells; exits 1 when fewer than
      --min-agree agree. --reference-instances adds the authors' own sampled episodes of the
      same instances (their CSV, normalised with our path_distance of the same ids).
      --reference-summary-dir writes the reference rows as summary.csv files (MAP/summary.csv)
      for plot_experiment.py --reference.
"""
import argparse
import csv
import math
import os
import re
import sys

from multi_robot_guidance.files import write_atomically


def read_summary(folder):
    path = os.path.join(folder, "summary.csv") if os.path.isdir(folder) else folder
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise SystemExit("summarize_experiment: cannot read %s (%s)" % (path, e.strerror))
    out = {}
    for r in rows:
        out[int(r["robots"])] = {k: (float(v) if k not in ("robots",) else int(v))
                                 for k, v in r.items() if v not in (None, "")}
    return out


def parse_runs(specs, what="--run"):
    runs = []
    for spec in specs:
        if "=" not in spec:
            raise SystemExit("summarize_experiment: %s wants NAME=PATH, got '%s'" % (what, spec))
        name, path = spec.split("=", 1)
        runs.append((name, path))
    return runs


def fmt_p(p):
    if math.isnan(p):
        return "-"
    text = "%.1e" % p
    return "**%s**" % text if p < 0.05 else text


def tables(args):
    lines = ["| map | robots | heuristic mean ± s.e. | VI mean ± s.e. | heuristic/VI | t-test p | "
             "capped (heuristic/VI) | instances |", "|---|---|---|---|---|---|---|---|"]
    for name, folder in parse_runs(args.run):
        for k, r in sorted(read_summary(folder).items()):
            lines.append("| %s | %d | %.3f ± %.3f | %.3f ± %.3f | %.3f | %s | %d/%d | %d |" % (
                name, k, r["heuristic_mean"], r["heuristic_se"], r["vi_mean"], r["vi_se"],
                r["ratio"], fmt_p(r["p"]), r["heuristic_capped"], r["vi_capped"], r["instances"]))
    emit("\n".join(lines) + "\n", args.out)
    return 0


ROW = re.compile(r"^\|\s*(\w+)\s*\|\s*(\d+)\s*\|\s*([\d.]+)\s*±\s*([\d.]+)\s*\|\s*([\d.]+)\s*±\s*([\d.]+)"
                 r"\s*\|\s*([\d.]+)\s*\|\s*([\d.eE+-]+)\s*\|\s*(\d+)/(\d+)\s*\|")


def read_reference_table(readme):
    """The 'Experiment 1 (Fig. 4)' table of the reference README: {map: {k: row}}."""
    try:
        with open(readme) as f:
            text = f.read()
    except OSError as e:
        raise SystemExit("summarize_experiment: cannot read %s (%s)" % (readme, e.strerror))
    start = text.find("Experiment 1 (Fig. 4)")
    if start < 0:
        raise SystemExit("summarize_experiment: %s has no 'Experiment 1 (Fig. 4)' section" % readme)
    ref = {}
    for line in text[start:].splitlines():
        m = ROW.match(line.strip())
        if m:
            ref.setdefault(m.group(1), {})[int(m.group(2))] = {
                "heuristic_mean": float(m.group(3)), "heuristic_se": float(m.group(4)),
                "vi_mean": float(m.group(5)), "vi_se": float(m.group(6)),
                "ratio": float(m.group(7)), "p": float(m.group(8)),
                "heuristic_capped": int(m.group(9)), "vi_capped": int(m.group(10))}
    if not ref:
        raise SystemExit("summarize_experiment: no table rows found in %s" % readme)
    return ref


def reference_instance_stats(csv_path, ours_folder):
    """Mean +- s.e. of the authors' sampled episodes in their instance CSV, normalised by our
    path_distance of the same instance ids."""
    with open(os.path.join(ours_folder, "instances.csv"), newline="") as f:
        path_by_id = {int(r["id"]): float(r["path_distance"]) for r in csv.DictReader(f)}
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    stats = {}
    for k in range(1, 6):
        entry = {}
        for policy in ("vi", "heuristic"):
            col = "%s_distance_k%d" % (policy, k)
            values = [float(r[col]) / path_by_id[int(r["id"])] for r in rows
                      if col in r and int(r["id"]) in path_by_id]
            if len(values) >= 2:
                mean = sum(values) / len(values)
                sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))
                entry[policy + "_mean"], entry[policy + "_se"] = mean, sd / math.sqrt(len(values))
        stats[k] = entry
    return stats


def z_score(a_mean, a_se, b_mean, b_se):
    combined = math.sqrt(a_se ** 2 + b_se ** 2)
    return abs(a_mean - b_mean) / combined if combined > 0 else (0.0 if a_mean == b_mean else math.inf)


def compare(args):
    ref = read_reference_table(args.reference_readme)
    ref_instances = dict(parse_runs(args.reference_instances, "--reference-instances"))
    lines = ["| map | robots | policy | ours mean ± s.e. | paper (1000) mean ± s.e. | z | agrees (z <= 3) |"
             + (" authors' samples of the same instances | z |" if ref_instances else ""),
             "|---|---|---|---|---|---|---|" + ("---|---|" if ref_instances else "")]
    agree = total = 0
    for name, folder in parse_runs(args.run):
        ours = read_summary(folder)
        if name not in ref:
            raise SystemExit("summarize_experiment: the reference table has no map '%s' (has %s)"
                             % (name, ", ".join(sorted(ref))))
        same = reference_instance_stats(ref_instances[name], folder) if name in ref_instances else None
        for k in sorted(ours):
            if k not in ref[name]:
                continue
            for policy, label in (("heuristic", "heuristic"), ("vi", "VI")):
                o, r = ours[k], ref[name][k]
                z = z_score(o[policy + "_mean"], o[policy + "_se"], r[policy + "_mean"], r[policy + "_se"])
                ok = z <= 3.0
                agree += ok
                total += 1
                line = "| %s | %d | %s | %.3f ± %.3f | %.3f ± %.3f | %.2f | %s |" % (
                    name, k, label, o[policy + "_mean"], o[policy + "_se"], r[policy + "_mean"],
                    r[policy + "_se"], z, "yes" if ok else "**no**")
                if same is not None:
                    s = same.get(k, {})
                    if policy + "_mean" in s:
                        zs = z_score(o[policy + "_mean"], o[policy + "_se"], s[policy + "_mean"], s[policy + "_se"])
                        line += " %.3f ± %.3f | %.2f |" % (s[policy + "_mean"], s[policy + "_se"], zs)
                    else:
                        line += " - | - |"
                lines.append(line)
    lines.append("")
    lines.append("Agreement within 3 combined standard errors: **%d/%d** cells." % (agree, total))
    emit("\n".join(lines) + "\n", args.out)
    if args.reference_summary_dir:
        for name, rows in ref.items():
            folder = os.path.join(args.reference_summary_dir, name)
            os.makedirs(folder, exist_ok=True)
            with open(os.path.join(folder, "summary.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["robots", "heuristic_mean", "heuristic_se", "vi_mean", "vi_se", "ratio", "p",
                            "heuristic_capped", "vi_capped"])
                for k, r in sorted(rows.items()):
                    w.writerow([k, r["heuristic_mean"], r["heuristic_se"], r["vi_mean"], r["vi_se"],
                                r["ratio"], r["p"], r["heuristic_capped"], r["vi_capped"]])
    print("summarize_experiment: %d/%d cells agree within 3 combined s.e." % (agree, total), file=sys.stderr)
    return 0 if agree >= args.min_agree else 1


def emit(text, out):
    if out:
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        write_atomically(out, text)
    else:
        sys.stdout.write(text)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    t = sub.add_parser("tables", help="Markdown table of runs")
    t.add_argument("--run", action="append", required=True, help="NAME=DIR of an evaluate run")
    t.add_argument("--out", help="Markdown file to write (default: stdout)")
    c = sub.add_parser("compare", help="ours vs the reference README's Experiment-1 table")
    c.add_argument("--reference-readme", required=True)
    c.add_argument("--run", action="append", required=True, help="MAP=DIR (MAP as in the table: map1..)")
    c.add_argument("--reference-instances", action="append", default=[], help="MAP=CSV of the authors")
    c.add_argument("--out", help="Markdown file to write (default: stdout)")
    c.add_argument("--reference-summary-dir", help="write the reference rows as MAP/summary.csv here")
    c.add_argument("--min-agree", type=int, default=0, help="exit 1 when fewer cells agree")
    args = parser.parse_args(argv)
    return tables(args) if args.command == "tables" else compare(args)
