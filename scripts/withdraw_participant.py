#!/usr/bin/python3
"""withdraw_participant: the command-line entry point of multi_robot_guidance.study_db.withdraw_main
(src/multi_robot_guidance/study_db.py; docs/study.md#the-database); --help for the usage."""
import sys

from multi_robot_guidance.study_db import withdraw_main

if __name__ == "__main__":
    sys.exit(withdraw_main())
