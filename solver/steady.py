"""Steady deflected states by Newton's method: the membrane at rest in the steady flow it shapes.

The steady problem of a case: node positions r (nc+1, ns+1, 3) with

    f_elastic(r) + f_fluid(r) = 0   on the free DOFs (Membrane.free_mask; the rest stay flat),

f_elastic = -dW/dr (solver.membrane, pre-strain included) and f_fluid the lattice's steady load
(:meth:`~solver.fluid.lattice.VortexLattice.solve_steady`: dGamma/dt = 0, node velocities 0,
every wake strip one ring of its trailing-edge strength, ``far`` half-chords long; the case's
panel scheme and pressure form), in the units of solver.case (U = 1). Newton's method with the
exact membrane stiffness and the fluid part of the Jacobian by forward differences (one steady
solve per free DOF: the quasi-Newton start of the time stepper is only approximate at large
deflection). The flat state is always a solution; which solution Newton finds depends on the
start ``u0`` (displacements from the flat pre-strained state).

A time-domain run that settles reaches the same state up to its finite wake (fig. 2's hump at
14 x 14: 3e-5 in z_center; tests/test_steady.py). Cost: (free DOFs) steady solves per iteration,
e.g. ~10 s per iteration at 20 x 20 on one core.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .case import Case

#: forward-difference step of the fluid Jacobian (displacement, half-chords)
FD_STEP = 1e-7
#: step halvings of the backtracking line search per Newton iteration
MAX_HALVINGS = 8


@dataclass
class SteadyState:
    """A solution of the steady problem: u the displacements from the flat pre-strained state
    (nc+1, ns+1, 3), r the node positions, ``history`` (rms residual before, max |update|) per
    Newton iteration, ``converged`` whether the last update was below the tolerance."""

    u: np.ndarray
    r: np.ndarray
    iterations: int
    converged: bool
    history: list = field(default_factory=list)
    #: rms of the free DOFs' force residual at u (units of force per node, rho_f U^2 L^2)
    residual: float = float("nan")
    #: what found it: the name of the guess (:func:`hump_guesses`) or of the supplied start
    label: str = ""
    #: linear-solve work: fluid (steady) solves spent, and the method ("fd" or "krylov")
    n_fluid_solves: int = 0
    method: str = ""

    @property
    def z_center(self) -> float:
        """z at the centre node (the sign convention of the run stores: +z the normal side)."""
        nc, ns = self.u.shape[0] - 1, self.u.shape[1] - 1
        return float(self.u[nc // 2, ns // 2, 2])


#: free DOFs up to which ``method="auto"`` builds the fluid Jacobian by forward differences
FD_MAX_DOFS = 600
#: GMRES of the Newton-Krylov method: relative tolerance of each linear solve (the forcing
#: term: the Jacobian-vector products by forward differences carry the lattice solve's
#: REFINE_TOL / FD_STEP ~ 1e-6 relative noise, so a tighter one stalls), the Krylov basis and the
#: restart cycles per Newton step (at most KRYLOV_RESTART x KRYLOV_MAXITER products)
KRYLOV_RTOL = 1e-4
KRYLOV_RESTART = 80
KRYLOV_MAXITER = 2


class SteadyProblem:
    """The steady problem of ``case`` on its free DOFs: g(u) = f_elastic + f_fluid at the
    displacements u (flat DOF vector, node-major (i*(ns+1)+j)*3+k; the fixed DOFs 0), with the
    tools of Newton's method. ``fluid_force(r)`` replaces the lattice's steady load (nodal
    forces (nc+1, ns+1, 3); for diagnostics); ``lattice`` reuses a VortexLattice (it does not
    depend on the pretension). ``n_fluid_solves`` counts the steady flow solves."""

    def __init__(self, case: Case, far: float = 1e5, fluid_force=None, lattice=None):
        from .fluid.lattice import VortexLattice
        from .membrane import Membrane

        if case.fluid == "none":
            raise ValueError("the steady problem needs the flow (fluid='none' has only the flat state)")
        self.case, self.far = case, float(far)
        self.mem = Membrane.from_case(case)
        self.ref = self.mem.reference()
        self.free = np.flatnonzero(self.mem.free_mask(case.bc, case.inplane).reshape(-1))
        self.fluid_force = fluid_force
        self.fl = None if fluid_force is not None else (lattice or VortexLattice.from_case(case))
        self.n_fluid_solves = 0

    def position(self, u) -> np.ndarray:
        return self.ref + np.asarray(u).reshape(self.ref.shape)

    def flow(self, r):
        """The lattice's steady flow past r (an Evaluation)."""
        self.n_fluid_solves += 1
        return self.fl.solve_steady(r, far=self.far)

    def fluid(self, r) -> np.ndarray:
        if self.fl is None:
            self.n_fluid_solves += 1
            return self.fluid_force(r)
        return self.flow(r).force

    def residual(self, u):
        """(g, f_fluid) on the free DOFs at the displacements u."""
        r = self.position(u)
        f_fl = self.fluid(r).reshape(-1)[self.free]
        return self.mem.force(r).reshape(-1)[self.free] + f_fl, f_fl

    def fd_jacobian(self, u, f_fl) -> np.ndarray:
        """dg/du, dense: the exact membrane stiffness and the fluid part by forward differences
        (one steady solve per free DOF)."""
        J = -self.mem.stiffness(self.position(u))[self.free][:, self.free].toarray()  # -K
        for k, d in enumerate(self.free):
            du = np.array(u, dtype=float)
            du[d] += FD_STEP
            J[:, k] += (self.fluid(self.position(du)).reshape(-1)[self.free] - f_fl) / FD_STEP
        return J

    def preconditioner(self, u):
        """LU of the quasi-steady Jacobian at u: the exact membrane stiffness plus the lattice's
        analytic Jacobian with the dt terms dropped (frozen influence and wake)."""
        import scipy.linalg as sla

        from .fluid.jacobians import jacobian

        r = self.position(u)
        ev = self.flow(r)
        Jp = jacobian(self.fl, r, ev, dt=1e30, U=1.0, dofs=self.free)
        Jp -= self.mem.stiffness(r)[self.free][:, self.free].toarray()
        return sla.lu_factor(Jp, check_finite=False)

    def jv(self, u, g):
        """v -> dg/du v at u (where g = g(u)), by a forward difference of the residual."""

        def product(v):
            nv = np.max(np.abs(v))
            if nv == 0:
                return np.zeros_like(v)
            h = FD_STEP / nv
            trial = np.array(u, dtype=float)
            trial[self.free] += h * v
            return (self.residual(trial)[0] - g) / h

        return product


