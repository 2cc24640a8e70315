"""Make a noisy, SLAM-like copy of a clean drawn map, to exercise map preprocessing.

Usage:
    make_noisy_map.py CLEAN.yaml OUTPUT.yaml --seed N [options]

Reads a map_server map whose image is an 8-bit PGM with free 254, walls 0 and unknown 205
(as scripts/draw_map.py writes them) and writes OUTPUT.yaml + OUTPUT.pgm (same stem) with what
a laser SLAM map of that building typically shows, in this order:

  1. walls seen only from the free side: wall cells further than --wall-depth from free space
     become unknown (solid blocks turn into thin walls around unknown interiors);
  2. an unexplored part: the corner rectangle of --unexplored x --unexplored metres (top right,
     inside the outer walls) becomes unknown, so corridors run into unknown space;
  3. a large unknown margin of --margin metres on every side (the origin moves by -margin so
     world coordinates of the building are unchanged);
  4. a disconnected free part: a --window-patch metres square of free space in the margin, as if
     seen through a window, with a few specks of its own;
  5. jagged wall surfaces: each wall cell facing free space becomes free with probability
     --notch-prob, each free cell facing a wall becomes occupied with probability --bump-prob;
  6. --gaps wall gaps: slots 1..--gap-max cells wide through the wall, with free rays reaching up
     to --ray-max metres into the unknown behind;
  7. --specks obstacle specks of 1..4 cells in free space, at least 0.25 m from walls;
  8. --islands free specks of 1..3 cells inside walls and unknown interiors (free islands);
  9. --clutter boxes (outline occupied, inside unknown): 0.3..0.6 m by walls, leaving at
     least 1.2 m of a 2.2 m corridor, or 0.3..0.9 m in halls; at least 3 m apart.

Every random choice comes from Python's random.Random(--seed), so the same arguments give
byte-identical files. The YAML starts with a comment giving the command. Output is written to
temporary files and renamed into place. Needs numpy and scipy.
"""
import argparse
import math
import os
import random
import sys

import numpy as np
import scipy.ndimage as ndimage
import yaml

from multi_robot_guidance import draw_map
from multi_robot_guidance.pgm import read_pgm

FREE, WALL, UNKNOWN = draw_map.FREE, draw_map.WALL, draw_map.UNKNOWN
NEIGHBOURS4 = ((1, 0), (-1, 0), (0, 1), (0, -1))


class NoisyMapError(Exception):
    pass


def load_clean(path):
    try:
        with open(path, "r", encoding="utf-8") as handle:
            meta = yaml.safe_load(handle)
        image = meta["image"]
        if not os.path.isabs(image):
            image = os.path.join(os.path.dirname(path), image)
        pixels = read_pgm(image)[::-1].copy()  # bottom-up: row 0 is y = 0
        resolution = float(meta["resolution"])
        origin = [float(v) for v in meta["origin"]]
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as err:
        raise NoisyMapError(f"{path}: cannot read map: {err}")
    if not set(np.unique(pixels)) <= {FREE, WALL, UNKNOWN}:
        raise NoisyMapError(f"{path}: expected a drawn map with pixel values 0, 205 and 254 only")
    if len(origin) != 3 or resolution <= 0:
        raise NoisyMapError(f"{path}: bad resolution or origin")
    return pixels, resolution, origin


def facing(pixels, value_here, value_there):
    """Cells equal to value_here with a 4-neighbour equal to value_there (bottom-up arrays)."""
    here = pixels == value_here
    there = pixels == value_there
    near = np.zeros_like(here)
    near[1:, :] |= there[:-1, :]
    near[:-1, :] |= there[1:, :]
    near[:, 1:] |= there[:, :-1]
    near[:, :-1] |= there[:, 1:]
    return here & near


def pick(rng, cells):
    """One (y, x) from an (n, 2) index array, or None."""
    if len(cells) == 0:
        return None
    return tuple(int(v) for v in cells[int(rng.random() * len(cells))])


