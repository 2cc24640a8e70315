#!/usr/bin/python3
"""analyze_study on a study database written here (no server): the table's means, standard
errors and counts are those of the normalised distances of the finished walks (practice and
timeouts left out), the t-test is Welch's, the plot and one trajectory picture per participant
are written, the decisions on the study map go to decisions.csv (practice and moves the model
has no probability for left out), and an empty database is refused with nothing written."""
import csv
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np
from scipy import stats

from multi_robot_guidance import human_model as hm
from multi_robot_guidance.study_db import StudyDB

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = [os.path.join("/usr/bin/python3"), os.path.join(REPO, "scripts", "analyze_study.py")]
MAP = os.path.join(REPO, "maps", "fig1.yaml")
GRAPH = os.path.join(REPO, "maps", "graphs", "fig1.yaml")


class AnalyzeStudy(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.db_file = os.path.join(self.tmp, "s.sqlite")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def fill(self):
        db = StudyDB(self.db_file)
        rng = np.random.RandomState(1)
        expected = {}
        for i in range(8):
            pid, policy = "p%d" % i, ("vi", "heuristic")[i % 2]
            for trial in range(0, 4):
                robots = max(1, trial)
                shortest = 10.0 + trial
                ratio = 1.0 + rng.rand() * (0.5 if policy == "vi" else 1.0)
                outcome = "timeout" if (i == 3 and trial == 2) else "goal"
                db.insert("trials", {"pid": pid, "trial": trial, "instance": trial - 1, "map": MAP,
                                     "graph": "g", "policy": policy, "start_node": 0, "start_dir": 0,
                                     "goal": 1, "robots": robots, "shortest": shortest,
                                     "started": 0.0, "ended": 1.0, "outcome": outcome,
                                     "distance": ratio * shortest})
                for seq in range(5):
                    db.insert("samples", {"pid": pid, "trial": trial, "seq": seq, "t": seq * 0.1,
                                          "x": 2.0 + seq, "y": 2.0 + trial, "yaw": 0.0})
                if trial > 0 and outcome == "goal":
                    expected.setdefault((robots, policy), []).append(ratio)
        db.close()
        return expected

    def test_table_plot_and_trajectories(self):
        expected = self.fill()
        out = os.path.join(self.tmp, "out")
        done = subprocess.run(TOOL + ["--db", self.db_file, "--out-dir", out],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(os.path.join(out, "experiment2.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), len(expected))
        for row in rows:
            values = np.array(expected[(int(row["robots"]), row["policy"])])
            self.assertAlmostEqual(float(row["mean_normalised_distance"]), values.mean(), places=5)
            self.assertAlmostEqual(float(row["standard_error"]),
                                   values.std(ddof=1) / math.sqrt(values.size), places=5)
            self.assertEqual(int(row["n"]), values.size)
        self.assertEqual(sum(int(r["n"]) for r in rows), 8 * 3 - 1)  # the timeout is left out
        with open(os.path.join(out, "experiment2.md")) as f:
            text = f.read()
        t, p = stats.ttest_ind(expected[(1, "vi")], expected[(1, "heuristic")], equal_var=False)
        self.assertIn("| %.2f | %.3g |" % (t, p), text.splitlines()[2])
        for name in ["experiment2.png"] + ["trajectories/p%d.png" % i for i in range(8)]:
            with open(os.path.join(out, name), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", name)

    def test_decisions_csv(self):
        graph = hm.load_graph_yaml(GRAPH)
        db = StudyDB(self.db_file)
        rng = np.random.RandomState(2)
        expected = []
        for i, pid in enumerate(("ann", "ben")):
            for trial in (0, 1):
                db.insert("trials", {"pid": pid, "trial": trial, "instance": trial - 1, "map": MAP,
                                     "graph": GRAPH, "policy": "vi", "start_node": 0, "start_dir": 0,
                                     "goal": 5, "robots": 1, "shortest": 10.0, "started": trial + i,
                                     "ended": 1.0, "outcome": "goal", "distance": 12.0})
                node = 0
                for k in range(6):
                    adjacent = graph.adjacent(node)
                    nxt = adjacent[rng.randint(len(adjacent))]
                    point_to = (hm.POINT_NONE, adjacent[0])[k % 2]
                    row = {"pid": pid, "trial": trial, "episode": 1, "t": 100.0 * trial + k,
                           "node": node, "dir": k, "vis_robot": (-1, 3)[k % 2],
                           "point_to": point_to, "robots_left": 1, "goal": 5, "next": nxt}
                    db.insert("decisions", row)
                    if trial > 0:
                        expected.append([pid, node, k, row["vis_robot"], point_to, 5, nxt])
                    node = nxt
                # a jump the controller re-synchronised: left out
                far = next(v for v in range(graph.num_vertices())
                           if v != node and v not in graph.adjacent(node))
                db.insert("decisions", {"pid": pid, "trial": trial, "episode": 1, "t": 100.0 * trial + 7,
                                        "node": node, "dir": 0, "vis_robot": -1, "point_to": -2,
                                        "robots_left": 1, "goal": 5, "next": far})
        db.close()
        out = os.path.join(self.tmp, "out")
        done = subprocess.run(TOOL + ["--db", self.db_file, "--out-dir", out],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("12 decisions in", done.stdout)
        self.assertIn("2 left out", done.stdout)
        with open(os.path.join(out, "decisions.csv")) as f:
            table = list(csv.reader(f))
        self.assertEqual(table[0], ["participant", "node", "dir", "vis_robot", "point_to", "goal", "next"])
        self.assertEqual(table[1:], [[str(v) for v in row] for row in expected])

    def test_no_finished_walk_is_refused(self):
        StudyDB(self.db_file).close()
        out = os.path.join(self.tmp, "out")
        done = subprocess.run(TOOL + ["--db", self.db_file, "--out-dir", out],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(done.returncode, 1)
        self.assertIn("no finished walk", done.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
