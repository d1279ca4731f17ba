"""revsph_tools: the analysis shared by tools/ and bench/.

Reading scenes from snapshots (snapshot_scene; the snapshots themselves
through revsph.read_snapshot), the linear theory of the mountain waves
(mountain_waves, linear_transient, flux_profile, flux_arrival), their
steady finite-amplitude form (long_model) and a grid model of the
nonlinear start-up (nonlinear_transient), the
discrete SPH dispersion (sph_dispersion) and the fits and comparisons of
the benchmark studies (wave_frequency, acoustic_frequency,
dam_break_front, trajectory_error).

Importable with tools/ on the path: the scripts in tools/ find it beside
them; bench scripts are run with PYTHONPATH=tools (their runners set it),
or any module as `python3 -m revsph_tools.NAME` from tools/.

Importing it makes `revsph` importable: a revsph already on the path (an
installed package, or PYTHONPATH=build/python) is used, otherwise the
source tree's python/, which reads snapshots without a build. Scripts
outside the package take it as `from revsph_tools import revsph`.
"""
import importlib.util
import os
import sys

if importlib.util.find_spec("revsph") is None:
    sys.path.append(os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "python"))


def __getattr__(name):
    """`revsph` on first use (it imports h5py, which the theory modules do without)."""
    if name != "revsph":
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return importlib.import_module("revsph")
