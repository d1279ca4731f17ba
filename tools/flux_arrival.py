#!/usr/bin/python3
"""Command line of revsph_tools.flux_arrival: How much of the steady linear wave drag M_L can have reached height z by time t after an impulsive start, for the T-REX ridge.

Options: `/usr/bin/python3 tools/flux_arrival.py --help`.
"""
import sys

from revsph_tools.flux_arrival import main

if __name__ == "__main__":
    sys.exit(main())
