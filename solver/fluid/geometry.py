"""Panel geometry of the vortex lattice on the deformed membrane: rings, collocation points,
normals and tangents, and the load transfer back to the nodes.

Conventions (owned by this module)
----------------------------------
* Nondimensional: lengths by the half-chord L.
* Membrane nodes ``r[i, j, :]``, shape (nc+1, ns+1, 3): i chordwise (alpha1 = -1 + 2 i/nc,
  or clustered toward the edges: solver.grid; leading edge i = 0, trailing edge i = nc at
  x = 1), j spanwise (alpha2 = -chi + 2 chi j/ns). h1 (2/nc when uniform; per panel row
  otherwise) and h2 = 2 chi/ns are the panel sizes in material coordinates; every fraction of
  a panel below (1/4, 3/4 lines) is of that panel's own h1. The surface between nodes is the
  bilinear interpolant.
* Panels / vortex rings are indexed (i, j), i < nc, j < ns, flattened p = i*ns + j.
* Ring (i, j): leading spanwise segment on the quarter line alpha1_i + h1/4, trailing segment on
  alpha1_{i+1} + h1/4, both on the bilinear surface; the last row's trailing segment lies on the
  flat wake plane at (x_TE + h1/4, y_TE, z_TE). Side segments lie on the node lines j, j+1.
* Collocation point of panel (i, j): alpha1_i + 3 h1/4, mid-panel spanwise, on the bilinear
  surface; unit normal n = d1 r x d2 r / |.| there (n = +e_z for the flat membrane). The '+'
  side of the membrane is the side n points to.
* Loads: panel force F_ij = -[p]_ij n_ij A_ij, A_ij = |d1 r x d2 r| h1 h2 at the panel centre,
  distributed to the corner nodes with the collocation weights transposed (1/8 leading,
  3/8 trailing corners; energy consistent), :func:`distribute_to_nodes`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..grid import chord_nodes


@dataclass(frozen=True)
class PanelGeometry:
    rings: np.ndarray  # (nc+1, ns+1, 3) ring corner nodes (row nc: on the wake plane)
    collocation: np.ndarray  # (nc, ns, 3)
    normal: np.ndarray  # (nc, ns, 3)
    tau1: np.ndarray  # (nc, ns, 3)
    tau2: np.ndarray  # (nc, ns, 3)
    dc: np.ndarray  # (nc, ns) chordwise panel length |d1 r| h1
    db: np.ndarray  # (nc, ns) spanwise panel length |d2 r| h2
    area: np.ndarray  # (nc, ns)
    #: split_te: area x unit normal at the bound vortex (1/4 line, on the cubic surface), where
    #: the convective part of the load acts; None for the other schemes
    bound_an: np.ndarray | None = None  # (nc, ns, 3)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def at_collocation(f):
    """Bilinear interpolation of node data f (nc+1, ns+1, ...) to the collocation points
    (alpha1_i + 3 h1/4, mid-panel spanwise)."""
    return 0.125 * (f[:-1, :-1] + f[:-1, 1:]) + 0.375 * (f[1:, :-1] + f[1:, 1:])


def panel_geometry(r, h1: float, h2: float, stencil: Stencil | None = None) -> PanelGeometry:
    """Vortex-ring nodes, collocation points, normals, tangents, lengths and areas of r.

    ``stencil`` None or of scheme "bilinear": the bilinear surface (below); otherwise the
    scheme of :class:`Stencil` (cubic chordwise interpolation at the collocation points, tip
    lines inset)."""
    if stencil is not None and stencil.scheme != "bilinear":
        return stencil.geometry(r, h1)
    r00, r01, r10, r11 = r[:-1, :-1], r[:-1, 1:], r[1:, :-1], r[1:, 1:]
    rings = np.empty_like(r)
    rings[:-1] = 0.75 * r[:-1] + 0.25 * r[1:]
    rings[-1] = r[-1]
    rings[-1, :, 0] += 0.25 * _last(h1)
    colloc = at_collocation(r)
    e1 = 0.5 * (r10 + r11 - r00 - r01)  # = d1 r * h1 (independent of alpha1 on a bilinear patch)
    e2c = 0.25 * (r01 - r00) + 0.75 * (r11 - r10)  # d2 r * h2 at the collocation point
    e2m = 0.5 * (r01 - r00 + r11 - r10)  # d2 r * h2 at the panel centre
    cross = np.cross(e1, e2c)
    dc = np.linalg.norm(e1, axis=-1)
    db = np.linalg.norm(e2c, axis=-1)
    return PanelGeometry(
        rings=rings,
        collocation=colloc,
        normal=_unit(cross),
        tau1=e1 / dc[..., None],
        tau2=e2c / db[..., None],
        dc=dc,
        db=db,
        area=np.linalg.norm(np.cross(e1, e2m), axis=-1),
    )


def _last(h1) -> float:
    """The trailing-edge panel's length of h1 (a scalar, or per panel row)."""
    return float(np.ravel(h1)[-1])


