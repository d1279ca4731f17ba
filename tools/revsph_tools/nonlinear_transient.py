#!/usr/bin/python3
"""Nonlinear start-up of the T-REX mountain waves: a grid model of the same
channel, independent of SPH, for telling finite-amplitude physics from the
particle model's own error.

linear_transient solves the linear initial-value problem and long_model the
steady finite-amplitude one; neither has the nonlinear start-up that an SPH
run at N h_m/U = 0.3 or more is. This model integrates the 2D anelastic
equations with their nonlinear advection, in the periodic channel with the
scene's lid and sponge, from the same start (impulsive, or ramped as the
scene's flow.ramp_time).

Model (isothermal base state: rho_bar = rho0 exp(-z/H), constant N):
  rho_bar u' = d(psi)/dz, rho_bar w = -d(psi)/dx  (mass conserved:
      div(rho_bar v) = 0, so div v = w / H)
  eta = du/dz - dw/dx:   rho_bar eta = psi_zz + psi_z / H + psi_xx
  d(eta)/dt = -(v . grad) eta - eta w / H - db/dx - tau eta - tau' u'
  d(b)/dt   = -(v . grad) b - N^2 w            (b is not damped: an SPH
                                               parcel keeps its entropy)
  u = U + u'; the sponge tau(z) = alpha sin^2(pi/2 (z - z_b)/(z_t - z_b))
  damps u' and w as in the scene; psi = -rho0 U h(x) at z = 0 (w = U dh/dx:
  the ground enters as in linear theory, at z = 0, not at z = h), psi = 0 at
  the lid. Impulsive start: eta = b = 0 at t = 0, the potential flow. With
--ramp-time T the background flow is U s(t) instead, s = sin^2(pi t/2T) up
to T and 1 after (the scene's flow.ramp_time: a uniform acceleration, so no
vorticity of its own), and the ground's psi and the advection follow it.
The ground is the level z = 0 with w = U dh/dx on it, as in linear theory:
its parcels stay on it, so nothing is carried vertically there. Linearised
about U this is linear_transient's model (the self-check compares the
two). Fourier modes along x (products on the grid, the tendencies cut to
the lower two thirds of the modes, and a hyperdiffusion (k/k_c)^4 / 600 s
that takes out what the advection sends to the cut-off k_c: at a quarter
of k_c it acts 256 times slower), second-order differences in z, classical
Runge-Kutta 4 in time, and a vertical diffusion nu d2/dz2 (default 1
m^2/s: an e-folding of 7 h at a 1 km vertical wavelength, of 300 h at the
mountain wave's 6.4 km) that keeps the grid-scale noise of the centred
differences down.

Where it holds: the ground's parcels pass the ridge again each time the
flow has carried them round the channel, and the wind at the ground swings
further each time. At N h_m/U = 0.3 on the 100 km proxy channel (a lap
every 83 min) the model blows up after 2.5-4 h; on the 400 km T-REX
channel (a lap every 5.6 h) it ran 8 h at 500 m columns and blew up at
5.6 h at 250 m. A blow-up stops the run with the fields so far written.

What it leaves out against the SPH model: compressibility (sound), the
terrain's finite height in the lower boundary, the SPH kernel's smoothing.
What it keeps: the nonlinear advection and the density scaling that make
the wave steep aloft.

    /usr/bin/python3 tools/nonlinear_transient.py --height 306.5 --until 28800 --every 900 \\
        --out RESULT.npz [--period 400000 --crest 200000] [--dx 250] [--dz 100] [--dt 4]
        [--seed-amplitude 0.05 --seed-time 10800 [--seed-shortest 3000 --seed-longest 16000]]
        [--hyper-time 600] [--ramp-time 1800]
    /usr/bin/python3 tools/nonlinear_transient.py --self-check

--seed-amplitude adds, at --seed-time, a vertical velocity of that rms
(m/s) at horizontal wavelengths from --seed-shortest to --seed-longest
(3-16 km by default) over the whole channel (random phases, fixed seed),
to ask whether the wave field at that time amplifies short waves of the
size the SPH model carries. --hyper-time sets the hyperdiffusion's time
at the cut-off. The .npz holds times (s),
x and z (m, x from 0 as in the scene), w and u' (m/s) per time on the grid,
and `failure` (empty, or the blow-up that ended the run, after which the
fields up to the last output time are kept; exit code 1). Each output time
prints the largest |w| and |u'| and the least static stability
(N^2 + db/dz) / N^2: 1 at rest, 0 where the isentropes stand vertical.
"""
import argparse
import json
import math
import sys

