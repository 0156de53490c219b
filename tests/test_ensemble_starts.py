"""The starts of an attractor census (issue 37): Case.perturbation_seed / perturbation_amplitude
(solver.initial.random_perturbation), and that the new fields keep every existing run id."""

import numpy as np
import pytest

from solver import Case
from solver.case import DEFAULTS_REVISION
from solver.grid import chord_nodes, span_nodes
from solver.initial import prescribed_z, random_perturbation

BASE = dict(R1=1.0, T0=0.3, n_chord=8, n_span=8)


def lattice(c):
    return chord_nodes(c.n_chord, c.chord_clustering), span_nodes(c.n_span, c.chi)


def test_new_fields_keep_existing_run_ids_and_the_defaults_revision():
    # ids of existing cases, computed with solver/case.py before the fields existed (fig. 2's cell at 20 x 40 and
    # the quick look's 10 x 10 cell): unchanged
    fig2 = Case(bc="FFFF", ic="symmetric", R1=10**-0.5, T0=10**-0.5, nu=0.0, chi=1.0, t_end=300.0)
    assert fig2.run_id == "07034b46f8037ed1"
    quick = Case(R1=0.1, T0=0.2, n_chord=10, n_span=10, t_end=80.0)
    assert quick.run_id == "6c96ad49f0a112a7"
    assert DEFAULTS_REVISION == 8
    assert "perturbation_seed" not in fig2.to_dict(drop_defaults=True)
    # fields at their defaults, given explicitly: the same id
    same = fig2.replace(perturbation_seed=0, perturbation_amplitude=1e-3)
    assert same.run_id == fig2.run_id
    # without a seed the amplitude means nothing: reset, the same id
    assert fig2.replace(perturbation_amplitude=0.05).run_id == fig2.run_id
    assert fig2.replace(perturbation_seed=1).run_id != fig2.run_id
    s1 = fig2.replace(perturbation_seed=1)
    assert s1.replace(perturbation_amplitude=0.01).run_id != s1.run_id


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"perturbation_seed": -1}, "perturbation_seed"),
        ({"perturbation_seed": 1.5}, "perturbation_seed"),
        ({"perturbation_seed": True}, "perturbation_seed"),
        ({"perturbation_seed": 1, "perturbation_amplitude": -1e-3}, "perturbation_amplitude"),
        ({"perturbation_seed": 1, "perturbation_amplitude": float("inf")}, "perturbation_amplitude"),
    ],
)
def test_invalid_perturbation_fields_are_rejected(kw, field):
    with pytest.raises(ValueError, match=field):
        Case(**BASE, **kw)


@pytest.mark.parametrize("bc", ["FFFF", "FRFR"])
def test_random_perturbation_is_smooth_seeded_and_breaks_the_symmetries(bc):
    c0 = Case(bc=bc, ic="flat", **BASE)
    a1, a2 = lattice(c0)
    assert (random_perturbation(c0, a1, a2) == 0).all()  # seed 0: none
    shapes = []
    for seed in (1, 2, 3):
        c = c0.replace(perturbation_seed=seed, perturbation_amplitude=2e-3)
        z = random_perturbation(c, a1, a2)
        assert np.abs(z).max() == pytest.approx(2e-3, rel=1e-12)
        assert np.array_equal(z, random_perturbation(c, a1, a2))  # deterministic
        # zero on the fixed edges (FRFR: the side edges are free in z)
        assert (z[0] == 0).all() and (z[-1] == 0).all()
        if bc == "FFFF":
            assert (z[:, 0] == 0).all() and (z[:, -1] == 0).all()
        else:
            assert np.abs(z[:, 0]).max() > 0
        # mirror alpha2 -> -alpha2 and rotation (y, z) -> (-y, -z) both change it at first order
        assert np.abs(z - z[:, ::-1]).max() > 0.3 * 2e-3
        assert np.abs(z + z[:, ::-1]).max() > 0.3 * 2e-3
        # smooth: the lowest modes; no sign change from node to node along a line
        assert np.abs(np.diff(z, 2, axis=1)).max() < 0.5 * np.abs(z).max()
        # added to the prescribed start shapes, the same at every start step (no velocity)
        for t in (0.0, 0.05, 0.15):
            d = prescribed_z(c, t, a1, a2) - prescribed_z(c0, t, a1, a2)
            assert np.allclose(d, z, rtol=0, atol=1e-18)
        shapes.append(z)
    assert not np.allclose(shapes[0], shapes[1]) and not np.allclose(shapes[1], shapes[2])


def test_random_perturbation_on_a_two_panel_span():
    c = Case(ic="flat", R1=1.0, T0=0.3, n_chord=4, n_span=2, perturbation_seed=3)
    a1, a2 = lattice(c)
    z = random_perturbation(c, a1, a2)
    assert np.isfinite(z).all() and np.abs(z).max() == pytest.approx(1e-3)


def test_a_perturbed_flat_start_runs_and_stores_its_shape():
    """The solver starts from the perturbed flat state (4 x 4, t = 0.5: about a second)."""
    from solver import simulate

    c = Case(ic="flat", perturbation_seed=2, R1=1.0, T0=0.3, n_chord=4, n_span=4, t_end=0.5, output_every=1)
    ds = simulate(c)
    assert ds.attrs["status"] == "ok"
    z0 = ds.r.sel(xyz="z").values[0]
    a1, a2 = ds.alpha1.values, ds.alpha2.values
    assert np.allclose(z0, random_perturbation(c, a1, a2), atol=1e-15)
    assert ds.z_asymm.values[0] > 0.1  # spanwise asymmetric from the start
