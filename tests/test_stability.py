"""The linear stability engine (solver.stability) against the time stepper, the static threshold
and the membrane.

* LinearStep (the assembled map) equals StepMap (the actual nonlinear step, linearized by a
  small-amplitude finite difference) to round-off: the engine is the time stepper's linearization.
* The shift-invert solve inverts Phi - sigma I exactly, and the Arnoldi search finds every
  eigenvalue inside the disk it reports (against a dense eigen-decomposition of the map).
* The leading growth rate and frequency equal those of sigma = 1e-5 time-domain runs, measured
  from the runs' z on the nodes by a Hankel DMD (an independent fit: it sees only the time series),
  to the accuracy of that fit (measured: 1.8e-6, 1.2e-4, 3.7e-4; bound 1e-3 as in issue 12).
* The zero-frequency crossing along T0 equals linear.divergence_threshold with the steady wake
  as long as the map's explicit wake (measured to 2e-9), and the practically infinite steady wake
  to the wake-length effect (measured 1.8e-4 at wake_length = 20).
* In vacuo the eigenvalues are the membrane's modes through the stepper's BDF relation.
"""

import math

import numpy as np
import pytest

from solver import Case
from solver.fluid.lattice import VortexLattice
from solver.linear import divergence_threshold
from solver.membrane import Membrane
from solver.stability import LinearStep, StepMap, boundary, mode_shapes, modes
from solver.stepper import Integrator


def case8(bc="FFFF", **kw):
    base = dict(
        bc=bc,
        R1=0.1,
        T0=0.08,
        n_chord=8,
        n_span=8,
        chi=1.0,
        ic="symmetric",
        sigma=1e-5,
        stop="t_end",
        t_end=40.0,
        output_every=1,
    )
    base.update(kw)
    return Case(**base)


@pytest.mark.parametrize(
    "bc,bending,pressure,scheme",
    [
        ("FFFF", 0.0, "bernoulli", "cubic_te"),
        ("FRFR", 0.0, "bernoulli", "cubic_te"),
        ("FFFF", 0.01, "bernoulli", "cubic_te"),
        ("FFFF", 0.0, "te_zero", "cubic_te"),
        ("FRFR", 0.0, "bernoulli", "split_te"),
        ("FFFF", 0.0, "bernoulli", "split_ring"),
    ],
)
def test_assembled_map_equals_the_actual_step(bc, bending, pressure, scheme):
    c = case8(
        bc, n_chord=6, n_span=6, R1=1.0, T0=0.3, bending=bending, pressure=pressure, panel_scheme=scheme
    )
    sm, ls = StepMap(c), LinearStep(c)
    assert ls.n == sm.n
    x = np.random.default_rng(1).standard_normal(sm.n)
    y_ref, y = sm.apply(x), ls.apply(x)
    # StepMap's own error is the O(eps^2) amplitude error, ~1e-10 (measured 2.6e-11 for FFFF)
    assert np.max(np.abs(y - y_ref)) <= 3e-10 * np.max(np.abs(y_ref))
    # the delay structure: history levels and wake rows are shifted copies
    p, q = ls.split(x), ls.split(y)
    np.testing.assert_array_equal(q["z"][1:], p["z"][:-1])
    np.testing.assert_array_equal(q["wake"][1:], p["wake"][:-1])
    np.testing.assert_array_equal(q["wake"][0], q["gamma"][0][-1])


def test_step_map_is_linear_and_independent_of_the_probe_amplitude():
    m = StepMap(case8(n_chord=6, n_span=6))
    x = np.random.default_rng(1).standard_normal(m.n)
    y = m.apply(x)
    assert np.max(np.abs(m.apply(3 * x) - 3 * y)) <= 1e-12 * np.max(np.abs(y))
    m.eps = 1e-5
    # odd map: the amplitude error is O(eps^2) (measured 6e-10 between eps = 1e-6 and 1e-5)
    assert np.max(np.abs(m.apply(x) - y)) <= 1e-7 * np.max(np.abs(y))


