#!/usr/bin/python3
"""Prepares the inputs of guidance_controller.test before its nodes start.

Called by roslaunch through <param command="...">, which runs it while the launch file is read,
so the graph exists when policy_solver and the controllers start. Builds the graph of the given
project map with the build_graph CLI of this workspace into FIXTURE_DIR and prints the graph
file's path (the parameter's value). Exits non-zero, saying why, when it cannot.

usage: guidance_fixture.py FIXTURE_DIR MAP.yaml
"""
import os
import subprocess
import sys

from multi_robot_guidance.programs import find_program




def main():
    if len(sys.argv) != 3:
        sys.exit("usage: guidance_fixture.py FIXTURE_DIR MAP.yaml")
    fixture_dir, map_file = sys.argv[1], sys.argv[2]
    build_graph = find_program("build_graph")
    if build_graph is None:
        sys.exit("guidance_fixture.py: build_graph not found under CMAKE_PREFIX_PATH "
                 "(build the workspace first)")
    os.makedirs(fixture_dir, exist_ok=True)
    graph_file = os.path.join(fixture_dir, "graph.yaml")
    result = subprocess.run([build_graph, "--map", map_file, "--out", graph_file],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0 or not os.path.isfile(graph_file):
        sys.exit("guidance_fixture.py: build_graph failed on %s:\n%s%s"
                 % (map_file, result.stdout, result.stderr))
    print(graph_file)


if __name__ == "__main__":
    main()
