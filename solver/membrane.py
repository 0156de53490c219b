"""Discrete stretching energy of the pre-strained membrane: energy, nodal force, stiffness.

Model (paper §2 and Appendix A, eqs. ws, strainTensor, nonlinearMembrane), nondimensional:
lengths by the half-chord L, so the material coordinates are alpha1 in [-1, 1] (chordwise,
downstream positive) and alpha2 in [-chi, chi] (spanwise); energy by rho_f U^2 L^3, force by
rho_f U^2 L^2. The stiffness is Ks = R3 / (1 - nu^2). The elastic energy is

    W = iint w dalpha1 dalpha2,
    w = Ks/2 [A e11^2 + B e22^2 + 2 nu C e11 e22 + 2 (1 - nu) C e12^2],

with g1 = d r/d alpha1, g2 = d r/d alpha2 and one of two strain laws (``strain``):

    "green_lagrange"  e11 = (g1.g1 - (1+e_c)^-2)/2,  e22 = (g2.g2 - (1+e_s)^-2)/2,  e12 = g1.g2/2,
                      A = (1+e_c)^4, B = (1+e_s)^4, C = (1+e_c)^2 (1+e_s)^2   (the paper's law);
    "linearized"      e11 = (g1.g1 - 1)/2 + e_c,      e22 = (g2.g2 - 1)/2 + e_s,      e12 = g1.g2/2,
                      A = B = C = 1                                           (the 2022 paper's).

-dw/dr is the force per unit material area of eq. nonlinearMembrane; the flat pre-strained
state r = (alpha1, alpha2, 0) carries the uniform tensions (per unit length)

    T0c = Ks (A e11 + nu C e22),   T0s = Ks (B e22 + nu C e11)   (strains of the flat state),

which are the paper's formulas T0c/T0s (green_lagrange) and Ks (e_c + nu e_s) (linearized).

Wrinkling (optional, ``wrinkling = "tension_field"``; the paper's membrane has none). Under
compression the bending-free law above is ill-posed (its short waves grow without bound, and a
discrete run blows up at the grid scale). Tension-field theory (Stein & Hedgepeth; Pipkin's
relaxed energy) replaces w, at each Gauss point, by its relaxation: with the principal Green
strains eps1 >= eps2 of the stress-free frame, w is unchanged while both principal stresses are
>= 0 (taut), 0 when eps1 <= 0 (slack), and Ks (1 - nu^2) eps1^2 / 2 otherwise (wrinkled: uniaxial
tension along the major strain axis, the compression carried by wrinkles below the grid scale).
The relaxed w is C1 in the strains, and equal to w wherever the membrane is in tension, so a run
that never compresses is the same run (to round-off: a different, generic kernel).

Bending (optional, ``bending`` = D > 0; the paper's membrane has none). A regularization of the
bending-free model: the linear Kirchhoff energy of the deflection z (small slopes),

    W_b = D/2 iint (d11 z + d22 z)^2 dalpha1 dalpha2,

discretized by the 5-point Laplacian at the interior nodes (i = 1 .. n_chord-1, j = 1 .. n_span-1)
weighted by the cell area h1 h2: W_b = D/2 h1 h2 |L z|^2, so K_b = D h1 h2 L^T L acts on z only
(clustered nodes: the three-point second difference of the nonuniform rows, each interior node
weighted by its lumped area).
With z = 0 on a fixed edge and no curvature row there this is the hinged (simply supported)
plate (the ghost-node reflection z_-1 = -z_1); at the free side edges of FRFR the rows stop one
node in (the discrete natural condition d22 z ~ 0 next to the edge). Its flat-state eigenvalues
in vacuo: R1 w^2 = T0c k1^2 + T0s k2^2 + D (k1^2 + k2^2)^2 to second order (tests).

Discretization. Bilinear (Q1) elements on the cells of a tensor-product node lattice (uniform, or
chordwise clustered toward the edges: ``chord_clustering``, solver.grid; each cell row has its own
length h1[i]), 2 x 2 Gauss
quadrature (exact for the flat-state linearization; no hourglass modes; no diagonal, so the
lattice and the energy are symmetric under alpha2 -> -alpha2). The discrete force is the exact
gradient of the discrete energy and the stiffness is its exact, symmetric Hessian.

Conventions.
    Nodes: ``r[i, j, :]`` of shape (n_chord+1, n_span+1, 3), float64; i chordwise with
        alpha1_i = -1 + 2 i / n_chord (uniform; solver.grid.chord_nodes when clustered), j spanwise
        with alpha2_j = -chi + 2 chi j / n_span.
    DOFs: the C-order flattening ``r.reshape(-1)``: index (i*(n_span+1) + j)*3 + k, k = x, y, z.
    Cell (i, j) has corners (i, j), (i+1, j), (i, j+1), (i+1, j+1) (local nodes 0..3).
    Force: ``force(r) = -dW/dr``, the total elastic force on each node (not per area); at fixed
        nodes it is minus the reaction of the support (e.g. the trailing-edge nodes of the flat
        state together feel -T0c * 2 chi in x).
    Stiffness: ``stiffness(r) = d^2W/dr^2`` (3N x 3N CSR, N the node count), so that
        force(r + dr) ~ force(r) - K dr.
    Mass: ``lumped_area`` gives nodal material areas (a quarter of each adjacent cell area, sum
        4 chi); the nodal mass is R1 * lumped_area, applied by the caller.
    Boundary conditions: :meth:`Membrane.free_mask` (FFFF / FRFR, in-plane motion free or frozen).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp
from numba import njit

from .diagnostics import node_weights
from .grid import chord_nodes, chord_panels, span_nodes

STRAIN_LAWS = ("green_lagrange", "linearized")
#: ``"none"``: the paper's law in compression too; ``"tension_field"``: compressive stresses
#: relaxed (:func:`_relaxed_point`)
WRINKLING = ("none", "tension_field")

_G = 1.0 / math.sqrt(3.0)  # 2-point Gauss abscissa on [-1, 1] (weights 1)


# ----- numba kernels ------------------------------------------------------------------------
# Material parameters are passed as mat = (Ks, nu, A, B, C, a1, a2), with e11 = g1.g1/2 - a1 and
# e22 = g2.g2/2 - a2 (a1 = (1+e_c)^-2/2 for green_lagrange, 1/2 - e_c for linearized).
#
# Cell geometry. In cell (i, j) the local node (ia, ja), ia, ja in {0, 1}, is lattice node
# (i+ia, j+ja), local index a = ia + 2 ja. The 2 x 2 Gauss points are (p, q), p, q in {0, 1}, at
# local abscissae xi_p, eta_q = -1/sqrt3, +1/sqrt3, weight wq = h1 h2 / 4 each. With the 1-D
# linear weights Wt[x, m] (of cell side m at abscissa x), the shape function of node (ia, ja) is
# Wt[p, ia] Wt[q, ja] and its derivatives at (p, q) are
#     D1 = s(ia) Wt[q, ja] / h1,    D2 = s(ja) Wt[p, ia] / h2,    s(0) = -1, s(1) = +1.
# Hence g1 = dr/dalpha1 depends on q only and g2 = dr/dalpha2 on p only: a cell has two of each.
# The energy kernel uses the generic tables D1[g, a], D2[g, a] (g = p + 2 q) instead; the force and
# stiffness kernels exploit the structure, and the tests check one against the other.


@njit(cache=True, fastmath=False)
def _energy_kernel(r, D1, D2, wq, mat):
    # D1 (nc, 4, 4), wq (nc,): per chordwise cell row (nonuniform alpha1 spacing)
    Ks, nu, A, B, C, a1, a2 = mat[0], mat[1], mat[2], mat[3], mat[4], mat[5], mat[6]
    nc = r.shape[0] - 1
    ns = r.shape[1] - 1
    W = 0.0
    for i in range(nc):
        for j in range(ns):
            for g in range(4):
                e11 = -a1
                e22 = -a2
                e12 = 0.0
                for k in range(3):
                    g1 = (
                        D1[i, g, 0] * r[i, j, k]
                        + D1[i, g, 1] * r[i + 1, j, k]
                        + D1[i, g, 2] * r[i, j + 1, k]
                        + D1[i, g, 3] * r[i + 1, j + 1, k]
                    )
                    g2 = (
                        D2[i, g, 0] * r[i, j, k]
                        + D2[i, g, 1] * r[i + 1, j, k]
                        + D2[i, g, 2] * r[i, j + 1, k]
                        + D2[i, g, 3] * r[i + 1, j + 1, k]
                    )
                    e11 += 0.5 * g1 * g1
                    e22 += 0.5 * g2 * g2
                    e12 += 0.5 * g1 * g2
                W += (
                    wq[i]
                    * 0.5
                    * Ks
                    * (
                        A * e11 * e11
                        + B * e22 * e22
                        + 2.0 * nu * C * e11 * e22
                        + 2.0 * (1.0 - nu) * C * e12 * e12
                    )
                )
    return W


@njit(cache=True, fastmath=False)
def _cell_kinematics(r, i, j, Wt, h1, h2, a1, a2, g1, g2, e11, e22):
    """g1[q, :], g2[p, :] of cell (i, j) and the normal strains e11[q], e22[p]; h1 (nc,) the
    chordwise cell lengths."""
    for x in range(2):
        e11[x] = -a1
        e22[x] = -a2
    for k in range(3):
        d10 = (r[i + 1, j, k] - r[i, j, k]) / h1[i]  # alpha1 differences along sides ja = 0, 1
        d11 = (r[i + 1, j + 1, k] - r[i, j + 1, k]) / h1[i]
        d20 = (r[i, j + 1, k] - r[i, j, k]) / h2  # alpha2 differences along sides ia = 0, 1
        d21 = (r[i + 1, j + 1, k] - r[i + 1, j, k]) / h2
        for x in range(2):
            g1[x, k] = Wt[x, 0] * d10 + Wt[x, 1] * d11
            g2[x, k] = Wt[x, 0] * d20 + Wt[x, 1] * d21
            e11[x] += 0.5 * g1[x, k] * g1[x, k]
            e22[x] += 0.5 * g2[x, k] * g2[x, k]


@njit(cache=True, fastmath=False)
def _force_stiffness_kernel(r, Wt, h1, h2, mat, pos, f, data, want_force, want_stiffness):
    """f = -dW/dr and data = CSR values of d^2W/dr^2 (each overwritten if wanted).

    pos[cell, 3a+k, 3b+l] is the CSR index of the entry (DOF k of local node a, DOF l of b).
    At a Gauss point (p, q), with S11 = Ks (A e11 + nu C e22), S22 = Ks (B e22 + nu C e11) and
    S12 = Ks (1-nu) C e12, dw/dg1 = S11 g1 + S12 g2, dw/dg2 = S22 g2 + S12 g1, and
        H11 = d2w/dg1dg1 = S11 I + Ks A g1 g1' + mu g2 g2',
        H22 = d2w/dg2dg2 = S22 I + Ks B g2 g2' + mu g1 g1',
        H12 = d2w/dg1dg2 = S12 I + Ks nu C g1 g2' + mu g2 g1',     mu = Ks (1-nu) C / 2.
    The 3 x 3 block of nodes a, b is sum_pq wq sum_mn Dm_a Dn_b Hmn. With the factored derivatives
    (see above) it reduces to three sets of cell sums,
        M11[ja, jb] = sum_pq Wt[q,ja] Wt[q,jb] wq H11 / h1^2,
        M22[ia, ib] = sum_pq Wt[p,ia] Wt[p,ib] wq H22 / h2^2,
        M12[ja, ib] = sum_pq Wt[q,ja] Wt[p,ib] wq H12 / (h1 h2),
        K_ab = s(ia)s(ib) M11[ja,jb] + s(ja)s(jb) M22[ia,ib] + s(ia)s(jb) M12[ja,ib] + s(ja)s(ib) M12[jb,ia]'.
    Only the upper triangle of the 12 x 12 cell matrix is computed and mirrored, so the element
    matrices, and the assembled matrix, are exactly symmetric. h1 (nc,): the chordwise cell
    lengths (h1 and wq per cell row).
    """
    Ks, nu, A, B, C, a1, a2 = mat[0], mat[1], mat[2], mat[3], mat[4], mat[5], mat[6]
    cA = Ks * A
    cB = Ks * B
    cN = Ks * nu * C
    mu = 0.5 * Ks * (1.0 - nu) * C
    nc = r.shape[0] - 1
    ns = r.shape[1] - 1
    if want_force:
        f[:] = 0.0
    if want_stiffness:
        data[:] = 0.0
    sg = np.array([-1.0, 1.0])
    g1 = np.empty((2, 3))  # g1[q, :]
    g2 = np.empty((2, 3))  # g2[p, :]
    e11 = np.empty(2)
    e22 = np.empty(2)
    S11 = np.empty((2, 2))  # [p, q]
    S22 = np.empty((2, 2))
    S12 = np.empty((2, 2))
    R1 = np.empty(2)
    R2 = np.empty(2)
    u = np.empty((2, 3))  # u[m] = sum_q Wt[q, m] g1[q]
    v = np.empty((2, 3))  # v[m] = sum_p Wt[p, m] g2[p]
    Q1 = np.empty((2, 3, 3))  # g1[q] g1[q]'
    Q2 = np.empty((2, 3, 3))  # g2[p] g2[p]'
    M11 = np.empty((2, 2, 3, 3))
    M22 = np.empty((2, 2, 3, 3))
    M12 = np.empty((2, 2, 3, 3))
    Ke = np.empty((12, 12))
    ci = 0
    for i in range(nc):
        for j in range(ns):
            _cell_kinematics(r, i, j, Wt, h1, h2, a1, a2, g1, g2, e11, e22)
            h1i = h1[i]
            wq = 0.25 * h1i * h2
            for p in range(2):
                for q in range(2):
                    e12 = 0.5 * (g1[q, 0] * g2[p, 0] + g1[q, 1] * g2[p, 1] + g1[q, 2] * g2[p, 2])
                    S11[p, q] = Ks * (A * e11[q] + nu * C * e22[p])
                    S22[p, q] = Ks * (B * e22[p] + nu * C * e11[q])
                    S12[p, q] = Ks * (1.0 - nu) * C * e12
            if want_force:
                for k in range(3):
                    for x in range(2):
                        # R1[q] = sum_p wq dw/dg1_k at (p, q); R2[p] = sum_q wq dw/dg2_k at (p, q)
                        R1[x] = wq * (
                            (S11[0, x] + S11[1, x]) * g1[x, k] + S12[0, x] * g2[0, k] + S12[1, x] * g2[1, k]
                        )
                        R2[x] = wq * (
                            (S22[x, 0] + S22[x, 1]) * g2[x, k] + S12[x, 0] * g1[0, k] + S12[x, 1] * g1[1, k]
                        )
                    for ja in range(2):
                        for ia in range(2):
                            f[i + ia, j + ja, k] -= sg[ia] / h1i * (
                                Wt[0, ja] * R1[0] + Wt[1, ja] * R1[1]
                            ) + sg[ja] / h2 * (Wt[0, ia] * R2[0] + Wt[1, ia] * R2[1])
            if not want_stiffness:
                continue
            for m in range(2):
                for k in range(3):
                    u[m, k] = Wt[0, m] * g1[0, k] + Wt[1, m] * g1[1, k]
                    v[m, k] = Wt[0, m] * g2[0, k] + Wt[1, m] * g2[1, k]
            for k in range(3):
                for l in range(3):
                    Q1[0, k, l] = g1[0, k] * g1[0, l]
                    Q1[1, k, l] = g1[1, k] * g1[1, l]
                    Q2[0, k, l] = g2[0, k] * g2[0, l]
                    Q2[1, k, l] = g2[1, k] * g2[1, l]
            c1 = wq / (h1i * h1i)
            c2 = wq / (h2 * h2)
            c3 = wq / (h1i * h2)
            for m in range(2):
                for n in range(2):
                    s3 = Wt[0, m] * (Wt[0, n] * S12[0, 0] + Wt[1, n] * S12[1, 0]) + Wt[1, m] * (
                        Wt[0, n] * S12[0, 1] + Wt[1, n] * S12[1, 1]
                    )
                    for k in range(3):
                        for l in range(3):
                            M12[m, n, k, l] = c3 * (cN * u[m, k] * v[n, l] + mu * v[n, k] * u[m, l])
                        M12[m, n, k, k] += c3 * s3
                    if n < m:  # M11 and M22 are symmetric in (m, n)
                        M11[m, n] = M11[n, m]
                        M22[m, n] = M22[n, m]
                        continue
                    w0 = Wt[0, m] * Wt[0, n]  # weights of the Gauss rows 0 and 1
                    w1 = Wt[1, m] * Wt[1, n]
                    s1 = w0 * (S11[0, 0] + S11[1, 0]) + w1 * (S11[0, 1] + S11[1, 1])
                    s2 = w0 * (S22[0, 0] + S22[0, 1]) + w1 * (S22[1, 0] + S22[1, 1])
                    for k in range(3):
                        for l in range(3):
                            M11[m, n, k, l] = c1 * (
                                2.0 * cA * (w0 * Q1[0, k, l] + w1 * Q1[1, k, l])
                                + mu * (w0 + w1) * (Q2[0, k, l] + Q2[1, k, l])
                            )
                            M22[m, n, k, l] = c2 * (
                                2.0 * cB * (w0 * Q2[0, k, l] + w1 * Q2[1, k, l])
                                + mu * (w0 + w1) * (Q1[0, k, l] + Q1[1, k, l])
                            )
                        M11[m, n, k, k] += c1 * s1
                        M22[m, n, k, k] += c2 * s2
            for a in range(4):
                ia, ja = a % 2, a // 2
                for b in range(a, 4):
                    ib, jb = b % 2, b // 2
                    c11 = sg[ia] * sg[ib]
                    c22 = sg[ja] * sg[jb]
                    c12 = sg[ia] * sg[jb]
                    c21 = sg[ja] * sg[ib]
                    for k in range(3):
                        for l in range(3):
                            Ke[3 * a + k, 3 * b + l] = (
                                c11 * M11[ja, jb, k, l]
                                + c22 * M22[ia, ib, k, l]
                                + c12 * M12[ja, ib, k, l]
                                + c21 * M12[jb, ia, l, k]
                            )
            for p in range(12):
                for q in range(p + 1, 12):
                    Ke[q, p] = Ke[p, q]
            for p in range(12):
                for q in range(12):
                    data[pos[ci, p, q]] += Ke[p, q]
            ci += 1


@njit(cache=True, fastmath=False)
def _relaxed_point(a, b, c, Ks, nu, grad, hess):
    """Tension-field (relaxed) energy density at one Gauss point, its gradient and Hessian.

    (a, b, c) = (E11, E22, E12) is the Green strain in the stress-free frame (orthonormal
    material axes of the unstrained sheet), where the law is isotropic St Venant-Kirchhoff,
    w = Ks/2 (a^2 + b^2 + 2 nu a b + 2 (1 - nu) c^2). With principal strains eps1 >= eps2:
    taut (eps2 + nu eps1 >= 0, both principal stresses >= 0): w unchanged; slack (eps1 <= 0):
    w = 0; wrinkled (otherwise): uniaxial tension along the major strain axis,
    w = Ks (1 - nu^2) eps1^2 / 2 (the compressive stress relaxed by sub-grid wrinkles). The
    relaxed w is C1 across the regime boundaries; its Hessian jumps there.
    """
    x = 0.5 * (a - b)
    R = math.sqrt(x * x + c * c)
    m = 0.5 * (a + b)
    e1 = m + R
    e2 = m - R
    for k in range(3):
        grad[k] = 0.0
        for l in range(3):
            hess[k, l] = 0.0
    if e2 + nu * e1 >= 0.0:  # taut
        grad[0] = Ks * (a + nu * b)
        grad[1] = Ks * (b + nu * a)
        grad[2] = 2.0 * Ks * (1.0 - nu) * c
        hess[0, 0] = Ks
        hess[1, 1] = Ks
        hess[0, 1] = Ks * nu
        hess[1, 0] = Ks * nu
        hess[2, 2] = 2.0 * Ks * (1.0 - nu)
        return 0.5 * Ks * (a * a + b * b + 2.0 * nu * a * b + 2.0 * (1.0 - nu) * c * c)
    if e1 <= 0.0:  # slack
        return 0.0
    # wrinkled: here e1 - e2 = 2 R > (1 + nu) e1 > 0
    Ew = Ks * (1.0 - nu * nu)
    d0 = 0.5 + 0.5 * x / R  # d eps1 / d(a, b, c)
    d1 = 0.5 - 0.5 * x / R
    d2 = c / R
    R3 = R * R * R
    s = Ew * e1 / R3  # eps1 times the Hessian of R in (a, b, c)
    grad[0] = Ew * e1 * d0
    grad[1] = Ew * e1 * d1
    grad[2] = Ew * e1 * d2
    dd = (d0, d1, d2)
    for k in range(3):
        for l in range(3):
            hess[k, l] = Ew * dd[k] * dd[l]
    hess[0, 0] += 0.25 * s * c * c
    hess[1, 1] += 0.25 * s * c * c
    hess[0, 1] -= 0.25 * s * c * c
    hess[1, 0] -= 0.25 * s * c * c
    hess[0, 2] -= 0.5 * s * x * c
    hess[2, 0] -= 0.5 * s * x * c
    hess[1, 2] += 0.5 * s * x * c
    hess[2, 1] += 0.5 * s * x * c
    hess[2, 2] += s * x * x
    return 0.5 * Ew * e1 * e1


@njit(cache=True, fastmath=False)
def _relaxed_kernel(r, D1, D2, wq, mat, pos, f, data, want_force, want_stiffness):
    """Energy, f = -dW/dr and the CSR values of d^2W/dr^2 of the tension-field membrane.

    The generic form (per Gauss point g = p + 2 q: g1 = sum_a D1[i, g, a] r_a, likewise g2),
    with the strains mapped to the stress-free frame, a = P e11, b = Q e22, c = sqrt(PQ) e12
    (P = sqrt(A), Q = sqrt(B); P = Q = 1 for the linearized law). With h = d2w/d(a,b,c)^2 and
    S11 = P w_a, S22 = Q w_b, S12 = sqrt(PQ) w_c / 2 (the stresses of _force_stiffness_kernel
    when taut): dw/dg1 = S11 g1 + S12 g2, dw/dg2 = S22 g2 + S12 g1 and
        H11 = S11 I + h_aa P^2 g1 g1' + h_cc PQ/4 g2 g2' + h_ac P sqrt(PQ)/2 (g1 g2' + g2 g1'),
        H22 = S22 I + h_bb Q^2 g2 g2' + h_cc PQ/4 g1 g1' + h_bc Q sqrt(PQ)/2 (g1 g2' + g2 g1'),
        H12 = S12 I + h_ab PQ g1 g2' + h_ac P sqrt(PQ)/2 g1 g1' + h_bc Q sqrt(PQ)/2 g2 g2'
              + h_cc PQ/4 g2 g1'.
    Returns W; f and data are overwritten if wanted (as _force_stiffness_kernel).
    """
    Ks, nu, A, B, C, a1, a2 = mat[0], mat[1], mat[2], mat[3], mat[4], mat[5], mat[6]
    P = math.sqrt(A)
    Q = math.sqrt(B)
    H = math.sqrt(C)
    nc = r.shape[0] - 1
    ns = r.shape[1] - 1
    if want_force:
        f[:] = 0.0
    if want_stiffness:
        data[:] = 0.0
    g1 = np.empty(3)
    g2 = np.empty(3)
    grad = np.empty(3)
    hess = np.empty((3, 3))
    H11 = np.empty((3, 3))
    H22 = np.empty((3, 3))
    H12 = np.empty((3, 3))
    Ke = np.empty((12, 12))
    ii = (0, 1, 0, 1)
    jj = (0, 0, 1, 1)
    W = 0.0
    ci = 0
    for i in range(nc):
        for j in range(ns):
            if want_stiffness:
                Ke[:, :] = 0.0
            for g in range(4):
                for k in range(3):
                    g1[k] = 0.0
                    g2[k] = 0.0
                    for n in range(4):
                        x = r[i + ii[n], j + jj[n], k]
                        g1[k] += D1[i, g, n] * x
                        g2[k] += D2[i, g, n] * x
                e11 = 0.5 * (g1[0] * g1[0] + g1[1] * g1[1] + g1[2] * g1[2]) - a1
                e22 = 0.5 * (g2[0] * g2[0] + g2[1] * g2[1] + g2[2] * g2[2]) - a2
                e12 = 0.5 * (g1[0] * g2[0] + g1[1] * g2[1] + g1[2] * g2[2])
                W += wq[i] * _relaxed_point(P * e11, Q * e22, H * e12, Ks, nu, grad, hess)
                S11 = P * grad[0]
                S22 = Q * grad[1]
                S12 = 0.5 * H * grad[2]
                if want_force:
                    for k in range(3):
                        t1 = S11 * g1[k] + S12 * g2[k]
                        t2 = S22 * g2[k] + S12 * g1[k]
                        for n in range(4):
                            f[i + ii[n], j + jj[n], k] -= wq[i] * (D1[i, g, n] * t1 + D2[i, g, n] * t2)
                if not want_stiffness:
                    continue
                caa = hess[0, 0] * P * P
                cbb = hess[1, 1] * Q * Q
                ccc = 0.25 * hess[2, 2] * P * Q
                cab = hess[0, 1] * P * Q
                cac = 0.5 * hess[0, 2] * P * H
                cbc = 0.5 * hess[1, 2] * Q * H
                for k in range(3):
                    for l in range(3):
                        H11[k, l] = (
                            caa * g1[k] * g1[l] + ccc * g2[k] * g2[l] + cac * (g1[k] * g2[l] + g2[k] * g1[l])
                        )
                        H22[k, l] = (
                            cbb * g2[k] * g2[l] + ccc * g1[k] * g1[l] + cbc * (g1[k] * g2[l] + g2[k] * g1[l])
                        )
                        H12[k, l] = (
                            cab * g1[k] * g2[l]
                            + cac * g1[k] * g1[l]
                            + cbc * g2[k] * g2[l]
                            + ccc * g2[k] * g1[l]
                        )
                    H11[k, k] += S11
                    H22[k, k] += S22
                    H12[k, k] += S12
                for n in range(4):
                    p1, p2 = D1[i, g, n], D2[i, g, n]
                    for m in range(4):
                        q1, q2 = D1[i, g, m], D2[i, g, m]
                        for k in range(3):
                            for l in range(3):
                                Ke[3 * n + k, 3 * m + l] += wq[i] * (
                                    p1 * q1 * H11[k, l]
                                    + p2 * q2 * H22[k, l]
                                    + p1 * q2 * H12[k, l]
                                    + p2 * q1 * H12[l, k]
                                )
            if want_stiffness:
                for p in range(12):
                    for q in range(p + 1, 12):  # exactly symmetric (round-off of the two halves)
                        v = 0.5 * (Ke[p, q] + Ke[q, p])
                        Ke[p, q] = v
                        Ke[q, p] = v
                for p in range(12):
                    for q in range(12):
                        data[pos[ci, p, q]] += Ke[p, q]
            ci += 1
    return W


# ----- the membrane -------------------------------------------------------------------------


class Membrane:
    """Discrete elastic membrane on an (n_chord+1) x (n_span+1) node lattice (see module doc).

    Build with ``Membrane.from_case(case)`` or ``Membrane(n_chord, n_span, chi, e_c, e_s, nu, Ks,
    strain)``; e_c, e_s are the pre-strains (``Case.prestrain``), Ks = R3 / (1 - nu^2).

    Attributes: ``alpha1`` (n_chord+1,), ``alpha2`` (n_span+1,) node coordinates (chordwise
    clustered with ``chord_clustering`` > 0, solver.grid); ``h1`` (n_chord,) the chordwise cell
    lengths, ``h2`` the spanwise one; ``shape`` = (n_chord+1, n_span+1, 3); ``n_dof``; ``Kb_z`` the bending stiffness
    on the nodes' z (sparse, nodes i*(n_span+1)+j; None without bending); ``lumped_area``
    (n_chord+1, n_span+1), summing to 4 chi; ``T0c``, ``T0s`` the tensions of the flat state
    implied by (e_c, e_s) and the strain law; ``nnz`` of the stiffness pattern.
    """

    def __init__(
        self,
        n_chord: int,
        n_span: int,
        chi: float,
        e_c: float,
        e_s: float,
        nu: float,
        Ks: float,
        strain: str = "green_lagrange",
        bending: float = 0.0,
        chord_clustering: float = 0.0,
        wrinkling: str = "none",
    ):
        if strain not in STRAIN_LAWS:
            raise ValueError(f"strain = {strain!r}: allowed {STRAIN_LAWS}")
        if wrinkling not in WRINKLING:
            raise ValueError(f"wrinkling = {wrinkling!r}: allowed {WRINKLING}")
        self.wrinkling = wrinkling
        if n_chord < 1 or n_span < 1:
            raise ValueError("n_chord and n_span must be >= 1")
        if not bending >= 0.0:
            raise ValueError(f"bending = {bending!r}: must be >= 0")
        self.n_chord, self.n_span = int(n_chord), int(n_span)
        self.chi, self.e_c, self.e_s = float(chi), float(e_c), float(e_s)
        self.nu, self.Ks, self.strain = float(nu), float(Ks), strain
        nc, ns = self.n_chord, self.n_span
        self.shape = (nc + 1, ns + 1, 3)
        self.n_dof = 3 * (nc + 1) * (ns + 1)
        # written so that alpha2[n_span - j] == -alpha2[j] exactly (likewise alpha1): a state built
        # from them is exactly mirror symmetric
        self.chord_clustering = float(chord_clustering)
        self.alpha1 = chord_nodes(nc, self.chord_clustering)
        self.alpha2 = span_nodes(ns, self.chi)
        self.h1, self.h2 = chord_panels(nc, self.chord_clustering), 2.0 * self.chi / ns

        if strain == "green_lagrange":
            A, B = (1 + e_c) ** 4, (1 + e_s) ** 4
            C = (1 + e_c) ** 2 * (1 + e_s) ** 2
            a1, a2 = 0.5 / (1 + e_c) ** 2, 0.5 / (1 + e_s) ** 2
        else:
            A = B = C = 1.0
            a1, a2 = 0.5 - e_c, 0.5 - e_s
        self._mat = np.array([self.Ks, self.nu, A, B, C, a1, a2])
        # strains and tensions of the flat pre-strained state
        e11, e22 = 0.5 - a1, 0.5 - a2
        self.T0c = self.Ks * (A * e11 + self.nu * C * e22)
        self.T0s = self.Ks * (B * e22 + self.nu * C * e11)

        # shape-function derivatives at the 2x2 Gauss points, local nodes (0,0),(1,0),(0,1),(1,1)
        # (per chordwise cell row: the rows may differ in length)
        D1 = np.empty((nc, 4, 4))
        D2 = np.empty((nc, 4, 4))
        for g, (xi, eta) in enumerate([(-_G, -_G), (_G, -_G), (-_G, _G), (_G, _G)]):
            for a, (ia, ja) in enumerate([(0, 0), (1, 0), (0, 1), (1, 1)]):
                phi = (1 + xi) / 2 if ia else (1 - xi) / 2
                psi = (1 + eta) / 2 if ja else (1 - eta) / 2
                D1[:, g, a] = (1.0 if ia else -1.0) / self.h1 * psi
                D2[:, g, a] = (1.0 if ja else -1.0) / self.h2 * phi
        self._D1, self._D2 = D1, D2
        self._wq = self.h1 * self.h2 / 4.0
        # 1-D linear weights of cell side m at Gauss abscissa x (the factored form of D1, D2)
        self._Wt = np.array([[(1 + _G) / 2, (1 - _G) / 2], [(1 - _G) / 2, (1 + _G) / 2]])

        if self.chord_clustering == 0.0:  # (kept in this form: bit for bit the uniform runs)
            w1 = np.full(nc + 1, 2.0 / nc)
            w1[[0, -1]] *= 0.5
        else:  # half of each adjacent cell
            w1 = node_weights(self.alpha1)
        w2 = np.full(ns + 1, self.h2)
        w2[[0, -1]] *= 0.5
        #: trapezoidal weights of the chordwise and spanwise nodes (the lumped area's factors;
        #: also the quadrature of the run diagnostics, solver.simulation)
        self.w1, self.w2 = w1, w2
        self.lumped_area = np.outer(w1, w2)

        self._build_pattern()
        self.bending = float(bending)
        self.Kb_z, self._Kb_dof = self._bending_operator() if bending > 0 else (None, None)

    @classmethod
    def from_case(cls, case) -> Membrane:
        e_c, e_s = case.prestrain
        return cls(
            case.n_chord,
            case.n_span,
            case.chi,
            e_c,
            e_s,
            case.nu,
            case.Ks,
            case.strain,
            bending=case.bending,
            chord_clustering=case.chord_clustering,
            wrinkling=case.wrinkling,
        )

    def _bending_operator(self):
        """(K_b on the nodes' z, the same scattered on the 3N DOFs): D h1 h2 L^T L (module doc)."""
        nc, ns = self.n_chord, self.n_span

        def second_difference(n, h):  # interior rows 1 .. n-1 of the (n+1)-node lattice
            return sp.diags([1.0, -2.0, 1.0], [0, 1, 2], shape=(n - 1, n + 1)) / h**2

        def second_difference_nonuniform(h):  # the three-point d2/dx2 on cells h (n,)
            a, b = h[:-1], h[1:]
            return sp.diags(
                [2.0 / (a * (a + b)), -2.0 / (a * b), 2.0 / (b * (a + b))],
                [0, 1, 2],
                shape=(h.size - 1, h.size + 1),
            )

        def interior(n):
            return sp.eye(n + 1, format="csr")[1:-1]

        if self.chord_clustering == 0.0:
            L = sp.kron(second_difference(nc, 2.0 / nc), interior(ns)) + sp.kron(
                interior(nc), second_difference(ns, self.h2)
            )
            Kb = (self.bending * (2.0 / nc) * self.h2 * (L.T @ L)).tocsr()
        else:  # weighted by each interior node's area (its share of the adjacent cells)
            L = sp.kron(second_difference_nonuniform(self.h1), interior(ns)) + sp.kron(
                interior(nc), second_difference(ns, self.h2)
            )
            w = self.lumped_area[1:-1, 1:-1].reshape(-1)
            Kb = (self.bending * (L.T @ sp.diags(w) @ L)).tocsr()
        z = 3 * np.arange((nc + 1) * (ns + 1)) + 2
        Kc = Kb.tocoo()
        Kd = sp.csr_matrix((Kc.data, (z[Kc.row], z[Kc.col])), shape=(self.n_dof, self.n_dof))
        return Kb, Kd

    # ----- sparsity pattern (once) ------------------------------------------------------------
    def _build_pattern(self) -> None:
        nc, ns = self.n_chord, self.n_span
        i, j = np.meshgrid(np.arange(nc), np.arange(ns), indexing="ij")
        i, j = i.ravel(), j.ravel()  # cells in the kernel's loop order (i outer, j inner)
        nodes = np.stack(
            [i * (ns + 1) + j, (i + 1) * (ns + 1) + j, i * (ns + 1) + j + 1, (i + 1) * (ns + 1) + j + 1],
            axis=1,
        )
        dofs = (3 * nodes[:, :, None] + np.arange(3)).reshape(-1, 12)  # (cells, 12)
        rows = np.broadcast_to(dofs[:, :, None], (len(dofs), 12, 12)).ravel()
        cols = np.broadcast_to(dofs[:, None, :], (len(dofs), 12, 12)).ravel()
        n = self.n_dof
        pat = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
        pat.sum_duplicates()
        pat.sort_indices()
        self._indptr = pat.indptr.astype(np.int32)
        self._indices = pat.indices.astype(np.int32)
        # position of each (row, col) in the CSR value array: CSR entries, read row by row with
        # sorted columns, have increasing keys row * n + col, so a binary search finds them
        keys = rows.astype(np.int64) * n + cols
        csr_keys = np.repeat(np.arange(n, dtype=np.int64), np.diff(self._indptr)) * n + self._indices
        pos = np.searchsorted(csr_keys, keys)
        assert np.array_equal(csr_keys[pos], keys)
        self._pos = pos.reshape(len(dofs), 12, 12).astype(np.int32)
        self.nnz = int(self._indices.size)
        self._no_force = np.empty((1, 1, 1))  # placeholders for the outputs not asked for
        self._no_data = np.empty(1)

    # ----- state helpers ------------------------------------------------------------------------
    def reference(self) -> np.ndarray:
        """The flat pre-strained state r = (alpha1, alpha2, 0), shape (n_chord+1, n_span+1, 3)."""
        r = np.zeros(self.shape)
        r[:, :, 0] = self.alpha1[:, None]
        r[:, :, 1] = self.alpha2[None, :]
        return r

    def _check(self, r) -> np.ndarray:
        r = np.ascontiguousarray(r, dtype=np.float64)
        if r.shape != self.shape:
            r = r.reshape(self.shape)
        return r

    # ----- energy, force, stiffness -----------------------------------------------------------
    def energy(self, r) -> float:
        """Total discrete elastic energy W(r)."""
        r = self._check(r)
        if self.wrinkling == "tension_field":
            w = float(
                _relaxed_kernel(
                    r,
                    self._D1,
                    self._D2,
                    self._wq,
                    self._mat,
                    self._pos,
                    self._no_force,
                    self._no_data,
                    False,
                    False,
                )
            )
        else:
            w = float(_energy_kernel(r, self._D1, self._D2, self._wq, self._mat))
        if self.Kb_z is not None:
            z = r[:, :, 2].reshape(-1)
            w += 0.5 * float(z @ (self.Kb_z @ z))
        return w

    def force(self, r, out: np.ndarray | None = None) -> np.ndarray:
        """Elastic nodal force -dW/dr, shape (n_chord+1, n_span+1, 3) (written into ``out`` if
        given: a C-contiguous float64 array of that shape)."""
        if out is None:
            f = np.empty(self.shape)
        elif out.shape == self.shape and out.dtype == np.float64 and out.flags.c_contiguous:
            f = out
        else:
            raise ValueError(f"out must be a C-contiguous float64 array of shape {self.shape}")
        self._run(r, f, self._no_data, True, False)
        self._add_bending_force(r, f)
        return f

    def _add_bending_force(self, r, f) -> None:
        if self.Kb_z is not None:
            z = self._check(r)[:, :, 2].reshape(-1)
            f[:, :, 2] -= (self.Kb_z @ z).reshape(f.shape[:2])

    def _run(self, r, f, data, want_force, want_stiffness) -> None:
        if self.wrinkling == "tension_field":
            _relaxed_kernel(
                self._check(r),
                self._D1,
                self._D2,
                self._wq,
                self._mat,
                self._pos,
                f,
                data,
                want_force,
                want_stiffness,
            )
            return
        _force_stiffness_kernel(
            self._check(r),
            self._Wt,
            self.h1,
            self.h2,
            self._mat,
            self._pos,
            f,
            data,
            want_force,
            want_stiffness,
        )

    def _csr(self, data: np.ndarray) -> sp.csr_matrix:
        # fresh index arrays: a caller that edits the structure in place cannot corrupt the pattern
        K = sp.csr_matrix((data, self._indices.copy(), self._indptr.copy()), shape=(self.n_dof, self.n_dof))
        K.has_sorted_indices = True
        return K

    def stiffness(self, r) -> sp.csr_matrix:
        """Hessian d^2W/dr^2 as a symmetric (3N x 3N) CSR matrix (DOFs flattened as r.reshape(-1))."""
        data = np.empty(self.nnz)
        self._run(r, self._no_force, data, False, True)
        return self._with_bending(self._csr(data))

    def _with_bending(self, K: sp.csr_matrix) -> sp.csr_matrix:
        return K if self._Kb_dof is None else (K + self._Kb_dof).tocsr()

    def force_and_stiffness(self, r) -> tuple[np.ndarray, sp.csr_matrix]:
        """(force(r), stiffness(r)) in one pass over the cells."""
        f = np.empty(self.shape)
        data = np.empty(self.nnz)
        self._run(r, f, data, True, True)
        self._add_bending_force(r, f)
        return f, self._with_bending(self._csr(data))

    # ----- boundary conditions ----------------------------------------------------------------
    def free_mask(self, bc: str, inplane: bool = True) -> np.ndarray:
        """Boolean mask (n_chord+1, n_span+1, 3) of the unknown (free) DOFs.

        FFFF: interior nodes free (x, y, z); every boundary node fixed.
        FRFR: as FFFF, plus z of the side-edge nodes (j = 0 and j = n_span, 0 < i < n_chord);
              their x, y stay fixed (the paper's in-plane edge constraints).
        inplane=False: only the z components of those nodes are free.
        """
        if bc not in ("FFFF", "FRFR"):
            raise ValueError(f"bc = {bc!r}: allowed 'FFFF', 'FRFR'")
        m = np.zeros(self.shape, dtype=bool)
        m[1:-1, 1:-1, 2] = True
        if inplane:
            m[1:-1, 1:-1, :2] = True
        if bc == "FRFR":
            m[1:-1, [0, -1], 2] = True
        return m


def min_principal_tension(mem: Membrane, r) -> float:
    """Smallest principal in-plane stress over the cell centres (per unit reference length).

    The second Piola-Kirchhoff stress S^{ab} = dw/d(eps_ab) is evaluated at each cell centre
    (one-point, numpy; a diagnostic, not a hot path). Its eigenvalues have the signs of the
    physical principal tensions (congruent tensors), so a negative value means compression,
    where the bending-free membrane model is ill-posed (wrinkling).
    """
    r = np.asarray(r, dtype=float).reshape(mem.shape)
    Ks, nu, A, B, C, a1, a2 = mem._mat
    g1 = 0.5 * ((r[1:, 1:] - r[:-1, 1:]) + (r[1:, :-1] - r[:-1, :-1])) / mem.h1[:, None, None]
    g2 = 0.5 * ((r[1:, 1:] - r[1:, :-1]) + (r[:-1, 1:] - r[:-1, :-1])) / mem.h2
    e11 = 0.5 * np.einsum("ijk,ijk->ij", g1, g1) - a1
    e22 = 0.5 * np.einsum("ijk,ijk->ij", g2, g2) - a2
    e12 = 0.5 * np.einsum("ijk,ijk->ij", g1, g2)
    S11 = Ks * (A * e11 + nu * C * e22)
    S22 = Ks * (B * e22 + nu * C * e11)
    S12 = Ks * (1.0 - nu) * C * e12
    mean = 0.5 * (S11 + S22)
    rad = np.sqrt(0.25 * (S11 - S22) ** 2 + S12**2)
    return float(np.min(mean - rad))