@pytest.mark.parametrize("sigma", [np.exp(0.5 * 0.05), np.exp(complex(0.5, 2.0) * 0.05)])
def test_shift_invert_inverts_phi_minus_sigma(sigma):
    ls = LinearStep(case8(n_chord=6, n_span=6, R1=1.0, T0=0.3))
    b = np.random.default_rng(2).standard_normal(ls.n)
    x = ls.shift_invert(sigma).matvec(b)
    assert np.max(np.abs(ls.apply(x.real) + 1j * ls.apply(x.imag) - sigma * x - b)) <= 1e-11 * np.max(
        np.abs(b)
    )


@pytest.mark.parametrize(
    "bc,fluid", [("FFFF", "vortex_lattice"), ("FRFR", "vortex_lattice"), ("FFFF", "none")]
)
@pytest.mark.parametrize("sigma", [np.exp(0.5 * 0.05), np.exp(complex(0.5, 2.0) * 0.05)])
def test_block_factorization_solves_the_reduced_system(bc, fluid, sigma):
    """The z block eliminated (sparse) and the flow's Schur complement factored dense equal a
    dense solve of T(sigma) (round-off: measured 8e-13 at 20 x 40)."""
    ls = LinearStep(case8(bc, n_chord=6, n_span=6, R1=1.0, T0=0.3, fluid=fluid))
    T = ls.T(sigma)
    r = np.random.default_rng(3).standard_normal(T.shape[0]) * (1 + 0.3j if T.dtype == complex else 1)
    y = ls.factor(sigma)(r)
    assert np.max(np.abs(T @ y - r)) <= 1e-12 * np.max(np.abs(T)) * np.max(np.abs(y))


def test_arnoldi_finds_every_eigenvalue_inside_its_disk():
    # a short wake keeps the state small enough for a dense eigen-decomposition (n = 558)
    c = case8(n_chord=6, n_span=6, R1=1.0, T0=0.3, wake_length=4.0)
    ls = LinearStep(c)
    mu_all = np.linalg.eigvals(ls.matrix())
    for centre in (0.0, 2.0):
        mu, _, rho = ls.eigs(12, 0.5, centre)
        sigma = np.exp(complex(0.5, centre) * c.dt)
        inside = mu_all[np.abs(mu_all - sigma) < rho * (1 - 1e-9)]
        found = mu[np.abs(mu - sigma) < rho * (1 - 1e-9)]  # the farthest (one or a pair) sit on it
        assert inside.size == found.size >= mu.size - 2
        for w in inside:
            assert np.min(np.abs(mu - w)) <= 1e-8 * abs(w)


@pytest.mark.parametrize("bc,n_span", [("FFFF", 6), ("FRFR", 6), ("FRFR", 5)])
def test_the_two_parity_folds_hold_every_mode_of_the_map(bc, n_span):
    # a short wake: the dense map (n = 558 at 6 x 6) against its two folds; an odd span count
    # has a self-mirror panel strip (and no midspan node line)
    c = case8(bc=bc, n_chord=6, n_span=n_span, R1=1.0, T0=0.3, wake_length=4.0)
    ls = LinearStep(c)
    assert ls.symmetric_lattice()
    mu_all = np.sort_complex(np.linalg.eigvals(ls.matrix()))
    folds = [ls.fold(+1), ls.fold(-1)]
    assert sum(f.n for f in folds) == ls.n
    mu_f = np.sort_complex(np.concatenate([np.linalg.eigvals(f.matrix()) for f in folds]))
    # the modes that matter (|mu| > 0.9: growth rates above -2.1 at dt = 0.05) to 1e-9
    # (measured <= 1e-12 relative, 55-75 of them); the rest (the BDF's parasitic roots, the wake delay line's cluster at 0) are ill-conditioned
    # in a dense eigen-decomposition (measured up to 2e-8 apart) and only counted
    big = np.abs(mu_all) > 0.9
    assert big.sum() == (np.abs(mu_f) > 0.9).sum() and big.sum() > 20
    for w in mu_all[big]:
        assert np.min(np.abs(mu_f - w)) <= 1e-9 * abs(w)
    # a folded eigenvector expands to an eigenvector of the whole map, of its own parity
    for f, sign in zip(folds, (1, -1)):
        mu, V, _ = f.eigs(4, 0.5, 0.0)
        x = f.expand(V[:, 0])
        assert np.linalg.norm(ls.apply(x) - mu[0] * x) <= 1e-9 * np.linalg.norm(x)
        z = ls.z_shape(x)
        assert np.allclose(z[:, ::-1], sign * z, atol=1e-12)


