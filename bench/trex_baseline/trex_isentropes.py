#!/usr/bin/python3
"""The isentropes of a T-REX run against Long's model: how far they are
displaced and where they stand vertical (overturn).

Each gas particle keeps its entropy, and the scene starts with level
isentropes, so a particle's height at t = 0 labels its isentrope: its
displacement is eta = z(t) - z(0). For every n-th snapshot, over the
particles within --window of the crest whose isentrope starts in one of
the 500 m layers centred on 1 km, 1.5 km, ... below --top (the lattice's
rows start 500 m apart, near those heights, so each layer holds one row):
- eta binned (--column in x, 2 km by default; the same layers, by the
  particle's present height) against Long's
  displacement delta(x, z) at the same particles, Boussinesq (with the
  linear growth exp(z/2H), as tools/mountain_waves.py's form long) and
  density-scaled (form long_density): correlation, rms error over the
  reference's rms, peak ratio;
- the isentrope spacing: the mean height of each isentrope layer per
  column; its rise from one layer to the next over 500 m is dz/dz0 (1 at rest, 0 where the isentropes stand vertical, negative where
  they have overturned). Its least value, where, and the share of column
  layers below 0.5; the same for both Long forms (streamlines through the
  same upstream heights, x at the column centres; an overturned Long
  streamline counts as 0; the Boussinesq form's own streamlines, without
  the growth, which only its scored displacement carries);
- the least Richardson number N^2 (dz0/dz) / (du/dz)^2 of the flow binned
  on 2 km x 1 km by where the particles are (below 0.25 shear can
  overturn the isentropes).
With --layers, beneath each row, per 2 km layer: the correlation of eta
and of w with the density-scaled Long flow, at the particles of the layer.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_isentropes.py RUN_DIR [--every 4] [--column 1000] [--layers] [--top 19000]

The ridge (h_m, half-width, crest), U, the channel and the sponge bottom
are the run's scene, read from its snapshots; T = 250 K (the isothermal
scenes). Run from the repository root.
"""
import argparse

import numpy as np

from revsph_tools import revsph
from revsph_tools.long_model import Long
from revsph_tools.mountain_waves import wrap
from revsph_tools.snapshot_scene import run_snapshots

LAYER = 500.0
FORMS = {"long": "boussinesq", "long_density": "density"}


def binned(values, ix, iz, shape):
    """Mean of values per (ix, iz) bin; NaN where a bin is empty."""
    total, count = np.zeros(shape), np.zeros(shape)
    np.add.at(total, (ix, iz), values)
    np.add.at(count, (ix, iz), 1.0)
    return np.where(count > 0, total / np.maximum(count, 1.0), np.nan)


def agreement(model, reference):
    both = np.isfinite(model) & np.isfinite(reference)
    a, b = model[both], reference[both]
    correlation = float(np.corrcoef(a, b)[0, 1])
    error = float(np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b ** 2)))
    return correlation, error, float(np.max(np.abs(a)) / np.max(np.abs(b)))


def spacing(layer_heights):
    """dz/dz0 between consecutive layers of each column (NaN where a layer is empty)."""
    return np.diff(layer_heights, axis=1) / LAYER


def least(rise, centres_x, centres_z0):
    """Least dz/dz0, its column (km from the crest), its layer pair's mean upstream height (km), share below 0.5."""
    finite = np.where(np.isfinite(rise), rise, np.inf)
    i, k = np.unravel_index(int(np.argmin(finite)), rise.shape)
    share = float(np.mean(rise[np.isfinite(rise)] < 0.5))
    return float(rise[i, k]), centres_x[i] / 1e3, 0.5 * (centres_z0[k] + centres_z0[k + 1]) / 1e3, share


