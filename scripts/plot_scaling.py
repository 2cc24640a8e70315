#!/usr/bin/python3
"""Plot bench_scale's CSV (solve time, backups and memory against the state count).

The command-line entry point of multi_robot_guidance.plot_scaling (src/multi_robot_guidance/plot_scaling.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.plot_scaling import main

if __name__ == "__main__":
    sys.exit(main(sys.argv))
