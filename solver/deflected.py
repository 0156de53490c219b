"""Linear stability of a deflected steady state: the time stepper's map linearized about it.

The map about a deflected state
-------------------------------
The same object as for the flat state (:mod:`solver.stability`): the time stepper
(:class:`solver.stepper.Integrator` with its :class:`~solver.fluid.lattice.VortexLattice`) as a
map Phi from the committed state at t_n to the one at t_{n+1}, here about a steady deflected
state u_s (a :class:`solver.steady.SteadyState`) at U = 1 with a saturated wake
(:func:`solver.steady.integrator_at_rest`: every wake row carries the steady trailing-edge
strength, so the rows' shift by one per step leaves the base state in place). About a deflected
state the in-plane and out-of-plane motions couple, so the linear state is

    x = [ u on every free DOF (x, y, z) at every committed history level of the stepper,
          Gamma (nc, ns) at every level of the lattice's ring-strength history,
          the committed wake strengths (rows, ns), newest first ].

The lumped far ring keeps its base strength (its perturbation is dropped, as for the flat state:
an exactly neutral, decoupled mode in the t -> infinity limit).

Matrix free, by the actual step
-------------------------------
Matrix free, by the actual nonlinear step (the reference implementation of the flat-state engine,
:class:`solver.stability.StepMap`, generalized to a base state that is not the origin): x is
scaled to max |x| = ``eps``, added to and subtracted from the base state, ``steps`` steps are
taken at the tight tolerance ``tol`` from each, and the central difference is
(Phi^m(x_s + eps x) - Phi^m(x_s - eps x)) / (2 eps) = DPhi^m x + O(eps^2). Nothing of the
discretization is re-implemented, so the linearization is the stepper's own. The base is Newton's
steady state (far wake 1e5 half-chords), not the stepper's fixed point (finite wake): they differ
by ~1e-4 in z, and so do the derivatives.

Eigenvalues: Arnoldi (ARPACK) on Phi^m, m = round(``horizon`` / dt), for the k of largest
modulus, i.e. the fastest growing modes (|mu| = exp(Re s m dt)): the horizon separates the
growth rates that crowd near |mu| = 1 in one step. The frequency is the angle of the one-step
Rayleigh quotient of each eigenvector (the angle of mu over m steps aliases above pi / (m dt)).
Every step iterates with one factored Jacobian, the finite-difference Jacobian of the step at
the base state (``exact_jacobian``, :data:`EXACT_JACOBIAN`): all the map's states lie within
``eps`` of the base, so it is exact for all of them to O(eps), and the quasi-Newton iteration
converges in ~3 iterations a step at TOL instead of ~15 with the stepper's approximate Jacobian.

Cost: m steps per application (one-sided differences); 77-89 applications for k = 1-4 at
6 x 6 and 8 x 8 (HORIZON 2), i.e. ~3,500 steps at the tolerance TOL, plus the one
finite-difference Jacobian (one residual evaluation per free DOF).
"""

from __future__ import annotations

import numpy as np

from .case import Case
from .modal import map_case

#: amplitude (max |x|) of the perturbation of the central difference
EPS = 1e-6
#: nonlinear tolerance of the linearization's steps
TOL = 1e-12
#: time spanned by one application of the map (the eigenproblem is on Phi^m, m dt = HORIZON)
HORIZON = 2.0
#: iterate every step of the linearization with the finite-difference Jacobian of the step at the
#: base state, factored once (Integrator.factor_exact), instead of the stepper's approximate one:
#: the modes about fig. 2's hump at 20 x 40 (k = 4) at 3.0 iterations a step instead of 15.5,
#: 396 s instead of 1258 s, for one factorization of ~8 s (benchmarks/deflected_cost.py)
EXACT_JACOBIAN = True


