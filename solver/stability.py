"""Linear stability of the flat pre-strained state: eigenvalues of the time stepper's one-step map.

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

An eigenvalue mu of Phi is a mode exp(s t) of the discrete linear dynamics, s = log(mu) / dt:
growth rate Re s = log|mu| / dt, angular frequency |arg mu| / dt. Because the map IS the time
stepper's (same discretization, same dt), a sigma = 1e-5 time-domain run grows at exactly the
leading rate once the other modes have decayed (tests/test_stability.py; studies/stability-engine-validation/README.md).

The lumped far ring: its length grows with t (it reaches back to the starting vortex), so its
strength, a running length-weighted mean of the rows that leave the explicit wake, changes by
O(dt / t) per step. In the t -> infinity limit it is frozen; it is then an exactly neutral,
decoupled mode (mu = 1) that carries the old history, which is dropped here: the far ring keeps
the base (zero) strength. In a time-domain run its strength is O(1/t) of the history and its
influence at the body (>= wake_length behind it) is small; the agreement tests bound both.

Two implementations of the same map
-----------------------------------
* :class:`StepMap` (the reference): matrix free, by the ACTUAL nonlinear step. x is scaled to a
  small amplitude (max|x| = EPS), written into the integrator's and the lattice's committed state,
  one step is taken with ``Integrator.step`` at a tight nonlinear tolerance (TOL), the new state
  is read back and divided by the amplitude. The problem is odd under z -> -z (Gamma -> -Gamma),
  so the amplitude error is O(EPS^2) (~1e-10 relative). Nothing of the discretization is
  re-implemented, so it is exact by construction, but one application costs one time step.
* :class:`LinearStep` (the engine): the same map assembled from the flat-state operators of the
  membrane and the lattice (the lattice's own matrices and wake kernel), so that one application
  costs one wake evaluation and one dense triangular solve. It agrees with StepMap to round-off
  (tests), which is what makes it the time stepper's linearization and not a second model.

Eigenvalues (:func:`modes`, :func:`point`)
------------------------------------------
The map's spectrum is hostile to Krylov methods on Phi itself: mu = exp(s dt) crowd near 1 (rates
differing by 0.1 differ in |mu| by 0.5 % at dt = 0.05), and the wake's delay line adds rings of
pseudo-modes at |mu| ~ 0.94-0.98 (rates -0.4 .. -1.2, wake-dominated: z_fraction ~ 1e-5). So the
engine uses shift-invert: Arnoldi (ARPACK, scipy.sparse.linalg.eigs) on (Phi - sigma I)^-1
finds the k eigenvalues nearest sigma = exp((shift + i c) dt), i.e. to first order in dt the
modes in a disk about s = shift + i c of the complex s plane (s = log(mu)/dt). The solve with
Phi - sigma I reduces by the map's delay structure to one dense system of dimension nz + N (see
LinearStep), factored once per sigma. Disks are placed along Re s = ``shift`` (default 0.5) at
c = 0, c1, c2, ... (k doubled up to K_MAX while a disk is too small to reach the neutral line)
until their union covers the strip 0 <= Re s <= shift, 0 <= Im s <= ``max_frequency`` (default
4): every growing mode of lower frequency (and growth rate <= shift) is then in the table, whose
attrs state how far the cover reached (``complete_below_frequency``; a crowded spectrum, e.g. of
heavy membranes, can stop it short, and the value says so). A point's type needs only that strip
and one more disk about s = FAR_SHIFT = 3 on the real axis, for strongly growing modes beyond it.
"""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .case import Case
from .modal import FREQ_ZERO, map_case
from .modal import symmetric as _symmetric

#: amplitude (max |x|) at which StepMap applies the nonlinear step
EPS = 1e-6
#: nonlinear tolerance of StepMap's steps (case.tol is the time stepper's)
TOL = 1e-12
#: default shift of the shift-invert, a growth rate (1 / time unit): right of the modes sought
SHIFT = 0.5
#: eigenvalues the Arnoldi iteration first converges per shift (nearest the shift); doubled,
#: up to K_MAX, while the disk they fill is too small to reach the neutral line
K_EIGS = 16
K_MAX = 64
#: a disk must reach this multiple of ``shift`` (radius in the s plane) to extend the search
R_MIN = 1.25
#: default frequency up to which every growing mode is found (angular, 1 / time unit)
MAX_FREQUENCY = 4.0
#: a last disk about this growth rate (real) catches strongly growing modes beyond the strip
FAR_SHIFT = 3.0
K_FAR = 8
#: Arnoldi basis of the far disk: its nearest eigenvalues are many near-neutral modes at about
#: the same distance, so a small basis converges slowly
NCV_FAR = 64
#: search the spanwise-symmetric and -antisymmetric modes apart (LinearStep.fold): the lattice and
#: both BCs are symmetric under alpha2 -> -alpha2, so the map is block diagonal in the two
#: parities; each block has half the dimension and half the modes (studies/stability-engine-validation/README.md)
SPLIT_PARITY = True
#: ARPACK tolerance of the far disk (|d mu| <= tol |mu - sigma|: ~3e-5 in s); only its modes
#: outside the strip's disks (computed at 1e-7) enter the table
FAR_TOL = 1e-5


