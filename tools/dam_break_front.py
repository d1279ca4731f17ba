#!/usr/bin/python3
"""Command line of revsph_tools.dam_break_front: Surge front of a dam-break run against Martin & Moyce (1952).

Options: `/usr/bin/python3 tools/dam_break_front.py --help`.
"""
import sys

from revsph_tools.dam_break_front import main

if __name__ == "__main__":
    sys.exit(main())
