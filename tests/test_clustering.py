"""Chordwise node clustering (``Case.chord_clustering``, solver.grid): the same model on nodes
clustered toward the leading and trailing edges.

Where the tolerances come from (measured with this code, studies/chord-clustering/clustering.py and the
numbers printed by ``pytest -s``):
* interpolation exactness and the adjoint load transfer: round-off, 1e-13 relative as for the
  uniform nodes (tests/test_vortex_lattice.py);
* force = -dW/dr by central differences at step 1e-6: truncation ~1e-12 relative, measured
  max 9e-11 of the largest force term with round-off; allowed 1e-8;
* in-vacuo frequencies: second-order convergence, orders 1.9-2.1 measured on the uniform
  lattice (band 1.8-2.2), and the same chordwise limit with clustering (measured below);
* thresholds: values of studies/chord-clustering/clustering.jsonl (regression 2e-4, as the uniform values in
  tests/test_coupled.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from solver import Case, simulate
from solver.fluid.geometry import Stencil, flat_nodes, panel_geometry
from solver.grid import chord_nodes, chord_panels
from solver.linear import divergence_threshold
from solver.membrane import Membrane
from solver.stability import LinearStep, StepMap


@pytest.mark.parametrize("c", [0.25, 0.5, 1.0])
@pytest.mark.parametrize("n", [7, 8, 20])
def test_chord_nodes_are_clustered_symmetric_and_end_on_the_edges(n, c):
    x = chord_nodes(n, c)
    assert x[0] == -1.0 and x[-1] == 1.0 and np.all(np.diff(x) > 0)
    np.testing.assert_array_equal(x, -x[::-1])  # exactly mirror symmetric
    if n % 2 == 0:
        assert x[n // 2] == 0.0
    h = chord_panels(n, c)
    assert h[0] < 2.0 / n and h[0] < h[n // 2]  # the edge panels are the short ones
    np.testing.assert_allclose(h.sum(), 2.0, rtol=1e-15)
    # the uniform spacing is exactly the layout of solver <= 0.2
    np.testing.assert_array_equal(chord_nodes(n), (2.0 * np.arange(n + 1) - n) / n)
    np.testing.assert_array_equal(chord_panels(n), np.full(n, 2.0 / n))


def test_clustering_outside_zero_to_one_is_a_clear_error():
    with pytest.raises(ValueError, match="chord_clustering"):
        Case(R1=1.0, T0=0.5, chord_clustering=1.5)
    with pytest.raises(ValueError, match="clustering"):
        chord_nodes(8, -0.1)
    # the default (0.5 since solver 0.3) is not part of a run id; uniform nodes are
    assert Case(R1=1.0, T0=0.5).run_id == Case(R1=1.0, T0=0.5, chord_clustering=0.5).run_id
    assert Case(R1=1.0, T0=0.5).run_id != Case(R1=1.0, T0=0.5, chord_clustering=0.0).run_id


@pytest.mark.parametrize("scheme", ["split_te", "cubic_te", "cubic"])
def test_stencils_are_exact_on_clustered_nodes_and_the_transfer_is_their_adjoint(scheme):
    nc, ns, c = 9, 4, 1.0
    x = chord_nodes(nc, c)
    h = np.diff(x)
    st = Stencil(nc, ns, scheme, alpha1=x)
    rng = np.random.default_rng(5)

    def at(M, f):
        cc = st._chord(st.lines(f), M)
        return 0.5 * (cc[:, :-1] + cc[:, 1:])

    g, v = rng.normal(size=(nc, ns)), rng.normal(size=(nc + 1, ns + 1))
    assert np.sum(st.distribute(g) * v) == pytest.approx(np.sum(g * at(st.L, v)), rel=1e-13)
    assert np.sum(st.distribute_bound(g) * v) == pytest.approx(np.sum(g * at(st.LB, v)), rel=1e-13)
    cub = lambda s: 0.2 + s - 0.7 * s**2 + 0.4 * s**3  # noqa: E731
    dcub = lambda s: 1 - 1.4 * s + 1.2 * s**2  # noqa: E731
    f = np.repeat(cub(x)[:, None], ns + 1, axis=1)
    xc = x[:-1] + 0.75 * h  # the collocation points, 3/4 of each panel's own length
    interior = slice(0, nc - 1) if scheme != "cubic" else slice(0, nc)
    np.testing.assert_allclose(at(st.C, f)[interior, 0], cub(xc)[interior], rtol=1e-12)
    # the derivative stencil is per panel length: h_i d/d alpha1
    np.testing.assert_allclose(at(st.D, f)[interior, 0], (h * dcub(xc))[interior], rtol=1e-11)
    # the velocity at the bound vortex (1/4 line): linear in alpha1 between collocation points
    q = np.repeat((0.3 + 0.7 * xc)[:, None], ns, axis=1)
    np.testing.assert_allclose(st.to_bound(q)[:, 0], 0.3 + 0.7 * (x[:-1] + 0.25 * h), rtol=1e-13)


def test_membrane_force_is_the_energy_gradient_and_the_flat_state_is_in_equilibrium():
    case = Case(
        bc="FFFF", R1=1.0, T0c=0.4, T0s=0.2, nu=0.3, chi=1.3, n_chord=7, n_span=5, chord_clustering=1.0
    )
    mem = Membrane.from_case(case)
    assert mem.lumped_area.sum() == pytest.approx(4 * case.chi, rel=1e-14)
    rng = np.random.default_rng(2)
    r = mem.reference()
    a1 = mem.alpha1[:, None]
    r[..., 2] += 0.5 * np.cos(np.pi * a1 / 2) * np.cos(np.pi * mem.alpha2[None, :] / 2.6)
    r = r + 0.02 * rng.standard_normal(r.shape)
    f = mem.force(r)
    eps, err, scale = 1e-6, 0.0, np.abs(f).max()
    for k in rng.choice(r.size, 30, replace=False):
        rp, rm = r.copy(), r.copy()
        rp.reshape(-1)[k] += eps
        rm.reshape(-1)[k] -= eps
        fd = -(mem.energy(rp) - mem.energy(rm)) / (2 * eps)
        err = max(err, abs(fd - f.reshape(-1)[k]))
    print("max |f - (-dW/dr)| / max|f|:", err / scale)
    assert err < 1e-8 * scale
    # stiffness = force Jacobian
    K = mem.stiffness(r)
    dr = 1e-7 * rng.standard_normal(r.size)
    df = (mem.force(r + dr.reshape(r.shape)) - mem.force(r - dr.reshape(r.shape))).reshape(-1)
    np.testing.assert_allclose(-df / 2, K @ dr, rtol=0, atol=1e-7 * np.abs(K @ dr).max())
    # the flat pre-strained state: interior nodes in equilibrium
    f0 = mem.force(mem.reference())
    assert np.abs(f0[1:-1, 1:-1]).max() < 1e-13 * 0.4


def test_clustered_invacuo_frequencies_converge_at_second_order_to_the_uniform_limit():
    """FFFF chi = 1, isotropic T0 = 10^-0.5, R1 = 0.7, 16 spanwise panels throughout: the
    fundamental's omega^2 under chordwise refinement (16, 32, 64 panels) on uniform and on full
    cosine nodes. Both converge at second order, and to the same chordwise limit (Richardson),
    the continuum's within the spanwise error of 16 panels."""
    T0, R1 = 10**-0.5, 0.7
    exact = T0 * ((np.pi / 2) ** 2 + (np.pi / 2) ** 2) / R1
    limits = {}
    for c in (0.0, 1.0):
        lam = []
        for nc in (16, 32, 64):
            mem = Membrane.from_case(Case(bc="FFFF", R1=R1, T0=T0, n_chord=nc, n_span=16, chord_clustering=c))
            z = mem.free_mask("FFFF", inplane=False).reshape(-1)
            K = mem.stiffness(mem.reference())[z][:, z].toarray()
            M = R1 * np.repeat(mem.lumped_area.reshape(-1), 3)[z]
            lam.append(np.linalg.eigvalsh(K / np.sqrt(np.outer(M, M)))[0])
        order = np.log2((lam[0] - lam[1]) / (lam[1] - lam[2]))
        limits[c] = lam[2] + (lam[2] - lam[1]) / (2**order - 1)
        print(f"c = {c}: omega^2 {lam}, order {order:.3f}, limit {limits[c]:.8f}; exact {exact:.8f}")
        assert 1.8 < order < 2.2
    assert limits[1.0] == pytest.approx(limits[0.0], rel=1e-5)
    assert abs(limits[0.0] / exact - 1) < 1e-2  # 16 spanwise panels


