"""Step-level A/B measurements on saved states of real runs (issue 11's diagnosis tools).

    python studies/time-stepping/step_ab.py state updown 40 /tmp/updown_40.pkl      # run a case to t = 40
    python studies/time-stepping/step_ab.py ab /tmp/updown_40.pkl '{"ELASTIC_REFRESH": 0}' '{}'
    python studies/time-stepping/step_ab.py age /tmp/updown_40.pkl 1 5 20

``state``: one of benchmarks/real_runs.py's cases (20 x 40, skewed start) run from t = 0 to the
given time; the integrator state is pickled. ``ab``: every configuration (JSON: constants of
solver.stepper or solver.fluid.lattice to set, ``{}`` = the defaults) continues the same saved
state; they take turns in blocks of 5 steps in one process, so that machine noise hits all of
them alike. Start two ``ab`` processes at once to measure with the memory bus shared as under
``snakemake --cores 2``. Prints ms/step, iterations/step and max|z| at the end (equal answers
where a change must not alter them). ``age``: how the quasi-Newton start ages, as
||J0^-1 J_fd - I||_2 (J_fd: finite differences of the full residual, ~1 min at 20 x 40) a given
number of steps after a factorization, with J0 as built, with the membrane's elastic stiffness
replaced by the current one, and for a fresh factorization.
Single thread throughout (NUMBA_NUM_THREADS, threadpoolctl).
"""

from __future__ import annotations

import json
import os
import pickle
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402


def _integrator(path):
    from solver.simulation import _Run

    d = pickle.load(open(path, "rb"))
    I = _Run(d["case"], None).integ
    I.set_state(d["state"])
    return I


def state(name: str, t_stop: float, out: str) -> None:
    from real_runs import CASES

    from solver import Case
    from solver.simulation import _Run

    case = Case(ic="skewed", n_chord=20, n_span=40, t_end=max(1000.0, t_stop), **CASES[name])
    I = _Run(case, None).integ
    I.start()
    t0 = time.perf_counter()
    while I.t < t_stop - 1e-9:
        I.step()
    print(
        f"{name}: t = {I.t:.4g} in {time.perf_counter() - t0:.0f} s, "
        f"max|z| = {np.abs(I.u[0][I.z_dofs]).max():.4g}"
    )
    pickle.dump({"case": case, "state": I.get_state()}, open(out, "wb"))


def ab(path: str, configs: list[dict], blocks: int = 8) -> None:
    import solver.fluid.lattice as L
    import solver.stepper as S

    def module(k):
        for m in (S, L):
            if hasattr(m, k):
                return m
        raise SystemExit(f"no constant {k!r} in solver.stepper or solver.fluid.lattice")

    defaults = {k: getattr(module(k), k) for c in configs for k in c}
    runs = [_integrator(path) for _ in configs]
    wall, its = [0.0] * len(configs), [0] * len(configs)
    for _ in range(blocks):
        for i, (c, I) in enumerate(zip(configs, runs)):
            for k, v in {**defaults, **c}.items():
                setattr(module(k), k, v)
            t0 = time.perf_counter()
            for _ in range(5):
                its[i] += I.step().iterations
            wall[i] += time.perf_counter() - t0
    n = 5 * blocks
    for c, w, it, I in zip(configs, wall, its, runs):
        print(
            f"{json.dumps(c):60s} {1e3 * w / n:6.1f} ms/step  {it / n:.2f} it/step  "
            f"max|z| {np.abs(I.u[0][I.z_dofs]).max():.6f}"
        )


def age(path: str, ages: list[int]) -> None:
    import solver.stepper as S

    I = _integrator(path)
    S.REFACTOR_ITERS = 10**9  # keep the first factorization
    captured = {}
    lu_factor = S.sla.lu_factor

    def capture(J, **kw):
        if J.shape[0] == I.free.size:
            captured["J"] = np.array(J, dtype=np.float64)
        return lu_factor(J, **kw)

    S.sla.lu_factor = capture

    def predictor():
        t = I.t + I.dt_cur
        wa = S.fd_weights(t, [t] + I.ts[:3], 2)
        wp = S.fd_weights(t, I.ts[:3], 0)
        return wp[0] * I.u[0] + wp[1] * I.u[1] + wp[2] * I.u[2], I.U(t), t, wa

    f = I.free
    u0 = predictor()[0]
    I.step()  # factors at its predictor u0 (set_state dropped the factorization)
    J0 = captured["J"]
    K0 = I.mem.stiffness(I.r_of(u0))[f][:, f].toarray()
    n_steps = 1
    for target in ages:
        while n_steps < target:
            I.step()
            n_steps += 1
        u, U, t, wa = predictor()
        J_fd = I.fd_jacobian(u, U, t, wa)
        K = I.mem.stiffness(I.r_of(u))[f][:, f].toarray()
        I._factorize(u, U, t, wa)
        J_fresh = captured["J"]

        def q(J, J_fd=J_fd):
            return np.linalg.norm(np.linalg.solve(J, J_fd) - np.eye(f.size), 2)

        print(
            f"{n_steps} steps after the factorization (max|z| "
            f"{np.abs(I.u[0][I.z_dofs]).max():.3g}): J0 {q(J0):.3g}, J0 with the current "
            f"elastic stiffness {q(J0 + K - K0):.3g}, fresh {q(J_fresh):.3g}",
            flush=True,
        )


def main(argv):
    sys.path.insert(
        0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "benchmarks")
    )  # real_runs.py
    with threadpool_limits(1):
        if argv[0] == "state":
            state(argv[1], float(argv[2]), argv[3])
        elif argv[0] == "ab":
            ab(argv[1], [json.loads(a) for a in argv[2:]])
        elif argv[0] == "age":
            age(argv[1], [int(a) for a in argv[2:]])
        else:
            raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:] or ["help"])
