#!/usr/bin/python3
"""Make a noisy, SLAM-like copy of a clean drawn map, to exercise map preprocessing.

The command-line entry point of multi_robot_guidance.make_noisy_map (src/multi_robot_guidance/make_noisy_map.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.make_noisy_map import main

if __name__ == "__main__":
    sys.exit(main(sys.argv))
