"""Linear stability of the flat pre-strained state from the discrete one-step map (Arnoldi).

EXPERIMENTAL (issue 12 is open): the map and its in-vacuo spectrum are validated
(tests/test_stability.py); the agreement with the time domain was checked under the former
bilinear panel scheme only (1.5e-4); under the default cubic scheme ARPACK does not converge near
the threshold (FFFF 8 x 8, 0.9 T0*), and a map point costs 2-30x a time-domain probe because the
wake's ring of eigenvalues at |mu| ~ 0.97 crowds the leading ones (benchmarks/STABILITY.md). Use
the time-domain ``stability_map`` scenes for results.

What is linearized
------------------
The time stepper (:class:`solver.stepper.Integrator` with its
:class:`~solver.fluid.lattice.VortexLattice`) is a map Phi from the committed state at t_n to the
committed state at t_{n+1}. About the flat pre-strained state at U = 1 with a saturated wake
(every wake row present, the lumped far ring formed) Phi is time invariant: the wake lines sit at
the same offsets behind the trailing edge at every step (they convect by U dt per step while one
row is shed and one is lumped), so the far-wake coarsening merges the same blocks at every step.
At linear order the z equation decouples from the in-plane motion (solver/linear.py), so the
linear state x is

    x = [ z on the free z nodes at every committed history level of the stepper (u[0..3]),
          Gamma (nc, ns) at every level of the lattice's ring-strength history (the BDF dGamma/dt),
          the committed wake strengths (rows, ns), newest first: the wake's memory ].

The lumped far ring: its length grows with t (it reaches back to the starting vortex), so its
strength, a running length-weighted mean of the rows that leave the explicit wake, changes by
O(dt / t) per step. In the t -> infinity limit it is frozen; it is then an exactly neutral,
decoupled mode (mu = 1) that carries the old history, which is dropped here: the far ring keeps
the base (zero) strength. In a time-domain run its strength is O(1/t) of the history and its
influence at the body (>= wake_length behind it) is small; the agreement tests bound both.

How the map is applied (and why)
--------------------------------
Matrix free, by the ACTUAL nonlinear step: x is scaled to a small amplitude eps (max|x| = EPS),
written into the integrator's and the lattice's committed state (``set_state``), one step is
taken with ``Integrator.step`` at a tight nonlinear tolerance (TOL, the iteration error then lies
at round-off), the new committed state is read back (``get_state``) and divided by eps. The
coupled problem is odd under the reflection z -> -z (Gamma -> -Gamma, the wake in the trailing-edge
plane), so Phi(eps x)/eps = Phi'(0) x + O(eps^2): with EPS = 1e-6 the nonlinear error is ~1e-10
relative; in-plane displacements are O(eps^2) and are discarded. The step therefore contains the
same discretization (membrane, collocation, load transfer, wake layout, coarsening, BDF weights,
dt) as the time stepper BY CONSTRUCTION, and stays exact when any of those changes: nothing of the
discretization is re-implemented here. (The alternative, an exact linear solve with the flat-state
Jacobian of membrane and fluid, would duplicate the lattice's linearization, flat_z_jacobian, and
would silently drift from the time stepper when its discretization changes; its cost per
application is the same order: the wake sum at the collocation points dominates both.)

Eigenvalues: scipy.sparse.linalg.eigs (ARPACK, implicitly restarted Arnoldi) on Phi'(0) for the
eigenvalues of largest modulus. growth rate = log|mu| / dt, angular frequency = |arg mu| / dt.

Cost (benchmarks/STABILITY.md): one application costs one time step, and the spectrum is hostile
to Krylov methods (mu = exp(s dt) crowd near 1; the wake's delay line adds a dense ring of
pseudo-modes at |mu| ~ 0.97-0.98), so Arnoldi needs thousands of applications: at 8 x 8 and
10 x 10 this is 2-30 times the cost of a time-domain probe. The way out (not built) is a shift-
invert about mu = 1 whose inner solve uses the delay structure (history levels and wake rows are
shifted copies, so the solve reduces to (z_0, Gamma_0)).
"""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import scipy.sparse.linalg as spla

from .case import Case

#: amplitude (max |x|) at which the nonlinear step is applied
EPS = 1e-6
#: nonlinear tolerance of the linearization's steps (case.tol is the time stepper's)
TOL = 1e-12
#: a frequency below this times 1/dt (|arg mu| < FREQ_ZERO) counts as zero (a real eigenvalue)
FREQ_ZERO = 1e-9


