"""The paper's hand-coded human motion model, written again in Python.

This is an independent implementation (it never calls the C++ core) of:
  - the graph YAML format ({id, x, y, edges} list) and map_server maps (YAML + PGM/PNG),
  - visibility (Bresenham line between the two nodes' cells; a non-free cell blocks, unknown
    cells too unless told otherwise; optional range, strict <),
  - direction bins (16, bin 0 = +x, counter-clockwise),
  - Alg. 1 (state after a move, the new direction is the one walked: cur -> next),
  - the motion model (Case 1: a robot visible inside the cone; Case 2: Gaussian weights),
so that the simulated person of the ROS loop and the Python tests check the C++ model rather
than repeat it. Conventions follow the README.md of the reference data (the authors' code;
multi_robot_guidance.reference, MRG_REFERENCE_DIR).

Used by the simulated_human node (multi_robot_guidance.simulated_human), the rostest check
nodes and test/python/test_human_model.py. Needs numpy and yaml.
"""
import math
import os
import random

import numpy as np
import yaml

NUM_DIRECTIONS = 16
NO_VERTEX = -1          # visRobotLoc = NONE
POINT_NONE = -2         # pointToDir = NONE (no robot at the current node)
POINT_UNASSIGNED = -1   # pointToDir = UNASSIGNED (a robot without an arrow yet)

CELL_FREE = 0
CELL_OCCUPIED = 100
CELL_UNKNOWN = -1


class ModelError(ValueError):
    """A bad graph, map or model input; the message names the file or value."""


# ---- angles -----------------------------------------------------------------------------------

def normalize_angle(a):
    """Angle in [0, 2pi)."""
    a = math.fmod(a, 2.0 * math.pi)
    if a < 0:
        a += 2.0 * math.pi
    return a


def abs_angle_diff(a, b):
    """|a - b| folded into [0, pi]."""
    d = abs(normalize_angle(a) - normalize_angle(b))
    return 2.0 * math.pi - d if d > math.pi else d


def discretize_angle(theta):
    """bin = floor(((theta + pi/16) mod 2pi) * 16 / 2pi)."""
    b = int(math.floor(normalize_angle(theta + math.pi / NUM_DIRECTIONS) * NUM_DIRECTIONS /
                       (2.0 * math.pi)))
    return b - NUM_DIRECTIONS if b >= NUM_DIRECTIONS else b


def bin_center_angle(b):
    return b * 2.0 * math.pi / NUM_DIRECTIONS


# ---- graph ------------------------------------------------------------------------------------

class Graph:
    """Vertices 0..n-1 with world positions and sorted adjacency lists."""

    def __init__(self, positions, edges=()):
        self.positions = [(float(x), float(y)) for x, y in positions]
        self.adjacency = [set() for _ in self.positions]
        for a, b in edges:
            self.add_edge(a, b)
        self._sorted = None

    def add_edge(self, a, b):
        if a == b:
            return
        self.adjacency[a].add(b)
        self.adjacency[b].add(a)
        self._sorted = None

    def num_vertices(self):
        return len(self.positions)

    def adjacent(self, v):
        if self._sorted is None:
            self._sorted = [sorted(s) for s in self.adjacency]
        return self._sorted[v]

    def node_angle(self, u, v):
        (ux, uy), (vx, vy) = self.positions[u], self.positions[v]
        return math.atan2(vy - uy, vx - ux)

    def euclid_dist(self, u, v):
        (ux, uy), (vx, vy) = self.positions[u], self.positions[v]
        return math.hypot(vx - ux, vy - uy)

    def path_distances(self, source):
        """Dijkstra over Euclidean edge lengths; inf where unreachable."""
        import heapq
        dist = [math.inf] * self.num_vertices()
        dist[source] = 0.0
        heap = [(0.0, source)]
        while heap:
            d, u = heapq.heappop(heap)
            if d > dist[u]:
                continue
            for w in self.adjacent(u):
                nd = d + self.euclid_dist(u, w)
                if nd < dist[w]:
                    dist[w] = nd
                    heapq.heappush(heap, (nd, w))
        return dist


