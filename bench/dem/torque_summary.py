#!/usr/bin/env python3
"""Joint torque of DEM swimmer runs (docs/dem.md, torque against frequency).

    torque_summary.py F_HZ:RUN.h5 [F_HZ:RUN.h5 ...]

For each run file (`dem run` / `bench_dem_run run` of a swimmer scene): the RMS over time of each
joint's torque /model/dem/torque over t >= 1/f (the second cycle on; the first holds the start),
then the RMS over the body and the largest joint value with its position s/L."""
import sys

import h5py
import numpy as np


def summary(f_hz, path):
    with h5py.File(path, "r") as run:
        tau = run["/model/dem/torque"][...]
        t = run["/model/dem/times_s"][...]
        s = run["/model/dem/positions_s"][...]
    keep = t >= 1.0 / f_hz
    rms = np.sqrt(np.mean(tau[keep] ** 2, axis=0))
    body = np.sqrt(np.mean(rms ** 2))
    return keep.sum(), body, rms.max(), s[np.argmax(rms)] / s[-1]


def main(args):
    if not args:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for arg in args:
        f_text, path = arg.split(":", 1)
        n, body, peak, where = summary(float(f_text), path)
        print(f"f {float(f_text):g} Hz: {n} samples, body RMS torque {body * 1e3:.3f} mN m, "
              f"largest {peak * 1e3:.3f} mN m at s/L {where:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
