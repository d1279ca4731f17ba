#!/usr/bin/python3
"""How much of the steady linear wave drag M_L can have reached height z
by time t after an impulsive start, for the T-REX ridge.

Each horizontal wavenumber k of the Witch of Agnesi ridge carries its share
of the steady momentum flux upward at its vertical group velocity; below
the height its front has reached, that share is established, above it is
not (the stationary-phase picture of the start-up, e.g. Lott & Teitelbaum
1993 for transient mountain waves). With the Boussinesq dispersion of
stationary waves, m(k) = sqrt(N^2/U^2 - k^2):
  share of the flux      dM/dk  ~  k m(k) exp(-2 k a)
      (w = i k U h(k) at the ground, u = -(m/k) w, h(k) ~ exp(-k a))
  vertical group speed   c_gz(k) = U^3 k m(k) / N^2      (hydrostatic: U^2 k / N)
so the fraction arrived at (z, t) is the integral of dM/dk over the k with
c_gz(k) t >= z, over the integral over all k < N/U. It neglects the lid,
the sponge and the compressible exp(z/2H) growth (which scales u' w' and
rho_bar alike and cancels in M), so it is a first estimate, not a solution.

    /usr/bin/python3 tools/flux_arrival.py --times 10800 11700 12600 13500 14400
        [--heights 1000 2000 ...] [--form hydrostatic|nonhydrostatic]
        [--profile bench/results/trex_profile_dr500.csv] [--json]

Prints, per height, the arrived fraction averaged over the given times
(the snapshot times of a metric window), and beside it the measured
M/M_L of a profile CSV (tools/mountain_waves.py --profile-csv) if given.
"""
import argparse
import json
import math

import numpy as np

from . import flux_profile

G, CP, T0 = 9.81, 1004.675, 250.0


def arrived_fraction(z, t, flow, half_width, buoyancy, form):
    limit = buoyancy / flow
    k = np.linspace(0.0, limit, 200001)[1:-1]
    m = np.sqrt(limit ** 2 - k ** 2) if form == "nonhydrostatic" else np.full_like(k, limit)
    share = k * m * np.exp(-2.0 * k * half_width)
    speed = flow ** 3 * k * m / buoyancy ** 2
    arrived = speed * t >= z
    return float(np.trapz(share * arrived, k) / np.trapz(share, k))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--times", nargs="+", type=float, required=True, help="s after the start")
    p.add_argument("--heights", nargs="+", type=float, default=[1000.0 * i for i in range(1, 20)])
    p.add_argument("--flow", type=float, default=20.0)
    p.add_argument("--half-width", type=float, default=10000.0)
    p.add_argument("--temperature", type=float, default=T0)
    p.add_argument("--form", choices=["hydrostatic", "nonhydrostatic"], default="nonhydrostatic")
    p.add_argument("--profile", help="CSV with z_m and M_over_ML (tools/mountain_waves.py --profile-csv)")
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    buoyancy = G / math.sqrt(CP * args.temperature)
    measured = flux_profile.read(args.profile)
    rows = []
    for z in args.heights:
        fraction = float(np.mean([arrived_fraction(z, t, args.flow, args.half_width, buoyancy, args.form) for t in args.times]))
        rows.append({"z_m": z, "arrived_fraction": fraction, "measured_M_over_ML": flux_profile.near(measured, z)})
    if args.json:
        print(json.dumps(rows))
        return
    print(f"# N = {buoyancy:.5f} 1/s, U = {args.flow} m/s, a = {args.half_width} m, {args.form}, "
          f"times {', '.join(f'{t:g}' for t in args.times)} s")
    flux_profile.print_rows(rows, "arrived_fraction", measured)


if __name__ == "__main__":
    main()
