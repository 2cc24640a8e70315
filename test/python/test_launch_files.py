#!/usr/bin/python3
"""The launch files as a user meets them: each lists its arguments with `roslaunch --ros-args`
(every argument has a default, so none fails for want of one), the ones that show something
take rviz:=true, and the graph they default to is the one build_graph makes of the map they
default to."""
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
SHOWS_SOMETHING = {"graph_builder.launch", "guidance.launch", "guidance_episode.launch", "fleet.launch"}




class LaunchFiles(unittest.TestCase):
    def test_every_launch_file_lists_its_arguments(self):
        self.assertTrue(LAUNCH)
        for path in LAUNCH:
            with self.subTest(launch=os.path.basename(path)):
                done = subprocess.run(["roslaunch", "--ros-args", path], stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True, timeout=60)
                self.assertEqual(done.returncode, 0, done.stdout)
                self.assertNotIn("is not defined", done.stdout)

    def test_views_take_rviz_true(self):
        for path in LAUNCH:
            name = os.path.basename(path)
            if name not in SHOWS_SOMETHING:
                continue
            args = {a.get("name"): a.get("default") for a in ET.parse(path).getroot().iter("arg")}
            self.assertEqual(args.get("rviz"), "false", "%s has no rviz argument" % name)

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
