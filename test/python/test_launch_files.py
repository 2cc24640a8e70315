#!/usr/bin/python3
"""The launch files as a user meets them: each lists its arguments with `roslaunch --ros-args`
(every argument has a default, so none fails for want of one), takes rviz:=true (rviz_view,
fitted to its map), shares the defaults of the arguments it has in common with the others, and
the graph they default to is the one build_graph makes of the map they default to."""
import filecmp
import glob
import os
import subprocess
import tempfile
import unittest

from multi_robot_guidance.programs import require_program
import xml.etree.ElementTree as ET

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
LAUNCH = sorted(glob.glob(os.path.join(REPO, "launch", "*.launch")))




class LaunchFiles(unittest.TestCase):
    def test_every_launch_file_lists_its_arguments(self):
        self.assertTrue(LAUNCH)
        for path in LAUNCH:
            with self.subTest(launch=os.path.basename(path)):
                done = subprocess.run(["roslaunch", "--ros-args", path], stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True, timeout=60)
                self.assertEqual(done.returncode, 0, done.stdout)
                self.assertNotIn("is not defined", done.stdout)

    def test_every_launch_file_takes_rviz_true(self):
        for path in LAUNCH:
            name = os.path.basename(path)
            root = ET.parse(path).getroot()
            args = {a.get("name"): a.get("default") for a in root.iter("arg")}
            self.assertEqual(args.get("rviz"), "false", "%s has no rviz argument" % name)
            # rviz runs through rviz_view (its view fitted to the launch file's map), once
            views = [n for n in root.iter("node") if n.get("if") == "$(arg rviz)"]
            self.assertEqual(len(views), 1, name)
            self.assertEqual(views[0].get("type"), "rviz_view", name)
            self.assertIn("--map $(arg map)", views[0].get("args"), name)

    # The only defaults that differ on purpose, with the reason.
    OWN_DEFAULTS = {
        ("study.launch", "model"): "the study runs Experiment 2's model settings (exp2)",
        ("study.launch", "policy_dir"): "the exp2 policies in a folder of their own",
    }

    def test_launch_files_share_their_defaults(self):
        # An argument that several launch files have (map, graph, model, policy_dir, ...) has
        # one default everywhere, so that one file's defaults describe them all.
        defaults = {}
        for path in LAUNCH:
            for a in ET.parse(path).getroot().iter("arg"):
                if (os.path.basename(path), a.get("name")) in self.OWN_DEFAULTS:
                    continue
                if a.get("default") is not None:
                    defaults.setdefault(a.get("name"), {})[os.path.basename(path)] = a.get("default")
        self.assertIn("map", defaults)
        self.assertEqual(len(defaults["map"]), len(LAUNCH), "a launch file has no map argument")
        for name, by_file in sorted(defaults.items()):
            with self.subTest(arg=name):
                self.assertEqual(len(set(by_file.values())), 1,
                                 "launch argument %s has different defaults: %s" % (name, by_file))

    def test_the_default_graph_is_build_graphs_graph_of_the_default_map(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "grid_graph.yaml")
            subprocess.run([require_program("build_graph"), "--map", os.path.join(REPO, "maps", "grid.yaml"),
                            "--out", out], check=True, stdout=subprocess.DEVNULL)
            self.assertTrue(filecmp.cmp(out, os.path.join(REPO, "maps", "graphs", "grid.yaml"), shallow=False),
                            "maps/graphs/grid.yaml is not what build_graph makes of maps/grid.yaml "
                            "(regenerate it with build_graph --map maps/grid.yaml --out maps/graphs/grid.yaml)")


if __name__ == "__main__":
    unittest.main()
