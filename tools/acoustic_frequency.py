#!/usr/bin/python3
"""Command line of revsph_tools.acoustic_frequency: Frequency of the standing sound wave of an acoustic_box run against linear acoustics, c = sqrt(gamma P / rho), f = c / L, and against the linear dispersion relation of the discrete SPH model on the same lattice (tools/revsph_tools/sph_dispersion.py).

Options: `/usr/bin/python3 tools/acoustic_frequency.py --help`.
"""
import sys

from revsph_tools.acoustic_frequency import main

if __name__ == "__main__":
    sys.exit(main())
