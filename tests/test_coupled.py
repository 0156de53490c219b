"""The coupled fluid-membrane solver: linear stability, nonlinear states, robustness of the solve.

Measured numbers behind the tolerances (8 x 8 panels unless stated; `pytest -s` prints them):
  * divergence threshold T0* from linear theory (solver.linear), default panel scheme "split_te":
    FFFF 0.53870, FRFR 0.84202 at 8 x 8 (the former default "cubic_te": 0.45562, 0.74477; the
    first "bilinear" scheme: 0.1981, 0.6172); refinement in studies/panel-schemes/README.md,
    "`split_te`: each part of the pressure where it lives (solver 0.1 option, default 0.2–0.6)"
    (split_te within +0.14 .. +0.53 % at 20 x 40 of the converged 0.5256 and 0.8417);
  * time domain at 0.8 T0*: growth for R1 = 0.1 and 1; at 4 T0* (above the smooth flutter that
    follows the divergence threshold): decay. With the former equal-quarter load transfer FFFF
    at R1 = 1 grew above T0* in a chordwise node-to-node sawtooth (a spurious grid-scale
    flutter); the decay test guards against it;
  * growth rate (FFFF, R1 = 0.1, T0 = 0.485 = 0.9 T0*, sigma = 1e-8, fit on t in [12, 22]) vs
    dt = 0.1/0.05/0.025/0.0125: 0.495092, 0.488153, 0.486055, 0.485493 -> observed order 1.73,
    1.90 on the uniform nodes of solver 0.2 (1.7-2.3 asserted on the last three; with the
    defaults fluid_update="per_step" and wake_coarsening=0.1); on the default clustered nodes
    0.414509, 0.411702, 0.410900 at dt = 0.05/0.025/0.0125: order 1.81, the same to 1e-11 at
    tol 1e-4, 1e-6 and 1e-8; the same with nu = 0.5 or R3 = 4 to 1.4e-8 (fit on [8, 18]: the
    in-plane coupling enters at second order in the amplitude, 2.8e-6 on [10, 25]);
  * iterations per step (T0 ~ T0*, t <= 20; solver 0.5, predictor order 4, against order 2):
    R1 = 0.01 (T0 = 0.5, unstable, grows to max|z| 0.24): 2.21 (max 7) against 3.88 (max 7);
    R1 = 100: 1.01 (max 2) for both; |z| ~ 0.43 (T0 = 0.45, sigma = 0.05): 4.31 (max 5)
    against 4.73 (max 7). (Measured with an earlier solver: 4.6, 1.6, 5.0.) Solver 0.6's
    refactorization rules: 2.28 (max 8), 1.01 (max 2), 4.31 (max 5).
"""

import numpy as np
import pytest

from solver import Case, simulate
from solver.linear import divergence_threshold
from solver.study.outcomes import classify


def fit_rate(ds, t0=5.0, t1=None):
    t, A = ds.t.values, ds.zmax.values
    sel = (t > t0) & (A > 0) & ((t < t1) if t1 else True)
    return float(np.polyfit(t[sel], np.log(A[sel]), 1)[0])


def small(bc, **kw):
    base = dict(
        bc=bc,
        R1=1.0,
        T0=0.3,
        n_chord=8,
        n_span=8,
        chi=1.0,
        ic="symmetric",
        sigma=1e-5,
        stop="growth_measured",
        t_end=60.0,
        output_every=4,
    )
    base.update(kw)
    return Case(**base)


def linear_phase(**kw):
    """FFFF, R1 = 0.1, T0 = 0.485 = 0.9 T0* (8 x 8) from sigma = 1e-8: a long linear phase (the
    run stops once max|z| has grown by 1e5, at t ~ 24, max|z| ~ 1e-3); rates fitted where the
    leading mode dominates."""
    return small("FFFF", **{"R1": 0.1, "T0": 0.485, "sigma": 1e-8, "stop_growth": 1e5, **kw})


