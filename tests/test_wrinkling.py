"""Tests of the tension-field membrane (Case.wrinkling = "tension_field", solver.membrane).

Where the tolerances come from (measured with this code; u = float64 eps):
* In tension the relaxed law is the plain law, computed by a different (generic) kernel: energy,
  force and stiffness agree to 3-20 u relative (measured); asserted 256 u.
* The relaxed energy is not a polynomial (the tests of test_membrane extrapolate exactly), so
  its derivatives are checked by central differences of step 1e-6, whose truncation error is
  ~1e-13 here and whose round-off floor is u W / h ~ 4e-11: measured 5e-11 to 3.6e-10 relative
  to the largest entry over the three states below; asserted 5e-9.
* The point law: the relaxed density never exceeds the plain one (their difference in the
  wrinkled regime is Ks (eps2 + nu eps1)^2 / 2 >= 0) and its gradient is continuous across both
  regime boundaries (jump measured O(1e-12) for a 1e-12 step across; asserted 1e-9).
"""

from __future__ import annotations

import numpy as np
import pytest

from solver import Case, simulate
from solver.membrane import Membrane, _relaxed_point, min_principal_tension

U = np.finfo(float).eps


def pair(strain="green_lagrange", nu=0.3, clustering=0.5, nc=6, ns=5, chi=1.0, T0=0.3):
    c = Case(
        bc="FFFF",
        R1=1.0,
        T0=T0,
        nu=nu,
        chi=chi,
        n_chord=nc,
        n_span=ns,
        strain=strain,
        chord_clustering=clustering,
    )
    return Membrane.from_case(c), Membrane.from_case(c.replace(wrinkling="tension_field"))


def compressed_state(mem, s, seed):
    """Shortening of the reference to s = (chordwise, spanwise), with in-plane and out-of-plane
    noise."""
    rng = np.random.default_rng(seed)
    r = mem.reference() * np.array([s[0], s[1], 1.0])
    r[..., 2] += 0.05 * rng.standard_normal(r.shape[:2])
    r[..., :2] += 0.03 * rng.standard_normal(r.shape[:2] + (2,))
    return r


def regimes(mem, r):
    """Counts of (taut, wrinkled, slack) Gauss points, from the principal strains of the
    stress-free frame (written here in numpy, independently of the kernel)."""
    Ks, nu, A, B, C, a1, a2 = mem._mat
    P, Q = np.sqrt(A), np.sqrt(B)
    ii, jj = [0, 1, 0, 1], [0, 0, 1, 1]
    counts = np.zeros(3, int)
    for i in range(mem.n_chord):
        for j in range(mem.n_span):
            corners = np.array([r[i + a, j + b] for a, b in zip(ii, jj)])  # (4, 3)
            for g in range(4):
                g1, g2 = mem._D1[i, g] @ corners, mem._D2[i, g] @ corners
                E = np.array(
                    [
                        [P * (g1 @ g1 / 2 - a1), np.sqrt(P * Q) * (g1 @ g2) / 2],
                        [np.sqrt(P * Q) * (g1 @ g2) / 2, Q * (g2 @ g2 / 2 - a2)],
                    ]
                )
                e2, e1 = np.linalg.eigvalsh(E)
                counts[0 if e2 + nu * e1 >= 0 else (2 if e1 <= 0 else 1)] += 1
    return counts


#: compressed states with all three regimes (taut, wrinkled, slack Gauss points of 120):
#: [77 36 7], [31 71 18], [12 75 33]
STATES = [((0.85, 1.0), 0), ((0.8, 0.9), 1), ((0.75, 0.85), 2)]


def central(fun, x, h=1e-6):
    cols = []
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        cols.append((np.asarray(fun(x + e)) - np.asarray(fun(x - e))) / (2 * h))
    return np.array(cols).T


