"""Linearizations of the vortex-lattice loads: the Jacobians the quasi-Newton stepper starts from.

Each function takes the :class:`~solver.fluid.lattice.VortexLattice` ``fl`` whose loads it
linearizes; DOFs are node-major, (i*(ns+1) + j)*3 + k (k = x, y, z), nodes flattened
i*(ns+1) + j as in :mod:`solver.fluid.geometry`. ``c_vel/dt`` and ``c_gam/dt`` are the leading
coefficients of the backward differences for the node velocity and dGamma/dt (BDF2: 3/2).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from . import biot_savart as bs
from .geometry import flat_nodes, panel_geometry
from .lattice import Evaluation, te_matrix


def flat_z_jacobian(fl, dt: float, U: float, c_vel: float = 1.5, c_gam: float = 1.5):
    """Exact dF_z/dz ((nc+1)(ns+1) square, nodes flattened i*(ns+1)+j) at the flat rest state.

    Linearization of ``evaluate`` about r = flat, Gamma = 0, no committed wake, the newest
    wake ring U*dt long, when the node velocity is v = (c_vel/dt) z + (history) and
    dGamma/dt = (c_gam/dt) Gamma + (history) (BDF2: c = 3/2). At that state [p] = 0, so
    only the change of Gamma contributes:
        dGamma = A0^-1 (U d1z_c + (c_vel/dt) z_c),
        dF_z,panel = A_ij ((c_gam/dt) dGamma_ij + U (dGamma_ij - dGamma_{i-1,j}) / dc_ij),
    distributed to the corners like the load.
    """
    nc, ns = fl.nc, fl.ns
    N, Nn = nc * ns, (nc + 1) * (ns + 1)
    geo = panel_geometry(flat_nodes(nc, ns, fl.chi, fl.chord_clustering), fl.h1, fl.h2, fl.stencil)
    K = fl.body_influence(geo, U * dt * (0.5 if fl.shed == "midpoint" else 1.0))
    A0 = K[..., 2].reshape(N, N)  # n = e_z
    eye = np.eye(Nn).reshape(nc + 1, ns + 1, Nn)
    S, G1 = fl.colloc_operators(eye)  # z and d1 z at the collocation points (n_x = -d1 z)
    dG = np.linalg.solve(A0, U * G1 + (c_vel / dt) * S).reshape(nc, ns, Nn)
    d1 = dG.copy()
    d1[1:] -= dG[:-1]
    unsteady = (c_gam / dt) * dG
    conv = U * d1 / geo.dc[..., None]
    if fl.stencil.split:  # split_te: the convective part on the bound vortex
        ring = fl.stencil.ring[:, None, None]
        return (
            fl.stencil.distribute(ring * geo.area[..., None] * unsteady)
            + fl.stencil.distribute_bound(geo.area[..., None] * conv)
        ).reshape(Nn, Nn)
    dp = (unsteady + conv).reshape(N, Nn)
    if fl.pressure == "te_zero":
        dp = te_matrix(nc, ns, fl.scheme) @ dp
    dFp = geo.area[..., None] * dp.reshape(nc, ns, Nn)
    return fl.stencil.distribute(dFp).reshape(Nn, Nn)


def load_stiffness(fl, r, dp):
    """dF/dr at fixed pressure jump dp: the follower-load part of the Jacobian (sparse).

    With F_panel = -[p] e1 x e2 (e1 = d1r h1, e2 = d2r h2 at the panel centre, so that
    |e1 x e2| is the panel area), d F_panel = -[p] (de1 x e2 + e1 x de2), distributed
    to the corners like the load. Returns a (3 Nn x 3 Nn) CSR matrix in the node-major DOF
    order (i*(ns+1) + j)*3 + k. It matters at large deflection, where [p] = O(1) turns
    with the surface; the flat-state Jacobians do not contain it.
    """

    nc, ns = fl.nc, fl.ns
    r = np.asarray(r, dtype=float)
    r00, r01, r10, r11 = r[:-1, :-1], r[:-1, 1:], r[1:, :-1], r[1:, 1:]
    e1 = 0.5 * (r10 + r11 - r00 - r01)
    e2 = 0.5 * (r01 - r00 + r11 - r10)
    # corners (di, dj) in the order 00, 01, 10, 11 and their weights in e1, e2
    corners = ((0, 0), (0, 1), (1, 0), (1, 1))
    c1 = (-0.5, -0.5, 0.5, 0.5)
    c2 = (-0.5, 0.5, -0.5, 0.5)

    def skew(v):  # (..., 3) -> (..., 3, 3), skew(v) @ w = v x w
        z = np.zeros(v.shape[:-1])
        return np.stack(
            [
                np.stack([z, -v[..., 2], v[..., 1]], -1),
                np.stack([v[..., 2], z, -v[..., 0]], -1),
                np.stack([-v[..., 1], v[..., 0], z], -1),
            ],
            -2,
        )

    S1, S2 = skew(e1), skew(e2)
    ii, jj = np.meshgrid(np.arange(nc), np.arange(ns), indexing="ij")
    rows, cols, vals = [], [], []
    k3 = np.arange(3)
    for a, (ai, aj) in enumerate(corners):
        # d F_panel / d r_a = -dp (-c1_a skew(e2) + c2_a skew(e1))
        blk = -np.asarray(dp)[..., None, None] * (-c1[a] * S2 + c2[a] * S1)  # (nc, ns, 3, 3)
        na = (ii + ai) * (ns + 1) + (jj + aj)
        for bi, bj in corners:
            wb = fl.w_trail if bi else fl.w_lead
            nb = (ii + bi) * (ns + 1) + (jj + bj)
            R = (3 * nb)[..., None, None] + k3[:, None]
            C = (3 * na)[..., None, None] + k3[None, :]
            rows.append(np.broadcast_to(R, blk.shape).ravel())
            cols.append(np.broadcast_to(C, blk.shape).ravel())
            vals.append(wb * blk.ravel())
    n = 3 * (nc + 1) * (ns + 1)
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))


def jacobian(
    fl,
    r,
    ev: Evaluation,
    dt: float,
    U: float,
    c_vel: float = 1.5,
    c_gam: float = 1.5,
    dofs=None,
    dtype=np.float64,
) -> np.ndarray:
    """Approximate dF/dr, dense (3Nn x 3Nn), node-major DOFs (i*(ns+1)+j)*3+k, about the
    surface r evaluated as ``ev`` (the initial quasi-Newton Jacobian at large deflection).

    Frozen influence matrix and wake; the node velocity enters as v = (c_vel/dt) r + history
    and dGamma/dt = (c_gam/dt) Gamma + history. Kept: the response of Gamma to the normal
    velocity (all three components through n) and to the turning of the normal in n . Q (Q the
    flow's tangential velocity relative to the membrane, q1 and q2 of ``ev``), the
    response of [p] to dGamma (unsteady and convective terms) and to the membrane's
    tangential velocity in Q . t1, Q . t2, and the follower load (:func:`load_stiffness`).
    At the flat state it reduces to :func:`flat_z_jacobian` in the z-z block.

    Assembled from sparse panel operators around one dense inverse: with panels p = i*ns + j,
    d[p] = -L dGamma + diag(e_k) S dr_k, dGamma = A^-1 (d rhs / dr_k) dr_k, and the load
    F_m = -P diag(area n_m) [p] (with pressure "te_zero", [p] -> E [p]: lattice.te_matrix),
    where L = (c_gam/dt) I + diag(q1/dc) D1 + diag(q2/db) D2 (the
    chordwise and spanwise differences of the pressure formula), S and G1 the node ->
    collocation value and slope operators, P the load distribution and
    e_k = (c_vel/dt)(tau1_k g1/dc + tau2_k g2/db) the tangential-velocity term. So
    J_mk = W_m (d rhs/dr_k) - P diag(area n_m e_k) S with W_m = P diag(area n_m) L A^-1: one
    N x N inverse and sparse products (20 x 40: ~10x faster than solving for all 3 Nn columns).

    ``dofs`` (sorted DOF indices): return only J[dofs][:, dofs], from the operators restricted to
    those rows and columns, without the full matrix (the stepper's free DOFs); ``dtype`` of the
    result (the stepper factors it in single precision). The result is in Fortran order (the transpose of the sparse-dense product
    that forms it), which LAPACK's LU factors in place.
    """
    nc, ns = fl.nc, fl.ns
    N, Nn = nc * ns, (nc + 1) * (ns + 1)
    geo = ev.geometry
    if fl.stencil.split and geo.bound_an is None:
        # an evaluation from another scheme or an older checkpoint: split_te's geometry at r
        geo = panel_geometry(np.asarray(r, dtype=float), fl.h1, fl.h2, fl.stencil)
    q1, q2 = (q.reshape(N) for q in ev.q)
    cv, cg = c_vel / dt, c_gam / dt
    K = fl.body_influence(geo, U * dt * (0.5 if fl.shed == "midpoint" else 1.0))
    nrm = geo.normal.reshape(N, 3)
    A = bs.normal_component(nrm, K.reshape(N, N, 3))
    S = fl.stencil.matrix("colloc")
    dc, db = geo.dc.reshape(N), geo.db.reshape(N)
    # chordwise backward difference (row 0: itself) and spanwise central difference (zero pad)
    D1 = sp.kron(sp.eye(nc) - sp.eye(nc, k=-1), sp.eye(ns))
    D2 = sp.kron(sp.eye(nc), 0.5 * (sp.eye(ns, k=1) - sp.eye(ns, k=-1)))
    split = fl.stencil.split  # split_te: the convective part (q1 D1) on the bound vortex
    if split:  # with the flow's tangential velocity there (Stencil.to_bound); Lc apart from L
        Mb = fl.stencil.matrix("to_bound")
        Lc = sp.diags(Mb @ q1 / dc) @ D1
        L = cg * sp.eye(N) + sp.diags(q2 / db) @ D2
    else:
        Lc = sp.diags(q1 / dc) @ D1
        L = cg * sp.eye(N) + Lc + sp.diags(q2 / db) @ D2
    E = te_matrix(nc, ns, fl.scheme) if fl.pressure == "te_zero" else None
    if E is not None:
        L = E @ L
    g = ev.gamma
    g1 = D1 @ g.reshape(N)
    g2 = D2 @ g.reshape(N)
    # (N, N) in the result's precision (single: half the time; the Jacobian is approximate).
    # scipy's inv (getrf + getri) takes a third of numpy's (gesv on the identity) here.
    Ainv = sla.inv(A.astype(dtype), check_finite=False)
    LAinv = np.asarray(L @ Ainv)
    LcAinv = np.asarray(Lc @ Ainv) if split else None
    P = fl.stencil.matrix("distribute")
    PB = fl.stencil.matrix("distribute_bound") if split else None
    # the unsteady and spanwise parts on the ring's area (split_ring; Stencil.ring)
    an = ((geo.area * fl.stencil.ring[:, None])[..., None] * geo.normal).reshape(N, 3)
    anb = geo.bound_an.reshape(N, 3) if split else None
    tau1, tau2 = geo.tau1.reshape(N, 3), geo.tau2.reshape(N, 3)
    dofs = np.arange(3 * Nn) if dofs is None else np.asarray(dofs)
    # the normal turns with the slopes: -dn . Q = q1 n . dE1 / dc + q2 n . dE2 / db (E1, E2: the
    # stencil's tangent operators; at the flat state this is the U n_z G1 of flat_z_jacobian)
    E1, E2 = fl.stencil.matrix("colloc_d1"), fl.stencil.matrix("colloc_d2")
    # Column operators per component k (N x Nn), interleaved to N x 3Nn in the node-major DOF
    # order (column node*3 + k), and row operators per load component m (Nn x N), interleaved
    # to 3Nn x N (row node*3 + m): J = W drhs - Pan eS [- PBan eSb] + load stiffness, so the
    # blocks J_mk land in place without a scatter.
    drhs, eS, eSb = [], [], []
    for k in range(3):
        drhs.append(
            sp.diags(cv * nrm[:, k]) @ S
            + sp.diags(nrm[:, k] * q1 / dc) @ E1
            + sp.diags(nrm[:, k] * q2 / db) @ E2
        )
        if split:
            e = cv * tau2[:, k] * g2 / db
        else:
            e = cv * (tau1[:, k] * g1 / dc + tau2[:, k] * g2 / db)
        eS.append(sp.diags(e) @ S if E is None else E @ (sp.diags(e) @ S))
        # split: the membrane's tangential velocity in q1, taken to the bound vortex
        if split:
            eSb.append(sp.diags(g1 / dc) @ Mb @ sp.diags(cv * tau1[:, k]) @ S)
    W = np.empty((3 * Nn, N), dtype=dtype)
    Pan, PBan = [], []
    for m in range(3):
        Wm = P @ (an[:, m : m + 1] * LAinv)  # (Nn, N)
        if split:
            Wm = Wm + PB @ (anb[:, m : m + 1] * LcAinv)
            PBan.append(PB @ sp.diags(anb[:, m]))
        W[m::3] = Wm
        Pan.append(P @ sp.diags(an[:, m]))
    Wsel = W[dofs]
    drhs_sel = _interleave_columns(drhs)[:, dofs].astype(dtype)
    # J = Wsel @ drhs_sel, formed as (drhs_sel^T Wsel^T)^T (sparse times dense, one product);
    # the transpose is a view (Fortran order, which the LU takes without a copy)
    Jt = np.asarray(drhs_sel.T.tocsr() @ np.ascontiguousarray(Wsel.T))
    J = Jt.astype(dtype, copy=False).T
    Jsp = -(_interleave_rows(Pan) @ _interleave_columns(eS))
    if split:
        Jsp = Jsp - _interleave_rows(PBan) @ _interleave_columns(eSb)
    Jsp = (Jsp + load_stiffness(fl, r, ev.dp)).tocsr()[dofs][:, dofs].tocoo()
    Jsp.sum_duplicates()
    J[Jsp.row, Jsp.col] += Jsp.data.astype(dtype)
    return J


def _interleave_columns(blocks):
    """[B_0, B_1, B_2] (each R x n, sparse) -> R x 3n with column 3c + k = column c of B_k."""
    n = blocks[0].shape[1]
    out = sp.hstack([b.tocsc() for b in blocks], format="csc")
    perm = np.arange(3 * n).reshape(3, n).T.reshape(-1)  # new column 3c + k <- old k n + c
    return out[:, perm]


def _interleave_rows(blocks):
    """[B_0, B_1, B_2] (each n x C, sparse) -> 3n x C with row 3r + m = row r of B_m."""
    n = blocks[0].shape[0]
    out = sp.vstack([b.tocsr() for b in blocks], format="csr")
    perm = np.arange(3 * n).reshape(3, n).T.reshape(-1)
    return out[perm]
