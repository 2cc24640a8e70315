#!/usr/bin/python3
"""Normalised time and utility loss against robot speed from evaluate_fleet's summary.csv.

The command-line entry point of multi_robot_guidance.plot_fleet (src/multi_robot_guidance/plot_fleet.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.plot_fleet import main

if __name__ == "__main__":
    sys.exit(main())