def test_the_parity_split_search_finds_the_whole_maps_modes(monkeypatch):
    import solver.stability as st

    c = case8(bc="FRFR", R1=1.0, T0=10**-0.3)
    monkeypatch.setattr(st, "SPLIT_PARITY", False)
    whole = modes(c, k=12)
    monkeypatch.setattr(st, "SPLIT_PARITY", True)
    split = modes(c, k=12)
    assert split.attrs["parities"] == 2 and whole.attrs["parities"] == 1
    # every mode both searches cover (frequency below both covers; growth rate above -0.01, well
    # inside the disks, not on their rims) is in both, same parity, to ARPACK's tol 1e-7
    top = min(whole.attrs["complete_below_frequency"], split.attrs["complete_below_frequency"])
    for df, other in ((whole, split), (split, whole)):
        for _, r in df[(df.frequency < top - 0.05) & (df.growth_rate > -0.01)].iterrows():
            d = np.abs(other.mu.values - r.mu)
            assert d.min() <= 1e-7 * abs(r.mu), r
            assert bool(other.symmetric.values[np.argmin(d)]) == bool(r.symmetric)


def _time_domain(case, wake_mode="lumped"):
    """z on the free nodes at every step of a sigma = 1e-5 run of the time stepper."""
    mem = Membrane.from_case(case)
    I = Integrator(case, mem, VortexLattice.from_case(case, wake_mode=wake_mode))
    I.start()
    ts, Z = [], []
    while I.t < case.t_end - 1e-9:
        I.step()
        ts.append(I.t)
        Z.append(I.u[0][I.z_dofs].copy())
    return np.array(ts), np.array(Z)


def _dmd_dominant(t, Z, t0, t1, every=4, delays=6):
    """Growth rate and angular frequency of the dominant mode of the snapshots z(t) in
    [t0, t1] by a Hankel (time-delay) DMD: the eigenvalue whose mode carries the largest
    amplitude at the window's end. Uses nothing but the time series."""
    sel = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    X = Z[sel][::every]
    h = (t[sel][1] - t[sel][0]) * every
    X = X / np.abs(X).max()
    H = np.hstack([X[delays - q : len(X) - q] for q in range(delays + 1)]).T
    X0, X1 = H[:, :-1], H[:, 1:]
    U, S, Vt = np.linalg.svd(X0, full_matrices=False)
    r = int(np.sum(S > 1e-9 * S[0]))
    U, S, Vt = U[:, :r], S[:r], Vt[:r]
    mu, W = np.linalg.eig(U.T @ X1 @ Vt.T / S)
    Phi = X1 @ Vt.T / S @ W
    b = np.linalg.lstsq(Phi, X1[:, -1].astype(complex), rcond=None)[0]
    j = np.argmax(np.abs(b) * np.linalg.norm(Phi, axis=0))
    s = np.log(complex(mu[j])) / h
    return s.real, abs(s.imag)


