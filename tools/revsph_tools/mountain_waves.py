#!/usr/bin/env python3
"""Linear mountain-wave solution and the T-REX metrics of revsph snapshots.

Linear theory for U over a Witch of Agnesi ridge h = h_m a^2/(x^2 + a^2) in
an isothermal atmosphere (N, H = R T/g), displacement eta(x, z) with the
compressible density factor exp(z/2H):
  hydrostatic (Queney):
    eta = h_m a [a cos(l z) - x sin(l z)] / (x^2 + a^2),  l = N/U
  nonhydrostatic (Fourier integral, cf. Klemp et al. 2015, appendix A):
    eta = Re int_0^inf h_m a exp(-k a) exp(i (k x + m(k) z)) dk,
    m = sqrt(l^2 - k^2) for k < l, i sqrt(k^2 - l^2) above (evanescent)
  w = U d(eta)/dx, u' = -U d(eta)/dz, both times exp(z/2H).
Wave drag M_L = -(pi/4) rho0 N U h_m^2.
Long's model, the steady finite-amplitude hydrostatic flow
(tools/revsph_tools/long_model.py, docs/long_model.md):
  long: its Boussinesq u', w times the same exp(z/2H), so that it tends to
    the hydrostatic form as h_m -> 0 (--self-check); M/M_L its Boussinesq
    drag, the same at every height;
  long_density: its density-scaled form (its own growth, m for l, u' from
    mass conservation); M/M_L wanders with height.

From snapshots (HDF5, docs/snapshot-format.md), crest at x_c:
  M(z) = sum over gas particles in a height band of m_a (u_a - U) w_a / dz
         (m_a = rho_bar V_a, so this is the integral of rho_bar u' w' dx),
         averaged over the given snapshots, normalised by M_L;
  w binned on a grid (default 2 km x 500 m) for |x - x_c| <= 40 km and
  z <= z_b (the sponge bottom, or --top), against the reference's w taken
  at the same particles and binned the same way (--sample centres: at the
  bin centres instead): pattern correlation, relative rms error, peak |w|
  ratio; M(z) also over the reference's own M(z)/M_L (1 hydrostatic,
  0.992 nonhydrostatic, the start-up's at the same times, Long's).

Usage:
  /usr/bin/python3 tools/mountain_waves.py SNAPSHOT.h5 [MORE.h5 ...]
      [--crest 200000] [--flow 20] [--height 100] [--half-width 10000]
      [--sponge-bottom 19000] [--form hydrostatic|nonhydrostatic|transient|long|long_density]
      [--top Z] [--exact FORM] [--profile-csv F] [--plot F.png] [--json]
  /usr/bin/python3 tools/mountain_waves.py --points X Z  (linear w, u' at one point)
  /usr/bin/python3 tools/mountain_waves.py --startup-times T [T ...] --form hydrostatic
      (no snapshots: the linear initial-value solution averaged over those
      times in place of the model, against the steady form; what a model
      that follows linear theory's own start-up exactly would score)
"""
import argparse
import json
import math
import sys

import numpy as np
import revsph

R, CP, G, T0, RHO0 = 287.05, 1004.675, 9.81, 250.0, 1.393
FORMS = ["hydrostatic", "nonhydrostatic", "transient", "long", "long_density"]


