#!/usr/bin/python3
"""fit_human_model end to end, and its fitted_model.yaml as --model of solve_policies and evaluate
(issue 10, "Analysis": a human model learned from people as a model preset).

Decisions drawn at random on the fig1 map (uniform over the adjacent nodes, so the fitted model
is far from exp2) are fitted; the fitted parameter file must then give solve_policies and
evaluate another model than exp2 (index, hashes, expected distances), with the flags still
overriding it, and bad files must be named. Runs the built tools (devel lib folder, found through
CMAKE_PREFIX_PATH as test_tool_inputs.py does); skipped when they are not built."""
import csv
import os
import random
import shutil
import subprocess
import tempfile
import unittest

import yaml

from test_tool_inputs import find_tool

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
MAP = os.path.join(ROOT, "maps", "fig1.yaml")
GRAPH = os.path.join(ROOT, "maps", "graphs", "fig1.yaml")
MODEL_FIELDS = ["visibility_cone", "robot_follow_probability", "gaussian_variance", "gaussian_share",
                "visibility_range", "allow_place_at_current", "goal_attracts", "unknown_blocks_sight"]


TOOLS = {name: find_tool(name) for name in ("fit_human_model", "solve_policies", "evaluate")}


def run(*args):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=300)


@unittest.skipIf(None in TOOLS.values(), "the tools are not built (no devel space on CMAKE_PREFIX_PATH)")
class FitHumanModelTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="mrg_test_fit_human_model_")
        with open(GRAPH) as f:
            vertices = {v["id"]: sorted(v.get("edges", [])) for v in yaml.safe_load(f)}
        rng = random.Random(4)
        rows = []
        nodes = [v for v in vertices if vertices[v]]
        while len(rows) < 400:
            node, goal = rng.choice(nodes), rng.choice(list(vertices))
            if goal == node:
                continue
            adj = vertices[node]
            point_to = rng.choice(adj) if rng.random() < 0.3 else -2
            rows.append(["p%d" % (len(rows) % 6), node, rng.randrange(16), -1, point_to, goal,
                         rng.choice(adj)])
        far = next(v for v in vertices if v != nodes[0] and v not in vertices[nodes[0]])
        rows.append(["p0", nodes[0], 0, -1, -2, far, far])  # next not adjacent: skipped
        cls.decisions = os.path.join(cls.dir, "decisions.csv")
        with open(cls.decisions, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["goal", "participant", "node", "dir", "vis_robot", "point_to", "next", "t"])
            for r in rows:
                writer.writerow([r[5], r[0], r[1], r[2], r[3], r[4], r[6], 0.5])
        cls.out = os.path.join(cls.dir, "fit")
        cls.fit = run(TOOLS["fit_human_model"], "--map", MAP, "--graph", GRAPH, "--decisions", cls.decisions,
                      "--model", "exp2", "--out-dir", cls.out)
        cls.fitted = os.path.join(cls.out, "fitted_model.yaml")
        cls.instances = os.path.join(cls.dir, "instances.csv")
        with open(cls.instances, "w") as f:
            f.write("id,start_node,start_dir,goal_node\n0,0,0,5\n1,3,8,10\n2,12,4,1\n")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, True)

    def test_fit_writes_the_report_the_table_and_the_model(self):
        self.assertEqual(self.fit.returncode, 0, self.fit.stderr)
        self.assertIn("decisions.csv:402: next", self.fit.stderr)
        with open(os.path.join(self.out, "human_model.csv")) as f:
            table = list(csv.DictReader(f))
        self.assertEqual([r["parameter"] for r in table],
                         ["robot_follow_probability", "gaussian_variance", "gaussian_share", "visibility_cone"])
        share = next(r for r in table if r["parameter"] == "gaussian_share")
        self.assertEqual(float(share["hand_coded"]), 0.9)
        self.assertLess(float(share["fitted"]), 0.5)  # the decisions ignore the direction
        with open(self.fitted) as f:
            model = yaml.safe_load(f)
        self.assertEqual(model["preset"], "exp2")
        self.assertEqual(sorted(model), sorted(MODEL_FIELDS + ["preset"]))
        self.assertEqual(float(model["gaussian_share"]), float(share["fitted"]))
        self.assertEqual(model["visibility_range"], 30)  # not fitted: as given by exp2
        with open(os.path.join(self.out, "human_model.md")) as f:
            report = f.read()
        self.assertIn("- used: 400", report)
        self.assertIn("- skipped (not a decision of the model on this graph): 1", report)
        self.assertIn("Cross-validated by participant", report)
        self.assertIn("| all | | 400 |", report)

    def solve(self, name, *model_args):
        out = os.path.join(self.dir, name)
        r = run(TOOLS["solve_policies"], "--map", MAP, "--graph", GRAPH, "--max-robots", 1, "--goals", "5",
                "--out", out, "--quiet", *model_args)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "index.yaml")) as f:
            return yaml.safe_load(f)

    def test_solve_policies_takes_the_fitted_model(self):
        self.assertEqual(self.fit.returncode, 0, self.fit.stderr)
        fitted, exp2 = self.solve("fitted", "--model", self.fitted), self.solve("exp2", "--model", "exp2")
        with open(self.fitted) as f:
            model = yaml.safe_load(f)
        self.assertNotEqual(fitted["model_hash"], exp2["model_hash"])
        for field in MODEL_FIELDS:  # both as YAML reads them (the same shortest decimals)
            self.assertEqual(fitted["model_params"][field], model[field], field)
        self.assertNotEqual(fitted["model_params"]["gaussian_share"], exp2["model_params"]["gaussian_share"])
        self.assertEqual(fitted["model_params"]["visibility_range"], exp2["model_params"]["visibility_range"])
        # A flag still overrides the file's field.
        flagged = self.solve("flagged", "--model", self.fitted, "--gaussian-share", "0.5")
        self.assertEqual(float(flagged["model_params"]["gaussian_share"]), 0.5)

    def test_evaluate_takes_the_fitted_model(self):
        self.assertEqual(self.fit.returncode, 0, self.fit.stderr)
        values = {}
        for name, model in (("fitted", self.fitted), ("exp2", "exp2")):
            out = os.path.join(self.dir, "expected_%s.csv" % name)
            r = run(TOOLS["evaluate"], "--map", MAP, "--graph", GRAPH, "--instances", self.instances,
                    "--expected-only", "--max-robots", 1, "--model", model, "--out", out, "--threads", 1)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out) as f:
                values[name] = [float(row["vi_expected_k1"]) for row in csv.DictReader(f)]
        self.assertEqual(len(values["fitted"]), 3)
        self.assertNotEqual(values["fitted"], values["exp2"])

    def test_bad_model_files_and_names_are_refused(self):
        bad = os.path.join(self.dir, "bad_model.yaml")
        with open(bad, "w") as f:
            f.write("preset: exp2\ngaussian_shar: 0.5\n")
        r = run(TOOLS["solve_policies"], "--map", MAP, "--graph", GRAPH, "--out", os.path.join(self.dir, "bad"),
                "--model", bad)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn(bad + ": unknown parameter 'gaussian_shar'", r.stderr)
        r = run(TOOLS["evaluate"], "--map", MAP, "--graph", GRAPH, "--instances", self.instances, "--expected-only",
                "--out", os.path.join(self.dir, "x.csv"), "--model", "no_such_model")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("model preset 'no_such_model' is unknown (expected exp1, exp2 or a model parameter file)",
                      r.stderr)

    def test_malformed_decisions_are_named_with_the_line(self):
        bad = os.path.join(self.dir, "bad_decisions.csv")
        with open(bad, "w") as f:
            f.write("participant,node,dir,vis_robot,point_to,goal,next\np,0,zero,-1,-2,5,1\n")
        r = run(TOOLS["fit_human_model"], "--map", MAP, "--graph", GRAPH, "--decisions", bad,
                "--out-dir", os.path.join(self.dir, "bad_fit"))
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn(bad + ":2: 'dir' is not an integer: 'zero'", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "bad_fit")))


if __name__ == "__main__":
    unittest.main()