def gmres(matvec, rhs, lu, extra: int = 0):
    """GMRES on ``matvec`` for ``rhs`` with KRYLOV_RTOL, KRYLOV_RESTART, KRYLOV_MAXITER,
    preconditioned by ``lu`` (scipy lu_factor) on the first rhs.size - ``extra`` unknowns (the
    bordering rows of a continuation are left unpreconditioned)."""
    import scipy.linalg as sla
    import scipy.sparse.linalg as spla

    n, m = rhs.size, rhs.size - extra

    def prec(x):
        y = np.array(x, dtype=float)
        y[:m] = sla.lu_solve(lu, x[:m], check_finite=False)
        return y

    A = spla.LinearOperator((n, n), matvec=matvec)
    M = spla.LinearOperator((n, n), matvec=prec)
    step, _ = spla.gmres(
        A, rhs, M=M, rtol=KRYLOV_RTOL, atol=0.0, restart=KRYLOV_RESTART, maxiter=KRYLOV_MAXITER
    )
    return step


def steady_state(
    case: Case,
    u0,
    tol: float = 1e-10,
    max_iter: int = 12,
    far: float = 1e5,
    fluid_force=None,
    method: str = "auto",
    label: str = "",
    lattice=None,
) -> SteadyState:
    """Newton's method on the steady problem of ``case`` from the displacements ``u0``
    ((nc+1, ns+1, 3); the fixed DOFs are set to 0) until a full Newton step is below tol (max
    |update|), with a backtracking line search on the residual norm for starts far from the
    solution. ``fluid_force(r)`` replaces the lattice's steady load (nodal forces
    (nc+1, ns+1, 3); for diagnostics).

    ``method``: how the Newton step is solved. ``"fd"``: the exact Jacobian, the fluid part by
    forward differences (one steady solve per free DOF and iteration: quadratic convergence, but
    ~2300 solves an iteration at 20 x 40). ``"krylov"``: Newton-Krylov, GMRES on the exact
    Jacobian-vector products (one steady solve each, forward differences) preconditioned by the
    LU of the exact membrane stiffness plus the lattice's analytic quasi-steady Jacobian
    (:func:`solver.fluid.jacobians.jacobian` with the dt terms dropped: frozen influence and wake),
    to the relative tolerance KRYLOV_RTOL per step (Newton then converges at least linearly
    by ~KRYLOV_RTOL a step). ``"auto"`` (default): "fd" up to FD_MAX_DOFS free DOFs, else
    "krylov". Both converge to the same state (tests); fig. 2's hump at 20 x 40 by Newton-Krylov:
    7 iterations, 65 steady solves, ~11 s on one core, residual 2e-16."""
    if method not in ("auto", "fd", "krylov"):
        raise ValueError(f"method must be 'auto', 'fd' or 'krylov', not {method!r}")
    P = SteadyProblem(case, far=far, fluid_force=fluid_force, lattice=lattice)
    u = np.array(u0, dtype=float).reshape(-1).copy()
    if u.size != P.ref.size:
        raise ValueError(f"u0 has {u.size} values, the lattice {P.ref.size} (shape {P.ref.shape})")
    free = P.free
    u[np.setdiff1d(np.arange(u.size), free)] = 0.0
    if method == "auto":
        method = "fd" if free.size <= FD_MAX_DOFS else "krylov"
    if method == "krylov" and P.fl is None:
        raise ValueError("method='krylov' needs the lattice (no fluid_force)")

    history, converged = [], False
    g, f_fl = P.residual(u)
    for _ in range(max_iter):
        if method == "fd":
            step = np.linalg.solve(P.fd_jacobian(u, f_fl), -g)
        else:
            step = gmres(P.jv(u, g), -g, P.preconditioner(u))
        small = np.max(np.abs(step)) < tol
        # backtracking: the full step unless it raises the residual (a start far from the
        # solution), at most MAX_HALVINGS halvings (then the smallest step anyway); a step below
        # tol is taken in full (the residual is at round-off there and need not fall)
        alpha, norm = 1.0, np.linalg.norm(g)
        for _ in range(MAX_HALVINGS):
            trial = u.copy()
            trial[free] += alpha * step
            g_t, f_t = P.residual(trial)
            if small or (np.all(np.isfinite(g_t)) and np.linalg.norm(g_t) < norm):
                break
            alpha *= 0.5
        u, g, f_fl = trial, g_t, f_t
        history.append((float(norm / np.sqrt(g.size)), float(alpha * np.max(np.abs(step)))))
        if small or not np.all(np.isfinite(u)):
            converged = bool(small)
            break
    return SteadyState(
        u=u.reshape(P.ref.shape),
        r=P.position(u),
        iterations=len(history),
        converged=converged,
        history=history,
        residual=float(np.linalg.norm(g) / np.sqrt(g.size)),
        label=label,
        n_fluid_solves=P.n_fluid_solves,
        method=method,
    )


