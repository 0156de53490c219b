"""How a step's iteration count depends on the quasi-Newton factor: its age, its kind, its cost.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/time-stepping/jacobian_age.py contraction \
        [--case updown] [--n 10] [--probe 5 10 20 30] [--out FILE]
    ... jacobian_age.py age --n 20 --t-end 25 --every 0 10 20 [--out FILE]
    ... jacobian_age.py carry --n 20 --t-end 25 --cap 40 [--no-refresh] [--out FILE]
    ... jacobian_age.py refactor --n 20 [--repeat 3] [--out FILE]
    ... jacobian_age.py load-refresh --n 20 --t-end 25 [--out FILE]
    ... jacobian_age.py inplane-drop --n 20 [--out FILE]
    ... jacobian_age.py z-only --n 10 --t-end 30 [--case hump] [--out FILE]
    ... jacobian_age.py predictor --n 20 --t-end 15 --orders 2 4 6 [--case C] [--out FILE]

One of benchmarks/real_runs.py's cases from t = 0 (skewed start, n x 2n panels, Case defaults).

- ``contraction``: at each probe time the same step is taken three times from the same state,
  with the run's carried factor, with a fresh analytic Jacobian at the predictor, and with the
  finite-difference Jacobian's LU (exact but ~3 n^2 residual evaluations: keep n small); the
  stepper's scaled residual (<= 1: converged) after each iteration, as log10.
- ``age``: a refactorization forced every M steps (0: only where the stepper decides); the mean
  iterations a step against the factor's age (steps since it was built), and ms a step.
- ``carry``: the Broyden memory carried across steps (cleared when it holds more than ``--cap``
  rank-one terms) instead of cleared at every step; ``--no-refresh`` also turns off the elastic
  refresh of H0 (stepper.ELASTIC_REFRESH), whose changing base the carried terms do not see.
- ``load-refresh``: the elastic refresh of H0 extended by the change of the follower-load
  stiffness (jacobians.load_stiffness, sparse) since the factorization: whether that part of the
  Jacobian is what ages (the factor built at large deflection only; the flat-state one has none).
- ``inplane-drop``: whether a smaller dense system would do. The step Jacobian at t = 20
  (double precision) against the same with the fluid's in-plane rows and columns dropped (then
  only the z-z block is dense, and the in-plane DOFs could be eliminated by a sparse Schur
  complement), and against the Jacobian of 10 steps earlier: the spectral radius of
  I - J_approx^-1 J by power iteration (the asymptotic contraction of an iteration with that
  factor; < 0.025 is what a carried factor achieves with its Broyden and elastic updates).
- ``z-only``: a whole run with that Jacobian (the fluid's dense part in the z-z block only, its
  sparse follower-load part everywhere) and the stepper's own refactorization rules: iterations
  and refactorizations a step, against the same run with today's Jacobian.
- ``predictor``: the same run with each Case.predictor_order of ``--orders`` (the polynomial
  order of the iteration's starting guess; 2 = the solver's guess up to 0.4).
- ``refactor``: what one refactorization costs at large deflection, by part (the dense Jacobian's
  assembly, jacobians.jacobian, and its single-precision LU), from the run's state before its
  step to t = 20.
"""

from __future__ import annotations

import argparse
import copy
import math
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sla

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py and real_runs.py
from jsonl import commit, emit, open_out  # noqa: E402
from real_runs import CASES  # noqa: E402


def _case(a, t_end, **kw):
    from solver import Case

    return Case(**CASES[a.case], ic="skewed", n_chord=a.n, n_span=2 * a.n, t_end=t_end, output_every=10, **kw)


def _scaled(self, u, gf):
    scale = self.case.tol * self.t_ref_scale * max(np.max(np.abs(u[self.z_dofs])), 1e-8)
    return float((np.abs(gf) / self.area[self.free] / scale).max())


