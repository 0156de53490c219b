"""Vortex-lattice flow model: geometry, steady lift, impulsive start, wake, linearization, API.

Every tolerance below comes from a measured convergence study (numbers in the comments; the
resolution used in each test is stated).
"""

import json
import math

import numpy as np
import pytest

from solver import Case
from solver.fluid.geometry import flat_nodes, panel_geometry
from solver.fluid.jacobians import flat_z_jacobian
from solver.fluid.lattice import VortexLattice
from solver.fluid.prescribed import Kinematics, flat_plate, run_prescribed


def inclined_plate(nc, ns, chi, alpha_deg):
    r = flat_nodes(nc, ns, chi)
    a = math.radians(alpha_deg)
    x = r[..., 0].copy()
    r[..., 0] = x * math.cos(a)
    r[..., 2] = -x * math.sin(a)
    return r


def planar_cl_slope(nc, ns, chi, alpha_deg=5.0):
    """CL / sin(a) of the flat plate in z = 0 with the normal wash -U sin(a): the linearized
    (planar-wake) lifting-surface problem that lifting-surface theory solves."""
    f = VortexLattice(nc, ns, chi, 0.05, 20.0)
    s = math.sin(math.radians(alpha_deg))
    return f.solve_steady(flat_nodes(nc, ns, chi), v=[0.0, 0.0, -s]).cl / s


def wagner_jones(s):
    """R. T. Jones' approximation of Wagner's function, s in half-chords travelled."""
    return 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


# ----- geometry and conventions ---------------------------------------------------------------


def test_flat_geometry_conventions():
    nc, ns, chi = 4, 6, 1.5
    h1, h2 = 2 / nc, 2 * chi / ns
    geo = panel_geometry(flat_nodes(nc, ns, chi), h1, h2)
    np.testing.assert_allclose(geo.normal, np.broadcast_to([0, 0, 1.0], geo.normal.shape))
    np.testing.assert_allclose(geo.tau1, np.broadcast_to([1.0, 0, 0], geo.tau1.shape))
    np.testing.assert_allclose(geo.tau2, np.broadcast_to([0, 1.0, 0], geo.tau2.shape))
    a1 = -1 + h1 * np.arange(nc)
    np.testing.assert_allclose(geo.collocation[:, 0, 0], a1 + 0.75 * h1)
    np.testing.assert_allclose(geo.collocation[0, :, 1], -chi + h2 * (np.arange(ns) + 0.5))
    np.testing.assert_allclose(geo.rings[:, 0, 0], np.r_[a1 + 0.25 * h1, 1 + 0.25 * h1])
    np.testing.assert_allclose(geo.area, h1 * h2)
    np.testing.assert_allclose(geo.dc, h1)
    np.testing.assert_allclose(geo.db, h2)


def test_positive_gamma_lifts_and_steady_kutta_joukowski():
    nc, ns, chi = 6, 12, 2.0
    f = VortexLattice(nc, ns, chi, 0.05, 20.0)
    ev = f.solve_steady(inclined_plate(nc, ns, chi, 3.0))
    assert np.all(ev.gamma > 0) and ev.lift > 0 and np.all(ev.dp < 0)
    # steady planar flow: lift = U * int Gamma_TE dy (exactly, telescoping chordwise sum)
    evp = f.solve_steady(flat_nodes(nc, ns, chi), v=[0, 0, -0.05])
    assert abs(evp.lift / evp.gamma_total - 1) < 1e-12
    # Kelvin / pressure: [p] at the trailing-edge row is small compared with the leading edge
    assert abs(evp.dp[-1]).max() < 0.2 * abs(evp.dp[0]).max()


# ----- steady lift slope -------------------------------------------------------------------------

# CL_alpha per radian of flat rectangular plates (linear lifting-surface problem).
# AR 1 and 2: 1.46 and 2.47, the lifting-surface values quoted in the project brief (original
# source not verified here); our converged VLM (Richardson extrapolation from 8 x 32chi and
# 8 x 64chi) gives 1.4597 and 2.4736 with the default panel scheme (and 1.4596, 2.4736 with
# the bilinear one at first order), i.e. agrees to 0.1%.
# AR 4: no checkable source; the brief's "about 3.5" disagrees with our converged 3.6114 by 3%
# (and with Jones' edge-corrected lifting line, 2 pi A/(A E + 2) = 3.59); we use 3.611.
CLA_REFERENCE = {1.0: 1.46, 2.0: 2.47, 4.0: 3.611}