@pytest.mark.parametrize(
    "kw, window, wake_mode",
    [
        # growth next to the divergence threshold, FFFF (T0* = 0.5387 at 8 x 8): a slow
        # oscillation, 0.05100 at angular frequency 0.0643 (split_te 0.05828 at 0.0570), next
        # symmetric +0.0390 at 2.80
        (dict(bc="FFFF", R1=3.0, T0=0.535), (5.0, 28.0), "lumped"),
        # growing divergence, FRFR (T0* = 0.8420 at 8 x 8; split_ring: 0.12221, next symmetric
        # +0.0290 at 3.63; at T0 = 0.83 the leading 0.0496 (split_te 0.0578) is too close to that
        # weakly growing mode for the window)
        (dict(bc="FRFR", R1=3.0, T0=0.81), (10.0, 35.0), "lumped"),
        # an oscillatory mode (light membrane above its flutter boundary: -0.03171 at 2.0626, next
        # symmetric -0.45). It decays, so the time
        # domain runs with the far ring truncated: with the lumped far ring, the ring carries the
        # early, larger history as a near-neutral mode that dominates the decayed signal; the map
        # holds the far ring at zero (module doc), i.e. it IS the truncated wake's map
        (dict(bc="FFFF", R1=10**-1.5, T0=10**0.25), (20.0, 45.0), "truncate"),
    ],
)
def test_leading_mode_equals_the_time_domain_growth(kw, window, wake_mode):
    c = case8(**kw, t_end=window[1])
    df = modes(c, 2)
    g_eig, f_eig = df.growth_rate.iloc[0], df.frequency.iloc[0]
    t, Z = _time_domain(c, wake_mode)
    assert np.abs(Z[-1]).max() < 2e-3  # still linear
    g, f = _dmd_dominant(t, Z, *window)
    print(f"eigen {g_eig:.7f} {f_eig:.6f}, time domain {g:.7f} {f:.6f}")
    assert abs(g - g_eig) <= 1e-3 * abs(g_eig)
    assert abs(f - f_eig) <= 1e-3 * max(f_eig, 1e-12) or f == f_eig == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("bc", ["FFFF", "FRFR"])
def test_zero_frequency_crossing_is_the_divergence_threshold(bc):
    # The map has a real eigenvalue mu = 1 (rate 0, frequency 0) exactly at the static threshold
    # of solver.linear (with the map's finite wake), and that real mode's rate changes sign
    # there. (The leading rate need not cross there: on split_te's 8 x 8 lattice the smooth
    # flutter mode grows on both sides of T0*, up to ~2.2 T0*, and turns into a real pair near
    # T0*.)
    c = case8(bc, R1=1.0, T0=0.5)
    extent = LinearStep(c).wake_extent
    T_short = divergence_threshold(c, far=extent)[0]
    T_inf = divergence_threshold(c)[0]
    rates = []
    for f in (1 - 1e-4, 1.0, 1 + 1e-4):
        # max_frequency 0: the real axis' disk only
        df = modes(c.replace(T0=f * T_short), k=6, max_frequency=0.0)
        g = df[df.real].growth_rate.values
        rates.append(g[np.argmin(np.abs(g))])
    print(bc, T_short, T_inf, rates)
    # measured at 0.999 / 1 / 1.001 T0* (8 x 8): cubic_te +0.0023, 2e-11, -0.0023 (FFFF;
    # FRFR +0.0024, 3e-11, -0.0025): growth below T0*, decay above. With the default split_te
    # -0.0038, -4e-11, +0.0040: there this root is s = -K/C of a real pair with a negative
    # aerodynamic damping C (its partner -C/M = +0.19 is the growing divergence root; both from
    # the flutter pair). At 1 -/+ 1e-4 T0* with the default split_ring: FFFF -0.00046, -3e-11,
    # +0.00047; FRFR -0.00189, -1.5e-10, +0.00211 (there the pair meets its partner, +0.035 at
    # T0*, and turns complex before 1.001 T0*: hence the 1e-4 steps)
    assert rates[0] * rates[2] < 0
    assert abs(rates[1]) < 1e-4 * min(abs(rates[0]), abs(rates[2]))
    # the finite explicit wake: measured -1.8e-4 (FFFF and FRFR at wake_length = 20)
    assert -3e-4 < T_short / T_inf - 1 < 0
    # the root-found boundary of the cubic_te lattice, whose leading real rate crosses at T0*
    # (split_te's stays positive through T0*: the growing partner +0.19 of the real pair, still
    # +0.017 at T0 = 0.9 on 8 x 8); max_frequency 0: the real axis' disk only
    c = c.replace(panel_scheme="cubic_te")
    T_short = divergence_threshold(c, far=LinearStep(c).wake_extent)[0]
    b = boundary(c, "T0", bracket=(0.3, 0.9), xtol=1e-7, max_frequency=0.0)
    assert b["crossing"] == "divergence" and b["type"] == "divergence" and b["symmetric"]
    assert abs(b["critical"] / T_short - 1) < 1e-6  # measured 2e-9 (FFFF)