@pytest.mark.parametrize("strain", ["green_lagrange", "linearized"])
@pytest.mark.parametrize("nu,clustering", [(0.0, 0.0), (0.5, 0.5)])
def test_in_tension_the_relaxed_law_is_the_plain_law(strain, nu, clustering):
    plain, relaxed = pair(strain, nu, clustering)
    rng = np.random.default_rng(3)
    r = plain.reference() * 1.02
    r[..., 2] += 0.02 * rng.standard_normal(r.shape[:2])
    assert np.array_equal(regimes(relaxed, r), [4 * 6 * 5, 0, 0])
    f0, K0 = plain.force_and_stiffness(r)
    f1, K1 = relaxed.force_and_stiffness(r)
    e0, e1 = plain.energy(r), relaxed.energy(r)
    print(
        f"\nforce {np.abs(f1 - f0).max() / np.abs(f0).max() / U:.1f} u, stiffness "
        f"{abs(K1 - K0).max() / abs(K0).max() / U:.1f} u, energy {abs(e1 - e0) / e0 / U:.1f} u"
    )
    assert np.abs(f1 - f0).max() <= 256 * U * np.abs(f0).max()
    assert abs(K1 - K0).max() <= 256 * U * abs(K0).max()
    assert abs(e1 - e0) <= 256 * U * e0
    assert abs(K1 - K1.T).max() == 0.0


@pytest.mark.parametrize("s,seed", STATES)
def test_relaxed_force_and_stiffness_are_the_energy_derivatives(s, seed):
    plain, relaxed = pair()
    r = compressed_state(relaxed, s, seed)
    counts = regimes(relaxed, r)
    assert counts.min() > 0, counts  # all three regimes present
    x = r.reshape(-1)
    f = relaxed.force(r).reshape(-1)
    K = relaxed.stiffness(r).toarray()
    g_err = np.abs(central(relaxed.energy, x) + f).max() / np.abs(f).max()
    K_err = np.abs(central(lambda y: -relaxed.force(y).reshape(-1), x) - K).max() / np.abs(K).max()
    print(f"\nregimes {counts}: gradient {g_err:.2e}, Hessian {K_err:.2e}")
    assert g_err < 5e-9 and K_err < 5e-9
    # a relaxed energy: below the plain one wherever something is compressed
    assert relaxed.energy(r) < plain.energy(r)


@pytest.mark.parametrize("s,seed", STATES)
def test_compression_leaves_the_relaxed_stiffness_positive(s, seed):
    """The plain law's stiffness turns indefinite under compression (the ill-posed, wrinkling
    directions); the relaxed one stays positive definite on the free DOFs, so no in-vacuo mode
    can grow about a compressed state."""
    plain, relaxed = pair()
    r = compressed_state(relaxed, s, seed)
    assert min_principal_tension(plain, r) < -0.2
    free = relaxed.free_mask("FFFF").reshape(-1)

    def lowest(mem):
        K = mem.stiffness(r).toarray()[np.ix_(free, free)]
        return np.linalg.eigvalsh(K)[0]

    lo_plain, lo_relaxed = lowest(plain), lowest(relaxed)
    print(f"\nlowest stiffness eigenvalue: plain {lo_plain:.3g}, relaxed {lo_relaxed:.3g}")
    assert lo_plain < 0 < lo_relaxed


def point(a, b, c, Ks=1.3, nu=0.3):
    grad, hess = np.empty(3), np.empty((3, 3))
    w = _relaxed_point(a, b, c, Ks, nu, grad, hess)
    return w, grad.copy(), hess.copy()