def load_graph_yaml(path):
    """Reads the authors' graph format: a YAML list of {id, x, y, edges: [ids]}."""
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise ModelError("%s: cannot read the graph file (%s)" % (path, e.strerror))
    except yaml.YAMLError as e:
        raise ModelError("%s: not valid YAML (%s)" % (path, e))
    if isinstance(doc, dict):  # tolerate {vertices: [...]} wrappers
        doc = doc.get("vertices", doc.get("nodes"))
    if not isinstance(doc, list):
        raise ModelError("%s: a graph file must be a YAML list of {id, x, y, edges}" % path)
    by_id = {}
    for i, entry in enumerate(doc):
        if not isinstance(entry, dict):
            raise ModelError("%s: entry %d is not a mapping" % (path, i))
        for key in ("id", "x", "y"):
            if key not in entry:
                raise ModelError("%s: entry %d has no '%s'" % (path, i, key))
        try:
            vid = int(entry["id"])
            x, y = float(entry["x"]), float(entry["y"])
            edges = [int(e) for e in (entry.get("edges") or [])]
        except (TypeError, ValueError):
            raise ModelError("%s: entry %d has a non-numeric id, x, y or edge" % (path, i))
        if vid in by_id:
            raise ModelError("%s: duplicate id %d" % (path, vid))
        by_id[vid] = (x, y, edges)
    n = len(by_id)
    if sorted(by_id) != list(range(n)):
        raise ModelError("%s: vertex ids must be 0..%d" % (path, n - 1))
    graph = Graph([by_id[i][:2] for i in range(n)])
    for i in range(n):
        for e in by_id[i][2]:
            if not 0 <= e < n:
                raise ModelError("%s: vertex %d has an edge to unknown id %d" % (path, i, e))
            graph.add_edge(i, e)
    return graph


# ---- map --------------------------------------------------------------------------------------

class GridMap:
    """Occupancy grid with row 0 at the bottom (world y up): cells[y, x] in {0, 100, -1, 1..99}."""

    def __init__(self, cells, resolution, origin_x, origin_y):
        self.cells = np.asarray(cells, dtype=np.int8)
        self.height, self.width = self.cells.shape
        self.resolution = float(resolution)
        self.origin_x = float(origin_x)
        self.origin_y = float(origin_y)

    def world_to_cell(self, x, y):
        return (int(math.floor((x - self.origin_x) / self.resolution)),
                int(math.floor((y - self.origin_y) / self.resolution)))

    def in_bounds(self, cx, cy):
        return 0 <= cx < self.width and 0 <= cy < self.height


def _read_pgm(path):
    """P5 (8 or 16 bit) or P2 PGM -> (2-D numpy array with row 0 at the top, maxval).

    Not multi_robot_guidance.pgm.read_pgm on purpose: this module re-implements the map loading
    (16-bit images, maxval, the thresholds) independently of the rest of the project, so that it
    checks the C++ map loader rather than sharing code with the map tools."""
    with open(path, "rb") as f:
        data = f.read()
    tokens = []
    pos = 0
    # magic, width, height, maxval, with '#' comments between tokens
    while len(tokens) < 4:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while pos < len(data) and data[pos:pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace() and data[pos:pos + 1] != b"#":
            pos += 1
        if start == pos:
            raise ModelError("%s: truncated PGM header" % path)
        tokens.append(data[start:pos])
    magic = tokens[0]
    try:
        width, height, maxval = int(tokens[1]), int(tokens[2]), int(tokens[3])
    except ValueError:
        raise ModelError("%s: bad PGM header" % path)
    if width <= 0 or height <= 0 or not 0 < maxval < 65536:
        raise ModelError("%s: bad PGM size or maxval" % path)
    if magic == b"P5":
        pos += 1  # the single whitespace after maxval
        dtype = np.dtype(">u2") if maxval > 255 else np.dtype("u1")
        count = width * height
        if len(data) - pos < count * dtype.itemsize:
            raise ModelError("%s: truncated PGM pixel data" % path)
        pixels = np.frombuffer(data, dtype=dtype, count=count, offset=pos)
    elif magic == b"P2":
        values = data[pos:].split()
        if len(values) < width * height:
            raise ModelError("%s: truncated PGM pixel data" % path)
        pixels = np.array([int(v) for v in values[:width * height]])
    else:
        raise ModelError("%s: not a P5/P2 PGM (magic %r)" % (path, magic))
    return pixels.reshape(height, width).astype(np.float64), float(maxval)


def load_map_yaml(yaml_path):
    """map_server YAML + image -> GridMap (trinary, as the graph and visibility use it)."""
    try:
        with open(yaml_path) as f:
            meta = yaml.safe_load(f)
    except OSError as e:
        raise ModelError("%s: cannot read the map file (%s)" % (yaml_path, e.strerror))
    if not isinstance(meta, dict):
        raise ModelError("%s: a map YAML must be a mapping" % yaml_path)
    for key in ("image", "resolution", "origin"):
        if key not in meta:
            raise ModelError("%s: missing '%s'" % (yaml_path, key))
    image = str(meta["image"])
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image)
    negate = bool(int(meta.get("negate", 0)))
    occupied_thresh = float(meta.get("occupied_thresh", 0.65))
    free_thresh = float(meta.get("free_thresh", 0.196))
    mode = str(meta.get("mode", "trinary"))
    if image.lower().endswith(".pgm"):
        pixels, maxval = _read_pgm(image)
        alpha = None
    else:
        import matplotlib.image  # PNG: floats in [0, 1]
        arr = matplotlib.image.imread(image)
        alpha = None
        if arr.ndim == 3:
            channels = arr.shape[2]
            if channels in (2, 4):
                alpha = arr[:, :, -1]
                arr = arr[:, :, :-1]
            arr = arr.mean(axis=2)
        pixels, maxval = arr.astype(np.float64) * 255.0, 255.0
    value = maxval - pixels if negate else pixels
    occ = (maxval - value) / maxval
    cells = np.full(pixels.shape, CELL_UNKNOWN, dtype=np.int8)
    cells[occ > occupied_thresh] = CELL_OCCUPIED
    cells[occ < free_thresh] = CELL_FREE
    if mode == "scale":
        between = (occ <= occupied_thresh) & (occ >= free_thresh)
        ratio = (occ - free_thresh) / (occupied_thresh - free_thresh)
        cells[between] = np.clip(np.rint(99.0 * ratio[between]), 1, 99).astype(np.int8)
    if alpha is not None:
        cells[alpha == 0] = CELL_UNKNOWN
    origin = meta["origin"]
    return GridMap(cells[::-1, :], float(meta["resolution"]), float(origin[0]), float(origin[1]))


