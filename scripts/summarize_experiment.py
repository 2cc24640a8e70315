#!/usr/bin/python3
"""Summaries of Experiment-1 runs of `evaluate`: tables, and the comparison with the
paper's table.

The command-line entry point of multi_robot_guidance.summarize_experiment (src/multi_robot_guidance/summarize_experiment.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.summarize_experiment import main

if __name__ == "__main__":
    sys.exit(main())
