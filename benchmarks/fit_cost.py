"""Fit the per-step constants of solver.study.cost.COST to measured steps (least squares).

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/fit_cost.py

For each lattice size: the median ms per step and the mean iterations per step with a full
(synthetic, saturated) wake from bench_step, with the solver's defaults (fluid_update="per_step",
wake_coarsening 0.1 / wake_near 2). The model (solver.study.cost.estimate_runtime_minutes) per step:

    t = points x (body + wake segments) x a + iterations x (points^2 x b + c)

a = seconds_per_interaction, b = seconds_per_point2, c = seconds_per_iteration, fitted by
non-negative least squares on the relative error (each size weighs alike). Prints the fit and
each size's model error.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, os.path.dirname(__file__))

import numpy as np  # noqa: E402
from bench_step import build, fill_wake, time_steps  # noqa: E402
from scipy.optimize import nnls  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from solver import Case  # noqa: E402
from solver.study.cost import wake_rows  # noqa: E402

SIZES = [(8, 8), (10, 10), (10, 20), (16, 16), (20, 20), (16, 32), (20, 40)]


def main():
    rows = []
    with threadpool_limits(limits=1):
        for nc, ns in SIZES:
            case = Case(
                bc="FFFF",
                ic="symmetric",
                R1=0.3,
                T0=0.3,
                n_chord=nc,
                n_span=ns,
                dt=0.05,
                wake_length=20.0,
                t_end=10000.0,
            )
            integ, fl, acc = build(case)
            integ.start()
            integ.step()
            fill_wake(fl)
            integ.force_refactor = True
            integ.step()
            r = time_steps(integ, fl, acc, 7)
            points = (nc + 1) * (ns + 1)
            body = nc * (ns + 1) + ns * (nc + 1)
            wake = wake_rows(case.wake_length, case) * (2 * ns + 1)
            its = float(np.mean(r["iterations"]))
            rows.append((nc, ns, r["ms_per_step_median"] * 1e-3, its, points * (body + wake), points**2))
            print(f"{nc:3d} x {ns:3d}: {r['ms_per_step_median']:7.1f} ms/step, {its:.1f} it/step", flush=True)
    t = np.array([r[2] for r in rows])
    X = np.array([[r[4], r[3] * r[5], r[3]] for r in rows])
    coef, _ = nnls(X / t[:, None], np.ones(len(t)))
    model = X @ coef
    print(
        f"seconds_per_interaction {coef[0]:.3g}, seconds_per_point2 {coef[1]:.3g}, "
        f"seconds_per_iteration {coef[2]:.3g}"
    )
    for r, m in zip(rows, model):
        print(
            f"{r[0]:3d} x {r[1]:3d}: measured {1e3 * r[2]:7.1f} ms, model {1e3 * m:7.1f} ms "
            f"({100 * (m / r[2] - 1):+.0f} %)"
        )


if __name__ == "__main__":
    main()