def test_in_vacuo_eigenvalues_are_the_membrane_modes_through_the_bdf_relation():
    c = case8(n_chord=6, n_span=6, fluid="none", R1=1.0, T0=0.3)
    ls = LinearStep(c)
    mu = np.linalg.eigvals(ls.matrix())
    mu = mu[np.abs(mu) > 1e-8]
    K = ls.mem.stiffness(ls.mem.reference())
    zd = ls.zdof
    Kz = K[zd][:, zd].toarray()
    Mz = c.R1 * np.repeat(ls.mem.lumped_area.reshape(-1), 3)[zd]
    w2 = np.sort(np.linalg.eigvals(Kz / Mz[:, None]).real)
    dt = c.dt
    lam = -(2 - 5 / mu + 4 / mu**2 - 1 / mu**3) / dt**2
    assert np.max(np.abs(lam.imag)) <= 1e-8 * w2.max()
    err = np.array([np.min(np.abs(w2 - l.real)) for l in lam]) / w2.min()
    assert err.max() < 1e-8
    # three roots of the BDF cubic per membrane mode (two physical, one parasitic)
    for v in np.unique(np.round(w2, 8)):
        mult = np.sum(np.abs(w2 - v) < 1e-7 * v)
        assert np.sum(np.abs(lam.real - v) < 1e-7 * v) == 3 * mult
    # the modes table: sorted by growth rate, the slowest pair near the lowest frequency
    df = modes(c, k=4)
    assert np.all(np.diff(df.growth_rate.values) <= 0) and np.all(df.frequency >= 0)
    assert np.min(np.abs(df.frequency.values - np.sqrt(w2[0]))) < 2e-3 * np.sqrt(w2[0])
    assert np.all(df.growth_rate < 0)  # the BDF scheme damps (slightly)
    assert df.attrs["complete_below_frequency"] > 0


def test_mode_shapes_dataset():
    c = case8(n_chord=6, n_span=6, fluid="none", R1=1.0, T0=0.3)
    ds = mode_shapes(c, k=3)
    assert ds.z_real.dims == ("mode", "i", "j") and ds.sizes["i"] == 7 and ds.sizes["j"] == 7
    assert {"growth_rate", "frequency", "symmetric", "alpha1", "alpha2"} <= set(ds.coords)
    # the fundamental membrane mode is spanwise symmetric, z = 0 on the fixed edges
    k = int(np.argmin(ds.frequency.values))
    assert bool(ds.symmetric[k])
    z = ds.z_real.values[k]
    assert np.all(z[0] == 0) and np.all(z[:, 0] == 0)


def test_a_failed_point_is_a_row_and_the_line_goes_on(monkeypatch):
    import solver.stability as stab
    from solver.study.stability_scene import compute_line

    # bookkeeping only: the former default scheme, whose 4 x 4 lattice has one crossing in the
    # line (split_te's 4 x 4 lattice still flutters weakly at T0 = 3)
    c = case8(n_chord=4, n_span=4, R1=1.0, wake_length=4.0, panel_scheme="cubic_te")
    pts = [
        [f"p{i}", {"T0": T0}, c.replace(T0=T0).to_dict(drop_defaults=True)]
        for i, T0 in enumerate((0.1, 0.3, 1.5))
    ]
    line = {"id": "0" * 16, "axis": "T0", "max_frequency": 2.0, "xtol": 1e-4, "points": pts}
    real = stab.point

    def flaky(case, *a, **kw):
        if abs(case.T0 - 0.3) < 1e-12:
            raise stab.spla.ArpackNoConvergence("no convergence (test)", [], [])
        return real(case, *a, **kw)

    monkeypatch.setattr(stab, "point", flaky)
    out = compute_line(line, progress=lambda m: None)
    st = [p["status"] for p in out["points"]]
    assert st == ["ok", "failed", "ok"] and "ArpackNoConvergence" in out["points"][1]["reason"]
    assert out["crossings"] == []  # no crossing is sought next to a failed point
    monkeypatch.setattr(stab, "point", real)
    out = compute_line(line, progress=lambda m: None)
    (x,) = out["crossings"]
    assert x["status"] == "ok" and 0.3 < x["critical"] < 1.5 and x["crossing"] in ("divergence", "flutter")


