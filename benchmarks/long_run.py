"""Per-step cost against simulated time, peak memory and store size of a paper-resolution run.

    /usr/bin/time -v python benchmarks/long_run.py --t-end 60 --out /tmp/long.zarr

FFFF, 20 x 40 panels, dt = 0.05, wake_length 20 (saturated from t = 20 on), symmetric IC.
Prints the median wall time per step over windows of simulated time and the store size.
"""

import argparse
from pathlib import Path

import numpy as np

from solver import Case, simulate

ap = argparse.ArgumentParser()
ap.add_argument("--t-end", type=float, default=60.0)
ap.add_argument("--out", default="/tmp/long_run.zarr")
args = ap.parse_args()
case = Case(bc="FFFF", ic="symmetric", R1=10**-0.5, T0=10**-0.5, n_chord=20, n_span=40, t_end=args.t_end)
ds = simulate(case, store=args.out, progress=True)
t, w, it = ds.t_step.values, ds.wall_step.values, ds.iterations.values
edges = np.arange(0.0, args.t_end + 1e-9, 10.0)
for a, b in zip(edges[:-1], edges[1:]):
    m = (t > a) & (t <= b)
    print(
        f"t in ({a:4.0f}, {b:4.0f}]: median {1e3 * np.median(w[m]):6.1f} ms/step, "
        f"{np.mean(it[m]):.2f} iterations/step, {1e3 * np.median(w[m] / it[m]):5.1f} ms/iteration"
    )
size = sum(f.stat().st_size for f in Path(args.out).rglob("*") if f.is_file())
print(
    f"status {ds.attrs['status']}, wall {ds.attrs['wall_time']:.0f} s, store {size / 1e6:.1f} MB "
    f"for {ds.sizes['t']} snapshots ({size / 1e6 / ds.sizes['t'] * 2000:.0f} MB per t = 1000 "
    f"at output_every = {case.output_every})"
)