@pytest.mark.parametrize("chi", [1.0, 2.0, 4.0])
def test_steady_lift_slope_and_convergence(chi):
    # nc = 8 is converged chordwise (nc 8 -> 32 changes CL_alpha by 0.04%); the error is the
    # spanwise tip discretization. With the default panel scheme (tip lines inset 1/4 panel) it
    # is second order from below: measured CL_alpha at ns = 8chi, 16chi, 32chi, 64chi
    #   AR 1: 1.44510 1.45599 1.45875 1.45944   AR 2: 2.46614 2.47170 2.47312 2.47348
    #   AR 4: 3.60734 3.61033 3.61110 3.61129   (observed orders 1.96-1.99; the bilinear scheme,
    #   tip vortex on the edge: 1.54371 1.50183 1.48078 at 16chi..64chi for AR 1, order 0.99)
    ref = CLA_REFERENCE[chi]
    v = [planar_cl_slope(8, int(m * chi), chi) for m in (16, 32, 64)]
    assert v[0] < v[1] < v[2]  # monotone from below
    order = math.log2((v[1] - v[0]) / (v[2] - v[1]))
    assert 1.8 < order < 2.2
    assert abs(v[2] / ref - 1) < 0.003  # test resolution 8 x 64chi: 0.03%, 0.1%, 0.005%
    richardson = v[2] + (v[2] - v[1]) / (2**order - 1)
    assert abs(richardson / ref - 1) < 0.003  # measured 0.02%, 0.15%, 0.01%


def test_te_zero_pressure_vanishes_at_the_trailing_edge_and_costs_half_an_order():
    """pressure = "te_zero" (the paper's [p](alpha1 = 1) = 0 imposed on the lattice's pressure):
    the extrapolated trailing-edge value is zero in every strip, and since the lattice's bound
    vorticity falls like (1 - x)^(1/2) towards the trailing edge, the subtracted value is
    O(h^(1/2)): the steady lift slope converges to the Bernoulli form's limit at order 1/2 from
    below (measured -7.0 %, -5.0 %, -3.5 % at 8, 16, 32 chordwise panels; orders 0.49, 0.51)."""
    from solver.fluid.lattice import te_weights

    s = math.sin(math.radians(5.0))
    ref = (
        VortexLattice(8, 16, 1.0, 0.05, 20.0).solve_steady(flat_nodes(8, 16, 1.0), v=[0.0, 0.0, -s]).cl / s
    )  # bernoulli: converged chordwise
    err = []
    for nc in (8, 16, 32):
        f = VortexLattice(nc, 16, 1.0, 0.05, 20.0, pressure="te_zero")
        ev = f.solve_steady(flat_nodes(nc, 16, 1.0), v=[0.0, 0.0, -s])
        w_last, w_prev = te_weights(f.scheme)
        te = w_last * ev.dp[-1] + w_prev * ev.dp[-2]
        assert np.abs(te).max() <= 1e-12 * np.abs(ev.dp).max()
        err.append(ev.cl / s / ref - 1)
    assert all(e < 0 for e in err)
    orders = [math.log2(err[k] / err[k + 1]) for k in range(2)]
    assert all(0.4 < p < 0.6 for p in orders), orders


@pytest.mark.parametrize("chi", [1.0, 2.0])
def test_inclined_plate_matches_planar_problem(chi):
    # The geometric 5-degree plate (horizontal wake from the trailing edge) differs from the
    # planar problem by the projections cos^2(a) = 1 - 0.76% (force normal to the plate, Q.t1),
    # measured CL ratio - cos^2 a within 0.1% at near-square panels (16 x 16chi).
    nc, ns, a = 16, int(16 * chi), 5.0
    f = VortexLattice(nc, ns, chi, 0.05, 20.0)
    cl = f.solve_steady(inclined_plate(nc, ns, chi, a)).cl / math.radians(a)
    ratio = cl / planar_cl_slope(nc, ns, chi, a) * math.sin(math.radians(a)) / math.radians(a)
    assert abs(ratio - math.cos(math.radians(a)) ** 2) < 0.002


def test_added_mass_tends_to_the_2d_flat_plate_value():
    # The 1/dt^2 part of flat_z_jacobian is the added mass. For a long plate (chi = 50) in
    # uniform heave it tends to pi rho b^2 per unit span (b = 1) of the lattice (whose tip
    # lines are inset by 1/4 of the 25-wide outer panels here), first order in h1: measured
    # 3.9235, 3.5315, 3.3354, 3.2374 for nc = 4..32, Richardson 3.1393 (-0.07%).
    chi, ns, dt = 50.0, 4, 1e-3
    m = []
    for nc in (8, 16, 32):
        f = VortexLattice(nc, ns, chi, dt, 20.0)
        z = np.ones((nc + 1) * (ns + 1))
        # F = a/dt^2 + b/dt; two time steps separate the added mass a from the rest
        F1 = flat_z_jacobian(f, dt, 1.0, 1.0, 1.0) @ z
        F2 = flat_z_jacobian(f, dt / 2, 1.0, 1.0, 1.0) @ z
        a, _ = np.linalg.solve([[1 / dt**2, 1 / dt], [4 / dt**2, 2 / dt]], [F1.sum(), F2.sum()])
        m.append(-a / (f.y_nodes[-1] - f.y_nodes[0]))
    order = math.log2((m[0] - m[1]) / (m[1] - m[2]))
    assert 0.9 < order < 1.1
    assert abs((m[2] + (m[2] - m[1]) / (2**order - 1)) / math.pi - 1) < 0.005