def contraction(a, out):
    from solver import simulate
    from solver import stepper as S

    residual, try_step, factorize = (S.Integrator.residual, S.Integrator._try_step, S.Integrator._factorize)
    seq, recording = [], [False]

    def rec_residual(self, u, t, U, wa):
        g, ev = residual(self, u, t, U, wa)
        if recording[0]:
            seq.append(_scaled(self, u, g[self.free]))
        return g, ev

    def fd_factorize(self, u, U, t, wa):
        recording[0] = False  # the FD columns are residual evaluations too: not iterations
        try:
            return self._factorize_fd(u, U, t, wa)
        finally:
            recording[0] = True

    def probe(self, h):
        t = self.t + h
        if any(abs(t - p) < 1e-9 for p in a.probe):
            res = {
                "what": "contraction",
                "case": a.case,
                "n": f"{a.n} x {2 * a.n}",
                "t": round(t, 4),
                "commit": commit(),
            }
            st, F0 = self.get_state(), self.factor
            for mode in ("carried", "fresh", "fd"):
                self.set_state(copy.deepcopy(st))
                self.factor, self.force_refactor = F0, mode != "carried"
                S.Integrator._factorize = fd_factorize if mode == "fd" else factorize
                seq.clear()
                recording[0] = True
                try:
                    try_step(self, h)
                finally:
                    recording[0] = False
                    S.Integrator._factorize = factorize
                res[mode] = [round(math.log10(max(x, 1e-30)), 2) for x in seq]
            emit(res, out)
            self.set_state(copy.deepcopy(st))
            self.factor = F0
        return try_step(self, h)

    S.Integrator.residual, S.Integrator._try_step = rec_residual, probe
    try:
        simulate(_case(a, max(a.probe) + 0.01))
    finally:
        S.Integrator.residual, S.Integrator._try_step = residual, try_step


def _timed_run(a, t_end, before_step=None, **case_kw):
    """Run the case, returning per step (t, iterations, refactored, seconds)."""
    from solver import simulate
    from solver import stepper as S

    rec, try_step = [], S.Integrator._try_step

    def step(self, h):
        if before_step is not None:
            before_step(self, rec)
        t0 = time.perf_counter()
        st = try_step(self, h)
        rec.append((self.t, st.iterations, st.refactored, time.perf_counter() - t0))
        return st

    S.Integrator._try_step = step
    try:
        t0 = time.perf_counter()
        simulate(_case(a, t_end, **case_kw))
        wall = time.perf_counter() - t0
    finally:
        S.Integrator._try_step = try_step
    return rec, wall


def _summary(rec, wall):
    late = [r for r in rec if r[0] > 5.0]
    return {
        "wall_s": round(wall, 1),
        "iterations": round(float(np.mean([r[1] for r in rec])), 3),
        "iterations_after_5": round(float(np.mean([r[1] for r in late])), 3),
        "refactor_per_step": round(float(np.mean([r[2] for r in rec])), 4),
        "ms_per_step_after_5": round(1e3 * float(np.mean([r[3] for r in late])), 1),
    }


def age(a, out):
    for M in a.every:

        def force(self, rec, M=M):
            # the factor's age: steps since the last refactored one (the first step factors)
            since = next((k for k, r in enumerate(reversed(rec)) if r[2]), len(rec))
            if M > 0 and since >= M:
                self.force_refactor = True

        rec, wall = _timed_run(a, a.t_end, force)
        ages, by_age = [], {}
        for t, it, refac, _ in rec:
            state_age = 0 if refac else (ages[-1] + 1 if ages else 0)
            ages.append(state_age)
            if t > 5.0:
                by_age.setdefault(min(state_age, 60), []).append(it)
        emit(
            {
                "what": "age",
                "case": a.case,
                "n": f"{a.n} x {2 * a.n}",
                "t_end": a.t_end,
                "refactor_every": M,
                "commit": commit(),
                **_summary(rec, wall),
                "iterations_by_age": {
                    k: round(float(np.mean(v)), 2)
                    for k, v in sorted(by_age.items())
                    if k in (0, 1, 2, 3, 5, 8, 12, 20, 30, 40, 60)
                },
            },
            out,
        )


def carry(a, out):
    from solver import stepper as S

    reset, refresh = S.Factor.reset, S.ELASTIC_REFRESH

    def capped(self):
        if len(self.a) > a.cap:
            reset(self)

    S.Factor.reset = capped
    if a.no_refresh:
        S.ELASTIC_REFRESH = 0
    try:
        rec, wall = _timed_run(a, a.t_end)
    finally:
        S.Factor.reset, S.ELASTIC_REFRESH = reset, refresh
    emit(
        {
            "what": "carry",
            "case": a.case,
            "n": f"{a.n} x {2 * a.n}",
            "t_end": a.t_end,
            "cap": a.cap,
            "elastic_refresh": 0 if a.no_refresh else refresh,
            "commit": commit(),
            **_summary(rec, wall),
        },
        out,
    )


