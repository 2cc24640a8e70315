#!/usr/bin/python3
"""The built `evaluate` tool on hostile instance files: numbers it must not make up.

- A goal that cannot be reached from the start: --expected-only (and the simulation) refuse the
  instance with exit 1 naming the instance file and the instance id, and write nothing; the
  value floor (500 m) is never printed as an expected distance, nor path_distance=inf.
- A node id beyond 32 bits (4294967297 was read as node 1): exit 1 naming the file, the line
  and the column.

The tool is found like test_human_model.py finds print_motion: MRG_EVALUATE, else
lib/multi_robot_guidance/evaluate under a CMAKE_PREFIX_PATH entry (the devel space under ctest);
the tests are skipped when it is not built.

Map: 8 m x 4 m at 0.1 m, all free. Graph: 0 (0,0) - 1 (2,0) - 2 (4,0), and 3 (2,2) with no edge.
"""
import os
import subprocess
import tempfile
import unittest

from multi_robot_guidance.programs import find_program

HEADER = "id,start_node,start_dir,goal_node\n"


def find_evaluate():
    return find_program("evaluate", env_var="MRG_EVALUATE")


def write_inputs(d):
    width, height = 80, 40
    with open(os.path.join(d, "map.pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (width, height) + bytes([254]) * (width * height))
    with open(os.path.join(d, "map.yaml"), "w") as f:
        f.write("image: map.pgm\nresolution: 0.1\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    with open(os.path.join(d, "graph.yaml"), "w") as f:
        f.write("- {id: 0, x: 0, y: 0, edges: [1]}\n- {id: 1, x: 2, y: 0, edges: [0, 2]}\n"
                "- {id: 2, x: 4, y: 0, edges: [1]}\n- {id: 3, x: 2, y: 2, edges: []}\n")


class EvaluateRefusesMadeUpNumbers(unittest.TestCase):
    def setUp(self):
        self.tool = find_evaluate()
        if self.tool is None:
            self.skipTest("the C++ evaluate tool is not built")
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        write_inputs(self.dir)

    def tearDown(self):
        self.tmp.cleanup()

    def evaluate(self, instances_text, *extra):
        instances = os.path.join(self.dir, "instances.csv")
        with open(instances, "w") as f:
            f.write(instances_text)
        out = os.path.join(self.dir, "expected.csv")
        args = [self.tool, "--map", os.path.join(self.dir, "map.yaml"),
                "--graph", os.path.join(self.dir, "graph.yaml"), "--instances", instances,
                "--max-robots", "1", "--threads", "1"] + list(extra)
        if "--out-dir" not in extra:
            args += ["--expected-only", "--out", out]
        done = subprocess.run(args, capture_output=True, text=True, timeout=300)
        return done, instances, out

    def test_expected_only_reachable_rows_are_distances(self):
        done, _, out = self.evaluate(HEADER + "0,0,0,2\n1,2,8,0\n")
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(out) as f:
            rows = f.read().splitlines()
        self.assertEqual(len(rows), 3)
        for row in rows[1:]:
            self.assertNotIn("inf", row)
            self.assertNotIn("500.0000", row)
            self.assertEqual(row.split(",")[4], "4.0000")

    def test_expected_only_refuses_an_unreachable_goal(self):
        done, instances, out = self.evaluate(HEADER + "0,0,0,2\n7,0,0,3\n")
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn(instances + ": instance 7 (start_node 0, goal_node 3): the goal cannot be reached",
                      done.stderr)
        self.assertFalse(os.path.exists(out), "nothing is written for a refused instance file")

    def test_simulation_refuses_an_unreachable_goal_naming_the_file(self):
        out_dir = os.path.join(self.dir, "sim")
        done, instances, _ = self.evaluate(HEADER + "3,3,0,1\n", "--out-dir", out_dir, "--no-plot")
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn(instances + ": instance 3 (start_node 3, goal_node 1): the goal cannot be reached",
                      done.stderr)

    def test_a_node_id_beyond_32_bits_is_not_cut(self):
        done, instances, out = self.evaluate(HEADER + "0,4294967297,0,2\n")
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn(instances + ":2: column 2 ('start_node'): node 4294967297 is not a vertex of the graph",
                      done.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