# ----- impulsive start ---------------------------------------------------------------------------


def test_impulsive_start_lift_history():
    # chi = 8, 4 x 16 panels, dt = 0.1. Measured CL/CL_steady (default cubic scheme): 8.72
    # (added-mass spike, first-order dGamma/dt), -2.81 (the BDF2 echo of the jump), then 0.908
    # falling to a minimum 0.862 at t = 1.0 (the discrete start-up dip, see the Wagner test) and a
    # monotone rise to 0.998 at t = 40 (the starting vortex is then 40 half-chords away); the
    # bilinear scheme: 9.08, -3.00, 0.916, 0.869 at t = 0.9, 0.998. The default schemes on
    # half-cosine nodes: split_te 7.45, -2.25, dip 0.813 at t = 0.7; split_ring (the unsteady
    # load on the rings' areas) 7.13, -2.23, dip 0.779 at t = 0.5; both 0.998 at t = 40. The
    # dip lies above the 2-D (Wagner) value, as a finite span's start does (next tests).
    c = Case(
        membrane="prescribed",
        chi=8.0,
        n_chord=4,
        n_span=16,
        dt=0.1,
        t_end=40.0,
        wake_length=40.0,
        alpha_deg=5.0,
    )
    ds = run_prescribed(c)
    steady = VortexLattice.from_case(c).solve_steady(flat_plate(c).r(0.0)).cl
    r, t = ds.cl.values / steady, ds.t.values
    assert r[0] > 5  # added-mass spike
    k = 2 + int(np.argmin(r[2:]))
    assert t[k] < 1.5 and wagner_jones(t[k]) < r[k] < 1.0
    assert np.all(np.diff(r[k:]) > 0)
    assert 0.995 < r[-1] < 1.0


def two_d_lumped_vortex(nc, dt, t_end):
    """Independent 2-D version of the same discretization (vortices at quarter panels,
    collocation at 3/4, trailing-edge ring closed a quarter panel behind the TE, newest wake ring
    with the current Gamma_TE, BDF2 dGamma/dt, shed lines at the midpoints of successive shed
    positions, i.e. the newest ring U dt / 2 long): sectional lift / (2 pi alpha)."""
    h = 2.0 / nc
    xv = -1 + (np.arange(nc) + 0.25) * h
    xc = -1 + (np.arange(nc) + 0.75) * h
    xte = 1 + 0.25 * h

    def w(x, xs):  # downwash at x per unit lifting vortex at xs
        return -1 / (2 * np.pi * (x[:, None] - np.asarray(xs)[None, :]))

    A0 = w(xc, xv) - w(xc, np.r_[xv[1:], xte])
    lines, ring = np.array([xte]), np.zeros(0)
    g1, g2, out = np.zeros(nc), None, []
    for _ in range(int(round(t_end / dt))):
        lines = lines + dt
        eff = 0.5 * (lines + np.r_[xte, lines[:-1]])
        A = A0.copy()
        A[:, -1] += w(xc, [xte])[:, 0] - w(xc, [eff[0]])[:, 0]
        ww = (w(xc, eff[:-1]) - w(xc, eff[1:])) @ ring if ring.size else np.zeros(nc)
        g = np.linalg.solve(A, -1.0 - ww)
        gdot = (g - g1) / dt if g2 is None else (3 * g - 4 * g1 + g2) / (2 * dt)
        out.append((np.diff(np.r_[0.0, g]) + gdot * h).sum() / (2 * np.pi))
        g2, g1 = g1, g
        ring, lines = np.r_[g[-1], ring], np.r_[xte, lines]
    return np.array(out)