def flat_nodes(n_chord: int, n_span: int, chi: float, clustering: float = 0.0) -> np.ndarray:
    """The flat reference lattice r = (alpha1, alpha2, 0), shape (nc+1, ns+1, 3); chordwise
    node spacing as solver.grid.chord_nodes(n_chord, clustering)."""
    r = np.zeros((n_chord + 1, n_span + 1, 3))
    r[..., 0] = (
        np.linspace(-1.0, 1.0, n_chord + 1) if clustering == 0.0 else chord_nodes(n_chord, clustering)
    )[:, None]
    r[..., 1] = np.linspace(-chi, chi, n_span + 1)[None, :]
    return r


#: weights of a panel's corners (leading, trailing) in the collocation-point interpolation and,
#: transposed, in the load transfer (per spanwise side; the two sides share equally)
W_LEAD, W_TRAIL = 0.125, 0.375


def distribute_to_nodes(f_panel):
    """Panel loads (nc, ns, ...) -> node loads (nc+1, ns+1, ...): the transpose of
    :func:`at_collocation` (1/8 to each leading corner, 3/8 to each trailing corner).

    The fluid sees the membrane through the collocation points, so the load goes back through the
    same weights: the power F . v of the discrete load equals that of the panel loads at the
    collocation-point velocities (an energy-consistent transfer). An equal 1/4 split instead let
    a chordwise node-to-node sawtooth draw energy from the flow: a spurious grid-scale flutter of
    FFFF membranes above the divergence threshold (8 x 8 panels, R1 = 1, T0 = 1.25 T0*).
    """
    nc, ns = f_panel.shape[:2]
    out = np.zeros((nc + 1, ns + 1) + f_panel.shape[2:])
    lead, trail = W_LEAD * f_panel, W_TRAIL * f_panel
    out[:-1, :-1] += lead
    out[:-1, 1:] += lead
    out[1:, :-1] += trail
    out[1:, 1:] += trail
    return out


#: panel schemes (``VortexLattice(scheme=...)``, ``Case.panel_scheme``)
SCHEMES = ("cubic_te", "cubic", "bound_cubic", "bilinear", "split_te", "split_ring")
#: spanwise inset of the two tip lines of the lattice (fraction of the outermost panel width)
TIP_INSET = 0.25
#: (kinematics, load point, tip inset, interpolation order of the trailing-edge panel) of each
#: scheme (None: the interior order, one-sided); load point "split": the convective part on the
#: bound vortex, the rest at the collocation point; "split_ring": the same, the rest weighted by
#: the ring's area (Stencil.ring)
_PARTS = {
    "cubic_te": ("cubic", "colloc", TIP_INSET, 2),
    "cubic": ("cubic", "colloc", TIP_INSET, None),
    "bound_cubic": ("cubic", "bound", TIP_INSET, None),
    "bilinear": ("bilinear", "colloc", 0.0, None),
    "split_te": ("cubic", "split", TIP_INSET, 2),
    "split_ring": ("cubic", "split_ring", TIP_INSET, 2),
}
#: the schemes whose convective load acts on the bound vortex (no "te_zero" pressure form)
SPLIT_SCHEMES = tuple(k for k, v in _PARTS.items() if v[1] in ("split", "split_ring"))
#: where the wake's first line (the last ring's trailing segment) sits behind the trailing
#: edge, in panel lengths h1: the classic lattice's quarter panel, or (split_te) the trailing
#: edge itself, where the continuum sheds its vorticity (the steady problem is the same: that
#: line carries no vorticity in steady flow; in unsteady flow the quarter panel is an O(h)
#: error of the aerodynamic damping; studies/panel-schemes/README.md, "`split_te`: each part of the
#: pressure where it lives (solver 0.1 option, default 0.2–0.6)")
WAKE_OFFSET = {"split_te": 0.0, "split_ring": 0.0}