class Linear:
    def __init__(self, flow, height, half_width, temperature=T0, form="hydrostatic"):
        self.U, self.hm, self.a = flow, height, half_width
        self.N = G / math.sqrt(CP * temperature)
        self.H = R * temperature / G
        self.l = self.N / self.U
        self.form = form
        self.drag = -math.pi / 4.0 * RHO0 * self.N * self.U * self.hm ** 2  # M_L, N/m

    def eta(self, x, z):
        x, z = np.broadcast_arrays(np.asarray(x, float), np.asarray(z, float))
        if self.form == "hydrostatic":
            value = self.hm * self.a * (self.a * np.cos(self.l * z) - x * np.sin(self.l * z)) / (x ** 2 + self.a ** 2)
        else:
            k = np.linspace(0.0, 40.0 / self.a, 8001)[None, :]
            m = np.where(k < self.l, np.sqrt(np.maximum(self.l ** 2 - k ** 2, 0.0)),
                         1j * np.sqrt(np.maximum(k ** 2 - self.l ** 2, 0.0)))
            flat_x, flat_z = x.reshape(-1, 1), z.reshape(-1, 1)
            value = np.empty(flat_x.shape[0])
            for first in range(0, len(value), 1000):  # in chunks: 8001 wavenumbers per point
                chunk = slice(first, first + 1000)
                integrand = self.hm * self.a * np.exp(-k * self.a) * np.exp(1j * (k * flat_x[chunk] + m * flat_z[chunk]))
                value[chunk] = np.trapz(integrand, k, axis=1).real
            value = value.reshape(x.shape)
        return value * np.exp(z / (2.0 * self.H))

    def vertical_velocity(self, x, z, step=1.0):
        """w by a centred difference of eta (m), times U."""
        return self.U * (self.eta(np.asarray(x) + step, z) - self.eta(np.asarray(x) - step, z)) / (2 * step)

    def velocities(self, x, z, step=1.0):
        """(u', w) by centred differences of eta (m), times U."""
        w = self.vertical_velocity(x, z, step)
        # d/dz of eta without the density factor, then the factor exp(z/2H) (docs/foundations.md, "Linear theory").
        factor = np.exp(np.asarray(z, float) / (2.0 * self.H))
        bare = lambda zz: self.eta(x, zz) / np.exp(np.asarray(zz, float) / (2.0 * self.H))
        u = -self.U * (bare(np.asarray(z) + step) - bare(np.asarray(z) - step)) / (2 * step) * factor
        return u, w

    def flux_ratio(self, z):
        """The steady unbounded M(z)/M_L at the heights: 1 hydrostatic; nonhydrostatic, the integral of
        k m(k) exp(-2 k a) over the propagating k < l against its hydrostatic value l/(4 a^2)."""
        if self.form == "hydrostatic":
            return np.ones_like(np.asarray(z, float))
        from scipy.integrate import quad
        share = quad(lambda k: k * math.sqrt(max(self.l ** 2 - k ** 2, 0.0)) * math.exp(-2.0 * k * self.a), 0.0, self.l,
                     limit=200)[0]
        return np.full_like(np.asarray(z, float), share * 4.0 * self.a ** 2 / self.l)


class LongForm(Linear):
    """Long's steady finite-amplitude flow as a --form: "long", the Boussinesq form with the growth exp(z/2H)
    that Linear applies to Queney's solution (it tends to --form hydrostatic as h_m -> 0, and its
    flux, rho_bar exp(z/H) u' w, is the Boussinesq drag); "long_density", the density-scaled form."""

    def __init__(self, flow, height, half_width, temperature=T0, form="long"):
        super().__init__(flow, height, half_width, temperature, form="hydrostatic")
        self.form = form
        self.scaling = "boussinesq" if form == "long" else "density"

    def velocities(self, x, z, step=None):
        from .long_model import velocities
        z = np.asarray(z, float)
        u, w = velocities(x, z, self.N, self.U, self.hm, self.a, scaling=self.scaling, scale_height=self.H)
        growth = np.exp(z / (2.0 * self.H)) if self.form == "long" else 1.0
        return u * growth, w * growth

    def vertical_velocity(self, x, z, step=None):
        return self.velocities(x, z)[1]

    def flux_ratio(self, z):
        from .long_model import flux
        value, drag = flux(z, self.N, self.U, self.hm, self.a, scale_height=self.H, scaling=self.scaling)
        return value / drag


def reference_form(args):
    """The steady --form (the nonhydrostatic one for transient, whose start-up is computed elsewhere)."""
    if args.form in ("long", "long_density"):
        return LongForm(args.flow, args.height, args.half_width, form=args.form)
    return Linear(args.flow, args.height, args.half_width, form="nonhydrostatic" if args.form == "transient" else args.form)


def read_gas(path):
    """The gas (kind 0) of the snapshot at path: x, v, mass, and its time."""
    snapshot = revsph.read_snapshot(path)
    gas = snapshot.kind == 0
    return snapshot.x[gas], snapshot.v[gas], snapshot.mass[gas], snapshot.time


def wrap(dx, period):
    return (dx + 0.5 * period) % period - 0.5 * period


