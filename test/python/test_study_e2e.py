#!/usr/bin/python3
"""The browser study end to end (docs/study.md#the-end-to-end-check): scripted participants
walking by the hand-coded human model (study_harness.ModelBot, exp2 preset) through the study
server, each guided by a guidance controller of their own (`vi` from a policy_solver, or
`heuristic`), then analyze_study on the database, compared with `evaluate` on the same instances.

What is compared, per (robots, policy) cell: the mean normalised distance analyze_study reports
(distance walked / shortest path, over the cell's walks) with the expectation of the same walks
under the model: for `vi` the exact expected distance (evaluate --expected-only, vi_expected_kK
/ path_distance), for `heuristic` the mean of REPEATS simulated runs of each instance (evaluate
--policies heuristic on the instance repeated with different ids); the walks' expectation is the
mean of their instances' expectations. They must agree within 3 combined standard errors (the
cell's SE and the simulation's). This holds only if the walker's distance is the graph length
of its node sequence (it walks every edge on the straight line and the server sums the
pose-to-pose segments and adds the straight rest at the goal), which is checked per walk from
the decisions table, and if the server records the decisions the walker took: the decisions
table must equal what every walker perceived and chose (the controller's state after it acted
is what the page showed). The fitted parameters of fit_human_model on analyze_study's
decisions.csv must recover the hand-coded ones (within 3 standard errors, or the hand-coded
value inside the reported interval); skipped, saying why, when fit_human_model is not built.

Seeded: the study's seed, the walkers' seed, evaluate's seed; the walkers' choices depend only
on their seed and on what the (deterministic) controllers show, so a run repeats exactly.
"""
import asyncio
import csv
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_harness as h  # noqa: E402

from multi_robot_guidance.programs import find_program  # noqa: E402

MAP = os.path.join(h.REPO, "maps", "grid.yaml")
GRAPH = os.path.join(h.REPO, "maps", "graphs", "grid.yaml")
MODEL = "exp2"
MAX_ROBOTS = 3
# (start_node, start_dir, goal, robots): two instances per robot count, chosen among 300 random
# ones for light tails under both policies (the longest of 400 simulated runs of each under 220
# m): the exp2 model's walks are heavy-tailed (on the grid map one of 100 heuristic walks with
# one robot is longer than 80 shortest paths), and a walker must walk every metre
INSTANCES = [(43, 5, 28, 1), (48, 1, 13, 1), (38, 0, 27, 3), (18, 0, 6, 3)]
PARTICIPANTS = 32
SPEED = 20.0        # m/s of the walkers
REPEATS = 4000      # simulated heuristic runs per instance
SEED = 7
SHORTEST = 1.0 + 1e-6  # a normalised distance below this: the walk took a shortest path


