"""Biot-Savart kernels against closed forms, quadrature, and symmetry properties."""

import numpy as np
import pytest
from scipy.integrate import quad_vec

from solver.fluid import biot_savart as bs

RNG = np.random.default_rng(12345)


def closed_form_segment(p, a, b, gamma):
    """u = Gamma/(4 pi h) (cos th1 - cos th2) e, e = unit(r0 x r1): the textbook form."""
    r0, r1, r2 = b - a, p - a, p - b
    c = np.cross(r0, r1)
    h = np.linalg.norm(c) / np.linalg.norm(r0)
    cos1 = r0 @ r1 / (np.linalg.norm(r0) * np.linalg.norm(r1))
    cos2 = r0 @ r2 / (np.linalg.norm(r0) * np.linalg.norm(r2))
    return gamma / (4 * np.pi * h) * (cos1 - cos2) * c / np.linalg.norm(c)


def quadrature_segment(p, a, b, gamma):
    """Biot-Savart line integral Gamma/(4 pi) int dl x (p - l)/|p - l|^3 by adaptive quadrature."""
    dl = b - a

    def f(s):
        d = p - (a + s * dl)
        return np.cross(dl, d) / np.linalg.norm(d) ** 3

    val, _ = quad_vec(f, 0.0, 1.0, epsabs=1e-14, epsrel=1e-12)
    return gamma / (4 * np.pi) * val


def test_segment_matches_closed_form_and_quadrature():
    a = RNG.normal(size=(6, 3))
    b = a + RNG.normal(size=(6, 3))
    gamma = RNG.normal(size=6)
    pts = RNG.normal(size=(9, 3)) * 2
    infl = bs.segments_influence(pts, a, b, core=1e-8)
    for s in range(6):
        for p in range(9):
            cf = closed_form_segment(pts[p], a[s], b[s], gamma[s])
            qd = quadrature_segment(pts[p], a[s], b[s], gamma[s])
            np.testing.assert_allclose(gamma[s] * infl[p, s], cf, rtol=1e-12, atol=1e-14)
            np.testing.assert_allclose(cf, qd, rtol=1e-8, atol=1e-12)
    u = bs.segments_velocity(pts, a, b, gamma, core=1e-8)
    np.testing.assert_allclose(u, np.einsum("psk,s->pk", infl, gamma), rtol=1e-12, atol=1e-15)


def test_right_hand_rule():
    # segment along +z through the origin, point on +x: velocity along +y
    u = bs.segments_velocity([[1.0, 0, 0]], [[0, 0, -1.0]], [[0, 0, 1.0]], [1.0])
    assert u[0, 1] > 0 and abs(u[0, 0]) < 1e-15 and abs(u[0, 2]) < 1e-15
    np.testing.assert_allclose(u[0, 1], 1 / (4 * np.pi) * 2 / np.sqrt(2), rtol=1e-14)


def square_ring_axis(z, half_side, gamma):
    """On-axis velocity of a square ring (side 2a), counterclockwise seen from +z."""
    a = half_side
    return 2 * gamma * a * a / (np.pi * (a * a + z * z) * np.sqrt(2 * a * a + z * z))


@pytest.mark.parametrize("z", [0.0, 0.1, 0.7, 3.0, 25.0])
def test_square_ring_on_axis(z):
    a, gamma = 0.6, 1.7
    # lattice convention: nodes[i, j] with i along x, j along y; ring circulates
    # (x0,y0) -> (x0,y1) -> (x1,y1) -> (x1,y0): clockwise seen from +z => u_z = -closed form
    nodes = np.zeros((2, 2, 3))
    nodes[..., 0] = np.array([-a, a])[:, None]
    nodes[..., 1] = np.array([-a, a])[None, :]
    p = np.array([[0.0, 0.0, z]])
    u = bs.lattice_velocity(p, nodes, np.array([[gamma]]), core=1e-8)
    np.testing.assert_allclose(u[0], [0, 0, -square_ring_axis(z, a, gamma)], rtol=1e-13, atol=1e-15)
    sa, sb = bs.ring_segments(nodes)
    u2 = bs.segments_velocity(p, sa, sb, np.full(4, gamma), core=1e-8)
    np.testing.assert_allclose(u2, u, rtol=1e-13, atol=1e-15)