def test_point_law_regimes_and_continuity():
    Ks, nu = 1.3, 0.3
    rng = np.random.default_rng(0)
    for a, b, c in rng.uniform(-0.2, 0.2, (2000, 3)):
        plain = 0.5 * Ks * (a * a + b * b + 2 * nu * a * b + 2 * (1 - nu) * c * c)
        w = point(a, b, c)[0]
        assert 0.0 <= w <= plain + 1e-16
    # uniaxial stretch eps1 along a direction theta, lateral strain below -nu eps1 (wrinkled):
    # the stress is the uniaxial tension E eps1 along that direction, E = Ks (1 - nu^2)
    th, e1, e2 = 0.4, 0.05, -0.03
    n, m = np.array([np.cos(th), np.sin(th)]), np.array([-np.sin(th), np.cos(th)])
    E = e1 * np.outer(n, n) + e2 * np.outer(m, m)
    w, g, _ = point(E[0, 0], E[1, 1], E[0, 1])
    S = np.array([[g[0], g[2] / 2], [g[2] / 2, g[1]]])  # dw/dE of the symmetric tensor
    assert w == pytest.approx(0.5 * Ks * (1 - nu**2) * e1**2, rel=1e-14)
    np.testing.assert_allclose(S, Ks * (1 - nu**2) * e1 * np.outer(n, n), atol=1e-15)
    # C1 across taut | wrinkled (eps2 = -nu eps1) and wrinkled | slack (eps1 = 0)
    for E1, E2 in [(0.05, -nu * 0.05), (0.0, -0.04)]:
        sides = []
        for d in (-1e-12, 1e-12):
            T = (E1 + (d if E1 == 0 else 0)) * np.outer(n, n) + (E2 + (d if E1 else 0)) * np.outer(m, m)
            sides.append(point(T[0, 0], T[1, 1], T[0, 1])[1])
        assert np.abs(sides[0] - sides[1]).max() < 1e-9


def test_a_run_that_stays_in_tension_is_the_same_run():
    c = Case(bc="FFFF", ic="skewed", R1=1.0, T0=0.3, n_chord=6, n_span=6, t_end=3.0, output_every=10)
    a, b = simulate(c), simulate(c.replace(wrinkling="tension_field"))
    assert a.attrs["compressed_time"] == b.attrs["compressed_time"] == 0.0
    za, zb = a["r"].values, b["r"].values
    print(f"\nmax |r_tf - r| = {np.abs(za - zb).max():.2e}")
    assert np.abs(za - zb).max() < 1e-10
    assert c.replace(wrinkling="tension_field").run_id != c.run_id == c.replace(wrinkling="none").run_id
    with pytest.raises(ValueError, match="wrinkling"):
        Case(R1=1.0, T0=0.3, wrinkling="stein")


def test_a_tensionless_membrane_in_flow_is_ill_posed_and_bending_bounds_it():
    """Why relaxing compression is not enough: where the chordwise tension vanishes (a wrinkled
    cell compressed chordwise), the fluid's static suction alone drives a divergence whose
    growth rate rises without bound under refinement, the grid's shortest wave the fastest
    (the flat-state linear engine; FFFF, R1 = 1, T0s = 10^-0.75, 8 spanwise panels; measured
    by studies/compression-and-wrinkling/tensionless.py: 2.64, 5.09, 8.80, 14.6 at 8, 16, 32, 64 chordwise panels).
    A bending rigidity bounds it (D = 1e-3: 2.21, 2.30, 2.25, 2.27), and with the tension kept
    (T0c = T0s) the rate converges (1.60, 1.96, 1.95, 1.93)."""
    from solver.stability import modes

    def rate(T0c, D, nc):
        c = Case(bc="FFFF", ic="symmetric", R1=1.0, T0c=T0c, T0s=10**-0.75, n_chord=nc, n_span=8, bending=D)
        return float(modes(c, k=1, shift=8.0, max_frequency=60.0).growth_rate[0])

    slack = [rate(1e-3, 0.0, n) for n in (8, 16, 32)]
    bent = [rate(1e-3, 1e-3, n) for n in (8, 16, 32)]
    taut = [rate(10**-0.75, 0.0, n) for n in (16, 32)]
    print(f"\ntensionless {slack}, with D = 1e-3 {bent}, taut {taut}")
    # unbounded: each doubling raises the rate by > 50 % (measured 93 %, 73 %)
    assert slack[1] > 1.5 * slack[0] and slack[2] > 1.5 * slack[1]
    # bounded: within 5 % from 8 to 32 panels (measured 4.0 %, 2.3 %); taut: 0.3 % (16 -> 32)
    assert max(abs(b / bent[-1] - 1) for b in bent) < 0.05
    assert abs(taut[1] / taut[0] - 1) < 0.01