@pytest.mark.parametrize("bc", ["FFFF", "FRFR"])
def test_assembled_map_equals_the_actual_step_on_clustered_nodes(bc):
    c = Case(
        bc=bc,
        R1=1.0,
        T0=0.3,
        n_chord=6,
        n_span=6,
        ic="symmetric",
        sigma=1e-5,
        t_end=40.0,
        output_every=1,
        chord_clustering=1.0,
    )
    sm, ls = StepMap(c), LinearStep(c)
    x = np.random.default_rng(1).standard_normal(sm.n)
    y_ref, y = sm.apply(x), ls.apply(x)
    assert np.max(np.abs(y - y_ref)) <= 3e-10 * np.max(np.abs(y_ref))


def test_clustering_brings_the_coarse_threshold_to_the_converged_one():
    # measured (studies/chord-clustering/clustering.jsonl), 8 x 16, converged 0.5256 / 0.8417: uniform
    # 0.53911 (+2.57 %) / 0.84834 (+0.79 %); c = 0.5: 0.52840 (+0.53 %) / 0.83896 (-0.33 %)
    got = {
        bc: divergence_threshold(Case(bc=bc, R1=1.0, T0=0.5, n_chord=8, n_span=16, chord_clustering=0.5))[0]
        for bc in ("FFFF", "FRFR")
    }
    print("T0* at 8 x 16, c = 0.5:", got)
    assert got["FFFF"] == pytest.approx(0.52840, rel=2e-4)
    assert got["FRFR"] == pytest.approx(0.83896, rel=2e-4)


