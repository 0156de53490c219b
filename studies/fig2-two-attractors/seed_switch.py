"""Issue 13, item 2: the time of the symmetric switch of fig. 2(a) against Case.asymmetry_seed.

FFFF, chi = 1, nu = 0, (R1, T0) = (10^-0.5, 10^-0.5), skewed start, 20 x 40 panels (Case
defaults). The skewed start is invariant under (y, z) -> (-y, -z), so z_center = 0 exactly until
the symmetric single hump is seeded; the switch time is the first output time with
|z_center| >= 0.5 |z_center(t_end)| (the hump's own scale). Seeds 0 (round-off only) to 1e-4.

    python studies/fig2-two-attractors/seed_switch.py [--seeds 0 1e-14 1e-10 1e-7 1e-4] [--t-end 120] [--n 20x40]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from solver import Case, simulate


def switch_time(ds, frac=0.5):
    t, zc = ds.t.values, np.abs(ds.z_center.values)
    if zc[-1] < 1e-3:
        return float("nan")
    hit = np.nonzero(zc >= frac * zc[-1])[0]
    return float(t[hit[0]])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=float, nargs="+", default=[0.0, 1e-14, 1e-10, 1e-7, 1e-4])
    ap.add_argument("--t-end", type=float, default=120.0)
    ap.add_argument("--n", default="20x40")
    a = ap.parse_args()
    nc, ns = (int(x) for x in a.n.split("x"))
    for s in a.seeds:
        c = Case(
            bc="FFFF",
            ic="skewed",
            R1=10**-0.5,
            T0=10**-0.5,
            nu=0.0,
            chi=1.0,
            n_chord=nc,
            n_span=ns,
            t_end=a.t_end,
            output_every=4,
            asymmetry_seed=s,
        )
        t0 = time.perf_counter()
        ds = simulate(c)
        row = {
            "seed": s,
            "n": a.n,
            "status": ds.attrs["status"],
            "t_reached": ds.attrs["t_reached"],
            "switch_t": switch_time(ds),
            "z_center_end": float(ds.z_center[-1]),
            "z_asymm_end": float(ds.z_asymm[-1]),
            "wall_s": round(time.perf_counter() - t0, 1),
        }
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
