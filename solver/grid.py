"""Node coordinates of the membrane lattice (shared by the membrane and the vortex lattice).

Material coordinates, lengths by the half-chord L: alpha1 in [-1, 1] chordwise (leading edge
alpha1 = -1 at node row i = 0, trailing edge +1 at i = n_chord), alpha2 in [-chi, chi] spanwise.
Spanwise nodes are uniform. Chordwise nodes are uniform, or clustered toward both edges
(``Case.chord_clustering`` = c in [0, 1]):

    alpha1_i = (1 - c) (2 i / n - 1) - c cos(pi i / n),

a blend of uniform (c = 0, the default and the layout of solver <= 0.2) and full cosine
(Chebyshev-Lobatto, c = 1) spacing. Every blend is mirror symmetric about midchord and keeps a
node at alpha1 = 0 for even n; the edge panels shrink from 2/n (c = 0) to about pi^2/n^2 (c = 1).
"""

from __future__ import annotations

import numpy as np


def chord_nodes(n: int, clustering: float = 0.0) -> np.ndarray:
    """The n + 1 chordwise node coordinates alpha1_i (see the module doc), increasing."""
    if not 0.0 <= clustering <= 1.0:
        raise ValueError(f"clustering = {clustering!r}: must be in [0, 1]")
    uniform = (2.0 * np.arange(n + 1) - n) / n  # alpha1[n - i] == -alpha1[i] exactly
    if clustering == 0.0:
        return uniform
    cosine = -np.cos(np.pi * np.arange(n + 1) / n)
    x = (1.0 - clustering) * uniform + clustering * cosine
    # exact edges and exact mirror symmetry (cos rounds differently at i and n - i)
    x = 0.5 * (x - x[::-1])
    x[0], x[-1] = -1.0, 1.0
    if n % 2 == 0:
        x[n // 2] = 0.0
    return x


def span_nodes(n: int, chi: float) -> np.ndarray:
    """The n + 1 spanwise node coordinates alpha2_j = chi (2 j / n - 1), exactly antisymmetric."""
    return chi * (2.0 * np.arange(n + 1) - n) / n


def chord_panels(n: int, clustering: float = 0.0) -> np.ndarray:
    """The n chordwise panel (cell) lengths alpha1_{i+1} - alpha1_i; exactly 2/n when uniform."""
    if clustering == 0.0:
        return np.full(n, 2.0 / n)
    return np.diff(chord_nodes(n, clustering))
