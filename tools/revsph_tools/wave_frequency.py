#!/usr/bin/env python3
"""Frequency of an internal gravity wave mode from a revsph time series.

Reads CASE_timeseries.csv of a scene with a [wave_mode] (column
wave_mode_m_per_s), fits a(t) = A cos(w t) + B sin(w t) + C by least squares
over w, and compares w with the isothermal atmosphere's dispersion relation:
  anelastic     w^2 = N^2 k^2 / (k^2 + m^2 + 1/(4 H^2))   (the acceptance reference)
  compressible  w^4 - c^2 (k^2 + m^2 + 1/(4 H^2)) w^2 + c^2 N^2 k^2 = 0, slow root
with N = g / sqrt(cp T), H = R T / g, c = sqrt(gamma R T), k = 2 pi / L,
m = n pi / D. Prints one CSV row (header with --header).

Usage: /usr/bin/python3 tools/wave_frequency.py CSV --wavelength L --mode n
       [--depth 26000] [--temperature 250] [--gravity 9.81]
       [--gas-constant 287.05] [--gamma 1.4] [--header]
"""
import argparse
import csv
import math
import sys

import numpy as np


def theory(args):
    cp = args.gamma * args.gas_constant / (args.gamma - 1.0)
    n = args.gravity / math.sqrt(cp * args.temperature)
    h = args.gas_constant * args.temperature / args.gravity
    c2 = args.gamma * args.gas_constant * args.temperature
    k = 2.0 * math.pi / args.wavelength
    m = args.mode * math.pi / args.depth
    total = k * k + m * m + 1.0 / (4.0 * h * h)
    anelastic = n * k / math.sqrt(total)
    s = c2 * total
    compressible = math.sqrt((s - math.sqrt(s * s - 4.0 * c2 * n * n * k * k)) / 2.0)
    return k, m, anelastic, compressible


def residual(t, a, w):
    design = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    coefficients, *_ = np.linalg.lstsq(design, a, rcond=None)
    return float(np.sum((design @ coefficients - a) ** 2)), coefficients


def fit_frequency(t, a, guess):
    # Scan 0.3x..3x the guess, then refine the best bracket by golden section.
    grid = guess * np.exp(np.linspace(math.log(0.3), math.log(3.0), 4000))
    errors = [residual(t, a, w)[0] for w in grid]
    i = int(np.argmin(errors))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):
        x1, x2 = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        if residual(t, a, x1)[0] < residual(t, a, x2)[0]:
            hi = x2
        else:
            lo = x1
    w = 0.5 * (lo + hi)
    error, coefficients = residual(t, a, w)
    amplitude = math.hypot(coefficients[0], coefficients[1])
    return w, amplitude, math.sqrt(error / len(t)) / max(amplitude, 1e-300)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv")
    parser.add_argument("--wavelength", type=float, required=True, help="m")
    parser.add_argument("--mode", type=int, required=True)
    parser.add_argument("--depth", type=float, default=26000.0, help="m")
    parser.add_argument("--temperature", type=float, default=250.0, help="K")
    parser.add_argument("--gravity", type=float, default=9.81, help="m/s^2")
    parser.add_argument("--gas-constant", type=float, default=287.05, help="J/(kg K)")
    parser.add_argument("--gamma", type=float, default=1.4)
    parser.add_argument("--header", action="store_true")
    args = parser.parse_args()

    times, values = [], []
    with open(args.csv, newline="") as handle:
        for row in csv.DictReader(handle):
            if row.get("wave_mode_m_per_s", "") == "":
                continue
            if int(row["direction"]) != 1:
                continue
            times.append(float(row["time_s"]))
            values.append(float(row["wave_mode_m_per_s"]))
    if len(times) < 20:
        sys.exit(f"{args.csv}: fewer than 20 samples with wave_mode_m_per_s; is this a [wave_mode] run?")
    t, a = np.array(times), np.array(values)
    k, m, anelastic, compressible = theory(args)
    w, amplitude, misfit = fit_frequency(t, a, anelastic)
    periods = (t[-1] - t[0]) * w / (2.0 * math.pi)
    if args.header:
        print("wavelength_m,mode,k_per_m,m_per_m,k_over_m,omega_measured,omega_anelastic,omega_compressible,"
              "error_anelastic,error_compressible,fit_amplitude_m_per_s,fit_misfit,periods_fitted")
    print(f"{args.wavelength:.6g},{args.mode},{k:.6e},{m:.6e},{k / m:.4f},{w:.6e},{anelastic:.6e},{compressible:.6e},"
          f"{w / anelastic - 1.0:.5f},{w / compressible - 1.0:.5f},{amplitude:.4e},{misfit:.4f},{periods:.2f}")


if __name__ == "__main__":
    main()
