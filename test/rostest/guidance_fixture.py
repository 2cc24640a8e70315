#!/usr/bin/python3
"""Prepares the inputs of a rostest (guidance_controller.test, guidance_slow_solve.test) before
its nodes start.

Called by roslaunch through <param command="...">, which runs it while the launch file is read,
so the graph exists when policy_solver and the controllers start. Builds the graph of the given
project map with the build_graph CLI of this workspace into FIXTURE_DIR/graph.yaml and prints the
graph file's path (the parameter's value). With --building NX NY the map is first made by
make_building.py (NX x NY blocks of the project's grid, seed 1) as FIXTURE_DIR/building.yaml.
Exits non-zero, saying why, when it cannot.

usage: guidance_fixture.py FIXTURE_DIR MAP.yaml
       guidance_fixture.py FIXTURE_DIR --building NX NY
"""
import os
import subprocess
import sys

from multi_robot_guidance import make_building
from multi_robot_guidance.programs import find_program




def main():
    usage = "usage: guidance_fixture.py FIXTURE_DIR MAP.yaml | FIXTURE_DIR --building NX NY"
    if len(sys.argv) == 5 and sys.argv[2] == "--building":
        fixture_dir, map_file = sys.argv[1], os.path.join(sys.argv[1], "building.yaml")
        os.makedirs(fixture_dir, exist_ok=True)
        # make_building prints what it wrote: keep stdout for the graph's path alone
        saved, sys.stdout = sys.stdout, sys.stderr
        try:
            status = make_building.main(["make_building.py", "--blocks", sys.argv[3], sys.argv[4], "--out", map_file])
        finally:
            sys.stdout = saved
        if status not in (0, None) or not os.path.isfile(map_file):
            sys.exit("guidance_fixture.py: make_building failed (%s)" % status)
    elif len(sys.argv) == 3:
        fixture_dir, map_file = sys.argv[1], sys.argv[2]
    else:
        sys.exit(usage)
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
