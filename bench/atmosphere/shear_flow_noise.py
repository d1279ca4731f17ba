#!/usr/bin/python3
"""How far a sheared background flow departs from itself: for every
snapshot of a run folder, the rms and largest |u - U(z)| and the rms and
largest |w| over the gas particles, m/s, U(z) the wind column of the
scene's [sounding] (from the snapshot's scene, --set overrides included).
Over flat ground the parallel shear flow is steady, so all of it is the
model's error.

    PYTHONPATH=tools /usr/bin/python3 bench/atmosphere/shear_flow_noise.py RUN_DIR
"""
import glob
import os
import sys

import numpy as np

from revsph_tools import revsph
from revsph_tools.snapshot_scene import scene_of


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    files = sorted(glob.glob(os.path.join(sys.argv[1], "*[0-9].h5")))
    if not files:
        sys.exit(f"no snapshots in {sys.argv[1]}")
    print("t_h,rms_u_minus_U,max_u_minus_U,rms_w,max_w (m/s)")
    for path in files:
        snapshot = revsph.read_snapshot(path)
        levels = scene_of(snapshot)["sounding"]["levels"]
        if len(levels[0]) < 3:
            sys.exit("the scene's sounding has no wind column")
        heights, winds = np.array([row[0] for row in levels]), np.array([row[2] for row in levels])
        gas = snapshot.kind == 0
        vertical = snapshot.metadata["dimension"] - 1
        du = snapshot.v[gas, 0] - np.interp(snapshot.x[gas, vertical], heights, winds)
        w = snapshot.v[gas, vertical]
        print(f"{snapshot.time / 3600:.2f},{np.sqrt(np.mean(du**2)):.4f},{np.abs(du).max():.4f},"
              f"{np.sqrt(np.mean(w**2)):.4f},{np.abs(w).max():.4f}")


if __name__ == "__main__":
    main()
