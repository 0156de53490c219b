"""Accuracy cost of the far-wake coarsening (VortexLattice(wake_coarsening=, wake_near=)).

    NUMBA_NUM_THREADS=1 .venv/bin/python studies/time-stepping/wake_accuracy.py

Prescribed-motion runs (8 x 16 panels, chi = 1, dt = 0.05, wake_length = 20: the same 400
wake rows per strip as the paper-size case) with the exact wake vs coarsened variants:
  * steady: impulsive start of a flat plate at 5 deg, CL at t = 40 (far ring reached);
  * heave k = 2, 1 and 0.5: z = 0.05 sin(k t) flat heaving plate, max |CL - CL_exact| over
    t in [25, 40] relative to max |CL_exact| there.
Reports the evaluated wake rows per strip (at the end) and the error of each variant.
"""

from __future__ import annotations

import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from solver import Case  # noqa: E402
from solver.fluid.geometry import flat_nodes  # noqa: E402
from solver.fluid.lattice import VortexLattice  # noqa: E402
from solver.fluid.prescribed import run_prescribed  # noqa: E402
from solver.fluid.wake import coarsen_wake  # noqa: E402

NC, NS, CHI, DT, L, T_END = 8, 16, 1.0, 0.05, 20.0, 40.0
VARIANTS = [(0.0, 0.0), (0.1, 2.0), (0.2, 2.0), (0.2, 1.0), (0.3, 1.0), (0.5, 1.0)]


def heave(k, amp=0.05):
    r0 = flat_nodes(NC, NS, CHI)

    def r(t):
        out = r0.copy()
        out[..., 2] = amp * np.sin(k * t)
        return out

    return r


def rows_after(ratio, near):
    VortexLattice(NC, NS, CHI, DT, L)
    off = np.concatenate([[0.0], DT * (0.5 + np.arange(400)), [L + 1000.0]])
    st = np.zeros((401, NS))
    return coarsen_wake(off, st, ratio, near, keep_last=True)[1].shape[0] if ratio else 401


def main():
    c = Case(
        membrane="prescribed",
        chi=CHI,
        n_chord=NC,
        n_span=NS,
        dt=DT,
        t_end=T_END,
        wake_length=L,
        alpha_deg=5.0,
        output_every=1,
    )
    res = {}
    for ratio, near in VARIANTS:
        row = {}
        f = VortexLattice.from_case(c, U0=1.0, wake_coarsening=ratio, wake_near=near)
        row["steady"] = float(run_prescribed(c, fluid=f).cl.values[-1])
        for k in (2.0, 1.0, 0.5):
            f = VortexLattice.from_case(c, U0=1.0, wake_coarsening=ratio, wake_near=near)
            ds = run_prescribed(c, kinematics=heave(k), fluid=f)
            sel = ds.t.values >= 25.0
            row[f"heave{k}"] = ds.cl.values[sel]
        row["rows"] = rows_after(ratio, near)
        res[ratio, near] = row
    ex = res[0.0, 0.0]
    print(
        f"{'ratio':>6} {'near':>5} {'rows':>5} {'steady CL err %':>16} "
        f"{'heave k=2 err %':>16} {'heave k=1 err %':>16} {'heave k=0.5 err %':>18}"
    )
    for (ratio, near), row in res.items():
        es = 100 * (row["steady"] / ex["steady"] - 1)
        eh = [
            100 * np.max(np.abs(row[h] - ex[h])) / np.max(np.abs(ex[h]))
            for h in ("heave2.0", "heave1.0", "heave0.5")
        ]
        print(
            f"{ratio:6.2f} {near:5.1f} {row['rows']:5d} {es:16.4f} {eh[0]:16.4f} {eh[1]:16.4f} {eh[2]:18.4f}"
        )


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
