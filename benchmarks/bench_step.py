"""Time coupled Integrator steps at paper size (a script, not a test).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_step.py [--steps N]

Phases measured (single thread):
  * "early": the first N steps after the prescribed start (short wake: ~3 + k rows);
  * "full wake": the same integrator after its wake buffer has been filled to wake_length
    (wake_length / dt rows plus the lumped far ring) by set_state with a synthetic, steady
    wake (every row = the current trailing-edge Gamma). The row COUNT is what a run has at
    any t >= wake_length (t = 50 or t = 1000 alike: the buffer never grows past it); the
    strengths are synthetic, so the iteration count of this phase is indicative only.
Reports median ms per step, iterations per step, and the split per step: fluid phases from
VortexLattice.timings, membrane force/stiffness and the Jacobian build + LU from the stepper
(timed by wrapping the bound methods of this integrator only).
"""

from __future__ import annotations

import argparse
import json
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from solver import Case  # noqa: E402
from solver.fluid.lattice import VortexLattice  # noqa: E402
from solver.membrane import Membrane  # noqa: E402
from solver.stepper import Integrator  # noqa: E402


def _wrap(obj, name, acc):
    f = getattr(obj, name)

    def w(*a, **k):
        t0 = time.perf_counter()
        try:
            return f(*a, **k)
        finally:
            acc[name] = acc.get(name, 0.0) + time.perf_counter() - t0

    setattr(obj, name, w)


def build(case, **fluid_kw):
    mem = Membrane.from_case(case)
    fl = VortexLattice.from_case(case, U0=0.0 if case.ic == "skewed" else None, **fluid_kw)
    integ = Integrator(case, mem, fl)
    acc = {}
    _wrap(mem, "force", acc)
    _wrap(mem, "stiffness", acc)
    _wrap(integ, "_factorize", acc)
    return integ, fl, acc


def fill_wake(fl):
    """Synthetic full wake: wake_length/dt rows + a lumped far ring, all = the TE Gamma."""
    st = fl.get_state()
    n = int(np.ceil(fl.wake_length / fl.dt)) - 1
    g_te = np.asarray(st["hist_gamma"][0])[-1]
    D = float(st["D_last"])
    st["wake_gamma"] = np.repeat(g_te[None], n, axis=0)
    st["wake_d"] = D - fl.dt * np.arange(n)  # newest first
    st["wake_d_tail"] = np.array(D - fl.dt * n)
    st["far_gamma"] = g_te.copy()
    st["far_len"] = np.array(1000.0)
    fl.set_state(st)


def time_steps(integ, fl, acc, n):
    per, its = [], []
    split = {k: [] for k in list(fl.timings) + ["force", "stiffness", "_factorize", "other"]}
    for _ in range(n):
        before = dict(fl.timings)
        acc_b = dict(acc)
        t0 = time.perf_counter()
        st = integ.step()
        dt_ = time.perf_counter() - t0
        per.append(dt_)
        its.append(st.iterations)
        tot = 0.0
        for k in fl.timings:
            split[k].append(fl.timings[k] - before[k])
            tot += split[k][-1]
        for k in ("force", "stiffness", "_factorize"):
            d = acc.get(k, 0.0) - acc_b.get(k, 0.0)
            split[k].append(d)
        # _factorize contains a stiffness call and (at large deflection) a fluid jacobian
        tot += split["force"][-1] + split["_factorize"][-1]
        split["other"].append(dt_ - tot)
    return {
        "ms_per_step_median": 1e3 * float(np.median(per)),
        "ms_per_step_all": [round(1e3 * x, 1) for x in per],
        "iterations_median": float(np.median(its)),
        "iterations": its,
        "evaluations": None,
        "split_ms_per_step_mean": {k: round(1e3 * float(np.mean(v)), 2) for k, v in split.items()},
        "wake_rows": fl.n_wake_rows,
        "t": integ.t,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=8)
    ap.add_argument("--n-chord", type=int, default=20)
    ap.add_argument("--n-span", type=int, default=40)
    ap.add_argument("--dt", type=float, default=0.05)
    ap.add_argument("--wake-length", type=float, default=20.0)
    ap.add_argument(
        "--fluid-kw",
        type=json.loads,
        default={},
        help='JSON VortexLattice keywords, e.g. \'{"update":"iterate"}\'',
    )
    ap.add_argument("--skip-early", action="store_true")
    args = ap.parse_args()
    case = Case(
        bc="FFFF",
        ic="symmetric",
        R1=0.3,
        T0=0.3,
        n_chord=args.n_chord,
        n_span=args.n_span,
        dt=args.dt,
        wake_length=args.wake_length,
        t_end=1000.0,
    )
    out = {
        "case": "FFFF symmetric R1=0.3 T0=0.3",
        "n_chord": case.n_chord,
        "n_span": case.n_span,
        "dt": case.dt,
        "wake_length": case.wake_length,
        "fluid_kw": args.fluid_kw,
    }
    with threadpool_limits(limits=1):
        integ, fl, acc = build(case, **args.fluid_kw)
        integ.start()
        integ.step()  # JIT / first factorization outside the timing
        if not args.skip_early:
            n0 = fl.n_evaluations
            out["early"] = time_steps(integ, fl, acc, args.steps)
            out["early"]["evaluations"] = fl.n_evaluations - n0
        fill_wake(fl)
        integ.force_refactor = True
        integ.step()
        n0 = fl.n_evaluations
        out["full_wake"] = time_steps(integ, fl, acc, args.steps)
        out["full_wake"]["evaluations"] = fl.n_evaluations - n0
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
