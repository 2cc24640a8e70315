#!/usr/bin/python3
"""The Python human model (multi_robot_guidance.human_model) on a small hand-made graph.

Graph (metres):      3 (0,2)   2 (2,2)
                         |    /
          4 (-2,0) ---- 0 (0,0) ---- 1 (2,0) ---- 5 (4,0)
Map: 8 m x 4 m at 0.1 m, free but for a wall at x in [0.9, 1.1), y in [1.2, 3), which hides 5 from 3.

The expected probabilities are the paper's formulas evaluated by hand:
  Case 2 weights w = exp(-d^2 / 0.2) for angle differences d; p = 0.9 w / sum(w) + 0.1 / 4.
  e.g. heading east: d = 0 (E), pi/4 (NE), pi/2 (N), pi (W) ->
  w = 1, 0.0457573, 4.3785e-6, 3.7e-22 -> p(E) = 0.9 / 1.0457617 + 0.025 = 0.885611.
  Case 1: 0.01 / 4 each, +0.495 to the node towards the robot, +0.495 to the arrow's node.
If the C++ tool `print_motion` is built (devel lib folder, or MRG_PRINT_MOTION), the Python
distributions are also compared with the C++ ones for every state of that graph.
"""
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

from multi_robot_guidance import human_model as hm
from multi_robot_guidance import reference
from multi_robot_guidance.programs import find_program

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))

E, NE, N, W = 1, 2, 3, 4


def small_graph():
    g = hm.Graph([(0, 0), (2, 0), (2, 2), (0, 2), (-2, 0), (4, 0)])
    for a, b in [(0, 1), (0, 2), (0, 3), (0, 4), (1, 5)]:
        g.add_edge(a, b)
    return g


def small_grid():
    width, height, res = 80, 40, 0.1
    cells = np.zeros((height, width), dtype=np.int8)
    # world x = -3 + (cx + 0.5) * 0.1, y = -1 + (cy + 0.5) * 0.1
    for cx in range(width):
        x = -3 + (cx + 0.5) * res
        if 0.9 <= x < 1.1:
            for cy in range(height):
                y = -1 + (cy + 0.5) * res
                if y >= 1.2:
                    cells[cy, cx] = hm.CELL_OCCUPIED
    return hm.GridMap(cells, res, -3.0, -1.0)


def model(params=None):
    g = small_graph()
    return hm.HumanModel(g, hm.visibility_table(g, small_grid()), params)


def as_dict(dist):
    return {node: p for node, p in dist}


class Directions(unittest.TestCase):
    def test_bins(self):
        self.assertEqual(hm.discretize_angle(0.0), 0)
        self.assertEqual(hm.discretize_angle(math.pi / 2), 4)
        self.assertEqual(hm.discretize_angle(-math.pi / 2), 12)
        self.assertEqual(hm.discretize_angle(math.pi / 16 - 1e-9), 0)
        self.assertEqual(hm.discretize_angle(math.pi / 16 + 1e-9), 1)
        self.assertEqual(hm.discretize_angle(-math.pi / 16 + 1e-9), 0)
        self.assertAlmostEqual(hm.abs_angle_diff(0.1, 2 * math.pi - 0.1), 0.2)


class Visibility(unittest.TestCase):
    def test_wall_hides_5_from_3_only(self):
        m = model()
        self.assertFalse(m.visible[3, 5])
        self.assertFalse(m.visible[3, 2])   # along y = 2 through the wall
        self.assertTrue(m.visible[0, 5])
        self.assertTrue(m.visible[3, 1])    # passes x = 1 at y = 1, below the wall
        self.assertTrue(m.visible[4, 4])
        self.assertEqual(m.visible_nodes(3), [0, 1, 3, 4])

    def test_range_is_strict(self):
        g = small_graph()
        vis = hm.visibility_table(g, small_grid(), max_range=4.0)
        self.assertFalse(vis[0, 5])   # exactly 4 m: not < 4
        self.assertTrue(vis[1, 5])

    def test_unknown_cells(self):
        grid = small_grid()
        grid.cells[10, 40] = hm.CELL_UNKNOWN   # x = 1.05, y = 0.05: on the line 0 -> 5
        self.assertFalse(hm.is_visible(grid, (0, 0), (4, 0)))
        self.assertTrue(hm.is_visible(grid, (0, 0), (4, 0), unknown_blocks=False))
        self.assertFalse(hm.is_visible(grid, (0, 0), (9, 0)))  # leaves the map


