#!/usr/bin/python3
"""Writes the parameter tables of the docs and the config defaults files from the parameter
field lists (make docs).

  generate_parameter_docs.py [--print-parameters PATH] [--check]

Runs the print_parameters tool (every parameter struct's fields as JSON) and rewrites
  (a) in docs/*.md, each table between `<!-- BEGIN GENERATED: STRUCT -->` and
      `<!-- END GENERATED -->` (STRUCT: GraphBuilderParams, ModelParams, ...), and
  (b) config/graph_builder.yaml and config/guidance.yaml (CONFIGS below): the struct fields at
      their defaults plus the nodes' own parameters, whose defaults and meanings are read from
      the parameter tables of docs/nodes.md (`| `~name` | type | `default` | meaning |`).

Every file is written to a temporary file beside it and renamed, and only when it changes.
--check writes nothing and exits 1 naming each file that differs from what it would write
(test/python/test_parameter_docs.py). print_parameters is found by --print-parameters, then
$MRG_PRINT_PARAMETERS, PATH, the devel spaces on CMAKE_PREFIX_PATH, and build*/devel of this
checkout. Exit status: 0 done (or up to date), 1 out of date (--check) or a failure, 2 bad
command line.
"""
import argparse
import difflib
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import textwrap

import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), ".."))
TOOL = "print_parameters"
BEGIN_RE = re.compile(r"^<!-- BEGIN GENERATED: (\w+) -->$")
END_LINE = "<!-- END GENERATED -->"
NODES_DOC = "docs/nodes.md"

# The generated defaults files: what each is for (the header) and its sections, in order:
#   ("node", NODE, [own parameters of NODE, documented in docs/nodes.md])
#   ("struct", STRUCT, comment)             every field at its default
#   ("commented", STRUCT, comment)          every field, commented out (the preset decides them)
CONFIGS = [
    ("config/graph_builder.yaml", [
        "graph_builder parameters (launch/graph_builder.launch loads this file: its config",
        "argument). ~preset decides the graph building and preprocessing values (paper: the",
        "paper's, slam: for a SLAM-made map; docs/real_maps.md); they are listed below, commented",
        "out, at paper's values. A parameter file of your own holds `preset:` and the fields to",
        "change, in this format (name: value), and is read alike by build_graph --config FILE,",
        "check_graph --config FILE, scripts/real_map_pipeline.sh --config FILE and this node",
        "(graph_builder.launch config:=FILE). ~map_file, ~graph_file and ~images_dir are set by",
        "the launch file.",
    ], [
        ("node", "graph_builder", ["preset", "frame_id", "publish_voronoi", "publish_critical_lines"]),
        ("commented", "GraphBuilderParams", "Graph building (GraphBuilderParams; the preset's values unless set)"),
        ("commented", "PreprocessParams", "Map preprocessing (PreprocessParams; 0 / false: off)"),
    ]),
    ("config/guidance.yaml", [
        "policy_solver parameters at their defaults (launch/guidance.launch loads this file into",
        "the solver). They define the problem the policies are solved for (model, max_robots) and",
        "how it is solved; the guidance controller takes the problem from the solver's policy",
        "index. ~map_file, ~graph_file, ~policy_dir and ~goals are set by the launch file.",
    ], [
        ("node", "policy_solver", ["max_robots", "model"]),
        ("commented", "ModelParams",
         "Model (ModelParams; the same names as solve_policies' flags). Left out here so that\n"
         "~model decides them; set one to override the preset. The values are exp1's."),
        ("struct", "ValueIterationParams", "Value iteration (ValueIterationParams)"),
        ("node", "policy_solver", ["threads", "reuse"]),
    ]),
    ("config/guidance_controller.yaml", [
        "guidance_controller parameters at their defaults (launch/guidance.launch loads this file",
        "into the controller). With ~policy vi the controller needs no map, graph or model",
        "parameters: it takes them from the policy solver's index, and refuses to start when one",
        "given to it disagrees. ~policy and ~policy_solver_ns are set by the launch file.",
    ], [
        ("node", "guidance_controller", ["frame_id", "use_tf", "person_frame", "tf_rate", "policy_timeout",
                                         "pose_margin"]),
        ("struct", "PersonTrackParams", "Poses -> nodes (PersonTrackParams)"),
    ]),
]


