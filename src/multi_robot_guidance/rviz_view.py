"""rviz_view: starts rviz with one of the package's configs (rviz/graph.rviz,
rviz/guidance.rviz) whose top-down view is fitted to the map given, so a map of any extent is
seen whole instead of the project maps' fixed window. The launch files run it for rviz:=true.

  rviz_view --map MAP.yaml --config TEMPLATE.rviz [--out FILE] [--no-start]

The fitted config is written (atomically) to --out, by default
~/.ros/multi_robot_guidance/rviz/<map>_<template>.rviz, then rviz is started on it (exec).
ROS arguments (__name:=..., remappings) are ignored. Exit status 2 for a bad command line or a
map or config that cannot be read.
"""
import argparse
import os
import sys

import yaml

from multi_robot_guidance import human_model as hm
from multi_robot_guidance.files import write_atomically

# The part of rviz's window the 3-D view gets with the configs' geometry (1200 x 900 window,
# the Displays panel on the left, tool and status bars), and the margin left around the map.
VIEW_PIXELS = (850, 780)
MARGIN = 0.9


def map_extent(grid):
    """(x_min, y_min, x_max, y_max) in metres of a hm.GridMap (no origin rotation)."""
    return (grid.origin_x, grid.origin_y, grid.origin_x + grid.width * grid.resolution,
            grid.origin_y + grid.height * grid.resolution)


def fit_view(config, extent, pixels=VIEW_PIXELS):
    """The rviz config (a dict) with its current view centred on `extent` and scaled (pixels
    per metre) so the whole extent fits; every other setting is kept."""
    x0, y0, x1, y1 = extent
    width, height = max(x1 - x0, 1e-3), max(y1 - y0, 1e-3)
    view = config["Visualization Manager"]["Views"]["Current"]
    view["X"] = round((x0 + x1) / 2.0, 3)
    view["Y"] = round((y0 + y1) / 2.0, 3)
    view["Scale"] = round(MARGIN * min(pixels[0] / width, pixels[1] / height), 4)
    return config


def default_out(map_file, config_file):
    stem = lambda p: os.path.splitext(os.path.basename(p))[0]
    folder = os.path.join(os.path.expanduser("~"), ".ros", "multi_robot_guidance", "rviz")
    return os.path.join(folder, "%s_%s.rviz" % (stem(map_file), stem(config_file)))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    argv = [a for a in argv if ":=" not in a]  # roslaunch's __name:=, __log:= and remappings
    parser = argparse.ArgumentParser(
        prog="rviz_view", usage="rosrun multi_robot_guidance rviz_view --map MAP.yaml --config TEMPLATE.rviz "
        "[--out FILE] [--no-start]",
        description="Starts rviz with TEMPLATE.rviz, its top-down view fitted to the map. "
        "Reference: docs/nodes.md#rviz_view")
    parser.add_argument("--map", required=True, help="map YAML (map_server format)")
    parser.add_argument("--config", required=True, help="rviz config to fit (rviz/guidance.rviz ...)")
    parser.add_argument("--out", help="where the fitted config goes")
    parser.add_argument("--no-start", action="store_true", help="write the config only")
    args = parser.parse_args(argv)
    try:
        grid = hm.load_map_yaml(args.map)
        with open(args.config) as f:
            config = yaml.safe_load(f)
        config = fit_view(config, map_extent(grid))
    except (hm.ModelError, OSError, KeyError, TypeError, yaml.YAMLError) as e:
        print("rviz_view: %s" % e, file=sys.stderr)
        return 2
    out = args.out or default_out(args.map, args.config)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    write_atomically(out, yaml.safe_dump(config, default_flow_style=False, sort_keys=False))
    print("rviz_view: %s, view fitted to %s" % (out, args.map))
    if args.no_start:
        return 0
    sys.stdout.flush()
    try:
        os.execvp("rviz", ["rviz", "-d", out])
    except OSError as e:
        print("rviz_view: cannot start rviz (%s); scripts/install_deps.sh installs it "
              "(Debian package rviz)" % e, file=sys.stderr)
        return 1
