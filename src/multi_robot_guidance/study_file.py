"""The study file of the browser study (Experiment 2 with real people, docs/study.md): what a
participant walks, and the between-subjects policy assignment and the instance order.

A YAML mapping; paths are relative to the study file:

    name: exp2_grid              # names the database file (letters, digits, _ and -)
    seed: 1                      # seeds the policy assignment and the instance order
    model: exp2                  # model preset of the heuristic controllers
    max_robots: 5
    walking_speed: 1.0           # m/s of the avatar
    time_limit: 300              # s per instance before it ends without the goal
    policy_solver_ns: /policy_solver   # where the `vi` controllers take their policies from
    conditions: [vi, heuristic]  # policies, assigned between subjects
    practice: {map: ..., graph: ..., start_node: 0, start_dir: 0, goal: 5, robots: 2}
    map: ../maps/grid.yaml
    graph: ../maps/graphs/grid.yaml
    instances:                   # walked by every participant, in a counterbalanced order
      - {start_node: 0, start_dir: 0, goal: 48, robots: 1}
    questions:                   # after every instance, answered 1..scale
      - {id: sure, text: "How sure were you of the way?", low: not at all, high: completely}

The practice run uses the `heuristic` policy on its own map (no solver needed) unless it names
`policy`.
"""
import hashlib
import math
import os
import random
import re

import yaml

from multi_robot_guidance import human_model as hm

POLICIES = ("vi", "heuristic")
DEFAULT_QUESTIONS = [
    {"id": "sure", "text": "How sure were you of the way?", "low": "not at all sure",
     "high": "completely sure"},
    {"id": "helpful", "text": "How helpful were the robots?", "low": "not at all helpful",
     "high": "very helpful"},
]


class StudyError(ValueError):
    pass


class Route:
    """One walk: a map and graph, the instance and the policy that guides it."""

    def __init__(self, map_file, graph_file, start_node, start_dir, goal, robots):
        self.map_file, self.graph_file = map_file, graph_file
        self.start_node, self.start_dir = start_node, start_dir
        self.goal, self.robots = goal, robots

    def as_dict(self):
        return {"start_node": self.start_node, "start_dir": self.start_dir, "goal": self.goal,
                "robots": self.robots}


def _int_field(where, entry, key, low, high, default=None):
    value = entry.get(key, default)
    if value is None:
        raise StudyError("%s: '%s' is missing" % (where, key))
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise StudyError("%s: '%s' must be an integer in %d..%d, got %r" % (where, key, low, high, value))
    return value