def generalized_aero_force(n, omega, scheme):
    """phi^T F(omega) / phi: the lattice's linear load on the smooth first membrane mode phi
    (FFFF, chi = 1, n x 16 panels) oscillating at angular frequency omega (the map's own
    reduced flow rows at sigma = exp(i omega dt)): real part the aerodynamic stiffness, imaginary
    part the aerodynamic damping."""
    m = LinearStep(
        Case(bc="FFFF", R1=1.0, T0=0.5, n_chord=n, n_span=16, panel_scheme=scheme, chord_clustering=0.0)
    )  # uniform nodes: phi below is sampled on them
    i, j = np.unravel_index(m.free_z, m.shape_nodes)
    phi = np.sin(np.pi * i / n) * np.sin(np.pi * j / 16)
    s = np.exp(1j * omega * m.dt)
    ck, _, cb = m._coefficients(s)
    Mgg = (ck * m.A0).astype(complex)
    Mgg[:, m.te] += m.B(s)
    G = np.linalg.solve(Mgg, (ck * m.G1 + cb * m.S) @ phi)
    return complex(phi @ (m.Pa @ (cb * G) + m.Pc @ (ck * (m.Dc @ G))) / s)


def test_split_te_places_both_parts_of_the_pressure_at_second_order():
    """The aerodynamic stiffness (omega = 0) and damping (omega = 0.23, the near-boundary flutter
    mode) of a smooth mode against chordwise refinement 16, 32, 64. cubic_te applies the
    convective part (q1 x the bound vortex, at the 1/4 line) at the 3/4 point: its stiffness is
    first order (measured 1.924, 1.991, 2.022: order 1.08); split_te puts that part on the bound
    vortex and the wake's first line on the trailing edge: stiffness order 1.9 (2.0450, 2.0507,
    2.0522), damping order 1.4 (-0.0447, -0.0476, -0.0487), both to the same limits (2.053,
    -0.049) (studies/panel-schemes/README.md, "`split_te`: each part of the pressure where it lives
    (solver 0.1 option, default 0.2–0.6)")."""

    def order(v):
        return math.log2(abs(v[1] - v[0]) / abs(v[2] - v[1]))

    ns = (16, 32, 64)
    old = [generalized_aero_force(n, 0.0, "cubic_te").real for n in ns]
    new = [generalized_aero_force(n, 0.0, "split_te").real for n in ns]
    damp = [generalized_aero_force(n, 0.23, "split_te").imag for n in ns]
    assert 0.9 < order(old) < 1.3 and order(new) > 1.7 and order(damp) > 1.2
    assert abs(new[2] - old[2]) < 0.04 and abs(new[2] - new[1]) < 0.1 * abs(old[2] - old[1])


def test_the_map_about_a_steady_state_at_the_flat_state_is_the_flat_engine():
    # solver.deflected linearizes the actual step about any steady state, all DOFs (in-plane
    # too) by a one-sided difference; about the flat state its leading mode must be the flat
    # engine's (LinearStep, validated against StepMap and sigma = 1e-5 runs). Measured at 6 x 6,
    # FFFF, R1 = 1, T0 = 10^-0.3: 0.279073 against 0.279076 (1.1e-5 relative: the O(eps)
    # one-sided difference), both real and spanwise symmetric
    from solver.deflected import deflected_modes

    c = Case(bc="FFFF", R1=1.0, T0=10**-0.3, n_chord=6, n_span=6)
    flat = modes(c, k=1).iloc[0]
    d = deflected_modes(c, np.zeros((7, 7, 3)), k=1, horizon=1.0)
    about = d.iloc[0]
    assert about.growth_rate == pytest.approx(flat.growth_rate, rel=1e-4)
    assert about.real and flat.real and about.symmetric and flat.symmetric
    assert d.attrs["about"] == "steady" and d.attrs["z_center"] == 0.0


