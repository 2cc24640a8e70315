#!/usr/bin/python3
"""The command-line tools against inputs that are not what they seem (issue "Hostile input and
faults"): an output that is an input (the same path, a link to it, a hard link, the map's image),
a FIFO or a device where a file is expected, images whose size is implausible.

Runs the built tools (devel lib folder, found through CMAKE_PREFIX_PATH as test_human_model.py
finds print_motion); a test whose tool is not built is skipped."""
import os
import resource
import shutil
import struct
import subprocess
import tempfile
import threading
import time
import unittest
import zlib

TIMEOUT = 60  # seconds; a tool that blocks on a FIFO would hang forever without it


def find_tool(name):
    for entry in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        candidate = os.path.join(entry, "lib", "multi_robot_guidance", name)
        if entry and os.access(candidate, os.X_OK):
            return candidate
    return None


def room_pgm(width=40, height=30):
    """A P5 room: free 254 inside a one-cell wall of 0."""
    rows = []
    for r in range(height):
        row = bytearray()
        for c in range(width):
            wall = r in (0, height - 1) or c in (0, width - 1)
            row.append(0 if wall else 254)
        rows.append(bytes(row))
    return b"P5\n%d %d\n255\n" % (width, height) + b"".join(rows)


MAP_YAML = ("image: {image}\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n")

GRAPH_YAML = ("- id: 0\n  x: 1.0\n  y: 1.0\n  edges: [1]\n"
              "- id: 1\n  x: 3.0\n  y: 1.5\n  edges: [0]\n")

INSTANCES_CSV = "id,start_node,start_dir,goal_node\n0,0,0,1\n"


class ToolTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="mrg_test_tool_inputs_")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def write(self, name, data):
        mode = "wb" if isinstance(data, bytes) else "w"
        with open(self.path(name), mode) as f:
            f.write(data)
        return self.path(name)

    def read(self, path):
        with open(path, "rb") as f:
            return f.read()

    def write_map(self, name="map", image=None):
        image = image or name + ".pgm"
        self.write(image, room_pgm())
        return self.write(name + ".yaml", MAP_YAML.format(image=image))

    def tool(self, name):
        tool = find_tool(name)
        if tool is None:
            self.skipTest("the C++ tool %s is not built" % name)
        return tool

    def run_tool(self, name, *args, memory_limit=None):
        def limit():
            if memory_limit:
                resource.setrlimit(resource.RLIMIT_AS, (memory_limit, memory_limit))
        return subprocess.run([self.tool(name)] + list(args), cwd=self.dir, capture_output=True,
                              text=True, timeout=TIMEOUT, preexec_fn=limit)

    def assertRefused(self, result, *names, status=2):
        self.assertEqual(result.returncode, status, result.stdout + result.stderr)
        for name in names:
            self.assertIn(name, result.stderr)