def test_a_clustered_run_keeps_the_spanwise_symmetry_to_round_off():
    c = Case(
        bc="FFFF",
        R1=1.0,
        T0=0.3,
        n_chord=8,
        n_span=8,
        ic="symmetric",
        sigma=1e-3,
        t_end=3.0,
        chord_clustering=1.0,
    )
    ds = simulate(c)
    assert ds.attrs["status"] == "ok"
    z = ds["r"].values[..., 2]
    assert np.abs(z - z[:, :, ::-1]).max() <= 1e-14 * np.abs(z).max()
    np.testing.assert_array_equal(ds["alpha1"].values, chord_nodes(8, 1.0))


def test_a_clustered_runs_diagnostics_integrate_on_its_own_nodes():
    # the stored z_asymm and chordwise mean are the trapezoidal integrals over the actual
    # (clustered) nodes, as diagnostics.series computes them from the stored trajectory
    from solver.diagnostics import series

    c = Case(
        bc="FFFF",
        R1=1.0,
        T0=0.3,
        n_chord=8,
        n_span=8,
        ic="skewed",
        t_end=1.0,
        output_every=4,
        chord_clustering=1.0,
        asymmetry_seed=1e-3,
    )
    ds = simulate(c)
    zcen, zasy, zc = series(ds["r"].values[..., 2], ds["alpha1"].values, ds["alpha2"].values)
    np.testing.assert_allclose(ds["z_asymm"].values, zasy, rtol=1e-6)  # r is stored in float32
    np.testing.assert_allclose(ds["zc_mean"].values, zc, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(ds["z_center"].values, zcen, rtol=1e-6, atol=1e-9)


def test_clustered_flat_plate_has_the_uniform_lattices_lift_slope():
    """The steady lift slope (AR 1, 8 x 32 panels) is converged chordwise on uniform nodes
    (tests/test_vortex_lattice.py); clustering the chordwise panels must not move it."""
    from solver.fluid.lattice import VortexLattice

    s = np.sin(np.radians(5.0))
    cl, area = {}, {}
    for c in (0.0, 1.0):
        f = VortexLattice(8, 32, 1.0, 0.05, 20.0, scheme="split_te", chord_clustering=c)
        r = flat_nodes(8, 32, 1.0, c)
        geo = panel_geometry(r, f.h1, f.h2, f.stencil)
        area[c] = geo.area.sum()  # the lattice's planform (tip lines inset)
        cl[c] = f.solve_steady(r, v=[0.0, 0.0, -s]).cl / s
    print("CL_alpha, uniform and cosine:", cl)
    assert area[1.0] == pytest.approx(area[0.0], rel=1e-13)
    assert cl[1.0] == pytest.approx(cl[0.0], rel=3e-4)  # measured 7.2e-5 apart


def test_bending_on_clustered_nodes_converges_like_the_uniform_lattice():
    """The hinged plate with bending (D = 3e-2, FFFF, 32 spanwise panels): the fundamental's
    omega^2 under chordwise refinement 16, 32, 64, uniform and full cosine. Measured orders 2.00
    and 1.99; at 64 panels both are 0.13 % below R1 w^2 = T0 k^2 + D k^4 (the spanwise error)."""
    T0, R1, D = 10**-0.5, 0.7, 3e-2
    k2 = 2 * (np.pi / 2) ** 2
    exact = (T0 * k2 + D * k2**2) / R1
    last = {}
    for c in (0.0, 1.0):
        lam = []
        for nc in (16, 32, 64):
            mem = Membrane.from_case(
                Case(bc="FFFF", R1=R1, T0=T0, n_chord=nc, n_span=32, bending=D, chord_clustering=c)
            )
            z = mem.free_mask("FFFF", inplane=False).reshape(-1)
            K = mem.stiffness(mem.reference())[z][:, z].toarray()
            M = R1 * np.repeat(mem.lumped_area.reshape(-1), 3)[z]
            lam.append(np.linalg.eigvalsh(K / np.sqrt(np.outer(M, M)))[0])
        order = np.log2((lam[0] - lam[1]) / (lam[1] - lam[2]))
        print(f"c = {c}: omega^2 {lam}, order {order:.3f}")
        assert 1.8 < order < 2.2
        last[c] = lam[2]
    assert last[1.0] == pytest.approx(last[0.0], rel=2e-4)  # measured 9e-5 apart
    assert abs(last[1.0] / exact - 1) < 3e-3