class Case2(unittest.TestCase):
    def test_heading_east_no_robot(self):
        p = as_dict(model().motion(0, 0, hm.NO_VERTEX, hm.POINT_NONE))
        self.assertAlmostEqual(p[E], 0.8856109819216558, places=12)
        self.assertAlmostEqual(p[NE], 0.06438524310863471, places=12)
        self.assertAlmostEqual(p[N], 0.025003774969709583, places=12)
        self.assertAlmostEqual(p[W], 0.025, places=12)
        self.assertAlmostEqual(sum(p.values()), 1.0, places=12)

    def test_arrow_overrides_heading(self):
        # a robot at 0 points north; heading east: expDir = pi/2
        p = as_dict(model().motion(0, 0, hm.NO_VERTEX, N))
        self.assertAlmostEqual(p[N], 0.8856073721808093, places=12)
        self.assertAlmostEqual(p[NE], 0.06438507791143902, places=12)
        self.assertAlmostEqual(p[E], 0.025003774953875877, places=12)
        self.assertAlmostEqual(p[W], 0.025003774953875877, places=12)

    def test_robot_behind_is_outside_cone(self):
        # heading west (bin 8), robot at 5 (east): outside +-pi/3, so Case 2 along the heading
        p = as_dict(model().motion(0, 8, 5, hm.POINT_NONE))
        self.assertAlmostEqual(p[W], 0.9249960522714799, places=12)
        self.assertAlmostEqual(p[N], 0.02500394772772767, places=12)
        self.assertAlmostEqual(p[E], 0.025, places=12)

    def test_single_neighbour(self):
        self.assertEqual(model().motion(5, 0, hm.NO_VERTEX, hm.POINT_NONE), [(1, 1.0)])


class Case1(unittest.TestCase):
    def test_robot_ahead_no_arrow(self):
        p = as_dict(model().motion(0, 0, 5, hm.POINT_NONE))
        self.assertAlmostEqual(p[E], 0.0025 + 0.99, places=14)
        for v in (NE, N, W):
            self.assertAlmostEqual(p[v], 0.0025, places=14)

    def test_robot_ahead_and_arrow_elsewhere_split(self):
        p = as_dict(model().motion(0, 0, 5, N))
        self.assertAlmostEqual(p[E], 0.4975, places=14)
        self.assertAlmostEqual(p[N], 0.4975, places=14)
        self.assertAlmostEqual(p[NE], 0.0025, places=14)

    def test_cone_from_heading_bin_centre(self):
        # heading NE (bin 2, pi/4) still sees the robot at 5 (angle 0, difference pi/4 < pi/3);
        # heading N (bin 4) does not (pi/2).
        self.assertAlmostEqual(as_dict(model().motion(0, 2, 5, hm.POINT_NONE))[E], 0.9925, places=14)
        self.assertLess(as_dict(model().motion(0, 4, 5, hm.POINT_NONE))[E], 0.1)

    def test_goal_attracts_only_when_enabled(self):
        plain = as_dict(model().motion(0, 0, hm.NO_VERTEX, hm.POINT_NONE, goal=5))
        self.assertAlmostEqual(plain[E], 0.8856109819216558, places=12)
        attracted = as_dict(model(hm.ModelParams(goal_attracts=True)).motion(
            0, 0, hm.NO_VERTEX, hm.POINT_NONE, goal=5))
        self.assertAlmostEqual(attracted[E], 0.9925, places=14)
        # a robot visible but outside the cone (at 4, west, heading NE) does not hide the goal
        # inside the cone (5, east, pi/4 from NE)
        both = as_dict(model(hm.ModelParams(goal_attracts=True)).motion(0, 2, 4, hm.POINT_NONE, goal=5))
        self.assertAlmostEqual(both[E], 0.9925, places=14)
        # the goal outside the cone does not attract (heading W)
        behind = as_dict(model(hm.ModelParams(goal_attracts=True)).motion(
            0, 8, hm.NO_VERTEX, hm.POINT_NONE, goal=5))
        self.assertAlmostEqual(behind[W], 0.9249960522714799, places=12)

    def test_bad_inputs(self):
        with self.assertRaises(hm.ModelError):
            model().motion(0, 0, hm.NO_VERTEX, hm.POINT_UNASSIGNED)
        with self.assertRaises(hm.ModelError):
            model().motion(0, 0, hm.NO_VERTEX, 5)  # 5 is not adjacent to 0


