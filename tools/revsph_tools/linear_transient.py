#!/usr/bin/python3
"""Linear start-up of the T-REX mountain waves: the initial-value problem,
solved, for the momentum flux M(z, t) after an impulsive start.

tools/flux_arrival.py estimates by group velocity how much of the steady
drag M_L can have reached height z by time t. This tool solves the linear
problem itself, with the scene's lid and sponge, so the comparison with the
SPH model does not rest on a stationary-phase picture.

Model (2D, linear about uniform U and constant N, anelastic scaling by
sqrt(rho_bar), which adds 1/(4 H^2) to the Laplacian and cancels in M):
  u = -d(psi)/dz, w = d(psi)/dx,  zeta = (d2/dz2 - k^2 - 1/(4H^2)) psi
  (d/dt + U d/dx) zeta = db/dx - tau zeta + tau' u      (sponge on u and w)
  (d/dt + U d/dx) b    = -N^2 w                         (b is not damped:
                                    an SPH parcel keeps its entropy)
  psi = U h(x) at z = 0 (w = U dh/dx), psi = 0 at the lid z_t;
  tau(z) = alpha sin^2(pi/2 (z - z_b)/(z_t - z_b)) above z_b.
Hydrostatic form: drop k^2 from the operator (no dw/dt).
Impulsive start: zeta = b = 0 at t = 0 while the boundary value is on,
i.e. the potential flow over the ridge at t = 0+, as in the SPH run.
Fourier modes k_n = 2 pi n / L_x of the periodic channel (the ridge
sampled on it, as the scene does), second differences in z, classical
Runge-Kutta 4 in time, psi from zeta by a sine transform.

  M(z) = integral of rho_bar u' w' dx = rho0 L_x sum_n 2 Re(u_n conj(w_n)),
  normalised by M_L = -(pi/4) rho0 N U h_m^2 (the infinite-domain drag).

    /usr/bin/python3 tools/linear_transient.py --times 10800 11700 12600 13500 14400
        [--heights 1000 6500 10000 15000 19000] [--form hydrostatic|nonhydrostatic]
        [--profile bench/results/trex_profile_dr500.csv] [--sponge-rate 0.005] [--json]
    /usr/bin/python3 tools/linear_transient.py --steady [--sponge-rate A] [--form F]
    /usr/bin/python3 tools/linear_transient.py --self-check

Prints, per height, M/M_L averaged over the given times (the snapshot
times of a metric window) and beside it the mean of a measured profile's
bands within 500 m (tools/mountain_waves.py --profile-csv), if given.
--self-check runs the checks that guard the solver (dispersion of a free
mode, and the flux settling at the steady drag) and exits 1 if one fails.
"""
import argparse
import json
import math
import sys

import numpy as np
from scipy.fft import dst, idst
from scipy.linalg import solve_banded

from . import flux_profile

R, CP, G, T0, RHO0 = 287.05, 1004.675, 9.81, 250.0, 1.393
HEIGHTS = [1000.0, 3000.0, 5000.0, 6500.0, 8000.0, 10000.0, 12000.0, 15000.0, 17000.0, 19000.0]  # m, of the flux tables


def sponge_profile(z, bottom, lid, rate):
    """The scene's Rayleigh layer at the heights z: tau = rate sin^2(pi/2 (z - z_b)/(z_t - z_b)) above z_b
    (0 below), 1/s, and its slope d(tau)/dz, 1/(s m)."""
    s = np.clip((z - bottom) / (lid - bottom), 0.0, 1.0)
    tau = rate * np.sin(0.5 * math.pi * s) ** 2
    slope = rate * math.pi / (lid - bottom) * np.sin(0.5 * math.pi * s) * np.cos(0.5 * math.pi * s) * (z > bottom)
    return tau, slope


def even_steps(start, end, dt):
    """The equal steps, none longer than dt, from start to end (none if end is not later)."""
    steps = int(math.ceil((end - start) / dt - 1e-9))
    return [(end - start) / steps] * steps if steps > 0 else []