def test_small_ring_far_field_is_a_dipole():
    # far from a ring of area A the field is the dipole m = Gamma A n (exact up to O((a/R)^2))
    a, gamma = 0.05, 1.0
    nodes = np.zeros((2, 2, 3))
    nodes[..., 0] = np.array([-a, a])[:, None]
    nodes[..., 1] = np.array([-a, a])[None, :]
    m = -gamma * (2 * a) ** 2 * np.array([0, 0, 1.0])  # clockwise from +z: moment along -z
    for x in RNG.normal(size=(5, 3)):
        x = 10 * x / np.linalg.norm(x)
        R = np.linalg.norm(x)
        dip = (3 * x * (m @ x) / R**2 - m) / (4 * np.pi * R**3)
        u = bs.lattice_velocity(x[None], nodes, np.array([[gamma]]))[0]
        np.testing.assert_allclose(u, dip, rtol=0, atol=10 * (a / R) ** 2 * np.linalg.norm(dip))


def test_long_filament_tends_to_point_vortex():
    h, gamma = 0.3, 2.0
    for half_length, tol in ((1e2, 1e-5), (1e4, 1e-9)):
        u = bs.segments_velocity([[0.0, h, 0.0]], [[-half_length, 0, 0]], [[half_length, 0, 0]], [gamma])[0]
        two_d = gamma / (2 * np.pi * h)
        # finite-length exact: two_d * L / sqrt(L^2 + h^2); the 2-D limit within h^2/(2 L^2)
        np.testing.assert_allclose(u[2], two_d * half_length / np.hypot(half_length, h), rtol=1e-13)
        assert abs(u[2] / two_d - 1) < tol
        assert abs(u[0]) < 1e-15 and abs(u[1]) < 1e-15