@pytest.fixture(scope="module")
def thresholds():
    return {bc: divergence_threshold(small(bc))[0] for bc in ("FFFF", "FRFR")}


def test_divergence_threshold_values(thresholds):
    print("T0* at 8 x 8:", thresholds)
    # regression values of the default lattice (split_te, chord_clustering 0.5) at 8 x 8, +0.44 %
    # and -1.08 % off the converged 0.5256, 0.8417 (docs/model/numerics.md, "Panel schemes");
    # uniform nodes (solver 0.2): 0.53870, 0.84202; the former default "cubic_te" (uniform): 0.45562, 0.74477;
    # one-sided "cubic" (uniform): 0.49927, 0.76150
    assert thresholds["FFFF"] == pytest.approx(0.52792, rel=2e-4)
    assert thresholds["FRFR"] == pytest.approx(0.83261, rel=2e-4)
    assert thresholds["FRFR"] > thresholds["FFFF"]  # free side edges destabilize


@pytest.mark.parametrize("bc", ["FFFF", "FRFR"])
@pytest.mark.parametrize("R1", [0.1, 1.0])
def test_growth_below_threshold(thresholds, bc, R1):
    ds = simulate(small(bc, R1=R1, T0=0.8 * thresholds[bc]))
    assert ds.attrs["status"] == "ok" and ds.attrs["stop_reason"] in ("grew", "t_end")
    row = classify(ds)
    assert row["stability"] == "unstable" and row["growth_rate"] > 0.02


@pytest.mark.parametrize("bc", ["FFFF", "FRFR"])
@pytest.mark.parametrize("R1", [0.1, 1.0])
def test_decay_above_the_flutter_boundary(thresholds, bc, R1):
    # Above the divergence threshold the model first flutters in a smooth mode (the converged
    # model too: docs/findings/flutter-above-divergence.md); at 8 x 8 that flutter reaches up to
    # ~2.2 T0* (engine, FFFF:
    # +0.006 at R1 = 1, 2 T0*). At 4 T0* the engine's leading symmetric rates are -0.01 .. -0.05.
    # FFFF, R1 = 1 is the case that showed spurious grid-scale flutter before the load transfer
    # was made the transpose of the collocation interpolation
    ds = simulate(small(bc, R1=R1, T0=4.0 * thresholds[bc]))
    assert ds.attrs["status"] == "ok" and ds.attrs["stop_reason"] in ("decayed", "t_end")
    row = classify(ds)
    assert row["stability"] == "stable" and row["growth_rate"] < 0


def test_growth_rate_independent_of_nu_and_R3():
    # linear theory: the flat-state z problem involves only T0 (not nu, not R3)
    rates = [
        fit_rate(simulate(linear_phase(nu=nu, R3=R3)), 8.0, 18.0)
        for nu, R3 in ((0.0, 1.0), (0.5, 1.0), (0.0, 4.0))
    ]
    print("rates", rates)
    # measured agreement 1e-8: the in-plane coupling enters at second order in the amplitude
    np.testing.assert_allclose(rates[1:], rates[0], rtol=1e-6)


def test_growth_rate_dt_order_two():
    # fitted on [12, 22], where the subdominant modes (whose start-up content is O(dt)) have
    # faded: dt = 0.1 is not yet asymptotic (order 1.73 from 0.1 / 0.05 / 0.025)
    rates = []
    for dt in (0.05, 0.025, 0.0125):
        c = linear_phase(dt=dt, output_every=int(round(0.2 / dt)))
        rates.append(fit_rate(simulate(c), 12.0, 22.0))
    e = np.abs(np.diff(rates))
    order = np.log2(e[0] / e[1])
    print("rates", rates, "order", order)
    assert 1.7 < order < 2.3