def hump_guesses(case: Case, amplitude: float = 0.35) -> dict[str, np.ndarray]:
    """Starts for Newton (displacements (nc+1, ns+1, 3), z only) of the steady humps the paper's
    membranes settle to: a single chordwise hump cos(pi alpha1 / 2), spanwise symmetric
    (``hump_up`` / ``hump_down``; FFFF: times cos(pi alpha2 / (2 chi)), FRFR: uniform along the
    free side edges) and spanwise antisymmetric (``antisym_plus`` / ``antisym_minus``; FFFF:
    times sin(pi alpha2 / chi), FRFR: times alpha2 / chi), of max |z| = ``amplitude`` (half-chords;
    fig. 2's hump has z_center ~0.36). +z is the side of the lattice normal (the stores' z)."""
    from .membrane import Membrane

    mem = Membrane.from_case(case)
    a1, a2 = np.meshgrid(mem.alpha1, mem.alpha2, indexing="ij")
    chord = np.cos(np.pi * a1 / 2)
    if case.bc == "FFFF":
        sym, anti = np.cos(np.pi * a2 / (2 * case.chi)), np.sin(np.pi * a2 / case.chi)
    else:
        sym, anti = np.ones_like(a2), a2 / case.chi
    out = {}
    for name, shape in (
        ("hump_up", sym),
        ("hump_down", -sym),
        ("antisym_plus", anti),
        ("antisym_minus", -anti),
    ):
        u = np.zeros((*a1.shape, 3))
        z = chord * shape
        u[..., 2] = amplitude * z / np.max(np.abs(z))
        out[name] = u
    return out


