#!/usr/bin/python3
"""Command line of revsph_tools.trajectory_error: Position error of one revsph snapshot against another of the same scene (a reference trajectory at the same simulated time).

Options: `/usr/bin/python3 tools/trajectory_error.py --help`.
"""
import sys

from revsph_tools.trajectory_error import main

if __name__ == "__main__":
    sys.exit(main())