def least_richardson(x, z, z0, u, window, buoyancy, bin_x=2000.0, bin_z=1000.0):
    """Least N^2 (dz0/dz) / (du/dz)^2 over bins of bin_x x bin_z (by current position) above the lowest kilometre."""
    edges_x = np.arange(-window, window + 1e-9, bin_x)
    edges_z = np.arange(0.0, z.max() + bin_z, bin_z)
    ix = np.clip(np.searchsorted(edges_x, x, side="right") - 1, 0, len(edges_x) - 2)
    iz = np.clip(np.searchsorted(edges_z, z, side="right") - 1, 0, len(edges_z) - 2)
    shape = (len(edges_x) - 1, len(edges_z) - 1)
    shear = np.diff(binned(u, ix, iz, shape), axis=1) / bin_z
    stratification = np.diff(binned(z0, ix, iz, shape), axis=1) / bin_z
    number = buoyancy ** 2 * stratification[:, 1:] / shear[:, 1:] ** 2
    return float(np.nanmin(np.where(np.isfinite(number), number, np.nan)))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("--every", type=int, default=4)
    parser.add_argument("--window", type=float, default=40000.0, help="|x - crest|, m")
    parser.add_argument("--column", type=float, default=2000.0, help="width of the x bins, m")
    parser.add_argument("--layers", action="store_true", help="per 2 km layer, eta and w against Long (density-scaled)")
    parser.add_argument("--top", type=float, help="highest upstream height of an isentrope, m (default the sponge bottom)")
    args = parser.parse_args()
    paths, scene = run_snapshots(args.run, "trex_isentropes.py")
    first = revsph.read_snapshot(paths[0])
    if first.time != 0.0:
        raise SystemExit(f"trex_isentropes.py: the first snapshot of {args.run} is at t = {first.time} s, not 0: "
                         "the isentropes are labelled by the heights at t = 0")
    period, crest = scene["domain"]["size"][0], scene["terrain"]["crest"]
    height = float(scene["terrain"].get("height", 100.0))
    half_width = float(scene["terrain"].get("half_width", 10000.0))
    flow = float(scene.get("flow", {}).get("velocity", 20.0))
    top = float(scene.get("sponge", {}).get("bottom", 19000.0)) if args.top is None else args.top
    gas = first.kind == 0
    start_height = first.x[gas][:, 1]
    edges_x = np.arange(-args.window, args.window + 1e-9, args.column)
    edges_z = np.arange(1000.0, top + 1e-9, LAYER) - 0.5 * LAYER
    labelled = (start_height >= edges_z[0]) & (start_height < edges_z[-1])
    centres_x, centres_z0 = 0.5 * (edges_x[1:] + edges_x[:-1]), 0.5 * (edges_z[1:] + edges_z[:-1])
    shape = (len(centres_x), len(centres_z0))
    references = {form: Long(flow, height, half_width, scaling=scaling) for form, scaling in FORMS.items()}

    # Long's isentrope spacing, from streamlines through the layer centres' upstream heights.
    reference_rise = {}
    for form, model in references.items():
        heights = np.array([model.streamline(centres_x, z0) for z0 in centres_z0]).T
        rise = spacing(heights)
        reference_rise[form] = np.maximum(np.where(np.isfinite(rise), rise, 0.0), 0.0)  # overturned: 0
    print(f"# {args.run}: h_m {height:g} m, a {half_width:g} m, U {flow:g} m/s (N h_m/U = "
          f"{references['long'].N * height / flow:.3f}); isentropes from 1 km to {top:g} m upstream, "
          f"within {args.window / 1e3:g} km of the crest; bins {args.column / 1e3:g} km x {LAYER:g} m")
    for form, rise in reference_rise.items():
        value, at_x, at_z, share = least(rise, centres_x, centres_z0)
        print(f"# Long ({form}{', its own streamlines without the growth' if form == 'long' else ''}), steady: least dz/dz0 {value:.3f} at {at_x:+.0f} km, {at_z:.2f} km up; "
              f"share below 0.5 {share:.3f}")
    print("t_h,rms_eta_m," + ",".join(f"eta_corr_{f},eta_rel_rms_error_{f},eta_peak_ratio_{f}" for f in FORMS)
          + ",least_dz_dz0,at_km_from_crest,at_upstream_km,share_below_half,least_richardson")
    for path in paths[:: args.every]:
        snapshot = revsph.read_snapshot(path)
        position, velocity = snapshot.x[snapshot.kind == 0], snapshot.v[snapshot.kind == 0]
        offset = wrap(position[:, 0] - crest, period)
        inside = labelled & (np.abs(offset) < args.window) & np.isfinite(position[:, 1])
        x, z, z0 = offset[inside], position[inside, 1], start_height[inside]
        eta = z - z0
        ix = np.clip(np.searchsorted(edges_x, x, side="right") - 1, 0, shape[0] - 1)
        # eta against Long at the particles, binned by where the particles are now.
        iz_now = np.searchsorted(edges_z, z, side="right") - 1
        now = (iz_now >= 0) & (iz_now < shape[1])
        model_eta = binned(eta[now], ix[now], iz_now[now], shape)
        scores = []
        for form, model in references.items():
            delta = model.displacement(x[now], z[now])[0]
            if form == "long":
                delta = delta * np.exp(z[now] / (2.0 * model.H))
            scores.extend(agreement(model_eta, binned(delta, ix[now], iz_now[now], shape)))
        # The isentrope spacing, layers by upstream height.
        iz0 = np.clip(np.searchsorted(edges_z, z0, side="right") - 1, 0, shape[1] - 1)
        value, at_x, at_z, share = least(spacing(binned(z, ix, iz0, shape)), centres_x, centres_z0)
        richardson = least_richardson(x, z, z0, velocity[inside, 0], args.window, references["long"].N)
        print(f"{snapshot.time / 3600:.2f},{np.sqrt(np.mean(eta ** 2)):.1f}," + ",".join(f"{s:.3f}" for s in scores)
              + f",{value:.3f},{at_x:+.0f},{at_z:.2f},{share:.3f},{richardson:.2f}")
        if args.layers:
            model = references["long_density"]
            for bottom in np.arange(1000.0, top - 1.0, 2000.0):
                layer = (z >= bottom) & (z < bottom + 2000.0)
                delta = model.displacement(x[layer], z[layer])[0]
                w_long = model.velocities(x[layer], z[layer])[1]
                print(f"#   {bottom / 1e3:.0f}-{(bottom + 2000.0) / 1e3:.0f} km: eta correlation "
                      f"{np.corrcoef(eta[layer], delta)[0, 1]:.3f}, w correlation "
                      f"{np.corrcoef(velocity[inside][layer, 1], w_long)[0, 1]:.3f}")


if __name__ == "__main__":
    main()