class DeflectedMap:
    """The linearized m-step map of ``case`` about the steady state ``steady`` (a
    :class:`~solver.steady.SteadyState`, or displacements (nc+1, ns+1, 3)), matrix free.

    ``apply(x, steps)`` returns DPhi^steps x; ``n`` is the state dimension; ``split(x)`` names
    its parts (``u`` (levels, free DOFs), ``gamma``, ``wake``)."""

    def __init__(
        self,
        case: Case,
        steady,
        eps: float = EPS,
        tol: float = TOL,
        central: bool = False,
        exact_jacobian: bool = EXACT_JACOBIAN,
    ):
        from .steady import integrator_at_rest

        if case.membrane != "dynamic" or case.fluid == "none":
            raise ValueError("the stability of a deflected state needs membrane='dynamic' and the flow")
        u = getattr(steady, "u", steady)
        c = map_case(case, tol)
        self.case, self.eps, self.dt, self.central = c, float(eps), c.dt, bool(central)
        self.integ, self.mem = integrator_at_rest(c, u)
        I = self.integ
        self.exact_jacobian = bool(exact_jacobian)
        if self.exact_jacobian:
            I.factor_exact()  # every step of every application iterates with this one factor
        self.template = I.get_state()
        st = self.template
        self.free = I.free
        self.n_u = len(st["u"])
        fs = st["fluid"]
        self.n_g = len(fs["hist_gamma"])
        self.wake_rows = fs["wake_gamma"].shape[0]
        nc, ns = c.n_chord, c.n_span
        self.parts = [
            ("u", (self.n_u, self.free.size)),
            ("gamma", (self.n_g, nc, ns)),
            ("wake", (self.wake_rows, ns)),
        ]
        self.sizes = [int(np.prod(s)) for _, s in self.parts]
        self.n = int(sum(self.sizes))
        self.x0 = self._read()
        self.shape_nodes = (nc + 1, ns + 1)
        self.n_applied = 0
        self.n_steps = 0
        self.n_iterations = 0
        self._factor = I.factor
        self._base: dict[int, np.ndarray] = {}  # Phi^steps(x_s) by steps

    def deviation(self, state: dict):
        """An integrator state (``Integrator.get_state()``) as a deviation from the base state in
        the map's coordinates; None if its layout differs (e.g. a wake not yet saturated)."""
        fs = state.get("fluid")
        u = np.asarray(state["u"])
        if fs is None or u.shape[0] != self.n_u or len(fs["hist_gamma"]) != self.n_g:
            return None
        if np.asarray(fs["wake_gamma"]).shape[0] != self.wake_rows:
            return None
        x = np.concatenate(
            [
                u[:, self.free].ravel(),
                np.asarray(fs["hist_gamma"]).ravel(),
                np.asarray(fs["wake_gamma"]).ravel(),
            ]
        )
        return x - self.x0

    def split(self, x) -> dict:
        out, k = {}, 0
        for (name, shape), size in zip(self.parts, self.sizes):
            out[name] = np.asarray(x[k : k + size]).reshape(shape)
            k += size
        return out

    def z_shape(self, v) -> np.ndarray:
        """The newest level's z of a state vector on the nodes (nc+1, ns+1), fixed nodes 0."""
        I = self.integ
        full = np.zeros(I.mask.size, dtype=np.asarray(v).dtype)
        full[self.free] = self.split(v)["u"][0]
        return full[I.z_dofs].reshape(self.shape_nodes)

    # ----- state vector <-> integrator state ----------------------------------------------------

    def _write(self, x: np.ndarray) -> None:
        p = self.split(x)
        st = dict(self.template)
        u = np.array(st["u"], dtype=float)
        u[:, self.free] = p["u"]
        st["u"] = u
        fs = dict(st["fluid"])
        fs["hist_gamma"] = p["gamma"].copy()
        fs["wake_gamma"] = p["wake"].copy()
        st["fluid"] = fs
        I = self.integ
        I.set_state(st)
        I.factor = self._factor

    def _read(self) -> np.ndarray:
        st = self.integ.get_state()
        fs = st["fluid"]
        if fs["wake_gamma"].shape[0] != self.wake_rows:
            raise RuntimeError("the wake is not saturated: its rows changed in a step")
        return np.concatenate(
            [
                np.asarray(st["u"])[:, self.free].ravel(),
                np.asarray(fs["hist_gamma"]).ravel(),
                fs["wake_gamma"].ravel(),
            ]
        )

    def _advance(self, x: np.ndarray, steps: int) -> np.ndarray:
        self._write(x)
        I = self.integ
        for _ in range(steps):
            self.n_iterations += I.step().iterations
            if I.dt_cur != self.dt or I.rejections:
                raise RuntimeError(f"a step of the linearization was rejected: {I.rejections}")
        if not self.exact_jacobian:
            self._factor = I.factor  # the stepper's own (re)factorizations carry over
        self.n_steps += steps
        return self._read()

    def base(self, steps: int) -> np.ndarray:
        """Phi^steps of the base state (cached per ``steps``): the reference of the one-sided
        difference."""
        if steps not in self._base:
            self._base[steps] = self._advance(self.x0, steps)
        return self._base[steps]

    def apply(self, x, steps: int = 1) -> np.ndarray:
        """DPhi^steps x (a complex x: its real and imaginary parts), by the one-sided difference
        (Phi^steps(x_s + eps x) - Phi^steps(x_s)) / eps (O(eps) relative: ~1e-5), or the central
        one with ``central=True`` at construction (O(eps^2), twice the steps)."""
        x = np.asarray(x)
        if np.iscomplexobj(x):
            return self.apply(x.real, steps) + 1j * self.apply(x.imag, steps)
        m = np.max(np.abs(x))
        if m == 0:
            return np.zeros(self.n)
        s = self.eps / m
        plus = self._advance(self.x0 + s * x, steps)
        self.n_applied += 1
        if self.central:
            return (plus - self._advance(self.x0 - s * x, steps)) / (2 * s)
        return (plus - self.base(steps)) / s


