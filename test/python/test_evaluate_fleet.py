#!/usr/bin/python3
"""evaluate_fleet (the fleet domain's batch experiment) on the project's grid map: the output
files and their columns, one row per (instance, planner, robot speed, utility weight), paired
instances, the same results for the same seed on any --jobs with --rollouts, shards
(--instance-range) merged (--merge) into the same bytes as a single run, refusals of bad command
lines and bad shards naming the flag or file, scripts/plot_fleet.py drawing its summary, and the
committed open-spaces graph being what build_graph makes of its map.

Runs the built tool (devel lib folder, found through CMAKE_PREFIX_PATH as test_tool_inputs.py
finds the tools); skipped when it is not built."""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from test_tool_inputs import find_tool  # the tools of the devel space on CMAKE_PREFIX_PATH

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
MAP = os.path.join(REPO, "maps", "grid.yaml")
GRAPH = os.path.join(REPO, "maps", "graphs", "grid.yaml")
TIMEOUT = 120
COLUMNS = ["instance", "planner", "robot_speed", "utility_weight", "start_node", "goal_node", "time",
           "utility_loss", "reward", "distance", "normalised_time", "capped"]


class EvaluateFleet(unittest.TestCase):
    def setUp(self):
        self.tool = find_tool("evaluate_fleet")
        if self.tool is None:
            self.skipTest("the C++ tool evaluate_fleet is not built")
        self.dir = tempfile.mkdtemp(prefix="mrg_test_evaluate_fleet_")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def run_tool(self, *args):
        return subprocess.run([self.tool, "--map", MAP, "--graph", GRAPH] + list(args), capture_output=True,
                              text=True, timeout=TIMEOUT)

    def rows(self, out_dir, name="instances.csv"):
        with open(os.path.join(out_dir, name), newline="") as f:
            return list(csv.DictReader(f))

    def test_outputs_paired_and_reproducible(self):
        outs = []
        for jobs in ("1", "2"):
            out = os.path.join(self.dir, "jobs" + jobs)
            result = self.run_tool("--out-dir", out, "--num-instances", "6", "--rollouts", "40", "--seed", "3",
                                   "--robot-speeds", "0.5,1", "--utility-weights", "0,1", "--jobs", jobs)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("left", result.stderr)  # progress with the time left
            outs.append(out)
        rows = self.rows(outs[0])
        self.assertEqual(list(rows[0].keys()), COLUMNS)
        self.assertEqual(len(rows), 6 * 3 * 2 * 2)
        # Paired: every planner and setting runs the same six (start, goal) pairs.
        pairs = {}
        for row in rows:
            pairs.setdefault((row["planner"], row["robot_speed"], row["utility_weight"]), []).append(
                (row["instance"], row["start_node"], row["goal_node"]))
        self.assertEqual(len(set(map(tuple, pairs.values()))), 1)
        # SingleRobot leads from the start: normalised time = 1 m/s / robot speed.
        for row in rows:
            if row["planner"] == "single_robot":
                self.assertAlmostEqual(float(row["normalised_time"]), 1.0 / float(row["robot_speed"]), places=3)
        # The same seed gives the same table on any number of jobs.
        with open(os.path.join(outs[0], "instances.csv")) as a, open(os.path.join(outs[1], "instances.csv")) as b:
            self.assertEqual(a.read(), b.read())
        summary = self.rows(outs[0], "summary.csv")
        self.assertEqual(len(summary), 3 * 2 * 2)
        self.assertEqual({r["paired_p"] == "" for r in summary if r["planner"] == "single_robot"}, {True})
        with open(os.path.join(outs[0], "summary.md")) as f:
            self.assertIn("| 0.5 | 1 | uct | 6 |", f.read())
        plot = os.path.join(self.dir, "fleet.png")
        env = dict(os.environ, PYTHONPATH=os.path.join(REPO, "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
        result = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "plot_fleet.py"), "--summary", outs[0],
                                 "--out", plot], capture_output=True, text=True, timeout=TIMEOUT, env=env)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(plot, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        # Several summaries are drawn together; a setting in two of them is refused.
        result = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "plot_fleet.py"), "--summary", outs[0],
                                 "--summary", outs[1], "--out", plot], capture_output=True, text=True,
                                timeout=TIMEOUT, env=env)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("single_robot at robot speed 0.5, utility weight 0 is also in", result.stderr)

    def read(self, path):
        with open(path, "rb") as f:
            return f.read()

    def test_shards_merge_into_the_single_run(self):
        common = ["--num-instances", "7", "--rollouts", "30", "--seed", "5", "--robot-speeds", "0.3,1",
                  "--utility-weights", "0,1"]
        single = os.path.join(self.dir, "single")
        result = self.run_tool("--out-dir", single, *common)
        self.assertEqual(result.returncode, 0, result.stderr)
        shards = []
        for first, last in ((4, 6), (0, 1), (2, 3)):  # any order of the shards
            out = os.path.join(self.dir, "shard%d" % first)
            result = self.run_tool("--out-dir", out, "--instance-range", "%d..%d" % (first, last), *common)
            self.assertEqual(result.returncode, 0, result.stderr)
            rows = self.rows(out)
            self.assertEqual({int(r["instance"]) for r in rows}, set(range(first, last + 1)))
            shards.append(out)
        merged = os.path.join(self.dir, "merged")
        result = self.run_tool("--out-dir", merged, "--merge", ",".join(shards), *common)
        self.assertEqual(result.returncode, 0, result.stderr)
        for name in ("instances.csv", "summary.csv"):
            self.assertEqual(self.read(os.path.join(merged, name)), self.read(os.path.join(single, name)), name)
        self.assertEqual(len(self.rows(merged)), 7 * 3 * 2 * 2)
        # A shard's rows are the single run's rows of its instances.
        single_rows = [r for r in self.rows(single) if 4 <= int(r["instance"]) <= 6]
        self.assertEqual(self.rows(shards[0]), single_rows)
        # Missing, repeated and foreign rows are refused, naming what is wrong; nothing written.
        bad = os.path.join(self.dir, "bad")
        for dirs, extra, message in [
            (shards[:2], [], "no shard has instance 2 of single_robot at robot speed 0.3, utility weight 0"),
            (shards + shards[:1], [], "instance 4 of single_robot at robot speed 0.3, utility weight 0 is also in"),
            (shards, ["--planners", "uct"], "single_robot at robot speed 0.3, utility weight 0 is not a setting"),
        ]:
            result = self.run_tool("--out-dir", bad, "--merge", ",".join(dirs), *(common + extra))
            self.assertEqual(result.returncode, 1, result.stderr)
            self.assertIn(message, result.stderr)
            self.assertFalse(os.path.exists(os.path.join(bad, "instances.csv")))
        with open(os.path.join(shards[1], "instances.csv"), "a") as f:
            f.write("1,uct,0.3,0,3,4,1.0,2.0,oops,1,1,0\n")
        result = self.run_tool("--out-dir", bad, "--merge", ",".join(shards), *common)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn("instances.csv: line 26: column 9 is not a number", result.stderr)

    def test_committed_open_spaces_graph_is_build_graphs(self):
        build = find_tool("build_graph")
        if build is None:
            self.skipTest("build_graph is not built")
        out = os.path.join(self.dir, "open_spaces.yaml")
        subprocess.run([build, "--map", os.path.join(REPO, "maps", "open_spaces.yaml"), "--out", out], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=TIMEOUT)
        self.assertEqual(self.read(out), self.read(os.path.join(REPO, "maps", "graphs", "open_spaces.yaml")),
                         "maps/graphs/open_spaces.yaml is not what build_graph makes of maps/open_spaces.yaml "
                         "(regenerate it with build_graph --map maps/open_spaces.yaml --out maps/graphs/open_spaces.yaml)")

    def test_bad_command_lines_are_refused(self):
        out = os.path.join(self.dir, "out")
        cases = [
            (["--budget-factor", "1", "--rollouts", "10"], "either --budget-factor or --rollouts"),
            (["--planners", "single_robot,vi"], "--planners: unknown planner 'vi'"),
            (["--robot-speeds", "0.5,fast"], "--robot-speeds: 'fast' is not a number"),
            (["--robot-speeds", "0"], "--robot-speeds: '0' is not a number in"),
            (["--utility-weights", "-1"], "--utility-weights"),
            (["--num-instances", "0"], "--num-instances: must be at least 1"),
            (["--robots", "3", "--home-bases", "0,1"], "--home-bases lists 2"),
            (["--home-bases", "0,4900"], "--home-bases: 4900 is not a vertex"),
            (["--robots", "5000"], "--robots 5000"),
            (["--preset", "aamas2017"], "--preset: fleet preset 'aamas2017' is unknown"),
            (["--person-speed", "-1"], "person_speed"),
            (["--robot-speed", "1"], "unknown option '--robot-speed'"),
            (["--threads", "0"], "--threads: must be 1..256"),
            (["--instance-range", "1..5"], "--instance-range: instance 5 but --num-instances is 2"),
            (["--instance-range", "1-2"], "--instance-range: '1-2' is not a range A..B"),
            (["--instance-range", "1..0"], "with 0 <= A <= B"),
            (["--instance-range", "0..1", "--merge", out], "either --merge or --instance-range"),
        ]
        for extra, message in cases:
            result = self.run_tool("--out-dir", out, "--num-instances", "2", *extra)
            self.assertEqual(result.returncode, 2, (extra, result.stderr))
            self.assertIn(message, result.stderr, extra)
            self.assertFalse(os.path.exists(os.path.join(out, "instances.csv")), extra)
        result = subprocess.run([self.tool, "--graph", GRAPH, "--out-dir", out], capture_output=True, text=True,
                                timeout=TIMEOUT)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--map is required", result.stderr)
        # An output that is an input is refused before anything is written.
        with open(GRAPH, "rb") as f:
            graph = f.read()
        result = self.run_tool("--out-dir", GRAPH)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("is the same file as --graph", result.stderr)
        with open(GRAPH, "rb") as f:
            self.assertEqual(f.read(), graph)
        help_text = subprocess.run([self.tool, "--help"], capture_output=True, text=True, timeout=TIMEOUT)
        self.assertEqual(help_text.returncode, 0)
        self.assertIn("--budget-factor F", help_text.stdout)
        self.assertIn("--heading-variance", help_text.stdout)


if __name__ == "__main__":
    unittest.main()
