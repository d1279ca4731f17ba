#!/usr/bin/python3
"""Command line of revsph_tools.nonlinear_transient: Nonlinear start-up of the T-REX mountain waves: a grid model of the same channel, independent of SPH, for telling finite-amplitude physics from the particle model's own error.

Options: `/usr/bin/python3 tools/nonlinear_transient.py --help`.
"""
import sys

from revsph_tools.nonlinear_transient import main

if __name__ == "__main__":
    sys.exit(main())
