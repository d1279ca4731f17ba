"""A measured M(z)/M_L profile (tools/mountain_waves.py --profile-csv),
read once and printed beside a linear column, for the flux tools."""
import csv

import numpy as np


def read(path):
    """{band centre z (m): M/M_L}, empty without a path."""
    if not path:
        return {}
    return {float(row["z_m"]): float(row["M_over_ML"]) for row in csv.DictReader(open(path))}


def near(measured, z, reach=500.0):
    """Mean of the bands within reach of z, or None."""
    values = [v for zz, v in measured.items() if abs(zz - z) <= reach]
    return float(np.mean(values)) if values else None


def print_rows(rows, column, measured):
    print(f"z_m,{column}" + (",measured_M_over_ML (mean of bands within 500 m)" if measured else ""))
    for row in rows:
        extra = f",{row['measured_M_over_ML']:.3f}" if row["measured_M_over_ML"] is not None else ""
        print(f"{row['z_m']:.0f},{row[column]:.3f}{extra}")
