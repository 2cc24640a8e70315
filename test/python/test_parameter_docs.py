#!/usr/bin/python3
"""The generated parameter docs and config files are what the generator writes, and every
config/*.yaml holds only parameters its node knows, of the right kind and inside the bounds.

1. scripts/generate_parameter_docs.py --check passes: the tables between the GENERATED markers
   in docs/*.md and config/graph_builder.yaml, config/guidance.yaml are up to date with the
   parameter field lists (run `make docs` after changing a field).
2. Each config/*.yaml loaded by a launch file: every key is a parameter of each node that loads
   it (the field lists print_parameters prints for the structs the node's section of
   docs/nodes.md links after "Besides these", plus the node's own parameters in its table
   there), with a value of the right kind (flag: bool, integer: int, real: a number or "inf"
   where unbounded above; the node table's string / int / double / bool) within the bounds.
   A key is checked against the union of the nodes that load the file (guidance.yaml feeds
   both policy_solver and guidance_controller).

print_parameters is found as the generator finds it ($MRG_PRINT_PARAMETERS, PATH, the devel
space on CMAKE_PREFIX_PATH that ctest's env.sh sets, build*/devel of the checkout); without it
the tests skip.
"""
import glob
import importlib.util
import os
import re
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ElementTree

import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GENERATOR = os.path.join(REPO, "scripts", "generate_parameter_docs.py")


def load_generator():
    spec = importlib.util.spec_from_file_location("generate_parameter_docs", GENERATOR)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


gen = load_generator()
TOOL = gen.find_print_parameters()


def read(rel):
    with open(os.path.join(REPO, rel), encoding="utf-8") as f:
        return f.read()


def launch_loads():
    """{config repository path: set of node types that load it} from launch/*.launch and
    test/rostest/*.test (`<rosparam command="load" file=".../config/X.yaml">` in a node,
    `$(arg NAME)` resolved to the argument's default)."""
    loads = {}
    files = sorted(glob.glob(os.path.join(REPO, "launch", "*.launch")))
    files += sorted(glob.glob(os.path.join(REPO, "test", "rostest", "*.test")))
    for path in files:
        root = ElementTree.parse(path).getroot()
        args = {a.get("name"): a.get("default", a.get("value", "")) for a in root.iter("arg")}
        for node in root.iter("node"):
            for rosparam in node.iter("rosparam"):
                if rosparam.get("command", "load") != "load" or not rosparam.get("file"):
                    continue
                target = re.sub(r"\$\(arg (\w+)\)", lambda m: args.get(m.group(1), ""), rosparam.get("file"))
                match = re.search(r"(config/[\w.-]+\.yaml)$", target)
                if match:
                    loads.setdefault(match.group(1), set()).add(node.get("type"))
    return loads


def kind_problem(name, value, kind, low=None, high=None):
    """Why `value` is no good for a parameter of this kind and bounds, or None."""
    if kind in ("flag", "bool"):
        return None if isinstance(value, bool) else "%s: %r is not a boolean" % (name, value)
    if kind in ("integer", "int"):
        if isinstance(value, bool) or not isinstance(value, int):
            return "%s: %r is not an integer" % (name, value)
    elif kind in ("real", "double"):
        if value == "inf" and kind == "real" and high is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return "%s: %r is not a number" % (name, value)
    elif kind == "string":
        return None if isinstance(value, str) else "%s: %r is not a string" % (name, value)
    else:
        return "%s: unknown kind %s" % (name, kind)
    if low is not None and value < low:
        return "%s: %r is below %r" % (name, value, low)
    if high is not None and value > high:
        return "%s: %r is above %r" % (name, value, high)
    return None


def struct_problems(values, fields, where):
    by_name = {f["name"]: f for f in fields}
    problems = []
    for key, value in (values or {}).items():
        if key not in by_name:
            problems.append("%s: %s is not a parameter" % (where, key))
            continue
        f = by_name[key]
        problem = kind_problem(key, value, f["kind"], f["min"], f["max"])
        if problem:
            problems.append("%s: %s" % (where, problem))
    return problems


