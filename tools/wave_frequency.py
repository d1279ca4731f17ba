#!/usr/bin/python3
"""Command line of revsph_tools.wave_frequency: Frequency of an internal gravity wave mode from a revsph time series.

Options: `/usr/bin/python3 tools/wave_frequency.py --help`.
"""
import sys

from revsph_tools.wave_frequency import main

if __name__ == "__main__":
    sys.exit(main())