def _dense_mv(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A @ x for a real dense A and a real or complex x (a complex x as two real columns: numpy
    would otherwise copy A to complex at every product)."""
    if not np.iscomplexobj(x):
        return A @ x
    y = A @ np.ascontiguousarray(x).view(float).reshape(-1, 2)
    return y[:, 0] + 1j * y[:, 1]


def _parity(mirror: np.ndarray, sign: int):
    """(reps, E) of an index involution ``mirror``: the representatives k < mirror[k] (and the
    self-mirror k for sign +1), increasing, and the sparse expansion E (n x reps.size) with
    E[k, c] = 1 and E[mirror[k], c] = sign for the representative k of column c."""
    k = np.arange(mirror.size)
    reps = k[(k < mirror) | ((k == mirror) & (sign > 0))]
    pair = mirror[reps] != reps
    cols = np.arange(reps.size)
    rows = np.concatenate([reps, mirror[reps][pair]])
    vals = np.concatenate([np.ones(reps.size), np.full(int(pair.sum()), float(sign))])
    E = sp.csr_matrix((vals, (rows, np.concatenate([cols, cols[pair]]))), shape=(mirror.size, reps.size))
    return reps, E


def _fluid_key(case: Case) -> Case:
    """The case with its membrane parameters normalized: equal keys share flow operators."""
    return dataclasses.replace(
        case,
        R1=1.0,
        R3=1.0,
        T0=1.0,
        T0c=None,
        T0s=None,
        nu=0.0,
        bending=0.0,
        strain="green_lagrange",
        ic="symmetric",
        sigma=1e-5,
        t_end=1.0,
        stop="t_end",
        stop_growth=100.0,
        output_every=1,
        tol=1e-6,
        max_iter=40,
        predictor_order=2,
    )


class _MapState:
    """The state layout shared by StepMap and LinearStep: ``parts`` (name, shape), ``sizes``,
    ``n``, ``free_z``, ``shape_nodes``; subclasses define ``apply``."""

    def split(self, x) -> dict:
        out, k = {}, 0
        for (name, shape), size in zip(self.parts, self.sizes):
            out[name] = np.asarray(x[k : k + size]).reshape(shape)
            k += size
        return out

    def matrix(self) -> np.ndarray:
        """The dense map (n applications: small lattices only, for checks)."""
        E = np.eye(self.n)
        return np.column_stack([self.apply(E[:, k]) for k in range(self.n)])

    def z_shape(self, v) -> np.ndarray:
        """The mode's z on the whole node lattice (latest level; fixed nodes 0), normalized to
        max |z| = 1 with the largest component real and positive."""
        z = np.zeros(self.shape_nodes[0] * self.shape_nodes[1], dtype=complex)
        z[self.free_z] = self.split(v)["z"][0]
        a = z[np.argmax(np.abs(z))]
        if a != 0:
            z = z / a
        return z.reshape(self.shape_nodes)


class StepMap(_MapState):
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
        # the numerics matter (the IC never enters: the state is written directly). The map's
        # state is the BDF's four levels: the order-2 predictor keeps no more (at TOL the
        # converged step does not depend on where the iteration started)
        c = map_case(case, tol)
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
        I.at_rest(np.zeros(I.mask.size), t, n=max(n_sat, len(I.ts) + 1))
        self.template = I.get_state()
        st = self.template
        self.n_u = len(st["u"])
        parts = [("z", (self.n_u, self.nz))]
        if fluid is not None:
            fs = st["fluid"]
            self.n_g = len(fs["hist_gamma"])
            self.wake_rows = fs["wake_gamma"].shape[0]
            parts += [("gamma", (self.n_g, c.n_chord, c.n_span)), ("wake", (self.wake_rows, c.n_span))]
        self.parts = parts
        self.sizes = [int(np.prod(s)) for _, s in parts]
        self.n = int(sum(self.sizes))
        self.n_applied = 0
        self._factor = None
        self._lu = None

    # ----- state vector <-> integrator state ----------------------------------------------------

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


class LinearStep(_MapState):
    """The linearized one-step map of ``case`` about the flat state, ASSEMBLED from the flat-state
    operators of the membrane and the lattice (the fast engine; :class:`StepMap` is its
    independent check: the two agree to round-off, tests/test_stability.py).

    State layout and meaning exactly as :class:`StepMap` (``split``, ``n``). At linear order about
    r = flat, Gamma = 0, U = 1, equal steps dt, the step's residual in the new level (Z', G')
    given the history (Z0, Z1, Z2; G0, G1; wake rows W) is, on the free z nodes and the N panels
    (p = i ns + j):

        membrane: m (a0 Z' + a1 Z0 + a2 Z1 + a3 Z2) + K Z' - Pa (gdot + Dc G') = 0,
        flow:     A0 G' - G1 Z' - S (b0 Z' + b1 Z0 + b2 Z1) + w(W) = 0,

    with a = (2, -5, 4, -1)/dt^2 (the stepper's r_tt), b = (3, -4, 1)/(2 dt) (BDF2 node velocity
    and dGamma/dt, gdot = b0 G' + b1 G0 + b2 G1), m = R1 x lumped nodal area, K the z-z block of
    the membrane stiffness at the flat pre-strained state (T0c L_c + T0s L_s), A0 the flat body
    influence (n = e_z; the implicit Kutta ring, U dt/2 long, folded into the trailing-edge
    column), S and G1 the stencil's node -> collocation value and d/dalpha1 operators (n_x =
    -d1 z), Pa the load distribution times the panel areas (split_ring: the rings' areas,
    Stencil.ring; times lattice.te_matrix with pressure "te_zero"), Dc the chordwise
    difference of the pressure formula over dc (q1 = U = 1 at the flat state; the spanwise and the normal-turning
    terms are of second order since [p] = 0 there), and w(W) the z velocity at the collocation
    points of the committed wake rows W, by the lattice's own wake layout and kernel
    (:meth:`~solver.fluid.lattice.VortexLattice.wake_layout`, ``wake_velocity``: midpoint lines,
    far-wake coarsening, the lumped far ring at zero strength as in StepMap). Sign of [p] and
    normal as in :mod:`solver.fluid.lattice` (+z normal, [p] = p_+ - p_-, load -[p] n).

    Shift-invert: (Phi - sigma I) x = b has the delay structure of the map (history levels and
    wake rows are shifted copies), so every part of x follows from (Z0, G0) by a recursion and
    the solve reduces to one dense system T(sigma) (Z0, G0) = rhs(b) of dimension nz + N; the
    wake enters T(sigma) as B(sigma) = sum_k sigma^-k w(row k) (ns wake products per sigma).
    An eigenvalue mu of the map is a zero of det T(mu).

    ``flow``: a LinearStep of a case that differs only in membrane parameters (R1, T0, nu, R3,
    strain): its flow operators (and B(sigma)) are reused (a boundary search varies T0 or R1).
    """

    def __init__(self, case: Case, flow: LinearStep | None = None):
        from .membrane import Membrane

        if flow is not None and _fluid_key(flow.case) == _fluid_key(case):
            self.__dict__.update(flow._flow)
        else:
            self._build_flow(case)
        self._flow = {k: v for k, v in self.__dict__.items() if k != "_flow"}
        self.case = case
        self.dt = dt = case.dt
        self.wa = np.array([2.0, -5.0, 4.0, -1.0]) / dt**2
        self.wv = np.array([3.0, -4.0, 1.0]) / (2.0 * dt)
        mem = Membrane.from_case(case)
        self.mem = mem
        self.m = case.R1 * np.repeat(mem.lumped_area.reshape(-1), 3)[self.zdof]
        self.K = mem.stiffness(mem.reference())[self.zdof][:, self.zdof].tocsr()
        self._J0 = None
        self.n_solves = 0

    def _build_flow(self, case: Case) -> None:
        from .fluid.geometry import panel_geometry

        sm = StepMap(case)  # the layout and the saturated lattice
        I = sm.integ
        self.free_z, self.zdof, self.nz = sm.free_z, sm.zdof, sm.nz
        self.parts, self.sizes, self.n = sm.parts, sm.sizes, sm.n
        self.shape_nodes = sm.shape_nodes
        self.fluid = fl = I.fluid
        self._B = {}
        self._fold_flow = {}  # parity -> the folded flow operators (shared along a line)
        if fl is None:
            return
        nc, ns = case.n_chord, case.n_span
        N, Nn = nc * ns, (nc + 1) * (ns + 1)
        self.N, self.nc, self.ns = N, nc, ns
        self.r = I.ref
        geo = panel_geometry(self.r, fl.h1, fl.h2, fl.stencil)
        # the wake as the step's evaluate sees it at U = 1 from the saturated committed state
        self.D = fl._distance(I.ts[0] + case.dt, 1.0)
        self.wake_rows = sm.wake_rows
        self._far_rows = fl.wake(self.D)[1].shape[0] - sm.wake_rows  # the far ring (0 or 1)
        offsets, _, newest = fl.wake_layout(self.D)
        self.pts = geo.collocation.reshape(N, 3)
        # z velocity per unit strength of each (coarsened) wake ring at the collocation points:
        # the lattice's wake_velocity as a matrix (one kernel call instead of one per solve)
        from .fluid import biot_savart as bs

        self.Wz = np.ascontiguousarray(
            bs.lattice_influence(self.pts, fl._wake_nodes(self.r, offsets), fl.core)[..., 2].reshape(N, -1)
        )
        self.A0 = np.ascontiguousarray(fl.body_influence(geo, newest)[..., 2].reshape(N, N))
        # the layout's ring strengths as a matrix on the committed rows (far ring last), applied
        # to ns unit rows at a time (the layout treats every strip alike)
        n_rows = sm.wake_rows + self._far_rows
        cols = []
        for k0 in range(0, n_rows, ns):
            E = np.zeros((n_rows, ns))
            for j in range(min(ns, n_rows - k0)):
                E[k0 + j, j] = 1.0
            R = fl.wake_layout(self.D, E)[1]
            cols += [R[:, j] for j in range(min(ns, n_rows - k0))]
        self.Cw = np.column_stack(cols)

        S, G1 = fl.colloc_operators(np.eye(Nn).reshape(nc + 1, ns + 1, Nn))
        self.S, self.G1 = (sp.csr_matrix(M[:, self.free_z]) for M in (S, G1))
        P = fl.stencil.matrix("distribute")
        # the unsteady and spanwise parts on the ring's area (split_ring: Stencil.ring)
        area_u = (geo.area * fl.stencil.ring[:, None]).reshape(N)
        self.Pa = (P[self.free_z] @ sp.diags(area_u)).tocsr()
        if fl.pressure == "te_zero":  # [p] minus its trailing-edge value (Case.pressure)
            from .fluid.lattice import te_matrix

            self.Pa = (self.Pa @ te_matrix(nc, ns, fl.scheme)).tocsr()
        # the convective part's distribution (split_te: from the bound vortices)
        self.Pc = self.Pa
        if fl.stencil.split:
            PB = fl.stencil.matrix("distribute_bound")
            self.Pc = (PB[self.free_z] @ sp.diags(geo.area.reshape(N))).tocsr()
        D1 = sp.kron(sp.eye(nc) - sp.eye(nc, k=-1), sp.eye(ns))
        self.Dc = (sp.diags(1.0 / geo.dc.reshape(N)) @ D1).tocsr()
        self.te = np.arange((nc - 1) * ns, N)  # the trailing-edge panels
        # where the explicit wake ends behind x_TE + h1/4 (the far ring beyond has zero strength):
        # the steady limit of this map is a steady wake of this length (linear.divergence_threshold)
        self.wake_extent = float(offsets[-1 - self._far_rows])

    # ----- the linear step ----------------------------------------------------------------------
    def wake_w(self, W: np.ndarray) -> np.ndarray:
        """z velocity (N,) at the collocation points of the committed wake rows W (rows, ns):
        the lattice's wake layout (midpoint lines, coarsening: linear in W and the same for
        every strip, so a matrix ``Cw`` on the rows) and the rings' influence matrix ``Wz``
        (the kernel of ``VortexLattice.wake_velocity``, per ring)."""
        rings = self.Cw[:, : W.shape[0]] @ W  # the far ring (last column of Cw) at zero strength
        return _dense_mv(self.Wz, rings.ravel())

    def residual(self, Zp, Z0, Z1, Z2, Gp=None, G0=None, G1=None, W=None) -> np.ndarray:
        """The step's linear residual (membrane rows on the free z nodes, then the N flow rows)."""
        a, b = self.wa, self.wv
        rm = self.m * (a[0] * Zp + a[1] * Z0 + a[2] * Z1 + a[3] * Z2) + self.K @ Zp
        if self.fluid is None:
            return rm
        rm = rm - self.Pa @ (b[0] * Gp + b[1] * G0 + b[2] * G1) - self.Pc @ (self.Dc @ Gp)
        rf = (
            _dense_mv(self.A0, Gp)
            - self.G1 @ Zp
            - self.S @ (b[0] * Zp + b[1] * Z0 + b[2] * Z1)
            + self.wake_w(W)
        )
        return np.concatenate([rm, rf])

    def _blocks(self, sigma=None):
        """(Mzz, Mzg, Mgz, Mgg) of T(sigma): the sparse z-z, z-flow and flow-z blocks and the
        dense flow-flow block (the three flow blocks None in vacuo); ``sigma=None``: those of
        the plain step's J0 (no wake term)."""
        a, b = self.wa, self.wv
        if sigma is None:
            ck, ca, cb = 1.0, a[0], b[0]
        else:
            ck, ca, cb = self._coefficients(sigma)
        dtype = complex if np.iscomplexobj(sigma) else float
        Mzz = (ck * self.K + sp.diags(ca * self.m)).astype(dtype).tocsc()
        if self.fluid is None:
            return Mzz, None, None, None
        Mzg = (-(cb * self.Pa + ck * (self.Pc @ self.Dc))).astype(dtype).tocsr()
        Mgz = (-ck * self.G1 - cb * self.S).astype(dtype).tocsr()
        Mgg = (ck * self.A0).astype(dtype)
        if sigma is not None:
            Mgg[:, self.te] += self.B(sigma)
        return Mzz, Mzg, Mgz, Mgg

    def T(self, sigma=None) -> np.ndarray:
        """The reduced matrix T(sigma) of (Z0, G0) (see the class doc), dense; ``sigma=None``: the
        new level's matrix J0 of the plain step (the limit T(sigma)/sigma, sigma -> infinity)."""
        Mzz, Mzg, Mgz, Mgg = self._blocks(sigma)
        if Mzg is None:
            return Mzz.toarray()
        return np.block([[Mzz.toarray(), Mzg.toarray()], [Mgz.toarray(), Mgg]])

    def B(self, sigma) -> np.ndarray:
        """B(sigma) (N, ns): the wake's response to the trailing-edge strengths of a mode mu =
        sigma, rows W_k = sigma^-k Gamma_TE (k = 0 .. rows-1)."""
        key = complex(sigma)
        if key not in self._B:
            powers = sigma ** -np.arange(self.wake_rows, dtype=float)
            c = self.Cw[:, : self.wake_rows] @ powers  # the rings' strengths per unit Gamma_TE
            self._B[key] = np.einsum("prj,r->pj", self.Wz.reshape(self.N, -1, self.ns), c)
        return self._B[key]

    def _levels(self, x):
        p = self.split(x)
        Z = p["z"]
        if self.fluid is None:
            return Z, None, None
        return Z, p["gamma"].reshape(len(p["gamma"]), self.N), p["wake"]

    def _pack(self, Z, G=None, W=None) -> np.ndarray:
        out = [np.asarray(Z).ravel()]
        if self.fluid is not None:
            out += [np.asarray(G).ravel(), np.asarray(W).ravel()]
        return np.concatenate(out)

    def apply(self, x) -> np.ndarray:
        """Phi x: one linear step from the state x."""
        if self._J0 is None:
            self._J0 = sla.lu_factor(self.T(None), check_finite=False)
        Z, G, W = self._levels(x)
        nz = self.nz
        z0 = np.zeros(nz)
        if self.fluid is None:
            h = self.residual(z0, Z[0], Z[1], Z[2])
        else:
            h = self.residual(z0, Z[0], Z[1], Z[2], np.zeros(self.N), G[0], G[1], W)
        y = -sla.lu_solve(self._J0, h, check_finite=False)
        Zn = np.vstack([y[:nz], Z[:-1]])
        if self.fluid is None:
            return self._pack(Zn)
        Gp = y[nz:]
        return self._pack(Zn, np.vstack([Gp, G[:-1]]), np.vstack([Gp[self.te], W[:-1]]))

    def _coefficients(self, s):
        """(ck, ca, cb): the weights of the stiffness, the mass and the BDF velocity in T(s)."""
        a, b = self.wa, self.wv
        return s, a[0] * s + a[1] + a[2] / s + a[3] / s**2, b[0] * s + b[1] + b[2] / s

    def factor(self, sigma):
        """A solver of T(sigma) y = r (the function y = f(r)), by the block structure of T: the
        z-z block (stiffness and lumped mass, sparse) is factored sparse and eliminated, which
        leaves the dense N x N Schur complement of the flow (the result equals a dense solve of
        T to round-off; tests)."""
        Mzz, Mzg, Mgz, Sg = self._blocks(sigma)
        zz = spla.splu(Mzz)
        if self.fluid is None:
            return zz.solve
        nz = self.nz
        Sg -= Mgz @ zz.solve(Mzg.toarray())
        lu = sla.lu_factor(Sg, check_finite=False)

        def solve(r):
            rz, rg = r[:nz], r[nz:]
            g = sla.lu_solve(lu, rg - Mgz @ zz.solve(rz), check_finite=False)
            return np.concatenate([zz.solve(rz - Mzg @ g), g])

        return solve

    def shift_invert(self, sigma) -> spla.LinearOperator:
        """(Phi - sigma I)^-1 as a LinearOperator (real or complex sigma), by the reduced solve."""
        dtype = complex if np.imag(sigma) != 0 else float
        s = complex(sigma) if dtype is complex else float(np.real(sigma))
        solve_T = self.factor(s)
        nz = self.nz
        if self.fluid is not None:
            rows = self.wake_rows
            # the wake recursion W_k = (W_{k-1} - b_k) / s in closed form:
            # W_k = s^-k (W_0 - sum_{j=1..k} s^(j-1) b_j)
            # (error ~ eps / (|s| - 1) relative; the powers stay far from overflow unless the
            # wake is very long and the shift far from the unit circle: then the plain loop)
            closed = rows * abs(math.log(abs(s))) < 600.0
            up = s ** np.arange(rows - 1, dtype=float)[:, None]
            down = s ** -np.arange(rows, dtype=float)[:, None]

        def solve(b):
            b = np.asarray(b).ravel().astype(dtype, copy=False)
            bZ, bG, bW = self._levels(b)
            # the parts of x that do not depend on the unknowns (Z0, G0), which enter the
            # residual only through the weighted sums (0.0 there)
            Z1c = -bZ[1] / s
            Z2c = (Z1c - bZ[2]) / s
            if self.fluid is None:
                rc = self.residual(bZ[0], 0.0, Z1c, Z2c)
            else:
                Wc = np.empty_like(bW)
                Wc[0] = (bG[0][self.te] - bW[0]) / s
                if closed:
                    Wc[1:] = down[1:] * (Wc[0] - np.cumsum(up * bW[1:], axis=0))
                else:
                    for k in range(1, Wc.shape[0]):
                        Wc[k] = (Wc[k - 1] - bW[k]) / s
                rc = self.residual(bZ[0], 0.0, Z1c, Z2c, bG[0], 0.0, -bG[1] / s, Wc)
            y = -solve_T(rc)
            self.n_solves += 1
            Z = np.empty_like(bZ)
            Z[0] = y[:nz]
            for k in range(1, Z.shape[0]):
                Z[k] = (Z[k - 1] - bZ[k]) / s
            if self.fluid is None:
                return self._pack(Z)
            G0 = y[nz:]
            G = np.vstack([G0, (G0 - bG[1]) / s])
            W = down * G0[self.te][None, :] + Wc
            return self._pack(Z, G, W)

        return spla.LinearOperator((self.n, self.n), matvec=solve, dtype=dtype)

    # ----- spanwise parity -----------------------------------------------------------------------
    def _mirrors(self) -> dict:
        """The reflection alpha2 -> -alpha2 as index permutations of the free z nodes, the panels,
        the strips and the wake rings' columns of Wz (ring-major, strip-minor)."""
        nc, ns = self.shape_nodes[0] - 1, self.shape_nodes[1] - 1
        i, j = np.divmod(self.free_z, ns + 1)
        pos = np.full(self.shape_nodes[0] * self.shape_nodes[1], -1)
        pos[self.free_z] = np.arange(self.nz)
        out = {"z": pos[i * (ns + 1) + ns - j]}
        if self.fluid is not None:
            strip = ns - 1 - np.arange(ns)
            out["strip"] = strip
            out["panel"] = (np.arange(nc)[:, None] * ns + strip[None, :]).ravel()
            rings = self.Wz.shape[1] // ns
            out["ring"] = (np.arange(rings)[:, None] * ns + strip[None, :]).ravel()
        return out

    def fold(self, sign: int) -> LinearStep:
        """The map restricted to the modes of one spanwise parity: ``sign`` +1 the symmetric ones
        (z(alpha2) = z(-alpha2), Gamma and the wake likewise), -1 the antisymmetric ones. The
        lattice and both BCs are symmetric under the reflection P, so Phi commutes with P and is
        block diagonal in the two parities. The folded map keeps one representative of each
        mirror pair (index k < P(k); a self-mirror index, on the midspan line, in the symmetric
        block only): every operator M becomes M[reps] E with the expansion E (x_k = y_k,
        x_P(k) = sign y_k), so the folded system has half the dimension and its eigenvalues are
        exactly those of Phi's modes of that parity. ``expand`` maps a folded state back."""
        import copy

        f = copy.copy(self)
        f._B, f._J0, f.n_solves = {}, None, 0
        mir = self._mirrors()
        E = {k: _parity(v, sign) for k, v in mir.items()}
        f._E = E
        rz, Ez = E["z"]
        f.nz = rz.size
        f.m = self.m[rz]
        f.K = (self.K[rz] @ Ez).tocsr()
        parts = [("z", (self.parts[0][1][0], f.nz))]
        if self.fluid is not None:
            if sign not in self._fold_flow:
                rp, Ep = E["panel"]
                Er = E["ring"][1]
                self._fold_flow[sign] = {
                    "S": (self.S[rp] @ Ez).tocsr(),
                    "G1": (self.G1[rp] @ Ez).tocsr(),
                    "Pa": (self.Pa[rz] @ Ep).tocsr(),
                    "Pc": (self.Pc[rz] @ Ep).tocsr(),
                    "Dc": (self.Dc[rp] @ Ep).tocsr(),
                    "A0": np.ascontiguousarray((Ep.T @ self.A0[rp].T).T),
                    "Wz": np.ascontiguousarray((Er.T @ self.Wz[rp].T).T),
                }
            f.__dict__.update(self._fold_flow[sign])
            f.N, f.ns = E["panel"][0].size, E["strip"][0].size
            f.te = np.arange(f.N - f.ns, f.N)  # representatives are row-major: the last row
            parts += [("gamma", (self.parts[1][1][0], f.N)), ("wake", (self.wake_rows, f.ns))]
        f.parts = parts
        f.sizes = [int(np.prod(sh)) for _, sh in parts]
        f.n = int(sum(f.sizes))
        return f

    def expand(self, y: np.ndarray) -> np.ndarray:
        """A folded state (or columns of states) as the full state of the parent map."""
        y = np.asarray(y)
        if y.ndim == 2:
            return np.column_stack([self.expand(y[:, k]) for k in range(y.shape[1])])
        p = self.split(y)
        out = [(self._E["z"][1] @ p["z"].T).T.ravel()]
        if self.fluid is not None:
            out += [
                (self._E["panel"][1] @ p["gamma"].T).T.ravel(),
                (self._E["strip"][1] @ p["wake"].T).T.ravel(),
            ]
        return np.concatenate(out)

    def symmetric_lattice(self, rtol: float = 1e-12) -> bool:
        """Whether the operators commute with the reflection (to round-off): the fold is exact."""
        mir = self._mirrors()
        z = mir["z"]
        ok = abs(self.K[z][:, z] - self.K).max() <= rtol * abs(self.K).max()
        if self.fluid is not None:
            pp = mir["panel"]
            ok = ok and np.abs(self.A0[np.ix_(pp, pp)] - self.A0).max() <= rtol * np.abs(self.A0).max()
        return bool(ok)

    def aero_force(self, z: np.ndarray, s: complex) -> tuple[complex, complex]:
        """The generalized aerodynamic force of the prescribed motion z exp(s t) of the flat
        membrane (z on the free z nodes, ``free_z``; s in 1 / time), as the time stepper's
        discretization sees it at mu = exp(s dt): the flow's rows of T(mu) solved for the ring
        strengths, then z . f with f the nodal z load per unit amplitude (the membrane rows
        read m z'' + K z = f; f = Pa gdot + Pc Dc Gamma). Returned as (Qa, Qc): the part of the
        unsteady and spanwise pressure terms (d Gamma/dt on the ring, Pa) and the part of the
        chordwise convective term (on the bound vortex, Pc). studies/panel-schemes/ring_load.py."""
        if self.fluid is None:
            raise ValueError("no flow in vacuo (fluid='none')")
        sig = np.exp(complex(s) * self.dt)
        ck, _, cb = self._coefficients(sig)
        _, _, Mgz, Mgg = self._blocks(sig)
        G = np.linalg.solve(Mgg, -(Mgz @ z))
        return complex(z @ (self.Pa @ G)) * cb / ck, complex(z @ (self.Pc @ (self.Dc @ G)))

    # ----- eigenvalues --------------------------------------------------------------------------
    def eigs(
        self,
        k: int = K_EIGS,
        shift: float = SHIFT,
        frequency: float = 0.0,
        tol: float = 1e-7,
        ncv: int | None = None,
        maxiter: int = 5000,
    ):
        """The k eigenvalues mu of Phi nearest sigma = exp((shift + i frequency) dt) and their
        eigenvectors (columns), by ARPACK on (Phi - sigma I)^-1; and the radius |mu - sigma|
        within which every eigenvalue is among them."""
        sigma = np.exp(complex(shift, frequency) * self.dt)
        if frequency == 0:
            sigma = sigma.real
        k = min(k, self.n - 2)
        op = self.shift_invert(sigma)
        if ncv is None:
            # a wide basis converges in fewer applications (k = 16: 80 vs 200 with 2k + 1); for
            # large k the basis's orthogonalization (n x ncv) takes over
            ncv = min(self.n - 1, max(5 * k, 40) if k <= 16 else 2 * k + 16)
        v0 = np.random.default_rng(0).standard_normal(self.n).astype(op.dtype)
        nu, V = spla.eigs(op, k=k, which="LM", tol=tol, ncv=ncv, v0=v0, maxiter=maxiter)
        mu = sigma + 1.0 / nu
        order = np.argsort(np.abs(mu - sigma))
        return mu[order], V[:, order], float(np.max(np.abs(mu - sigma)))


def _rows(m: LinearStep, mu, V):
    dt = m.dt
    rows = []
    for idx in range(mu.size):
        w = mu[idx]
        z = m.z_shape(V[:, idx])
        ang = abs(np.angle(w))
        freq = ang / dt if ang > FREQ_ZERO else 0.0
        rows.append(
            {
                "growth_rate": float(np.log(abs(w)) / dt) if w != 0 else -np.inf,
                "frequency": float(freq),
                "frequency_cycles": float(freq / (2 * np.pi)),
                "symmetric": _symmetric(
                    z.real if np.linalg.norm(z.real) >= np.linalg.norm(z.imag) else z.imag
                ),
                "real": bool(freq == 0.0),
                "mu": complex(w),
                "abs_mu": float(abs(w)),
                "z_fraction": float(
                    np.linalg.norm(m.split(V[:, idx])["z"][0]) / max(np.linalg.norm(V[:, idx]), 1e-300)
                ),
                "_z": z,
            }
        )
    return rows


def _coverage(shift: float, centres, radii, step: float = 1e-3) -> float:
    """The largest W such that every s = g + i w with 0 <= g <= shift, 0 <= w <= W lies in one
    of the disks |s - (shift + i c)| < r (first order in dt of the disks |mu - sigma| < rho)."""
    if shift <= 0:
        return 0.0
    w = 0.0
    top = max(c + r for c, r in zip(centres, radii))
    while w <= top:
        h = max((math.sqrt(r * r - (w - c) ** 2) if abs(w - c) < r else -1.0) for c, r in zip(centres, radii))
        if h < shift:
            return w
        w += step
    return w


def _collect(found: list, vecs: list, mu, V) -> None:
    """Append the eigenpairs (mu, columns of V) not yet in ``found``, each conjugate pair by its
    representative with arg mu >= 0."""
    for j in range(mu.size):
        w, v = mu[j], V[:, j]
        if w.imag < 0:
            w, v = np.conj(w), np.conj(v)
        if not any(abs(w - q) <= 1e-7 * abs(w) for q in found):
            found.append(w)
            vecs.append(v)


def _search(m: LinearStep, k: int, shift: float, max_frequency: float):
    """Shift-invert Arnoldi of the map ``m`` (whole or folded to one parity) at centres
    shift + i c, c = 0 < c1 < c2 < ..., placed so that their disks cover the strip
    0 <= Re s <= shift, 0 <= Im s <= max_frequency (see _coverage), then one disk about
    s = FAR_SHIFT; returns (eigenvalues, eigenvectors of m, centres, radii, cover, far radius)."""
    found, vecs, centres, radii = [], [], [], []
    c, covered, stalled = 0.0, -1.0, 0
    kk = max(k, K_EIGS)
    while True:
        # each disk starts with the previous disk's k: the spectrum crowds with frequency
        while True:
            mu, V, rho = m.eigs(kk, shift, c)
            sigma = abs(np.exp(complex(shift, c) * m.dt))
            # |mu - sigma| = |sigma| dt |s - centre| (1 + O(dt |s - centre|)): a disk in s
            r = rho / (sigma * m.dt)
            if r >= R_MIN * shift or kk >= K_MAX:
                break
            kk = min(2 * kk, K_MAX)
        centres.append(c)
        radii.append(r)
        _collect(found, vecs, mu, V)
        cover = _coverage(shift, centres, radii)
        stalled = stalled + 1 if cover <= covered else 0
        if cover >= max_frequency or r < R_MIN * shift or stalled >= 3:
            break  # done, or crowded beyond K_MAX, or no progress: the table says how far
        covered = cover
        # the next disk's half-width on the strip, assumed to shrink as it did from the last
        # disk to this one (radii fall with frequency); its centre overlaps the first uncovered
        # frequency, or sits midway to max_frequency when one disk reaches it
        half = math.sqrt(r * r - shift * shift)
        if len(radii) > 1:
            half *= min(1.0, r / radii[-2])
        c = cover + 0.8 * half
        if max_frequency - cover <= 1.6 * half:
            c = 0.5 * (cover + max_frequency)
    # strongly growing modes, beyond the strip's disks: one more disk about s = FAR_SHIFT
    mu, V, rho = m.eigs(K_FAR, FAR_SHIFT, 0.0, ncv=NCV_FAR, tol=FAR_TOL)
    s_far = np.log(mu.astype(complex)) / m.dt
    outside = [
        j
        for j in range(mu.size)
        if all(
            abs(complex(s_far[j].real, abs(s_far[j].imag)) - complex(shift, c_)) >= r_
            for c_, r_ in zip(centres, radii)
        )
    ]
    _collect(found, vecs, mu[outside], V[:, outside])
    far_radius = rho / (math.exp(FAR_SHIFT * m.dt) * m.dt)
    return found, vecs, centres, radii, cover, far_radius


def _solve_modes(case: Case, k: int, shift: float, max_frequency: float, flow: LinearStep | None = None):
    """The disks of :func:`_search`, for the symmetric and the antisymmetric modes apart
    (SPLIT_PARITY, LinearStep.fold) or for the whole map; returns (LinearStep, rows sorted by
    growth rate, info)."""
    m = LinearStep(case, flow)
    subs = [m.fold(+1), m.fold(-1)] if SPLIT_PARITY and m.symmetric_lattice() else [m]
    found, vecs, centres, radii, covers, fars, n_disks = [], [], [], [], [], [], []
    for sub in subs:
        f, v, c_, r_, cover, far = _search(sub, k, shift, max_frequency)
        found += f
        vecs += [sub.expand(x) for x in v] if sub is not m else v
        centres += c_
        radii += r_
        covers.append(cover)
        fars.append(far)
        n_disks.append(len(c_))
    rows = _rows(m, np.array(found), np.array(vecs).T)
    rows.sort(key=lambda r_: -r_["growth_rate"])
    info = {
        "dt": m.dt,
        "n_state": m.n,
        "n_solves": int(sum(sub.n_solves for sub in subs)),
        "shift": shift,
        "parities": len(subs),
        "disks_per_parity": n_disks,
        "centres": [float(x) for x in centres],
        "search_radius": [float(x) for x in radii],
        "complete_below_frequency": float(min(covers)),
        "far_radius": float(min(fars)),
    }
    return m, rows, info


def modes(
    case: Case,
    k: int = 6,
    shift: float = SHIFT,
    max_frequency: float = MAX_FREQUENCY,
    flow: LinearStep | None = None,
    about=None,
):
    """The k leading modes of the flat state of ``case`` (one row per real eigenvalue or per
    complex-conjugate pair), as a pandas DataFrame sorted by growth rate (descending).

    ``about``: a deflected steady state (:class:`solver.steady.SteadyState`, or its
    displacements (nc+1, ns+1, 3)) instead of the flat state: the modes of the stepper's map
    linearized about it (:func:`solver.deflected.deflected_modes`, matrix free: minutes, not
    seconds; ``shift``, ``max_frequency`` and ``flow`` do not apply), the same columns; there
    ``k`` counts eigenvalues, a complex pair twice, so a complex leading pair at k = 2 is one row.

    Columns: growth_rate (1/time), frequency (angular, >= 0), frequency_cycles (cycles per unit
    time, as in the outcome tables), symmetric (spanwise symmetry of the mode shape), real,
    mu (the map's eigenvalue), abs_mu, z_fraction (share of the eigenvector on the latest z).
    The modes are the k fastest growing of those found by the disks of the module doc;
    ``attrs``: dt, n_state, n_solves (shift-invert solves), shift, centres and search_radius
    (the disks' centres' frequencies and radii in the s plane), complete_below_frequency (every
    growing mode of lower frequency, growth rate <= shift, is among them), far_radius (the disk
    about s = FAR_SHIFT). ``flow``: a LinearStep whose flow operators to reuse.
    """
    import pandas as pd

    if about is not None:
        from .deflected import deflected_modes

        return deflected_modes(case, about, k=k)
    _, rows, info = _solve_modes(case, k, shift, max_frequency, flow)
    df = pd.DataFrame([{k_: v for k_, v in r.items() if not k_.startswith("_")} for r in rows[:k]])
    df.attrs.update(info)
    return df


def mode_shapes(case: Case, k: int = 6, shift: float = SHIFT, max_frequency: float = MAX_FREQUENCY):
    """The k leading modes' z on the nodes: an xarray Dataset with dims (mode, i, j), coords
    alpha1, alpha2 and per mode growth_rate, frequency, symmetric; variables z_real, z_imag
    (normalized to max |z| = 1, the largest component real)."""
    import xarray as xr

    m, rows, info = _solve_modes(case, k, shift, max_frequency)
    rows = rows[:k]
    Z = np.array([r["_z"] for r in rows])
    mem = m.mem
    return xr.Dataset(
        {"z_real": (("mode", "i", "j"), Z.real), "z_imag": (("mode", "i", "j"), Z.imag)},
        coords={
            "mode": np.arange(len(rows)),
            "alpha1": ("i", mem.alpha1),
            "alpha2": ("j", mem.alpha2),
            "growth_rate": ("mode", [r["growth_rate"] for r in rows]),
            "frequency": ("mode", [r["frequency"] for r in rows]),
            "symmetric": ("mode", [r["symmetric"] for r in rows]),
        },
        attrs={**info, "case": str(case.to_dict(drop_defaults=True))},
    )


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


def point(
    case: Case,
    flow: LinearStep | None = None,
    k: int = 4,
    shift: float = SHIFT,
    max_frequency: float = MAX_FREQUENCY,
):
    """(record, LinearStep) of one parameter point: the leading mode (growth_rate, frequency,
    frequency_cycles, symmetric, real), the point's type (stable / divergence / flutter /
    flutter_divergence), stability (stable / unstable), instability (the type, None if
    stable), complete_below_frequency, n_solves, and ``modes``: the k leading modes as
    [growth_rate, frequency, symmetric] lists. The LinearStep is returned for reuse (``flow``)."""
    m, rows, info = _solve_modes(case, k, shift, max_frequency, flow)
    import pandas as pd

    # the type from every mode found (not only the k leading)
    df = pd.DataFrame([{k_: v for k_, v in r.items() if not k_.startswith("_")} for r in rows])
    top = rows[0]
    kind = point_type(df)
    rows = rows[:k]
    rec = {
        "growth_rate": top["growth_rate"],
        "frequency": top["frequency"],
        "frequency_cycles": top["frequency_cycles"],
        "symmetric": top["symmetric"],
        "real": top["real"],
        "type": kind,
        "stability": "stable" if kind == "stable" else "unstable",
        "instability": None if kind == "stable" else kind,
        "complete_below_frequency": info["complete_below_frequency"],
        "n_solves": info["n_solves"],
        "modes": [[r["growth_rate"], r["frequency"], r["symmetric"]] for r in rows],
    }
    return rec, m


def crossing(
    case: Case,
    axis: str,
    lo: float,
    hi: float,
    flow: LinearStep | None = None,
    xtol: float = 1e-6,
    log: bool = True,
    cache: dict | None = None,
    **kw,
) -> dict:
    """The value of ``axis`` in (lo, hi) where the leading growth rate changes sign (brentq, in
    log10 of the value with ``log``): critical, the crossing mode's kind (divergence: real,
    flutter: oscillatory), its frequency and symmetry, and the point type just on the unstable
    side. ``cache`` (log10 value or value -> record) is filled and reused; ``kw`` go to
    :func:`point`. The flow operators are reused along the way (``axis`` must be a membrane
    parameter: T0, T0c, T0s, R1, nu, R3)."""
    from scipy.optimize import brentq

    if axis not in ("T0", "T0c", "T0s", "R1", "nu", "R3"):
        raise ValueError(f"a crossing along {axis!r}: allowed T0, T0c, T0s, R1, nu, R3")
    cache = {} if cache is None else cache
    holder = {"flow": flow}

    def lead(s):
        if s not in cache:
            rec, m = point(_with(case, axis, 10.0**s if log else s), holder["flow"], **kw)
            holder["flow"] = m
            cache[s] = rec
        return cache[s]

    a, b = (math.log10(lo), math.log10(hi)) if log else (lo, hi)
    g_a, g_b = lead(a)["growth_rate"], lead(b)["growth_rate"]
    if g_a * g_b > 0:
        raise ValueError(
            f"the leading growth rate has the same sign at both ends of ({lo}, {hi}): {g_a:.4g}, {g_b:.4g}"
        )
    n0 = len(cache)
    s = brentq(lambda s: lead(s)["growth_rate"], a, b, xtol=xtol)
    at = lead(s)
    unstable = a if g_a > 0 else b
    d = min(1e-3, 0.5 * abs(unstable - s)) * math.copysign(1.0, unstable - s)
    side = lead(s + d)
    return {
        "axis": axis,
        "critical": 10.0**s if log else s,
        "growth_rate": at["growth_rate"],
        "frequency": at["frequency"],
        "crossing": "divergence" if at["real"] else "flutter",
        "type": side["type"],
        "symmetric": at["symmetric"],
        "lo": lo,
        "hi": hi,
        "evaluations": len(cache) - n0 + 2,
        "flow": holder["flow"],
    }


def _with(case: Case, axis: str, value: float) -> Case:
    kw = {axis: float(value)}
    if axis == "T0":
        kw.update(T0c=None, T0s=None)
    return dataclasses.replace(case, **kw)


def boundary(
    case: Case,
    axis: str = "T0",
    bracket=(0.05, 1.0),
    k: int = 4,
    xtol: float = 1e-6,
    log: bool = True,
    shift: float = SHIFT,
    max_frequency: float = MAX_FREQUENCY,
) -> dict:
    """The critical value of ``axis`` in ``bracket`` where the leading growth rate crosses zero
    (see :func:`crossing`; the flow operators are built once)."""
    out = crossing(case, axis, *bracket, xtol=xtol, log=log, k=k, shift=shift, max_frequency=max_frequency)
    out.pop("flow")
    return out
