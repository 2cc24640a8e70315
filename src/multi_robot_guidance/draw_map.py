"""Draw an occupancy-grid map from a short text description.

Usage:
    draw_map.py DESCRIPTION.txt OUTPUT.yaml

writes OUTPUT.yaml and OUTPUT.pgm (same stem, same folder) in the ROS map_server format: a P5
PGM with free = 254, wall = 0, unknown = 205, and a YAML with image, resolution, origin,
negate 0, occupied_thresh 0.65, free_thresh 0.196. Both files are written to a temporary file
and renamed into place, so a reader never sees half a map. The output depends only on the
description: drawing the same description twice gives byte-identical files.

Description format: one command per line; '#' starts a comment; blank lines are ignored.
All lengths are in metres, and all positions are measured from the lower-left corner of the
map (x to the right, y up), whatever the origin is. Commands are applied in order, each one
painting over what the earlier ones drew.

    size W H                 map width and height (required, first)
    resolution R             metres per cell (required)
    origin X Y YAW           world pose of the lower-left corner, written to the YAML
                             (default 0 0 0)
    fill STATE               initial state of every cell (default free)
    border T                 walls of thickness T along the four map edges
    STATE rect X0 Y0 X1 Y1   axis-aligned rectangle with corners (X0, Y0) and (X1, Y1)
    STATE outline X0 Y0 X1 Y1 T
                             the walls of a room: the rectangle's edge band of thickness T
                             (only the band is painted; the inside is left as it was)
    STATE line X0 Y0 X1 Y1 T  thick segment: every cell within T/2 of the segment
    STATE disc CX CY R       every cell within R of the centre
    STATE blocks X0 Y0 W H NX NY PX PY
                             NX x NY rectangles of W x H, the first with its lower-left corner
                             at (X0, Y0), repeated every PX along x and PY along y

where STATE is one of `wall` (occupied), `free` or `unknown`. A cell belongs to a shape when
its centre does. Example (a 10 m x 6 m room with one pillar and a door in the left wall):

    size 10 6
    resolution 0.05
    border 0.3
    wall rect 4.5 2.5 5.5 3.5
    free rect 0 2.4 0.3 3.6

Errors (unknown command, wrong number of arguments, non-numbers, sizes <= 0) are reported as
`FILE:LINE: message` on stderr with exit status 1, and nothing is written.

Needs only Python 3 and numpy.
"""
import os
import sys

import numpy as np

from multi_robot_guidance.files import write_atomically
from multi_robot_guidance.pgm import pgm_bytes

FREE, WALL, UNKNOWN = 254, 0, 205
STATES = {"free": FREE, "wall": WALL, "unknown": UNKNOWN}
# Number of numeric arguments each shape takes.
SHAPES = {"rect": 4, "outline": 5, "line": 5, "disc": 3, "blocks": 8}


class DescriptionError(Exception):
    """A problem in a description file, already prefixed with FILE:LINE."""


class MapCanvas:
    """A grid of pixel values with row 0 at the bottom (flipped when written)."""

    def __init__(self, width_m, height_m, resolution):
        self.resolution = resolution
        self.width = int(round(width_m / resolution))
        self.height = int(round(height_m / resolution))
        self.pixels = np.full((self.height, self.width), FREE, dtype=np.uint8)
        # Cell centres in metres from the lower-left corner.
        self.cx = (np.arange(self.width) + 0.5) * resolution
        self.cy = (np.arange(self.height) + 0.5) * resolution

    def _span(self, centres, lo, hi):
        """Index range [i0, i1) of the centres inside [lo, hi]."""
        lo, hi = min(lo, hi), max(lo, hi)
        return int(np.searchsorted(centres, lo, "left")), int(np.searchsorted(centres, hi, "right"))

    def rect(self, value, x0, y0, x1, y1):
        i0, i1 = self._span(self.cx, x0, x1)
        j0, j1 = self._span(self.cy, y0, y1)
        self.pixels[j0:j1, i0:i1] = value

    def outline(self, value, x0, y0, x1, y1, t):
        x0, x1 = min(x0, x1), max(x0, x1)
        y0, y1 = min(y0, y1), max(y0, y1)
        self.rect(value, x0, y0, x1, y0 + t)
        self.rect(value, x0, y1 - t, x1, y1)
        self.rect(value, x0, y0, x0 + t, y1)
        self.rect(value, x1 - t, y0, x1, y1)

    def line(self, value, x0, y0, x1, y1, t):
        r = t / 2.0
        i0, i1 = self._span(self.cx, min(x0, x1) - r, max(x0, x1) + r)
        j0, j1 = self._span(self.cy, min(y0, y1) - r, max(y0, y1) + r)
        if i0 >= i1 or j0 >= j1:
            return
        px, py = np.meshgrid(self.cx[i0:i1], self.cy[j0:j1])
        dx, dy = x1 - x0, y1 - y0
        length2 = dx * dx + dy * dy
        if length2 > 0:
            s = np.clip(((px - x0) * dx + (py - y0) * dy) / length2, 0.0, 1.0)
        else:
            s = np.zeros_like(px)
        d2 = (px - (x0 + s * dx)) ** 2 + (py - (y0 + s * dy)) ** 2
        window = self.pixels[j0:j1, i0:i1]
        window[d2 <= r * r] = value

    def disc(self, value, cx, cy, r):
        self.line(value, cx, cy, cx, cy, 2.0 * r)

    def blocks(self, value, x0, y0, w, h, nx, ny, px, py):
        for j in range(int(ny)):
            for i in range(int(nx)):
                bx, by = x0 + i * px, y0 + j * py
                self.rect(value, bx, by, bx + w, by + h)