def band_pass(field, spacing, shortest, longest, axis=0):
    """field (periodic along axis, samples `spacing` m apart) keeping only the
    horizontal wavelengths from shortest to longest, m."""
    count = field.shape[axis]
    spectrum = np.fft.rfft(field, axis=axis)
    wavelength = 1.0 / np.maximum(np.fft.rfftfreq(count, spacing), 1e-30)
    outside = (wavelength < shortest) | (wavelength > longest)
    index = [slice(None)] * field.ndim
    index[axis] = outside
    spectrum[tuple(index)] = 0.0
    return np.fft.irfft(spectrum, n=count, axis=axis)


def transient_w(args, cx, cz, times):
    """Linear w on the bin centres and M(z)/M_L, averaged over the snapshot
    times, from the initial-value problem (impulsive start at t = 0)."""
    px, pz = (grid.ravel() for grid in np.meshgrid(cx, cz, indexing="ij"))
    w, flux = 0.0, 0.0
    for _, interpolate, levels, profile in transient_fields(args, times):
        w = w + interpolate(px, pz).reshape(len(cx), len(cz))
        flux = flux + profile
    return w / len(times), (levels, flux / len(times))


def transient_fields(args, times):
    """The linear initial-value problem at each of the times, in order, as
    (time, interpolate, levels, flux / M_L): interpolate(dx, z) is w at the
    points x = crest + dx, z; the flux is on the levels. The field is
    computed on 200 m columns and 100 m levels and interpolated bilinearly:
    within 2.1e-4 of max |w| between the columns (--self-check)."""
    from .linear_transient import Transient
    from scipy.interpolate import RegularGridInterpolator
    model = Transient(flow=args.flow, height=args.height, half_width=args.half_width, crest=args.crest,
                      period=args.period, sponge_bottom=args.sponge_bottom, sponge_rate=args.sponge_rate)
    columns = np.arange(-args.window - 2 * args.bin_x, args.window + 2 * args.bin_x + 1e-9, 200.0)
    for time in sorted(times):
        model.advance(time, 5.0)
        grid = RegularGridInterpolator((model.z, columns), model.w_field(columns + args.crest),
                                       bounds_error=False, fill_value=None)
        yield time, (lambda dx, z, grid=grid: grid(np.column_stack([z, dx]))), model.z, model.flux() / model.drag


def transient_w_at(args, samples):
    """Linear start-up w at the particles of each snapshot, samples holding
    (time, x - crest, z) per snapshot: one array per snapshot, and M(z)/M_L
    averaged over the times."""
    order = sorted(range(len(samples)), key=lambda i: samples[i][0])
    values, flux = [None] * len(samples), 0.0
    for index, (_, interpolate, levels, profile) in zip(order, transient_fields(args, [samples[i][0] for i in order])):
        values[index] = interpolate(samples[index][1], samples[index][2])
        flux = flux + profile
    return values, (levels, flux / len(samples))


def linear_w_at(args, linear, samples):
    """Linear w of --form at the particles of each snapshot (samples as in
    transient_w_at): one array per snapshot, and the start-up's M(z)/M_L
    averaged over the times (None for the steady forms)."""
    if args.form == "transient":
        return transient_w_at(args, samples)
    return [linear.vertical_velocity(dx, z) for _, dx, z in samples], None


def window_samples(paths, crest, period, window, sponge_bottom):
    """The gas of each snapshot within |x - crest| <= window and below the
    sponge: (time, x - crest, z) per snapshot, and w per snapshot."""
    samples, w_values = [], []
    for path in paths:
        x, v, _, time = read_gas(path)
        dx, z = wrap(x[:, 0] - crest, period), x[:, 1]
        inside = (np.abs(dx) <= window) & (z <= sponge_bottom)
        samples.append((time, dx[inside], z[inside]))
        w_values.append(v[inside, 1])
    return samples, w_values


def snapshots_between(run, start, end, slack=15.0):
    """The run folder's snapshots with start - slack <= time <= end + slack, s."""
    import glob
    return [path for path in sorted(glob.glob(f"{run}/*_0*.h5"))
            if start - slack <= revsph.read_snapshot(path).time <= end + slack]


def bin_mean(samples, values, ex, ez):
    """Mean of values per bin over all snapshots, samples holding (time,
    x - crest, z) per snapshot and values one array per snapshot; NaN
    where a bin holds no particle."""
    total, counts = np.zeros((len(ex) - 1, len(ez) - 1)), np.zeros((len(ex) - 1, len(ez) - 1))
    for (_, dx, z), value in zip(samples, values):
        total += np.histogram2d(dx, z, bins=[ex, ez], weights=value)[0]
        counts += np.histogram2d(dx, z, bins=[ex, ez])[0]
    return np.where(counts > 0, total / np.maximum(counts, 1), np.nan)


