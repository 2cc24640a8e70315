#!/usr/bin/python3
"""The project's maps: regenerated from their descriptions they are byte-identical to the
committed files, and each has the free space its geometry says it should have."""
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np
import scipy.ndimage as ndimage
import yaml

from multi_robot_guidance.pgm import read_pgm

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MAPS = os.path.join(REPO, "maps")
SCRIPTS = os.path.join(REPO, "scripts")
PYTHON = "/usr/bin/python3"

CELL_AREA = 0.05 * 0.05


# (clean map, noisy copy, seed) as committed: make_noisy_map.py maps/CLEAN.yaml maps/NOISY.yaml --seed N
NOISY = [("grid", "noisy_grid", 1), ("open_spaces", "noisy_open_spaces", 2)]


def grid_free_area():
    """46.8 m square, 0.4 m walls, 36 blocks of 5.1 m."""
    return 46.0 * 46.0 - 36 * 5.1 * 5.1


def disc_strip_area(r, half_width):
    """Area of a disc of radius r inside a strip |x| <= half_width through its centre."""
    a = half_width
    return 2.0 * (a * math.sqrt(r * r - a * a) + r * r * math.asin(a / r))


# name -> (width, height in cells, expected free area in m^2, tolerance in m^2)
EXPECTED = {
    "grid": (936, 936, grid_free_area(), 0.01),
    # 21 barricades, each filling a 2.2 m x 5.1 m corridor segment.
    "barricades": (936, 936, grid_free_area() - 21 * 2.2 * 5.1, 0.01),
    # + the square hall (4 blocks), + the wide hall (2 blocks) less its 6 m x 0.4 m round-ended
    # wall, + the rotunda: its 12.4 m square lost its corridors (12.4^2 - 4 blocks) and gained
    # the disc of 4.6 m joined with the corridor cross.
    "open_spaces": (936, 936,
                    grid_free_area() + 4 * 5.1 ** 2 + 2 * 5.1 ** 2 - (6 * 0.4 + math.pi * 0.2 ** 2)
                    - (12.4 ** 2 - 4 * 5.1 ** 2)
                    + (math.pi * 4.6 ** 2 + (2 * 2.2 * 12.4 - 2.2 ** 2)
                       - (2 * disc_strip_area(4.6, 1.1) - 2.2 ** 2)),
                    1.0),
    # 28.8 m x 17.6 m inside the walls, three solid blocks, three rooms (0.3 m walls, 1.4 m doors).
    "fig1": (592, 368,
             28.8 * 17.6 - 2 * 4.45 * 5.0 - 4.45 * 6.0
             - 2 * (4.45 * 5.0 - 3.85 * 4.4 - 1.4 * 0.3) - (4.45 * 6.0 - 3.85 * 5.4 - 1.4 * 0.3),
             0.01),
}


# Floor plans as a CAD export shows them, drawn for the builder's free-part rules: a white
# outside up to the image border and parts the plan does not join, so neither connected nor
# walled all round. name -> (width, height, free area in m^2, tolerance).
PLANS = {
    # 40 m x 26 m, less the main building's walls (outline 22 m, 0.3 m; a wall at y = 12 and one
    # at x = 13 above it, each with a 1.4 m door; a 3 m closet of 0.2 m walls) and the wing's
    # (outline 10 m x 12 m, 0.3 m; a wall at x = 33 with a 1.4 m door).
    "wings": (800, 520,
              40 * 26 - (22 * 22 - 21.4 ** 2) - (21.4 * 0.3 - 1.4 * 0.3) - (11.55 * 0.3 - 1.4 * 0.3)
              - (3 * 3 - 2.6 * 2.6) - (10 * 12 - 9.4 * 11.4) - (11.4 * 0.3 - 1.4 * 0.3),
              0.01),
}


def load_pixels(yaml_path):
    with open(yaml_path, "r", encoding="utf-8") as handle:
        meta = yaml.safe_load(handle)
    return meta, read_pgm(os.path.join(os.path.dirname(yaml_path), meta["image"]))


def read_bytes(path):
    with open(path, "rb") as handle:
        return handle.read()


