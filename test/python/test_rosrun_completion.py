#!/usr/bin/python3
"""What `rosrun multi_robot_guidance <TAB>` offers, as rosbash's completion computes it: the
nodes, tools and scripts, and no test executable, benchmark or rostest check node (those are
built outside devel/lib/<package>, CMakeLists.txt and cmake/core_tests.cmake); and every node
type the rostests name is still found by roslaunch (roslib.packages.find_node)."""
import glob
import os
import subprocess
import unittest
import xml.etree.ElementTree as ET

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PACKAGE = "multi_robot_guidance"
COMPLETION = "/usr/share/bash-completion/completions/rosbash"


def offered():
    script = ('source %s; COMP_WORDS=(rosrun %s ""); COMP_CWORD=2; _roscomplete_exe; '
              'printf "%%s\\n" "${COMPREPLY[@]}"' % (COMPLETION, PACKAGE))
    done = subprocess.run(["bash", "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, timeout=60)
    return set(done.stdout.split())


def is_test_program(name):
    return (name.startswith(("test_", "bench_")) or name.endswith(("_check", "_check.py"))
            or name == "guidance_fixture.py")


@unittest.skipUnless(os.path.isfile(COMPLETION), "rosbash's completion (%s) is not installed" % COMPLETION)
class RosrunCompletion(unittest.TestCase):
    def test_offers_the_nodes_and_tools_only(self):
        names = offered()
        for expected in ("guidance_controller", "policy_solver", "map_publisher", "graph_builder",
                         "simulated_human", "build_graph", "check_graph", "watch_guidance.py"):
            self.assertIn(expected, names, "rosrun %s does not offer %s" % (PACKAGE, expected))
        self.assertEqual(sorted(n for n in names if is_test_program(n)), [],
                         "test programs offered by rosrun completion")


class RostestNodesAreFound(unittest.TestCase):
    def test_every_test_node_type_resolves(self):
        import roslib.packages
        import rospkg
        types = set()
        for path in glob.glob(os.path.join(REPO, "test", "rostest", "*.test")):
            for element in ET.parse(path).getroot().iter():
                if element.tag in ("test", "node") and element.get("pkg") == PACKAGE:
                    types.add(element.get("type"))
        self.assertTrue(types)
        built = set()
        try:
            for t in sorted(types):
                if roslib.packages.find_node(PACKAGE, t):
                    built.add(t)
        except rospkg.ResourceNotFound as e:
            self.skipTest("the package is not on ROS_PACKAGE_PATH (%s)" % e)
        # The C++ check nodes are built by the `tests` target (make test builds it before ctest).
        self.assertEqual(sorted(types - built), [], "node types the rostests name that roslaunch does not find")


if __name__ == "__main__":
    unittest.main()
