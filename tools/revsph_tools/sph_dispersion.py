"""Linear dispersion of the discrete SPH model (revsph's summation density
and pressure force) on an unperturbed square lattice in 2D, for a plane
sound wave exp(i k x) in an ideal gas. With the sums over the lattice
neighbours b
    S = sum_b dW/dx(r_b) sin(k x_b),  H = sum_b d2W/dx2(r_b) (1 - cos(k x_b)),
    omega^2 = m^2 (c^2/rho^2 - 2 P/rho^3) S^2 + 2 m (P/rho^2) H,
rho = m sum_b W the lattice's SPH density, P = K rho^gamma, c^2 = gamma P/rho.
In the continuum the sums give omega = c k; with a fixed number of
neighbours they do not, whatever the spacing. Leapfrog maps omega to
2/dt asin(omega dt/2). tests/test_acoustic.cpp computes the same from the
engine's own kernels.
"""
import math

import numpy as np


def kernel(kind, support):
    """W(r) and (1/r) dW/dr of revsph's kernels (include/revsph/kernels.hpp)."""
    if kind == "wendland_c2":
        value_norm, gradient_norm = 7.0 / (math.pi * support ** 2), -140.0 / (math.pi * support ** 4)
        return (lambda r: value_norm * (1 - r / support) ** 4 * (1 + 4 * r / support),
                lambda r: gradient_norm * (1 - r / support) ** 3)
    if kind == "cubic_spline":
        h = support / 2.0
        sigma = 10.0 / (7.0 * math.pi * h * h)
        return (lambda r: np.where(r < h, sigma * (1 - 1.5 * (r / h) ** 2 + 0.75 * (r / h) ** 3),
                                   sigma * 0.25 * (2 - r / h) ** 3),
                lambda r: np.where(r < h, sigma * (-3 + 2.25 * r / h) / h ** 2,
                                   -0.75 * sigma * (2 - r / h) ** 2 / (h * r)))
    raise ValueError(f"unknown kernel '{kind}'")


def frequency(kind, spacing, support_spacings, length, density, pressure, gamma, dt):
    """Frequency (Hz) of the mode k = 2 pi / length on the lattice."""
    support = support_spacings * spacing
    value, gradient_over_r = kernel(kind, support)
    reach = math.ceil(support_spacings)
    i, j = np.meshgrid(np.arange(-reach, reach + 1), np.arange(-reach, reach + 1))
    x, y = (i * spacing).ravel(), (j * spacing).ravel()
    r = np.hypot(x, y)
    near = (r > 0) & (r < support)
    x, r = x[near], r[near]
    mass = density * spacing ** 2
    rho = mass * (float(value(np.array(0.0))) + value(r).sum())
    p = pressure / density ** gamma * rho ** gamma
    c2 = gamma * p / rho
    k = 2 * math.pi / length
    step = 1e-6 * support  # d/dr of (1/r) dW/dr by central difference
    g = gradient_over_r(r)
    g_slope = (gradient_over_r(r + step) - gradient_over_r(r - step)) / (2 * step)
    slope_sum = np.sum(x * g * np.sin(k * x))
    curvature_sum = np.sum((g + x * x * g_slope / r) * (1 - np.cos(k * x)))
    omega2 = mass ** 2 * (c2 / rho ** 2 - 2 * p / rho ** 3) * slope_sum ** 2 + 2 * mass * p / rho ** 2 * curvature_sum
    return 2.0 / dt * math.asin(math.sqrt(omega2) * dt / 2) / (2 * math.pi)