def is_visible(grid, a, b, max_range=math.inf, unknown_blocks=True):
    """Line of sight between world points a and b: the Bresenham line of their cells (ends
    included) must stay on the map and on free cells (unknown cells too when not blocking)."""
    if max_range < math.inf and math.hypot(b[0] - a[0], b[1] - a[1]) >= max_range:
        return False
    x, y = grid.world_to_cell(*a)
    x1, y1 = grid.world_to_cell(*b)
    dx, dy = abs(x1 - x), -abs(y1 - y)
    sx = 1 if x < x1 else -1
    sy = 1 if y < y1 else -1
    err = dx + dy
    cells = grid.cells
    while True:
        if not grid.in_bounds(x, y):
            return False
        value = int(cells[y, x])
        if value != CELL_FREE and (value != CELL_UNKNOWN or unknown_blocks):
            return False
        if x == x1 and y == y1:
            return True
        e2 = 2 * err
        if e2 >= dy:
            err += dy
            x += sx
        if e2 <= dx:
            err += dx
            y += sy


def visibility_table(graph, grid, max_range=math.inf, unknown_blocks=True):
    """visible[u][v] for all vertex pairs (computed from the lower id, as the C++ table is);
    every vertex sees itself."""
    n = graph.num_vertices()
    visible = np.zeros((n, n), dtype=bool)
    for u in range(n):
        visible[u, u] = True
        for v in range(u + 1, n):
            vis = is_visible(grid, graph.positions[u], graph.positions[v], max_range, unknown_blocks)
            visible[u, v] = visible[v, u] = vis
    return visible


# ---- the model --------------------------------------------------------------------------------