def wake_offset(scheme: str) -> float:
    """The first wake line's distance behind the trailing edge, in units of h1."""
    return WAKE_OFFSET.get(scheme, 0.25)


def _lagrange(x, xp, lo, p):
    """Values and derivatives at xp of the Lagrange basis on the nodes x[lo : lo + p + 1]."""
    xs = x[lo : lo + p + 1]
    val, der = np.empty(p + 1), np.empty(p + 1)
    for a in range(p + 1):
        others = [b for b in range(p + 1) if b != a]
        den = np.prod([xs[a] - xs[b] for b in others])
        val[a] = np.prod([xp - xs[b] for b in others]) / den
        der[a] = sum(np.prod([xp - xs[b] for b in others if b != c]) for c in others) / den
    return val, der


def _surface_stencil(x, offset: float, te_order):
    """(idx, val, der) (nc, p+1) of the cubic Lagrange interpolant in alpha1 at x_i + offset h_i
    of each panel i (h_i = x_{i+1} - x_i; x in units of a reference length, der per unit h_i),
    through the 4 nearest node rows (i-1 .. i+2, shifted inside at the edges); the
    trailing-edge panel of order ``te_order`` on its last rows (None: the cubic)."""
    nc = x.size - 1
    h = np.diff(x)
    p = min(3, nc)
    lo = np.clip(np.arange(nc) - 1, 0, nc - p)
    idx = lo[:, None] + np.arange(p + 1)
    vd = [_lagrange(x, x[i] + offset * h[i], lo[i], p) for i in range(nc)]
    val = np.array([v for v, _ in vd])
    der = np.array([d for _, d in vd]) * h[:, None]
    if te_order is not None and te_order < p:
        # order te_order on the last te_order + 1 node rows (the stencil's other entries point
        # at node nc with weight 0)
        q = te_order
        v, d = _lagrange(x, x[nc - 1] + offset * h[nc - 1], nc - q, q)
        d = d * h[nc - 1]
        idx[-1] = np.r_[np.arange(nc - q, nc + 1), np.full(p - q, nc)]
        val[-1] = np.r_[v, np.zeros(p - q)]
        der[-1] = np.r_[d, np.zeros(p - q)]
    return idx, val, der


