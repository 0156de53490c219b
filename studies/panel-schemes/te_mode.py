"""The trailing-edge-localized linear mode: growth rate vs panel count and dt (README, "Known open
problem"). FFFF, chi = 1, R1 = 0.1, T0 = 0.2, symmetric IC with sigma = 1e-5; rate from the
classifier's fit of the linear phase; the mode's peak position along the midspan."""

import time

import numpy as np

from solver import Case, simulate
from solver.study.outcomes import classify

for n, dt in ((12, 0.05), (16, 0.05), (20, 0.05), (24, 0.05), (16, 0.025), (16, 0.0125)):
    c = Case(
        bc="FFFF",
        R1=0.1,
        T0=0.2,
        n_chord=n,
        n_span=n,
        dt=dt,
        ic="symmetric",
        sigma=1e-5,
        t_end=30,
        stop="growth_measured",
        stop_growth=1000,
        output_every=int(round(0.2 / dt)),
    )
    t0 = time.time()
    ds = simulate(c)
    row = classify(ds)
    z = ds.r.sel(xyz="z").values[-1].astype(float)
    i_peak = int(np.argmax(np.abs(z[:, n // 2])))
    print(
        f"n = {n:3d} dt = {dt:<7g} growth rate {row['growth_rate']:.3f}  "
        f"peak at node {i_peak} of {n}  ({time.time() - t0:.0f} s)",
        flush=True,
    )
