#!/usr/bin/python3
"""Fig. 4-style plot of Experiment 1 from evaluate's summaries.

The command-line entry point of multi_robot_guidance.plot_experiment (src/multi_robot_guidance/plot_experiment.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.plot_experiment import main

if __name__ == "__main__":
    sys.exit(main())
