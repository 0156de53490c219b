"""Unsteady vortex-lattice flow model on the deformed membrane (paper §2; Katz & Plotkin ch. 12-13).

Conventions (owned by this module)
----------------------------------
* Nondimensional: lengths by the half-chord L, velocities by U (the long-time free-stream
  speed), time by L/U, pressure by rho_f U^2, forces by rho_f U^2 L^2. The free stream is
  U(t) e_x with U(t) -> 1.
* The node layout, the rings, collocation points, normals and the load transfer are those of
  :mod:`solver.fluid.geometry`; the committed wake, its shedding and truncation those of
  :mod:`solver.fluid.wake`. Gamma > 0 means the ring's leading segment points in +alpha2 (+y):
  positive Gamma lifts (+z) in a +x stream. Unknowns Gamma are ordered p = i*ns + j (the rows
  and columns of the influence matrix).
* Implicit Kutta condition: the newest wake ring (between the body's last trailing segment and
  the line shed one step ago) carries the CURRENT trailing-edge strength Gamma_{nc-1, j}, so its
  influence is added to the trailing-edge columns of the influence matrix; older rings keep the
  strengths they were shed with.
* No penetration at the collocation points:
      n . (U e_x + u_body + u_wake - v_body) = 0,
  v_body the node velocities interpolated bilinearly to the collocation point.
* Pressure jump [p] = p_+ - p_- per panel (unsteady Bernoulli at material points):
      [p]_ij = -( dGamma_ij/dt + (Q . t1) (Gamma_ij - Gamma_{i-1,j}) / dc_ij
                               + (Q . t2) (Gamma_{i,j+1} - Gamma_{i,j-1}) / (2 db_ij) ),
  Gamma = 0 outside the lattice, Q = U e_x + u_body + u_wake - v_body at the collocation point
  (the mean velocity of the two sides minus the membrane velocity), t1 = d1 r/|d1 r| and
  t2 = d2 r/|d2 r| there, dc = |d1 r| h1, db = |d2 r| h2. The spanwise difference is the mean of
  the two side-segment strengths, symmetric under alpha2 -> -alpha2. dGamma/dt is the
  (variable-step) second-order backward difference over the committed history,
  (3 Gamma_n - 4 Gamma_{n-1} + Gamma_{n-2}) / (2 dt) for equal steps, first order at the first
  step. The history starts from Gamma = 0 (fluid at rest) at ``t0``.
* Loads: panel force F_ij = -[p]_ij n_ij A_ij to the nodes (:func:`~.geometry.distribute_to_nodes`;
  split_te and split_ring: the chordwise convective part on the bound vortex, and with
  split_ring the unsteady and spanwise parts on the ring's area, ``Stencil.ring``):
  ``force`` has shape (nc+1, ns+1, 3). ``lift`` is the total z force and
  cl = lift / (U^2/2 * 4 chi) (planform area 2 x 2 chi).

Use in the implicit coupling
----------------------------
``ev = fluid.evaluate(r, v, t, U)`` is a pure function of the committed state and its arguments
(it never mutates the state), so the stepper may call it any number of times per step;
``fluid.commit(ev, t, U)`` then appends Gamma to the history and sheds/convects the wake.
``get_state``/``set_state`` give an exact restart. The Jacobians of the loads (the exact one at
the flat rest state, the approximate one at large deflection) are in :mod:`solver.fluid.jacobians`.

``solve_steady`` solves the steady problem (dGamma/dt = 0, one long wake ring per strip) with
the same kernels, for validation.

Cost
----
Per evaluate: the body influence tensor (N, N, 3) from one lattice kernel (each segment once;
the normal matrix and the body's mean velocity both come from it), the wake velocity at the N
collocation points from one lattice kernel over the (optionally coarsened) wake segments, one
dense solve (N = nc ns); with ``update="per_step"`` the two kernels run once per step and the
solve reuses a carried LU. ``timings`` accumulates the wall time of each phase. Measured at
20 x 40 panels (one core, Case defaults, saturated wake, 5 evaluates per step): wake 12 ms and
body influence 11 ms per step, solves and contractions 3.5 ms per evaluate
(benchmarks/README.md). Run with OPENBLAS_NUM_THREADS=1 when processes share the cores: OpenBLAS's
spinning threads made the 800 x 800 LU 10-20 times slower on a loaded machine.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..grid import chord_nodes, chord_panels
from . import biot_savart as bs
from .geometry import (
    _PARTS,
    SPLIT_SCHEMES,
    W_LEAD,
    W_TRAIL,
    PanelGeometry,
    Stencil,
    panel_geometry,
    wake_offset,
)
from .wake import SHED_MODES, WakeSheet, coarsen_wake, midpoint_lines

#: iterative-refinement sweeps allowed before a fresh LU of the influence matrix is taken
MAX_REFINE = 8
#: relative residual at which the refined ring strengths count as the direct solution
REFINE_TOL = 1e-13
#: a carried LU that needs more refinement sweeps than this is refactored at the next evaluate
STALE_SWEEPS = 4
#: precision of the influence-matrix LU carried across evaluates and steps (``_strengths``):
#: single, refined in double to REFINE_TOL (studies/time-stepping/README.md, "The flow": whole runs
#: to t = 50 side by side 0.95x and 0.94x per step, the same iterations and refactorizations)
REUSE_LU_DTYPE = np.float32

#: refinement sweeps allowed with the carried LU at a step's first evaluate before the step's
#: influence matrix is factored afresh (~12 ms at 20 x 40, compute-bound), so that the later
#: evaluates of the step need one sweep each. An LU carried from earlier steps of a moving
#: membrane needs ~6 sweeps there and 2-4 at every later evaluate: fewer flops, but ~3x the
#: memory traffic, which is what a step is bound by when two runs share the memory bus
#: (studies/time-stepping/README.md). At a fixed geometry (the stability engine's flat state) the carried
#: LU is exact and is kept.
FIRST_SWEEPS = 2

#: what ``update="..."`` recomputes at every evaluate of a step (see VortexLattice)
UPDATES = ("iterate", "wake_per_step", "per_step")
#: the pressure jump's discrete forms (Case.pressure)
PRESSURE_FORMS = ("bernoulli", "te_zero")


def te_weights(scheme: str) -> tuple[float, float]:
    """(w_last, w_prev): [p] at the trailing edge extrapolated linearly from the load points of
    the last two panels of a strip, w_last [p]_last + w_prev [p]_prev. The load sits at the
    collocation point (3/4 panel, 1/4 panel before the trailing edge) or, for the bound-vortex
    schemes, at the bound vortex (3/4 panel before it)."""
    d = 0.75 if _PARTS[scheme][1] == "bound" else 0.25
    return 1.0 + d, -d


def te_matrix(nc: int, ns: int, scheme: str):
    """E (N x N, panels p = i ns + j): [p] minus its trailing-edge value in every strip, the
    "te_zero" form as a linear map on the per-panel Bernoulli [p] (sparse)."""
    import scipy.sparse as sp

    w_last, w_prev = te_weights(scheme)
    row = np.zeros(nc)
    row[-1] += w_last
    if nc > 1:
        row[-2] += w_prev
    else:
        row[-1] += w_prev
    return (sp.eye(nc * ns) - sp.kron(np.outer(np.ones(nc), row), sp.eye(ns))).tocsr()


@dataclass(frozen=True)
class Evaluation:
    """Result of one flow evaluation (nothing here is committed until ``commit``)."""

    gamma: np.ndarray  # (nc, ns) ring strengths
    dp: np.ndarray  # (nc, ns) pressure jump [p] = p_+ - p_-
    force: np.ndarray  # (nc+1, ns+1, 3) nodal load
    lift: float  # total z force
    cl: float  # lift / (U^2/2 * 4 chi)
    t: float
    U: float
    distance: float  # D(t) = int_0^t U
    gamma_dot: np.ndarray  # (nc, ns) dGamma/dt used in dp
    collocation: np.ndarray  # (nc, ns, 3)
    normal: np.ndarray  # (nc, ns, 3)
    gamma_total: float  # sum_j Gamma_{nc-1,j} dy_j: span-integrated bound circulation
    #                     (steady Kutta-Joukowski: lift = U * gamma_total)
    geometry: PanelGeometry | None = None  # the panel geometry of r (for linearizations)
    q: np.ndarray | None = None  # (2, nc, ns): Q.t1, Q.t2 used in dp


class VortexLattice:
    """Unsteady vortex lattice on an (n_chord x n_span)-panel membrane with a flat wake.

    Parameters
    ----------
    n_chord, n_span, chi: panel counts and aspect ratio (half-span in half-chords).
    dt: the nominal time step (sizes the wake buffer; the backward differences use the actual
        committed times, so variable steps are handled).
    wake_length: explicit wake length behind the trailing edge, in half-chords.
    core: Rankine core radius of every vortex segment (see :mod:`solver.fluid.biot_savart`).
    wake_mode: ``"lumped"`` (default) or ``"truncate"``, see the module docstring.
    shed: ``"midpoint"`` (default): each shed vortex line sits at the midpoint of the positions
        shed at its two ends, so the newest ring is U dt / 2 long (second order in dt);
        ``"end"``: the classic lattice, lines at the shed positions (first order in dt).
    parallel: use the numba-parallel kernels (for a large single case; leave False when many
        cases share a machine).
    t0, U0: start time and free-stream speed there (U0=None: take the first step's U, i.e. an
        impulsive start U(0+) = U(t1)).
    wake_coarsening, wake_near: far-wake coarsening at EVALUATION (the committed wake is not
        changed): behind ``wake_near`` half-chords from the trailing-edge line, successive wake
        rings are merged into blocks whose length is at least ``wake_coarsening`` times the
        block's distance from the trailing edge (geometric growth), each block one ring with
        the length-weighted mean strength (the trailing vorticity integrated over the block
        is conserved, like the lumped far ring; the shed vorticity inside a block moves to its
        ends). The lumped far ring is kept as it is. 0 (default) = off, exact. See
        studies/time-stepping/README.md for the measured accuracy/cost trade-off.
    update: what is recomputed at the later evaluates of one step (same (t, U) on the same
        committed state; the stepper's first evaluate of a step is at its predictor positions):
        ``"iterate"`` (default): everything, evaluate is a pure function of its arguments (the
        exact implicit scheme). ``"wake_per_step"``: the wake velocity at the collocation points
        is taken from the step's first evaluate. ``"per_step"``: the body influence tensor too
        (ring and collocation geometry at the predictor; normals, tangents, areas, velocities
        and the pressure stay those of the trial surface). The predictor is third order, so
        the converged step differs from the exact implicit one by O(|grad u| |r - r_pred|) =
        O(dt^4) per step, below the scheme's O(dt^3) local error; evaluate then depends on the
        first call of the step. With either per-step option the LU of the step's first
        influence matrix is reused with iterative refinement (``_strengths``).
    scheme: the panel scheme (:class:`solver.fluid.geometry.Stencil`). This low-level class keeps
        ``"cubic_te"`` as its own default (the lattice tests measure against it); a run built
        from a Case (:meth:`from_case`) takes ``Case.panel_scheme``, whose default is
        ``"split_te"``. pressure: ``"bernoulli"`` or ``"te_zero"`` (``Case.pressure``).
    chord_clustering: chordwise node spacing, 0 uniform to 1 full cosine (solver.grid,
        ``Case.chord_clustering``); ``h1`` holds the panel lengths per chordwise row.
    """

    def __init__(
        self,
        n_chord,
        n_span,
        chi,
        dt,
        wake_length,
        core=1e-3,
        *,
        wake_mode="lumped",
        parallel=False,
        t0=0.0,
        U0=None,
        shed="midpoint",
        wake_coarsening=0.0,
        wake_near=4.0,
        update="iterate",
        scheme="cubic_te",
        pressure="bernoulli",
        chord_clustering=0.0,
    ):
        if update not in UPDATES:
            raise ValueError(f"update {update!r} is invalid: allowed {UPDATES}")
        if not wake_coarsening >= 0 or not wake_near >= 0:
            raise ValueError("need wake_coarsening >= 0 and wake_near >= 0")
        if pressure not in PRESSURE_FORMS:
            raise ValueError(f"pressure {pressure!r} is invalid: allowed {PRESSURE_FORMS}")
        if pressure == "te_zero" and scheme in SPLIT_SCHEMES:
            raise ValueError(f"pressure 'te_zero' is not available with scheme {scheme!r}")
        self.pressure = pressure
        self.update = update
        self.wake_coarsening = float(wake_coarsening)
        self.wake_near = float(wake_near)
        self._step_cache = None
        self._lu = None
        if shed not in SHED_MODES:
            raise ValueError(f"shed {shed!r} is invalid: allowed {SHED_MODES}")
        self.shed = shed
        if n_chord < 1 or n_span < 1 or not chi > 0 or not dt > 0 or not wake_length > 0:
            raise ValueError("need n_chord, n_span >= 1 and chi, dt, wake_length > 0")
        self.nc, self.ns = int(n_chord), int(n_span)
        self.chi, self.dt = float(chi), float(dt)
        self.wake_length = float(wake_length)
        self.core = float(core)
        self.wake_mode = wake_mode
        self.sheet = WakeSheet(self.ns, self.dt, self.wake_length, wake_mode)
        self.parallel = bool(parallel)
        # chordwise node spacing (solver.grid): h1 the panel lengths per chordwise row
        self.chord_clustering = float(chord_clustering)
        self.alpha1 = chord_nodes(self.nc, self.chord_clustering)
        self.h1 = chord_panels(self.nc, self.chord_clustering)
        self.h2 = 2.0 * self.chi / self.ns
        self.stencil = Stencil(
            self.nc, self.ns, scheme, alpha1=None if self.chord_clustering == 0.0 else self.alpha1
        )
        self.scheme = scheme
        # corner weights of the load transfer (leading, trailing; per spanwise side) used in
        # the approximate follower-load Jacobian (solver.fluid.jacobians.load_stiffness)
        self.w_lead, self.w_trail = (0.375, 0.125) if _PARTS[scheme][1] == "bound" else (W_LEAD, W_TRAIL)
        # spanwise positions of the lattice lines (the tip lines inset, see Stencil)
        self.y_nodes = self.stencil.lines(np.linspace(-self.chi, self.chi, self.ns + 1)[None, :])[0]
        self.timings = dict.fromkeys(
            ("geometry", "body_influence", "wake_velocity", "solve", "pressure"), 0.0
        )
        self.n_evaluations = 0
        self.reset(t0, U0)

    @classmethod
    def from_case(cls, case, **kwargs) -> VortexLattice:
        if case.fluid == "none":
            raise ValueError("case.fluid == 'none': no flow model is built for in-vacuo cases")
        kw = {
            "wake_coarsening": case.wake_coarsening,
            "wake_near": case.wake_near,
            "update": case.fluid_update,
            "scheme": case.panel_scheme,
            "pressure": case.pressure,
            "chord_clustering": case.chord_clustering,
        }
        kw.update(kwargs)
        return cls(case.n_chord, case.n_span, case.chi, case.dt, case.wake_length, **kw)

    # ----- state -----------------------------------------------------------------------------

    def reset(self, t0: float = 0.0, U0: float | None = None) -> None:
        """Fluid at rest at time t0: Gamma = 0, no wake (the starting line sits at the TE)."""
        nc, ns = self.nc, self.ns
        self._step_cache = None
        self._lu = None
        self._t_last = float(t0)
        self._U_last = None if U0 is None else float(U0)
        self._D_last = 0.0
        self._hist_t = [float(t0)]
        self._hist_g = [np.zeros((nc, ns))]
        self.sheet.reset()

    def hold(self, r, n: int, t0: float = 0.0, U: float = 1.0) -> float:
        """The flow past the surface r (nc+1, ns+1, 3) held at rest: from the fluid at rest at
        t0 (:meth:`reset`), n commits at t0 + k dt (k = 1 .. n) at free stream U, so that the
        wake is that surface's steady wake once n dt U passes wake_length (the lumped far ring
        then holds the rest). Returns the time of the last commit, t0 + n dt."""
        r = np.asarray(r, dtype=float)
        v = np.zeros_like(r)
        self.reset(t0, U)
        t = float(t0)
        for k in range(1, int(n) + 1):
            t = t0 + k * self.dt
            self.commit(self.evaluate(r, v, t, U), t, U)
        return t

    @property
    def n_wake_rows(self) -> int:
        """Committed wake rings per strip (the lumped far ring included)."""
        return self.sheet.n_rows

    def wake(self, D: float | None = None):
        """Committed wake: (x offsets of its lines behind the first wake line, x_TE + h1/4
        (split_te: x_TE), newest first, shape (rows+1,); strengths (rows, ns)), at distance D
        (default: the last commit)."""
        return self.sheet.offsets(self._D_last if D is None else D)

    def get_state(self) -> dict:
        """Committed state as a dict of numpy arrays (exact restart with ``set_state``)."""
        return {
            "n_chord": np.array(self.nc),
            "n_span": np.array(self.ns),
            "t_last": np.array(self._t_last),
            "U_last": np.array(np.nan if self._U_last is None else self._U_last),
            "D_last": np.array(self._D_last),
            "hist_t": np.array(self._hist_t),
            "hist_gamma": np.array(self._hist_g),
            **self.sheet.get_state(),
        }

    def set_state(self, state: dict) -> None:
        if int(state["n_chord"]) != self.nc or int(state["n_span"]) != self.ns:
            raise ValueError("state was saved for a different lattice")
        self._step_cache = None
        self._lu = None
        self._t_last = float(state["t_last"])
        U = float(state["U_last"])
        self._U_last = None if math.isnan(U) else U
        self._D_last = float(state["D_last"])
        self._hist_t = [float(x) for x in np.atleast_1d(state["hist_t"])]
        self._hist_g = [np.array(g, dtype=float) for g in state["hist_gamma"]]
        self.sheet.set_state(state)

    # ----- evaluation ------------------------------------------------------------------------

    def _distance(self, t: float, U: float) -> float:
        h = t - self._t_last
        if not h > 0:
            raise ValueError(f"evaluate at t = {t} not after the last committed time {self._t_last}")
        U_last = U if self._U_last is None else self._U_last
        return self._D_last + 0.5 * h * (U + U_last)

    def _gamma_dot(self, gamma, t):
        """Backward difference of Gamma over the committed history (BDF2, BDF1 at first step)."""
        h = t - self._hist_t[0]
        g1 = self._hist_g[0]
        if len(self._hist_t) == 1:
            return (gamma - g1) / h
        w = h / (self._hist_t[0] - self._hist_t[1])
        g2 = self._hist_g[1]
        return ((1 + 2 * w) / (1 + w) * gamma - (1 + w) * g1 + w * w / (1 + w) * g2) / h

    def _wake_nodes(self, r, offsets):
        line = self.stencil.lines(r[-1:])[0].copy()
        line[:, 0] += wake_offset(self.scheme) * self.h1[-1]
        nodes = np.repeat(line[None], len(offsets), axis=0)
        nodes[..., 0] += offsets[:, None]
        return nodes

    def wake_velocity(self, pts, r, offsets, strengths):
        """Velocity (P, 3) induced at the points ``pts`` (P, 3) by the committed wake rings of
        ``strengths`` (rows, ns) whose lines sit at ``offsets`` (rows+1,) behind the trailing
        edge of the surface r (the layout of :meth:`wake_layout`). Linear in ``strengths``."""
        if strengths.shape[0] == 0:
            return np.zeros((len(pts), 3))
        return bs.lattice_velocity(
            pts, self._wake_nodes(r, offsets), strengths, self.core, parallel=self.parallel
        )

    def wake_layout(self, D: float, strengths=None):
        """(offsets, strengths, newest_len): the wake as ``evaluate`` sees it at distance D from
        the committed state: line offsets behind x_TE + h1/4 (midpoint lines, far-wake
        coarsening applied), ring strengths (rows, ns) and the length of the newest ring (the
        implicit Kutta ring, folded into the trailing-edge column). ``strengths`` (committed
        rows, the lumped far ring included, as :meth:`wake` orders them) replaces the committed
        strengths: the layout is linear in them (used by the linear stability engine)."""
        offsets, committed = self.wake(D)
        if strengths is None:
            strengths = committed
        elif strengths.shape != committed.shape:
            raise ValueError(f"wake strengths must have shape {committed.shape}")
        newest = D - self._D_last
        if self.shed == "midpoint":
            offsets, newest = midpoint_lines(offsets, D), 0.5 * newest
        if self.wake_coarsening > 0:
            offsets, strengths = coarsen_wake(
                offsets, strengths, self.wake_coarsening, self.wake_near, keep_last=self.sheet.has_far_ring
            )
        return offsets, strengths, newest

    def body_influence(self, geo: PanelGeometry, newest_len: float):
        """Velocity per unit strength (N, nc, ns, 3) of the body rings at the collocation
        points, the newest wake ring (length newest_len) folded into the trailing-edge column."""
        nc = self.nc
        ext = np.concatenate([geo.rings, geo.rings[-1:]], axis=0)
        ext[-1, :, 0] += newest_len
        infl = bs.lattice_influence(geo.collocation.reshape(-1, 3), ext, self.core, parallel=self.parallel)
        infl[:, nc - 1] += infl[:, nc]
        return infl[:, :nc]

    def _solve(self, r, v, U, newest_len, wake_offsets, wake_gamma, gamma_dot, cache_key=None):
        tm = time.perf_counter
        t0 = tm()
        nc, ns = self.nc, self.ns
        N = nc * ns
        r = np.asarray(r, dtype=float)
        v = np.asarray(v, dtype=float)
        shape = (nc + 1, ns + 1, 3)
        if r.shape != shape or v.shape != shape:
            raise ValueError(f"r and v must have shape {shape}, got {r.shape} and {v.shape}")
        geo = panel_geometry(r, self.h1, self.h2, self.stencil)
        pts = geo.collocation.reshape(-1, 3)
        nrm = geo.normal.reshape(-1, 3)
        v_c = self.stencil.colloc(v).reshape(-1, 3)
        # per-step cache (update != "iterate"): filled by the step's first evaluate
        cache = None
        if cache_key is not None:
            if self._step_cache is None or self._step_cache["key"] != cache_key:
                self._step_cache = {"key": cache_key}
            cache = self._step_cache
        t1 = tm()
        K = None if cache is None else cache.get("K")
        if K is None:
            K = self.body_influence(geo, newest_len)  # (N, nc, ns, 3)
            if cache is not None and self.update == "per_step":
                cache["K"] = K
        t2 = tm()
        u_w = None if cache is None else cache.get("u_w")  # never modified below
        if u_w is None:
            u_w = self.wake_velocity(pts, r, wake_offsets, wake_gamma)
            if cache is not None:
                cache["u_w"] = u_w
        t3 = tm()
        K2 = K.reshape(N, N, 3)
        A = bs.normal_component(nrm, K2)  # one pass; 3-5x faster than einsum's BLAS path
        u_ext = u_w - v_c
        u_ext[:, 0] += U
        rhs = -np.einsum("pk,pk->p", nrm, u_ext)
        guess, sweeps = None, MAX_REFINE
        if cache is not None:
            if "gamma" in cache:
                guess = cache["gamma"]
            else:  # the step's first evaluate
                guess, sweeps = self._gamma_guess(), FIRST_SWEEPS
        gamma = self._strengths(A, rhs, cache is not None, guess, sweeps)
        u_b = bs.induced_velocity(K2, gamma)  # (N, 3) = sum_q K2[p, q, :] gamma_q
        if cache is not None:
            cache["gamma"] = gamma
        t4 = tm()
        gamma = gamma.reshape(nc, ns)
        Q = (u_b + u_ext).reshape(nc, ns, 3)
        gdot = gamma_dot(gamma)
        d1 = gamma.copy()
        d1[1:] -= gamma[:-1]
        gpad = np.pad(gamma, ((0, 0), (1, 1)))
        d2 = 0.5 * (gpad[:, 2:] - gpad[:, :-2])
        q1 = np.einsum("ijk,ijk->ij", Q, geo.tau1)
        q2 = np.einsum("ijk,ijk->ij", Q, geo.tau2)
        # the chordwise convective part: q1 x the bound vortex (split_te: the flow's tangential
        # velocity at the bound vortex, not h/2 downstream of it at the collocation point)
        conv = (self.stencil.to_bound(q1) if self.stencil.split else q1) * d1 / geo.dc
        dp = -(gdot + conv + q2 * d2 / geo.db)
        if self.pressure == "te_zero":  # the paper's [p](alpha1 = 1) = 0 (Case.pressure)
            w_last, w_prev = te_weights(self.scheme)
            dp = dp - (w_last * dp[-1] + w_prev * (dp[-2] if nc > 1 else dp[-1]))[None, :]
        if self.stencil.split:  # split_te: the convective part on the bound vortex
            an = (geo.area * self.stencil.ring[:, None])[..., None] * geo.normal
            force = self.stencil.distribute(-(dp + conv)[..., None] * an) + self.stencil.distribute_bound(
                conv[..., None] * geo.bound_an
            )
        else:
            force = self.stencil.distribute(-(dp * geo.area)[..., None] * geo.normal)
        lift = float(force[..., 2].sum())
        cl = lift / (0.5 * U * U * 4.0 * self.chi) if U != 0 else math.nan
        t5 = tm()
        for name, dt_ in zip(self.timings, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4)):
            self.timings[name] += dt_
        self.n_evaluations += 1
        return gamma, dp, force, lift, cl, gdot, geo, np.stack([q1, q2])

    def _gamma_guess(self):
        """Linear extrapolation of the committed ring strengths to the next step (N,), the
        starting guess of the refined solve at a step's first evaluate."""
        g = self._hist_g
        return (2.0 * g[0] - g[1] if len(g) > 1 else g[0]).reshape(-1)

    def _strengths(self, A, rhs, reuse: bool, guess=None, max_sweeps: int = MAX_REFINE):
        """Solve A gamma = rhs. With ``reuse`` (update != "iterate") the LU of an earlier influence
        matrix is kept across evaluates AND steps (the surface moves little per step) and the
        solution is refined to a relative residual of REFINE_TOL, i.e. the direct solution to
        round-off. The refinement starts from ``guess`` (the step's last strengths, or at its
        first evaluate the committed ones extrapolated: :meth:`_gamma_guess`). A fresh LU is
        taken when refinement has not converged after ``max_sweeps`` sweeps (FIRST_SWEEPS at a
        step's first evaluate, MAX_REFINE at the later ones), and the LU is dropped (refactored
        at the next evaluate) once it needs more than STALE_SWEEPS sweeps. Measured at 20 x 40
        (up-down case, t = 40): an LU some steps old contracts the residual by ~3e-3 a sweep
        (6 sweeps from the first evaluate's guess, relative residual ~1e-2), the step's own LU
        by ~1e-9 a sweep in double precision (in single, REUSE_LU_DTYPE, by ~1e-5: two or three
        sweeps). ``drop_factorization`` makes restarts reproducible.

        The carried LU is factored in REUSE_LU_DTYPE (single precision: half the factor and
        solve time; the refinement's residual is in double, so the result is the same
        REFINE_TOL-accurate solution, and a fresh single-precision LU is refined like a carried
        one). Without ``reuse`` the solve is the direct double-precision one."""
        if not reuse:
            return sla.lu_solve(sla.lu_factor(A, check_finite=False), rhs, check_finite=False)
        if self._lu is not None:
            gamma = self._refine(A, rhs, self._lu, guess, max_sweeps, STALE_SWEEPS)
            if gamma is not None:
                return gamma
        self._lu = sla.lu_factor(A.astype(REUSE_LU_DTYPE), check_finite=False)
        gamma = self._refine(A, rhs, self._lu, None, MAX_REFINE, MAX_REFINE)
        if gamma is None:  # single precision too coarse for this matrix: the direct solve
            self._lu = None
            return sla.lu_solve(sla.lu_factor(A, check_finite=False), rhs, check_finite=False)
        return gamma

    def _refine(self, A, rhs, lu, guess, max_sweeps: int, stale: int):
        """Iterative refinement of A gamma = rhs with the LU ``lu`` (of A or of an earlier
        matrix) from ``guess`` (None: lu's own solution) to a relative residual of REFINE_TOL;
        None if not converged in ``max_sweeps`` sweeps. Drops the carried LU when it needed more
        than ``stale`` sweeps."""
        dtype = lu[0].dtype

        def solve(b):
            # a diverging iterate can exceed the single-precision range: the cast gives inf, the
            # refinement then fails (non-finite) and the caller falls back (no warning needed)
            with np.errstate(over="ignore"):
                b = b.astype(dtype, copy=False)
            return sla.lu_solve(lu, b, check_finite=False).astype(float)

        gamma = solve(rhs) if guess is None else guess.copy()
        scale = np.linalg.norm(rhs)
        for sweep in range(max_sweeps + 1):
            res = rhs - A @ gamma
            if np.linalg.norm(res) <= REFINE_TOL * scale:
                if sweep > stale:
                    self._lu = None
                return gamma
            if sweep == max_sweeps:
                return None
            gamma += solve(res)

    def colloc_operators(self, eye):
        """(S, G1): the node -> collocation-point value and d/dalpha1 matrices (N x Nn) of the
        scheme, from the node identity ``eye`` (nc+1, ns+1, Nn)."""
        N, Nn = self.nc * self.ns, eye.shape[-1]
        S = self.stencil.colloc(eye).reshape(N, Nn)
        if self.scheme == "bilinear":
            G1 = 0.5 * (eye[1:, :-1] + eye[1:, 1:] - eye[:-1, :-1] - eye[:-1, 1:])
        else:
            G1 = self.stencil.colloc_d1(eye)
        G1 = G1.reshape(self.nc, self.ns, Nn) / self.h1[:, None, None]
        return S, G1.reshape(N, Nn)

    def drop_factorization(self) -> None:
        """Forget the carried LU (the next evaluate factors afresh). Called where a run may be
        restarted from a checkpoint, so that the restarted and the uninterrupted run take the
        same LU from there on and agree bit for bit."""
        self._lu = None

    def evaluate(self, r, v, t: float, U: float) -> Evaluation:
        """Flow for trial node positions r and velocities v (nc+1, ns+1, 3) at time t with
        free-stream speed U; the committed state is not modified."""
        t, U = float(t), float(U)
        D = self._distance(t, U)
        offsets, strengths, newest = self.wake_layout(D)
        key = None
        if self.update != "iterate":
            key = (t, U, self._t_last, self._D_last, self.sheet.count, self.sheet.head)
        gamma, dp, force, lift, cl, gdot, geo, q = self._solve(
            r, v, U, newest, offsets, strengths, lambda g: self._gamma_dot(g, t), key
        )
        return self._evaluation(gamma, dp, force, lift, cl, t, U, D, gdot, geo, q)

    def _evaluation(self, gamma, dp, force, lift, cl, t, U, D, gdot, geo, q):
        gamma_total = float(gamma[-1] @ np.diff(self.y_nodes))
        return Evaluation(
            gamma, dp, force, lift, cl, t, U, D, gdot, geo.collocation, geo.normal, gamma_total, geo, q
        )

    def solve_steady(self, r, U: float = 1.0, v=None, far: float = 1e5) -> Evaluation:
        """Steady flow past the surface r (moving with the steady node velocities v, default 0):
        dGamma/dt = 0 and a steady wake (every strip one ring of the trailing-edge strength,
        ``far`` half-chords long). Same kernels and pressure formula as ``evaluate``; the state
        is not touched. A flat plate with v = -U sin(a) e_z is the linearized (planar-wake)
        lifting-surface problem at incidence a."""
        nc, ns = self.nc, self.ns
        r = np.asarray(r, dtype=float)
        v = np.zeros_like(r) if v is None else np.broadcast_to(np.asarray(v, dtype=float), r.shape)
        gamma, dp, force, lift, cl, gdot, geo, q = self._solve(
            r, v, float(U), float(far), np.zeros(1), np.zeros((0, ns)), lambda g: np.zeros((nc, ns))
        )
        return self._evaluation(gamma, dp, force, lift, cl, math.nan, U, math.nan, gdot, geo, q)

    # ----- commit ----------------------------------------------------------------------------

    def commit(self, ev: Evaluation, t: float, U: float) -> None:
        """Accept ev as the solution at time t: append Gamma to the history, shed the newest
        wake ring with the trailing-edge strength, drop/lump rings beyond wake_length."""
        if ev.t != float(t) or ev.U != float(U):
            raise ValueError(f"commit(t={t}, U={U}) does not match the evaluation (t={ev.t}, U={ev.U})")
        if not ev.t > self._t_last:
            raise ValueError("evaluation is not newer than the committed state")
        self._hist_t = [ev.t] + self._hist_t[:1]
        self._hist_g = [np.array(ev.gamma, dtype=float)] + self._hist_g[:1]
        self._t_last, self._U_last, self._D_last = ev.t, ev.U, ev.distance
        # shed: the ring between the line shed now (D) and the previous one gets Gamma_TE
        self.sheet.shed(ev.gamma[-1], ev.distance)
