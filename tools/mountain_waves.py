#!/usr/bin/python3
"""Command line of revsph_tools.mountain_waves: Linear mountain-wave solution and the T-REX metrics of revsph snapshots.

Options: `/usr/bin/python3 tools/mountain_waves.py --help`.
"""
import sys

from revsph_tools.mountain_waves import main

if __name__ == "__main__":
    sys.exit(main())
