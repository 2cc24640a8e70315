#!/usr/bin/python3
"""Start one simulated guidance episode and print it as it happens (needs the ROS nodes
running).

The command-line entry point of multi_robot_guidance.watch_guidance (src/multi_robot_guidance/watch_guidance.py),
where the usage is described; the package is on the PYTHONPATH of a sourced devel/setup.bash.
"""
import sys

from multi_robot_guidance.watch_guidance import main

if __name__ == "__main__":
    sys.exit(main())
