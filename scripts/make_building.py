#!/usr/bin/python3
"""Make a larger building for scale tests (a grid of corridors with barricades and halls)
and draw it.

The command-line entry point of multi_robot_guidance.make_building (src/multi_robot_guidance/make_building.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.make_building import main

if __name__ == "__main__":
    sys.exit(main(sys.argv))