def node_config_problems(rel, values, nodes, structs, own, linked):
    """Every key of `values` against the parameters of the nodes that load the file."""
    known = {}
    for node in sorted(nodes):
        for name, entry in own.get(node, {}).items():
            known.setdefault(name, ("own", entry))
        for struct in linked.get(node, []):
            for f in gen.default_fields(structs, struct):
                known.setdefault(f["name"], ("field", f))
    problems = []
    for key, value in (values or {}).items():
        if key not in known:
            problems.append("%s: %s is not a parameter of %s" % (rel, key, ", ".join(sorted(nodes))))
            continue
        what, entry = known[key]
        if what == "own":
            problem = kind_problem(key, value, entry["type"])
        else:
            problem = kind_problem(key, value, entry["kind"], entry["min"], entry["max"])
        if problem:
            problems.append("%s: %s" % (rel, problem))
    return problems


@unittest.skipIf(TOOL is None, "print_parameters is not built (make build)")
class ParameterDocsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.structs = gen.load_structs(TOOL)
        nodes_text = read(gen.NODES_DOC)
        cls.own = gen.node_parameters(nodes_text)
        cls.linked = gen.node_structs(nodes_text)

    def test_generated_files_are_up_to_date(self):
        result = subprocess.run([sys.executable, GENERATOR, "--check", "--print-parameters", TOOL],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        self.assertEqual(result.returncode, 0, "run `make docs`:\n" + result.stdout)

    def test_every_struct_has_a_table(self):
        named = []
        for doc in glob.glob(os.path.join(REPO, "docs", "*.md")):
            named += gen.render_doc(read(os.path.relpath(doc, REPO)), self.structs, doc)[1]
        self.assertEqual(sorted(set(named)), sorted(self.structs))
        self.assertEqual(len(named), len(set(named)), "a struct's table appears twice: %s" % named)

    def test_node_tables_parsed(self):
        for node in ("map_publisher", "graph_builder", "policy_solver", "guidance_controller",
                     "simulated_human"):
            self.assertIn(node, self.own)
        self.assertEqual(self.own["graph_builder"]["publish_voronoi"]["default"], True)
        self.assertEqual(self.linked["graph_builder"], ["GraphBuilderParams", "PreprocessParams"])
        self.assertIn("ValueIterationParams", self.linked["policy_solver"])

    def test_configs_hold_known_parameters_of_the_right_kind(self):
        loads = launch_loads()
        problems = []
        for path in sorted(glob.glob(os.path.join(REPO, "config", "*.yaml"))):
            rel = os.path.relpath(path, REPO)
            values = yaml.safe_load(read(rel))
            if rel not in loads:
                problems.append("%s is loaded by no launch file" % rel)
                continue
            problems += node_config_problems(rel, values, loads[rel], self.structs, self.own, self.linked)
        self.assertEqual(problems, [], "\n".join(problems))
        self.assertEqual(loads.get("config/guidance.yaml"), {"policy_solver"})
        self.assertEqual(loads.get("config/guidance_controller.yaml"), {"guidance_controller"})
        self.assertIn("graph_builder", loads.get("config/graph_builder.yaml", set()))

    def test_the_check_catches_bad_values(self):
        nodes = {"policy_solver", "guidance_controller"}
        bad = {"gamma": 2.0, "bogus": 1, "in_place": 1, "max_sweeps": 1.5, "frame_id": 3,
               "visibility_range": "inf", "tf_rate": 5}
        problems = node_config_problems("x.yaml", bad, nodes, self.structs, self.own, self.linked)
        text = "\n".join(problems)
        for name in ("gamma", "bogus", "in_place", "max_sweeps", "frame_id"):
            self.assertIn(name, text)
        self.assertNotIn("visibility_range", text)
        self.assertNotIn("tf_rate", text)


if __name__ == "__main__":
    unittest.main()
