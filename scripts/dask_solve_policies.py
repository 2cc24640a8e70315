#!/usr/bin/python3
"""Precompute a map's policies on a Dask cluster (solve_policies shards, then merged).

The command-line entry point of multi_robot_guidance.dask_solve_policies (src/multi_robot_guidance/dask_solve_policies.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.dask_solve_policies import main

if __name__ == "__main__":
    sys.exit(main(sys.argv))