def run(args, **kwargs):
    done = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kwargs)
    if done.returncode != 0:
        raise AssertionError("%s exited with %d:\n%s" % (" ".join(args), done.returncode, done.stdout[-3000:]))
    return done.stdout


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class StudyEndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        missing = [p for p in ("guidance_controller", "policy_solver", "evaluate")
                   if find_program(p) is None]
        if missing:
            raise unittest.SkipTest("%s not built" % ", ".join(missing))
        cls.tmp = tempfile.mkdtemp()
        cls.ros = h.Ros()
        cls.procs = []
        try:
            cls.expected = cls.evaluate()
            cls.start_solver()
            cls.study_file = h.write_study(
                cls.tmp, name="e2e", seed=SEED, model=MODEL, max_robots=MAX_ROBOTS,
                walking_speed=1.0, time_limit=600, conditions=["vi", "heuristic"],
                map=MAP, graph=GRAPH, policy_solver_ns="/policy_solver",
                practice={"map": os.path.join(h.REPO, "maps", "fig1.yaml"),
                          "graph": os.path.join(h.REPO, "maps", "graphs", "fig1.yaml"),
                          "start_node": 0, "start_dir": 0, "goal": 2, "robots": 0},
                instances=[{"start_node": s, "start_dir": d, "goal": g, "robots": k}
                           for s, d, g, k in INSTANCES])
            cls.graphs = h.load_graphs(cls.study_file)
            cls.models = h.load_models(cls.study_file)
            cls.db = os.path.join(cls.tmp, "e2e.sqlite")
            cls.server = h.Server(cls.ros, cls.study_file, cls.db)
            t0 = time.time()
            cls.bots = [h.ModelBot(cls.server.url, "m%02d" % i, cls.graphs, cls.models, seed=SEED,
                                   speed=SPEED) for i in range(PARTICIPANTS)]

            async def all_bots():
                # enrolled one after the other (so each pid gets the same condition and order
                # every run), then all walking at once
                tasks = []
                for bot in cls.bots:
                    tasks.append(asyncio.ensure_future(bot.run()))
                    await asyncio.wait_for(bot.enrolled.wait(), 30)
                await asyncio.wait_for(asyncio.gather(*tasks), 240)
            asyncio.run(all_bots())
            cls.walk_seconds = time.time() - t0
            time.sleep(1.0)  # the server's last writes are committed within its commit period
            cls.server.stop()
            cls.analysis = os.path.join(cls.tmp, "analysis")
            cls.analyze_output = run([h.PYTHON, os.path.join(h.REPO, "scripts", "analyze_study.py"),
                                      "--db", cls.db, "--out-dir", cls.analysis, "--model", MODEL])
        except BaseException:
            cls.tearDownClass()
            raise

    @classmethod
    def tearDownClass(cls):
        for p in cls.procs:
            p.terminate()
            p.wait(timeout=10)
        if getattr(cls, "server", None) is not None:
            cls.server.stop()
        cls.ros.stop()
        shutil.rmtree(cls.tmp)

    @classmethod
    def evaluate(cls):
        """{instance index: {"vi": (expected normalised distance, SD of a walk, share of
        shortest walks), "heuristic": (mean normalised distance of the runs, SD, share)}}: the
        vi expectation is exact, the SDs and shares are those of the simulated runs."""
        program = find_program("evaluate")
        once = os.path.join(cls.tmp, "instances.csv")
        with open(once, "w") as f:
            f.write("id,start_node,start_dir,goal_node\n")
            for i, (s, d, g, _) in enumerate(INSTANCES):
                f.write("%d,%d,%d,%d\n" % (i, s, d, g))
        common = ["--map", MAP, "--graph", GRAPH, "--model", MODEL, "--max-robots", str(MAX_ROBOTS)]
        run([program] + common + ["--instances", once, "--expected-only",
                                  "--out", os.path.join(cls.tmp, "expected.csv")])
        vi = read_csv(os.path.join(cls.tmp, "expected.csv"))
        repeated = os.path.join(cls.tmp, "repeated.csv")
        with open(repeated, "w") as f:
            f.write("id,start_node,start_dir,goal_node\n")
            for r in range(REPEATS):
                for i, (s, d, g, _) in enumerate(INSTANCES):
                    f.write("%d,%d,%d,%d\n" % (r * len(INSTANCES) + i, s, d, g))
        out = os.path.join(cls.tmp, "heuristic")
        # no distance cap: the walkers have none (the study's time limit is not reached)
        run([program] + common + ["--instances", repeated, "--policies", "vi,heuristic",
                                  "--robots", "1..%d" % MAX_ROBOTS, "--seed", str(SEED),
                                  "--distance-cap", "100000", "--no-plot", "--out-dir", out])
        runs = {}
        for row in read_csv(os.path.join(out, "instances.csv")):
            i = int(row["id"]) % len(INSTANCES)
            k = INSTANCES[i][3]
            for policy in ("vi", "heuristic"):
                runs.setdefault((i, policy), []).append(
                    float(row["%s_distance_k%d" % (policy, k)]) / float(row["path_distance"]))
        expected = {}
        for i, (_, _, _, k) in enumerate(INSTANCES):
            row = next(r for r in vi if int(r["id"]) == i)
            v, u = np.array(runs[(i, "vi")]), np.array(runs[(i, "heuristic")])
            expected[i] = {"vi": (float(row["vi_expected_k%d" % k]) / float(row["path_distance"]),
                                  float(v.std(ddof=1)), float(np.mean(v < SHORTEST))),
                           "heuristic": (float(u.mean()), float(u.std(ddof=1)),
                                         float(np.mean(u < SHORTEST)))}
        return expected

    @classmethod
    def start_solver(cls):
        """policy_solver with the instances' goals (the vi controllers wait for it to be ready)."""
        goals = ",".join(str(g) for g in sorted({i[2] for i in INSTANCES}))
        cls.procs.append(subprocess.Popen(
            [find_program("policy_solver"), "__name:=policy_solver", "_map_file:=" + MAP,
             "_graph_file:=" + GRAPH, "_policy_dir:=" + os.path.join(cls.tmp, "policies"),
             "_model:=" + MODEL, "_max_robots:=%d" % MAX_ROBOTS, "_goals:=" + goals],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=cls.ros.env()))

    def query(self, sql, *params):
        conn = sqlite3.connect(self.db)
        conn.row_factory = sqlite3.Row
        try:
            return [dict(r) for r in conn.execute(sql, params).fetchall()]
        finally:
            conn.close()

    def test_visits_decisions_and_distances(self):
        print("%d model walkers at %.0f m/s: %.1f s" % (PARTICIPANTS, SPEED, self.walk_seconds))
        graph = self.graphs["study"]
        for bot in self.bots:
            with self.subTest(pid=bot.pid):
                self.assertEqual(bot.steps[-1], "end")
                self.assertEqual(bot.unanswered, [], "nodes the server never said the controller acted on")
                recorded = self.query("SELECT trial, node, dir, vis_robot, point_to, goal, next "
                                      "FROM decisions WHERE pid = ? AND trial > 0 ORDER BY trial, t",
                                      bot.pid)
                self.assertEqual([tuple(r.values()) for r in recorded], bot.decisions)
        trials = self.query("SELECT pid, trial, start_node, goal, outcome, distance FROM trials "
                            "WHERE trial > 0")
        self.assertEqual(len(trials), PARTICIPANTS * len(INSTANCES))
        for t in trials:
            self.assertEqual(t["outcome"], "goal", t)
            steps = self.query("SELECT node, next FROM decisions WHERE pid = ? AND trial = ? "
                               "ORDER BY t", t["pid"], t["trial"])
            self.assertEqual(steps[0]["node"], t["start_node"])
            self.assertEqual(steps[-1]["next"], t["goal"])
            length = sum(graph.euclid_dist(s["node"], s["next"]) for s in steps)
            self.assertAlmostEqual(t["distance"], length, delta=1e-6 * length, msg=t)

    def test_means_agree_with_evaluate(self):
        trials = self.query("SELECT instance, robots, policy, distance / shortest AS normalised "
                            "FROM trials WHERE trial > 0")
        cells, shortest = {}, {}
        for t in trials:
            cells.setdefault((t["robots"], t["policy"]), []).append(t["instance"])
            shortest.setdefault((t["robots"], t["policy"]), []).append(t["normalised"] < SHORTEST)
        table = {(int(r["robots"]), r["policy"]): r
                 for r in read_csv(os.path.join(self.analysis, "experiment2.csv"))}
        self.assertEqual(sorted(table), sorted(cells))
        lines = []
        for (k, policy), instances in sorted(cells.items()):
            row = table[(k, policy)]
            mean, se, n = float(row["mean_normalised_distance"]), float(row["standard_error"]), int(row["n"])
            self.assertEqual(n, len(instances))
            counts = np.bincount(instances, minlength=len(INSTANCES))
            # the walks' expectation: each walk's instance's; the SE of the study's mean under
            # the model (the walks' SDs from evaluate's runs: the SE the sample gives misses the
            # rare long walks of a heavy tail), and the SE of evaluate's estimate (0 for vi)
            expect = sum(self.expected[i][policy][0] for i in instances) / n
            model_se = math.sqrt(sum(self.expected[i][policy][1] ** 2 for i in instances)) / n
            eval_se = 0.0 if policy == "vi" else math.sqrt(sum(
                (c * self.expected[i][policy][1]) ** 2 for i, c in enumerate(counts)) / REPEATS) / n
            combined = math.hypot(model_se, eval_se)
            lines.append("%d robots %-9s study %.3f (sample SE %.3f, n %d)  evaluate %.3f  SE %.3f  "
                         "difference %+.2f SE" % (k, policy, mean, se, n, expect, combined,
                                                  (mean - expect) / combined))
            # tail-proof: the share of walks that took a shortest path (binomial under the model)
            share = float(np.mean(shortest[(k, policy)]))
            p = [self.expected[i][policy][2] for i in instances]
            share_expect = sum(p) / n
            share_se = math.sqrt(sum(q * (1 - q) for q in p)) / n
            lines.append("%27s shortest paths %.3f, evaluate %.3f +- %.3f: %+.2f SE"
                         % ("", share, share_expect, share_se,
                            (share - share_expect) / share_se))
            with self.subTest(robots=k, policy=policy):
                self.assertLess(abs(mean - expect), 3 * combined, lines[-2])
                self.assertLess(abs(share - share_expect), 3 * share_se, lines[-1])
        print("\n".join(lines))

    def test_fit_recovers_the_hand_coded_model(self):
        with open(os.path.join(self.analysis, "decisions.csv")) as f:
            decisions = list(csv.reader(f))
        self.assertEqual(decisions[0], ["participant", "node", "dir", "vis_robot", "point_to", "goal", "next"])
        self.assertEqual(len(decisions) - 1, sum(len(b.decisions) for b in self.bots))
        if find_program("fit_human_model") is None:
            self.assertIn("fit_human_model is not built", self.analyze_output)
            self.skipTest("fit_human_model is not built: the fit's recovery of the hand-coded "
                          "parameters is not checked")
        rows = read_csv(os.path.join(self.analysis, "human_model", "human_model.csv"))
        self.assertTrue(rows)
        for r in rows:
            with self.subTest(parameter=r["parameter"]):
                hand, fitted, se = float(r["hand_coded"]), float(r["fitted"]), float(r["standard_error"])
                lower, upper = float(r["lower"]), float(r["upper"])
                print("%s: hand-coded %.4g, fitted %.4g +- %.3g [%.4g, %.4g]"
                      % (r["parameter"], hand, fitted, se, lower, upper))
                recovered = abs(fitted - hand) <= 3 * se
                if r["parameter"] == "visibility_cone":
                    # the likelihood is flat in the cone between the angles the graph has
                    recovered = recovered or lower <= hand <= upper
                self.assertTrue(recovered, r)


if __name__ == "__main__":
    unittest.main()