class Algorithm1(unittest.TestCase):
    def test_transitions(self):
        m = model()
        s = hm.State(0, 0, 5, hm.POINT_NONE, 2)
        self.assertEqual(m.move_to(s, 1), hm.State(1, 0, 5, hm.POINT_NONE, 2))   # still visible
        self.assertEqual(m.move_to(s, 3), hm.State(3, 4, hm.NO_VERTEX, hm.POINT_NONE, 2))  # hidden
        self.assertEqual(m.move_to(hm.State(1, 0, 5, hm.POINT_NONE, 1), 5),
                         hm.State(5, 0, hm.NO_VERTEX, hm.POINT_UNASSIGNED, 1))  # reached it
        # the direction is the one walked (cur -> next), not Alg. 1's reversed arguments
        self.assertEqual(m.move_to(hm.State(1, 0, hm.NO_VERTEX, 0, 0), 0).cur_dir, 8)
        self.assertEqual(m.move_to(hm.State(0, 0, hm.NO_VERTEX, 0, 0), 2).cur_dir, 2)


class Sampling(unittest.TestCase):
    def test_frequencies_follow_the_distribution(self):
        rng = hm.make_rng(3)
        dist = [(7, 0.2), (8, 0.0), (9, 0.8)]
        n = 20000
        counts = {7: 0, 8: 0, 9: 0}
        for _ in range(n):
            counts[hm.sample(dist, rng)] += 1
        self.assertEqual(counts[8], 0)
        self.assertAlmostEqual(counts[7] / n, 0.2, delta=0.015)


class Perception(unittest.TestCase):
    def test_arrow_here_and_latest_visible_robot(self):
        m = model()
        warnings = []
        # (robot node, arrow's node, placement order): 3 cannot see 5 or 2 (the wall)
        self.assertEqual(hm.perceive(m, 0, [], warnings.append), (hm.NO_VERTEX, hm.POINT_NONE))
        self.assertEqual(hm.perceive(m, 0, [(0, 1, 1), (5, -1, 2), (3, -1, 3)]), (3, 1))
        self.assertEqual(hm.perceive(m, 0, [(3, -1, 3), (5, -1, 4)]), (5, hm.POINT_NONE))
        self.assertEqual(hm.perceive(m, 3, [(5, -1, 4), (2, -1, 5), (1, -1, 1)]), (1, hm.POINT_NONE))
        # a robot here without an arrow is none; one pointing to a node not adjacent is warned about
        self.assertEqual(hm.perceive(m, 0, [(0, -1, 1)], warnings.append), (hm.NO_VERTEX, hm.POINT_NONE))
        self.assertEqual(warnings, [])
        self.assertEqual(hm.perceive(m, 0, [(0, 5, 1)], warnings.append), (hm.NO_VERTEX, hm.POINT_NONE))
        self.assertEqual(warnings, ["the robot at 0 points to 5, not adjacent; ignored"])


