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

From snapshots (HDF5, docs/snapshot-format.md), crest at x_c:
  M(z) = sum over gas particles in a height band of m_a (u_a - U) w_a / dz
         (m_a = rho_bar V_a, so this is the integral of rho_bar u' w' dx),
         averaged over the given snapshots, normalised by M_L;
  w binned on a grid (default 2 km x 500 m), against the linear w on the
  same bin centres for |x - x_c| <= 40 km and z <= z_b: pattern
  correlation, relative rms error, peak |w| ratio.

Usage:
  /usr/bin/python3 tools/mountain_waves.py SNAPSHOT.h5 [MORE.h5 ...]
      [--crest 200000] [--flow 20] [--height 100] [--half-width 10000]
      [--sponge-bottom 19000] [--form hydrostatic|nonhydrostatic]
      [--profile-csv F] [--plot F.png] [--json]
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

R, CP, G, T0, RHO0 = 287.05, 1004.675, 9.81, 250.0, 1.393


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
            integrand = self.hm * self.a * np.exp(-k * self.a) * np.exp(1j * (k * x.reshape(-1, 1) + m * z.reshape(-1, 1)))
            value = np.trapz(integrand, k, axis=1).real.reshape(x.shape)
        return value * np.exp(z / (2.0 * self.H))

    def velocities(self, x, z, step=1.0):
        """(u', w) by centred differences of eta (m), times U."""
        w = self.U * (self.eta(np.asarray(x) + step, z) - self.eta(np.asarray(x) - step, z)) / (2 * step)
        # d/dz of eta without the density factor, then the factor (as PHYSICS.md writes it).
        factor = np.exp(np.asarray(z, float) / (2.0 * self.H))
        bare = lambda zz: self.eta(x, zz) / np.exp(np.asarray(zz, float) / (2.0 * self.H))
        u = -self.U * (bare(np.asarray(z) + step) - bare(np.asarray(z) - step)) / (2 * step) * factor
        return u, w


def read_snapshot(path):
    import h5py
    with h5py.File(path, "r") as f:
        x, v, kind = f["fields/x"][:], f["fields/v"][:], f["fields/kind"][:]
        mass = f["particles/mass"][:] if "particles/mass" in f else None
        time = float(f.attrs["time"]) if "time" in f.attrs else float("nan")
    gas = kind == 0
    return x[gas], v[gas], (mass[gas] if mass is not None else None), time


def wrap(dx, period):
    return (dx + 0.5 * period) % period - 0.5 * period


def transient_w(args, cx, cz, times):
    """Linear w on the bin centres and M(z)/M_L, averaged over the snapshot
    times, from the initial-value problem (impulsive start at t = 0)."""
    from linear_transient import Transient
    model = Transient(flow=args.flow, height=args.height, half_width=args.half_width, crest=args.crest,
                      period=args.period, sponge_bottom=args.sponge_bottom, sponge_rate=args.sponge_rate)
    w = np.zeros((len(cx), len(cz)))
    flux = np.zeros_like(model.z)
    for t in sorted(times):
        model.advance(t, 5.0)
        field = model.w_field(cx + args.crest)
        w += np.array([np.interp(cz, model.z, column) for column in field.T])
        flux += model.flux() / model.drag
    return w / len(times), (model.z, flux / len(times))


