#!/usr/bin/python3
"""Where the vertical velocity of a T-REX run grows: for every n-th
snapshot, the rms w of the gas 1-19 km up in bands of distance from the
crest (km, negative upstream), the rms w of the far field (more than 80 km
from the crest) in 4 km layers, and the largest |w| with where it is.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_w_growth.py RUN_DIR [--every 4]

The channel's length and the crest are the run's scene (with its --set
overrides), read from the snapshots. Run from the repository root.
"""
import argparse

import numpy as np

from revsph_tools.mountain_waves import read_gas, wrap
from revsph_tools.snapshot_scene import run_snapshots

BANDS_KM = [(-200, -80), (-80, -40), (-40, 0), (0, 40), (40, 80), (80, 200)]
LAYERS_KM = range(0, 24, 4)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("--every", type=int, default=4)
    args = parser.parse_args()
    paths, scene = run_snapshots(args.run, "trex_w_growth.py")
    period, crest = scene["domain"]["size"][0], scene["terrain"]["crest"]
    print("t_h," + ",".join(f"rms_w_{lo}_{hi}_km" for lo, hi in BANDS_KM) + ","
          + ",".join(f"far_rms_w_{z}_{z + 4}_km" for z in LAYERS_KM) + ",max_abs_w,at_km_from_crest,at_z_km (m/s)")
    for path in paths[:: args.every]:
        x, v, _, time = read_gas(path)
        w, height = v[:, 1], x[:, 1]
        offset = wrap(x[:, 0] - crest, period)
        aloft = (height > 1000.0) & (height < 19000.0)

        def rms(mask):
            return float(np.sqrt(np.mean(w[mask] ** 2))) if mask.any() else float("nan")

        bands = [rms(aloft & (offset >= lo * 1e3) & (offset < hi * 1e3)) for lo, hi in BANDS_KM]
        far = np.abs(offset) > 80e3
        layers = [rms(far & (height >= z * 1e3) & (height < (z + 4) * 1e3)) for z in LAYERS_KM]
        peak = int(np.argmax(np.abs(w)))
        print(f"{time / 3600:.2f}," + ",".join(f"{b:.3f}" for b in bands) + "," + ",".join(f"{l:.3f}" for l in layers)
              + f",{abs(w[peak]):.2f},{offset[peak] / 1e3:.1f},{height[peak] / 1e3:.1f}")


if __name__ == "__main__":
    main()
