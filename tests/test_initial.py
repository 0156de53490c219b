"""Initial shapes: the symmetry-breaking seed (Case.asymmetry_seed)."""

import numpy as np
import pytest

from solver import Case, simulate
from solver.grid import chord_nodes, span_nodes
from solver.initial import prescribed_z

BASE = dict(R1=1.0, T0=0.3, n_chord=8, n_span=8)


def lattice(c):
    return chord_nodes(c.n_chord, c.chord_clustering), span_nodes(c.n_span, c.chi)


@pytest.mark.parametrize("ic", ["skewed", "symmetric"])
def test_seed_breaks_mirror_and_rotation_symmetry(ic):
    c0 = Case(ic=ic, **BASE)
    c1 = c0.replace(asymmetry_seed=1e-6)
    a1, a2 = lattice(c0)
    s = a2 / c0.chi
    seed = 1e-6 * np.outer(np.cos(np.pi * a1 / 2), np.cos(np.pi * s / 2) * (1 + s) / 2)
    for t in (0.0, 0.05, 0.1, 0.15):  # the same seed at every start step: no added velocity
        d = prescribed_z(c1, t, a1, a2) - prescribed_z(c0, t, a1, a2)
        assert np.allclose(d, seed, rtol=1e-9, atol=1e-18)
        # mirror alpha2 -> -alpha2 and rotation (y, z) -> (-y, -z) both change the seed
        assert np.abs(d - d[:, ::-1]).max() > 0.3e-6 and np.abs(d + d[:, ::-1]).max() > 0.3e-6
        assert (d[0] == 0).all() and (d[-1] == 0).all() and (d[:, 0] == 0).all() and (d[:, -1] == 0).all()


def test_seed_zero_is_the_default_and_keeps_the_run_id():
    assert Case(**BASE).replace(asymmetry_seed=0.0).run_id == Case(**BASE).run_id
    with pytest.raises(ValueError, match="asymmetry_seed"):
        Case(asymmetry_seed=float("nan"), **BASE)
    # either sign (an attractor census seeds both): the negative seed is the mirror image in z
    c = Case(ic="symmetric", **BASE)
    a1, a2 = lattice(c)
    up = prescribed_z(c.replace(asymmetry_seed=1e-3), 0.0, a1, a2) - prescribed_z(c, 0.0, a1, a2)
    down = prescribed_z(c.replace(asymmetry_seed=-1e-3), 0.0, a1, a2) - prescribed_z(c, 0.0, a1, a2)
    assert np.allclose(down, -up, atol=1e-18) and np.abs(up).max() > 1e-4


def test_seeded_symmetric_run_is_asymmetric_at_the_seed_level():
    """Unseeded, the symmetric start stays symmetric to round-off; seeded at 1e-7, the stored
    start has the z_asymm of the seeded shape (4.6e-5 relative to sigma = 1e-3) and it stays of
    that order over the first time unit (measured 2.5e-5 at t = 1: the seed is not lost or
    amplified at the start). The unseeded floor is the rounding of the single-precision
    quasi-Newton solve (stepper.JACOBIAN_DTYPE) wherever a step converges in one iteration: with
    predictor_order 4 (the default of solver 0.5-0.7) these steps do from t ~ 0.4 (measured
    z_asymm 5.5e-11 at t <= 1, six decades below the seeded run; ~3e-12 at t = 4 ... 20, as with
    order 2); with the default order-2 guess every step here takes two, and the floor is
    6.5e-14."""
    from solver.diagnostics import series

    c = Case(ic="symmetric", t_end=1.0, n_chord=6, n_span=6, R1=1.0, T0=0.3)
    za0 = simulate(c).z_asymm.values
    c1 = c.replace(asymmetry_seed=1e-7)
    za1 = simulate(c1).z_asymm.values
    a1, a2 = lattice(c1)
    expected = series(prescribed_z(c1, 0.0, a1, a2)[None], a1, a2)[1][0]
    assert za0.max() < 1e-12
    assert simulate(c.replace(predictor_order=4)).z_asymm.values.max() < 1e-9
    assert za1[0] == pytest.approx(expected, rel=1e-9) and expected > 1e-5
    assert 0.2 < za1[-1] / za1[0] < 2.0