import numpy as np
from scipy.fft import irfft, rfft

from .linear_transient import CP, G, R, RHO0, T0, even_steps, runge_kutta4_step, sponge_profile


class Channel:
    def __init__(self, flow=20.0, height=306.5, half_width=10000.0, crest=200000.0, period=400000.0,
                 lid=26000.0, sponge_bottom=19000.0, sponge_rate=0.005, temperature=T0,
                 dx=250.0, dz=100.0, diffusion=1.0, hyper_time=600.0, ramp_time=0.0):
        self.U = flow
        self.ramp_time = ramp_time
        self.N = G / math.sqrt(CP * temperature)
        self.H = R * temperature / G
        self.nu = diffusion
        self.nx = int(round(period / dx))
        if self.nx % 2:
            self.nx += 1
        self.dx = period / self.nx
        self.levels = int(round(lid / dz))
        self.dz = lid / self.levels
        self.x = self.dx * np.arange(self.nx)
        self.z = self.dz * np.arange(self.levels + 1)  # ground to lid
        self.rho = RHO0 * np.exp(-self.z / self.H)
        distance = (self.x - crest + 0.5 * period) % period - 0.5 * period  # to the nearest image of the crest
        self.terrain = height * half_width ** 2 / (distance ** 2 + half_width ** 2)
        self.k = 2.0 * math.pi * np.fft.rfftfreq(self.nx, self.dx)
        self.keep = np.arange(len(self.k)) <= self.nx // 3  # the two-thirds rule
        # Horizontal hyperdiffusion (k/k_c)^4 / hyper_time, k_c the highest kept mode: the energy the
        # advection sends to the grid's cut-off is taken out there (an inviscid spectral model piles
        # it up and blows up); at a quarter of k_c it acts 256 times slower.
        self.hyper = (self.k / self.k[self.nx // 3]) ** 4 / hyper_time
        self.full_ground_psi = rfft(-RHO0 * flow * self.terrain)
        self._at_time(0.0)
        tau, tau_slope = sponge_profile(self.z, sponge_bottom, lid, sponge_rate)
        self.tau, self.tau_slope = tau[:, None], tau_slope[:, None]
        self._factor_streamfunction()
        self.eta_hat = np.zeros((self.levels + 1, len(self.k)), complex)  # the state: modes along x
        self.b_hat = np.zeros_like(self.eta_hat)
        self.time = 0.0

    def flow_fraction(self, time):
        """s(t): the background flow is U s(t), s = sin^2(pi t / 2T) up to the ramp time T, then 1 (the
        scene's flow.ramp_time); 1 from the start for the impulsive start (T = 0)."""
        if self.ramp_time <= 0.0 or time >= self.ramp_time:
            return 1.0
        if time <= 0.0:
            return 0.0
        return math.sin(0.5 * math.pi * time / self.ramp_time) ** 2

    def _at_time(self, time):
        """The background flow U s(t) and the ground's streamfunction of time t."""
        fraction = self.flow_fraction(time)
        self.speed_now = self.U * fraction
        self.ground_psi = self.full_ground_psi * fraction

    def _factor_streamfunction(self):
        """psi_zz + psi_z/H - k^2 psi = rho_bar eta on the interior levels, per mode a tridiagonal
        system (the same every step): its forward-elimination factors, for all modes at once."""
        n = self.levels - 1
        self.below = 1.0 / self.dz ** 2 - 0.5 / (self.H * self.dz)
        self.above = 1.0 / self.dz ** 2 + 0.5 / (self.H * self.dz)
        self.diagonal = -2.0 / self.dz ** 2 - self.k ** 2
        self.pivot = np.empty((n, len(self.k)))       # m_j
        self.upper_ratio = np.empty((n, len(self.k)))  # c'_j = above / m_j
        self.pivot[0] = self.diagonal
        for j in range(n):
            if j > 0:
                self.pivot[j] = self.diagonal - self.below * self.upper_ratio[j - 1]
            self.upper_ratio[j] = self.above / self.pivot[j]

    def streamfunction(self, eta_hat):
        """psi' modes on every level (ground and lid included) from eta's modes (Thomas algorithm)."""
        source = self.rho[1:-1, None] * eta_hat[1:-1]
        source[0] -= self.below * self.ground_psi
        n = self.levels - 1
        y = np.empty_like(source)
        y[0] = source[0] / self.pivot[0]
        for j in range(1, n):
            y[j] = (source[j] - self.below * y[j - 1]) / self.pivot[j]
        for j in range(n - 2, -1, -1):
            y[j] -= self.upper_ratio[j] * y[j + 1]
        psi = np.zeros_like(eta_hat)
        psi[0] = self.ground_psi
        psi[1:-1] = y
        return psi

    def _z_derivative(self, f):
        d = np.empty_like(f)
        d[1:-1] = (f[2:] - f[:-2]) / (2.0 * self.dz)
        d[0] = (-3.0 * f[0] + 4.0 * f[1] - f[2]) / (2.0 * self.dz)
        d[-1] = (3.0 * f[-1] - 4.0 * f[-2] + f[-3]) / (2.0 * self.dz)
        return d

    def velocities(self, eta_hat=None):
        """u' and w on the grid, m/s."""
        psi = self.streamfunction(self.eta_hat if eta_hat is None else eta_hat)
        u = irfft(self._z_derivative(psi), n=self.nx, axis=1) / self.rho[:, None]
        w = irfft(-1j * self.k * psi, n=self.nx, axis=1) / self.rho[:, None]
        w[-1] = 0.0
        return u, w

    def _rates(self, eta_hat, b_hat):
        """The tendencies of the modes: products on the grid, linear terms on the modes."""
        u, w = self.velocities(eta_hat)
        ik = 1j * self.k
        eta, b = irfft(eta_hat, n=self.nx, axis=1), irfft(b_hat, n=self.nx, axis=1)
        eta_x, b_x = irfft(ik * eta_hat, n=self.nx, axis=1), irfft(ik * b_hat, n=self.nx, axis=1)
        speed = self.speed_now + u
        # The ground is the level z = 0 with w = U dh/dx on it (linear theory's boundary): its parcels
        # stay on it, so nothing is carried vertically there (and no inflow from below is needed).
        lifting = w.copy()
        lifting[0] = 0.0
        eta_grid = -speed * eta_x - lifting * self._z_derivative(eta) - eta * w / self.H - self.tau * eta - self.tau_slope * u
        b_grid = -speed * b_x - lifting * self._z_derivative(b) - self.N ** 2 * w
        eta_rate = rfft(eta_grid, axis=1) - ik * b_hat
        b_rate = rfft(b_grid, axis=1)
        if self.nu > 0.0:
            for f, rate in ((eta_hat, eta_rate), (b_hat, b_rate)):
                rate[1:-1] += self.nu * (f[2:] - 2.0 * f[1:-1] + f[:-2]) / self.dz ** 2
        eta_rate -= self.hyper * eta_hat
        b_rate -= self.hyper * b_hat
        eta_rate[:, ~self.keep] = 0.0
        b_rate[:, ~self.keep] = 0.0
        return eta_rate, b_rate

    def advance(self, until, dt):
        if until <= self.time:
            return
        def rates_at(time, eta_hat, b_hat):
            self._at_time(time)
            return self._rates(eta_hat, b_hat)
        for h in even_steps(self.time, until, dt):
            self.eta_hat, self.b_hat = runge_kutta4_step(rates_at, (self.eta_hat, self.b_hat), h, time=self.time)
            if not np.all(np.isfinite(self.eta_hat)):
                raise FloatingPointError(f"the grid model blew up before t = {self.time + h:.0f} s")
            self.time += h
        self.time = until
        self._at_time(self.time)

    def seed(self, amplitude, shortest=3000.0, longest=16000.0, seed=1):
        """Adds a vertical velocity of rms `amplitude` (m/s) at wavelengths from shortest to longest:
        random phases and vertical structure, as vorticity (w of a mode n is -i k psi_n / rho)."""
        generator = np.random.default_rng(seed)
        wavelength = np.full(len(self.k), np.inf)
        wavelength[1:] = 2.0 * math.pi / self.k[1:]
        band = (wavelength >= shortest) & (wavelength <= longest)
        psi = np.zeros((self.levels + 1, len(self.k)), complex)
        interior = generator.standard_normal((self.levels - 1, band.sum())) + 1j * generator.standard_normal((self.levels - 1, band.sum()))
        # smooth in z over about 1 km so the seed is resolved
        width = max(1, int(round(500.0 / self.dz)))
        kernel = np.exp(-0.5 * (np.arange(-3 * width, 3 * width + 1) / width) ** 2)
        for column in range(interior.shape[1]):
            interior[:, column] = np.convolve(interior[:, column], kernel, mode="same")
        psi[1:-1, band] = interior * self.rho[1:-1, None]
        w = irfft(-1j * self.k * psi, n=self.nx, axis=1) / self.rho[:, None]
        psi *= amplitude / np.sqrt(np.mean(w ** 2))
        # eta of that psi on the interior levels: the streamfunction's operator applied forward
        self.eta_hat[1:-1] += (self.below * psi[:-2] + self.diagonal * psi[1:-1] + self.above * psi[2:]) / self.rho[1:-1, None]


def stability(model):
    """The least local static stability (N^2 + db/dz) / N^2 over the grid and where it is (x, z), m:
    1 at rest, 0 where the isentropes stand vertical, below 0 where they have overturned."""
    b = irfft(model.b_hat, n=model.nx, axis=1)
    ratio = 1.0 + model._z_derivative(b)[1:-1] / model.N ** 2
    j, i = np.unravel_index(np.argmin(ratio), ratio.shape)
    return float(ratio[j, i]), float(model.x[i]), float(model.z[j + 1])


def run(args):
    """The run of the command line; the fields up to a blow-up are written too (exit 1 then)."""
    model = Channel(flow=args.flow, height=args.height, half_width=args.half_width, crest=args.crest,
                    period=args.period, lid=args.lid, sponge_bottom=args.sponge_bottom,
                    sponge_rate=args.sponge_rate, dx=args.dx, dz=args.dz, diffusion=args.diffusion,
                    hyper_time=args.hyper_time, ramp_time=args.ramp_time)
    times = np.arange(0.0, args.until + 0.5 * args.every, args.every)
    if args.seed_amplitude > 0.0 and not np.any(np.isclose(times, args.seed_time)):
        raise SystemExit(f"nonlinear_transient.py: --seed-time {args.seed_time} is not one of the output times")
    done, w_all, u_all, failure = [], [], [], ""
    for t in times:
        try:
            model.advance(t, args.dt)
        except FloatingPointError as error:
            failure = str(error)
            print(f"nonlinear_transient.py: {failure}; the fields to t = {done[-1]:.0f} s are written", file=sys.stderr)
            break
        if args.seed_amplitude > 0.0 and math.isclose(t, args.seed_time):
            model.seed(args.seed_amplitude, shortest=args.seed_shortest, longest=args.seed_longest)
        u, w = model.velocities()
        done.append(t)
        w_all.append(w.astype(np.float32))
        u_all.append(u.astype(np.float32))
        least, at_x, at_z = stability(model)
        print(f"t = {t:7.0f} s: max |w| {np.abs(w).max():.3f} m/s, max |u'| {np.abs(u).max():.3f} m/s, least static "
              f"stability {least:.3f} of N^2 at x = {at_x / 1000:.2f} km, z = {at_z / 1000:.2f} km", file=sys.stderr)
    np.savez_compressed(args.out, times=np.array(done), x=model.x, z=model.z, w=np.array(w_all), u=np.array(u_all),
                        settings=json.dumps(vars(args)), failure=failure)
    return 1 if failure else 0


def self_check():
    """Linearised limit: at h_m = 1 m the grid model's w after 2 h against linear_transient's, on the
    same channel, lid and sponge; the control: at h_m = 306.5 m (scaled to 1 m) it must differ more."""
    from .linear_transient import Transient  # noqa: the reference of the linearised limit
    failures = 0
    results = {}
    for height in (1.0, 306.5):
        model = Channel(height=height, period=100000.0, crest=50000.0, dx=1000.0, dz=200.0)
        model.advance(7200.0, 8.0)
        _, w = model.velocities()
        linear = Transient(height=height, period=100000.0, crest=50000.0, sponge_rate=0.005, dz=200.0, modes=50)
        linear.advance(7200.0, 8.0)
        reference = linear.w_field(model.x)  # interior levels
        inner = w[1:-1]
        below = model.z[1:-1] <= 19000.0
        a, c = inner[below].ravel(), reference[below].ravel()
        correlation = float(np.corrcoef(a, c)[0, 1])
        error = float(np.sqrt(np.mean((a - c) ** 2)) / np.sqrt(np.mean(c ** 2)))
        results[height] = (correlation, error)
        print(f"h_m = {height} m: w at 2 h against the linear start-up below 19 km: correlation {correlation:.5f}, "
              f"relative rms difference {error:.4f}")
    if not (results[1.0][0] > 0.999 and results[1.0][1] < 0.03):
        print("FAIL: the linearised limit does not follow linear theory")
        failures += 1
    if not results[306.5][1] > 2.0 * results[1.0][1]:
        print("FAIL: the control (a tall ridge) is as close to linear theory as a 1 m ridge")
        failures += 1
    print("self-check:", "passed" if failures == 0 else f"{failures} failed")
    return 1 if failures else 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--height", type=float, default=306.5, help="h_m, m")
    p.add_argument("--half-width", type=float, default=10000.0, help="a, m")
    p.add_argument("--flow", type=float, default=20.0, help="U, m/s")
    p.add_argument("--period", type=float, default=400000.0, help="channel length, m")
    p.add_argument("--crest", type=float, default=200000.0, help="m")
    p.add_argument("--lid", type=float, default=26000.0, help="m")
    p.add_argument("--sponge-bottom", type=float, default=19000.0, help="z_b, m")
    p.add_argument("--sponge-rate", type=float, default=0.005, help="alpha, 1/s")
    p.add_argument("--dx", type=float, default=250.0, help="m")
    p.add_argument("--dz", type=float, default=100.0, help="m")
    p.add_argument("--dt", type=float, default=4.0, help="s")
    p.add_argument("--diffusion", type=float, default=1.0, help="nu, m^2/s, vertical")
    p.add_argument("--until", type=float, default=18000.0, help="s")
    p.add_argument("--every", type=float, default=900.0, help="output interval, s")
    p.add_argument("--hyper-time", type=float, default=600.0, help="s, the hyperdiffusion's damping time at the cut-off")
    p.add_argument("--ramp-time", type=float, default=0.0,
                   help="T, s: the flow grows from rest to U as sin^2(pi t / 2T) (the scene's flow.ramp_time); 0: impulsive")
    p.add_argument("--seed-amplitude", type=float, default=0.0, help="rms w of the seed, m/s (0: none)")
    p.add_argument("--seed-shortest", type=float, default=3000.0, help="m, the seed's shortest wavelength")
    p.add_argument("--seed-longest", type=float, default=16000.0, help="m, the seed's longest wavelength")
    p.add_argument("--seed-time", type=float, default=10800.0, help="s, one of the output times")
    p.add_argument("--out", help="the .npz to write")
    p.add_argument("--self-check", action="store_true")
    args = p.parse_args(argv)
    if args.self_check:
        return self_check()
    if not args.out:
        p.error("--out is required (or --self-check)")
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