def make_noisy(pixels, resolution, args, rng):
    res = resolution
    cells = lambda metres: max(1, int(round(metres / res)))  # noqa: E731

    # 1. Thin walls around unknown interiors.
    distance_to_free = ndimage.distance_transform_edt(pixels != FREE) * res
    pixels[(pixels == WALL) & (distance_to_free > args.wall_depth)] = UNKNOWN

    # 2. Unexplored corner (inside the outer walls, which are kept as thin walls elsewhere).
    h, w = pixels.shape
    side = cells(args.unexplored)
    if side > 0 and args.unexplored > 0:
        pixels[h - side:, w - side:] = UNKNOWN

    # 3. Unknown margin.
    margin = cells(args.margin) if args.margin > 0 else 0
    if margin:
        pixels = np.pad(pixels, margin, constant_values=UNKNOWN)
    h, w = pixels.shape

    # 4. A disconnected free patch in the margin (left side, middle height), with specks.
    if margin and args.window_patch > 0:
        size = min(cells(args.window_patch), margin - 4)
        if size >= 4:
            y0 = h // 2 - size // 2
            x0 = (margin - size) // 2
            pixels[y0:y0 + size, x0:x0 + size] = FREE
            for _ in range(3):
                pixels[y0 + 1 + int(rng.random() * (size - 2)), x0 + 1 + int(rng.random() * (size - 2))] = WALL

    # 5. Jagged surfaces (decided on the same snapshot so the scan order does not matter).
    notches = facing(pixels, WALL, FREE)
    bumps = facing(pixels, FREE, WALL)
    for y, x in np.argwhere(notches):
        if rng.random() < args.notch_prob:
            pixels[y, x] = FREE
    for y, x in np.argwhere(bumps):
        if rng.random() < args.bump_prob:
            pixels[y, x] = WALL

    # 6. Wall gaps with rays into the unknown behind.
    surface = np.argwhere(facing(pixels, WALL, FREE))
    made = 0
    for _ in range(args.gaps * 20):
        if made >= args.gaps:
            break
        cell = pick(rng, surface)
        if cell is None:
            break
        y, x = cell
        # Into-the-wall direction: away from the (single) free 4-neighbour.
        free_sides = [(dy, dx) for dy, dx in NEIGHBOURS4
                      if 0 <= y + dy < h and 0 <= x + dx < w and pixels[y + dy, x + dx] == FREE]
        if len(free_sides) != 1:
            continue  # a corner or a notch: not a straight wall
        ny, nx = -free_sides[0][0], -free_sides[0][1]
        width = 1 + int(rng.random() * args.gap_max)
        ray = cells(0.1) + int(rng.random() * cells(args.ray_max))
        lo = -((width - 1) // 2)
        # The slot must cross a straight piece of wall: every lateral cell on the surface.
        lateral = [(y + u * nx, x + u * ny) for u in range(lo, lo + width)]
        if not all(0 <= ly < h and 0 <= lx < w and pixels[ly, lx] == WALL for ly, lx in lateral):
            continue
        for u in range(lo, lo + width):
            for t in range(0, cells(args.wall_depth) + 1 + ray):
                cy, cx = y + t * ny + u * nx, x + t * nx + u * ny
                if not (0 <= cy < h and 0 <= cx < w):
                    break
                if pixels[cy, cx] == FREE and t > 0:
                    break  # reached free space on the far side: stop, keep it a gap
                pixels[cy, cx] = FREE
        made += 1

    # 7. Obstacle specks in free space, away from walls.
    clearance = ndimage.distance_transform_edt(pixels == FREE) * res
    open_cells = np.argwhere(clearance >= 0.25)
    shapes = [[(0, 0)], [(0, 0), (0, 1)], [(0, 0), (1, 0), (1, 1)], [(0, 0), (0, 1), (1, 0), (1, 1)]]
    for _ in range(args.specks):
        cell = pick(rng, open_cells)
        if cell is None:
            break
        shape = shapes[int(rng.random() * len(shapes))]
        for dy, dx in shape:
            pixels[cell[0] + dy, cell[1] + dx] = WALL

    # 8. Free islands inside walls and unknown interiors (not touching free space).
    free = pixels == FREE
    touching_free = ndimage.binary_dilation(free, iterations=2)
    closed_cells = np.argwhere(~touching_free & (pixels != FREE))
    for _ in range(args.islands):
        cell = pick(rng, closed_cells)
        if cell is None:
            break
        length = 1 + int(rng.random() * 3)
        for k in range(length):
            if cell[1] + k < w:
                pixels[cell[0], cell[1] + k] = FREE

    # 9. Clutter boxes: small ones by a wall (clearance under 0.7 m, so that a box leaves at
    #    least 1.2 m of a 2.2 m corridor) or larger ones in halls (clearance over 2.6 m); at least
    #    3 m apart, so that two boxes never narrow the same passage from both sides.
    clearance = ndimage.distance_transform_edt(pixels == FREE) * res
    candidates = np.argwhere(clearance > 0.2)
    placed = []
    for _ in range(args.clutter * 40):
        if len(placed) >= args.clutter:
            break
        cell = pick(rng, candidates)
        if cell is None:
            break
        c = clearance[cell]
        if c > 2.6:
            size = 0.3 + rng.random() * 0.6
        elif c < 0.7:
            size = 0.3 + rng.random() * 0.3
        else:
            continue
        half = size / 2.0
        if c <= half * math.sqrt(2) + 0.05:
            continue  # would touch the wall
        if any(math.hypot(cell[0] - py, cell[1] - px) * res < 3.0 for py, px in placed):
            continue
        r = max(1, int(round(half / res)))
        y0, y1 = cell[0] - r, cell[0] + r
        x0, x1 = cell[1] - r, cell[1] + r
        pixels[y0:y1 + 1, x0:x1 + 1] = UNKNOWN
        pixels[y0:y1 + 1, x0] = WALL
        pixels[y0:y1 + 1, x1] = WALL
        pixels[y0, x0:x1 + 1] = WALL
        pixels[y1, x0:x1 + 1] = WALL
        placed.append(cell)
    return pixels, margin


def main(argv):
    parser = argparse.ArgumentParser(description="Make a noisy SLAM-like copy of a drawn map.")
    parser.add_argument("clean_yaml")
    parser.add_argument("output_yaml")
    parser.add_argument("--seed", type=int, required=True, help="random seed (required)")
    parser.add_argument("--wall-depth", type=float, default=0.15, help="m of wall kept (0.15)")
    parser.add_argument("--unexplored", type=float, default=8.0, help="m, unknown corner (8)")
    parser.add_argument("--margin", type=float, default=4.0, help="m of unknown margin (4)")
    parser.add_argument("--window-patch", type=float, default=2.0, help="m, free patch (2)")
    parser.add_argument("--notch-prob", type=float, default=0.03, help="per wall cell (0.03)")
    parser.add_argument("--bump-prob", type=float, default=0.03, help="per free cell (0.03)")
    parser.add_argument("--gaps", type=int, default=40, help="wall gaps (40)")
    parser.add_argument("--gap-max", type=int, default=5, help="cells, widest gap (5)")
    parser.add_argument("--ray-max", type=float, default=1.5, help="m, longest ray (1.5)")
    parser.add_argument("--specks", type=int, default=300, help="obstacle specks (300)")
    parser.add_argument("--islands", type=int, default=200, help="free islands (200)")
    parser.add_argument("--clutter", type=int, default=30, help="clutter boxes (30)")
    args = parser.parse_args(argv[1:])
    for name in ("wall_depth", "unexplored", "margin", "window_patch", "ray_max"):
        if getattr(args, name) < 0:
            parser.error(f"--{name.replace('_', '-')} must be >= 0")
    for name in ("notch_prob", "bump_prob"):
        if not 0 <= getattr(args, name) <= 1:
            parser.error(f"--{name.replace('_', '-')} must be within [0, 1]")
    for name in ("gaps", "specks", "islands", "clutter"):
        if getattr(args, name) < 0:
            parser.error(f"--{name} must be >= 0")
    if args.gap_max < 1:
        parser.error("--gap-max must be >= 1")
    if not args.output_yaml.endswith(".yaml"):
        parser.error("the output must be a .yaml path")
    if not os.path.isdir(os.path.dirname(os.path.abspath(args.output_yaml))):
        parser.error(f"{args.output_yaml}: folder does not exist")
    try:
        pixels, resolution, origin = load_clean(args.clean_yaml)
    except NoisyMapError as err:
        print(err, file=sys.stderr)
        return 1
    rng = random.Random(args.seed)
    noisy, margin = make_noisy(pixels, resolution, args, rng)
    shift = margin * resolution
    new_origin = (origin[0] - shift, origin[1] - shift, origin[2])
    options = " ".join(a for a in argv[3:])
    comment = (f"Generated by scripts/make_noisy_map.py from {os.path.basename(args.clean_yaml)}"
               f" {options}".rstrip())
    try:
        draw_map.save_map(noisy, resolution, new_origin, args.output_yaml, comment=comment)
    except OSError as err:
        print(f"{args.output_yaml}: cannot write map: {err}", file=sys.stderr)
        return 1
    return 0
