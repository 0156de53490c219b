"""Effect of the fluid speed options (Case.fluid_update, wake_coarsening) on coupled runs.

    NUMBA_NUM_THREADS=1 .venv/bin/python studies/time-stepping/coupled_options.py

Runs the same case with each option set and reports the growth rate of max|z| (fit over t in
[5, 30], as tests/test_coupled.py) and z_center at the end, against the exact implicit scheme
with the full wake, plus the wall time (single thread, one run after another).
  A: FFFF, R1 = 0.1, T0 = 0.25, 8 x 8, dt = 0.05, t in [0, 30] (linear growth, as the dt-order test)
  B: FFFF, R1 = T0 = 10^-0.5, 10 x 10, dt = 0.05, t in [0, 70] (large-amplitude steady hump)
"""

from __future__ import annotations

import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from solver import Case, simulate  # noqa: E402

EXACT = {"fluid_update": "iterate", "wake_coarsening": 0.0}
VARIANTS = {
    "exact": EXACT,
    "wake_per_step": {**EXACT, "fluid_update": "wake_per_step"},
    "per_step": {**EXACT, "fluid_update": "per_step"},
    "coarsen0.1/2": {**EXACT, "wake_coarsening": 0.1, "wake_near": 2.0},
    "defaults": {},
}


def run(case, kw):
    t0 = time.perf_counter()
    ds = simulate(case.replace(**kw))
    return ds, time.perf_counter() - t0


def fit_rate(ds, t0=5.0, t1=30.0):
    t, A = ds.t.values, ds.zmax.values
    sel = (t > t0) & (A > 0) & (t < t1)
    return float(np.polyfit(t[sel], np.log(A[sel]), 1)[0])


CASES = {
    "A": Case(
        bc="FFFF",
        R1=0.1,
        T0=0.25,
        n_chord=8,
        n_span=8,
        chi=1.0,
        ic="symmetric",
        sigma=1e-5,
        stop="t_end",
        t_end=30.0,
        dt=0.05,
        output_every=4,
    ),
    "B": Case(
        bc="FFFF",
        R1=10**-0.5,
        T0=10**-0.5,
        nu=0.0,
        chi=1.0,
        ic="symmetric",
        n_chord=10,
        n_span=10,
        t_end=70.0,
        output_every=10,
    ),
}


def main(which):
    for name in which:
        case = CASES[name]
        ref = None
        for vname, kw in VARIANTS.items():
            ds, wall = run(case, kw)
            rate = fit_rate(ds)
            zc = float(ds.z_center.values[-1])
            its = float(np.mean(ds.iterations.values))
            if ref is None:
                ref = (rate, zc, ds)
            dz = np.max(np.abs(ds.z_center.values - ref[2].z_center.values))
            print(
                f"{name} {vname:14s} status={ds.attrs['status']} rate={rate:.6f} "
                f"(d={rate - ref[0]:+.2e}) z_center_end={zc:.6e} (rel d={zc / ref[1] - 1:+.2e}) "
                f"max|dz_center|={dz:.2e} it/step={its:.2f} wall={wall:.1f}s",
                flush=True,
            )


if __name__ == "__main__":
    main(sys.argv[1:] or list(CASES))
