"""Stand-alone linear model of the flat-state divergence threshold for discretization variants.

Same continuum problem and the same building blocks as solver/linear.py (Q1 membrane with 2x2
Gauss quadrature, vortex rings from solver.fluid.biot_savart, steady long wake), but every choice of
the spatial discretization is a parameter, so that variants can be compared before they are
implemented in the solver. For the variant that reproduces today's solver the result equals
solver.linear.divergence_threshold to round-off (checked in studies/panel-schemes/fidelity.py).

Variant parameters
    chord, span: node spacing, "uniform" or "cosine:a" (a in [0, 1]: blend
        x = (1 - a) x_uniform + a x_cosine of the node coordinates; "cosine" = a = 1).
    slope: "panel" (slope of the bilinear surface at the collocation point = panel average)
        or "lagrange:p" (derivative at the collocation point of the degree-p chordwise Lagrange
        interpolant through the p+1 nodes nearest to the panel).
    load: "colloc" (transpose of the bilinear interpolation at the collocation point: today's),
        "bound" (transpose of the bilinear interpolation at the bound-vortex line),
        "bound_lagrange:p" (transpose of the degree-p Lagrange interpolation there).
    fb, fc: fractions of the panel where the bound vortex and the collocation point sit
        (classic 1/4, 3/4).
"""

from __future__ import annotations

import time

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from solver.fluid import biot_savart as bs


def nodes_1d(n: int, spacing: str, half: float = 1.0) -> np.ndarray:
    u = (2.0 * np.arange(n + 1) - n) / n  # exactly antisymmetric
    if spacing == "uniform":
        return half * u
    kind, _, a = spacing.partition(":")
    a = float(a) if a else 1.0
    if kind != "cosine":
        raise ValueError(spacing)
    c = -np.cos(np.pi * np.arange(n + 1) / n)
    c = 0.5 * (c - c[::-1])  # exact antisymmetry
    return half * ((1 - a) * u + a * c)