def test_wagner_limit():
    # Midspan strip of a chi = 1000 plate (2-D limit) after an impulsive start in the planar
    # formulation (normal wash 1e-3). Measured:
    #  * it equals the independent 2-D lumped-vortex solution of the same discretization to
    #    5e-6 (nc = 8) and 7e-6 (nc = 16) in CL/(2 pi alpha);
    #  * against Wagner (Jones): max error for 1 <= s <= 10 is 0.0988 (nc = 8, dt = 0.05) and
    #    0.0724 (nc = 16, dt = 0.025); at s = 10: 0.0121, 0.0078 (midpoint shedding; the
    #    classic end-of-step shedding gave 0.109, 0.080 and 0.014, 0.0093). The
    #    discrete start-up over-predicts the lift (the starting vortex sheet is lumped into a
    #    few vortices near the trailing edge) and converges slowly, like h^0.4 at s = 1.
    chi, ns, t_end = 1000.0, 4, 10.0
    errs, late = [], []
    for nc, dt in ((8, 0.05), (16, 0.025)):
        f = VortexLattice(nc, ns, chi, dt, 20.0, U0=1.0)
        r = flat_nodes(nc, ns, chi)
        v = np.zeros_like(r)
        v[..., 2] = -1e-3
        lift = []
        n = int(round(t_end / dt))
        for k in range(1, n + 1):
            ev = f.evaluate(r, v, k * dt, 1.0)
            f.commit(ev, k * dt, 1.0)
            lift.append(-(ev.dp[:, ns // 2] * f.h1).sum() / (2 * np.pi * 1e-3))
        lift = np.array(lift)
        t = dt * np.arange(1, n + 1)
        np.testing.assert_allclose(lift, two_d_lumped_vortex(nc, dt, t_end), rtol=0, atol=2e-5)
        m = t >= 1.0
        assert np.all(np.diff(lift[m]) > 0)
        errs.append(np.abs(lift[m] - wagner_jones(t[m])).max())
        late.append(abs(lift[-1] - wagner_jones(t_end)))
    print("Wagner max error", errs, "at s = 10", late)
    assert errs[0] < 0.104 and errs[1] < 0.076 and errs[1] < 0.8 * errs[0]
    assert late[0] < 0.0127 and late[1] < 0.0082


def test_finite_span_start_approaches_wagner_with_aspect_ratio():
    # CL(t)/CL(inf) at s = 2 for chi = 2, 8, 32 (4 x 16 panels, dt = 0.1): measured 0.984,
    # 0.885, 0.810, decreasing towards the 2-D discrete value (0.76 at nc = 4) and Wagner 0.666.
    vals = []
    for chi in (2.0, 8.0, 32.0):
        c = Case(
            membrane="prescribed",
            chi=chi,
            n_chord=4,
            n_span=16,
            dt=0.1,
            t_end=2.0,
            wake_length=20.0,
            alpha_deg=2.0,
        )
        ds = run_prescribed(c)
        steady = VortexLattice.from_case(c).solve_steady(flat_plate(c).r(0.0)).cl
        vals.append(float(ds.cl.values[-1] / steady))
    assert vals[0] > vals[1] > vals[2] > wagner_jones(2.0)


# ----- wake truncation ---------------------------------------------------------------------------


def test_wake_truncation_cost():
    # Steady CL after an impulsive start (t = 60, chi = 4, 4 x 16 panels, dt = 0.2) relative to
    # the steady solution, vs wake_length. Measured (%):
    #   L      2.5      5       10      20
    #   trunc  -7.88   -3.12   -0.964  -0.264   (starting vortex frozen at ~L: decays ~L^-1.3..-1.8)
    #   lumped -0.335  -0.181  -0.112  -0.075   (far ring reaches the true starting vortex)
    # (default split_te scheme, the wake's first line on the trailing edge; with the classic
    # line a quarter panel behind it (cubic_te): -7.43 -3.00 -0.943 -0.261 and -0.28 -0.16 -0.11
    # -0.072; bilinear: -7.65 -3.12 -0.984 -0.273 and -0.30 -0.17 -0.11 -0.076)
    # (midpoint shedding; with the classic end-of-step lines lumped gave -0.17 ... -0.037 %)
    errs = {}
    c0 = Case(membrane="prescribed", chi=4.0, n_chord=4, n_span=16, dt=0.2, t_end=60.0, alpha_deg=5.0)
    steady = VortexLattice.from_case(c0).solve_steady(flat_plate(c0).r(0.0)).cl
    for mode in ("truncate", "lumped"):
        for L in (2.5, 5.0, 10.0, 20.0):
            c = c0.replace(wake_length=L)
            f = VortexLattice.from_case(c, wake_mode=mode, U0=1.0)
            errs[mode, L] = run_prescribed(c, fluid=f).cl.values[-1] / steady - 1
    for L in (2.5, 5.0, 10.0, 20.0):
        assert errs["lumped", L] < 0 and errs["truncate", L] < 0
        assert abs(errs["lumped", L]) < abs(errs["truncate", L])
    assert abs(errs["truncate", 2.5]) > 0.05 and abs(errs["truncate", 20.0]) < 0.004
    for L in (2.5, 5.0, 10.0):
        ratio = errs["truncate", L] / errs["truncate", 2 * L]
        assert 2.2 < ratio < 4.2
    print({k: round(100 * v, 3) for k, v in errs.items()})
    assert abs(errs["lumped", 2.5]) < 0.004 and abs(errs["lumped", 20.0]) < 0.0009


def test_wake_bookkeeping_ramped_stream():
    nc, ns, chi, dt, L = 3, 4, 1.0, 0.05, 0.4
    U = lambda t: 1.0 - math.exp(-((t / 0.2) ** 3))  # noqa: E731
    for mode in ("lumped", "truncate"):
        f = VortexLattice(nc, ns, chi, dt, L, wake_mode=mode, U0=0.0)
        r = inclined_plate(nc, ns, chi, 4.0)
        D, shed = 0.0, []
        for k in range(1, 61):
            t = k * dt
            ev = f.evaluate(r, np.zeros_like(r), t, U(t))
            D += 0.5 * dt * (U(t) + U(t - dt))
            assert abs(ev.distance - D) < 1e-13
            f.commit(ev, t, U(t))
            shed.append((D, ev.gamma[-1].copy()))
            offsets, strengths = f.wake()
            kept = f.sheet.count
            # kept rings: newest first, their upstream lines at D - D(t_s) < L
            np.testing.assert_allclose(offsets[:kept], [D - d for d, _ in shed[::-1][:kept]], atol=1e-13)
            assert offsets[kept - 1] < L and (len(shed) == kept or D - shed[-kept - 1][0] >= L * (1 - 1e-9))
            np.testing.assert_array_equal(strengths[:kept], [g for _, g in shed[::-1][:kept]])
            if mode == "lumped" and len(shed) > kept:
                # the far ring spans exactly the dropped rings, with their length-weighted mean
                assert abs(offsets[-1] - D) < 1e-12  # it ends at the starting line, D(0) = 0
                lines = [0.0] + [d for d, _ in shed]
                n_drop = len(shed) - kept
                lengths = np.diff(lines)[:n_drop]
                mean = sum(ln * g for ln, (_, g) in zip(lengths, shed[:n_drop])) / lengths.sum()
                np.testing.assert_allclose(strengths[-1], mean, rtol=1e-12)
            if mode == "truncate":
                assert f.n_wake_rows == kept


# ----- the linearization for the implicit coupling ---------------------------------------------


@pytest.mark.parametrize(
    "pressure,scheme",
    [
        ("bernoulli", "cubic_te"),
        ("te_zero", "cubic_te"),
        ("bernoulli", "split_te"),
        ("bernoulli", "split_ring"),
    ],
)
@pytest.mark.parametrize("committed", [0, 2])
def test_flat_z_jacobian_matches_finite_differences(committed, pressure, scheme):
    nc, ns, chi, dt, U = 4, 3, 0.8, 0.05, 1.0
    f = VortexLattice(nc, ns, chi, dt, 5.0, U0=U, pressure=pressure, scheme=scheme)
    r0 = flat_nodes(nc, ns, chi)
    for k in range(1, committed + 1):  # flat committed history: Gamma = 0
        f.commit(f.evaluate(r0, np.zeros_like(r0), k * dt, U), k * dt, U)
    c = 1.5 if committed >= 2 else 1.0  # BDF2 once two levels are committed, else BDF1
    t = (committed + 1) * dt
    J = flat_z_jacobian(f, dt, U, c_vel=c, c_gam=c)
    eps = 1e-6
    Jfd = np.empty_like(J)
    for k in range(J.shape[0]):
        col = []
        for s in (1, -1):
            r = r0.copy()
            v = np.zeros_like(r0)
            r.reshape(-1, 3)[k, 2] += s * eps
            v.reshape(-1, 3)[k, 2] += s * eps * c / dt
            col.append(f.evaluate(r, v, t, U).force[..., 2].reshape(-1))
        Jfd[:, k] = (col[0] - col[1]) / (2 * eps)
    # measured max |J - J_fd| / max |J| = 1.2e-12 (round-off of the differences)
    assert np.abs(J - Jfd).max() < 1e-7 * np.abs(J).max()


# ----- symmetry, purity of evaluate, restart ---------------------------------------------------


def symmetric_surface(nc, ns, chi, t):
    """A deformed surface (with in-plane motion) that is symmetric under alpha2 -> -alpha2."""
    r = flat_nodes(nc, ns, chi)
    a1, a2 = r[..., 0].copy(), r[..., 1].copy()
    bump = (1 - a1**2) * np.cos(0.5 * np.pi * a2 / chi)
    r[..., 2] = 0.1 * math.sin(2 * t + 0.3) * bump + 0.05 * (1 - a1**2) * (a2 / chi) ** 2
    r[..., 0] += 0.02 * math.sin(t) * bump
    r[..., 1] += 0.03 * math.cos(t) * np.sin(np.pi * a2 / chi) * (1 - a1**2)
    return r


def test_spanwise_symmetric_surface_gives_symmetric_flow():
    nc, ns, chi, dt = 5, 7, 1.3, 0.1
    f = VortexLattice(nc, ns, chi, dt, 0.5, U0=1.0)  # short wake: the lumped ring is used too
    for k in range(1, 9):
        t = k * dt
        r = symmetric_surface(nc, ns, chi, t)
        v = (symmetric_surface(nc, ns, chi, t + 1e-6) - symmetric_surface(nc, ns, chi, t - 1e-6)) / 2e-6
        ev = f.evaluate(r, v, t, 1.0)
        f.commit(ev, t, 1.0)
    tol = 1e-12
    g, dp, F = ev.gamma, ev.dp, ev.force
    assert np.abs(g - g[:, ::-1]).max() < tol * np.abs(g).max()
    assert np.abs(dp - dp[:, ::-1]).max() < tol * np.abs(dp).max()
    for comp, sign in ((0, 1), (1, -1), (2, 1)):
        Fc = F[..., comp]
        assert np.abs(Fc - sign * Fc[:, ::-1]).max() < tol * np.abs(F).max()


def test_evaluate_does_not_mutate_the_state():
    nc, ns, chi, dt = 4, 5, 1.0, 0.1
    f = VortexLattice(nc, ns, chi, dt, 0.35, U0=1.0)
    for k in range(1, 7):
        r = symmetric_surface(nc, ns, chi, k * dt)
        f.commit(f.evaluate(r, np.zeros_like(r), k * dt, 1.0), k * dt, 1.0)
    before = f.get_state()
    t = 7 * dt
    r = symmetric_surface(nc, ns, chi, t)
    e1 = f.evaluate(r, np.zeros_like(r), t, 1.0)
    f.evaluate(r + 0.01, np.ones_like(r), t, 1.3)  # a different trial in between
    e2 = f.evaluate(r, np.zeros_like(r), t, 1.0)
    after = f.get_state()
    assert before.keys() == after.keys()
    for key in before:
        np.testing.assert_array_equal(before[key], after[key])
    np.testing.assert_array_equal(e1.gamma, e2.gamma)
    np.testing.assert_array_equal(e1.force, e2.force)
    with pytest.raises(ValueError):
        f.commit(e1, t + dt, 1.0)  # t does not match the evaluation


def test_state_roundtrip_gives_exact_restart(tmp_path):
    nc, ns, chi, dt = 4, 5, 1.0, 0.1

    def step(f, k):
        r = symmetric_surface(nc, ns, chi, k * dt)
        r[..., 2] += 0.02 * np.sin(3 * k * dt) * r[..., 1]  # break the symmetry
        ev = f.evaluate(r, np.full_like(r, 0.1), k * dt, 1.0)
        f.commit(ev, k * dt, 1.0)
        return ev

    f = VortexLattice(nc, ns, chi, dt, 0.45, U0=1.0)
    for k in range(1, 9):
        step(f, k)
    np.savez(tmp_path / "fluid.npz", **f.get_state())
    ref = [step(f, k) for k in range(9, 14)]
    g = VortexLattice(nc, ns, chi, dt, 0.45)
    g.set_state(dict(np.load(tmp_path / "fluid.npz")))
    for k, e in zip(range(9, 14), ref):
        e2 = step(g, k)
        np.testing.assert_array_equal(e2.gamma, e.gamma)
        np.testing.assert_array_equal(e2.force, e.force)


def test_backward_difference_is_exact_for_quadratics():
    nc, ns = 2, 2
    f = VortexLattice(nc, ns, 1.0, 0.1, 1.0)
    a, b, c = np.array([[1.0, 2], [3, 4]]), np.array([[0.5, -1], [2, 0]]), np.array([[3.0, 1], [0, -2]])
    gam = lambda t: a + b * t + c * t * t  # noqa: E731
    st = f.get_state()
    st["hist_t"] = np.array([0.3, 0.1])  # variable steps: 0.1 -> 0.3 -> 0.45
    st["hist_gamma"] = np.array([gam(0.3), gam(0.1)])
    f.set_state(st)
    np.testing.assert_allclose(f._gamma_dot(gam(0.45), 0.45), b + 2 * c * 0.45, rtol=1e-12)


# ----- prescribed kinematics and the API -------------------------------------------------------


def test_run_prescribed_dataset_and_callables():
    c = Case(
        membrane="prescribed", chi=1.0, n_chord=4, n_span=6, dt=0.1, t_end=1.0, wake_length=5.0, alpha_deg=4.0
    )
    ds = run_prescribed(c)
    assert set(ds.data_vars) >= {"cl", "lift", "gamma_total", "dp"}
    assert ds.sizes["t"] == 10 and ds.dp.dims == ("i_panel", "j_panel")
    assert Case.from_dict(json.loads(ds.attrs["case"])) == c
    np.testing.assert_allclose(ds.t.values, 0.1 * np.arange(1, 11))
    # a heaving plate: velocities by differencing the callable equal the analytic ones
    r0 = flat_nodes(4, 6, 1.0)
    pos = lambda t: r0 + np.array([0, 0, 0.05 * math.sin(2 * t)])  # noqa: E731
    vel = lambda t: np.broadcast_to([0, 0, 0.1 * math.cos(2 * t)], r0.shape)  # noqa: E731
    d1 = run_prescribed(c, kinematics=pos)
    d2 = run_prescribed(c, kinematics=Kinematics(r=pos, v=vel))
    np.testing.assert_allclose(d1.cl.values, d2.cl.values, rtol=1e-7, atol=1e-9)
    with pytest.raises(ValueError):
        run_prescribed(c, kinematics="no_such_motion")


def test_no_fluid_object_for_in_vacuo_cases():
    c = Case(fluid="none", R1=1.0, T0=1.0)
    with pytest.raises(ValueError):
        VortexLattice.from_case(c)


# ----- load transfer: energy consistency of every scheme --------------------------------------


@pytest.mark.parametrize("scheme", ["split_te", "split_ring", "cubic_te", "bound_cubic", "cubic"])
def test_load_transfer_is_the_adjoint_of_the_interpolation_to_its_load_point(scheme):
    """Power of the nodal loads = power of the panel loads at the velocities of the points where
    they act (collocation point, or bound vortex for split_te's convective part and for
    bound_cubic): sum F_node . v_node = sum g . v(load point), for any g and v. That point is
    where it should be: the bound-vortex interpolation is exact for linear data at the 1/4
    line, the collocation one for cubics at the 3/4 point (quadratics at the TE panel)."""
    from solver.fluid.geometry import Stencil

    nc, ns = 7, 5
    st = Stencil(nc, ns, scheme)
    rng = np.random.default_rng(3)
    g = rng.normal(size=(nc, ns))
    v = rng.normal(size=(nc + 1, ns + 1))

    def at(M, f):
        c = st._chord(st.lines(f), M)
        return 0.5 * (c[:, :-1] + c[:, 1:])

    assert np.sum(st.distribute(g) * v) == pytest.approx(np.sum(g * at(st.L, v)), rel=1e-13)
    assert np.sum(st.distribute_bound(g) * v) == pytest.approx(np.sum(g * at(st.LB, v)), rel=1e-13)
    x = np.linspace(-1.0, 1.0, nc + 1)  # node rows in alpha1; panel i spans x_i .. x_i+1
    h = x[1] - x[0]
    lin = np.repeat((0.3 + 0.7 * x)[:, None], ns + 1, axis=1)
    np.testing.assert_allclose(at(st.LB, lin)[:, 0], 0.3 + 0.7 * (x[:-1] + h / 4), rtol=1e-13)
    if scheme != "bilinear":
        quad = np.repeat((1 + x - 2 * x**2)[:, None], ns + 1, axis=1)
        xc = x[:-1] + 3 * h / 4
        np.testing.assert_allclose(at(st.C, quad)[:, 0], 1 + xc - 2 * xc**2, rtol=1e-12, atol=1e-14)


def test_split_te_bound_vortex_sits_on_the_cubic_surface_and_sees_the_flow_there():
    """split_te evaluates its convective load where the bound vortex is
    (studies/fig2-two-attractors/README.md, "The steady hump: converged and stable"): the bound
    lines (ring corners) on the cubic surface through the node rows, the normal of that surface
    there, and the flow's tangential velocity taken from the collocation points either side. Each
    is exact for the polynomials it should be (cubic surface at the interior 1/4 lines, quadratic
    at the trailing-edge panel, linear velocity), and on the flat state nothing changes: the
    linearization about it (thresholds, the engine) is the same as before."""
    from solver.fluid.geometry import Stencil, flat_nodes, panel_geometry

    nc, ns, chi = 8, 4, 1.0
    st = Stencil(nc, ns, "split_te")
    r = flat_nodes(nc, ns, chi)
    h1 = 2.0 / nc
    flat = panel_geometry(r, h1, 2 * chi / ns, st)
    np.testing.assert_allclose(flat.bound_an[..., 2], flat.area, rtol=1e-13)
    np.testing.assert_allclose(flat.bound_an[..., :2], 0.0, atol=1e-15)
    np.testing.assert_allclose(flat.rings[:-1, 0, 0], r[:-1, 0, 0] + h1 / 4, rtol=1e-13)
    # a curved surface z = f(x): the bound lines on it (cubic exactly at interior panels,
    # quadratic at the trailing-edge one), and their normal that of the surface there
    x = r[..., 0]
    for f, df, panels in (
        (lambda x: 0.3 * x**3 - x**2 + 0.2, lambda x: 0.9 * x**2 - 2 * x, slice(0, nc - 1)),
        (lambda x: 0.5 - x**2, lambda x: -2 * x, slice(0, nc)),
    ):
        rc = r.copy()
        rc[..., 2] = f(x)
        geo = panel_geometry(rc, h1, 2 * chi / ns, st)
        xb = x[:-1, 0] + h1 / 4
        np.testing.assert_allclose(geo.rings[:-1, 0, 2][panels], f(xb)[panels], atol=1e-13)
        n = geo.bound_an / np.linalg.norm(geo.bound_an, axis=-1, keepdims=True)
        slope = -n[:, 0, 0] / n[:, 0, 2]
        np.testing.assert_allclose(slope[panels], df(xb)[panels], atol=1e-12)
    # the velocity at the bound vortex: midway between collocation points, extrapolated at LE
    q = np.repeat((0.3 + 0.7 * (x[:-1, :1] + 3 * h1 / 4)), ns, axis=1)
    np.testing.assert_allclose(st.to_bound(q), 0.3 + 0.7 * (x[:-1, :1] + h1 / 4) + 0 * q, rtol=1e-13)
    M = st.matrix("to_bound")
    np.testing.assert_allclose(M @ q.reshape(-1), st.to_bound(q).reshape(-1), rtol=1e-14)


def test_split_te_jacobian_rebuilds_a_geometry_without_the_bound_normal():
    # an evaluation kept in a checkpoint of an older version (or from another scheme) has no
    # bound_an: the Jacobian rebuilds split_te's geometry at r, the same as the evaluation's
    import dataclasses

    from solver.fluid.jacobians import jacobian

    c = Case(bc="FFFF", R1=1.0, T0=0.5, n_chord=6, n_span=6, panel_scheme="split_te")
    fl = VortexLattice.from_case(c)
    r = flat_nodes(6, 6, c.chi)
    a1 = r[..., 0]
    r[..., 2] = 0.2 * (1 - a1**2) * np.cos(np.pi * r[..., 1] / 2)
    ev = fl.evaluate(r, np.zeros_like(r), 0.05, 1.0)
    old = dataclasses.replace(ev, geometry=dataclasses.replace(ev.geometry, bound_an=None))
    J = jacobian(fl, r, ev, 0.05, 1.0)
    np.testing.assert_array_equal(jacobian(fl, r, old, 0.05, 1.0), J)


def test_carried_single_precision_lu_gives_the_direct_double_precision_solution():
    """The influence-matrix LU carried across evaluates is single precision (REUSE_LU_DTYPE),
    refined in double: fresh, and reused for a perturbed matrix, the strengths equal the direct
    double-precision solve to the refinement tolerance."""
    from solver.fluid import lattice as lat

    nc, ns, chi = 8, 12, 1.0
    f = VortexLattice(nc, ns, chi, 0.05, 5.0, U0=1.0, update="per_step", scheme="split_te")
    r = flat_nodes(nc, ns, chi)
    r[..., 2] = 0.1 * (1 - r[..., 0] ** 2) * np.cos(0.5 * np.pi * r[..., 1] / chi)
    geo = panel_geometry(r, f.h1, f.h2, f.stencil)
    K = f.body_influence(geo, 0.025).reshape(nc * ns, nc * ns, 3)
    A = np.einsum("pk,pqk->pq", geo.normal.reshape(-1, 3), K)
    rhs = np.random.default_rng(4).standard_normal(nc * ns)
    f._lu = None
    g = f._strengths(A, rhs, reuse=True)
    assert f._lu is not None and f._lu[0].dtype == lat.REUSE_LU_DTYPE
    exact = np.linalg.solve(A, rhs)
    assert np.linalg.norm(A @ g - rhs) <= lat.REFINE_TOL * np.linalg.norm(rhs)
    np.testing.assert_allclose(g, exact, rtol=0, atol=1e-11 * np.abs(exact).max())
    # the carried LU on a moved surface (a matrix a few % off): refined to the same tolerance
    A2 = A * (1 + 0.02 * np.random.default_rng(5).standard_normal(A.shape))
    g2 = f._strengths(A2, rhs, reuse=True, guess=g)
    assert np.linalg.norm(A2 @ g2 - rhs) <= lat.REFINE_TOL * np.linalg.norm(rhs)
