#!/usr/bin/python3
"""Seed inputs of the fuzz targets made from the project's own files (scripts/fuzz.sh runs it
into the fuzz build folder every run; nothing of it is committed):

- fuzz_map_loader: every maps/*.yaml followed by the separator of fuzz_map_loader.cpp and a
  24 x 24 crop of its image (the whole images are up to 1.2 MB); the small room below too.
- fuzz_graph_yaml: maps/graphs/*.yaml and the 4-vertex graph below.
- fuzz_instances_csv: the first rows of the reference instance files when ../shared is there.
- fuzz_decisions_csv: a few decisions on the 4-vertex graph of fuzz_decisions_csv.cpp.
- SEEDS/inputs/: a 4 m x 3 m room (room.yaml, room.pgm) and a 4-vertex graph (graph.yaml) on it,
  from which scripts/fuzz.sh makes the policy-file seeds with solve_policies.

Usage: make_seeds.py SEEDS_FOLDER (run from the checkout's top folder)."""
import glob
import os
import sys

import numpy as np

sys.path.insert(0, "src")
from multi_robot_guidance.pgm import pgm_bytes, read_pgm  # noqa: E402

SEPARATOR = b"\n#%IMAGE%#\n"  # test/fuzz/fuzz_map_loader.cpp: the map YAML, then the image
ROOM_YAML = ("image: room.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
GRAPH_YAML = ("- {id: 0, x: 1.0, y: 1.0, edges: [1, 3]}\n- {id: 1, x: 3.0, y: 1.0, edges: [0, 2]}\n"
              "- {id: 2, x: 3.0, y: 2.0, edges: [1, 3]}\n- {id: 3, x: 1.0, y: 2.0, edges: [2, 0]}\n")

# On the graph of fuzz_decisions_csv.cpp (edges 0-1, 1-2, 2-3, 0-2): a robot tracked, an arrow,
# UNASSIGNED, columns in another order with one more.
DECISIONS_CSV = ("participant,node,dir,vis_robot,point_to,goal,next\np1,0,0,-1,-2,3,1\np1,1,4,2,-2,3,2\n"
                 "p2,2,8,-1,3,0,3\np2,0,12,-1,-1,3,2\n")


def room_pgm(width=40, height=30):
    """A P5 room: free 254 inside a one-cell wall of 0."""
    pixels = np.full((height, width), 254, dtype=np.uint8)
    pixels[[0, -1], :] = 0
    pixels[:, [0, -1]] = 0
    return pgm_bytes(pixels)


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as handle:
        handle.write(data if isinstance(data, bytes) else data.encode())


def main(seeds):
    for yaml in sorted(glob.glob("maps/*.yaml")):
        with open(yaml, "rb") as handle:
            text = handle.read()
        image = next(line.split(":", 1)[1].strip() for line in text.decode().splitlines()
                     if line.startswith("image:"))
        pixels = read_pgm(os.path.join(os.path.dirname(yaml), image))
        h, w = pixels.shape
        crop = np.ascontiguousarray(pixels[h // 2 - 12:h // 2 + 12, w // 2 - 12:w // 2 + 12][::-1])
        write(os.path.join(seeds, "fuzz_map_loader", os.path.basename(yaml)), text + SEPARATOR + pgm_bytes(crop))
    write(os.path.join(seeds, "fuzz_map_loader", "room"), ROOM_YAML.encode() + SEPARATOR + room_pgm())
    for graph in sorted(glob.glob("maps/graphs/*.yaml")):
        with open(graph, "rb") as handle:
            write(os.path.join(seeds, "fuzz_graph_yaml", os.path.basename(graph)), handle.read())
    write(os.path.join(seeds, "fuzz_graph_yaml", "four_vertices.yaml"), GRAPH_YAML)
    for csv in sorted(glob.glob("../shared/reference/exp1/*_instances_*.csv")):
        with open(csv, "rb") as handle:
            rows = handle.read().splitlines(keepends=True)[:20]
        write(os.path.join(seeds, "fuzz_instances_csv", os.path.basename(csv)), b"".join(rows))
    os.makedirs(os.path.join(seeds, "fuzz_instances_csv"), exist_ok=True)
    os.makedirs(os.path.join(seeds, "fuzz_policy_file"), exist_ok=True)
    write(os.path.join(seeds, "fuzz_decisions_csv", "decisions.csv"), DECISIONS_CSV)
    write(os.path.join(seeds, "inputs", "room.yaml"), ROOM_YAML)
    write(os.path.join(seeds, "inputs", "room.pgm"), room_pgm())
    write(os.path.join(seeds, "inputs", "graph.yaml"), GRAPH_YAML)


if __name__ == "__main__":
    main(sys.argv[1])