def steady_states(
    case: Case,
    guesses: dict | None = None,
    from_states=(),
    tol: float = 1e-10,
    max_iter: int = 16,
    same: float = 1e-6,
    flat: float = 1e-6,
    **kw,
) -> list[SteadyState]:
    """The distinct steady deflected states of ``case`` that Newton finds from a set of starts.

    Starts: ``guesses`` (name -> displacements (nc+1, ns+1, 3); default :func:`hump_guesses`)
    and ``from_states`` (more displacements, e.g. a run's late state r(t) minus the flat
    pre-strained reference: a sequence of arrays, or of (name, array) pairs). Returns the
    converged solutions, the flat state (max |u| < ``flat``) excluded, each once (two solutions
    closer than ``same`` in max |u| are one; the first start that found it names it,
    ``label``), sorted by z_center (descending). ``kw`` goes to :func:`steady_state`
    (``method``, ``far``)."""
    starts = list((hump_guesses(case) if guesses is None else guesses).items())
    for k, x in enumerate(from_states):
        name, u0 = x if isinstance(x, tuple) else (f"state_{k}", x)
        starts.append((name, u0))
    found: list[SteadyState] = []
    for name, u0 in starts:
        st = steady_state(case, u0, tol=tol, max_iter=max_iter, label=name, **kw)
        if not st.converged or np.max(np.abs(st.u)) < flat:
            continue
        if any(np.max(np.abs(st.u - f.u)) < same for f in found):
            continue
        found.append(st)
    return sorted(found, key=lambda st: -st.z_center)


def integrator_at_rest(case: Case, u, dz=None, extra_commits: int | None = None):
    """The time stepper (solver.stepper.Integrator) of ``case`` with the membrane at rest at the
    displacements u ((nc+1, ns+1, 3) or flat; e.g. a SteadyState's u) at every history level,
    plus ``dz`` ((nc+1, ns+1), optional) on the z of the newest level's free DOFs (a
    perturbation: its first step then starts with velocity dz / dt), and the wake saturated by
    committing the flow past the fixed surface wake_length / dt + ``extra_commits`` (None:
    solver.stepper.STATE_WAKE_EXTRA, as a state start's hold) times at U = 1, so that the wake rows, the lumped far ring and its
    coarsening are the stepper's own; returns (integrator, membrane). The stepper's clock
    then reads the time of those commits, and its next step is a full BDF2 step. A
    steady state of the stepper itself differs from Newton's by the finite wake (a slow drift of
    ~1e-4 in z at 20 x 20)."""
    from .fluid.lattice import VortexLattice
    from .membrane import Membrane
    from .stepper import STATE_WAKE_EXTRA, Integrator

    if extra_commits is None:
        extra_commits = STATE_WAKE_EXTRA
    mem = Membrane.from_case(case)
    fl = VortexLattice.from_case(case)
    integ = Integrator(case, mem, fl)
    ref = mem.reference()
    u = np.asarray(u, dtype=float).reshape(-1)
    t = fl.hold(ref + u.reshape(ref.shape), int(np.ceil(case.wake_length / case.dt)) + extra_commits)
    integ.at_rest(u.copy(), t)
    if dz is not None:
        pert = np.zeros(integ.shape)
        pert[..., 2] = dz
        integ.u[0] = integ.u[0] + pert.reshape(-1) * integ.mask
    return integ, mem


