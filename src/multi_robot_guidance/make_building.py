"""Make a larger building for scale tests: the project's grid of corridors (maps/descriptions/
grid.txt: 0.4 m outer walls, 5.1 m square blocks, 2.2 m corridors crossing every 7.3 m) extended
to NX x NY blocks, with some corridor segments barricaded (as in barricades.txt) and some blocks
taken out to make halls (as in open_spaces.txt). Writes the description in draw_map.py's format
and draws it with draw_map.py.

Usage:
    make_building.py --blocks NX NY --out DIR/NAME.yaml [--barricades SHARE] [--halls SHARE]
                     [--seed S] [--resolution R] [--description-only]

writes DIR/NAME.txt (the description) and, unless --description-only, DIR/NAME.yaml + .pgm.
A grid of NX x NY blocks has (NX + 1) x (NY + 1) corridor crossings; the graph builder puts one
vertex at each (the project's grid map, 6 x 6 blocks, gives 49). Barricades remove crossings'
edges and make dead ends; the building is kept connected (a barricade that would cut it off is
not placed). Everything random comes from --seed: the same arguments give the same files.

Options:
    --blocks NX NY     blocks along x and y (>= 1 each)
    --out PATH         output map YAML (its folder must exist)
    --barricades S     share of the corridor segments walled off, 0 .. 0.5 (default 0.15)
    --halls S          share of the inner blocks removed to make halls, 0 .. 0.5 (default 0.05)
    --seed S           random seed (default 1)
    --resolution R     metres per cell (default 0.1; the project maps use 0.05)
    --description-only write only the .txt description
"""
import argparse
import os
import random
import sys

from multi_robot_guidance import draw_map
from multi_robot_guidance.files import write_atomically

BORDER = 0.4
BLOCK = 5.1
CORRIDOR = 2.2
PERIOD = BLOCK + CORRIDOR  # 7.3 m between crossings
FIRST_BLOCK = BORDER + CORRIDOR  # 2.6 m: lower-left corner of block (0, 0)


def corridor_span(i):
    """[lo, hi] of corridor i (0 .. N) across its own direction."""
    lo = BORDER + PERIOD * i
    return lo, lo + CORRIDOR


def block_span(k):
    """[lo, hi] of block row/column k along a corridor."""
    lo = FIRST_BLOCK + PERIOD * k
    return lo, lo + BLOCK


class UnionFind:
    def __init__(self, n):
        self.parent = list(range(n))

    def find(self, a):
        while self.parent[a] != a:
            self.parent[a] = self.parent[self.parent[a]]
            a = self.parent[a]
        return a

    def union(self, a, b):
        a, b = self.find(a), self.find(b)
        if a == b:
            return False
        self.parent[a] = b
        return True


def connected(num_nodes, edges):
    uf = UnionFind(num_nodes)
    parts = num_nodes
    for a, b in edges:
        if uf.union(a, b):
            parts -= 1
    return parts == 1


def plan(nx, ny, barricade_share, hall_share, seed):
    """Returns (halls, barricades): blocks (i, j) removed, and segments walled off as
    ('v', c, k) = vertical corridor c beside block row k, or ('h', r, k) = horizontal corridor r
    beside block column k."""
    rng = random.Random(seed)
    # Halls: inner blocks only (not touching the outer corridors), so the outline stays a grid.
    inner = [(i, j) for j in range(1, ny - 1) for i in range(1, nx - 1)]
    rng.shuffle(inner)
    halls = set(inner[:int(round(hall_share * len(inner)))])

    # Crossings are nodes (c, r), c in 0..nx, r in 0..ny; segments join neighbouring crossings.
    def node(c, r):
        return r * (nx + 1) + c

    segments = []
    for c in range(nx + 1):
        for k in range(ny):
            segments.append(("v", c, k))
    for r in range(ny + 1):
        for k in range(nx):
            segments.append(("h", r, k))

    def beside_hall(seg):
        # A segment along a removed block lies in the hall: walling it would cut the hall.
        kind, a, k = seg
        if kind == "v":
            return (a - 1, k) in halls or (a, k) in halls
        return (k, a - 1) in halls or (k, a) in halls

    def ends(seg):
        kind, a, k = seg
        return (node(a, k), node(a, k + 1)) if kind == "v" else (node(k, a), node(k + 1, a))

    candidates = [s for s in segments if not beside_hall(s)]
    rng.shuffle(candidates)
    wanted = int(round(barricade_share * len(segments)))
    open_segments = set(segments)
    barricades = []
    for seg in candidates:
        if len(barricades) >= wanted:
            break
        trial = open_segments - {seg}
        # Each node must keep at least two open segments (no dead ends of one crossing only)
        # and the whole building must stay connected.
        degree = {}
        for s in trial:
            for e in ends(s):
                degree[e] = degree.get(e, 0) + 1
        if any(degree.get(e, 0) < 2 for e in ends(seg)):
            continue
        if not connected((nx + 1) * (ny + 1), [ends(s) for s in trial]):
            continue
        open_segments = trial
        barricades.append(seg)
    barricades.sort()
    return sorted(halls), barricades