class Files(unittest.TestCase):
    def test_graph_and_pgm_map_round_trip(self):
        with tempfile.TemporaryDirectory() as d:
            graph_path = os.path.join(d, "g.yaml")
            with open(graph_path, "w") as f:
                f.write("- {id: 0, x: 0.5, y: 0.5, edges: [1]}\n- {id: 1, x: 1.5, y: 0.5, edges: [0]}\n")
            g = hm.load_graph_yaml(graph_path)
            self.assertEqual(g.adjacent(0), [1])
            self.assertEqual(g.positions[1], (1.5, 0.5))
            # 3 x 2 image: top row free, free, occupied; bottom row unknown, free, free
            with open(os.path.join(d, "m.pgm"), "wb") as f:
                f.write(b"P5\n# comment\n3 2\n255\n" + bytes([254, 254, 0, 205, 254, 254]))
            yaml_path = os.path.join(d, "m.yaml")
            with open(yaml_path, "w") as f:
                f.write("image: m.pgm\nresolution: 1.0\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
            grid = hm.load_map_yaml(yaml_path)
            # row 0 of cells is the bottom image row
            self.assertEqual(grid.cells.tolist(), [[-1, 0, 0], [0, 0, 100]])
            with open(graph_path, "w") as f:
                f.write("- {id: 0, x: 0, y: 0, edges: [4]}\n")
            with self.assertRaises(hm.ModelError) as ctx:
                hm.load_graph_yaml(graph_path)
            self.assertIn("unknown id 4", str(ctx.exception))
        with self.assertRaises(hm.ModelError):
            hm.load_graph_yaml("/nonexistent/graph.yaml")


def find_print_motion():
    return find_program("print_motion", env_var="MRG_PRINT_MOTION")


def assert_agrees(test, print_motion_output, model, goal, places, label=""):
    """Asserts that every probability print_motion printed (lines cur_node,cur_dir,vis_robot,
    point_to,next,probability) is the Python model's; returns how many were compared."""
    compared, cache = 0, {}
    for line in print_motion_output.splitlines():
        if not line or line.startswith("#") or line.startswith("cur_node"):
            continue
        cur, cur_dir, vis, point, nxt, prob = line.split(",")
        key = (cur, cur_dir, vis, point)
        if key not in cache:  # one state has a line per adjacent node
            cache[key] = as_dict(model.motion(int(cur), int(cur_dir), int(vis), int(point), goal=goal))
        test.assertAlmostEqual(cache[key][int(nxt)], float(prob), places=places, msg=label + line)
        compared += 1
    return compared


class AgreesWithCpp(unittest.TestCase):
    def test_every_state_of_the_small_graph(self):
        tool = find_print_motion()
        if tool is None:
            self.skipTest("the C++ print_motion tool is not built")
        with tempfile.TemporaryDirectory() as d:
            g = small_graph()
            graph_path = os.path.join(d, "g.yaml")
            with open(graph_path, "w") as f:
                for v in range(g.num_vertices()):
                    x, y = g.positions[v]
                    f.write("- {id: %d, x: %r, y: %r, edges: %s}\n" % (v, x, y, g.adjacent(v)))
            grid = small_grid()
            image = np.where(grid.cells == 0, 254, np.where(grid.cells == 100, 0, 205)).astype(np.uint8)
            with open(os.path.join(d, "m.pgm"), "wb") as f:
                f.write(b"P5\n%d %d\n255\n" % (grid.width, grid.height) + image[::-1, :].tobytes())
            map_path = os.path.join(d, "m.yaml")
            with open(map_path, "w") as f:
                f.write("image: m.pgm\nresolution: 0.1\norigin: [-3.0, -1.0, 0.0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
            for preset in ("exp1", "exp2"):
                out = subprocess.run([tool, "--map", map_path, "--graph", graph_path, "--goal", "5",
                                      "--model", preset], capture_output=True, text=True, check=True)
                params = hm.ModelParams.preset(preset)
                m = hm.HumanModel(g, hm.visibility_table(g, grid, params.visibility_range,
                                                         params.unknown_blocks_sight), params)
                self.assertGreater(assert_agrees(self, out.stdout, m, goal=5, places=9), 100)


class ModelFile(unittest.TestCase):
    """A model parameter file (`--model FILE` of the C++ tools, `~model` of simulated_human)."""

    def write(self, d, text):
        path = os.path.join(d, "model.yaml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_fields_over_the_preset(self):
        with tempfile.TemporaryDirectory() as d:
            path = self.write(d, "preset: exp2\nrobot_follow_probability: 0.8\n"
                                 "gaussian_variance: 0.3\nvisibility_range: inf\ngoal_attracts: false\n")
            p = hm.ModelParams.from_option(path)
            self.assertEqual(p.robot_follow_probability, 0.8)
            self.assertEqual(p.gaussian_variance, 0.3)
            self.assertEqual(p.visibility_range, math.inf)
            self.assertFalse(p.goal_attracts)
            self.assertFalse(p.allow_place_at_current)  # from exp2
            self.assertEqual(hm.ModelParams.from_option("exp2").visibility_range, 30.0)

    def test_bad_files_name_the_file_and_field(self):
        with tempfile.TemporaryDirectory() as d:
            for text, words in (("preset: exp9\n", "preset"),
                                ("preset: exp1\nrobot_follow: 0.5\n", "robot_follow"),
                                ("gaussian_share: high\n", "gaussian_share"),
                                ("goal_attracts: 3\n", "goal_attracts"),
                                ("- 1\n", "mapping")):
                path = self.write(d, text)
                with self.assertRaises(hm.ModelError) as raised:
                    hm.ModelParams.from_option(path)
                self.assertIn(path, str(raised.exception))
                self.assertIn(words, str(raised.exception))
        with self.assertRaises(hm.ModelError):
            hm.ModelParams.from_option("no_such_preset_or_file")

    def test_the_cpp_tools_read_it_alike(self):
        tool = find_print_motion()
        if tool is None:
            self.skipTest("the C++ print_motion tool is not built")
        repo = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
        map_path = os.path.join(repo, "maps", "fig1.yaml")
        graph_path = os.path.join(repo, "maps", "graphs", "fig1.yaml")
        with tempfile.TemporaryDirectory() as d:
            path = self.write(d, "preset: exp2\nrobot_follow_probability: 0.7\n"
                                 "gaussian_variance: 0.4\ngaussian_share: 0.6\nvisibility_cone: 0.9\n")
            out = subprocess.run([tool, "--map", map_path, "--graph", graph_path, "--goal", "5",
                                  "--model", path], capture_output=True, text=True, check=True)
            m = hm.HumanModel.from_files(graph_path, map_path, hm.ModelParams.from_option(path))
            self.assertGreater(assert_agrees(self, out.stdout, m, goal=5, places=6), 100)


REFERENCE = reference.reference_dir()


class AgreesWithCppOnReferenceMap(unittest.TestCase):
    """The paper's map 3 and the authors' graph (read from the reference folder, never copied)."""

    def test_map3_every_wait_state(self):
        tool = find_print_motion()
        if tool is None:
            self.skipTest("the C++ print_motion tool is not built")
        map_path = os.path.join(REFERENCE, "maps", "map3.yaml")
        graph_path = os.path.join(REFERENCE, "graphs", "map3.yaml")
        if not (os.path.exists(map_path) and os.path.exists(graph_path)):
            self.skipTest(reference.missing(map_path if not os.path.exists(map_path) else graph_path))
        graph = hm.load_graph_yaml(graph_path)
        grid = hm.load_map_yaml(map_path)
        for preset, goal in (("exp1", 14), ("exp2", 43)):
            params = hm.ModelParams.preset(preset)
            m = hm.HumanModel(graph, hm.visibility_table(graph, grid, params.visibility_range,
                                                         params.unknown_blocks_sight), params)
            out = subprocess.run([tool, "--map", map_path, "--graph", graph_path, "--goal", str(goal),
                                  "--model", preset], capture_output=True, text=True, check=True)
            self.assertGreater(assert_agrees(self, out.stdout, m, goal, places=9, label=preset + ": "),
                               10000)


if __name__ == "__main__":
    unittest.main()