def pattern_metrics(model, linear):
    """Correlation, relative rms error and peak ratio of two w fields."""
    correlation = float(np.corrcoef(model, linear)[0, 1])
    error = float(math.sqrt(np.mean((model - linear) ** 2)) / math.sqrt(np.mean(linear ** 2)))
    peak_ratio = float(np.max(np.abs(model)) / np.max(np.abs(linear)))
    return correlation, error, peak_ratio


def layered_snapshot(path, height, velocity_of):
    """A snapshot at t = 3600 s of gas particle layers 500 m apart over |x - crest| <= 60 km, each layer
    displaced by the hydrostatic linear eta of a ridge h_m = height and moving at 20 m/s plus
    velocity_of(linear, x - crest, z), which gives (u', w)."""
    import h5py
    linear = Linear(20.0, height, 10000.0, form="hydrostatic")
    x0, z0 = np.meshgrid(np.arange(-60250.0, 60250.0, 500.0), np.arange(250.0, 25750.0, 500.0), indexing="ij")
    dx, z = x0.ravel(), (z0 + linear.eta(x0, z0)).ravel()
    u, w = velocity_of(linear, dx, z)
    with h5py.File(path, "w") as f:
        # What the tool reads of a snapshot (docs/snapshot-format.md): the mass only enters M(z).
        f.attrs["format"], f.attrs["time"] = "revsph-snapshot", 3600.0
        f["fields/x"] = np.column_stack([dx + 200000.0, z])
        f["fields/v"] = np.column_stack([20.0 + u, w])
        f["particles/kind"] = np.zeros(len(w), dtype=np.uint8)
        f["particles/mass"] = RHO0 * np.exp(-z / linear.H) * 500.0 ** 2