class Stencil:
    """Node -> lattice interpolation of one panel scheme (nodes uniform in alpha2; in alpha1
    uniform, or at the given ``alpha1``: solver.grid).

    ``"bilinear"`` (the scheme before issue 10): collocation point at 3/4 panel on the bilinear
    surface (slope = the panel average d1 r), load transferred with the transpose of that
    interpolation (1/8 leading, 3/8 trailing corners), ring side lines on the node lines.

    ``"cubic"``: (1) the collocation point, its velocity and its tangents come from
    the cubic Lagrange interpolant in alpha1 through the 4 nearest node rows (stencil
    i-1 .. i+2, shifted inside at the edges), so that the no-penetration condition sees the
    local slope at the 3/4 point, not the panel average (an O(h) error); (2) the panel load goes
    back through the transpose of the same interpolation (energy consistent: the power of the
    nodal loads equals that of the panel loads at the collocation-point velocities; no
    grid-scale flutter); (3) the two tip lines of the lattice (ring side segments and the wake's
    side lines) are inset by TIP_INSET = 1/4 of the outermost panel width (spanwise linear
    interpolation between the edge node and its neighbour; the classic quarter-panel tip
    inset), which removes the first-order spanwise error of a lattice whose tip vortex sits on
    the edge (FRFR T0*: +2.5 % at 12 x 24 without, -0.5 % with). Collocation points lie mid-way
    between the (inset) lattice lines.

    ``"cubic_te"`` (the Case default up to solver 0.1): as "cubic", but the panel next to the
    trailing edge uses the quadratic through its node rows nc-2 .. nc instead of the one-sided
    cubic nc-3 .. nc, whose weights (0.055, -0.258, 0.602, 0.602) push node row nc-2 against the load: at 20 x 40 the
    paper's skewed start (FFFF, chi = 2, R1 = 1, T0 = 10^-0.3 and chi = 1, R1 = 10,
    T0 = 10^-0.5) then grows a node-to-node sawtooth in the last two rows, the trailing-edge cell
    is compressed chordwise and the run blows up at t = 3.3-3.7; with the quadratic panel
    (weights -0.094, 0.4375, 0.656) both compute through the start-up transient. Thresholds at
    20 x 40 stay within 1.3 % (FFFF) and 2.6 % (FRFR) of the converged ones (studies/panel-schemes/README.md).

    ``"bound_cubic"``: as "cubic", but each panel's force acts on its bound vortex (1/4 line)
    and goes to the nodes through the transpose of the linear interpolation that places that
    segment (3/4 leading, 1/4 trailing row). Its divergence threshold is the most accurate
    (within 0.4 % at 20 x 40 for every bc and chi), but in the time domain it has a spurious
    short-wave flutter above T0* (FFFF, R1 = 1, 1.25 T0* grows at 8 x 8 and 16 x 16): for the
    linear threshold only. studies/panel-schemes/README.md has the measured effect of each part.

    ``"split_te"`` (the Case default of solver 0.2-0.6): as "cubic_te", with the wake's first
    line on the trailing edge (not a quarter panel behind it: ``wake_offset``), and the
    pressure's two parts acting where they live: the unsteady and spanwise parts (d Gamma/dt, the ring strength at the ring centre = the
    collocation point) through the transpose of the kinematic interpolation as in "cubic_te",
    the chordwise convective part (q1 times the bound vortex's strength) on the bound vortex
    (1/4 line) through the transpose of its linear interpolation (``distribute_bound``), with
    what the bound vortex sees where it is: its line (the ring corners) on the cubic surface at
    the 1/4 line, not on the chord between node rows; the normal of that surface there
    (``PanelGeometry.bound_an``); the flow's tangential velocity midway between the collocation
    points either side (``to_bound``). About the flat state these are the same as at the
    collocation point; at large deflection each was an O(h) error of the load (the steady hump
    of fig. 2: +7.5 % at 20 x 20 with all three at the collocation point;
    studies/fig2-two-attractors/README.md, "The steady hump: converged and stable"). Each of
    "cubic_te" and "bound_cubic" misplaces one of the two by h/2: the first-order error of the
    aerodynamic stiffness (cubic_te) or damping (bound_cubic) of smooth modes
    (studies/panel-schemes/README.md, "`split_te`: each part of the pressure where it lives
    (solver 0.1 option, default 0.2–0.6)").

    ``"split_ring"`` (the Case default since solver 0.7): as "split_te", with the unsteady and
    spanwise parts weighted by the area of the ring they live on instead of the panel's
    (``ring``). Ring i spans from its bound vortex
    (x_i + h_i/4) to the next one (x_{i+1} + h_{i+1}/4), the last one to the trailing edge, so
    its area is (3/4 h_i + 1/4 h_{i+1}) h2 (the last 3/4 h h2), and the leading quarter panel,
    where the potential jump is 0, carries none. The panel's area h_i h2 misplaces that part of
    the load by O(h) wherever h varies: a first-order error of the unsteady aerodynamic force on
    clustered nodes (studies/panel-schemes/README.md, "`split_ring`: the unsteady load on the
    ring's area (solver 0.7)"). About the flat
    state at rest and in steady flow the two are the same.
    """

    def __init__(self, nc: int, ns: int, scheme: str, alpha1=None):
        if scheme not in SCHEMES:
            raise ValueError(f"scheme {scheme!r} is invalid: allowed {SCHEMES}")
        self.scheme, self.nc, self.ns = scheme, int(nc), int(ns)
        self._matrices = {}  # matrix(), built on first use
        kin, load, self.inset, te_order = _PARTS[scheme]
        if alpha1 is None:
            x = np.arange(nc + 1, dtype=float)  # alpha1 in units of h1 (uniform nodes)
        else:
            x = np.asarray(alpha1, dtype=float)
            if x.shape != (nc + 1,) or not np.all(np.diff(x) > 0):
                raise ValueError("alpha1 must be nc + 1 increasing node coordinates")
        h = np.diff(x)
        # to_bound's weights: the bound vortex of panel i (x_i + h_i/4) between the collocation
        # points of panels i-1 and i (x_i - h_{i-1}/4, x_i + 3 h_i/4); 1/2 on uniform nodes
        self._tb = (h[1:] + h[:-1]) / (3.0 * h[1:] + h[:-1])
        self._tb0 = (0.5 * h[0]) / (0.25 * h[0] + 0.75 * h[1]) if nc > 1 else 0.0
        self._tb_uniform = bool(np.all(self._tb == 0.5))
        if kin == "bilinear":
            idx = np.stack([np.arange(nc), np.arange(nc) + 1], axis=1)
            self.c_idx, self.c_val = idx, np.tile([0.25, 0.75], (nc, 1))
            self.c_der = np.tile([-1.0, 1.0], (nc, 1))
        else:
            # per unit alpha1 / h1 derivatives, i.e. h1 d/dalpha1
            self.c_idx, self.c_val, self.c_der = _surface_stencil(x, 0.75, te_order)
        # load point: the collocation point (the same interpolation as the kinematics) or the
        # bound vortex (1/4 line, linear between the panel's node rows)
        b_idx = np.stack([np.arange(nc), np.arange(nc) + 1], axis=1)
        b_val = np.tile([0.75, 0.25], (nc, 1))
        self.split = load in ("split", "split_ring")
        #: per panel row, the share of the panel's area that weights the unsteady and spanwise
        #: parts of the load (split_ring: the ring's area / the panel's; else 1)
        self.ring = np.ones(nc)
        if load == "split_ring" and nc > 1:
            self.ring[:-1] = 0.75 + 0.25 * h[1:] / h[:-1]
            self.ring[-1] = 0.75
        if load in ("colloc", "split", "split_ring"):
            self.l_idx, self.l_val = self.c_idx, self.c_val
        else:
            self.l_idx, self.l_val = b_idx, b_val
        # the same stencils as dense (nc, nc+1) row -> panel matrices: one matmul each (a
        # scatter with np.add.at was 6x slower on the Jacobian's (nc, ns, 3, 3 Nn) loads)
        self.C = self._dense(self.c_idx, self.c_val)
        self.D = self._dense(self.c_idx, self.c_der)
        self.L = self._dense(self.l_idx, self.l_val)
        self.LB = self._dense(b_idx, b_val)  # the bound vortex (split: the convective part)
        if self.split:
            # the bound vortex's line on the cubic surface (its position and tangent): the
            # kinematic stencil at the 1/4 line
            bi, bv, bd = _surface_stencil(x, 0.25, te_order)
            self.VB, self.DB = self._dense(bi, bv), self._dense(bi, bd)

    # chordwise (axis 0) stencils and their transposes
    def _dense(self, idx, w):
        M = np.zeros((self.nc, self.nc + 1))
        for k in range(idx.shape[1]):
            M[np.arange(self.nc), idx[:, k]] += w[:, k]
        return M

    @staticmethod
    def _chord(f, M):
        """Node rows (nc+1, ...) -> panel rows (nc, ...) with the matrix M."""
        return (M @ f.reshape(f.shape[0], -1)).reshape((M.shape[0],) + f.shape[1:])

    @staticmethod
    def _chord_t(g, M):
        """The transpose: panel rows (nc, ...) -> node rows (nc+1, ...)."""
        return (M.T @ g.reshape(g.shape[0], -1)).reshape((M.shape[1],) + g.shape[1:])

    # spanwise (axis 1): the inset lattice lines and their transposes
    def lines(self, f):
        """Node data (.., ns+1, ..) on the node lines -> on the lattice lines (tip lines inset)."""
        if self.inset == 0.0:
            return f
        d = self.inset
        out = np.array(f, dtype=float, copy=True)
        out[:, 0] = (1.0 - d) * f[:, 0] + d * f[:, 1]
        out[:, -1] = (1.0 - d) * f[:, -1] + d * f[:, -2]
        return out

    def lines_t(self, g):
        if self.inset == 0.0:
            return g
        d = self.inset
        out = np.array(g, dtype=float, copy=True)
        out[:, 0] = (1.0 - d) * g[:, 0]
        out[:, -1] = (1.0 - d) * g[:, -1]
        out[:, 1] = out[:, 1] + d * g[:, 0]
        out[:, -2] = out[:, -2] + d * g[:, -1]
        return out

    def colloc(self, f):
        """Node data f (nc+1, ns+1, ...) at the collocation points (nc, ns, ...)."""
        if self.scheme == "bilinear":
            return at_collocation(f)
        c = self._chord(self.lines(f), self.C)
        return 0.5 * (c[:, :-1] + c[:, 1:])

    def colloc_d1(self, f):
        """h1 d f / d alpha1 at the collocation points."""
        c = self._chord(self.lines(f), self.D)
        return 0.5 * (c[:, :-1] + c[:, 1:])

    def colloc_d2(self, f):
        """(difference across the lattice panel) = db d f / d(arc) at the collocation points."""
        c = self._chord(self.lines(f), self.C)
        return c[:, 1:] - c[:, :-1]

    def to_bound(self, q):
        """Panel values at the collocation points (nc, ns, ...) -> at the bound vortices: the bound
        vortex of panel i (1/4 line) lies between the collocation points of panels i-1 and i
        (3/4 lines; midway on uniform nodes), linear interpolation in alpha1, extrapolation at
        the leading edge."""
        q = np.asarray(q, dtype=float)
        out = np.empty_like(q)
        if q.shape[0] == 1:
            out[0] = q[0]
            return out
        if self._tb_uniform:  # uniform nodes (kept in this form: bit for bit)
            out[1:] = 0.5 * (q[1:] + q[:-1])
            out[0] = 1.5 * q[0] - 0.5 * q[1]
        else:  # linear in alpha1 between the collocation points; extrapolated at the LE
            w = self._tb.reshape((-1,) + (1,) * (q.ndim - 1))
            out[1:] = w * q[1:] + (1.0 - w) * q[:-1]
            out[0] = q[0] - self._tb0 * (q[1] - q[0])
        return out

    def distribute(self, g):
        """Panel loads (nc, ns, ...) -> node loads (nc+1, ns+1, ...): the transpose of the
        interpolation to the load point (bilinear: the collocation point; bound_cubic: the
        middle of the bound-vortex segment)."""
        if self.scheme == "bilinear":
            return distribute_to_nodes(g)
        return self._distribute(g, self.L)

    def distribute_bound(self, g):
        """Panel loads acting on the bound vortices (1/4 lines) -> node loads."""
        return self._distribute(g, self.LB)

    def _distribute(self, g, M):
        h = 0.5 * g
        s = np.zeros((g.shape[0], g.shape[1] + 1) + g.shape[2:])
        s[:, :-1] += h
        s[:, 1:] += h
        return self.lines_t(self._chord_t(s, M))

    def matrix(self, name: str):
        """The linear map ``name`` as a sparse matrix, built once per stencil: ``"colloc"``,
        ``"colloc_d1"``, ``"colloc_d2"`` (nodes -> collocation points, N x Nn) or ``"distribute"``
        (panel loads -> node loads, Nn x N), ``"distribute_bound"`` (the same from the bound
        vortices); nodes i*(ns+1)+j, panels i*ns+j."""
        if name not in self._matrices:
            import scipy.sparse as sp

            nc, ns = self.nc, self.ns
            N, Nn = nc * ns, (nc + 1) * (ns + 1)
            if name in ("distribute", "distribute_bound"):
                M = getattr(self, name)(np.eye(N).reshape(nc, ns, N)).reshape(Nn, N)
            elif name == "to_bound":
                M = self.to_bound(np.eye(N).reshape(nc, ns, N)).reshape(N, N)
            elif name in ("colloc", "colloc_d1", "colloc_d2"):
                M = getattr(self, name)(np.eye(Nn).reshape(nc + 1, ns + 1, Nn)).reshape(N, Nn)
            else:
                raise ValueError(f"no stencil matrix {name!r}")
            M[np.abs(M) < 1e-15] = 0.0
            self._matrices[name] = sp.csr_matrix(M)
        return self._matrices[name]

    def geometry(self, r, h1: float) -> PanelGeometry:
        rl = self.lines(r)
        rings = np.empty_like(rl)
        bound_an = None
        if self.split:
            # the bound lines on the cubic surface: linear interpolation between node rows puts
            # them O(h^2 curvature) off it, an O(h) error of the normal velocity they induce
            # at the collocation points h/2 away (invisible about the flat state)
            rings[:-1] = self._chord(rl, self.VB)
            t1 = self._chord(rl, self.DB)
            bound_an = np.cross(0.5 * (t1[:, :-1] + t1[:, 1:]), rings[:-1, 1:] - rings[:-1, :-1])
        else:
            rings[:-1] = 0.75 * rl[:-1] + 0.25 * rl[1:]
        rings[-1] = rl[-1]
        rings[-1, :, 0] += wake_offset(self.scheme) * _last(h1)
        colloc = self.colloc(r)
        e1 = self.colloc_d1(r)
        e2 = self.colloc_d2(r)
        cross = np.cross(e1, e2)
        dc = np.linalg.norm(e1, axis=-1)
        db = np.linalg.norm(e2, axis=-1)
        return PanelGeometry(
            rings=rings,
            collocation=colloc,
            normal=_unit(cross),
            tau1=e1 / dc[..., None],
            tau2=e2 / db[..., None],
            dc=dc,
            db=db,
            area=np.linalg.norm(cross, axis=-1),
            bound_an=bound_an,
        )