def fmt(value):
    """Shortest text that reads back as the same float (deterministic)."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def parse_and_draw(path):
    """Reads a description file; returns (canvas, origin)."""
    try:
        with open(path, "r", encoding="utf-8") as handle:
            lines = handle.read().splitlines()
    except OSError as err:
        raise DescriptionError(f"{path}: cannot read description: {err.strerror}")
    size = None
    resolution = None
    origin = (0.0, 0.0, 0.0)
    canvas = None
    pending_fill = None

    def numbers(where, args, count):
        if len(args) != count:
            raise DescriptionError(f"{where}: expected {count} numbers, got {len(args)}")
        try:
            values = [float(a) for a in args]
        except ValueError:
            raise DescriptionError(f"{where}: not a number in '{' '.join(args)}'")
        if not all(np.isfinite(values)):
            raise DescriptionError(f"{where}: numbers must be finite")
        return values

    def ensure_canvas(where):
        nonlocal canvas
        if canvas is None:
            if size is None or resolution is None:
                raise DescriptionError(f"{where}: 'size' and 'resolution' must come before drawing")
            canvas = MapCanvas(size[0], size[1], resolution)
            if canvas.width < 1 or canvas.height < 1:
                raise DescriptionError(f"{where}: the map is smaller than one cell")
            if pending_fill is not None:
                canvas.pixels[:, :] = pending_fill
        return canvas

    for number, raw in enumerate(lines, start=1):
        where = f"{path}:{number}"
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        command, args = words[0], words[1:]
        if command == "size":
            if canvas is not None:
                raise DescriptionError(f"{where}: 'size' after drawing started")
            size = numbers(where, args, 2)
            if size[0] <= 0 or size[1] <= 0:
                raise DescriptionError(f"{where}: size must be > 0")
        elif command == "resolution":
            if canvas is not None:
                raise DescriptionError(f"{where}: 'resolution' after drawing started")
            (resolution,) = numbers(where, args, 1)
            if resolution <= 0:
                raise DescriptionError(f"{where}: resolution must be > 0")
        elif command == "origin":
            origin = tuple(numbers(where, args, 3))
        elif command == "fill":
            if len(args) != 1 or args[0] not in STATES:
                raise DescriptionError(f"{where}: 'fill' takes one of {', '.join(STATES)}")
            if canvas is None:
                pending_fill = STATES[args[0]]
            else:
                canvas.pixels[:, :] = STATES[args[0]]
        elif command == "border":
            (t,) = numbers(where, args, 1)
            if t <= 0:
                raise DescriptionError(f"{where}: border thickness must be > 0")
            c = ensure_canvas(where)
            c.outline(WALL, 0.0, 0.0, c.width * c.resolution, c.height * c.resolution, t)
        elif command in STATES:
            if not args or args[0] not in SHAPES:
                raise DescriptionError(
                    f"{where}: '{command}' needs a shape: {', '.join(SHAPES)}")
            shape = args[0]
            values = numbers(where, args[1:], SHAPES[shape])
            if shape in ("outline", "line") and values[4] <= 0:
                raise DescriptionError(f"{where}: thickness must be > 0")
            if shape == "disc" and values[2] <= 0:
                raise DescriptionError(f"{where}: radius must be > 0")
            if shape == "blocks":
                if values[2] <= 0 or values[3] <= 0:
                    raise DescriptionError(f"{where}: block size must be > 0")
                if values[4] < 1 or values[5] < 1 or values[4] != int(values[4]) \
                        or values[5] != int(values[5]):
                    raise DescriptionError(f"{where}: block counts must be whole numbers >= 1")
            getattr(ensure_canvas(where), shape)(STATES[command], *values)
        else:
            raise DescriptionError(f"{where}: unknown command '{command}'")
    return ensure_canvas(f"{path}:end"), origin


def yaml_text(image_name, resolution, origin, comment=None):
    header = "".join(f"# {line}\n" for line in comment.splitlines()) if comment else ""
    return (header + f"image: {image_name}\n"
            f"resolution: {fmt(resolution)}\n"
            f"origin: [{fmt(origin[0])}, {fmt(origin[1])}, {fmt(origin[2])}]\n"
            "negate: 0\n"
            "occupied_thresh: 0.65\n"
            "free_thresh: 0.196\n")


def save_map(pixels_bottom_up, resolution, origin, yaml_path, comment=None):
    """Writes the PGM + YAML pair for `yaml_path` (the image is named after its stem);
    `comment` (optional) becomes '#' lines at the top of the YAML."""
    stem = os.path.splitext(os.path.basename(yaml_path))[0]
    image_name = stem + ".pgm"
    image_path = os.path.join(os.path.dirname(yaml_path), image_name)
    write_atomically(image_path, pgm_bytes(pixels_bottom_up))
    write_atomically(yaml_path, yaml_text(image_name, resolution, origin, comment).encode("ascii"))


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) != 3:
        print("usage: draw_map.py DESCRIPTION.txt OUTPUT.yaml  (--help for the format)",
              file=sys.stderr)
        return 1
    description, output = argv[1], argv[2]
    if not output.endswith(".yaml"):
        print(f"{output}: the output must be a .yaml path", file=sys.stderr)
        return 1
    out_dir = os.path.dirname(os.path.abspath(output))
    if not os.path.isdir(out_dir):
        print(f"{output}: folder {out_dir} does not exist", file=sys.stderr)
        return 1
    try:
        canvas, origin = parse_and_draw(description)
    except DescriptionError as err:
        print(err, file=sys.stderr)
        return 1
    if not (canvas.pixels == FREE).any():
        print(f"{description}: the map has no free cell", file=sys.stderr)
        return 1
    try:
        save_map(canvas.pixels, canvas.resolution, origin, output)
    except OSError as err:
        print(f"{output}: cannot write map: {err}", file=sys.stderr)
        return 1
    return 0
