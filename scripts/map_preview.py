#!/usr/bin/python3
"""Write a PNG preview of a map_server map (YAML + 8-bit PGM), e.g. for the docs.

The command-line entry point of multi_robot_guidance.map_preview (src/multi_robot_guidance/map_preview.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.map_preview import main

if __name__ == "__main__":
    sys.exit(main(sys.argv))