class StepMap:
    """The linearized one-step map of ``case`` about the flat state at U = 1, matrix free.

    ``apply(x)`` returns Phi'(0) x; ``n`` is the state dimension; ``split(x)`` names the parts.
    """

    def __init__(self, case: Case, eps: float = EPS, tol: float = TOL):
        from .fluid.lattice import VortexLattice
        from .membrane import Membrane
        from .stepper import Integrator

        if case.membrane != "dynamic":
            raise ValueError("stability needs membrane='dynamic'")
        # the flat state at U = 1: an impulsive free stream (symmetric IC) after the start; only
        # the numerics matter (the IC never enters: the state is written directly)
        c = dataclasses.replace(case, ic="symmetric", tol=tol, max_iter=max(case.max_iter, 60),
                                stop="t_end")
        self.case, self.eps = c, float(eps)
        self.dt = c.dt
        self.mem = Membrane.from_case(c)
        fluid = None if c.fluid == "none" else VortexLattice.from_case(c, U0=None)
        self.integ = I = Integrator(c, self.mem, fluid)
        self.free_z = I.free_z  # node indices (flattened) with free z
        self.zdof = I.z_dofs[I.free_z]
        self.nz = self.free_z.size
        self.shape_nodes = (c.n_chord + 1, c.n_span + 1)
        # saturate the wake with zero strength: at U = 1 each commit sheds a row and lumps the
        # oldest; use the lattice's own commit (no flow evaluation needed: Gamma = 0)
        t = 0.0
        n_sat = 0
        if fluid is not None:
            rows = []
            n_sat = int(math.ceil(c.wake_length / c.dt)) + 4
            zero = np.zeros((c.n_chord, c.n_span))
            for _ in range(n_sat):
                t += c.dt
                ev = SimpleNamespace(t=t, U=1.0, gamma=zero, distance=fluid._distance(t, 1.0))
                fluid.commit(ev, t, 1.0)
                rows.append(fluid.n_wake_rows)
            if rows[-1] != rows[-2]:
                raise RuntimeError("wake did not saturate")
        I.u = [np.zeros(I.mask.size) for _ in range(len(I.u))]
        I.ts = [t - k * c.dt for k in range(len(I.ts))]
        I.n = max(n_sat, len(I.ts) + 1)
        I.last_iters = 0
        I.dt_cur = c.dt
        self.template = I.get_state()
        st = self.template
        self.n_u = len(st["u"])
        parts = [("z", (self.n_u, self.nz))]
        if fluid is not None:
            fs = st["fluid"]
            self.n_g = len(fs["hist_gamma"])
            self.wake_rows = fs["wake_gamma"].shape[0]
            parts += [("gamma", (self.n_g, c.n_chord, c.n_span)),
                      ("wake", (self.wake_rows, c.n_span))]
        self.parts = parts
        self.sizes = [int(np.prod(s)) for _, s in parts]
        self.n = int(sum(self.sizes))
        self.n_applied = 0
        self._factor = None
        self._lu = None

    # ----- state vector <-> integrator state ----------------------------------------------------
    def split(self, x) -> dict:
        out, k = {}, 0
        for (name, shape), size in zip(self.parts, self.sizes):
            out[name] = np.asarray(x[k:k + size]).reshape(shape)
            k += size
        return out

    def _write(self, x: np.ndarray) -> None:
        p = self.split(x)
        st = {k: v for k, v in self.template.items()}
        u = np.zeros_like(st["u"])
        u[:, self.zdof] = p["z"]
        st["u"] = u
        if "fluid" in st:
            fs = dict(st["fluid"])
            fs["hist_gamma"] = p["gamma"].copy()
            fs["wake_gamma"] = p["wake"].copy()
            fs["far_gamma"] = np.zeros_like(fs["far_gamma"])  # the far ring: see module doc
            st["fluid"] = fs
        I = self.integ
        I.set_state(st)
        # reuse the quasi-Newton LU and the lattice's carried LU across applications (the state
        # is always the flat one to O(eps)); both only precondition iterations that converge to TOL
        I.factor = self._factor
        if I.fluid is not None and self._lu is not None:
            I.fluid._lu = self._lu

    def _read(self) -> np.ndarray:
        I = self.integ
        st = I.get_state()
        out = [st["u"][:, self.zdof].ravel()]
        if I.fluid is not None:
            fs = st["fluid"]
            wg = fs["wake_gamma"]
            if wg.shape[0] != self.wake_rows:
                raise RuntimeError("the wake is not saturated: rows changed in one step")
            out += [np.asarray(fs["hist_gamma"]).ravel(), wg.ravel()]
        return np.concatenate(out)

    def apply(self, x) -> np.ndarray:
        """Phi'(0) x (real x; a complex x is applied to its real and imaginary parts)."""
        x = np.asarray(x)
        if np.iscomplexobj(x):
            return self.apply(x.real) + 1j * self.apply(x.imag)
        m = np.max(np.abs(x))
        if m == 0:
            return np.zeros(self.n)
        s = self.eps / m
        self._write(s * x)
        I = self.integ
        I.step()
        if I.dt_cur != self.dt or I.rejections:
            raise RuntimeError(f"the linearization's step was rejected: {I.rejections}")
        self._factor = I.factor
        if I.fluid is not None:
            self._lu = getattr(I.fluid, "_lu", None)
        self.n_applied += 1
        return self._read() / s

    def operator(self) -> spla.LinearOperator:
        return spla.LinearOperator((self.n, self.n), matvec=self.apply, dtype=float)

    def matrix(self) -> np.ndarray:
        """The dense map (n applications: small lattices only, for checks)."""
        E = np.eye(self.n)
        return np.column_stack([self.apply(E[:, k]) for k in range(self.n)])

    # ----- modes --------------------------------------------------------------------------------
    def eigs(self, k: int = 6, tol: float = 1e-7, ncv: int | None = None, v0=None,
             maxiter: int = 2000):
        """The k eigenvalues of largest |mu| and their eigenvectors (columns). ``maxiter``:
        ARPACK restarts (raises ArpackNoConvergence beyond)."""
        n = self.n
        k = min(k, n - 2)
        if n <= 400 or k >= n - 2:
            mu, V = np.linalg.eig(self.matrix())
            order = np.argsort(-np.abs(mu))[:k]
            return mu[order], V[:, order]
        if ncv is None:
            ncv = min(n - 1, max(2 * k + 2, 20))
        if v0 is None:
            rng = np.random.default_rng(0)
            v0 = rng.standard_normal(n)
        mu, V = spla.eigs(self.operator(), k=k, which="LM", tol=tol, ncv=ncv, v0=v0,
                          maxiter=maxiter)
        order = np.argsort(-np.abs(mu))
        return mu[order], V[:, order]

    def z_shape(self, v) -> np.ndarray:
        """The mode's z on the whole node lattice (latest level; fixed nodes 0), normalized to
        max |z| = 1 with the largest component real and positive."""
        z = np.zeros(self.shape_nodes[0] * self.shape_nodes[1], dtype=complex)
        z[self.free_z] = self.split(v)["z"][0]
        a = z[np.argmax(np.abs(z))]
        if a != 0:
            z = z / a
        return z.reshape(self.shape_nodes)