def resample(
    u,
    chi: float,
    n_chord: int,
    n_span: int,
    clustering: float | None = None,
    to_clustering: float | None = None,
) -> np.ndarray:
    """Displacements u (nc+1, ns+1, 3) of a lattice on [-1, 1] x [-chi, chi] (chordwise nodes
    of ``clustering``, solver.grid; default the Case default) on another lattice (n_chord+1,
    n_span+1, 3; chordwise nodes of ``to_clustering``, default the same), by bicubic splines
    (lower order on lattices of fewer than 4 panels): the start of a refined steady solve from
    a coarser solution."""
    from scipy.interpolate import RectBivariateSpline

    from .grid import chord_nodes

    if clustering is None:
        clustering = Case.__dataclass_fields__["chord_clustering"].default
    u = np.asarray(u, dtype=float)
    a1 = chord_nodes(u.shape[0] - 1, clustering)
    a2 = np.linspace(-chi, chi, u.shape[1])
    b1 = chord_nodes(n_chord, clustering if to_clustering is None else to_clustering)
    b2 = np.linspace(-chi, chi, n_span + 1)
    kx, ky = min(3, u.shape[0] - 1), min(3, u.shape[1] - 1)
    return np.stack([RectBivariateSpline(a1, a2, u[..., k], kx=kx, ky=ky)(b1, b2) for k in range(3)], axis=-1)


def stored_state(case: Case, store) -> np.ndarray:
    """The start of ``ic="state"``: displacements u (nc+1, ns+1, 3) on ``case``'s lattice from the
    run store ``store`` (a path, or an opened xarray Dataset of solver.simulate's layout) at its
    stored time ``case.start_t`` (None: the last): the store's r minus its flat pre-strained
    reference, resampled by bicubic splines (:func:`resample`) when the lattices
    differ, with the DOFs that ``case`` fixes set to 0. Raises ValueError when the store is not
    the run ``case.start_run``, holds no field, lacks the time (nearest stored times named),
    or spans another aspect ratio chi."""
    import json

    from .membrane import Membrane
    from .store import _open

    ds = _open(store)
    rid = ds.attrs.get("run_id")
    if rid != case.start_run:
        raise ValueError(f"the start store {store} is run {rid!r}, not start_run {case.start_run!r}")
    if "r" not in ds or ds.sizes.get("t", 0) == 0:
        raise ValueError(f"the start store {store} holds no stored field r")
    src = Case.from_dict(json.loads(ds.attrs["case"]))
    if not np.isclose(src.chi, case.chi, rtol=1e-12, atol=0.0):
        raise ValueError(
            f"the start run has chi = {src.chi:g}, this case chi = {case.chi:g}: no shared lattice"
        )
    t = np.asarray(ds["t"].values, float)
    if case.start_t is None:
        k = len(t) - 1
    else:
        k = int(np.argmin(np.abs(t - case.start_t)))
        if abs(t[k] - case.start_t) > 1e-6 * max(1.0, abs(case.start_t)):
            i = int(np.searchsorted(t, case.start_t))
            near = ", ".join(f"{x:g}" for x in t[max(0, i - 1) : i + 1])
            raise ValueError(
                f"the start run stores no field at t = {case.start_t:g} (stored around it: {near})"
            )
    r = np.asarray(ds["r"].isel(t=k).values, float)
    u = r - Membrane.from_case(src).reference()
    if (src.n_chord, src.n_span, src.chord_clustering) != (case.n_chord, case.n_span, case.chord_clustering):
        u = resample(u, case.chi, case.n_chord, case.n_span, src.chord_clustering, case.chord_clustering)
    mem = Membrane.from_case(case)
    if not np.isfinite(u).all():
        raise ValueError(f"the start run's field at t = {t[k]:g} is not finite")
    return u * mem.free_mask(case.bc, case.inplane).reshape(u.shape)