def deflected_modes(
    case: Case,
    steady,
    k: int = 4,
    horizon: float = HORIZON,
    eps: float = EPS,
    seed: int = 0,
    tol: float = 1e-6,
    start=None,
    exact_jacobian: bool = EXACT_JACOBIAN,
):
    """The fastest-growing modes of ``case`` linearized about the steady state ``steady``, as a
    pandas DataFrame sorted by growth rate (descending): ``k`` eigenvalues of the map of largest
    modulus by ARPACK, one row per real eigenvalue or per complex-conjugate pair (so k = 4 gives
    2 to 4 rows; ask for 2 m to be sure of m rows; the attractors' engine job uses k = 4). The columns of
    :func:`solver.stability.modes`: growth_rate (1/time), frequency (angular, >= 0),
    frequency_cycles, symmetric (spanwise parity of the mode's z), real, mu (eigenvalue of the
    one-step map), abs_mu, z_fraction (share of the eigenvector on the newest z). ``attrs``:
    about ("steady"), z_center of the base, horizon, steps, n_state, n_applied, n_steps,
    n_iterations (the steps' quasi-Newton iterations), dt. ``exact_jacobian``: see
    :class:`DeflectedMap`.

    ``start``: the Arnoldi start vector, as an integrator state (``Integrator.get_state()`` of
    the same case, e.g. a run's state near the steady one: its deviation from the base, rich in
    the slowest modes, converges in far fewer applications than a random vector). The seeded
    random vector (the default start) is added to it at the same norm: a deviation that lacks a
    symmetry class of modes (an exactly spanwise-symmetric run has no antisymmetric part, and
    the map keeps it so to round-off) would otherwise hide that class from Arnoldi."""
    import pandas as pd
    import scipy.sparse.linalg as spla

    from .modal import FREQ_ZERO
    from .modal import symmetric as _symmetric

    M = DeflectedMap(case, steady, eps=eps, exact_jacobian=exact_jacobian)
    steps = max(1, int(round(horizon / M.dt)))
    op = spla.LinearOperator((M.n, M.n), matvec=lambda x: M.apply(x, steps), dtype=float)
    v0 = np.random.default_rng(seed).standard_normal(M.n)
    dev = None if start is None else M.deviation(start)
    if dev is not None and np.any(dev):
        v0 = dev / np.linalg.norm(dev) + v0 / np.linalg.norm(v0)
    ncv = min(M.n - 1, max(2 * k + 1, 20))
    mu_m, V = spla.eigs(op, k=min(k, M.n - 2), which="LM", v0=v0, ncv=ncv, tol=tol)
    rows, seen = [], []
    for idx in np.argsort(-np.abs(mu_m)):
        v = V[:, idx]
        w = mu_m[idx]
        # one pair per complex-conjugate eigenvalue
        if any(abs(w - np.conj(o)) < 1e-8 * max(abs(w), 1e-300) for o in seen):
            continue
        seen.append(w)
        mu1 = np.vdot(v, M.apply(v, 1)) / np.vdot(v, v)  # one-step Rayleigh quotient: the frequency
        ang = abs(np.angle(mu1))
        freq = ang / M.dt if ang > FREQ_ZERO else 0.0
        rate = float(np.log(abs(w)) / (steps * M.dt)) if w != 0 else -np.inf
        z = M.z_shape(v)
        zr = z.real if np.linalg.norm(z.real) >= np.linalg.norm(z.imag) else z.imag
        rows.append(
            {
                "growth_rate": rate,
                "frequency": float(freq),
                "frequency_cycles": float(freq / (2 * np.pi)),
                "symmetric": _symmetric(zr),
                "real": bool(freq == 0.0),
                "mu": complex(np.exp((rate + 1j * np.sign(np.angle(mu1)) * freq) * M.dt)),
                "abs_mu": float(np.exp(rate * M.dt)),
                "z_fraction": float(np.linalg.norm(M.split(v)["u"][0]) / max(np.linalg.norm(v), 1e-300)),
                "_z": z,
                "_v": v,
            }
        )
    rows.sort(key=lambda r: -r["growth_rate"])
    df = pd.DataFrame([{k_: v for k_, v in r.items() if not k_.startswith("_")} for r in rows])
    u = getattr(steady, "u", np.asarray(steady))
    nc, ns = u.shape[0] - 1, u.shape[1] - 1
    df.attrs.update(
        about="steady",
        z_center=float(u[nc // 2, ns // 2, 2]),
        horizon=steps * M.dt,
        steps=steps,
        n_state=M.n,
        n_applied=M.n_applied,
        n_steps=M.n_steps,
        n_iterations=M.n_iterations,
        dt=M.dt,
    )
    df.attrs["_shapes"] = [r["_z"] for r in rows]  # the modes' z on the nodes, and their
    df.attrs["_vectors"] = [r["_v"] for r in rows]  # state vectors (DeflectedMap coordinates)
    return df