class DrawnMaps(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mrg_test_maps_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def draw(self, description, output):
        return subprocess.run([PYTHON, os.path.join(SCRIPTS, "draw_map.py"), description, output],
                              capture_output=True, text=True)

    def test_regenerated_maps_are_byte_identical(self):
        for name in list(EXPECTED) + list(PLANS):
            with self.subTest(map=name):
                out = os.path.join(self.tmp, name + ".yaml")
                result = self.draw(os.path.join(MAPS, "descriptions", name + ".txt"), out)
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertEqual(read_bytes(out), read_bytes(os.path.join(MAPS, name + ".yaml")))
                self.assertEqual(read_bytes(os.path.join(self.tmp, name + ".pgm")),
                                 read_bytes(os.path.join(MAPS, name + ".pgm")))
        leftovers = [f for f in os.listdir(self.tmp) if f.startswith(".")]
        self.assertEqual(leftovers, [], "temporary files left behind")

    def test_free_space_has_the_expected_size_and_is_connected(self):
        for name, (width, height, area, tolerance) in EXPECTED.items():
            with self.subTest(map=name):
                meta, pixels = load_pixels(os.path.join(MAPS, name + ".yaml"))
                self.assertEqual(meta["resolution"], 0.05)
                self.assertEqual(pixels.shape, (height, width))
                self.assertTrue(set(np.unique(pixels)) <= {0, 254}, "only walls and free space")
                free = pixels == 254
                self.assertAlmostEqual(free.sum() * CELL_AREA, area, delta=tolerance)
                _, components = ndimage.label(free)  # 4-connected
                self.assertEqual(components, 1, "all free space is reachable")
                # The outer walls are closed: every border pixel is a wall.
                self.assertTrue((pixels[0] == 0).all() and (pixels[-1] == 0).all())
                self.assertTrue((pixels[:, 0] == 0).all() and (pixels[:, -1] == 0).all())

    def test_plans_have_the_expected_free_area_and_a_white_outside(self):
        for name, (width, height, area, tolerance) in PLANS.items():
            with self.subTest(map=name):
                _, pixels = load_pixels(os.path.join(MAPS, name + ".yaml"))
                self.assertEqual(pixels.shape, (height, width))
                free = pixels == 254
                self.assertAlmostEqual(free.sum() * CELL_AREA, area, delta=tolerance)
                labels, _ = ndimage.label(free)
                border = np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])
                self.assertTrue((border == border[0]).all() and border[0] > 0, "one free outside all round")

    def test_grid_corridors_are_2_2_m_wide(self):
        _, pixels = load_pixels(os.path.join(MAPS, "grid.yaml"))
        free = pixels == 254
        # A horizontal scan line through block row 2 (y = 19.75 m) meets 7 corridors of 44 cells.
        row = pixels.shape[0] - 1 - int(19.75 / 0.05)
        line = free[row]
        edges = np.flatnonzero(np.diff(line.astype(np.int8)))
        runs = (edges[1::2] - edges[0::2]).tolist()
        self.assertEqual(runs, [44] * 7)

    def test_noisy_maps_regenerate_byte_identically(self):
        for clean, noisy, seed in NOISY:
            with self.subTest(map=noisy):
                out = os.path.join(self.tmp, noisy + ".yaml")
                result = subprocess.run(
                    [PYTHON, os.path.join(SCRIPTS, "make_noisy_map.py"),
                     os.path.join(MAPS, clean + ".yaml"), out, "--seed", str(seed)],
                    capture_output=True, text=True)
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertEqual(read_bytes(out), read_bytes(os.path.join(MAPS, noisy + ".yaml")))
                self.assertEqual(read_bytes(os.path.join(self.tmp, noisy + ".pgm")),
                                 read_bytes(os.path.join(MAPS, noisy + ".pgm")))

    def test_noisy_maps_have_the_promised_noise(self):
        for clean, noisy, seed in NOISY:
            with self.subTest(map=noisy):
                _, clean_pixels = load_pixels(os.path.join(MAPS, clean + ".yaml"))
                meta, pixels = load_pixels(os.path.join(MAPS, noisy + ".yaml"))
                self.assertIn(f"--seed {seed}", read_bytes(os.path.join(MAPS, noisy + ".yaml")).decode())
                # A 4 m unknown margin on every side; the building keeps its world position.
                margin = 80
                self.assertEqual(pixels.shape, (clean_pixels.shape[0] + 2 * margin,
                                                clean_pixels.shape[1] + 2 * margin))
                self.assertEqual(meta["origin"], [-4.0, -4.0, 0])
                band = np.concatenate([pixels[:margin // 2].ravel(), pixels[-margin // 2:].ravel()])
                self.assertGreater((band == 205).mean(), 0.99)  # a few free islands only
                free = pixels == 254
                _, components = ndimage.label(free, structure=np.ones((3, 3)))
                self.assertGreater(components, 100, "free islands and a disconnected patch")
                # Specks: occupied cells with free cells all around, far from the clean walls.
                walls = pixels == 0
                clean_free = np.pad(clean_pixels == 254, margin)
                far = ndimage.binary_erosion(clean_free, iterations=5)
                self.assertGreater((walls & far).sum(), 300)
                # Still mostly the same building: 90..100 % of the clean free area.
                ratio = free.sum() / (clean_pixels == 254).sum()
                self.assertGreater(ratio, 0.9)
                self.assertLess(ratio, 1.0)

    def test_bad_description_is_reported_and_nothing_written(self):
        cases = {
            "unknown.txt": ("size 10 10\nresolution 0.1\nbanana 1 2\n", ":3:", "unknown command"),
            "args.txt": ("size 10 10\nresolution 0.1\nwall rect 1 2 3\n", ":3:", "expected 4 numbers"),
            "nan.txt": ("size 10 10\nresolution 0.1\nwall disc 1 x 3\n", ":3:", "not a number"),
            "order.txt": ("border 0.3\nsize 10 10\n", ":1:", "must come before"),
            "res.txt": ("size 10 10\nresolution 0\n", ":2:", "resolution must be > 0"),
            "shape.txt": ("size 10 10\nresolution 0.1\nfree star 1 1 1\n", ":3:", "needs a shape"),
            "allwall.txt": ("size 1 1\nresolution 0.1\nfill wall\n", "", "no free cell"),
        }
        for name, (text, where, problem) in cases.items():
            with self.subTest(case=name):
                description = os.path.join(self.tmp, name)
                with open(description, "w", encoding="utf-8") as handle:
                    handle.write(text)
                out = os.path.join(self.tmp, "out.yaml")
                result = self.draw(description, out)
                self.assertEqual(result.returncode, 1)
                self.assertIn(description + where, result.stderr)
                self.assertIn(problem, result.stderr)
                self.assertFalse(os.path.exists(out))
                self.assertFalse(os.path.exists(os.path.join(self.tmp, "out.pgm")))
        result = self.draw(os.path.join(self.tmp, "missing.txt"), os.path.join(self.tmp, "o.yaml"))
        self.assertEqual(result.returncode, 1)
        self.assertIn("missing.txt", result.stderr)

    def test_shapes_paint_the_cells_whose_centres_they_contain(self):
        description = os.path.join(self.tmp, "shapes.txt")
        with open(description, "w", encoding="utf-8") as handle:
            handle.write("size 2 1  # 20 x 10 cells\nresolution 0.1\norigin -1 -0.5 0\n"
                         "wall rect 0 0 0.3 0.2\n"      # cells x 0..2, y 0..1
                         "unknown disc 1.5 0.5 0.1\n"   # the 4 cells around (1.5, 0.5)
                         "wall line 0.5 0.95 1.0 0.95 0.08\n")  # top row, x 5..9
        out = os.path.join(self.tmp, "shapes.yaml")
        self.assertEqual(self.draw(description, out).returncode, 0)
        meta, pixels = load_pixels(out)
        self.assertEqual(meta["origin"], [-1, -0.5, 0])
        bottom_up = pixels[::-1]
        self.assertEqual(bottom_up.shape, (10, 20))
        walls = np.argwhere(bottom_up == 0)
        self.assertEqual(sorted(map(tuple, walls[walls[:, 0] < 5])),
                         [(y, x) for y in (0, 1) for x in (0, 1, 2)])
        self.assertEqual(sorted(map(tuple, walls[walls[:, 0] >= 5])), [(9, x) for x in range(5, 10)])
        self.assertEqual(sorted(map(tuple, np.argwhere(bottom_up == 205))),
                         [(4, 14), (4, 15), (5, 14), (5, 15)])


if __name__ == "__main__":
    unittest.main()