def _symmetric(z: np.ndarray) -> bool:
    """Spanwise symmetry of a mode shape z(alpha1, alpha2): z(a2) = z(-a2) rather than -z(-a2)."""
    f = z[:, ::-1]
    return bool(np.linalg.norm(z - f) <= np.linalg.norm(z + f))


def _compute(case: Case, k: int):
    m = StepMap(case)
    # ask for a few more than k: complex pairs come together and the last one may be split
    kk = k + 2
    mu, V = m.eigs(kk)
    return m, mu, V


def _rows(m: StepMap, mu, V):
    dt = m.dt
    rows = []
    for idx in range(mu.size):
        w = mu[idx]
        z = m.z_shape(V[:, idx])
        ang = abs(np.angle(w))
        freq = ang / dt if ang > FREQ_ZERO else 0.0
        rows.append({
            "mu": complex(w),
            "abs_mu": float(abs(w)),
            "growth_rate": float(np.log(abs(w)) / dt) if w != 0 else -np.inf,
            "frequency": float(freq),
            "frequency_cycles": float(freq / (2 * np.pi)),
            "real": bool(freq == 0.0),
            "symmetric": _symmetric(z.real if np.linalg.norm(z.real) >= np.linalg.norm(z.imag)
                                    else z.imag),
            "z_fraction": float(np.linalg.norm(m.split(V[:, idx])["z"][0])
                                / max(np.linalg.norm(V[:, idx]), 1e-300)),
            "_z": z,
        })
    return rows


def _dedupe(rows):
    """One row per complex-conjugate pair (the one with arg mu >= 0)."""
    out = []
    for r in rows:
        if np.imag(r["mu"]) < 0 and any(abs(q["mu"] - np.conj(r["mu"])) <= 1e-8 * max(abs(r["mu"]), 1e-300)
                                        for q in rows):
            continue
        out.append(r)
    return out


