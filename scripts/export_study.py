#!/usr/bin/python3
"""export_study: the command-line entry point of multi_robot_guidance.study_db.export_main
(src/multi_robot_guidance/study_db.py; docs/study.md#the-database); --help for the usage."""
import sys

from multi_robot_guidance.study_db import export_main

if __name__ == "__main__":
    sys.exit(export_main())