class Study:
    def __init__(self, path):
        self.path = os.path.abspath(path)
        try:
            with open(self.path) as f:
                raw = f.read()
            doc = yaml.safe_load(raw)
        except OSError as e:
            raise StudyError("%s: cannot read the study file (%s)" % (path, e.strerror))
        except yaml.YAMLError as e:
            raise StudyError("%s: not valid YAML (%s)" % (path, e))
        if not isinstance(doc, dict):
            raise StudyError("%s: a study file must be a YAML mapping" % path)
        self.digest = hashlib.sha256(raw.encode("utf-8")).hexdigest()
        known = {"name", "seed", "model", "max_robots", "walking_speed", "time_limit",
                 "policy_solver_ns", "conditions", "practice", "map", "graph", "instances",
                 "questions", "scale"}
        unknown = sorted(set(doc) - known)
        if unknown:
            raise StudyError("%s: unknown key(s) %s (known: %s)" % (path, ", ".join(unknown),
                                                                   ", ".join(sorted(known))))
        self.name = str(doc.get("name", os.path.splitext(os.path.basename(path))[0]))
        if not re.fullmatch(r"[A-Za-z0-9_-]+", self.name):
            raise StudyError("%s: 'name' may hold only letters, digits, _ and -, got %r" % (path, self.name))
        self.seed = _int_field(path, doc, "seed", 0, 2 ** 31 - 1, 0)
        self.model = str(doc.get("model", "exp2"))
        hm.ModelParams.preset(self.model)  # raises on an unknown preset
        self.max_robots = _int_field(path, doc, "max_robots", 1, 20, 5)
        self.scale = _int_field(path, doc, "scale", 2, 11, 7)
        self.walking_speed = self._positive(doc, "walking_speed", 1.0)
        self.time_limit = self._positive(doc, "time_limit", 300.0)
        self.policy_solver_ns = str(doc.get("policy_solver_ns", "/policy_solver"))
        self.conditions = doc.get("conditions", ["vi", "heuristic"])
        if (not isinstance(self.conditions, list) or not self.conditions or
                any(c not in POLICIES for c in self.conditions)):
            raise StudyError("%s: 'conditions' must be a non-empty list of %s, got %r"
                             % (path, " / ".join(POLICIES), self.conditions))
        self.map_file = self._file(doc, "map")
        self.graph_file = self._file(doc, "graph")
        graph = hm.load_graph_yaml(self.graph_file)
        instances = doc.get("instances")
        if not isinstance(instances, list) or not instances:
            raise StudyError("%s: 'instances' must be a non-empty list" % path)
        self.instances = [self._route("%s: instance %d" % (path, i), e, self.map_file,
                                      self.graph_file, graph) for i, e in enumerate(instances)]
        practice = doc.get("practice")
        if not isinstance(practice, dict):
            raise StudyError("%s: 'practice' must be a mapping {map, graph, start_node, ...}" % path)
        pmap, pgraph = self._file(practice, "map"), self._file(practice, "graph")
        self.practice = self._route(path + ": practice", practice, pmap, pgraph,
                                    hm.load_graph_yaml(pgraph))
        self.practice_policy = str(practice.get("policy", "heuristic"))
        if self.practice_policy not in POLICIES:
            raise StudyError("%s: practice 'policy' must be one of %s" % (path, ", ".join(POLICIES)))
        self.questions = doc.get("questions", DEFAULT_QUESTIONS)
        if not isinstance(self.questions, list) or not self.questions:
            raise StudyError("%s: 'questions' must be a non-empty list" % path)
        ids = set()
        for i, q in enumerate(self.questions):
            if not isinstance(q, dict) or not q.get("id") or not q.get("text"):
                raise StudyError("%s: question %d needs an 'id' and a 'text'" % (path, i))
            if q["id"] in ids:
                raise StudyError("%s: question id %r twice" % (path, q["id"]))
            ids.add(q["id"])

    def _positive(self, doc, key, default):
        value = doc.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0 \
                or not math.isfinite(value):
            raise StudyError("%s: '%s' must be a positive number, got %r" % (self.path, key, value))
        return float(value)

    def _file(self, doc, key):
        if not doc.get(key):
            raise StudyError("%s: '%s' (a file) is missing" % (self.path, key))
        full = os.path.normpath(os.path.join(os.path.dirname(self.path), str(doc[key])))
        if not os.path.isfile(full):
            raise StudyError("%s: '%s' names %s, which does not exist" % (self.path, key, full))
        return full

    def _route(self, where, entry, map_file, graph_file, graph):
        if not isinstance(entry, dict):
            raise StudyError("%s: must be a mapping {start_node, start_dir, goal, robots}" % where)
        n = graph.num_vertices()
        start = _int_field(where, entry, "start_node", 0, n - 1)
        goal = _int_field(where, entry, "goal", 0, n - 1)
        if start == goal:
            raise StudyError("%s: start_node and goal are both %d" % (where, start))
        return Route(map_file, graph_file, start,
                     _int_field(where, entry, "start_dir", 0, hm.NUM_DIRECTIONS - 1, 0), goal,
                     _int_field(where, entry, "robots", 0, self.max_robots))

    # ---- between subjects and within --------------------------------------------------------

    def condition(self, index):
        """The policy of the index-th participant enrolled: each block of len(conditions)
        participants gets every condition once, in an order drawn from the seed and the block."""
        k = len(self.conditions)
        block = list(self.conditions)
        random.Random("%d:conditions:%d" % (self.seed, index // k)).shuffle(block)
        return block[index % k]

    def instance_order(self, index):
        """The instance indices in the order the index-th participant walks them: row
        index mod rows of a balanced Latin square (Williams design: every instance comes at
        every position, and follows every other instance, equally often over the rows; 2n rows
        for an odd number n of instances), with the instances relabelled by a permutation drawn
        from the seed."""
        n = len(self.instances)
        first, low, high = [0], 1, n - 1
        while len(first) < n:
            first.append(low)
            low += 1
            if len(first) < n:
                first.append(high)
                high -= 1
        rows = [[(f + r) % n for f in first] for r in range(n)]
        if n % 2 == 1:
            rows += [list(reversed(row)) for row in rows]
        labels = list(range(n))
        random.Random("%d:instances" % self.seed).shuffle(labels)
        return [labels[i] for i in rows[index % len(rows)]]

    def completion_code(self, pid):
        """The code shown on the end page: the same for the same study, seed and participant."""
        digest = hashlib.sha256(("%s:%d:%s" % (self.name, self.seed, pid)).encode("utf-8"))
        return digest.hexdigest()[:10].upper()