@pytest.mark.slow
def test_steady_symmetric_single_hump_ffff():
    # paper fig. 2(a,b) parameters; symmetric IC reaches a steady, symmetric single hump, as in
    # the paper, with the cubic_te lattice (14 x 14 panels: chosen when the bilinear lattice put
    # this T0 too close to its threshold at coarser resolution). The default split_te swings
    # up-down from this start at every resolution tried, to a periodic state, although its own
    # (more accurate) hump is a stable state: an open disagreement with the paper
    # (docs/findings/fig2-two-attractors.md, "Evidence"; studies/fig2-two-attractors/fig2_schemes.py)
    c = Case(
        bc="FFFF",
        R1=10**-0.5,
        T0=10**-0.5,
        nu=0.0,
        chi=1.0,
        ic="symmetric",
        n_chord=14,
        n_span=14,
        t_end=90.0,
        output_every=10,
        panel_scheme="cubic_te",
    )
    ds = simulate(c)
    assert ds.attrs["status"] == "ok"
    late = ds.sel(t=slice(75, None))
    zc = late.z_center.values
    assert abs(zc[-1]) > 0.05  # deflected
    assert np.ptp(zc) < 1e-2 * abs(zc[-1])  # steady (measured 3.8e-3 over t in [55, 70], decaying)
    assert np.max(late.z_asymm.values) < 1e-10  # spanwise symmetric
    z = ds.r.sel(xyz="z").values[-1]
    mid_span, mid_chord = z[:, z.shape[1] // 2], z[z.shape[0] // 2]
    # one hump: the midchord (spanwise) profile has a single extremum and one sign; along the
    # chord the hump sits aft with a small opposite dip behind the leading edge (measured
    # -3.7% of the peak at 10 x 10, -2.9% at 14 x 14: a converged feature of the shape)
    s = np.sign(zc[-1])
    d = np.sign(np.diff(mid_chord))
    assert np.sum(d[1:] != d[:-1]) == 1 and np.all(np.sign(mid_chord[1:-1]) == s)
    assert np.max(-s * mid_span) < 0.06 * np.max(s * mid_span)
    assert np.argmax(s * mid_span) > mid_span.size // 2  # the peak is aft of midchord
    assert classify(ds)["long_time"] == "steady"


@pytest.mark.parametrize(
    "kw,bound",
    [(dict(R1=0.01, T0=0.5), 6.0), (dict(R1=100.0, T0=0.5), 3.0), (dict(R1=1.0, T0=0.45, sigma=0.05), 7.5)],
)
def test_nonlinear_solve_does_not_stall_at_extremes(kw, bound):
    c = Case(bc="FFFF", ic="symmetric", n_chord=8, n_span=8, t_end=20.0, output_every=10, **kw)
    ds = simulate(c)
    it = ds.iterations.values
    print(kw, "iterations/step", it.mean(), "max", it.max(), "max|z|", float(ds.zmax.max()))
    assert ds.attrs["status"] == "ok" and ds.attrs["n_rejected"] == 0
    assert it.mean() < bound


def test_prescribed_kinematics_through_simulate(tmp_path):
    c = Case(membrane="prescribed", chi=1.0, n_chord=4, n_span=8, dt=0.1, t_end=6.0, alpha_deg=5.0)
    ds = simulate(c, store=tmp_path / "p.zarr")
    assert ds.attrs["status"] == "ok" and "cl" in ds
    from solver.fluid.lattice import VortexLattice
    from solver.fluid.prescribed import flat_plate

    steady = VortexLattice.from_case(c).solve_steady(flat_plate(c).r(0.0)).cl
    ratio = float(ds.cl.values[-1]) / steady
    print("CL(t=6)/CL_steady", ratio)
    assert 0.9 < ratio < 1.0  # approaching the steady lift from below after the start


@pytest.mark.slow
def test_skewed_ic_reaches_the_same_steady_state():
    # the skewed perturbation is antisymmetric and decays here; the symmetric instability is
    # seeded by round-off and takes over after ~200 time units (14 x 14 panels; the cubic_te
    # lattice, whose symmetric start settles on the hump, previous test)
    out = {}
    for ic in ("symmetric", "skewed"):
        c = Case(
            bc="FFFF",
            R1=10**-0.5,
            T0=10**-0.5,
            ic=ic,
            n_chord=14,
            n_span=14,
            t_end=400.0,
            output_every=20,
            panel_scheme="cubic_te",
        )
        out[ic] = simulate(c)
    a, b = (out[k].z_center.values[-1] for k in ("symmetric", "skewed"))
    # the same state up to the reflection z -> -z (a symmetry of the problem); measured
    # |z_center| 0.10509 (symmetric) vs 0.10524 (skewed, which has ~200 fewer time units to
    # settle after its late transition): 1.4e-3 apart at t = 400
    assert abs(a) == pytest.approx(abs(b), rel=3e-3)


@pytest.mark.slow
@pytest.mark.parametrize(
    "scheme, max_err, side", [("split_te", 0.01, 1), ("cubic_te", 0.015, -1), ("cubic", 0.01, -1)]
)
def test_threshold_converges_under_refinement(scheme, max_err, side):
    # uniform nodes (the measured values below; the default clustered lattice: next test)
    # measured (n x n panels, n = 10, 16, 20): split_te 0.53502, 0.52978, 0.52835,
    # observed order 1.57, +0.52 % at n = 20 (from above; at n x 2n the order is 1.8-2.1,
    # studies/panel-schemes/README.md, "`split_te`: each part of the pressure where it lives (solver
    # 0.1 option, default 0.2–0.6)"); default cubic_te 0.48493, 0.51333, 0.51899, order 2.39,
    # -1.26 % (from below);
    # one-sided cubic 0.50895, 0.51933, 0.52210, order 1.61, -0.67 % (bilinear: 0.3226, 0.4480,
    # 0.4757, order 2.1, 9 % low)
    vals = [
        divergence_threshold(small("FFFF", n_chord=n, n_span=n, panel_scheme=scheme, chord_clustering=0.0))[0]
        for n in (10, 16, 20)
    ]
    d = np.diff(vals)
    # unequal ratios 10 -> 16 -> 20: solve (16^-p - 10^-p)/(20^-p - 16^-p) = d0/d1 for p
    from scipy.optimize import brentq

    def f(p):
        return (10.0**-p - 16.0**-p) / (16.0**-p - 20.0**-p) - d[0] / d[1]

    order = brentq(f, 0.2, 5.0)
    print(scheme, "FFFF thresholds", vals, "order", order)
    assert 1.4 < order < 2.6
    # monotone from one side towards the converged 0.5256
    assert side * (vals[-1] - 0.5256) > 0 and abs(vals[-1] / 0.5256 - 1) < max_err


@pytest.mark.slow
def test_default_lattice_threshold_converges_from_above_within_a_few_tenths_of_a_percent():
    # the default lattice (split_te, chordwise clustering 0.5), n x 2n panels, n = 12, 16, 20:
    # measured 0.527184, 0.526569, 0.526243 (studies/chord-clustering/clustering.jsonl; 28 x 56: 0.525929),
    # +0.30 %, +0.18 %, +0.12 % off the converged 0.5256; self-convergence order 1.5 (16/20/28:
    # 1.6); uniform nodes +1.35 %, +0.81 %, +0.53 %; full cosine -0.26 %, -0.11 %, -0.06 % from
    # below, so that the converged value lies between c = 1's 0.52550 and c = 0.5's 0.52593 at 28
    vals = [divergence_threshold(small("FFFF", n_chord=n, n_span=2 * n))[0] for n in (12, 16, 20)]
    d = np.diff(vals)
    from scipy.optimize import brentq

    order = brentq(lambda p: (12.0**-p - 16.0**-p) / (16.0**-p - 20.0**-p) - d[0] / d[1], 0.2, 5.0)
    print("default lattice FFFF thresholds", vals, "order", order)
    assert np.all(d < 0) and 1.3 < order < 2.2
    assert 0 < vals[-1] / 0.5256 - 1 < 0.002 and vals[0] / 0.5256 - 1 < 0.004


@pytest.mark.slow
def test_growth_rate_converges_under_panel_refinement():
    # FRFR, R1 = 0.1, T0 = 0.6: a smooth divergence mode (peak at ~3/4 chord). Measured rates
    # with the default split_te scheme 0.5226, 0.5111, 0.5056, 0.5019 at n = 12, 16, 20, 24:
    # monotone from above, increments shrinking (-0.0115, -0.0055, -0.0037: ratio 0.32 over two
    # steps), 4.1 % change from n = 12 to 24, towards the ~0.48 of the n x 2n study
    # (studies/panel-schemes/README.md, "`split_te`: each part of the pressure where it lives (solver
    # 0.1 option, default 0.2–0.6)"). The former default cubic_te: 0.3624, 0.4054, 0.4266, 0.4394
    # (from below, 17.5 % change); one-sided cubic 0.4172, 0.4327, 0.4417, 0.4486 (7.5 %); bilinear
    # 0.179, 0.259, 0.308, 0.341 (order ~1, 90 % change). The issue's target of order >= 1.5 is
    # not met (split_te: order ~1.1-1.3 in the chordwise panel count).
    ns = (12, 16, 20, 24)
    rates = []
    for n in ns:
        c = Case(
            bc="FRFR",
            R1=0.1,
            T0=0.6,
            n_chord=n,
            n_span=n,
            ic="symmetric",
            sigma=1e-5,
            t_end=60.0,
            stop="growth_measured",
            stop_growth=1000.0,
            output_every=4,
        )
        rates.append(classify(simulate(c))["growth_rate"])
    d = np.diff(rates)
    print("rates", rates)
    assert np.all(d < 0) and d[2] > 0.6 * d[0]  # monotone, increments shrinking (0.32 measured)
    assert (rates[0] - rates[-1]) / rates[-1] < 0.06  # measured 0.041 (cubic_te: 0.175)


# measured ||J^-1 J_fd - I|| on the default clustered nodes (chord_clustering 0.5): cubic_te
# bernoulli 0.0183, te_zero 0.182 (the "te_zero" form moves the last two panels' pressure into
# every panel of the strip, so the terms the Jacobian leaves out there - the change of the flow's
# tangential velocity times the bound vorticity - weigh on all panels; quasi-Newton then takes 6
# instead of 4 iterations at this state); split_te 0.043 (uniform nodes: 0.0076, 0.20, 0.030;
# split_te 0.036 before the convective load moved to the bound vortex's own line, normal and
# q1); split_ring 0.037 (its unsteady load on the rings' areas); bounds twice the measured
@pytest.mark.parametrize(
    "pressure,scheme,bound",
    [
        ("bernoulli", "cubic_te", 0.037),
        ("te_zero", "cubic_te", 0.4),
        ("bernoulli", "split_te", 0.09),
        ("bernoulli", "split_ring", 0.075),
    ],
)
def test_quasi_newton_jacobian_at_large_deflection_matches_finite_differences(pressure, scheme, bound):
    # The initial Jacobian (membrane stiffness + the fluid's frozen-geometry linearization, incl.
    # the follower load and the turning of the normal in n . Q) against a finite-difference
    # Jacobian of the full coupled residual at a large-deflection state (max|z| = 0.17, t <= 15;
    # T0 = 0.41). Measured values and bounds above (one-sided "cubic" at T0 = 0.45: 0.0151, and
    # 0.083 before the n . Q term replaced U n_z d1z; 0.52 with the flat-state fluid Jacobian,
    # where Broyden then needed 14 iterations per step instead of 5).
    import scipy.linalg as sla

    from solver.simulation import _Run
    from solver.stepper import fd_weights

    c = Case(
        R1=10**-0.5,
        T0=0.41,
        bc="FFFF",
        ic="symmetric",
        sigma=0.05,
        n_chord=8,
        n_span=8,
        t_end=40.0,
        pressure=pressure,
        panel_scheme=scheme,
    )
    I = _Run(c, None).integ
    I.start()
    while I.t < 15.0 and np.max(np.abs(I.u[0][I.z_dofs])) < 0.17:  # te_zero grows faster
        I.step()
    assert np.max(np.abs(I.u[0][I.z_dofs])) > 0.1
    t = I.t + I.dt_cur
    U = I.U(t)
    wa = fd_weights(t, [t] + I.ts[:3], 2)
    u0 = I.u[0].copy()
    F = I._factorize(u0, U, t, wa)
    n = I.free.size
    g0, _ = I.residual(u0, t, U, wa)
    Jfd = np.empty((n, n))
    for k in range(n):
        du = u0.copy()
        du[I.free[k]] += 1e-7
        Jfd[:, k] = (I.residual(du, t, U, wa)[0] - g0)[I.free] / 1e-7
    err = np.linalg.norm(sla.lu_solve(F.lu, Jfd) - np.eye(n), 2)
    print(pressure, scheme, "||J^-1 J_fd - I|| =", err)
    assert err < bound


def test_per_step_fluid_update_and_wake_coarsening_errors_are_below_the_dt_error():
    """fluid_update="per_step" (wake velocity and body influence at the predictor) and the
    default far-wake coarsening change the answer far less than halving dt does.

    Measured (8 x 8, FFFF, R1 = 0.3, T0 = 0.45 = 0.84 T0*, sigma = 1e-3, z_center at t = 12 in
    the growth to large amplitude, relative to the exact implicit run, both at tol 1e-8;
    solver 0.8, predictor_order 2): per_step 2.0e-6, coarsening 0.1 / 2 3.2e-4, dt -> dt/2
    4.8e-2. The body influence is frozen at the predictor's surface, so per_step's error is the
    predictor's: with the order-4 guess of solver 0.5-0.7 it was 1.8e-8 (at tol 1e-4: 1.4e-6
    with cubic_te, 4.9e-7 before it; bilinear scheme, T0 = 0.1, t = 30: 4.1e-8, 7.6e-4,
    1.8e-2), but order 4 makes light membranes unstable (test_stepper.py). At the default tol
    1e-4 the iteration's own stopping point, which the guess moves, adds to it (per_step against
    the exact run, both at tol 1e-4: 1.44e-5 with predictor_order 2, 6.0e-6 with 4), so the
    freezing is measured at 1e-8 and the default tolerance's whole effect is checked against
    its documented bound (< 3e-5, docs/accuracy-cost.md), 3e-4 of the dt error."""
    base = dict(R1=0.3, T0=0.45, sigma=1e-3, stop="t_end", t_end=12.0, tol=1e-8)
    exact = dict(fluid_update="iterate", wake_coarsening=0.0)
    zc = {}
    for name, kw in [
        ("exact", exact),
        ("per_step", dict(exact, fluid_update="per_step")),
        ("coarsened", dict(fluid_update="per_step")),
        ("half_dt", dict(exact, fluid_update="per_step", dt=0.025, output_every=8)),
    ]:
        ds = simulate(small("FFFF", **base, **kw))
        assert ds.attrs["status"] == "ok"
        zc[name] = float(ds.z_center[-1])
    rel = {k: abs(v / zc["exact"] - 1) for k, v in zc.items()}
    print(rel)
    assert rel["half_dt"] > 5e-3  # the comparison scale itself (measured 5.7e-2)
    assert rel["per_step"] < 1e-4 * rel["half_dt"]  # measured ratio 4.3e-5 (order 4: 3.5e-7)
    assert rel["coarsened"] < 0.1 * rel["half_dt"]  # measured ratio 0.0058
    loose = {**base, "tol": 1e-4}
    zc_loose = float(
        simulate(small("FFFF", **loose, fluid_update="per_step", wake_coarsening=0.0)).z_center[-1]
    )
    assert abs(zc_loose / zc["exact"] - 1) < 3e-5  # measured 1.44e-5 (order 4: 6.0e-6)


def _started(case, t_stop):
    from solver.simulation import _Run

    I = _Run(case, None).integ
    I.start()
    while I.t < t_stop - 1e-9:
        I.step()
    return I


def test_finite_difference_jacobian_equals_the_exact_flat_state_one():
    # near the flat state the fluid part of the initial Jacobian is the exact z-z linearization
    # (solver.fluid.jacobians.flat_z_jacobian): the finite-difference fallback reproduces it
    # (measured ||J^-1 J_fd - I|| = 7.4e-5, split_te 1.1e-4: single-precision LU and O(FD_EPS))
    import scipy.linalg as sla

    from solver.stepper import fd_weights

    I = _started(small("FFFF", R1=0.1, T0=0.45, sigma=1e-5, t_end=5.0), 1.0)
    t = I.t + I.dt
    wa = fd_weights(t, [t] + I.ts[:3], 2)
    u = I.u[0].copy()
    F = I._factorize(u, I.U(t), t, wa)
    J_fd = I.fd_jacobian(u, I.U(t), t, wa)
    err = np.linalg.norm(sla.lu_solve(F.lu, J_fd) - np.eye(I.free.size), 2)
    print("||J^-1 J_fd - I|| =", err)
    assert err < 1e-3


def test_large_deflection_jacobian_on_the_free_dofs_is_the_full_one_restricted():
    # jacobians.jacobian assembles J[dofs][:, dofs] directly from interleaved operators (one
    # sparse-dense product, one sparse scatter). This checks the indexing of that assembly (the
    # matrix's content is checked against finite differences by
    # test_quasi_newton_jacobian_at_large_deflection_matches_finite_differences): in double
    # precision the restricted assembly sums the same terms in the same order, so it is bit for bit the full matrix
    # restricted; in single precision it differs by the float32 inverse and products (measured
    # 1.7e-7 of the largest entry for both schemes; bound 1e-6, ~16 float32 epsilons)
    from solver.fluid import jacobians

    for scheme in ("split_te", "cubic_te"):
        I = _started(small("FFFF", R1=0.3, T0=0.3, sigma=0.05, t_end=20.0, panel_scheme=scheme), 1.0)
        args = (I.fluid, I.r_of(I.u[0]), I.last_ev, I.dt, 1.0)
        ref = jacobians.jacobian(*args)[np.ix_(I.free, I.free)]
        sub = jacobians.jacobian(*args, dofs=I.free)
        assert sub.shape == ref.shape and np.array_equal(sub, ref)
        sub32 = jacobians.jacobian(*args, dofs=I.free, dtype=np.float32)
        assert sub32.dtype == np.float32
        assert np.abs(sub32 - ref).max() <= 1e-6 * np.abs(ref).max()


def test_a_step_the_approximate_jacobian_cannot_take_goes_through_by_finite_differences(monkeypatch):
    # a fluid Jacobian 100x too large makes quasi-Newton fail at dt and dt/2; the retry at dt/4
    # refactors by finite differences (FD_JACOBIAN_AFTER = 2) and converges (30x too large
    # fails at dt but converges at dt/2 in 40 iterations with the "bad" Broyden update)
    import solver.stepper as stepper

    I = _started(small("FFFF", R1=0.1, T0=0.45, sigma=0.05, t_end=20.0), 2.0)
    real_flat = stepper.jacobians.flat_z_jacobian
    real_full = stepper.jacobians.jacobian
    monkeypatch.setattr(stepper.jacobians, "flat_z_jacobian", lambda *a, **k: 100 * real_flat(*a, **k))
    monkeypatch.setattr(stepper.jacobians, "jacobian", lambda *a, **k: 100 * real_full(*a, **k))
    I.force_refactor = True
    t0 = I.t
    st = I.step()
    print("rejections", I.rejections, "fd jacobians", I.n_fd_jacobians, "iterations", st.iterations)
    assert I.n_fd_jacobians >= 1 and len(I.rejections) == 2
    assert st.dt == pytest.approx(I.dt / 4) and I.t == pytest.approx(t0 + I.dt / 4)