def runge_kutta4_step(rates, fields, h, time=None):
    """One classical Runge-Kutta 4 step of d(fields)/dt = rates(*fields) over h: the new fields. With
    `time` (the step's start) the rates depend on it too: rates(t, *fields) at t, t + h/2 and t + h."""
    rates_at = (lambda _, *f: rates(*f)) if time is None else rates
    t = 0.0 if time is None else time
    k1 = rates_at(t, *fields)
    k2 = rates_at(t + 0.5 * h, *(f + 0.5 * h * k for f, k in zip(fields, k1)))
    k3 = rates_at(t + 0.5 * h, *(f + 0.5 * h * k for f, k in zip(fields, k2)))
    k4 = rates_at(t + h, *(f + h * k for f, k in zip(fields, k3)))
    return tuple(f + h / 6.0 * (a + 2 * b + 2 * c + d) for f, a, b, c, d in zip(fields, k1, k2, k3, k4))


class Transient:
    def __init__(self, flow=20.0, height=100.0, half_width=10000.0, crest=200000.0, period=400000.0,
                 lid=26000.0, sponge_bottom=19000.0, sponge_rate=0.03, temperature=T0,
                 form="nonhydrostatic", dz=100.0, modes=64, anelastic=True):
        self.U, self.lid, self.period, self.sponge_bottom = flow, lid, period, sponge_bottom
        self.N = G / math.sqrt(CP * temperature)
        self.H = R * temperature / G
        self.drag = -math.pi / 4.0 * RHO0 * self.N * flow * height ** 2
        levels = int(round(lid / dz))
        self.dz = lid / levels
        self.z = self.dz * np.arange(1, levels)  # interior levels
        samples = 8192
        x = period * np.arange(samples) / samples
        ridge = height * half_width ** 2 / ((x - crest) ** 2 + half_width ** 2)
        spectrum = np.fft.fft(ridge) / samples
        n = np.arange(1, modes + 1)
        self.k = 2.0 * math.pi * n / period
        self.boundary = flow * spectrum[1:modes + 1]  # psi_n at z = 0
        shift = (0.25 / self.H ** 2 if anelastic else 0.0) + (self.k ** 2 if form == "nonhydrostatic" else 0.0)
        eigen = -4.0 / self.dz ** 2 * np.sin(math.pi * np.arange(1, levels) / (2.0 * levels)) ** 2
        self.shift = np.broadcast_to(shift, self.k.shape)
        self.inverse = 1.0 / (eigen[None, :] - self.shift[:, None])
        self.tau, self.tau_slope = sponge_profile(self.z, sponge_bottom, lid, sponge_rate)
        self.zeta = np.zeros((modes, levels - 1), complex)
        self.b = np.zeros_like(self.zeta)
        self.time = 0.0

    def streamfunction(self, zeta):
        source = zeta.copy()
        source[:, 0] -= self.boundary / self.dz ** 2  # psi_0 moved to the right-hand side
        return idst(dst(source, type=1, axis=1) * self.inverse, type=1, axis=1)

    def _u(self, psi):
        padded = np.concatenate([self.boundary[:, None], psi, np.zeros((psi.shape[0], 1))], axis=1)
        return -(padded[:, 2:] - padded[:, :-2]) / (2.0 * self.dz)

    def _rates(self, zeta, b):
        psi = self.streamfunction(zeta)
        ik = 1j * self.k[:, None]
        advect = -self.U * ik
        zeta_rate = advect * zeta + ik * b - self.tau * zeta + self.tau_slope * self._u(psi)
        b_rate = advect * b - self.N ** 2 * ik * psi
        return zeta_rate, b_rate

    def advance(self, until, dt):
        for h in even_steps(self.time, until, dt):
            self.zeta, self.b = runge_kutta4_step(self._rates, (self.zeta, self.b), h)
        self.time = max(self.time, until)

    def steady(self):
        """psi of the steady (t -> infinity) response with the same lid and
        sponge: (iUk + tau)(psi'' - shift psi) + tau' psi' + (i k N^2/U) psi = 0,
        the same second differences, one banded solve per mode."""
        levels = len(self.z) + 1
        psi = np.zeros((len(self.k), levels - 1), complex)
        for i, k in enumerate(self.k):
            a = 1j * self.U * k + self.tau
            lower = a / self.dz ** 2 - self.tau_slope / (2.0 * self.dz)
            upper = a / self.dz ** 2 + self.tau_slope / (2.0 * self.dz)
            bands = np.zeros((3, levels - 1), complex)
            bands[0, 1:] = upper[:-1]
            bands[1] = -2.0 * a / self.dz ** 2 - a * self.shift[i] + 1j * k * self.N ** 2 / self.U
            bands[2, :-1] = lower[1:]
            rhs = np.zeros(levels - 1, complex)
            rhs[0] = -lower[0] * self.boundary[i]
            psi[i] = solve_banded((1, 1), bands, rhs)
        return psi

    def steady_ratio(self):
        """Steady M/M_L averaged over the levels up to the sponge's bottom."""
        return float((self.flux(self.steady()) / self.drag)[self.z <= self.sponge_bottom].mean())

    def channel_drag(self):
        """The hydrostatic drag of the channel's discrete spectrum with nothing coming back from
        above, -2 rho0 L_x m U^2 sum_n k_n |h_n|^2, m = sqrt(N^2/U^2 - 1/(4H^2)), N/m."""
        m = math.sqrt(self.N ** 2 / self.U ** 2 - 0.25 / self.H ** 2)
        return -2.0 * RHO0 * self.period * m * np.sum(self.k * np.abs(self.boundary) ** 2)

    def flux(self, psi=None):
        """M(z) on the interior levels, N/m (of the current state, or of psi)."""
        if psi is None:
            psi = self.streamfunction(self.zeta)
        u, w = self._u(psi), 1j * self.k[:, None] * psi
        return RHO0 * self.period * 2.0 * np.sum((u * np.conj(w)).real, axis=0)

    def w_field(self, x):
        """w(x, z) on the interior levels at the current time, with the exp(z/2H) factor."""
        psi = self.streamfunction(self.zeta)
        phase = np.exp(1j * np.outer(self.k, np.asarray(x, float)))
        w = 2.0 * np.einsum("nz,nx->zx", 1j * self.k[:, None] * psi, phase).real
        return w * np.exp(self.z / (2.0 * self.H))[:, None]