def description(nx, ny, barricade_share, hall_share, seed, resolution):
    width = 2 * BORDER + nx * BLOCK + (nx + 1) * CORRIDOR
    height = 2 * BORDER + ny * BLOCK + (ny + 1) * CORRIDOR
    halls, barricades = plan(nx, ny, barricade_share, hall_share, seed)
    f = draw_map.fmt
    lines = [
        f"# building: the grid of grid.txt extended to {nx} x {ny} blocks ({(nx + 1) * (ny + 1)} "
        "crossings),",
        f"# {len(barricades)} barricaded corridor segments and {len(halls)} halls; made by "
        f"make_building.py --blocks {nx} {ny} --barricades {barricade_share} --halls {hall_share} "
        f"--seed {seed} --resolution {resolution}",
        f"size {f(round(width, 6))} {f(round(height, 6))}",
        f"resolution {f(resolution)}",
        f"border {f(BORDER)}",
        f"wall blocks {f(FIRST_BLOCK)} {f(FIRST_BLOCK)} {f(BLOCK)} {f(BLOCK)} {nx} {ny} "
        f"{f(PERIOD)} {f(PERIOD)}",
    ]
    for i, j in halls:
        x0, x1 = block_span(i)
        y0, y1 = block_span(j)
        lines.append(f"free rect {f(round(x0, 6))} {f(round(y0, 6))} {f(round(x1, 6))} "
                     f"{f(round(y1, 6))}   # hall: block ({i}, {j}) removed")
    for kind, a, k in barricades:
        if kind == "v":
            x0, x1 = corridor_span(a)
            y0, y1 = block_span(k)
        else:
            x0, x1 = block_span(k)
            y0, y1 = corridor_span(a)
        lines.append(f"wall rect {f(round(x0, 6))} {f(round(y0, 6))} {f(round(x1, 6))} "
                     f"{f(round(y1, 6))}   # barricade {kind} {a} {k}")
    return "\n".join(lines) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(description="Make a larger grid-of-corridors building.")
    parser.add_argument("--blocks", nargs=2, type=int, required=True, metavar=("NX", "NY"))
    parser.add_argument("--out", required=True)
    parser.add_argument("--barricades", type=float, default=0.15)
    parser.add_argument("--halls", type=float, default=0.05)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--resolution", type=float, default=0.1)
    parser.add_argument("--description-only", action="store_true")
    args = parser.parse_args(argv[1:])
    nx, ny = args.blocks
    if nx < 1 or ny < 1:
        parser.error("--blocks: both counts must be >= 1")
    if not 0.0 <= args.barricades <= 0.5:
        parser.error("--barricades: must be within 0 .. 0.5")
    if not 0.0 <= args.halls <= 0.5:
        parser.error("--halls: must be within 0 .. 0.5")
    if not 0.0 < args.resolution <= 1.0:
        parser.error("--resolution: must be within (0, 1] m")
    if not args.out.endswith(".yaml"):
        parser.error("--out: must be a .yaml path")
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(out_dir):
        print(f"{args.out}: folder {out_dir} does not exist", file=sys.stderr)
        return 1
    text = description(nx, ny, args.barricades, args.halls, args.seed, args.resolution)
    desc_path = os.path.splitext(args.out)[0] + ".txt"
    write_atomically(desc_path, text.encode("ascii"))
    if args.description_only:
        return 0
    try:
        canvas, origin = draw_map.parse_and_draw(desc_path)
    except draw_map.DescriptionError as err:
        print(err, file=sys.stderr)
        return 1
    draw_map.save_map(canvas.pixels, canvas.resolution, origin, args.out)
    return 0