def load_refresh(a, out):
    from solver import stepper as S
    from solver.fluid import jacobians

    fac, refresh, try_step = S.Integrator._factorize, S.Factor.refresh, S.Integrator._try_step
    cur = {}

    def Ls(I):  # about the last committed surface and its evaluation, as the Jacobian is built
        f = I.free
        return jacobians.load_stiffness(I.fluid, I.r_of(I.u[0]), I.last_ev.dp)[f][:, f]

    def factorize(self, u, U, t, wa):
        F = fac(self, u, U, t, wa)
        F.ls = (
            F.K is not None
            and self.last_ev is not None
            and self.last_ev.geometry is not None
            and np.max(np.abs(u[self.z_dofs])) > S.JAC_FLAT_BELOW
        )
        if F.ls:  # J0 = K0 - (fluid incl. Ls0): the refreshed part is K - Ls
            F.K = (F.K - Ls(self)).tocsr()
        return F

    def ref(self, K_now, inner):
        if getattr(self, "ls", False) and K_now is not None:
            K_now = (K_now - Ls(cur["I"])).tocsr()
        return refresh(self, K_now, inner)

    def step(self, h):
        cur["I"] = self
        return try_step(self, h)

    S.Integrator._factorize, S.Factor.refresh, S.Integrator._try_step = factorize, ref, step
    try:
        rec, wall = _timed_run(a, a.t_end)
    finally:
        S.Integrator._factorize, S.Factor.refresh, S.Integrator._try_step = fac, refresh, try_step
    emit(
        {
            "what": "load_refresh",
            "case": a.case,
            "n": f"{a.n} x {2 * a.n}",
            "t_end": a.t_end,
            "commit": commit(),
            **_summary(rec, wall),
        },
        out,
    )


def _grab(a, times):
    """Run the case to max(times); return the integrator and its committed state before the
    step to each time (deep copies)."""
    from solver import simulate
    from solver import stepper as S

    states, try_step = {}, S.Integrator._try_step

    def step(self, h):
        for T in times:
            if abs(self.t + h - T) < 1e-9:
                states[T] = (copy.deepcopy(self.u), list(self.ts), self.last_ev)
                states["integ"] = self
        return try_step(self, h)

    S.Integrator._try_step = step
    try:
        simulate(_case(a, max(times) + 0.01))
    finally:
        S.Integrator._try_step = try_step
    return states.pop("integ"), states


def _step_jacobian(I, state):
    """(J, J_fluid): the large-deflection step Jacobian on the free DOFs (as Integrator._factorize
    builds it, in double precision) and its fluid part, about a committed state."""
    from solver import stepper as S
    from solver.fluid import jacobians

    I.u, I.ts, I.last_ev = copy.deepcopy(state[0]), list(state[1]), state[2]
    t = I.t + I.dt
    U = I.U(t)
    wa = S.fd_weights(t, [t] + I.ts[:3], 2)
    cv = I._vel_weights(t)[0] * I.dt
    f = I.free
    Jfl = -jacobians.jacobian(
        I.fluid, I.r_of(I.u[0]), I.last_ev, I.dt, U, c_vel=cv, c_gam=cv, dofs=f, dtype=np.float64
    )
    J = Jfl + I.mem.stiffness(I.r_of(I.u[0]))[f][:, f].toarray()
    J[np.diag_indices_from(J)] += wa[0] * I.mass[f]
    return J, Jfl


def _radius(J_approx, J, iters=30):
    lu = sla.lu_factor(J_approx, check_finite=False)
    x = np.random.default_rng(0).standard_normal(J.shape[0])
    r = 0.0
    for _ in range(iters):
        y = x - sla.lu_solve(lu, J @ x, check_finite=False)
        r = np.linalg.norm(y) / np.linalg.norm(x)
        x = y / np.linalg.norm(y)
    return r


def inplane_drop(a, out):
    I, st = _grab(a, (19.5, 20.0))
    J, Jfl = _step_jacobian(I, st[20.0])
    J_old, _ = _step_jacobian(I, st[19.5])
    z = np.isin(I.free, I.z_dofs)
    drop = np.zeros_like(J, dtype=bool)
    drop[~z, :] = True
    drop[:, ~z] = True
    J_z = J - np.where(drop, Jfl, 0.0)
    emit(
        {
            "what": "inplane_drop",
            "case": a.case,
            "n": f"{a.n} x {2 * a.n}",
            "t": 20.0,
            "dofs": int(I.free.size),
            "z_dofs": int(z.sum()),
            "commit": commit(),
            "fluid_share_inplane_rows": round(float(np.linalg.norm(Jfl[~z]) / np.linalg.norm(Jfl)), 3),
            "radius_inplane_fluid_dropped": round(_radius(J_z, J), 4),
            "radius_10_steps_old": round(_radius(J_old, J), 4),
        },
        out,
    )


