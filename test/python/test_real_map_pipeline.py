#!/usr/bin/python3
"""scripts/real_map_pipeline.sh on a map it has no entry for: the project's plan maps/wings.yaml
(a CAD-like plan with a detached wing), with the default preset (slam) and with a parameter
file (the format build_graph --config reads), one robot and a few episodes. The graph covers
both parts, the summary is titled by the map's stem, and a bad preset or file is refused.
The tools come from the devel space on CMAKE_PREFIX_PATH (ctest's env.sh); without them the
tests skip."""
import os
import shutil
import subprocess
import tempfile
import unittest

import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
SCRIPT = os.path.join(REPO, "scripts", "real_map_pipeline.sh")
MAP = os.path.join(REPO, "maps", "wings.yaml")


def tool_dir():
    for entry in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        candidate = os.path.join(entry, "lib", "multi_robot_guidance")
        if entry and all(os.access(os.path.join(candidate, t), os.X_OK)
                         for t in ("build_graph", "check_graph", "solve_policies", "evaluate")):
            return candidate
    return None


@unittest.skipIf(tool_dir() is None, "the tools are not built (no devel space on CMAKE_PREFIX_PATH)")
class RealMapPipeline(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mrg_test_pipeline_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def run_pipeline(self, out, *extra):
        return subprocess.run(["bash", SCRIPT, MAP, out, "--robots", "1", "--episodes", "4",
                               "--threads", "1", "--bin-dir", tool_dir()] + list(extra),
                              capture_output=True, text=True, timeout=300)

    def components(self, graph_path):
        with open(graph_path, encoding="utf-8") as handle:
            vertices = yaml.safe_load(handle)
        parent = {v["id"]: v["id"] for v in vertices}

        def find(a):
            while parent[a] != a:
                a = parent[a]
            return a
        for v in vertices:
            for u in v["edges"]:
                parent[find(u)] = find(v["id"])
        return len({find(v["id"]) for v in vertices})

    def test_default_preset_covers_both_parts_and_titles_by_the_map(self):
        out = os.path.join(self.tmp, "slam")
        result = self.run_pipeline(out)
        self.assertEqual(result.returncode, 0, result.stderr + result.stdout)
        self.assertIn("build_graph --preset slam", result.stdout)
        self.assertEqual(self.components(os.path.join(out, "graph.yaml")), 2)  # building and wing
        with open(os.path.join(out, "check.txt"), encoding="utf-8") as handle:
            check = handle.read()
        self.assertIn("PASS covered: 2/2", check)
        self.assertIn("all rules pass", check)
        with open(os.path.join(out, "episodes", "summary.md"), encoding="utf-8") as handle:
            self.assertIn("wings (exp1)", handle.read())

    def test_a_parameter_file_is_given_to_both_graph_tools(self):
        config = os.path.join(self.tmp, "plan.yaml")
        with open(config, "w", encoding="utf-8") as handle:
            handle.write("# the main building only, as the paper's algorithm does\npreset: paper\n"
                         "merge_distance: 2.0\n")
        out = os.path.join(self.tmp, "paper")
        result = self.run_pipeline(out, "--config", config)
        self.assertEqual(result.returncode, 0, result.stderr + result.stdout)
        self.assertEqual(self.components(os.path.join(out, "graph.yaml")), 1)
        with open(os.path.join(out, "check.txt"), encoding="utf-8") as handle:
            self.assertIn("(preset paper + " + config + ")", handle.read())

    def test_bad_preset_and_missing_file_are_refused(self):
        result = self.run_pipeline(os.path.join(self.tmp, "bad"), "--preset", "slum")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("unknown graph preset 'slum' (paper, slam)", result.stderr)
        result = self.run_pipeline(os.path.join(self.tmp, "none"), "--config", os.path.join(self.tmp, "no.yaml"))
        self.assertEqual(result.returncode, 1)
        self.assertIn("does not exist", result.stderr)


if __name__ == "__main__":
    unittest.main()
