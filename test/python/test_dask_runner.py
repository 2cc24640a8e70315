#!/usr/bin/python3
"""solve_policies --shard I/3 (+ --merge-shards) and scripts/dask_solve_policies.py on a local
Dask cluster on 127.0.0.1 (2 workers, with a shared output folder and with --gather-bytes) give
the same policy files as one solve_policies run, byte for byte outside each file's timing region
(policy_file.h: bytes [128, 152)), and the same index.yaml apart from the recorded solve seconds.

Also scripts/dask_evaluate_fleet.py: evaluate_fleet's instances in ranges on the same cluster,
merged, give the same instances.csv and summary.csv as one evaluate_fleet run with --rollouts.

Small on purpose: the project's fig1 map, its graph from build_graph, five goals, two robots;
the fleet runs on the grid map's committed graph, 7 instances, 30 rollouts per decision.
"""
import os
import re
import subprocess
import sys
import tempfile
import unittest

from multi_robot_guidance.dask_solve_policies import incomplete_index_problem
from multi_robot_guidance.programs import find_program

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUNNER = os.path.join(REPO, "scripts", "dask_solve_policies.py")
FLEET_RUNNER = os.path.join(REPO, "scripts", "dask_evaluate_fleet.py")
TIMING_OFFSET, TIMING_SIZE = 128, 24  # kPolicyTimingOffset, kPolicyTimingSize
GOALS = "0,3,5,8,11"
ROBOTS = "2"


def find_tool(name):
    return find_program(name)


def run(cmd, cwd=None):
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return proc


def policy_files(folder):
    return sorted(n for n in os.listdir(folder) if n.endswith(".policy"))


def without_timing(path):
    with open(path, "rb") as handle:
        data = handle.read()
    return data[:TIMING_OFFSET] + data[TIMING_OFFSET + TIMING_SIZE:]


def index_without_seconds(folder):
    with open(os.path.join(folder, "index.yaml"), "r", encoding="utf-8") as handle:
        text = handle.read()
    return re.sub(r"(?m)^    seconds: .*\n", "", text)


class DaskRunnerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.solve = find_tool("solve_policies")
        cls.build = find_tool("build_graph")
        if cls.solve is None or cls.build is None:
            raise unittest.SkipTest("solve_policies / build_graph not built (no devel folder found)")
        cls.tmp = tempfile.TemporaryDirectory(prefix="test_dask_runner.")
        cls.dir = cls.tmp.name
        cls.map = os.path.join(REPO, "maps", "fig1.yaml")
        cls.graph = os.path.join(cls.dir, "fig1_graph.yaml")
        proc = run([cls.build, "--map", cls.map, "--out", cls.graph])
        if proc.returncode != 0:
            raise RuntimeError("build_graph failed: " + proc.stderr)
        cls.common = ["--map", cls.map, "--graph", cls.graph, "--goals", GOALS, "--max-robots", ROBOTS]
        cls.single = os.path.join(cls.dir, "single")
        proc = run([cls.solve] + cls.common + ["--out", cls.single, "--threads", "1", "--quiet"])
        if proc.returncode != 0:
            raise RuntimeError("single solve_policies run failed: " + proc.stderr)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def assertSameAsSingle(self, folder, allow_parts=False):
        names = policy_files(self.single)
        self.assertEqual(len(names), 5)
        self.assertEqual(policy_files(folder), names)
        for name in names:
            a = without_timing(os.path.join(self.single, name))
            b = without_timing(os.path.join(folder, name))
            self.assertGreater(len(a), 1000)
            self.assertEqual(a, b, f"{folder}/{name} differs from the single run outside the timing region")
        self.assertEqual(index_without_seconds(folder), index_without_seconds(self.single))
        others = sorted(set(os.listdir(folder)) - set(names) - {"index.yaml"})
        if allow_parts:
            others = [n for n in others if not re.match(r"^index\.part-\d+-of-\d+\.yaml$", n)]
        self.assertEqual(others, [], f"unexpected files in {folder}")

    def test_timing_region_is_all_that_differs_between_solves(self):
        # Two separate single runs: their files differ at most in the timing region, and the
        # comparison above is not vacuous (the payload holds the values).
        again = os.path.join(self.dir, "single_again")
        proc = run([self.solve] + self.common + ["--out", again, "--threads", "2", "--quiet"])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertSameAsSingle(again)
        a = without_timing(os.path.join(self.single, "goal_0.policy"))
        b = without_timing(os.path.join(self.single, "goal_3.policy"))
        self.assertNotEqual(a, b)

    def test_three_shards_then_merge(self):
        out = os.path.join(self.dir, "shards")
        for i in range(3):
            proc = run([self.solve] + self.common + ["--out", out, "--shard", f"{i}/3", "--threads", "1", "--quiet"])
            self.assertEqual(proc.returncode, 0, proc.stderr)
        # Until the merge, index.yaml says that the folder is incomplete.
        with open(os.path.join(out, "index.yaml"), "r", encoding="utf-8") as handle:
            self.assertIsNotNone(incomplete_index_problem(handle.read()))
        proc = run([self.solve, "--out", out, "--merge-shards"])
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertSameAsSingle(out, allow_parts=True)

    def runner(self, out, *extra):
        return run([sys.executable, RUNNER] + self.common + ["--out", out, "--local-workers", "2",
                                                             "--solve-policies", self.solve, "--quiet"] + list(extra))

    def test_dask_local_cluster_shared_folder(self):
        out = os.path.join(self.dir, "dask_shared")
        # A stale part of another shard count must not disturb the run.
        os.makedirs(out)
        with open(os.path.join(out, "index.part-0-of-7.yaml"), "w", encoding="utf-8") as handle:
            handle.write("stale\n")
        proc = self.runner(out, "--tasks", "3")
        self.assertEqual(proc.returncode, 0, proc.stderr + proc.stdout)
        self.assertSameAsSingle(out)

    def test_dask_local_cluster_gather_bytes(self):
        out = os.path.join(self.dir, "dask_gather")
        proc = self.runner(out, "--gather-bytes")
        self.assertEqual(proc.returncode, 0, proc.stderr + proc.stdout)
        self.assertSameAsSingle(out)

    def test_bad_command_lines(self):
        proc = run([sys.executable, RUNNER, "--map", self.map, "--graph", self.graph, "--out", self.dir])
        self.assertEqual(proc.returncode, 2)
        self.assertIn("--scheduler", proc.stderr)
        proc = run([sys.executable, RUNNER, "--map", os.path.join(self.dir, "missing.yaml"), "--graph",
                    self.graph, "--out", os.path.join(self.dir, "never"), "--local-workers", "1",
                    "--solve-policies", self.solve])
        self.assertEqual(proc.returncode, 1)
        self.assertIn("missing.yaml does not exist", proc.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "never")))