class GenerateError(Exception):
    pass


# ---- print_parameters -----------------------------------------------------------------------

def find_print_parameters(explicit=None):
    candidates = []
    if explicit:
        return explicit
    if os.environ.get("MRG_PRINT_PARAMETERS"):
        return os.environ["MRG_PRINT_PARAMETERS"]
    on_path = shutil.which(TOOL)
    if on_path:
        candidates.append(on_path)
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            candidates.append(os.path.join(prefix, "lib", "multi_robot_guidance", TOOL))
    candidates += sorted(glob.glob(os.path.join(REPO, "build*", "devel", "lib", "multi_robot_guidance", TOOL)))
    candidates += sorted(glob.glob(os.path.join(REPO, "build*", "src", TOOL)))  # plain CMake build
    for candidate in candidates:
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    return None


def load_structs(tool):
    """{struct: {preset or None: [field dicts]}} from the tool's JSON."""
    try:
        out = subprocess.run([tool], check=True, stdout=subprocess.PIPE, universal_newlines=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        raise GenerateError("%s failed: %s" % (tool, e))
    structs = {}
    for entry in json.loads(out):
        structs.setdefault(entry["struct"], {})[entry["preset"]] = entry["fields"]
    return structs


def default_fields(structs, name):
    """The fields of a struct: its only list, or its first preset's (ModelParams: exp1)."""
    if name not in structs:
        raise GenerateError("print_parameters lists no struct %s" % name)
    lists = structs[name]
    return lists[None] if None in lists else next(iter(lists.values()))


# ---- values as text ---------------------------------------------------------------------------

def pi_fraction(value):
    """'pi/3', '2 pi/3' for a value that is such a fraction of pi (denominator <= 12), else None."""
    for den in range(1, 13):
        num = value * den / math.pi
        if abs(num - round(num)) < 1e-9 and 0 < abs(round(num)) <= 2:
            num = int(round(num))
            return ("pi" if num == 1 else "%d pi" % num) + ("" if den == 1 else "/%d" % den)
    return None


def unit_text(unit):
    """' m', ' rad', ' per 100 m^2' (for '1/(100 m^2)'), '' for none."""
    if not unit:
        return ""
    match = re.fullmatch(r"1/\((.*)\)", unit)
    return " per " + match.group(1) if match else " " + unit


def doc_value(field, value=None, text=None):
    """A default for a table: '0.3 m', 'true', '1.047 rad (pi/3)', '1.745 rad (100 deg)'."""
    text = field["default_text"] if text is None else text
    value = field["default"] if value is None else value
    if field["kind"] == "flag":
        return text
    if field["unit"] == "rad" and isinstance(value, (int, float)) and value:
        fraction = pi_fraction(value)
        note = fraction if fraction else "%.4g deg" % (value * 180 / math.pi)
        return "%.4g rad (%s)" % (value, note)
    return text + unit_text(field["unit"])


def bound_text(value, field):
    if field["unit"] == "rad" and value and pi_fraction(value):
        return pi_fraction(value)
    if float(value).is_integer():
        exponent = math.log10(abs(value)) if value else 0
        if abs(value) >= 1e6 and exponent.is_integer():
            return ("-" if value < 0 else "") + "1e%d" % exponent
        return str(int(value))
    return repr(value)


def doc_bounds(field):
    if field["kind"] == "flag":
        return ""
    low, high = field["min"], field["max"]
    if low is None and high is None:
        return ""
    if high is None:
        return ">= " + bound_text(low, field)
    if low is None:
        return "<= " + bound_text(high, field)
    return "[%s, %s]" % (bound_text(low, field), bound_text(high, field))


def md_cell(text):
    return text.replace("|", "\\|")


# ---- (a) the tables -------------------------------------------------------------------------

def struct_table(structs, name):
    if name not in structs:
        raise GenerateError("no struct %s in print_parameters' output" % name)
    lists = structs[name]
    presets = [p for p in lists if p is not None]
    if presets:
        base, others = presets[0], presets[1:]
        head = "| parameter | kind | default (%s) | %s | bounds | meaning |" % (base, " | ".join(others))
        rule = "|---|---|---|" + "---|" * len(others) + "---|---|"
        rows = [head, rule]
        for i, field in enumerate(lists[base]):
            cells = ["`%s`" % field["name"], field["kind"], doc_value(field)]
            for preset in others:
                other = lists[preset][i]
                same = other["default_text"] == field["default_text"]
                cells.append("" if same else doc_value(other))
            cells += [doc_bounds(field), md_cell(field["description"])]
            rows.append("| " + " | ".join(cells) + " |")
        return rows
    rows = ["| parameter | kind | default | bounds | meaning |", "|---|---|---|---|---|"]
    for field in lists[None]:
        cells = ["`%s`" % field["name"], field["kind"], doc_value(field), doc_bounds(field),
                 md_cell(field["description"])]
        rows.append("| " + " | ".join(cells) + " |")
    return rows


def render_doc(text, structs, path):
    """The page with every generated table rewritten; the structs it names."""
    lines = text.split("\n")
    out, named = [], []
    i = 0
    while i < len(lines):
        match = BEGIN_RE.match(lines[i])
        out.append(lines[i])
        i += 1
        if not match:
            continue
        name = match.group(1)
        named.append(name)
        end = i
        while end < len(lines) and lines[end] != END_LINE:
            if BEGIN_RE.match(lines[end]):
                break
            end += 1
        if end == len(lines) or lines[end] != END_LINE:
            raise GenerateError("%s: '%s' has no '%s' after it" % (path, lines[i - 1], END_LINE))
        out += [""] + struct_table(structs, name) + ["", END_LINE]
        i = end + 1
    return "\n".join(out), named


# ---- (b) the config files -------------------------------------------------------------------

NODE_HEADING_RE = re.compile(r"^## (\w+)\s*$")
PARAM_ROW_RE = re.compile(r"^\|\s*`~(\w+)`\s*\|\s*(\w+)\s*\|\s*(.*?)\s*\|\s*(.*?)\s*\|\s*$")


def node_parameters(doc_text):
    """{node: {name: {"type", "default" (None: required), "meaning"}}} from docs/nodes.md: the
    rows `| `~name` | type | `default` | meaning |` of each `## node` section."""
    nodes, node = {}, None
    for line in doc_text.split("\n"):
        heading = NODE_HEADING_RE.match(line)
        if heading:
            node = heading.group(1)
            continue
        if line.startswith("## "):
            node = None
        row = PARAM_ROW_RE.match(line)
        if node and row:
            name, kind, default, meaning = row.groups()
            code = re.fullmatch(r"`([^`]*)`", default)
            value = yaml.safe_load(code.group(1)) if code else None
            if code and code.group(1) == '""':
                value = ""
            nodes.setdefault(node, {})[name] = {"type": kind, "default": value, "meaning": meaning,
                                                "required": code is None}
    return nodes


def node_structs(doc_text):
    """{node: [struct names]}: the parameter structs a node section links to after 'Besides
    these' in docs/nodes.md."""
    result, node = {}, None
    for paragraph in re.split(r"\n\s*\n", doc_text):
        for line in paragraph.split("\n"):
            heading = NODE_HEADING_RE.match(line)
            if heading:
                node = heading.group(1)
            elif line.startswith("## "):
                node = None
        if node and paragraph.lstrip().startswith("Besides these"):
            result.setdefault(node, []).extend(re.findall(r"\[(\w+Params|\w+Options)\]", paragraph))
    return result


def yaml_scalar(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    text = str(value)
    if text == "" or yaml.safe_load(text) != text or text != text.strip():
        return json.dumps(text)
    return text


def plain_meaning(markdown):
    return re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", markdown).replace("`", "")


def comment_lines(text):
    """'# ' lines, long ones wrapped at 99 characters."""
    lines = []
    for line in text.split("\n"):
        lines += ["# " + part for part in textwrap.wrap(line, 97)] if line else ["#"]
    return lines


def field_comment(field):
    return comment_lines("%s%s" % (field["description"], " [%s]" % field["unit"] if field["unit"] else ""))


def render_config(path, header, sections, structs, params):
    out = ["# GENERATED by scripts/generate_parameter_docs.py (make docs) from the parameter field",
           "# lists (print_parameters) and the node parameter tables of docs/nodes.md: edit those,",
           "# not this file.", "#"]
    out += comment_lines("\n".join(header))
    for kind, name, extra in sections:
        out.append("")
        if kind == "node":
            documented = params.get(name, {})
            out.append("# %s" % name)
            for key in extra:
                if key not in documented:
                    raise GenerateError("%s: ~%s of %s is not in the parameter table of %s"
                                        % (path, key, name, NODES_DOC))
                entry = documented[key]
                if entry["required"]:
                    raise GenerateError("%s: ~%s of %s has no default in %s" % (path, key, name, NODES_DOC))
                out += comment_lines(plain_meaning(entry["meaning"]))
                out.append("%s: %s" % (key, yaml_scalar(entry["default"])))
        else:
            out += comment_lines(extra)
            for field in default_fields(structs, name):
                out += field_comment(field)
                line = "%s: %s" % (field["name"], field["default_text"])
                out.append("# " + line if kind == "commented" else line)
    return "\n".join(out) + "\n"


# ---- writing --------------------------------------------------------------------------------

def write_atomically(path, text):
    folder = os.path.dirname(path)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        mode = os.stat(path).st_mode & 0o777 if os.path.exists(path) else 0o644
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def outputs(structs):
    """{repository path: the text it should have}."""
    result = {}
    with open(os.path.join(REPO, NODES_DOC), encoding="utf-8") as f:
        nodes_text = f.read()
    for doc in sorted(glob.glob(os.path.join(REPO, "docs", "*.md"))):
        rel = os.path.relpath(doc, REPO)
        with open(doc, encoding="utf-8") as f:
            text = f.read()
        new, named = render_doc(text, structs, rel)
        if named:
            result[rel] = new
            if rel == NODES_DOC:
                nodes_text = new
    params = node_parameters(nodes_text)
    for path, header, sections in CONFIGS:
        result[path] = render_config(path, header, sections, structs, params)
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--print-parameters", metavar="PATH", help="the print_parameters executable")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 when a file differs from what would be written")
    args = parser.parse_args(argv)
    tool = find_print_parameters(args.print_parameters)
    if not tool:
        print("generate_parameter_docs: %s not found (make build first, or --print-parameters PATH)"
              % TOOL, file=sys.stderr)
        return 1
    try:
        wanted = outputs(load_structs(tool))
    except (GenerateError, OSError, ValueError, yaml.YAMLError) as e:
        print("generate_parameter_docs: %s" % e, file=sys.stderr)
        return 1
    stale = []
    for rel, text in sorted(wanted.items()):
        path = os.path.join(REPO, rel)
        current = None
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                current = f.read()
        if current == text:
            continue
        stale.append(rel)
        if args.check:
            diff = difflib.unified_diff((current or "").splitlines(True), text.splitlines(True),
                                        rel + " (committed)", rel + " (generated)", n=1)
            sys.stdout.writelines(diff)
        else:
            write_atomically(path, text)
            print("generate_parameter_docs: wrote %s" % rel)
    if args.check and stale:
        print("generate_parameter_docs: out of date: %s (run make docs)" % ", ".join(stale), file=sys.stderr)
        return 1
    if not stale:
        print("generate_parameter_docs: up to date (%d files)" % len(wanted))
    return 0


if __name__ == "__main__":
    sys.exit(main())