def lagrange_rows(x: np.ndarray, pts: np.ndarray, panel: np.ndarray, p: int):
    """(value, derivative) interpolation matrices (len(pts) x len(x)) of the degree-p Lagrange
    interpolant through the p+1 nodes nearest to each panel (stencil clipped at the ends)."""
    n = len(x) - 1
    V = np.zeros((len(pts), n + 1))
    D = np.zeros((len(pts), n + 1))
    for k, (xp, i) in enumerate(zip(pts, panel)):
        lo = i - (p - 1) // 2
        if p % 2 == 0:  # even degree: one more node on the side the point is nearer to
            lo = i - (p // 2 - 1) if xp > 0.5 * (x[i] + x[i + 1]) else i - p // 2
        lo = min(max(lo, 0), n - p)
        st = np.arange(lo, lo + p + 1)
        xs = x[st]
        for a in range(p + 1):
            others = [b for b in range(p + 1) if b != a]
            den = np.prod([xs[a] - xs[b] for b in others])
            V[k, st[a]] = np.prod([xp - xs[b] for b in others]) / den
            d = 0.0
            for c in others:
                d += np.prod([xp - xs[b] for b in others if b != c])
            D[k, st[a]] = d / den
    return V, D


def linear_rows(x, pts, panel):
    n = len(x) - 1
    V = np.zeros((len(pts), n + 1))
    D = np.zeros((len(pts), n + 1))
    for k, (xp, i) in enumerate(zip(pts, panel)):
        h = x[i + 1] - x[i]
        s = (xp - x[i]) / h
        V[k, i], V[k, i + 1] = 1 - s, s
        D[k, i], D[k, i + 1] = -1 / h, 1 / h
    return V, D


def fe_1d(x):
    """1-D linear-element stiffness and consistent mass (2-point Gauss is exact)."""
    n = len(x) - 1
    h = np.diff(x)
    K = sp.lil_matrix((n + 1, n + 1))
    M = sp.lil_matrix((n + 1, n + 1))
    for i in range(n):
        K[i, i] += 1 / h[i]
        K[i + 1, i + 1] += 1 / h[i]
        K[i, i + 1] -= 1 / h[i]
        K[i + 1, i] -= 1 / h[i]
        M[i, i] += h[i] / 3
        M[i + 1, i + 1] += h[i] / 3
        M[i, i + 1] += h[i] / 6
        M[i + 1, i] += h[i] / 6
    return K.tocsr(), M.tocsr()


def threshold(
    nc,
    ns,
    chi=1.0,
    bc="FFFF",
    chord="uniform",
    span="uniform",
    slope="panel",
    load="colloc",
    fb=0.25,
    fc=0.75,
    core=1e-3,
    far=1e5,
    return_mode=False,
    inset=0.0,
    filt="",
):
    t0 = time.perf_counter()
    x = nodes_1d(nc, chord)
    y = nodes_1d(ns, span, chi)
    h = np.diff(x)
    xb = x[:-1] + fb * h  # bound-vortex lines (leading segment of ring i)
    xbl = np.concatenate([xb, [x[-1] + fb * h[-1]]])
    xc = x[:-1] + fc * h
    panel = np.arange(nc)
    # chordwise operators (nc x nc+1)
    if slope == "panel":
        _, Gx = linear_rows(x, xc, panel)
    else:
        _, Gx = lagrange_rows(x, xc, panel, int(slope.split(":")[1]))
    if load == "colloc":
        Tx, _ = linear_rows(x, xc, panel)
    elif load == "bound":
        Tx, _ = linear_rows(x, xb, panel)
    elif load.startswith("colloc_lagrange"):
        Tx, _ = lagrange_rows(x, xc, panel, int(load.split(":")[1]))
    else:
        Tx, _ = lagrange_rows(x, xb, panel, int(load.split(":")[1]))
    # chordwise 1-2-1 filter of the node field (interior rows), applied before the slope
    # ("g" in filt) and/or the load interpolation ("t" in filt)
    Pi = np.eye(nc + 1)
    for k in range(1, nc):
        Pi[k, k - 1 : k + 2] = (0.25, 0.5, 0.25)
    if "g" in filt:
        Gx = Gx @ Pi
    if "t" in filt:
        Tx = Tx @ Pi
    # spanwise: lattice lines on the node lines, the two tip lines inset by ``inset`` x the
    # outer panel width; collocation at the middle of each lattice panel, linear interpolation
    yl = y.copy()
    yl[0] += inset * (y[1] - y[0])
    yl[-1] -= inset * (y[-1] - y[-2])
    yc = 0.5 * (yl[:-1] + yl[1:])
    s_ = (yc - y[:-1]) / np.diff(y)
    Sy = np.zeros((ns, ns + 1))
    Sy[np.arange(ns), np.arange(ns)] = 1 - s_
    Sy[np.arange(ns), np.arange(ns) + 1] = s_
    dy = np.diff(yl)
    # influence (z component) with one long wake ring per strip
    rings = np.zeros((nc + 2, ns + 1, 3))
    rings[:-1, :, 0] = xbl[:, None]
    rings[-1, :, 0] = xbl[-1] + far
    rings[..., 1] = yl[None, :]
    pts = np.zeros((nc, ns, 3))
    pts[..., 0] = xc[:, None]
    pts[..., 1] = yc[None, :]
    infl = bs.lattice_influence(pts.reshape(-1, 3), rings, core)[..., 2]
    infl[:, nc - 1] += infl[:, nc]
    A0 = infl[:, :nc].reshape(nc * ns, nc * ns)
    lu = sla.lu_factor(A0, check_finite=False)
    G = sp.kron(sp.csr_matrix(Gx), sp.csr_matrix(Sy)).tocsr()  # slope at colloc (N x Nn)
    T = sp.kron(sp.csr_matrix(Tx), sp.csr_matrix(Sy)).tocsr()  # interpolation at load point
    Dc = sp.eye(nc) - sp.eye(nc, k=-1)
    Dl = sp.kron(Dc, sp.diags(dy)).tocsr()  # panel force per U^2: (Gam_i - Gam_{i-1}) dy_j
    Kx, Mx = fe_1d(x)
    Ky, My = fe_1d(y)
    L = (sp.kron(Kx, My) + sp.kron(Mx, Ky)).tocsr()
    fi = np.arange(1, nc)
    fj = np.arange(1, ns) if bc == "FFFF" else np.arange(0, ns + 1)
    free = (fi[:, None] * (ns + 1) + fj[None, :]).ravel()
    Lf = L[free][:, free].tocsc()
    Gf, Tf = G[:, free], T[:, free].T.tocsr()
    Llu = spla.splu(Lf)

    def As(z):
        gam = sla.lu_solve(lu, Gf @ z, check_finite=False)
        return Tf @ (Dl @ gam)

    n = len(free)
    if n <= 600:
        Amat = np.column_stack([As(e) for e in np.eye(n)])
        w, V = sla.eig(Amat, Lf.toarray())
    else:
        op = spla.LinearOperator((n, n), matvec=lambda z: Llu.solve(As(z)), dtype=float)
        w, V = spla.eigs(op, k=12, which="LR", tol=1e-12, maxiter=20000)
    real = np.abs(w.imag) < 1e-8 * np.abs(w).max()
    k = np.argmax(np.where(real, w.real, -np.inf))
    out = (float(w[k].real), time.perf_counter() - t0)
    if return_mode:
        return out + (np.real(V[:, k]), free)
    return out


if __name__ == "__main__":
    import sys

    for n in (8, 12, 16):
        print(n, threshold(n, 2 * n, **dict(a.split("=") for a in sys.argv[1:])))