class DaskFleetRunnerTest(unittest.TestCase):
    def test_sharded_sweep_is_the_single_run(self):
        tool = find_tool("evaluate_fleet")
        if tool is None:
            self.skipTest("evaluate_fleet not built (no devel folder found)")
        with tempfile.TemporaryDirectory(prefix="test_dask_fleet.") as tmp:
            grid = ["--map", os.path.join(REPO, "maps", "grid.yaml"), "--graph",
                    os.path.join(REPO, "maps", "graphs", "grid.yaml")]
            flags = ["--rollouts", "30", "--seed", "4", "--robot-speeds", "0.3,1", "--planners", "single_robot,uct"]
            single = os.path.join(tmp, "single")
            proc = run([tool] + grid + ["--num-instances", "7", "--out-dir", single] + flags)
            self.assertEqual(proc.returncode, 0, proc.stderr)
            out = os.path.join(tmp, "dask")
            proc = run([sys.executable, FLEET_RUNNER] + grid + ["--num-instances", "7", "--out-dir", out,
                                                                 "--local-workers", "2", "--tasks", "3",
                                                                 "--evaluate-fleet", tool, "--keep-shards", "--"]
                       + flags)
            self.assertEqual(proc.returncode, 0, proc.stderr + proc.stdout)
            self.assertIn("7 instances in 3 shards", proc.stdout)
            for name in ("instances.csv", "summary.csv"):
                with open(os.path.join(single, name), "rb") as a, open(os.path.join(out, name), "rb") as b:
                    self.assertEqual(a.read(), b.read(), name)
            self.assertEqual(sorted(os.listdir(os.path.join(out, "shards"))), ["shard-0", "shard-1", "shard-2"])
            # The runner sets the range and the output of each task itself.
            proc = run([sys.executable, FLEET_RUNNER] + grid + ["--out-dir", out, "--local-workers", "1", "--",
                                                                 "--instance-range", "0..3"])
            self.assertEqual(proc.returncode, 2)
            self.assertIn("--instance-range after '--': the runner sets it", proc.stderr)


if __name__ == "__main__":
    try:
        import distributed  # noqa: F401
    except ImportError:
        print("test_dask_runner: python3-distributed is not installed (scripts/install_deps.sh): skipped")
        sys.exit(0)
    unittest.main()