def pattern_metrics(model, linear):
    """Correlation, relative rms error and peak ratio of two w fields."""
    correlation = float(np.corrcoef(model, linear)[0, 1])
    error = float(math.sqrt(np.mean((model - linear) ** 2)) / math.sqrt(np.mean(linear ** 2)))
    peak_ratio = float(np.max(np.abs(model)) / np.max(np.abs(linear)))
    return correlation, error, peak_ratio


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("snapshots", nargs="*")
    p.add_argument("--crest", type=float, default=200000.0)
    p.add_argument("--period", type=float, default=400000.0, help="x extent of the channel, m")
    p.add_argument("--flow", type=float, default=20.0)
    p.add_argument("--height", type=float, default=100.0)
    p.add_argument("--half-width", type=float, default=10000.0)
    p.add_argument("--sponge-bottom", type=float, default=19000.0)
    p.add_argument("--spacing", type=float, default=500.0, help="particle spacing (volume dr^2), m")
    p.add_argument("--form", choices=["hydrostatic", "nonhydrostatic", "transient"], default="hydrostatic",
                   help="linear w to compare with: steady hydrostatic (Queney), steady nonhydrostatic, or the "
                        "nonhydrostatic initial-value problem at the snapshot times (tools/linear_transient.py)")
    p.add_argument("--sponge-rate", type=float, default=0.005, help="alpha, 1/s, for --form transient")
    p.add_argument("--band", type=float, help="height band of M(z), m; default the spacing, so that each band holds "
                   "the same number of particle layers (500 m bands on 400 m layers alternate one and two)")
    p.add_argument("--bin-x", type=float, default=2000.0)
    p.add_argument("--bin-z", type=float, default=500.0)
    p.add_argument("--window", type=float, default=40000.0, help="|x - crest| for the w comparison, m")
    p.add_argument("--profile-csv")
    p.add_argument("--plot")
    p.add_argument("--json", action="store_true")
    p.add_argument("--points", nargs=2, type=float, metavar=("X", "Z"))
    p.add_argument("--linear-offset", nargs=2, type=float, default=[0.0, 0.0], metavar=("DX", "DZ"),
                   help="evaluate the linear w at each bin centre plus (DX, DZ), m: how far the model's pattern "
                        "stands from linear theory's (a diagnosis; the metrics of record use 0 0)")
    p.add_argument("--startup-times", nargs="+", type=float, metavar="T",
                   help="without snapshots: the linear start-up averaged over these times (s) against the steady --form")
    args = p.parse_args()
    linear = Linear(args.flow, args.height, args.half_width, form="nonhydrostatic" if args.form == "transient" else args.form)

    if args.points:
        u, w = linear.velocities(np.array([args.points[0]]), np.array([args.points[1]]))
        print(f"x={args.points[0]} z={args.points[1]} u'={u[0]:.6g} w={w[0]:.6g} m/s (M_L={linear.drag:.6g} N/m)")
        return
    # The w bins (edges and centres) within the window and below the sponge.
    ex = np.arange(-args.window, args.window + 1e-9, args.bin_x)
    ez = np.arange(0.0, args.sponge_bottom + 1e-9, args.bin_z)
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

    volume = args.spacing ** 2
    if args.band is None:
        args.band = args.spacing
    bands = np.arange(0.0, 26000.0 + 1e-9, args.band)
    centres = 0.5 * (bands[1:] + bands[:-1])
    flux = np.zeros(len(centres))
    w_sum = np.zeros((len(ex) - 1, len(ez) - 1))
    counts = np.zeros_like(w_sum)
    times = []
    for path in args.snapshots:
        x, v, mass, time = read_snapshot(path)
        times.append(time)
        dx = wrap(x[:, 0] - args.crest, args.period)
        z = x[:, 1]
        if mass is None:
            mass = RHO0 * np.exp(-z / linear.H) * volume
        u_prime = v[:, 0] - args.flow
        w = v[:, 1]
        index = np.digitize(z, bands) - 1
        ok = (index >= 0) & (index < len(centres))
        flux += np.bincount(index[ok], weights=(mass * u_prime * w)[ok], minlength=len(centres)) / args.band
        s, _, _ = np.histogram2d(dx, z, bins=[ex, ez], weights=w)
        c, _, _ = np.histogram2d(dx, z, bins=[ex, ez])
        w_sum += s
        counts += c
    flux /= len(args.snapshots)
    ratio = flux / linear.drag
    # w against linear theory on the bin centres, averaged over the snapshots.
    w_model = np.where(counts > 0, w_sum / np.maximum(counts, 1), np.nan)
    lx, lz = cx + args.linear_offset[0], cz + args.linear_offset[1]
    linear_flux = None
    if args.form == "transient":
        w_lin, linear_flux = transient_w(args, lx, lz, times)
    else:
        _, w_lin = linear.velocities(*np.meshgrid(lx, lz, indexing="ij"))
    good = np.isfinite(w_model)
    a, b = w_model[good], w_lin[good]
    correlation, error, peak_ratio = pattern_metrics(a, b)
    in_range = (centres >= 1000.0) & (centres <= args.sponge_bottom)
    summary = {
        "snapshots": len(args.snapshots), "times_s": times, "form": args.form, "M_L_N_per_m": linear.drag,
        "M_over_ML_min_1km_to_zb": float(ratio[in_range].min()), "M_over_ML_max_1km_to_zb": float(ratio[in_range].max()),
        "M_over_ML_mean_1km_to_zb": float(ratio[in_range].mean()),
        "w_pattern_correlation": correlation, "w_relative_rms_error": error, "w_peak_ratio": peak_ratio,
        "w_peak_model_m_per_s": float(np.max(np.abs(a))), "w_peak_linear_m_per_s": float(np.max(np.abs(b))),
    }
    if args.profile_csv:
        with open(args.profile_csv, "w") as out:
            out.write("z_m,M_N_per_m,M_over_ML\n")
            for zc, m, r in zip(centres, flux, ratio):
                out.write(f"{zc:.1f},{m:.6g},{r:.6g}\n")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), gridspec_kw={"width_ratios": [3, 3, 1.4]})
        scale = float(np.nanmax(np.abs(w_lin)))
        for ax, field, title in ((axes[0], w_model, "revsph w (m/s)"), (axes[1], w_lin, f"linear ({args.form}) w (m/s)")):
            mesh = ax.pcolormesh(ex / 1000, ez / 1000, field.T, cmap="RdBu_r", vmin=-scale, vmax=scale, shading="flat")
            ax.set_xlabel("x - x_crest (km)")
            ax.set_ylabel("z (km)")
            ax.set_title(title)
        fig.colorbar(mesh, ax=axes[:2], shrink=0.85)
        axes[2].plot(ratio, centres / 1000, "k.-", label="revsph")
        if linear_flux is not None:
            axes[2].plot(linear_flux[1], linear_flux[0] / 1000, "b-", label="linear, same times")
            axes[2].legend(fontsize=8, loc="lower left")
        axes[2].axvspan(0.9, 1.1, color="0.85")
        axes[2].axhline(args.sponge_bottom / 1000, color="r", lw=0.8)
        axes[2].set_xlabel("M(z) / M_L")
        axes[2].set_ylabel("z (km)")
        axes[2].set_xlim(-0.5, 1.5)
        fig.suptitle(f"T-REX baseline, mean of {len(args.snapshots)} snapshots, t = {min(times):.0f}-{max(times):.0f} s; "
                     f"correlation {correlation:.3f}, peak ratio {peak_ratio:.2f}")
        fig.savefig(args.plot, dpi=110, bbox_inches="tight")
    if args.json:
        print(json.dumps(summary))
    else:
        for key, value in summary.items():
            print(f"{key}: {value}")


if __name__ == "__main__":
    main()