def z_only(a, out):
    from solver.fluid import jacobians

    full = jacobians.jacobian

    def jac_z(fl, r, ev, dt, U, c_vel=1.5, c_gam=1.5, dofs=None, dtype=np.float64):
        J = full(fl, r, ev, dt, U, c_vel=c_vel, c_gam=c_gam, dofs=dofs, dtype=dtype)
        z = (np.asarray(dofs) % 3) == 2
        Jz = np.zeros_like(J)
        Jz[np.ix_(z, z)] = J[np.ix_(z, z)]
        Ls = jacobians.load_stiffness(fl, r, ev.dp)[dofs][:, dofs].tocoo()
        Ls.sum_duplicates()
        off = ~(z[Ls.row] & z[Ls.col])
        Jz[Ls.row[off], Ls.col[off]] += Ls.data[off].astype(Jz.dtype)
        return Jz

    for label, jac in (("full", full), ("z_only", jac_z)):
        jacobians.jacobian = jac
        try:
            rec, wall = _timed_run(a, a.t_end)
        finally:
            jacobians.jacobian = full
        emit(
            {
                "what": "z_only",
                "jacobian": label,
                "case": a.case,
                "n": f"{a.n} x {2 * a.n}",
                "t_end": a.t_end,
                "commit": commit(),
                **_summary(rec, wall),
            },
            out,
        )


def predictor(a, out):
    for order in a.orders:
        rec, wall = _timed_run(a, a.t_end, predictor_order=order)
        emit(
            {
                "what": "predictor",
                "predictor_order": order,
                "case": a.case,
                "n": f"{a.n} x {2 * a.n}",
                "t_end": a.t_end,
                "commit": commit(),
                **_summary(rec, wall),
            },
            out,
        )


def refactor(a, out):
    from solver import stepper as S
    from solver.fluid import jacobians

    I, st = _grab(a, (20.0,))
    I.u, I.ts, I.last_ev = copy.deepcopy(st[20.0][0]), list(st[20.0][1]), st[20.0][2]
    t, U = I.t + I.dt, I.U(I.t + I.dt)
    wa = S.fd_weights(t, [t] + I.ts[:3], 2)
    cv = I._vel_weights(t)[0] * I.dt
    times = {"assembly": [], "lu": [], "whole": []}
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        J = jacobians.jacobian(
            I.fluid,
            I.r_of(I.u[0]),
            I.last_ev,
            I.dt,
            U,
            c_vel=cv,
            c_gam=cv,
            dofs=I.free,
            dtype=S.JACOBIAN_DTYPE,
        )
        t1 = time.perf_counter()
        sla.lu_factor(J, check_finite=False)
        t2 = time.perf_counter()
        I._factorize(I.u[0], U, t, wa)
        t3 = time.perf_counter()
        times["assembly"].append(t1 - t0)
        times["lu"].append(t2 - t1)
        times["whole"].append(t3 - t2)
    emit(
        {
            "what": "refactor",
            "case": a.case,
            "n": f"{a.n} x {2 * a.n}",
            "dofs": int(I.free.size),
            "commit": commit(),
            **{f"{k}_ms": round(1e3 * float(np.median(v)), 1) for k, v in times.items()},
        },
        out,
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "mode",
        choices=(
            "contraction",
            "age",
            "carry",
            "load-refresh",
            "inplane-drop",
            "z-only",
            "predictor",
            "refactor",
        ),
    )
    ap.add_argument("--case", default="updown", choices=sorted(CASES))
    ap.add_argument(
        "--n",
        type=int,
        default=None,
        help="chordwise panels (span: 2n); default 10 for contraction, 20 otherwise",
    )
    ap.add_argument("--t-end", type=float, default=25.0)
    ap.add_argument("--probe", type=float, nargs="*", default=[5.0, 10.0, 20.0, 30.0])
    ap.add_argument("--every", type=int, nargs="*", default=[0, 10, 20])
    ap.add_argument("--cap", type=int, default=40)
    ap.add_argument("--no-refresh", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--orders", type=int, nargs="*", default=[2, 4, 6])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    if a.n is None:
        a.n = 10 if a.mode in ("contraction", "z-only") else 20
    out = open_out(a.out)
    {
        "contraction": contraction,
        "age": age,
        "carry": carry,
        "load-refresh": load_refresh,
        "inplane-drop": inplane_drop,
        "z-only": z_only,
        "predictor": predictor,
        "refactor": refactor,
    }[a.mode](a, out)


if __name__ == "__main__":
    main()
