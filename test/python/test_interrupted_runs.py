#!/usr/bin/python3
"""Interrupted and repeated runs of the tools (issue "Hostile input and faults"), killed for real:

- solve_policies killed by SIGKILL half way through a map's goals leaves an index.yaml that says it
  is incomplete, never the index of the earlier run beside new policy files; the next run
  completes the folder;
- solve_policies killed (SIGXFSZ, RLIMIT_FSIZE) in the middle of writing a policy file leaves a
  `.goal_N.policy.tmp.PID.RAND` temporary, which the next run removes (and nothing else);
- build_graph --images killed in the middle of writing the pictures leaves the old set whole, and
  a normal run replaces the old set whole.

Runs the built tools on the project's maps (found as test_dask_runner.py finds them); skipped
when they are not built.
"""
import os
import re
import resource
import shutil
import signal
import subprocess
import tempfile
import unittest

from multi_robot_guidance.dask_solve_policies import incomplete_index_problem
from multi_robot_guidance.programs import find_program

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TEMPORARY = re.compile(r"^\.(.+)\.tmp\.(\d+)\.[A-Za-z0-9_]+$")  # util/atomic_file.h
TIMEOUT = 120


def limited(file_size):
    """preexec_fn: files may grow to `file_size` bytes (beyond it the process gets SIGXFSZ, which
    kills it); no core files."""
    def apply():
        resource.setrlimit(resource.RLIMIT_FSIZE, (file_size, file_size))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return apply


def read(path, mode="r"):
    with open(path, mode) as handle:
        return handle.read()


def temporaries(folder):
    return sorted(n for n in os.listdir(folder) if TEMPORARY.match(n))


class InterruptedRunsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        missing = [name for name in ("solve_policies", "build_graph") if find_program(name) is None]
        if missing:
            raise unittest.SkipTest(" / ".join(missing) + " not built (no devel folder found)")
        cls.solve, cls.build = find_program("solve_policies"), find_program("build_graph")

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="mrg_test_interrupted_runs_")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def graph_of(self, name):
        graph = os.path.join(self.dir, name + "_graph.yaml")
        proc = subprocess.run([self.build, "--map", os.path.join(REPO, "maps", name + ".yaml"), "--out", graph],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=TIMEOUT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        return graph

    def solve_args(self, name, out, *extra):
        return [self.solve, "--map", os.path.join(REPO, "maps", name + ".yaml"), "--graph",
                os.path.join(self.dir, name + "_graph.yaml"), "--out", out, "--threads", "1"] + list(extra)

    def assert_complete(self, out, max_robots, goals):
        index = read(os.path.join(out, "index.yaml"))
        self.assertIsNone(incomplete_index_problem(index))
        self.assertIn(f"\nmax_robots: {max_robots}\n", index)
        self.assertEqual(index.count("  - goal: "), goals)
        self.assertEqual([n for n in temporaries(out) if ".policy." in n or ".index" in n], [])

    def test_solve_policies_killed_half_way_leaves_no_stale_index(self):
        # open_spaces: 55 goals, about 1 s on one thread.
        self.graph_of("open_spaces")
        out = os.path.join(self.dir, "policies")
        proc = subprocess.run(self.solve_args("open_spaces", out, "--max-robots", "4", "--quiet"),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=TIMEOUT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assert_complete(out, 4, 55)
        # Again for 5 robots, killed (SIGKILL) once two goals are done (53 to go: the kill comes
        # long before the end even on a loaded machine).
        run = subprocess.Popen(self.solve_args("open_spaces", out, "--max-robots", "5"), stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
        done = 0
        for line in run.stdout:
            done += line.startswith("goal ")
            if done == 2:
                run.send_signal(signal.SIGKILL)
                break
        run.stdout.close()
        self.assertEqual(run.wait(timeout=TIMEOUT), -signal.SIGKILL, "solve_policies ended before the kill")
        index = read(os.path.join(out, "index.yaml"))
        why = incomplete_index_problem(index)
        self.assertIsNotNone(why, "after the kill index.yaml is the old run's (max_robots 4):\n" + index[:400])
        self.assertIn("has not finished", why)
        self.assertNotIn("policies:", index)
        # The next run reuses the files the killed one finished and completes the folder.
        proc = subprocess.run(self.solve_args("open_spaces", out), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, timeout=TIMEOUT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertGreaterEqual(len(re.findall(r"(?m)^goal \d+ .*: reused ", proc.stdout)), 2, proc.stdout)
        self.assert_complete(out, 5, 55)

    def test_temporary_of_a_write_killed_half_way_is_removed_by_the_next_run(self):
        self.graph_of("fig1")
        out = os.path.join(self.dir, "policies")
        os.makedirs(out)
        # Names that only look like a temporary of the solver's files are a user's: they stay.
        dead = subprocess.Popen(["true"])
        dead.wait()  # a process that has ended: its temporaries would be abandoned ones
        keep = ["goal_1.policy.tmp", ".goal_1.policy.tmp.notes", f".my_notes.tmp.{dead.pid}.2", "goal_1.policy.bak"]
        for name in keep:
            with open(os.path.join(out, name), "w", encoding="utf-8") as handle:
                handle.write("user's\n")
        args = self.solve_args("fig1", out)
        # A policy file of fig1 (5 robots) is 287 kB: the kill comes in the middle of the first.
        proc = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=TIMEOUT,
                              preexec_fn=limited(64 * 1024))
        self.assertEqual(proc.returncode, -signal.SIGXFSZ, proc.stderr)
        left = [n for n in temporaries(out) if n not in keep]
        self.assertEqual(len(left), 1, os.listdir(out))
        self.assertRegex(left[0], r"^\.goal_\d+\.policy\.tmp\.\d+\.\d+$")
        proc = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=TIMEOUT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assert_complete(out, 5, 19)
        self.assertEqual(sorted(set(os.listdir(out)) - {f"goal_{g}.policy" for g in range(19)} - {"index.yaml"}),
                         sorted(keep))

    def test_build_graph_killed_while_writing_the_pictures_leaves_the_old_set(self):
        fig1 = os.path.join(REPO, "maps", "fig1.yaml")
        reference = os.path.join(self.dir, "reference")
        proc = subprocess.run([self.build, "--map", fig1, "--out", os.path.join(self.dir, "g0.yaml"),
                               "--images", reference], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, timeout=TIMEOUT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        names = sorted(os.listdir(reference))
        self.assertEqual(len(names), 9)
        new = {n: read(os.path.join(reference, n), "rb") for n in names}
        # A file-size limit that lets the first pictures through and kills the run in the middle
        # of the first one that is larger than all before it.
        sizes = [len(new[n]) for n in names]
        cut = next(i for i in range(1, len(sizes)) if sizes[i] > max(sizes[:i]))
        limit = max(sizes[:cut])
        # The old set: every name, and 00_preprocessing.png, which the new set (fig1 is not
        # preprocessed) does not have.
        stages = os.path.join(self.dir, "stages")
        os.makedirs(stages)
        old = {n: b"old " + n.encode() for n in names + ["00_preprocessing.png"]}
        for name, data in old.items():
            with open(os.path.join(stages, name), "wb") as handle:
                handle.write(data)
        graph = os.path.join(self.dir, "g.yaml")
        args = [self.build, "--map", fig1, "--out", graph, "--images", stages]
        proc = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=TIMEOUT,
                              preexec_fn=limited(limit))
        self.assertEqual(proc.returncode, -signal.SIGXFSZ, proc.stdout + proc.stderr)
        self.assertTrue(os.path.isfile(graph))  # written before the pictures
        now = {n: read(os.path.join(stages, n), "rb") for n in os.listdir(stages)}
        mixed = sorted(n for n in now if now[n] == new.get(n))
        self.assertEqual(mixed, [], "the killed run left new pictures among the old ones")
        self.assertEqual(now, old)
        # A normal run: exactly the new set, and no temporary folder or file left anywhere.
        proc = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=TIMEOUT)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual({n: read(os.path.join(stages, n), "rb") for n in os.listdir(stages)}, new)
        self.assertEqual(temporaries(self.dir), [])

    def test_build_graph_refuses_a_picture_folder_holding_other_files(self):
        # The folder is replaced whole: one holding a file of the user's is refused, untouched.
        stages = os.path.join(self.dir, "mine")
        os.makedirs(stages)
        with open(os.path.join(stages, "notes.txt"), "w", encoding="utf-8") as handle:
            handle.write("mine\n")
        graph = os.path.join(self.dir, "g.yaml")
        proc = subprocess.run([self.build, "--map", os.path.join(REPO, "maps", "fig1.yaml"), "--out", graph,
                               "--images", stages], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              timeout=TIMEOUT)
        self.assertEqual(proc.returncode, 1)
        self.assertIn(stages + ": holds notes.txt, which is not a stage picture", proc.stderr)
        self.assertEqual(os.listdir(stages), ["notes.txt"])
        self.assertFalse(os.path.exists(graph))


if __name__ == "__main__":
    unittest.main()
