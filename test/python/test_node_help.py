#!/usr/bin/python3
"""Every node answers --help (and -h) with its usage and the place of its reference, exits 0 and
starts nothing (no ROS master is running here: a node that tried to start would hang or fail)."""
import os
import re
import subprocess
import unittest

from multi_robot_guidance.programs import require_program

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NODES = ["map_publisher", "graph_builder", "policy_solver", "guidance_controller", "simulated_human",
         "study_server", "rviz_view"]




class NodeHelp(unittest.TestCase):
    def test_every_node_prints_its_usage(self):
        with open(os.path.join(REPO, "docs", "nodes.md")) as f:
            headings = set(re.findall(r"^## (\w+)", f.read(), re.M))
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:9")  # nothing listens there
        for name in NODES:
            for flag in ("--help", "-h"):
                with self.subTest(node=name, flag=flag):
                    done = subprocess.run([require_program(name), flag], stdout=subprocess.PIPE,
                                          stderr=subprocess.PIPE, text=True, timeout=20, env=env)
                    self.assertEqual(done.returncode, 0, done.stderr)
                    self.assertIn("usage: rosrun multi_robot_guidance " + name, done.stdout)
                    self.assertIn("docs/nodes.md#" + name, done.stdout)
            self.assertIn(name, headings, "docs/nodes.md has no section for " + name)


if __name__ == "__main__":
    unittest.main()
