#!/usr/bin/python3
"""analyze_study: the paper's Experiment-2 table, plot and trajectories from a study database.

The command-line entry point of multi_robot_guidance.analyze_study
(src/multi_robot_guidance/analyze_study.py, where the usage is described; docs/study.md#analysis).
"""
import sys

from multi_robot_guidance.analyze_study import main

if __name__ == "__main__":
    sys.exit(main())