def test_reversal_and_translation():
    a = RNG.normal(size=(5, 3))
    b = RNG.normal(size=(5, 3))
    g = RNG.normal(size=5)
    p = RNG.normal(size=(7, 3))
    u = bs.segments_velocity(p, a, b, g)
    np.testing.assert_allclose(bs.segments_velocity(p, b, a, g), -u, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(bs.segments_velocity(p, a, b, -g), -u, rtol=1e-13, atol=1e-15)
    s = np.array([0.3, -1.2, 2.5])
    np.testing.assert_allclose(bs.segments_velocity(p + s, a + s, b + s, g), u, rtol=1e-11, atol=1e-13)


def test_mirror_symmetry_pseudovector():
    # reflecting the geometry in y = 0 (R = diag(1,-1,1)) gives u'(R x) = -R u(x): vorticity
    # is a pseudovector. This is the symmetry the spanwise-symmetric membrane relies on.
    R = np.diag([1.0, -1.0, 1.0])
    a = RNG.normal(size=(5, 3))
    b = RNG.normal(size=(5, 3))
    g = RNG.normal(size=5)
    p = RNG.normal(size=(7, 3))
    u = bs.segments_velocity(p, a, b, g)
    um = bs.segments_velocity(p @ R, a @ R, b @ R, g)
    np.testing.assert_allclose(um, -u @ R, rtol=1e-12, atol=1e-15)


def test_mutual_flux_reciprocity():
    # Reciprocity of two rings (mutual inductance): the flux of ring 1's velocity through ring 2
    # equals the flux of ring 2's velocity through ring 1, computed by midpoint quadrature.
    def ring(center, half, tilt):
        c, s = np.cos(tilt), np.sin(tilt)
        ex, ey = np.array([c, 0, s]), np.array([0, 1.0, 0])
        nodes = np.empty((2, 2, 3))
        for i, u in enumerate((-half, half)):
            for j, v in enumerate((-half, half)):
                nodes[i, j] = center + u * ex + v * ey
        return nodes

    def flux(nodes_src, nodes_dst, n=60):
        # flux through dst of the velocity of src, normal = (d_i x d_j) (the ring's own sense)
        e1 = nodes_dst[1, 0] - nodes_dst[0, 0]
        e2 = nodes_dst[0, 1] - nodes_dst[0, 0]
        s = (np.arange(n) + 0.5) / n
        pts = (nodes_dst[0, 0] + s[:, None, None] * e1 + s[None, :, None] * e2).reshape(-1, 3)
        u = bs.lattice_velocity(pts, nodes_src, np.ones((1, 1)))
        return (u @ np.cross(e1, e2)).sum() / n**2

    r1 = ring(np.array([0.0, 0.0, 0.0]), 0.5, 0.0)
    r2 = ring(np.array([0.4, 0.3, 1.1]), 0.4, 0.5)
    f12, f21 = flux(r1, r2), flux(r2, r1)
    assert abs(f12 - f21) < 1e-4 * abs(f12)


def test_lattice_kernels_match_segment_sums():
    nodes = RNG.normal(size=(4, 6, 3))
    pts = RNG.normal(size=(11, 3))
    g = RNG.normal(size=(3, 5))
    infl = bs.lattice_influence(pts, nodes)
    a, b = bs.ring_segments(nodes)
    seg = bs.segments_influence(pts, a, b).reshape(11, 3, 5, 4, 3).sum(axis=3)
    np.testing.assert_allclose(infl, seg, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(
        bs.lattice_velocity(pts, nodes, g), np.einsum("pijk,ij->pk", infl, g), rtol=1e-11, atol=1e-13
    )


def test_induced_velocity_is_the_influence_tensor_times_the_strengths():
    # the numba pass of the fluid's evaluate (u_b = K gamma) against the plain tensor contraction
    infl = RNG.normal(size=(13, 9, 3))
    g = RNG.normal(size=9)
    np.testing.assert_allclose(
        bs.induced_velocity(infl, g), np.einsum("pqk,q->pk", infl, g), rtol=1e-13, atol=1e-14
    )


def test_parallel_variants_agree():
    nodes = RNG.normal(size=(5, 7, 3))
    pts = RNG.normal(size=(13, 3))
    g = RNG.normal(size=(4, 6))
    a, b = bs.ring_segments(nodes)
    gs = np.repeat(g.reshape(-1), 4)
    for fn, args in (
        (bs.lattice_influence, (pts, nodes)),
        (bs.lattice_velocity, (pts, nodes, g)),
        (bs.segments_influence, (pts, a, b)),
        (bs.segments_velocity, (pts, a, b, gs)),
    ):
        np.testing.assert_allclose(fn(*args, parallel=True), fn(*args), rtol=1e-14, atol=1e-15)


def test_rankine_core_regularization():
    a, b = np.array([[0.0, 0, 0]]), np.array([[1.0, 0, 0]])
    core = 0.01
    # exact outside the core cylinder
    for h in (0.011, 0.1, 1.0):
        p = np.array([[0.4, h, 0.0]])
        np.testing.assert_allclose(
            bs.segments_velocity(p, a, b, [1.0], core),
            bs.segments_velocity(p, a, b, [1.0], 1e-12),
            rtol=1e-14,
        )
    # inside: the exact value times h^2 / core^2 (solid-body core)
    for h in (0.001, 0.005, 0.0099):
        p = np.array([[0.4, h, 0.0]])
        exact = closed_form_segment(p[0], a[0], b[0], 1.0)
        np.testing.assert_allclose(
            bs.segments_velocity(p, a, b, [1.0], core)[0], exact * h * h / core**2, rtol=1e-12
        )
    # the singular cases are finite (zero): on the segment, at an end point, beyond an end on
    # the line, and for a zero-length segment
    for p in ([0.4, 0, 0], [0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]):
        u = bs.segments_velocity([p], a, b, [1.0], core)
        assert np.all(np.isfinite(u)) and np.abs(u).max() == 0.0
    u = bs.segments_velocity([[0.3, 0.2, 0.1]], a, a, [1.0], core)
    assert np.all(np.isfinite(u)) and np.abs(u).max() == 0.0


def test_normal_component_is_the_normal_projection_of_the_influence_tensor():
    from solver.fluid.biot_savart import normal_component

    rng = np.random.default_rng(7)
    K = rng.standard_normal((13, 11, 3))
    n = rng.standard_normal((13, 3))
    np.testing.assert_allclose(normal_component(n, K), np.einsum("pk,pqk->pq", n, K), rtol=1e-14, atol=1e-14)