def test_the_mirror_image_of_a_hump_has_its_map_and_the_exact_jacobian_the_same_map():
    # the coupled map is symmetric under z -> -z, Gamma -> -Gamma: the map about the down hump is
    # the mirrored map about the up hump, so the two have one spectrum (the attractors' engine job
    # tests only one of the two: solver.study.attractors.compute_cell). And iterating every step
    # with the finite-difference Jacobian at the base (DeflectedMap's default) gives the map of
    # the stepper's approximate Jacobian, to the tolerance of the steps, in fewer iterations.
    # Measured at 6 x 6 (fig. 2's cell), 20 steps: mirror 5.6e-10 relative (1.3 unmirrored); the two Jacobians 4.9e-7
    # relative, 2.3 against 14.6 iterations a step; the leading modes of the two humps by
    # deflected_modes, +0.019273 (omega 2.3827) both
    from solver.deflected import DeflectedMap
    from solver.steady import steady_states

    c = Case(bc="FFFF", R1=10**-0.5, T0=10**-0.5, n_chord=6, n_span=6)
    states = steady_states(c)  # sorted by z_center: the up hump first, the down hump last
    up, down = states[0], states[-1]
    assert up.z_center > 0.1 and down.z_center == pytest.approx(-up.z_center, rel=1e-9)
    M_up, M_down, M_approx = (
        DeflectedMap(c, up),
        DeflectedMap(c, down),
        DeflectedMap(c, up, exact_jacobian=False),
    )
    flip = np.concatenate(
        [np.tile(np.where(M_up.free % 3 == 2, -1.0, 1.0), M_up.n_u), -np.ones(M_up.n - M_up.sizes[0])]
    )
    x = np.random.default_rng(1).standard_normal(M_up.n)
    y_up, y_approx = M_up.apply(x, 20), M_approx.apply(x, 20)
    y_down = flip * M_down.apply(flip * x, 20)
    scale = np.max(np.abs(y_up))
    assert np.max(np.abs(y_down - y_up)) < 1e-7 * scale
    assert np.max(np.abs(y_approx - y_up)) < 5e-6 * scale
    assert M_up.n_iterations / M_up.n_steps < 3.5 < M_approx.n_iterations / M_approx.n_steps


def test_the_map_about_a_spanwise_mirror_image_is_the_mirrored_map():
    # the coupled map is equivariant under the spanwise reflection alpha2 -> -alpha2 (nodes
    # (i, j) -> (i, ns - j) with y -> -y; the rings' and the wake's circulations (i, j) ->
    # (i, ns - 1 - j), the same sign: spanwise vorticity keeps its sign under the reflection), so
    # the linearized map about an asymmetric state and about its mirror image have one spectrum
    # (solver.study.attractors.compute_cell tests only one of the two). Measured at 6 x 6 (fig.
    # 2's cell, the up hump plus an asymmetric bump), 20 steps: 1.2e-9 relative (0.19 unmirrored);
    # the two base trajectories 1.6e-13
    from solver.deflected import DeflectedMap
    from solver.steady import steady_states

    c = Case(bc="FFFF", R1=10**-0.5, T0=10**-0.5, n_chord=6, n_span=6)
    nc, ns = c.n_chord, c.n_span
    u = np.array(steady_states(c)[0].u, float)
    a1, a2 = np.linspace(-1, 1, nc + 1)[:, None], np.linspace(-1, 1, ns + 1)[None, :]
    u[..., 2] += 0.05 * (1 - a1**2) * (1 - a2**2) * a2 * (1 + a1)
    M, M_mirror = DeflectedMap(c, u), DeflectedMap(c, u[:, ::-1, :] * np.array([1.0, -1.0, 1.0]))
    full = np.arange(M.integ.mask.size).reshape(nc + 1, ns + 1, 3)
    sign = np.tile([1.0, -1.0, 1.0], (nc + 1) * (ns + 1))[M.free]
    pos = np.full(M.integ.mask.size, -1)
    pos[M.free] = np.arange(M.free.size)
    src = pos[full[:, ::-1, :].ravel()[M.free]]
    assert (src >= 0).all()  # the free nodes are closed under the reflection (FFFF)

    def mirror(x):
        p = M.split(x)
        return np.concatenate(
            [(p["u"][:, src] * sign).ravel(), p["gamma"][:, :, ::-1].ravel(), p["wake"][:, ::-1].ravel()]
        )

    x = np.random.default_rng(1).standard_normal(M.n)
    y = M.apply(x, 20)
    scale = np.max(np.abs(y))
    assert np.max(np.abs(mirror(M_mirror.apply(mirror(x), 20)) - y)) < 1e-7 * scale
    assert np.max(np.abs(M_mirror.apply(x, 20) - y)) > 1e-2 * scale  # the test can tell them apart
    assert np.max(np.abs(mirror(M_mirror.base(20)) - M.base(20))) < 1e-10 * np.max(np.abs(M.base(20)))


