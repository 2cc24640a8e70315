#!/usr/bin/python3
"""Run an evaluate_fleet sweep on a Dask cluster (instance ranges as shards, then merged).

The command-line entry point of multi_robot_guidance.dask_evaluate_fleet (src/multi_robot_guidance/dask_evaluate_fleet.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.dask_evaluate_fleet import main

if __name__ == "__main__":
    sys.exit(main(sys.argv))