def windowed_flux(model, times, dt):
    total = np.zeros_like(model.z)
    for t in sorted(times):
        model.advance(t, dt)
        total += model.flux()
    return total / len(times) / model.drag


def self_check(dt):
    failures = []
    # A free internal wave (no ridge, no flow, no sponge): its frequency
    # against omega^2 = N^2 k^2 / (k^2 + m^2 + 1/(4H^2)).
    model = Transient(flow=0.0, height=0.0, sponge_rate=0.0, modes=4)
    mode, vertical = 2, 3
    m = vertical * math.pi / model.lid
    k = model.k[mode - 1]
    expected = model.N * k / math.sqrt(k ** 2 + m ** 2 + 0.25 / model.H ** 2)
    model.zeta[mode - 1] = np.sin(m * model.z) * (-(k ** 2 + m ** 2 + 0.25 / model.H ** 2))
    period = 2 * math.pi / expected
    samples, times = [], np.linspace(0.0, 3 * period, 241)
    for t in times:
        model.advance(t, dt)
        samples.append(model.streamfunction(model.zeta)[mode - 1, len(model.z) // 3].real)
    samples = np.array(samples)
    crossings = np.where(np.diff(np.sign(samples)) != 0)[0]
    exact = [times[i] - samples[i] * (times[i + 1] - times[i]) / (samples[i + 1] - samples[i]) for i in crossings]
    measured = math.pi / np.mean(np.diff(exact))
    error = abs(measured / expected - 1.0)
    print(f"free mode k = {k:.4g} 1/m, m = {m:.4g} 1/m: omega {measured:.6g} against {expected:.6g} 1/s, error {error:.2e} (limit 1e-3)")
    if error > 1e-3:
        failures.append("dispersion")
    # The steady solve against the closed form: with a deep, gentle
    # absorbing layer (lid 80 km, sponge from 26 km) nothing comes back, and
    # the flux is the hydrostatic drag of the channel's discrete spectrum,
    # -2 rho0 L_x m U^2 sum_n k_n |h_n|^2, m = sqrt(N^2/U^2 - 1/(4H^2)).
    model = Transient(form="hydrostatic", lid=80000.0, sponge_bottom=26000.0, sponge_rate=0.003)
    flux = model.flux(model.steady())
    closed = model.channel_drag()
    below = model.z <= 20000.0
    spread = (flux[below].max() - flux[below].min()) / abs(closed)
    error = abs(flux[below].mean() / closed - 1.0)
    print(f"steady, deep sponge: M = {flux[below].mean():.2f} N/m against {closed:.2f} N/m closed form, error {error:.2e}, "
          f"spread over 0-20 km {spread:.1e} (limits 1e-2, 1e-6); M_L = {model.drag:.2f} N/m")
    if error > 1e-2 or spread > 1e-6:
        failures.append("steady flux")
    # The initial-value solver against the steady one: with the scene's
    # sponge at the least reflective rate, the flux of 24-32 h (hourly
    # snapshots) settles to the steady response within the transient that
    # still passes (a few percent).
    model = Transient(form="hydrostatic", sponge_rate=0.005)
    steady = model.flux(model.steady()) / model.drag
    late = windowed_flux(model, [3600.0 * hour for hour in range(24, 33)], 10.0)
    below = (model.z >= 1000.0) & (model.z <= 19000.0)
    deviation = np.abs(late[below] - steady[below]).max()
    print(f"initial-value, 24-32 h, alpha 0.005: M/M_L {late[below].min():.3f} to {late[below].max():.3f} over 1-19 km, "
          f"steady {steady[below].mean():.3f}, largest difference {deviation:.3f} (limit 0.05)")
    if deviation > 0.05:
        failures.append("approach to steady")
    return failures


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--times", nargs="+", type=float, help="s after the start")
    p.add_argument("--heights", nargs="+", type=float, default=HEIGHTS)
    p.add_argument("--form", choices=["hydrostatic", "nonhydrostatic"], default="nonhydrostatic")
    p.add_argument("--flow", type=float, default=20.0)
    p.add_argument("--height", type=float, default=100.0)
    p.add_argument("--half-width", type=float, default=10000.0)
    p.add_argument("--period", type=float, default=400000.0, help="x extent of the channel, m")
    p.add_argument("--sponge-bottom", type=float, default=19000.0)
    p.add_argument("--sponge-rate", type=float, default=0.005, help="alpha, 1/s (the scene's)")
    p.add_argument("--lid", type=float, default=26000.0, help="m")
    p.add_argument("--steady", action="store_true", help="print the steady (t -> infinity) M/M_L with this lid and sponge")
    p.add_argument("--dz", type=float, default=100.0, help="vertical grid step, m")
    p.add_argument("--dt", type=float, default=5.0, help="time step, s")
    p.add_argument("--profile", help="CSV with z_m and M_over_ML (tools/mountain_waves.py --profile-csv)")
    p.add_argument("--json", action="store_true")
    p.add_argument("--self-check", action="store_true")
    args = p.parse_args()
    if args.self_check:
        failures = self_check(args.dt)
        print("self-check: " + ("failed: " + ", ".join(failures) if failures else "passed"))
        sys.exit(1 if failures else 0)
    model = Transient(flow=args.flow, height=args.height, half_width=args.half_width, period=args.period,
                      lid=args.lid, sponge_bottom=args.sponge_bottom, sponge_rate=args.sponge_rate, form=args.form, dz=args.dz)
    if args.steady:
        ratio = model.steady_ratio()
        print(f"steady M/M_L, {args.form}, alpha {args.sponge_rate} 1/s, sponge {args.sponge_bottom:g}-{args.lid:g} m: "
              f"{ratio:.4f} (M = {ratio * model.drag:.1f} N/m, M_L = {model.drag:.1f} N/m)")
        return
    if not args.times:
        sys.exit("linear_transient.py: give --times (s after the start), --steady or --self-check")
    ratio = windowed_flux(model, args.times, args.dt)
    measured = flux_profile.read(args.profile)
    rows = [{"z_m": z, "linear_M_over_ML": float(np.interp(z, model.z, ratio)),
             "measured_M_over_ML": flux_profile.near(measured, z)} for z in args.heights]
    band = (model.z >= 1000.0) & (model.z <= args.sponge_bottom)
    if args.json:
        print(json.dumps({"rows": rows, "linear_mean_1km_to_zb": float(ratio[band].mean()),
                          "linear_min_1km_to_zb": float(ratio[band].min())}))
        return
    print(f"# linear initial-value problem, {args.form}: N = {model.N:.5f} 1/s, U = {args.flow} m/s, "
          f"M_L = {model.drag:.1f} N/m, times {', '.join(f'{t:g}' for t in args.times)} s")
    print(f"# mean M/M_L over 1 km to z_b: {ratio[band].mean():.3f} (min {ratio[band].min():.3f})")
    flux_profile.print_rows(rows, "linear_M_over_ML", measured)


if __name__ == "__main__":
    main()