def test_a_start_of_one_spanwise_parity_still_finds_the_leading_mode():
    # the map keeps spanwise parity to round-off, so Arnoldi from a purely antisymmetric
    # deviation (or an exactly symmetric run's: the settled check's start) sees only that
    # parity's modes; deflected_modes adds its seeded random vector to the start. Measured at
    # 6 x 6, cubic_te, fig. 2's hump (z_center 0.1764), k = 1, tol 1e-4: the start alone gives
    # the antisymmetric -0.0842 (omega 5.27); with the random part the leading symmetric -0.07256
    # (omega 5.55), as a random start with k = 4 does
    from solver.deflected import deflected_modes
    from solver.steady import hump_guesses, integrator_at_rest, steady_state

    c = Case(
        bc="FFFF", ic="symmetric", R1=10**-0.5, T0=10**-0.5, n_chord=6, n_span=6, panel_scheme="cubic_te"
    )
    hump = steady_state(c, hump_guesses(c)["hump_up"])
    dz = np.random.default_rng(1).standard_normal((7, 7))
    I, _ = integrator_at_rest(c, hump.u, 1e-4 * 0.5 * (dz - dz[:, ::-1]))
    lead = deflected_modes(c, hump, k=1, horizon=2.0, tol=1e-4, start=I.get_state()).iloc[0]
    assert lead.symmetric and lead.growth_rate == pytest.approx(-0.07256, abs=2e-4)


@pytest.mark.slow
def test_a_humps_leading_rate_is_the_decay_of_a_time_domain_perturbation():
    # fig. 2's hump (cubic_te at 6 x 6, where it is the settled state): the deflected engine's
    # leading mode, and the same stepper started on the hump plus 1e-6 of that mode's real part
    # beside an unperturbed copy; the gap between the two decays at the engine's rate. Measured:
    # engine -0.07256 (omega 5.55, symmetric), time domain -0.07246 (fit over t in [7.5, 30])
    # and -0.07260 (its peaks): 0.15 %
    from solver.deflected import DeflectedMap, deflected_modes
    from solver.steady import hump_guesses, steady_state

    c = Case(bc="FFFF", R1=10**-0.5, T0=10**-0.5, n_chord=6, n_span=6, panel_scheme="cubic_te")
    st = steady_state(c, hump_guesses(c)["hump_up"])
    df = deflected_modes(c, st, k=2, horizon=2.0)
    rate = float(df.growth_rate.iloc[0])
    assert rate < 0 and df.symmetric.iloc[0]
    v = df.attrs["_vectors"][0]
    v = v.real if np.linalg.norm(v.real) >= np.linalg.norm(v.imag) else v.imag
    pert, base = DeflectedMap(c, st), DeflectedMap(c, st)
    pert._write(pert.x0 + 1e-6 * v / np.abs(v).max())
    base._write(base.x0)
    t, gap = [], []
    for k in range(int(30 / c.dt)):
        pert.integ.step()
        base.integ.step()
        t.append(k * c.dt)
        gap.append(np.linalg.norm(pert._read() - base._read()))
    t, gap = np.array(t), np.array(gap)
    late = t >= 7.5
    measured = np.polyfit(t[late], np.log(gap[late]), 1)[0]
    assert measured == pytest.approx(rate, rel=0.02)