def modes(case: Case, k: int = 6):
    """The k leading modes of the flat state of ``case`` (one row per real eigenvalue or per
    complex-conjugate pair), as a pandas DataFrame sorted by growth rate (descending).

    Columns: growth_rate (1/time), frequency (angular, >= 0), frequency_cycles (cycles per unit
    time, as in the outcome tables), symmetric (spanwise symmetry of the mode shape), real,
    mu (the map's eigenvalue), abs_mu, z_fraction (share of the eigenvector on the latest z).
    ``attrs``: dt, n_state, n_applied (map applications).
    """
    import pandas as pd

    m, mu, V = _compute(case, k)
    rows = _dedupe(_rows(m, mu, V))
    rows.sort(key=lambda r: -r["growth_rate"])
    df = pd.DataFrame([{k_: v for k_, v in r.items() if not k_.startswith("_")} for r in rows[:k]])
    df.attrs.update(dt=m.dt, n_state=m.n, n_applied=m.n_applied)
    return df


def mode_shapes(case: Case, k: int = 6):
    """The k leading modes' z on the nodes: an xarray Dataset with dims (mode, i, j), coords
    alpha1, alpha2 and per mode growth_rate, frequency, symmetric; variables z_real, z_imag
    (normalized to max |z| = 1, the largest component real)."""
    import xarray as xr

    m, mu, V = _compute(case, k)
    rows = _dedupe(_rows(m, mu, V))
    rows.sort(key=lambda r: -r["growth_rate"])
    rows = rows[:k]
    Z = np.array([r["_z"] for r in rows])
    mem = m.mem
    return xr.Dataset(
        {"z_real": (("mode", "i", "j"), Z.real), "z_imag": (("mode", "i", "j"), Z.imag)},
        coords={"mode": np.arange(len(rows)), "alpha1": ("i", mem.alpha1),
                "alpha2": ("j", mem.alpha2),
                "growth_rate": ("mode", [r["growth_rate"] for r in rows]),
                "frequency": ("mode", [r["frequency"] for r in rows]),
                "symmetric": ("mode", [r["symmetric"] for r in rows])},
        attrs={"dt": m.dt, "case": str(case.to_dict(drop_defaults=True))})


def point_type(df) -> str:
    """Instability type of one parameter point from its modes table: stable (no mode grows),
    divergence (only real modes grow), flutter (only oscillatory modes grow) or
    flutter_divergence (both kinds grow)."""
    un = df[df.growth_rate > 0]
    if un.empty:
        return "stable"
    real = bool(un.real.any())
    osc = bool((~un.real).any())
    return "flutter_divergence" if real and osc else ("divergence" if real else "flutter")


def leading(case: Case, k: int = 4) -> dict:
    """Growth rate, frequency, symmetry of the leading mode and the point's type."""
    df = modes(case, k)
    top = df.iloc[0]
    return {"growth_rate": float(top.growth_rate), "frequency": float(top.frequency),
            "symmetric": bool(top.symmetric), "real": bool(top.real), "type": point_type(df)}


def _with(case: Case, axis: str, value: float) -> Case:
    kw = {axis: float(value)}
    if axis == "T0":
        kw.update(T0c=None, T0s=None)
    return dataclasses.replace(case, **kw)


def boundary(case: Case, axis: str = "T0", bracket=(0.05, 1.0), k: int = 4, xtol: float = 1e-6,
             log: bool = True) -> dict:
    """The critical value of ``axis`` where the leading growth rate crosses zero (brentq on the
    leading growth rate; in log10 of the value with ``log``), the type of the crossing mode
    (divergence: real, flutter: oscillatory) and the point type just on the unstable side
    (divergence / flutter / flutter_divergence), its frequency and symmetry."""
    from scipy.optimize import brentq

    cache = {}

    def lead(s):
        v = 10.0**s if log else s
        if s not in cache:
            cache[s] = leading(_with(case, axis, v), k)
        return cache[s]

    lo, hi = (math.log10(b) for b in bracket) if log else bracket
    g_lo, g_hi = lead(lo)["growth_rate"], lead(hi)["growth_rate"]
    if g_lo * g_hi > 0:
        raise ValueError(f"leading growth rate has the same sign at both ends of {bracket}: "
                         f"{g_lo:.4g}, {g_hi:.4g}")
    s = brentq(lambda s: lead(s)["growth_rate"], lo, hi, xtol=xtol)
    at = lead(s)
    unstable_side = lo if g_lo > 0 else hi
    d = 1e-3 * (unstable_side - s) / max(abs(unstable_side - s), 1e-300)
    side = lead(s + d)
    return {"axis": axis, "critical": 10.0**s if log else s, "growth_rate": at["growth_rate"],
            "frequency": at["frequency"], "crossing": "divergence" if at["real"] else "flutter",
            "type": side["type"], "symmetric": at["symmetric"], "evaluations": len(cache)}
