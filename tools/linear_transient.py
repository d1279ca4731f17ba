#!/usr/bin/python3
"""Command line of revsph_tools.linear_transient: Linear start-up of the T-REX mountain waves: the initial-value problem, solved, for the momentum flux M(z, t) after an impulsive start.

Options: `/usr/bin/python3 tools/linear_transient.py --help`.
"""
import sys

from revsph_tools.linear_transient import main

if __name__ == "__main__":
    sys.exit(main())