class ModelParams:
    """The human model's parameters; the defaults are the paper's Experiment 1."""

    FIELDS = ("visibility_cone", "robot_follow_probability", "gaussian_variance", "gaussian_share",
              "visibility_range", "allow_place_at_current", "goal_attracts", "unknown_blocks_sight")

    def __init__(self, **kwargs):
        self.visibility_cone = math.pi / 3
        self.robot_follow_probability = 0.99
        self.gaussian_variance = 0.1
        self.gaussian_share = 0.9
        self.visibility_range = math.inf
        self.allow_place_at_current = True
        self.goal_attracts = False
        self.unknown_blocks_sight = True
        for key, value in kwargs.items():
            if key not in self.FIELDS:
                raise ModelError("unknown model parameter '%s'" % key)
            setattr(self, key, value)

    @classmethod
    def preset(cls, name, **overrides):
        if name == "exp1":
            params = cls()
        elif name == "exp2":
            params = cls(visibility_range=30.0, allow_place_at_current=False, goal_attracts=True)
        else:
            raise ModelError("unknown model preset '%s' (exp1 or exp2)" % name)
        for key, value in overrides.items():
            setattr(params, key, value)
        return params

    @classmethod
    def from_option(cls, value):
        """The model a --model / ~model value names: a preset name (exp1, exp2), or the path of a
        model parameter file (`preset: NAME` and `field: value` lines, as fit_human_model writes
        fitted_model.yaml), its fields applied over its preset, as the C++ tools read it."""
        if value in ("exp1", "exp2") or not os.path.isfile(value):
            return cls.preset(value)
        try:
            with open(value) as f:
                doc = yaml.safe_load(f)
        except (OSError, yaml.YAMLError) as e:
            raise ModelError("%s: not a readable model parameter file: %s" % (value, e))
        if doc is None:
            doc = {}
        if not isinstance(doc, dict):
            raise ModelError("%s: a model parameter file is a mapping of names to values" % value)
        try:
            params = cls.preset(str(doc.get("preset", "exp1")))
        except ModelError as e:
            raise ModelError("%s: preset: %s" % (value, e))
        booleans = ("allow_place_at_current", "goal_attracts", "unknown_blocks_sight")
        for key, field in doc.items():
            if key == "preset":
                continue
            if key not in cls.FIELDS:
                raise ModelError("%s: unknown model parameter '%s'" % (value, key))
            if key in booleans:
                if not isinstance(field, bool):
                    raise ModelError("%s: %s: '%s' is not true or false" % (value, key, field))
                setattr(params, key, field)
                continue
            try:
                number = float(field)  # "inf" (as the tools write it) included
            except (TypeError, ValueError):
                raise ModelError("%s: %s: '%s' is not a number" % (value, key, field))
            if math.isnan(number):
                raise ModelError("%s: %s: NaN is not a value" % (value, key))
            setattr(params, key, number)
        return params


class State:
    """<curNode, curDir, visRobotLoc, pointToDir, robotsLeft>."""
    __slots__ = ("cur_node", "cur_dir", "vis_robot", "point_to", "robots_left")

    def __init__(self, cur_node, cur_dir, vis_robot=NO_VERTEX, point_to=POINT_NONE, robots_left=0):
        self.cur_node = cur_node
        self.cur_dir = cur_dir
        self.vis_robot = vis_robot
        self.point_to = point_to
        self.robots_left = robots_left

    def as_tuple(self):
        return (self.cur_node, self.cur_dir, self.vis_robot, self.point_to, self.robots_left)

    def __eq__(self, other):
        return self.as_tuple() == other.as_tuple()

    def __repr__(self):
        return "State(%d, %d, %d, %d, %d)" % self.as_tuple()


