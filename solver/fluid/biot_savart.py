"""Biot-Savart kernels for straight vortex segments and vortex-ring lattices (numba).

Conventions
-----------
Nondimensional as the rest of the solver: lengths by the half-chord L, velocities by U.
A segment runs from A to B and carries circulation Gamma; the sense of rotation follows the
right-hand rule about the direction A -> B. With r1 = P - A, r2 = P - B, r0 = B - A the induced
velocity is (Katz & Plotkin, "Low-Speed Aerodynamics", eq. 10.115)

    u(P) = Gamma/(4 pi) * (r1 x r2) / |r1 x r2|^2 * r0 . (r1/|r1| - r2/|r2|),

whose magnitude is Gamma/(4 pi h) (cos th1 - cos th2), h the distance of P from the line AB.

Regularization (Rankine core)
-----------------------------
The denominator |r1 x r2|^2 = h^2 |r0|^2 is replaced by |r0|^2 max(h^2, core^2), i.e. the
exact velocity is multiplied by min(1, h^2/core^2): the field is EXACT (bit-for-bit the formula
above) wherever the point is farther than ``core`` from the segment's line, and inside that
cylinder it decays linearly to zero on the line (solid-body rotation of a Rankine vortex). A
point ON a segment (the self-induced case) therefore gets exactly zero, which is the principal
value for a straight filament; a point at an end point or a zero-length segment also gets zero
(the norms are guarded). ``core`` is an absolute length in half-chords; the solver's default
(1e-3) is 25 times smaller than the smallest collocation-to-segment distance of the default
20 x 40 lattice, so it never acts in normal use and only guards degenerate geometry.

Layout
------
Points are (P, 3) arrays. Segment end points are (S, 3) in the public API and are transposed
to structure-of-arrays (3, S) before the inner loop, which is branch-free (the core is a max).
Vortex-ring LATTICES are given by their corner nodes, an (m+1, n+1, 3) array: ring (i, j) has
corners nodes[i, j] -> nodes[i, j+1] -> nodes[i+1, j+1] -> nodes[i+1, j] (and back), so a
positive ring strength points its "leading" segment (row i) from column j to column j+1. Each
lattice segment is evaluated once (shared segments are not recomputed), and the unit vectors
from a point to the nodes are computed once per node, not twice per segment. Lattices are
streamed row by row, so the scratch memory per point is two node rows.

Every kernel has a serial and a ``parallel=True`` (numba prange over the evaluation points)
variant, chosen with the ``parallel`` keyword; use the parallel one for large single cases and
the serial one when many cases share a machine.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

FOUR_PI = 4.0 * np.pi
_TINY = 1e-300  # guards 0/0 for degenerate (zero-length or point-on-end) segments
_TINY_R2 = 1e-200  # guards 1/|r| at a node

_JIT = dict(cache=True, fastmath=True, nogil=True)


def _jit_kernel(fn, name, parallel):
    """Compile one variant of a kernel. The serial and parallel variants come from the same
    Python source, and numba's on-disk cache is keyed by the function's qualified name, not by
    the ``parallel`` flag, so each variant gets its own name (and cache file)."""
    fn.__name__ = fn.__qualname__ = f"{name}_{'parallel' if parallel else 'serial'}"
    return njit(parallel=parallel, **_JIT)(fn)


# ----- the segment formula ---------------------------------------------------------------------


@njit(inline="always", **_JIT)
def _segment(d1x, d1y, d1z, e1x, e1y, e1z, d2x, d2y, d2z, e2x, e2y, e2z, core2):
    """4 pi x velocity per unit strength of the segment A -> B at P.

    d1 = P - A, d2 = P - B and e1, e2 their unit vectors (zero where |d| = 0).
    """
    r0x = d1x - d2x
    r0y = d1y - d2y
    r0z = d1z - d2z
    cx = d1y * d2z - d1z * d2y
    cy = d1z * d2x - d1x * d2z
    cz = d1x * d2y - d1y * d2x
    c2 = cx * cx + cy * cy + cz * cz
    den = max(c2, core2 * (r0x * r0x + r0y * r0y + r0z * r0z), _TINY)
    f = (r0x * (e1x - e2x) + r0y * (e1y - e2y) + r0z * (e1z - e2z)) / den
    return cx * f, cy * f, cz * f


@njit(inline="always", **_JIT)
def _unit(dx, dy, dz):
    inv = 1.0 / np.sqrt(max(dx * dx + dy * dy + dz * dz, _TINY_R2))
    return dx * inv, dy * inv, dz * inv


# ----- arbitrary segments ----------------------------------------------------------------------


def _make_segments_velocity(parallel):
    def kernel(points, a, b, gamma, core, out):
        core2 = core * core
        n_seg = a.shape[1]
        for p in prange(points.shape[0]):
            px, py, pz = points[p, 0], points[p, 1], points[p, 2]
            ux = 0.0
            uy = 0.0
            uz = 0.0
            for s in range(n_seg):
                d1x, d1y, d1z = px - a[0, s], py - a[1, s], pz - a[2, s]
                d2x, d2y, d2z = px - b[0, s], py - b[1, s], pz - b[2, s]
                e1x, e1y, e1z = _unit(d1x, d1y, d1z)
                e2x, e2y, e2z = _unit(d2x, d2y, d2z)
                vx, vy, vz = _segment(d1x, d1y, d1z, e1x, e1y, e1z, d2x, d2y, d2z, e2x, e2y, e2z, core2)
                g = gamma[s]
                ux += g * vx
                uy += g * vy
                uz += g * vz
            out[p, 0] = ux / FOUR_PI
            out[p, 1] = uy / FOUR_PI
            out[p, 2] = uz / FOUR_PI

    return _jit_kernel(kernel, "segments_velocity", parallel)


def _make_segments_influence(parallel):
    def kernel(points, a, b, core, out):
        core2 = core * core
        n_seg = a.shape[1]
        for p in prange(points.shape[0]):
            px, py, pz = points[p, 0], points[p, 1], points[p, 2]
            for s in range(n_seg):
                d1x, d1y, d1z = px - a[0, s], py - a[1, s], pz - a[2, s]
                d2x, d2y, d2z = px - b[0, s], py - b[1, s], pz - b[2, s]
                e1x, e1y, e1z = _unit(d1x, d1y, d1z)
                e2x, e2y, e2z = _unit(d2x, d2y, d2z)
                vx, vy, vz = _segment(d1x, d1y, d1z, e1x, e1y, e1z, d2x, d2y, d2z, e2x, e2y, e2z, core2)
                out[p, s, 0] = vx / FOUR_PI
                out[p, s, 1] = vy / FOUR_PI
                out[p, s, 2] = vz / FOUR_PI

    return _jit_kernel(kernel, "segments_influence", parallel)


# ----- vortex-ring lattices --------------------------------------------------------------------


@njit(inline="always", **_JIT)
def _node_row(px, py, pz, nodes, k, d, e):
    """d[:, j] = P - nodes[k, j] and e[:, j] its unit vector (scratch rows are (3, n+1))."""
    for j in range(nodes.shape[1]):
        dx = px - nodes[k, j, 0]
        dy = py - nodes[k, j, 1]
        dz = pz - nodes[k, j, 2]
        inv = 1.0 / np.sqrt(max(dx * dx + dy * dy + dz * dz, _TINY_R2))
        d[0, j] = dx
        d[1, j] = dy
        d[2, j] = dz
        e[0, j] = dx * inv
        e[1, j] = dy * inv
        e[2, j] = dz * inv


@njit(inline="always", **_JIT)
def _seg_rows(dA, eA, jA, dB, eB, jB, core2):
    return _segment(
        dA[0, jA],
        dA[1, jA],
        dA[2, jA],
        eA[0, jA],
        eA[1, jA],
        eA[2, jA],
        dB[0, jB],
        dB[1, jB],
        dB[2, jB],
        eB[0, jB],
        eB[1, jB],
        eB[2, jB],
        core2,
    )


@njit(inline="always", **_JIT)
def _span_row(d, e, core2, out):
    """out[:, j] = 4 pi x velocity of the spanwise segment node j -> j+1 of one node row."""
    for j in range(out.shape[1]):
        vx, vy, vz = _seg_rows(d, e, j, d, e, j + 1, core2)
        out[0, j] = vx
        out[1, j] = vy
        out[2, j] = vz


def _make_lattice_influence(parallel):
    def kernel(points, nodes, core, out):
        # out[p, i, j, :] = velocity at point p per unit strength of ring (i, j). Per point the
        # segments of one chordwise row are evaluated into scratch rows (spanwise lines k and
        # k+1, chordwise segments between them), then each ring is its four segments:
        # + leading (k, j) - trailing (k+1, j) - side j + side j+1 (1.45x faster than
        # accumulating every segment into its two rings)
        core2 = core * core
        m = nodes.shape[0] - 1
        n = nodes.shape[1] - 1
        c = 1.0 / FOUR_PI
        for p in prange(points.shape[0]):
            px, py, pz = points[p, 0], points[p, 1], points[p, 2]
            d0 = np.empty((3, n + 1))
            e0 = np.empty((3, n + 1))
            d1 = np.empty((3, n + 1))
            e1 = np.empty((3, n + 1))
            vs = np.empty((3, n))  # spanwise segments of line k
            vs_next = np.empty((3, n))  # ... of line k + 1
            vc = np.empty((3, n + 1))  # chordwise segments k -> k + 1
            _node_row(px, py, pz, nodes, 0, d0, e0)
            _span_row(d0, e0, core2, vs)
            for k in range(m):
                _node_row(px, py, pz, nodes, k + 1, d1, e1)
                for j in range(n + 1):
                    vx, vy, vz = _seg_rows(d0, e0, j, d1, e1, j, core2)
                    vc[0, j] = vx
                    vc[1, j] = vy
                    vc[2, j] = vz
                _span_row(d1, e1, core2, vs_next)
                for j in range(n):
                    for q in range(3):
                        out[p, k, j, q] = (((vs[q, j] - vc[q, j]) + vc[q, j + 1]) - vs_next[q, j]) * c
                vs, vs_next = vs_next, vs
                d0, d1 = d1, d0
                e0, e1 = e1, e0

    return _jit_kernel(kernel, "lattice_influence", parallel)


def _make_lattice_velocity(parallel):
    def kernel(points, nodes, g_span, g_chord, core, out):
        # g_span (m+1, n): net strength of spanwise segment (k, j): nodes[k,j] -> nodes[k,j+1]
        # g_chord (m, n+1): net strength of chordwise segment (k, j): nodes[k,j] -> nodes[k+1,j]
        core2 = core * core
        m = nodes.shape[0] - 1
        n = nodes.shape[1] - 1
        for p in prange(points.shape[0]):
            px, py, pz = points[p, 0], points[p, 1], points[p, 2]
            d0 = np.empty((3, n + 1))
            e0 = np.empty((3, n + 1))
            d1 = np.empty((3, n + 1))
            e1 = np.empty((3, n + 1))
            ux = 0.0
            uy = 0.0
            uz = 0.0
            _node_row(px, py, pz, nodes, 0, d0, e0)
            for k in range(m + 1):
                for j in range(n):
                    vx, vy, vz = _seg_rows(d0, e0, j, d0, e0, j + 1, core2)
                    g = g_span[k, j]
                    ux += g * vx
                    uy += g * vy
                    uz += g * vz
                if k == m:
                    break
                _node_row(px, py, pz, nodes, k + 1, d1, e1)
                for j in range(n + 1):
                    vx, vy, vz = _seg_rows(d0, e0, j, d1, e1, j, core2)
                    g = g_chord[k, j]
                    ux += g * vx
                    uy += g * vy
                    uz += g * vz
                d0, d1 = d1, d0
                e0, e1 = e1, e0
            out[p, 0] = ux / FOUR_PI
            out[p, 1] = uy / FOUR_PI
            out[p, 2] = uz / FOUR_PI

    return _jit_kernel(kernel, "lattice_velocity", parallel)


_KERNELS = {
    name: (make(False), make(True))
    for name, make in (
        ("segments_velocity", _make_segments_velocity),
        ("segments_influence", _make_segments_influence),
        ("lattice_influence", _make_lattice_influence),
        ("lattice_velocity", _make_lattice_velocity),
    )
}


def _kernel(name, parallel):
    return _KERNELS[name][1 if parallel else 0]


# ----- public API ------------------------------------------------------------------------------


def _points(points):
    pts = np.ascontiguousarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"points must have shape (P, 3), got {pts.shape}")
    return pts


def _soa(x, name):
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"{name} must have shape (S, 3), got {x.shape}")
    return np.ascontiguousarray(x.T)


def segments_velocity(points, a, b, gamma, core=1e-3, *, parallel=False):
    """Velocity (P, 3) induced at ``points`` by segments a[s] -> b[s] of strengths gamma[s]."""
    pts = _points(points)
    aa, bb = _soa(a, "a"), _soa(b, "b")
    g = np.ascontiguousarray(gamma, dtype=np.float64).reshape(-1)
    if aa.shape != bb.shape or g.shape[0] != aa.shape[1]:
        raise ValueError("a, b and gamma must describe the same number of segments")
    out = np.empty((pts.shape[0], 3))
    _kernel("segments_velocity", parallel)(pts, aa, bb, g, float(core), out)
    return out


def segments_influence(points, a, b, core=1e-3, *, parallel=False):
    """Velocity per unit strength (P, S, 3) of each segment a[s] -> b[s] at each point."""
    pts = _points(points)
    aa, bb = _soa(a, "a"), _soa(b, "b")
    if aa.shape != bb.shape:
        raise ValueError("a and b must have the same shape")
    out = np.empty((pts.shape[0], aa.shape[1], 3))
    _kernel("segments_influence", parallel)(pts, aa, bb, float(core), out)
    return out


def _nodes(nodes):
    nd = np.ascontiguousarray(nodes, dtype=np.float64)
    if nd.ndim != 3 or nd.shape[2] != 3 or nd.shape[0] < 2 or nd.shape[1] < 2:
        raise ValueError(f"lattice nodes must have shape (m+1, n+1, 3), m, n >= 1; got {nd.shape}")
    return nd


def lattice_influence(points, nodes, core=1e-3, *, parallel=False):
    """Velocity per unit ring strength (P, m, n, 3) of the ring lattice with corner ``nodes``.

    Ring (i, j) circulates nodes[i,j] -> nodes[i,j+1] -> nodes[i+1,j+1] -> nodes[i+1,j].
    """
    pts = _points(points)
    nd = _nodes(nodes)
    out = np.empty((pts.shape[0], nd.shape[0] - 1, nd.shape[1] - 1, 3))
    _kernel("lattice_influence", parallel)(pts, nd, float(core), out)
    return out


def lattice_segment_strengths(gamma):
    """Net segment strengths of a ring lattice with ring strengths gamma (m, n).

    Returns (g_span (m+1, n), g_chord (m, n+1)): spanwise segment (k, j) is shared by ring
    (k, j) (its leading segment, +) and ring (k-1, j) (its trailing segment, -); chordwise
    segment (k, j) by ring (k, j-1) (+) and ring (k, j) (-).
    """
    g = np.asarray(gamma, dtype=np.float64)
    m, n = g.shape
    g_span = np.zeros((m + 1, n))
    g_span[:m] += g
    g_span[1:] -= g
    g_chord = np.zeros((m, n + 1))
    g_chord[:, 1:] += g
    g_chord[:, :n] -= g
    return g_span, g_chord


def lattice_velocity(points, nodes, gamma, core=1e-3, *, parallel=False):
    """Velocity (P, 3) at ``points`` of the ring lattice ``nodes`` with ring strengths (m, n)."""
    pts = _points(points)
    nd = _nodes(nodes)
    g = np.asarray(gamma, dtype=np.float64)
    if g.shape != (nd.shape[0] - 1, nd.shape[1] - 1):
        raise ValueError(f"gamma shape {g.shape} does not match lattice nodes {nd.shape}")
    g_span, g_chord = lattice_segment_strengths(g)
    out = np.empty((pts.shape[0], 3))
    _kernel("lattice_velocity", parallel)(pts, nd, g_span, g_chord, float(core), out)
    return out


def ring_segments(nodes):
    """End points (a, b), each (4 m n, 3), of the four segments of every ring of a lattice,
    ring-major in the circulation order: leading, side j+1, trailing, side j. For tests and
    small problems (shared segments appear twice)."""
    nd = _nodes(nodes)
    c00, c01 = nd[:-1, :-1], nd[:-1, 1:]
    c11, c10 = nd[1:, 1:], nd[1:, :-1]
    a = np.stack([c00, c01, c11, c10], axis=2).reshape(-1, 3)
    b = np.stack([c01, c11, c10, c00], axis=2).reshape(-1, 3)
    return a, b


@njit(cache=True, nogil=True)
def normal_component(normals, influence):
    """A[p, q] = normals[p] . influence[p, q, :]: the normal velocity at point p per unit
    strength of ring q, from the (P, Q, 3) influence tensor and the (P, 3) unit normals (one
    pass over the tensor; einsum's batched-BLAS path was 3x slower on the (N, N, 3) layout)."""
    P, Q = influence.shape[0], influence.shape[1]
    out = np.empty((P, Q))
    for p in range(P):
        n0, n1, n2 = normals[p, 0], normals[p, 1], normals[p, 2]
        for q in range(Q):
            out[p, q] = n0 * influence[p, q, 0] + n1 * influence[p, q, 1] + n2 * influence[p, q, 2]
    return out


@njit(cache=True, nogil=True)
def induced_velocity(influence, gamma):
    """u[p] = sum_q influence[p, q, :] gamma[q]: the (P, 3) velocity of the ring strengths gamma
    (Q,) at the points of the (P, Q, 3) influence tensor, in one contiguous pass over it (the
    batched ``np.matmul(gamma, influence)`` takes ~2x as long on this layout)."""
    P, Q = influence.shape[0], influence.shape[1]
    out = np.empty((P, 3))
    for p in range(P):
        s0 = s1 = s2 = 0.0
        for q in range(Q):
            g = gamma[q]
            s0 += influence[p, q, 0] * g
            s1 += influence[p, q, 1] * g
            s2 += influence[p, q, 2] * g
        out[p, 0], out[p, 1], out[p, 2] = s0, s1, s2
    return out
