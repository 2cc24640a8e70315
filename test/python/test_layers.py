#!/usr/bin/python3
"""The core's layers: each folder of include/multi_robot_guidance/ and src/ includes only its own
layer and the layers below it, the core includes nothing of ROS, and OpenCV appears in the
public headers of the picture-drawing code only.

A newcomer checks the rule with `/usr/bin/python3 test/python/test_layers.py` (no build needed);
ctest runs it as python_test_layers."""
import os
import re
import unittest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
INCLUDE = os.path.join(REPO, "include", "multi_robot_guidance")
SRC = os.path.join(REPO, "src")
CORE_CMAKE = os.path.join(SRC, "CMakeLists.txt")

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
# Headers that draw pictures (and so may show cv::Mat in their interface).
OPENCV_PUBLIC_ALLOWED = {"topology/stage_images.h"}
ROS_PREFIXES = ("ros/", "std_msgs/", "geometry_msgs/", "nav_msgs/", "visualization_msgs/",
                "tf2", "actionlib", "multi_robot_guidance/GetPolicy", "rosbag/")


def core_layers():
    """The layer order, read from src/CMakeLists.txt (set(MRG_CORE_LAYERS ...)), lowest first."""
    with open(CORE_CMAKE) as f:
        match = re.search(r"set\(MRG_CORE_LAYERS ([^)$]+)\)", f.read())
    if not match:
        raise AssertionError("%s has no set(MRG_CORE_LAYERS ...) line" % CORE_CMAKE)
    return match.group(1).split()


def core_files():
    """(layer, path relative to the repository) of every core header and source."""
    for layer in core_layers():
        for top in (INCLUDE, SRC):
            folder = os.path.join(top, layer)
            if not os.path.isdir(folder):
                continue
            for name in sorted(os.listdir(folder)):
                if name.endswith((".h", ".cpp")):
                    yield layer, os.path.relpath(os.path.join(folder, name), REPO)


def includes(path):
    with open(os.path.join(REPO, path)) as f:
        return INCLUDE_RE.findall(f.read())


def violations(extra_files=()):
    """Every include that breaks a rule, as readable lines. extra_files: (layer, path, text)
    checked as if they were in the tree (the test of the checker itself)."""
    layers = core_layers()
    rank = {name: i for i, name in enumerate(layers)}
    found = []
    checked = [(layer, path, includes(path)) for layer, path in core_files()]
    checked += [(layer, path, INCLUDE_RE.findall(text)) for layer, path, text in extra_files]
    for layer, path, file_includes in checked:
        for inc in file_includes:
            if inc.startswith("multi_robot_guidance/"):
                parts = inc.split("/")
                target = parts[1] if len(parts) > 2 else None
                if target not in rank:
                    found.append("%s includes %s, which is in no layer (%s)"
                                 % (path, inc, ", ".join(layers)))
                elif rank[target] > rank[layer]:
                    found.append("%s (layer %s) includes %s from the higher layer %s"
                                 % (path, layer, inc, target))
            elif inc.startswith(ROS_PREFIXES):
                found.append("%s includes the ROS header %s; the core has no ROS" % (path, inc))
            elif (inc.startswith("opencv2/") and path.endswith(".h")
                  and os.path.relpath(os.path.join(REPO, path), INCLUDE) not in
                  OPENCV_PUBLIC_ALLOWED):
                found.append("%s puts OpenCV (%s) in a public header of a layer that draws no "
                             "pictures" % (path, inc))
    return found


class LayerRules(unittest.TestCase):
    def test_every_core_folder_is_a_layer(self):
        layers = set(core_layers())
        for top in (INCLUDE, SRC):
            for name in os.listdir(top):
                if os.path.isdir(os.path.join(top, name)) and name not in ("tools",
                                                                           "multi_robot_guidance"):
                    self.assertIn(name, layers, "%s/%s is not listed in MRG_CORE_LAYERS of %s"
                                  % (os.path.relpath(top, REPO), name,
                                     os.path.relpath(CORE_CMAKE, REPO)))
        self.assertEqual([], [n for n in os.listdir(INCLUDE) if n.endswith(".h")],
                         "headers outside the layer folders")

    def test_no_include_reaches_up_or_out(self):
        self.assertEqual([], violations())

    def test_the_checker_sees_an_upward_include(self):
        # The rule is only worth something if it can fail: a graph header including guidance.
        layers = core_layers()
        self.assertLess(layers.index("graph"), layers.index("guidance"))
        probe = ("graph", "include/multi_robot_guidance/graph/zz_layer_probe.h",
                 '#include "multi_robot_guidance/guidance/policy.h"\n#include <ros/ros.h>\n'
                 '#include <opencv2/core.hpp>\n')
        found = violations([probe])
        self.assertTrue(any("zz_layer_probe.h (layer graph) includes" in v for v in found), found)
        self.assertTrue(any("ROS header ros/ros.h" in v for v in found), found)
        self.assertTrue(any("puts OpenCV (opencv2/core.hpp)" in v for v in found), found)


if __name__ == "__main__":
    unittest.main()