def score(path, *arguments):
    """This tool's --json summary of one snapshot, run as a command."""
    import os
    import subprocess
    package_parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = subprocess.run([sys.executable, "-m", "revsph_tools.mountain_waves", path, "--json", *arguments],
                         cwd=package_parent, capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def self_check():
    """The metric on an exact linear model: a snapshot of particle layers
    500 m apart, displaced by linear theory's own eta and carrying its w,
    scored by this tool end to end. Taken at the particles, the linear w
    must score exactly; taken at the bin centres it does not (the layers'
    displacement reads as error). Long's model must score a snapshot as
    the hydrostatic form does as h_m -> 0, and not at N h_m/U = 0.3. And
    the start-up's bilinear interpolation must stay within 2e-3 of its
    field."""
    import tempfile
    failures = []
    with tempfile.TemporaryDirectory() as folder:
        path = f"{folder}/exact_linear.h5"
        layered_snapshot(path, 100.0, lambda linear, dx, z: (0.0 * dx, linear.vertical_velocity(dx, z)))
        errors = {sample: score(path, "--sample", sample)["w_relative_rms_error"] for sample in ("particles", "centres")}
        print(f"exact linear w on displaced 500 m layers, scored from a snapshot: relative rms error "
              f"{errors['particles']:.1e} taken at the particles (limit 1e-12), {errors['centres']:.3f} at the bin "
              f"centres (the artefact the particles remove; more than 0.03 expected)")
        if errors["particles"] > 1e-12 or errors["centres"] < 0.03:
            failures.append("sampling")
        # A model that is neither reference: 0.9 of the hydrostatic u', w 1 km downstream.
        keys = ("w_pattern_correlation", "w_relative_rms_error", "w_peak_ratio", "M_over_reference_mean_1km_to_zb")
        gaps = {}
        for height in (1.0, 306.5):
            layered_snapshot(path, height, lambda linear, dx, z: tuple(0.9 * v for v in linear.velocities(dx - 1000.0, z)))
            pair = [score(path, "--height", str(height), "--form", form) for form in ("hydrostatic", "long")]
            gaps[height] = [abs(pair[0][key] - pair[1][key]) for key in keys]
        print(f"long against hydrostatic, one snapshot (0.9 of the hydrostatic u', w 1 km downstream): differences of "
              f"w correlation, w rms error, w peak ratio, mean M/M_reference {', '.join(f'{g:.1e}' for g in gaps[1.0])} "
              f"at h_m = 1 m, N h_m/U = 0.001 (limit 3e-3 each); control at h_m = 306.5 m, N h_m/U = 0.3: "
              f"{', '.join(f'{g:.3f}' for g in gaps[306.5])} (the largest must exceed 3e-2)")
        if max(gaps[1.0]) > 3e-3:
            failures.append("long at small amplitude")
        if max(gaps[306.5]) < 3e-2:
            failures.append("control: long at N h_m/U = 0.3")
    settings = argparse.Namespace(flow=20.0, height=100.0, half_width=10000.0, crest=200000.0, period=400000.0,
                                  sponge_bottom=19000.0, sponge_rate=0.005, window=40000.0, bin_x=2000.0)
    from .linear_transient import Transient
    reference = Transient(flow=20.0, height=100.0, half_width=10000.0, crest=200000.0, period=400000.0,
                          sponge_bottom=19000.0, sponge_rate=0.005)
    reference.advance(1800.0, 5.0)
    points = np.linspace(-39950.0, 39950.0, 81) + 37.0  # off the 200 m columns
    direct = reference.w_field(points + 200000.0)  # on the levels
    _, interpolate, levels, _ = next(transient_fields(settings, [1800.0]))
    px, pz = np.meshgrid(points, levels, indexing="xy")
    spread = np.abs(interpolate(px.ravel(), pz.ravel()).reshape(direct.shape) - direct).max() / np.abs(direct).max()
    print(f"start-up w interpolated between 200 m columns: largest difference {spread:.1e} of max |w| (limit 2e-3)")
    if spread > 2e-3:
        failures.append("interpolation")
    return failures


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("snapshots", nargs="*")
    p.add_argument("--crest", type=float, default=200000.0)
    p.add_argument("--period", type=float, default=400000.0, help="x extent of the channel, m")
    p.add_argument("--flow", type=float, default=20.0)
    p.add_argument("--height", type=float, default=100.0)
    p.add_argument("--half-width", type=float, default=10000.0)
    p.add_argument("--sponge-bottom", type=float, default=19000.0)
    p.add_argument("--spacing", type=float, default=500.0, help="particle spacing, m (the default --band)")
    p.add_argument("--form", choices=FORMS, default="hydrostatic",
                   help="w to compare with: steady linear hydrostatic (Queney), steady linear nonhydrostatic, the "
                        "linear nonhydrostatic initial-value problem at the snapshot times (tools/linear_transient.py), "
                        "or Long's steady finite-amplitude flow, Boussinesq (long) or density-scaled (long_density)")
    p.add_argument("--sponge-rate", type=float, default=0.005, help="alpha, 1/s, for --form transient")
    p.add_argument("--band", type=float, help="height band of M(z), m; default the spacing, so that each band holds "
                   "the same number of particle layers (500 m bands on 400 m layers alternate one and two)")
    p.add_argument("--bin-x", type=float, default=2000.0)
    p.add_argument("--bin-z", type=float, default=500.0)
    p.add_argument("--window", type=float, default=40000.0, help="|x - crest| for the w comparison, m")
    p.add_argument("--top", type=float, help="top of the w bins and of the M(z) summary (from 1 km), m; default the "
                   "sponge bottom (e.g. below the height where Long's isentropes stand vertical)")
    p.add_argument("--profile-csv")
    p.add_argument("--plot")
    p.add_argument("--json", action="store_true")
    p.add_argument("--points", nargs=2, type=float, metavar=("X", "Z"))
    p.add_argument("--sample", choices=["particles", "centres"], default="particles",
                   help="where the linear w is taken before binning: at the particles the model's w comes from "
                        "(like with like), or at the bin centres (with one particle "
                        "layer per bin the layer's displacement by the wave itself then reads as model error: "
                        "0.10 relative rms for exact linear w on the 500 m lattice, docs/mountain-waves.md)")
    p.add_argument("--exact-linear", action="store_true",
                   help="score the linear w of --form taken at the snapshots' particles in place of the model's w "
                        "(M(z) stays the model's): what the metric gives an exact linear model on this lattice")
    p.add_argument("--exact", choices=FORMS, metavar="FORM",
                   help="as --exact-linear with the w of FORM in place of the model's, scored against --form: e.g. "
                        "--exact transient --form long, what a model that follows the linear start-up exactly scores "
                        "against Long's model")
    p.add_argument("--linear-offset", nargs=2, type=float, default=[0.0, 0.0], metavar=("DX", "DZ"),
                   help="evaluate the linear w at each particle (each bin centre with --sample centres) plus (DX, DZ), m: how far the model's pattern "
                        "stands from linear theory's (a diagnosis; the metrics of record use 0 0)")
    p.add_argument("--self-check", action="store_true", help="check the metric itself (the test suite runs this)")
    p.add_argument("--startup-times", nargs="+", type=float, metavar="T",
                   help="without snapshots: the linear start-up averaged over these times (s) against the steady --form")
    args = p.parse_args()
    if args.self_check:
        failures = self_check()
        sys.exit(f"mountain_waves.py self-check failed: {', '.join(failures)}" if failures else 0)
    linear = reference_form(args)

    if args.points:
        u, w = linear.velocities(np.array([args.points[0]]), np.array([args.points[1]]))
        print(f"x={args.points[0]} z={args.points[1]} u'={u[0]:.6g} w={w[0]:.6g} m/s (M_L={linear.drag:.6g} N/m)")
        return
    # The w bins (edges and centres) within the window and below the sponge.
    ex = np.arange(-args.window, args.window + 1e-9, args.bin_x)
    top = args.sponge_bottom if args.top is None else args.top
    ez = np.arange(0.0, top + 1e-9, args.bin_z)
    cx, cz = 0.5 * (ex[1:] + ex[:-1]), 0.5 * (ez[1:] + ez[:-1])
    if args.startup_times:
        if args.snapshots or args.form == "transient":
            sys.exit("--startup-times takes no snapshots and a steady --form (hydrostatic or nonhydrostatic)")
        w_start, _ = transient_w(args, cx, cz, args.startup_times)
        _, w_lin = linear.velocities(*np.meshgrid(cx, cz, indexing="ij"))
        correlation, error, peak_ratio = pattern_metrics(w_start.ravel(), w_lin.ravel())
        print(json.dumps({"startup_times_s": args.startup_times, "form": args.form, "w_pattern_correlation": correlation,
                          "w_relative_rms_error": error, "w_peak_ratio": peak_ratio}))
        return
    if not args.snapshots:
        sys.exit("give snapshots, --points X Z, or --startup-times T ...")

    if args.band is None:
        args.band = args.spacing
    bands = np.arange(0.0, 26000.0 + 1e-9, args.band)
    centres = 0.5 * (bands[1:] + bands[:-1])
    flux = np.zeros(len(centres))
    times, samples, model_w = [], [], []
    for path in args.snapshots:
        x, v, mass, time = read_gas(path)
        times.append(time)
        dx = wrap(x[:, 0] - args.crest, args.period)
        z = x[:, 1]
        u_prime = v[:, 0] - args.flow
        w = v[:, 1]
        index = np.digitize(z, bands) - 1
        ok = (index >= 0) & (index < len(centres))
        flux += np.bincount(index[ok], weights=(mass * u_prime * w)[ok], minlength=len(centres)) / args.band
        inside = (np.abs(dx) <= args.window) & (z <= top)
        samples.append((time, dx[inside], z[inside]))
        model_w.append(w[inside])
    flux /= len(args.snapshots)
    ratio = flux / linear.drag
    if args.exact_linear or args.exact:
        # The w of a form (linear theory's own with --exact-linear) at the particles in place of the model's.
        exact = argparse.Namespace(**{**vars(args), "form": args.exact or args.form})
        model_w = linear_w_at(exact, reference_form(exact), samples)[0]
    # w against linear theory, averaged over the snapshots.
    w_model = bin_mean(samples, model_w, ex, ez)
    lx, lz = cx + args.linear_offset[0], cz + args.linear_offset[1]
    linear_flux = None
    if args.sample == "particles":
        # The linear w where each particle is, binned as the model's w is.
        shifted = [(time, dx + args.linear_offset[0], z + args.linear_offset[1]) for time, dx, z in samples]
        values, linear_flux = linear_w_at(args, linear, shifted)
        w_lin = bin_mean(samples, values, ex, ez)
    elif args.form == "transient":
        w_lin, linear_flux = transient_w(args, lx, lz, times)
    else:
        _, w_lin = linear.velocities(*np.meshgrid(lx, lz, indexing="ij"))
    good = np.isfinite(w_model)
    a, b = w_model[good], w_lin[good]
    correlation, error, peak_ratio = pattern_metrics(a, b)
    in_range = (centres >= 1000.0) & (centres <= top)
    # The reference's own M(z)/M_L on the bands: the start-up's at the same times, or the steady form's.
    if args.form == "transient":
        expected = np.interp(centres, linear_flux[0], linear_flux[1])
    else:
        expected = linear.flux_ratio(centres)
    against = ratio / expected
    summary = {
        "snapshots": len(args.snapshots), "times_s": times, "form": args.form, "sample": args.sample, "top_m": top,
        "M_L_N_per_m": linear.drag,
        "M_over_ML_min_1km_to_zb": float(ratio[in_range].min()), "M_over_ML_max_1km_to_zb": float(ratio[in_range].max()),
        "M_over_ML_mean_1km_to_zb": float(ratio[in_range].mean()),
        "reference_M_over_ML_min_1km_to_zb": float(expected[in_range].min()),
        "reference_M_over_ML_max_1km_to_zb": float(expected[in_range].max()),
        "reference_M_over_ML_mean_1km_to_zb": float(expected[in_range].mean()),
        "M_over_reference_min_1km_to_zb": float(against[in_range].min()),
        "M_over_reference_max_1km_to_zb": float(against[in_range].max()),
        "M_over_reference_mean_1km_to_zb": float(against[in_range].mean()),
        "M_within_10pct_of_reference_share_1km_to_zb": float(np.mean(np.abs(against[in_range] - 1.0) <= 0.1)),
        "w_pattern_correlation": correlation, "w_relative_rms_error": error, "w_peak_ratio": peak_ratio,
        "w_peak_model_m_per_s": float(np.max(np.abs(a))), "w_peak_linear_m_per_s": float(np.max(np.abs(b))),
    }
    if args.profile_csv:
        with open(args.profile_csv, "w") as out:
            out.write(f"z_m,M_N_per_m,M_over_ML,{args.form}_M_over_ML\n")
            for zc, m, r, e in zip(centres, flux, ratio, expected):
                out.write(f"{zc:.1f},{m:.6g},{r:.6g},{e:.6g}\n")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), gridspec_kw={"width_ratios": [3, 3, 1.4]})
        scale = float(np.nanmax(np.abs(w_lin)))
        source = f"{args.exact or args.form} (exact)" if args.exact or args.exact_linear else "revsph"
        for ax, field, title in ((axes[0], w_model, f"{source} w (m/s)"), (axes[1], w_lin, f"{args.form} w (m/s)")):
            mesh = ax.pcolormesh(ex / 1000, ez / 1000, field.T, cmap="RdBu_r", vmin=-scale, vmax=scale, shading="flat")
            ax.set_xlabel("x - x_crest (km)")
            ax.set_ylabel("z (km)")
            ax.set_title(title)
        fig.colorbar(mesh, ax=axes[:2], shrink=0.85)
        axes[2].plot(ratio, centres / 1000, "k.-", label="revsph")
        if top < args.sponge_bottom:
            axes[2].axhline(top / 1000, color="r", lw=0.8, ls="--")
        if args.form == "transient":
            axes[2].plot(linear_flux[1], linear_flux[0] / 1000, "b-", label="linear, same times")
        else:
            axes[2].plot(expected, centres / 1000, "b-", label=args.form)
        axes[2].legend(fontsize=8, loc="lower left")
        axes[2].axvspan(0.9, 1.1, color="0.85")
        axes[2].axhline(args.sponge_bottom / 1000, color="r", lw=0.8)
        axes[2].set_xlabel("M(z) / M_L")
        axes[2].set_ylabel("z (km)")
        axes[2].set_xlim(-0.5, 1.5)
        fig.suptitle(f"T-REX channel, h_m = {args.height:g} m, mean of {len(args.snapshots)} snapshots, t = {min(times):.0f}-{max(times):.0f} s; "
                     f"correlation {correlation:.3f}, peak ratio {peak_ratio:.2f}")
        fig.savefig(args.plot, dpi=110, bbox_inches="tight")
    if args.json:
        print(json.dumps(summary))
    else:
        for key, value in summary.items():
            print(f"{key}: {value}")


if __name__ == "__main__":
    main()
