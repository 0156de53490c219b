"""Scalar and spanwise diagnostics of a membrane state (paper §4).

All take z (or r) on the node lattice, z[i, j] with i chordwise (alpha1 from -1 to 1) and j
spanwise (alpha2 from -chi to chi), and use trapezoidal weights, consistent with the lumped mass.
"""

from __future__ import annotations

import numpy as np


def z_center(z: np.ndarray) -> float:
    """z at (alpha1, alpha2) = (0, 0), bilinear between the nearest nodes for odd panel counts."""
    ni, nj = z.shape[0] - 1, z.shape[1] - 1
    i0, i1 = (ni // 2, ni // 2) if ni % 2 == 0 else (ni // 2, ni // 2 + 1)
    j0, j1 = (nj // 2, nj // 2) if nj % 2 == 0 else (nj // 2, nj // 2 + 1)
    return 0.25 * (z[i0, j0] + z[i1, j0] + z[i0, j1] + z[i1, j1])


def z_asymm(z: np.ndarray, w1: np.ndarray, w2: np.ndarray) -> float:
    """Spanwise asymmetry: int |z - z(alpha1, -alpha2)| / int |z| (paper eq. zasymmetry).

    Returns 0 for z == 0 identically.
    """
    W = np.outer(w1, w2)
    den = float(np.sum(W * np.abs(z)))
    if den == 0.0:
        return 0.0
    return float(np.sum(W * np.abs(z - z[:, ::-1]))) / den


def zc_mean(z: np.ndarray, w1: np.ndarray) -> np.ndarray:
    """Chordwise mean <z>_c(alpha2) = 1/2 int_{-1}^{1} z d alpha1, one value per spanwise node."""
    return 0.5 * (w1 @ z)


def node_weights(x: np.ndarray) -> np.ndarray:
    """Trapezoidal weights of the (possibly nonuniform) nodes x."""
    x = np.asarray(x, dtype=float)
    w = np.zeros_like(x)
    d = np.diff(x)
    w[:-1] += d / 2
    w[1:] += d / 2
    return w


def series(z: np.ndarray, alpha1: np.ndarray, alpha2: np.ndarray):
    """(z_center(t), z_asymm(t), zc_mean(t, j)) of a trajectory z(t, i, j) on the nodes alpha1,
    alpha2, with the definitions above and trapezoidal weights."""
    z = np.asarray(z, float)
    w1, w2 = node_weights(alpha1), node_weights(alpha2)
    zcen = np.array([z_center(zk) for zk in z])
    zasy = np.array([z_asymm(zk, w1, w2) for zk in z])
    zc = 0.5 * np.einsum("tij,i->tj", z, w1)
    return zcen, zasy, zc
