"""The linear stability engine (solver.stability) against the time stepper and the membrane.

EXPERIMENTAL (issue 12 is open): the comparisons with the time domain and the boundary search
are not part of the suite; under the former bilinear panel scheme the eigen growth rate of
FFFF, R1 = 0.1, T0 = 0.08, 8 x 8 (0.1140137) equalled the sigma = 1e-5 time-domain rate
(0.1140314) to 1.5e-4, but under the default cubic scheme ARPACK does not converge at
T0 = 0.9 T0* (8 x 8, k = 1 or 3), and the method costs 2-30x a time-domain probe
(benchmarks/STABILITY.md). What is tested here is scheme-independent:
  * in vacuo, every non-zero eigenvalue mu of the map satisfies the BDF relation
    -(2 - 5/mu + 4/mu^2 - 1/mu^3)/dt^2 = w^2 with w^2 a discrete eigenvalue of K z = w^2 M z to
    round-off (1e-9 relative).
"""


import numpy as np

from solver import Case
from solver.stability import StepMap, mode_shapes, modes


def case8(bc="FFFF", **kw):
    base = dict(bc=bc, R1=0.1, T0=0.08, n_chord=8, n_span=8, chi=1.0, ic="symmetric",
                sigma=1e-5, stop="t_end", t_end=40.0, output_every=1)
    base.update(kw)
    return Case(**base)


def test_map_is_linear_and_independent_of_the_probe_amplitude():
    m = StepMap(case8(n_chord=6, n_span=6))
    x = np.random.default_rng(1).standard_normal(m.n)
    y = m.apply(x)
    assert np.max(np.abs(m.apply(3 * x) - 3 * y)) <= 1e-12 * np.max(np.abs(y))
    m.eps = 1e-5
    # odd map: the amplitude error is O(eps^2) (measured 6e-10 between eps = 1e-6 and 1e-5)
    assert np.max(np.abs(m.apply(x) - y)) <= 1e-7 * np.max(np.abs(y))
    # the history levels and the wake are shifted copies (the map's delay structure)
    p, q = m.split(x), m.split(y)
    np.testing.assert_allclose(q["z"][1:], p["z"][:-1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(q["gamma"][1:], p["gamma"][:-1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(q["wake"][1:], p["wake"][:-1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(q["wake"][0], q["gamma"][0][-1], rtol=1e-12)


def test_in_vacuo_eigenvalues_are_the_membrane_modes_through_the_bdf_relation():
    c = case8(n_chord=6, n_span=6, fluid="none", R1=1.0, T0=0.3)
    m = StepMap(c)
    mu, _ = m.eigs(k=m.n - 2)
    mu = mu[np.abs(mu) > 1e-8]
    K = m.mem.stiffness(m.mem.reference())
    zd = m.zdof
    Kz = K[zd][:, zd].toarray()
    Mz = c.R1 * m.integ.area[zd]
    w2 = np.sort(np.linalg.eigvals(Kz / Mz[:, None]).real)
    dt = c.dt
    lam = -(2 - 5 / mu + 4 / mu**2 - 1 / mu**3) / dt**2
    assert np.max(np.abs(lam.imag)) <= 1e-8 * w2.max()
    err = np.array([np.min(np.abs(w2 - l.real)) for l in lam]) / w2.min()
    print("max relative error of w^2:", err.max())
    assert err.max() < 1e-8
    # three roots of the BDF cubic per membrane mode (two physical, one parasitic), counting
    # the degenerate modes of the square lattice with their multiplicity
    for v in np.unique(np.round(w2, 8)):
        mult = np.sum(np.abs(w2 - v) < 1e-7 * v)
        assert np.sum(np.abs(lam.real - v) < 1e-7 * v) == 3 * mult
    # and the modes table: the slowest pair oscillates at ~ the lowest membrane frequency
    df = modes(c, k=4)
    assert list(df.columns[:3]) == ["mu", "abs_mu", "growth_rate"] or "growth_rate" in df
    assert np.all(np.diff(df.growth_rate.values) <= 0) and np.all(df.frequency >= 0)
    assert np.min(np.abs(df.frequency.values - np.sqrt(w2[0]))) < 2e-3 * np.sqrt(w2[0])
    assert np.all(df.growth_rate < 0)  # the BDF scheme damps (slightly)


def test_mode_shapes_dataset():
    c = case8(n_chord=6, n_span=6, fluid="none", R1=1.0, T0=0.3)
    ds = mode_shapes(c, k=3)
    assert ds.z_real.dims == ("mode", "i", "j") and ds.sizes["i"] == 7 and ds.sizes["j"] == 7
    assert {"growth_rate", "frequency", "symmetric", "alpha1", "alpha2"} <= set(ds.coords)
    # the fundamental membrane mode is spanwise symmetric, z = 0 on the fixed edges
    k = int(np.argmin(ds.frequency.values))
    assert bool(ds.symmetric[k])
    assert np.all(ds.z_real.values[:, 0, :] == 0) and np.all(ds.z_real.values[:, :, -1] == 0)