class HumanModel:
    def __init__(self, graph, visible, params=None):
        self.graph = graph
        self.visible = visible
        self.params = params or ModelParams()

    @classmethod
    def from_files(cls, graph_file, map_file, params=None):
        params = params or ModelParams()
        graph = load_graph_yaml(graph_file)
        grid = load_map_yaml(map_file)
        visible = visibility_table(graph, grid, params.visibility_range, params.unknown_blocks_sight)
        return cls(graph, visible, params)

    def visible_nodes(self, v):
        return [int(u) for u in np.flatnonzero(self.visible[v])]

    def attracting_node(self, cur, cur_dir, vis_robot, goal):
        """The node that draws the person as in Case 1: the tracked robot when it lies inside
        the visibility cone; else (Experiment 2's goal_attracts) the goal when it is visible,
        not the current node, and inside the cone; else NO_VERTEX (Case 2)."""
        cur_angle = bin_center_angle(cur_dir)
        cone = self.params.visibility_cone
        g = self.graph
        if vis_robot != NO_VERTEX and vis_robot != cur and \
                abs_angle_diff(g.node_angle(cur, vis_robot), cur_angle) < cone:
            return vis_robot
        if (self.params.goal_attracts and goal is not None and goal >= 0 and goal != cur and
                self.visible[cur, goal] and
                abs_angle_diff(g.node_angle(cur, goal), cur_angle) < cone):
            return goal
        return NO_VERTEX

    def motion(self, cur, cur_dir, vis_robot, point_to, goal=None):
        """[(next node, probability)] over adjacentNodes(cur) in id order."""
        g = self.graph
        adjacent = g.adjacent(cur)
        n = len(adjacent)
        if n == 0:
            raise ModelError("vertex %d has no adjacent nodes" % cur)
        if point_to == POINT_UNASSIGNED:
            raise ModelError("the person cannot move while the robot at %d has no arrow" % cur)
        if point_to != POINT_NONE and point_to not in adjacent:
            raise ModelError("pointToDir %d is not adjacent to %d" % (point_to, cur))
        cur_angle = bin_center_angle(cur_dir)
        target = self.attracting_node(cur, cur_dir, vis_robot, goal)
        if target != NO_VERTEX:
            # Case 1: the first adjacent node with the smallest angle difference to the target
            exp_dir = g.node_angle(cur, target)
            best, best_diff = None, math.inf
            for w in adjacent:
                d = abs_angle_diff(exp_dir, g.node_angle(cur, w))
                if d < best_diff:
                    best, best_diff = w, d
            follow = self.params.robot_follow_probability
            probs = {w: (1.0 - follow) / n for w in adjacent}
            probs[best] += follow / 2.0
            second = best if point_to == POINT_NONE else point_to  # confusing case: split
            probs[second] += follow / 2.0
            return [(w, probs[w]) for w in adjacent]
        # Case 2
        exp_dir = g.node_angle(cur, point_to) if point_to >= 0 else cur_angle
        two_var = 2.0 * self.params.gaussian_variance
        weights = [math.exp(-abs_angle_diff(g.node_angle(cur, w), exp_dir) ** 2 / two_var)
                   for w in adjacent]
        total = sum(weights)
        share = self.params.gaussian_share
        return [(w, share * wt / total + (1.0 - share) / n) for w, wt in zip(adjacent, weights)]

    def motion_for_state(self, state, goal=None):
        return self.motion(state.cur_node, state.cur_dir, state.vis_robot, state.point_to, goal)

    def move_to(self, s, next_node):
        """Alg. 1, with line 18 as the authors' code: the new direction is the one walked."""
        if s.vis_robot == NO_VERTEX:
            point_to, vis = POINT_NONE, NO_VERTEX
        elif s.vis_robot == next_node:
            point_to, vis = POINT_UNASSIGNED, NO_VERTEX
        elif not self.visible[next_node, s.vis_robot]:
            point_to, vis = POINT_NONE, NO_VERTEX
        else:
            point_to, vis = POINT_NONE, s.vis_robot
        new_dir = discretize_angle(self.graph.node_angle(s.cur_node, next_node))
        return State(next_node, new_dir, vis, point_to, s.robots_left)


def perceive(model, node, robots, warn=None):
    """(visRobotLoc, pointToDir) as a person at `node` sees the robots standing: `robots` is a
    list of (robot node, arrow's node or a negative value while it shows none, placement order).
    A robot at `node` gives pointToDir (its arrow's node, which must be adjacent; a robot without
    an arrow counts as no robot here); the most recently placed robot at another node visible
    from `node` gives visRobotLoc. warn(text) is told about an arrow to a node that is not
    adjacent (ignored). Used by the simulated_human node and the study's scripted participants."""
    point_to = POINT_NONE
    vis_robot, vis_order = NO_VERTEX, -1
    adjacent = model.graph.adjacent(node)
    for robot_node, arrow, order in robots:
        if robot_node == node:
            if arrow in adjacent:
                point_to = arrow
            elif arrow >= 0 and warn is not None:
                warn("the robot at %d points to %d, not adjacent; ignored" % (node, arrow))
        elif model.visible[node, robot_node] and order > vis_order:
            vis_robot, vis_order = robot_node, order
    return vis_robot, point_to


def sample(distribution, rng):
    """One draw from [(node, probability)] with a random.Random; the last positive outcome
    takes any rounding shortfall."""
    u = rng.random()
    cumulative = 0.0
    last = None
    for node, p in distribution:
        if p <= 0.0:
            continue
        last = node
        cumulative += p
        if u < cumulative:
            return node
    if last is None:
        raise ModelError("a motion distribution with no positive probability")
    return last


def make_rng(seed):
    return random.Random(seed)
