"""Implicit second-order time stepping of the membrane (with or without the fluid).

Scheme (the paper's): the shape is prescribed at t = dt, 2dt, 3dt (:mod:`solver.initial`), then
each step solves for the displacement u_n = r_n - r_ref (r_ref the flat pre-strained state) from

    G(u_n) = M (2 u_n - 5 u_{n-1} + 4 u_{n-2} - u_{n-3}) / dt^2 - f_el(r_n) - f_fl(r_n, v_n) = 0,

the four-point backward difference for r_tt (second order, truncation -11/12 dt^2 r'''') with
the BDF2 velocity v_n = (3 u_n - 4 u_{n-1} + u_{n-2}) / (2 dt) handed to the fluid. M is the lumped
mass R1 * (nodal area); f_el and f_fl are total nodal forces. Only the free DOFs of the boundary
conditions are unknowns; driven edges follow :func:`solver.initial.edge_z`.

Step-size control: a step whose nonlinear iteration fails is rejected (nothing is committed)
and retried with dt/2, down to dt / 2**case.max_halvings; after GROW_AFTER good steps dt is
doubled back when t lies on the coarser grid, so output stays on the requested cadence. With
unequal steps the same formulas are used with Fornberg finite-difference weights over the actual
times (second order for r_tt from four states, BDF2 for v). Rejections are recorded.

Error-controlled step (``Case.step_control = "adaptive"``): the same implicit step with the
Fornberg weights over the actual times, the step size chosen from an estimate of the local
error, the standard of CVODE and IDA. The estimate is Milne's device: the converged u_n minus
the cubic extrapolation P3 through the last four states is u^(4) prod_k (t_n - t_{n-k}) / 24 up
to higher order, and the local error of the r_tt formula in u is its truncation on that quartic
divided by its own weight w_0, so LE = C |u_n - P3(t_n)| with C = |sum_k w_k (t_k - t_n)^4| /
(w_0 prod_k (t_n - t_{n-k})) (11/24 at equal steps; :meth:`Integrator.local_error`). The step is
accepted when err = max|LE| / (atol + rtol max|z|) <= 1 (max over the free DOFs) and otherwise
retried at h max(ETA_MIN, SAFETY err^(-1/4)); after an accepted step the elementary controller
proposes h SAFETY err^(-1/4), bounded by ETA_MAX and by the step bounds, with a dead band
(:data:`ETA_KEEP`) because a change of h costs a refactorization of the Jacobian (a PI
controller, whose memory term cancels most of its growth at a constant error, stalls inside
such a band). The error test starts after :data:`ERROR_TEST_AFTER` free steps of START_FRACTION x
dt: the extrapolation needs four states of the free motion, and the release of the prescribed
shape, a jump of the acceleration, is where the fixed step makes most of its start-up error. The last step ends on t_end; snapshots are interpolated to the output grid
(:meth:`Integrator.interpolate`). A step whose iteration fails is retried at h/2 as in the fixed
mode, down to dt_min; the finite-difference Jacobian is then used after FD_JACOBIAN_AFTER
consecutive failures.

Nonlinear solve: quasi-Newton (Broyden's "bad" update in inverse form, rank-one terms on top of
an LU factorization of the initial Jacobian J0 = 2M/dt^2 + K_el(u_pred) - J_fl), started from the
cubic predictor u = 3u_{n-1} - 3u_{n-2} + u_{n-3}. J_fl is the fluid's exact z-z linearization at
the flat state (added mass and aerodynamic stiffness; dominant for light membranes), or at large
deflection its linearization about the last evaluated surface (:mod:`solver.fluid.jacobians`).
The LU is reused across steps and refactored when a step needed many iterations (more than
:data:`REFACTOR_ITERS` and more than the factor's own first step), when U changed by more than
:data:`U_REFACTOR`, after a checkpoint (so that a resumed run retraces the uninterrupted one bit
for bit), or when the iteration diverges; a step that reuses it puts the membrane's current
elastic stiffness into H0 by one preconditioned Richardson sweep (:data:`ELASTIC_REFRESH`,
:meth:`Factor.refresh`), since the elastic part is what makes the Jacobian age. ``solver="newton"`` refactors at every iteration
instead (no Broyden).

Convergence: max over free DOFs of |G| / (nodal area) <= tol * T_ref * max(max|z|, 1e-8), with
T_ref = max(T0c, T0s): a residual small relative to the elastic force scale of the current
deflection, so that tiny linear-regime perturbations (sigma = 1e-5) are resolved as accurately as
large ones; or a quasi-Newton update below :data:`STAGNATION` (the round-off floor). The default
tol = 1e-4 keeps the iteration error three orders below the time-discretization error (measured:
max|z|(t) changes by < 1e-5 relative against tol = 1e-8 at 10 x 10, by 3.8e-6 against 1e-6 at
20 x 40, by ~1e-2 when dt is halved). Where the iterations go (studies/time-stepping/iteration_history.py):
the predictor's scaled residual is ~1e7 (the quadratic extrapolation's error times the mass
matrix over dt^2) and each iteration reduces it ~40-fold, so tol = 1e-6 takes ~5 iterations a
step and 1e-4 ~4 (studies/time-stepping/README.md, "What sets the iteration count").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from . import initial
from .case import Case
from .fluid import jacobians

#: deflection beyond which a run is declared blown up (half-chords)
Z_LIMIT = 5.0
#: a quasi-Newton update smaller than this (half-chords) means the iteration reached round-off
STAGNATION = 1e-13
#: steps of the prescribed start (Integrator.start: t = dt, 2 dt, 3 dt)
PRESCRIBED_STEPS = 3
#: a step that needed more iterations than this triggers a Jacobian refactorization
REFACTOR_ITERS = 6
#: ... and more than this above the iterations of the step that built the factor: where even a
#: fresh factor needs many iterations (the strongly nonlinear start-up, where a fresh analytic
#: Jacobian contracts the residual ~30x an iteration and even a finite-difference one at the
#: predictor only 50-300x), a new one buys nothing (studies/time-stepping/README.md, "When to refactor")
REFACTOR_EXCESS = 0
#: a change of the free-stream speed U (relative) since the factorization that triggers a
#: refactorization (the skewed start's ramp U(1 - exp(-(t/eta)^3))). 1e-3 up to solver 0.5,
#: which refactored at each of the ramp's steps; with 0.1 the iteration-count rules decide after
#: the ramp's first steps (studies/time-stepping/README.md, "When to refactor"; never refactoring for U
#: leaves 24-33-iteration steps in the ramp)
U_REFACTOR = 0.1
#: below this deflection the fluid Jacobian is the exact flat-state one
JAC_FLAT_BELOW = 1e-3
#: precision of the dense LU of the initial quasi-Newton Jacobian. That Jacobian is approximate
#: anyway (flat-state or frozen-geometry fluid part), so single precision (relative error ~1e-7 x
#: its condition number) costs no iterations (studies/time-stepping/README.md) and halves the time of the
#: two LU solves per iteration and of the factorization; the residual stays double precision.
JACOBIAN_DTYPE = np.float32
#: Richardson sweeps with which a step that does not refactor puts the membrane's elastic
#: stiffness at its predictor into the quasi-Newton start H0 (:meth:`Factor.refresh`; 0 = off).
#: The elastic part is what ages the Jacobian (measured at 20 x 40, up-down case, t = 40:
#: ||J0^-1 J_fd - I||_2 = 0.092 five steps after a factorization, 0.018 with the current
#: stiffness, 0.003 for a fresh factorization). One sweep costs one LU solve per application
#: of H0; with it the up-down case takes 4.0 instead of 5.0 iterations a step at t = 40 and a
#: third of the refactorizations for t <= 20 (studies/time-stepping/README.md)
ELASTIC_REFRESH = 1
#: ... applied only when the previous step took at least this many iterations: a settled run
#: (1-2 iterations a step) gains nothing from it and would pay one LU solve per iteration
#: (measured at 20 x 40: FRFR steady state +10 % per step, up-down case at t = 120 -9 %)
REFRESH_FROM_ITERS = 3
#: ... and only when the stiffness changed by more than this relative to its largest entry
#: (about the float32 LU's precision)
REFRESH_NEGLIGIBLE = 1e-7
#: the Broyden update: ``"bad"`` (b = y: no transposed solve, so one H0 application per
#: iteration) or ``"good"`` (b = H^T s, the classic choice; two applications). Same iteration
#: counts in the up-down case (4.0 a step at t = 40 with ELASTIC_REFRESH = 1)
BROYDEN = "bad"
#: successful reduced steps before dt is grown back (by a factor 2, when aligned)
GROW_AFTER = 8
#: a step reduced to dt / 2**FD_JACOBIAN_AFTER or less (after repeated rejections) refactors with
#: the finite-difference Jacobian of the full residual instead of the approximate one: one
#: residual evaluation per free DOF (~8 s at 20 x 40), for the rare states where the approximate
#: fluid linearization misses a strong geometric sensitivity of the load (docs/model/numerics.md,
#: "Time stepping"; diagnosed on solver 0.1: ||J^-1 J_fd - I|| = 24 at the trailing edge of a
#: large-amplitude FRFR state, where quasi-Newton diverged at every dt, in the removed
#: fidelity page's "The large-amplitude FRFR failure, diagnosed": git show dcff655^:docs/fidelity.md)
FD_JACOBIAN_AFTER = 2
#: relative step of the finite-difference Jacobian (displacements in half-chords)
FD_EPS = 1e-7
#: the adaptive step (Case.step_control="adaptive"): order of the local error (LE ~ h^4)
ERROR_ORDER = 4
#: safety factor of the step-size proposals
SAFETY = 0.9
#: largest growth of the step at once, and the smallest factor after a failed error test
ETA_MAX, ETA_MIN = 2.0, 0.2
#: dead band: an accepted step keeps h unless the controller proposes growth by ETA_KEEP or
#: more (err <= (SAFETY / ETA_KEEP)^4 = 0.27); h shrinks only after a failed error test. A
#: growth by ETA_KEEP raises the error by at most ETA_KEEP^4 = 2.4 (to <= 0.66) and a shrink
#: after a failure lowers it below SAFETY^4 err, so the error stays inside the band instead of
#: cycling around 1 (an elementary controller that also shrank on accepted steps reversed
#: the step's direction in 91 of 126 changes on a light FRFR membrane, R1 = 10^-2 at 8 x 8)
ETA_KEEP = 1.25
#: the adaptive step refactors when h differs from the factor's step by more than this ratio
#: (the fixed step at any change); smaller changes are left to the quasi-Newton iteration and
#: to the iteration-count rules, since a refactorization costs ~2.5 steps at 20 x 40
DT_REFACTOR_RATIO = 1.3
#: free steps after the prescribed start before the error test (and the controller) start: the
#: extrapolation needs four states of the free motion; through the prescribed ones it sees the
#: release of the prescribed shape (a jump of the acceleration), which no step size resolves
#: (a light membrane's run then failed at the minimum step)
ERROR_TEST_AFTER = 4
#: ... and these first free steps are START_FRACTION x dt (the release's error ~ h^2 x the jump
#: of the acceleration: most of a fixed-step run's start-up error, measured in vacuo in
#: tests/test_adaptive.py)
START_FRACTION = 0.25


def fd_weights(x0: float, x, m: int) -> np.ndarray:
    """Finite-difference weights for the m-th derivative at x0 from nodes x (Fornberg 1988).

    With uniform nodes (t_n, t_n - dt, t_n - 2dt, t_n - 3dt) and m = 2 this gives the paper's
    (2, -5, 4, -1)/dt^2; with three nodes and m = 1 the BDF2 weights (3, -4, 1)/(2 dt); m = 0
    gives Lagrange extrapolation weights (the predictor)."""
    x = np.asarray(x, dtype=float)
    n = x.size
    c = np.zeros((n, m + 1))
    c1, c4 = 1.0, x[0] - x0
    c[0, 0] = 1.0
    for i in range(1, n):
        mn = min(i, m)
        c2, c5, c4 = 1.0, c4, x[i] - x0
        for j in range(i):
            c3 = x[i] - x[j]
            c2 *= c3
            if j == i - 1:
                for k in range(mn, 0, -1):
                    c[i, k] = c1 * (k * c[i - 1, k - 1] - c5 * c[i - 1, k]) / c2
                c[i, 0] = -c1 * c5 * c[i - 1, 0] / c2
            for k in range(mn, 0, -1):
                c[j, k] = (c4 * c[j, k] - k * c[j, k - 1]) / c3
            c[j, 0] = c4 * c[j, 0] / c3
        c1 = c2
    return c[:, m]


class StepFailure(Exception):
    """A step could not be completed; ``status`` and ``reason`` describe why."""

    def __init__(self, status: str, reason: str, retry: bool = False, error: float | None = None):
        super().__init__(reason)
        self.status, self.reason, self.retry = status, reason, retry
        self.error = error  # the scaled local error of a step that failed the error test


@dataclass
class StepStats:
    iterations: int
    residual: float
    refactored: bool
    dt: float
    #: the scaled local error estimate (adaptive step; None before the error test starts)
    error: float | None = None


@dataclass
class Factor:
    """Initial inverse Jacobian H0 and its Broyden updates.

    H0 is J0^{-1} (dense LU or sparse LU of the Jacobian J0 built at the factorization) or, once
    :meth:`refresh` has set the change dK of the elastic stiffness since then, the fixed linear
    operator of ``inner`` Richardson sweeps for (J0 + dK) x = v preconditioned by J0's LU,
    x_0 = J0^{-1} v, x_{i+1} = J0^{-1} (v - dK x_i): the membrane's exact current stiffness
    (sparse, cheap) without refactoring the dense fluid part. ``K`` is the free-DOF elastic
    stiffness inside J0."""

    lu: object
    sparse: bool
    U: float
    dt: float
    K: object = None
    dK: object = None
    inner: int = 0
    #: iterations of the step that built this factor (its fresh contraction; -1 until known)
    fresh_iters: int = -1
    a: list = field(default_factory=list)
    b: list = field(default_factory=list)

    def solve(self, v: np.ndarray, trans: bool = False) -> np.ndarray:
        if self.sparse:
            return self.lu.solve(v, trans="T" if trans else "N")
        # a diverging iterate can exceed the single-precision range: the cast then gives inf,
        # which the iteration reports as a non-finite residual and retries (no warning needed)
        with np.errstate(over="ignore"):
            v = v.astype(self.lu[0].dtype)
        out = sla.lu_solve(self.lu, v, trans=1 if trans else 0, check_finite=False)
        return out.astype(np.float64)

    def refresh(self, K_now, inner: int) -> None:
        """Use the elastic stiffness K_now (free DOFs, sparse) in H0 from now on; ``inner`` = 0
        (or K_now None) goes back to the plain J0^{-1}."""
        if self.K is None or K_now is None or inner < 1:
            self.dK, self.inner = None, 0
            return
        dK = (K_now - self.K).tocsr()
        if dK.nnz == 0 or abs(dK).max() <= REFRESH_NEGLIGIBLE * abs(self.K).max():
            # below the single-precision LU's own error: a sweep would buy nothing (e.g. the
            # stability engine's perturbations of the flat state)
            self.dK, self.inner = None, 0
            return
        self.dK, self.inner = dK, inner

    def base(self, v: np.ndarray) -> np.ndarray:
        x = self.solve(v)
        if self.dK is not None:
            for _ in range(self.inner):
                x = self.solve(v - self.dK @ x)
        return x

    def base_T(self, v: np.ndarray) -> np.ndarray:
        # transpose of base: J0^{-T} w with w = v - dK^T J0^{-T} w iterated ``inner`` times
        w = v
        if self.dK is not None:
            for _ in range(self.inner):
                w = v - self.dK.T @ self.solve(w, trans=True)
        return self.solve(w, trans=True)

    def H(self, v: np.ndarray) -> np.ndarray:
        out = self.base(v)
        for a, b in zip(self.a, self.b):
            out += a * (b @ v)
        return out

    def HT(self, v: np.ndarray) -> np.ndarray:
        out = self.base_T(v)
        for a, b in zip(self.a, self.b):
            out += b * (a @ v)
        return out

    def update(self, s: np.ndarray, y: np.ndarray, Hy: np.ndarray | None = None) -> bool:
        """Broyden update H+ = H + (s - H y) b^T / (b^T y), which keeps the secant condition
        H+ y = s for any b: b = H^T s is the "good" update (one more solve, H^T), b = y the
        "bad" one (:data:`BROYDEN`). ``Hy`` = H y when the caller has it already (saves a
        solve). Returns whether a rank-one term was added."""
        if Hy is None:
            Hy = self.H(y)
        if BROYDEN == "good":
            b, den = None, s @ Hy
        else:
            b, den = y.copy(), y @ y
        if abs(den) <= 1e-300 or not np.isfinite(den):
            return False
        self.b.append(self.HT(s) if b is None else b)
        self.a.append((s - Hy) / den)
        return True

    def reset(self) -> None:
        self.a.clear()
        self.b.clear()


#: commits past wake_length / dt of the flow about a stored start (ic="state"), and
#: solver.steady.integrator_at_rest's default: the lumped far ring then holds the far wake
STATE_WAKE_EXTRA = 4


class Integrator:
    """Advances one case step by step. ``membrane`` is a :class:`solver.membrane.Membrane`;
    ``fluid`` a :class:`solver.fluid.lattice.VortexLattice` or None (in vacuo, no cost);
    ``start_u``: the displacements (nc+1, ns+1, 3) of ``ic="state"``
    (:func:`solver.steady.stored_state`), under the prescribed start's shapes."""

    def __init__(self, case: Case, membrane, fluid=None, start_u=None):
        self.case, self.mem, self.fluid = case, membrane, fluid
        self.dt = case.dt  # nominal step
        self.dt_min = case.dt / 2**case.max_halvings
        self.ref = membrane.reference()
        if start_u is not None and case.ic != "state":
            raise ValueError(f"start displacements (start_u) are ic='state''s, not ic={case.ic!r}'s")
        self.start_u = None if start_u is None else np.asarray(start_u, float).reshape(self.ref.shape)
        self.shape = self.ref.shape
        self.mask = membrane.free_mask(case.bc, case.inplane).reshape(-1)
        self.free = np.flatnonzero(self.mask)
        self.area = np.repeat(membrane.lumped_area.reshape(-1), 3)
        self.mass = case.R1 * self.area
        self.t_ref_scale = max(case.tensions)
        self.z_dofs = np.arange(2, self.mask.size, 3)
        self.free_z = np.flatnonzero(self.mask[self.z_dofs])  # node indices with free z
        self.factor: Factor | None = None
        self.force_refactor = False
        # committed history, latest first: u[k] = u(ts[k]) (flattened, 3N)
        # as many levels as the predictor needs (the BDF2 step itself uses the latest three)
        self.levels = max(4, case.predictor_order + 1)
        self.u = [np.zeros(self.mask.size) for _ in range(self.levels)]
        self.ts = [-float(k) for k in range(self.levels)]
        self.n = 0
        self.dt_cur = case.dt
        self.good_steps = 0
        self.rejections: list[tuple[float, float, str]] = []
        self.last_iters = 0
        self.last_ev = None
        self.n_fd_jacobians = 0  # finite-difference factorizations (FD_JACOBIAN_AFTER)
        # the adaptive step: its bounds, no growth right after a rejection, consecutive failed
        # iterations
        self.adaptive = case.step_control == "adaptive"
        if self.adaptive:
            self.dt_min, self.dt_max = case.step_bounds
        self.no_grow = False
        self.fail_streak = 0

    @property
    def t(self) -> float:
        return self.ts[0]

    # ----- helpers -------------------------------------------------------------------------
    def r_of(self, u: np.ndarray) -> np.ndarray:
        return self.ref + u.reshape(self.shape)

    def _vel_weights(self, t: float) -> np.ndarray:
        if self.n == 0:  # first step: first-order difference
            return fd_weights(t, [t, self.ts[0]], 1)
        return fd_weights(t, [t, self.ts[0], self.ts[1]], 1)

    def velocity(self, u: np.ndarray, t: float) -> np.ndarray:
        w = self._vel_weights(t)
        out = w[0] * u
        for k in range(1, w.size):
            out += w[k] * self.u[k - 1]
        return out

    def velocity_committed(self) -> np.ndarray:
        """BDF2 velocity of the latest committed state (3N)."""
        w = fd_weights(self.ts[0], self.ts[:3], 1)
        return w[0] * self.u[0] + w[1] * self.u[1] + w[2] * self.u[2]

    def U(self, t: float) -> float:
        return initial.free_stream(self.case, t)

    # ----- prescribed start ----------------------------------------------------------------
    def start(self, on_state=None) -> None:
        """Set t = 0 and apply the prescribed shapes at t = dt, 2dt, 3dt (fluid committed); the
        adaptive step starts the same way (the paper's start at its dt: the prescribed
        duration 3 dt is part of the initial condition), then takes ERROR_TEST_AFTER free steps
        of START_FRACTION x dt before its controller takes over.

        ``on_state()`` is called at t = 0 and after each prescribed step (for output)."""
        c, m = self.case, self.mem
        if c.ic == "state" and self.start_u is None:
            raise ValueError("ic='state' starts from stored displacements: Integrator(start_u=...)")
        base = np.zeros(self.shape) if self.start_u is None else self.start_u
        if self.start_u is not None and self.fluid is not None:
            # the stored shape held in the flow until t = 0, so that the run starts at rest on
            # that shape's steady wake (an impulsive start-up would kick it off the state)
            n = int(np.ceil(c.wake_length / c.dt)) + STATE_WAKE_EXTRA
            self.fluid.hold(self.ref + base, n, t0=-n * c.dt)
        u0 = base.copy()
        u0[..., 2] += initial.prescribed_z(c, 0.0, m.alpha1, m.alpha2)
        self.u = [u0.reshape(-1).copy() for _ in range(self.levels)]
        self.ts = [-k * self.dt for k in range(self.levels)]
        self.n = 0
        self.dt_cur = self.dt
        if on_state is not None:
            on_state()
        for k in range(1, PRESCRIBED_STEPS + 1):
            t = k * self.dt
            u = base.copy()
            u[..., 2] += initial.prescribed_z(c, t, m.alpha1, m.alpha2)
            u = u.reshape(-1)
            if self.fluid is not None:
                ev = self.fluid.evaluate(self.r_of(u), self.velocity(u, t).reshape(self.shape), t, self.U(t))
                self.fluid.commit(ev, t, self.U(t))
                self.last_ev = ev
            self._push(u, t)
            if on_state is not None:
                on_state()
        if self.adaptive:
            self.dt_cur = max(START_FRACTION * self.dt, self.dt_min)

    def _push(self, u: np.ndarray, t: float) -> None:
        self.u = [u] + self.u[: self.levels - 1]
        self.ts = [t] + self.ts[: self.levels - 1]
        self.n += 1

    # ----- one implicit step ---------------------------------------------------------------
    def _predictor(self, t: float, h: float) -> np.ndarray:
        """Starting guess of the step to t: the polynomial of order Case.predictor_order through
        the last committed states while they are equally spaced at the step h and all but the
        oldest are free steps (a state checkpointed with fewer levels, a changed step, the first
        steps after the prescribed start, across whose kink a high order would extrapolate: the
        order-2 polynomial through the last three, the default order). Each order above 2
        lowers the guess's residual (at 20 x 40 order 4 takes 10-20 % fewer iterations a step
        than 2: studies/time-stepping/README.md, "The predictor"), but with the per-step flow frozen at
        the guess, orders 3 and 4 make light membranes unstable (Case.predictor_order)."""
        k = self.case.predictor_order + 1
        ts = self.ts
        equal = len(ts) >= k and all(abs((a - b) - h) <= 1e-9 * h for a, b in zip([t] + ts[: k - 1], ts[:k]))
        if not equal or self.n - PRESCRIBED_STEPS < k - 1:
            k = 3
        w = fd_weights(t, ts[:k], 0)
        u = w[0] * self.u[0]
        for j in range(1, k):
            u = u + w[j] * self.u[j]
        return u

    def residual(self, u: np.ndarray, t: float, U: float, wa: np.ndarray):
        """Full residual G(u) (3N) and the fluid evaluation (or None) at trial u, time t;
        wa are the r_tt weights over (t, ts[0], ts[1], ts[2])."""
        r = self.r_of(u)
        acc = wa[0] * u + wa[1] * self.u[0] + wa[2] * self.u[1] + wa[3] * self.u[2]
        g = self.mass * acc - self.mem.force(r).reshape(-1)
        ev = None
        if self.fluid is not None:
            ev = self.fluid.evaluate(r, self.velocity(u, t).reshape(self.shape), t, U)
            g -= ev.force.reshape(-1)
        return g, ev

    def _factorize(self, u: np.ndarray, U: float, t: float, wa: np.ndarray) -> Factor:
        h = t - self.ts[0]
        if self.fluid is not None and (
            self.fail_streak >= FD_JACOBIAN_AFTER
            if self.adaptive
            else h <= self.dt / 2**FD_JACOBIAN_AFTER * (1 + 1e-9)
        ):
            return self._factorize_fd(u, U, t, wa)
        K = self.mem.stiffness(self.r_of(u))
        f = self.free
        diag = wa[0] * self.mass[f]
        if self.fluid is None:
            import scipy.sparse as sp

            J = (K[f][:, f] + sp.diags(diag)).tocsc()
            return Factor(spla.splu(J), sparse=True, U=U, dt=h)
        cv = self._vel_weights(t)[0] * h  # 1.5 for BDF2 at equal steps
        zmax = np.max(np.abs(u[self.z_dofs]))
        ev = self.last_ev
        if ev is not None and ev.geometry is not None and zmax > JAC_FLAT_BELOW:
            # large deflection: all force components about the last evaluated surface, built on
            # the free DOFs in the factorization's precision; the sparse stiffness scattered in
            J = jacobians.jacobian(
                self.fluid, self.r_of(self.u[0]), ev, h, U, c_vel=cv, c_gam=cv, dofs=f, dtype=JACOBIAN_DTYPE
            )
            J *= -1.0
            Kf = K[f][:, f]
            Kc = Kf.tocoo()
            Kc.sum_duplicates()
            J[Kc.row, Kc.col] += Kc.data.astype(J.dtype)
            J[np.diag_indices_from(J)] += diag.astype(J.dtype)
            # J is a temporary in Fortran order (jacobians.jacobian): factored in place
            return Factor(
                sla.lu_factor(J, overwrite_a=True, check_finite=False), sparse=False, U=U, dt=h, K=Kf
            )
        # near the flat state: the exact flat-state z-z fluid Jacobian
        Kf = K[f][:, f]
        J = Kf.toarray()
        J[np.diag_indices_from(J)] += diag
        Jfl = jacobians.flat_z_jacobian(self.fluid, h, U, c_vel=cv, c_gam=cv)
        pos = np.searchsorted(f, self.z_dofs[self.free_z])  # free z DOFs within the free DOFs
        J[np.ix_(pos, pos)] -= Jfl[np.ix_(self.free_z, self.free_z)]
        J = J.astype(JACOBIAN_DTYPE, copy=False)
        return Factor(sla.lu_factor(J, check_finite=False), sparse=False, U=U, dt=h, K=Kf)

    def fd_jacobian(self, u: np.ndarray, U: float, t: float, wa: np.ndarray) -> np.ndarray:
        """The finite-difference Jacobian dG/du of :meth:`residual` on the free DOFs at u
        (forward differences, step FD_EPS x max(1, |u_k|)): exact up to O(FD_EPS)."""
        g0 = self.residual(u, t, U, wa)[0][self.free]
        J = np.empty((self.free.size, self.free.size))
        for k, d in enumerate(self.free):
            du = u.copy()
            eps = FD_EPS * max(1.0, abs(u[d]))
            du[d] += eps
            J[:, k] = (self.residual(du, t, U, wa)[0][self.free] - g0) / eps
        return J

    def _factorize_fd(self, u: np.ndarray, U: float, t: float, wa: np.ndarray) -> Factor:
        """LU of :meth:`fd_jacobian`, for steps that the approximate Jacobian could not take."""
        J = self.fd_jacobian(u, U, t, wa)
        self.n_fd_jacobians += 1
        return Factor(
            sla.lu_factor(J.astype(JACOBIAN_DTYPE), check_finite=False), sparse=False, U=U, dt=t - self.ts[0]
        )

    def step(self) -> StepStats:
        """Advance by one (possibly reduced) step, rejecting and halving dt on failure; with
        the adaptive step, by one error-controlled step (:meth:`_step_adaptive`).

        Raises :class:`StepFailure` when even dt_min fails, or on a physical blow-up."""
        if self.adaptive:
            return self._step_adaptive()
        while True:
            h = self.dt_cur
            try:
                st = self._try_step(h)
            except StepFailure as fail:
                if fail.status != "not_converged" and not fail.retry:
                    raise
                self.rejections.append((self.t + h, h, fail.reason))
                if h / 2 < self.dt_min * (1 - 1e-9):
                    raise StepFailure(
                        fail.status,
                        f"{fail.reason}; still failing at the minimum step dt = {h:.3g}",
                    ) from fail
                self.dt_cur = h / 2
                self.good_steps = 0
                self.force_refactor = True
                continue
            self.good_steps += 1
            if self.dt_cur < self.dt and self.good_steps >= GROW_AFTER:
                grid = 2 * self.dt_cur
                if abs(self.t / grid - round(self.t / grid)) < 1e-6:
                    self.dt_cur = min(self.dt, grid)
                    self.good_steps = 0
            return st

    def _step_adaptive(self) -> StepStats:
        while True:
            h = min(self.dt_cur, self.dt_max)
            rest = self.case.t_end - self.t
            clipped = rest <= 2 * h * (1 + 1e-9)
            if rest <= h * (1 + 1e-9):  # the last step ends on t_end
                h = rest
            elif clipped:  # two equal steps to t_end rather than a sliver at the end
                h = rest / 2
            try:
                st = self._try_step(h, error_test=True)
            except StepFailure as fail:
                if fail.status not in ("not_converged", "error_test") and not fail.retry:
                    raise
                self.rejections.append((self.t + h, h, fail.reason))
                if fail.status == "error_test":
                    eta = min(0.9, max(ETA_MIN, SAFETY * fail.error ** (-1.0 / ERROR_ORDER)))
                else:  # the iteration failed: half the step, and a fresh Jacobian
                    eta = 0.5
                    self.fail_streak += 1
                    self.force_refactor = True
                if h <= self.dt_min * (1 + 1e-9):
                    raise StepFailure(
                        fail.status,
                        f"{fail.reason}; still failing at the minimum step dt_min = {h:.3g}",
                    ) from fail
                self.dt_cur = max(self.dt_min, h * eta)
                self.no_grow = True
                continue
            self.fail_streak = 0
            if st.error is not None:
                err = max(st.error, 1e-10)
                eta = min(ETA_MAX, max(ETA_MIN, SAFETY * err ** (-1.0 / ERROR_ORDER)))
                if self.no_grow or eta < ETA_KEEP:  # the dead band: h is kept
                    eta = 1.0
                base = self.dt_cur if clipped else h  # a step clipped to t_end says little
                self.dt_cur = min(self.dt_max, max(self.dt_min, base * eta))
            self.no_grow = False
            return st

    def local_error(self, u: np.ndarray, t: float, wa: np.ndarray) -> float:
        """Scaled local error estimate of the step to t with the solution u (see the module
        docstring): max over the free DOFs of C |u - P3(t)| / (atol + rtol max|z|)."""
        c = self.case
        ts = self.ts[:4]
        w = fd_weights(t, ts, 0)
        p3 = w[0] * self.u[0] + w[1] * self.u[1] + w[2] * self.u[2] + w[3] * self.u[3]
        nodes = np.array([t] + self.ts[:3])
        c4 = float(np.sum(wa * (nodes - t) ** 4))
        prod = float(np.prod([t - s for s in ts]))
        C = abs(c4) / (wa[0] * prod)
        d = np.max(np.abs((u - p3)[self.free])) if self.free.size else 0.0
        zmax = float(np.max(np.abs(u[self.z_dofs])))
        return C * d / (c.atol + c.rtol * zmax)

    def interpolate(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(u, du/dt) at a time t between the last two committed states: the cubic through the
        last four (dense output of the adaptive step)."""
        ts = self.ts[:4]
        u = sum(w * x for w, x in zip(fd_weights(t, ts, 0), self.u[:4]))
        v = sum(w * x for w, x in zip(fd_weights(t, ts, 1), self.u[:4]))
        return u, v

    def _try_step(self, h: float, error_test: bool = False) -> StepStats:
        c = self.case
        t = self.t + h
        U = self.U(t)
        wa = fd_weights(t, [t] + self.ts[:3], 2)
        u = self._predictor(t, h)
        # driven / fixed DOFs take their prescribed values
        fixed = ~self.mask
        drive = np.zeros(self.shape)
        drive[..., 2] = initial.edge_z(c, t, self.mem.alpha1, self.mem.alpha2)
        u[fixed] = drive.reshape(-1)[fixed]
        refactored = False
        F = self.factor
        if (
            F is None
            or self.force_refactor
            or c.solver == "newton"
            or self.last_iters > max(REFACTOR_ITERS, F.fresh_iters + REFACTOR_EXCESS)
            or (max(h / F.dt, F.dt / h) > DT_REFACTOR_RATIO if self.adaptive else abs(F.dt - h) > 1e-12 * h)
            or abs(U - F.U) > U_REFACTOR * max(abs(U), 1e-3)
        ):
            self.factor = F = self._factorize(u, U, t, wa)
            self.force_refactor = False
            refactored = True
        elif ELASTIC_REFRESH and self.last_iters >= REFRESH_FROM_ITERS:
            F.refresh(self.mem.stiffness(self.r_of(u))[self.free][:, self.free], ELASTIC_REFRESH)
        else:
            F.refresh(None, 0)
        F.reset()  # Broyden memory per step (carrying it over mixes round-off asymmetrically)
        g, ev = self.residual(u, t, U, wa)
        gf = g[self.free]
        best = np.inf
        it = 0
        restarts = 0
        # Broyden update of the last step, applied lazily at the top of the next iteration
        # (never after the converged one). With s = -H gf_prev, H y = H gf - H gf_prev
        # = H gf + s, so one solve H gf gives both the update and the new direction
        # H+ gf = H gf + a (b . gf): two solves per iteration instead of three (same iterates
        # up to round-off).
        pending = None
        while True:
            zmax = np.max(np.abs(u[self.z_dofs]))
            if not np.all(np.isfinite(gf)):
                raise StepFailure("blew_up", f"non-finite residual at t = {t:.4g}", retry=True)
            scale = c.tol * self.t_ref_scale * max(zmax, 1e-8)
            res = np.max(np.abs(gf) / self.area[self.free]) if gf.size else 0.0
            if res <= scale:
                break
            if it >= c.max_iter:
                raise StepFailure(
                    "not_converged",
                    f"nonlinear iteration did not converge at t = {t:.4g}: scaled residual "
                    f"{res / (self.t_ref_scale * max(zmax, 1e-8)):.3g} > tol {c.tol:g} after "
                    f"{it} iterations",
                )
            if res > 1e3 * best and restarts < 2:  # diverging: fresh Jacobian at this iterate
                self.factor = F = self._factorize(u, U, t, wa)
                refactored = True
                restarts += 1
                pending = None
            best = min(best, res)
            if pending is not None:
                s_prev, gf_prev = pending
                Hg = F.H(gf)
                if F.update(s_prev, gf - gf_prev, Hy=Hg + s_prev):
                    # a diverging iterate can overflow the single-precision solve: the step then
                    # turns non-finite, which the next residual reports and the step retries
                    with np.errstate(over="ignore", invalid="ignore"):
                        Hg += F.a[-1] * (F.b[-1] @ gf)
                s = -Hg
                pending = None
            else:
                s = -F.H(gf)
            u_new = u.copy()
            u_new[self.free] += s
            g_new, ev = self.residual(u_new, t, U, wa)
            it += 1
            gf_new = g_new[self.free]
            if np.max(np.abs(s)) <= STAGNATION:  # converged to round-off
                u, gf = u_new, gf_new
                res = np.max(np.abs(gf) / self.area[self.free])
                break
            if c.solver == "newton":
                self.factor = F = self._factorize(u_new, U, t, wa)
            else:
                pending = (s, gf)
            u, gf = u_new, gf_new
        zmax = np.max(np.abs(u[self.z_dofs]))
        if zmax > Z_LIMIT:
            raise StepFailure("blew_up", f"deflection max|z| = {zmax:.3g} > {Z_LIMIT} at t = {t:.4g}")
        err = None
        if error_test and self.n - PRESCRIBED_STEPS >= ERROR_TEST_AFTER:
            err = self.local_error(u, t, wa)
            if not err <= 1.0:
                raise StepFailure(
                    "error_test",
                    f"local error estimate above the tolerance at t = {t:.4g}: {err:.3g} x (dt = {h:.3g})",
                    retry=True,
                    error=err if np.isfinite(err) else 1e6,
                )
        if ev is not None:
            self.fluid.commit(ev, t, U)
        self.last_ev = ev
        self._push(u, t)
        self.last_iters = it
        if refactored:
            F.fresh_iters = it
        return StepStats(it, float(res), refactored, h, err)

    def factor_exact(self) -> None:
        """Factor the finite-difference Jacobian of the next nominal step's residual at the
        newest committed state (:meth:`fd_jacobian`) and use it from now on. For steps that all
        stay near one state (the deflected stability engine's perturbations of a steady state,
        :mod:`solver.deflected`) the quasi-Newton iteration then converges in 3 iterations a step
        at tol 1e-12 instead of 15 with the approximate Jacobian (fig. 2's hump at 20 x 40:
        benchmarks/deflected_cost.jsonl; tests/test_stability.py)."""
        t = self.t + self.dt
        wa = fd_weights(t, [t] + self.ts[:3], 2)
        self.factor = self._factorize_fd(self.u[0].copy(), self.U(t), t, wa)
        self.force_refactor = False

    def at_rest(self, u: np.ndarray, t: float, n: int | None = None) -> None:
        """Put the membrane at rest at the displacements u (flat DOF vector) at time t: every
        history level u, at equal nominal steps behind t (so the next step is a full BDF2 step).
        ``n`` the step count (default: just past the start). The fluid's state is the caller's
        (e.g. a wake saturated by committing the flow past the fixed surface)."""
        u = np.asarray(u, dtype=float).reshape(-1)
        self.u = [u.copy() for _ in range(len(self.u))]
        self.ts = [t - k * self.dt for k in range(len(self.ts))]
        self.n = len(self.ts) + 1 if n is None else int(n)
        self.last_iters, self.dt_cur = 0, self.dt

    # ----- state for checkpoints -------------------------------------------------------------
    def get_state(self) -> dict:
        st = {
            "u": np.array(self.u),
            "ts": np.array(self.ts),
            "n": self.n,
            "last_iters": self.last_iters,
            "dt_cur": self.dt_cur,
            "good_steps": self.good_steps,
            "rejections": list(self.rejections),
            "n_fd_jacobians": self.n_fd_jacobians,
            "no_grow": self.no_grow,
            "fail_streak": self.fail_streak,
        }
        if self.fluid is not None:
            st["fluid"] = self.fluid.get_state()
            # the refactored Jacobian at large deflection is built about the last evaluation:
            # without it a resumed run would refactor with the flat-state fluid Jacobian
            st["last_ev"] = self.last_ev
        return st

    def set_state(self, st: dict) -> None:
        self.u = [a.copy() for a in st["u"]]
        self.ts = [float(x) for x in st["ts"]]
        self.n, self.last_iters = int(st["n"]), int(st["last_iters"])
        self.dt_cur, self.good_steps = float(st["dt_cur"]), int(st["good_steps"])
        self.rejections = list(st["rejections"])
        self.n_fd_jacobians = int(st.get("n_fd_jacobians", 0))
        self.no_grow, self.fail_streak = bool(st.get("no_grow", False)), int(st.get("fail_streak", 0))
        if self.fluid is not None:
            self.fluid.set_state(st["fluid"])
            self.last_ev = st.get("last_ev")
        self.factor = None