class OutputIsAnInput(ToolTest):
    """An output equal to an input is refused (exit 2), naming both, and the input is kept."""

    def assertUntouched(self, files):
        for path, data in files.items():
            self.assertEqual(self.read(path), data, path + " was changed")

    def snapshot(self, *paths):
        return {p: self.read(p) for p in paths}

    def test_build_graph_out_is_the_map(self):
        m = self.write_map()
        kept = self.snapshot(m, self.path("map.pgm"))
        r = self.run_tool("build_graph", "--map", m, "--out", m)
        self.assertRefused(r, "--out", "--map", "refusing to overwrite")
        self.assertUntouched(kept)

    def test_build_graph_out_is_the_map_image(self):
        m = self.write_map()
        kept = self.snapshot(m, self.path("map.pgm"))
        r = self.run_tool("build_graph", "--map", m, "--out", self.path("map.pgm"))
        self.assertRefused(r, "the image of --map", "map.pgm")
        self.assertUntouched(kept)

    def test_build_graph_out_is_a_link_to_the_map(self):
        m = self.write_map()
        os.symlink(m, self.path("link.yaml"))
        os.link(m, self.path("hard.yaml"))
        kept = self.snapshot(m, self.path("map.pgm"))
        for out in ("link.yaml", "hard.yaml", "./sub/../map.yaml"):
            os.makedirs(self.path("sub"), exist_ok=True)
            r = self.run_tool("build_graph", "--map", "map.yaml", "--out", out)
            self.assertRefused(r, out, "--map")
            self.assertUntouched(kept)

    def test_build_graph_picture_is_the_map_image(self):
        os.makedirs(self.path("pics"))
        m = self.write_map(image="pics/09_graph.png")
        with open(self.path("pics/09_graph.png"), "wb") as f:
            f.write(room_pgm())  # PGM data under a PNG name: loaded by its content
        kept = self.snapshot(m, self.path("pics/09_graph.png"))
        r = self.run_tool("build_graph", "--map", m, "--out", self.path("g.yaml"), "--images",
                          self.path("pics"))
        self.assertRefused(r, "09_graph.png", "the image of --map")
        self.assertUntouched(kept)
        self.assertFalse(os.path.exists(self.path("g.yaml")))

    def test_evaluate_out_is_the_graph_or_the_instances(self):
        m = self.write_map()
        g = self.write("g.yaml", GRAPH_YAML)
        i = self.write("i.csv", INSTANCES_CSV)
        kept = self.snapshot(m, g, i)
        for out, named in ((g, "--graph"), (i, "--instances"), (m, "--map")):
            r = self.run_tool("evaluate", "--expected-only", "--map", m, "--graph", g,
                              "--instances", i, "--out", out)
            self.assertRefused(r, "--out", named)
            self.assertUntouched(kept)

    def test_evaluate_out_dir_file_is_the_instances(self):
        m = self.write_map()
        g = self.write("g.yaml", GRAPH_YAML)
        i = self.write("instances.csv", INSTANCES_CSV)
        kept = self.snapshot(i)
        r = self.run_tool("evaluate", "--map", m, "--graph", g, "--instances", i, "--out-dir",
                          self.dir, "--no-plot", "--robots", "1", "--max-robots", "1")
        self.assertRefused(r, "instances.csv", "--instances")
        self.assertUntouched(kept)

    def test_check_graph_write_map_is_the_map(self):
        m = self.write_map()
        g = self.write("g.yaml", GRAPH_YAML)
        kept = self.snapshot(m, self.path("map.pgm"), g)
        r = self.run_tool("check_graph", "--map", m, "--graph", g, "--write-map", m)
        self.assertRefused(r, "--write-map", "--map")
        self.assertUntouched(kept)
        # Another YAML name whose PGM is the map's image.
        r = self.run_tool("check_graph", "--map", m, "--graph", g, "--write-map",
                          self.path("sub/../map.yaml"))
        self.assertRefused(r, "--write-map")
        os.makedirs(self.path("other"))
        self.write("other/map.yaml", MAP_YAML.format(image="../map.pgm"))
        r = self.run_tool("check_graph", "--map", self.path("other/map.yaml"), "--graph", g,
                          "--write-map", self.path("map2.yaml"), "--image", self.path("map.pgm"))
        self.assertRefused(r, "--image", "the image of --map")
        self.assertUntouched(kept)

    def test_preprocess_map_in_is_out(self):
        m = self.write_map()
        kept = self.snapshot(m, self.path("map.pgm"))
        r = self.run_tool("preprocess_map", m, m)
        self.assertRefused(r, "OUT.yaml", "IN.yaml")
        self.assertUntouched(kept)
        # OUT.yaml elsewhere, but its PGM would be IN's image.
        self.write("raw.yaml", MAP_YAML.format(image="clean.pgm"))
        self.write("clean.pgm", room_pgm())
        kept = self.snapshot(self.path("clean.pgm"))
        r = self.run_tool("preprocess_map", "raw.yaml", "clean.yaml")
        self.assertRefused(r, "clean.pgm", "the image of IN.yaml")
        self.assertUntouched(kept)

    def test_solve_policies_index_is_the_graph(self):
        m = self.write_map()
        os.makedirs(self.path("out"))
        g = self.write("out/index.yaml", GRAPH_YAML)
        kept = self.snapshot(g)
        r = self.run_tool("solve_policies", "--map", m, "--graph", g, "--out", self.path("out"),
                          "--quiet")
        self.assertRefused(r, "the index", "--graph")
        self.assertUntouched(kept)
        r = self.run_tool("solve_policies", "--map", m, "--graph", g, "--out", g, "--quiet")
        self.assertRefused(r, "--out", "--graph")

    def test_distinct_paths_still_work(self):
        m = self.write_map()
        r = self.run_tool("preprocess_map", m, self.path("clean.yaml"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(self.path("clean.pgm")))


def png_claiming(width, height):
    """A PNG signature and IHDR chunk (8-bit grey) claiming width x height, then IEND."""
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IEND", b"")


class NotWhatItSeems(ToolTest):
    """A FIFO, a device or an implausible image is refused at once (exit 1), naming the file."""

    def release_fifo_later(self, fifo):
        """Opens the FIFO for writing after 10 s, so that a tool blocked on it ends (and fails
        this test by its time and message) instead of hanging."""
        stop = threading.Event()

        def release():
            if stop.wait(10):
                return
            while not stop.is_set():
                try:
                    os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
                except OSError:
                    time.sleep(0.02)
        thread = threading.Thread(target=release, daemon=True)
        thread.start()
        self.addCleanup(thread.join)
        self.addCleanup(stop.set)

    def test_fifo_as_map(self):
        fifo = self.path("map.yaml")
        os.mkfifo(fifo)
        self.release_fifo_later(fifo)
        start = time.monotonic()
        r = self.run_tool("build_graph", "--map", fifo, "--out", self.path("g.yaml"))
        self.assertRefused(r, fifo + ": map file is a FIFO (named pipe), not a regular file", status=1)
        self.assertLess(time.monotonic() - start, 10)
        self.assertFalse(os.path.exists(self.path("g.yaml")))

    def test_fifo_as_map_image(self):
        fifo = self.path("map.pgm")
        os.mkfifo(fifo)
        self.write("map.yaml", MAP_YAML.format(image="map.pgm"))
        self.release_fifo_later(fifo)
        start = time.monotonic()
        r = self.run_tool("preprocess_map", "map.yaml", "clean.yaml")
        self.assertRefused(r, "map.pgm: image file is a FIFO", status=1)
        self.assertLess(time.monotonic() - start, 10)

    def test_image_linked_to_dev_zero(self):
        os.symlink("/dev/zero", self.path("map.pgm"))
        m = self.write("map.yaml", MAP_YAML.format(image="map.pgm"))
        # The old loader read /dev/zero until std::bad_alloc: bounded here to 2 GB of address
        # space so that it fails fast.
        r = self.run_tool("build_graph", "--map", m, "--out", self.path("g.yaml"),
                          memory_limit=2 << 30)
        self.assertRefused(r, "map.pgm: image file is a character device, not a regular file",
                           status=1)

    def test_png_claiming_60000_square(self):
        self.write("map.png", png_claiming(60000, 60000))
        m = self.write("map.yaml", MAP_YAML.format(image="map.png"))
        r = self.run_tool("build_graph", "--map", m, "--out", self.path("g.yaml"))
        self.assertRefused(r, "map.png: image of 60000 x 60000 = 3600000000 pixels is above the "
                           "limit of 100000000 pixels", status=1)


class BuildGraphWritesNothingOnFailure(ToolTest):
    """What can be checked is checked before anything is written; a failure after the build
    leaves no graph behind."""

    def test_image_scale_too_large(self):
        m = self.write_map()
        r = self.run_tool("build_graph", "--map", m, "--out", self.path("g.yaml"), "--images",
                          self.path("pics"), "--image-scale", "100000")
        self.assertRefused(r, "--image-scale 100000", "4000000 x 3000000", "100000 px per cell",
                           "above the limit of 100000000 pixels")
        self.assertNotIn("graph:", r.stdout)  # refused before the build
        self.assertFalse(os.path.exists(self.path("g.yaml")))
        self.assertEqual(os.listdir(self.path("pics")) if os.path.isdir(self.path("pics")) else [], [])

    def test_picture_path_is_a_directory(self):
        m = self.write_map()
        os.makedirs(self.path("pics/05_g2.png"))
        r = self.run_tool("build_graph", "--map", m, "--out", self.path("g.yaml"), "--images",
                          self.path("pics"))
        self.assertRefused(r, "05_g2.png: is a directory", status=1)
        self.assertFalse(os.path.exists(self.path("g.yaml")))

    def test_within_the_bounds_writes_graph_and_pictures(self):
        m = self.write_map()
        r = self.run_tool("build_graph", "--map", m, "--out", self.path("g.yaml"), "--images",
                          self.path("pics"), "--image-scale", "4")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertTrue(os.path.exists(self.path("g.yaml")))
        self.assertIn("09_graph.png", os.listdir(self.path("pics")))


if __name__ == "__main__":
    unittest.main()
