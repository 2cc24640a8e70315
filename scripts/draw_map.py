#!/usr/bin/python3
"""Draw an occupancy-grid map (map_server YAML + PGM) from a short text description;
`draw_map.py --help` gives the format.

The command-line entry point of multi_robot_guidance.draw_map (src/multi_robot_guidance/draw_map.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.draw_map import main

if __name__ == "__main__":
    sys.exit(main(sys.argv))
