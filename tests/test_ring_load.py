"""panel_scheme "split_ring": the unsteady and spanwise parts of the load on the ring's area.

The potential jump of a vortex-ring lattice is the ring strength Gamma_i on ring i, which spans
from its bound vortex (x_i + h_i/4) to the next one; so d Gamma_i/dt acts on the ring's area, not
on panel i's. "split_te" used the panel's: on clustered nodes an O(h) error of the unsteady
aerodynamic force (studies/panel-schemes/ring_load.py; studies/panel-schemes/README.md,
"`split_ring`: the unsteady load on the ring's area (solver 0.7)"). Every number below is measured
there.
"""

import numpy as np
import pytest

from solver import Case
from solver.fluid.geometry import Stencil
from solver.grid import chord_nodes
from solver.linear import divergence_threshold
from solver.stability import LinearStep


@pytest.mark.parametrize("c", [0.0, 0.5, 1.0])
def test_ring_weights_are_the_rings_share_of_each_panel(c):
    nc, ns = 9, 4
    x = chord_nodes(nc, c)
    h = np.diff(x)
    st = Stencil(nc, ns, "split_ring", alpha1=x)
    bound = x[:-1] + 0.25 * h  # ring i: from its bound vortex to the next one, the last to the TE
    ends = np.r_[bound[1:], x[-1]]
    np.testing.assert_allclose(st.ring * h, ends - bound, rtol=1e-13)
    # the rings cover the chord but the leading quarter panel, where the potential jump is 0
    assert np.sum(st.ring * h) == pytest.approx(x[-1] - x[0] - 0.25 * h[0], rel=1e-13)
    assert np.all(Stencil(nc, ns, "split_te", alpha1=x).ring == 1.0)


@pytest.mark.parametrize("bc", ["FFFF", "FRFR"])
def test_steady_thresholds_are_those_of_split_te(bc):
    # in steady flow about the flat state the unsteady part vanishes (and the spanwise one is of
    # second order): the divergence threshold is the same to round-off
    base = Case(bc=bc, R1=1.0, T0=0.5, n_chord=8, n_span=8)
    t_te = divergence_threshold(base)[0]
    t_ring = divergence_threshold(base.replace(panel_scheme="split_ring"))[0]
    assert t_ring == pytest.approx(t_te, rel=1e-10)


def _unsteady_force(n, scheme, s=0.5, c=0.5, ns=16):
    m = LinearStep(
        Case(bc="FFFF", R1=1.0, T0=0.5, n_chord=n, n_span=ns, chord_clustering=c, panel_scheme=scheme)
    )
    X, Y = np.meshgrid(m.mem.alpha1, m.mem.alpha2, indexing="ij")
    phi = (np.sin(np.pi * (X + 1) / 2) * np.cos(np.pi * Y / 2)).ravel()[m.free_z]
    return m.aero_force(phi, s)


def test_the_unsteady_force_loses_its_first_order_error_on_clustered_nodes():
    """Generalized force of phi = sin(pi (a1 + 1)/2) cos(pi a2/2) at exp(0.5 t), half-cosine
    nodes (c = 0.5, the default), n x 16 panels. Measured (studies/panel-schemes/ring_load.jsonl):
    unsteady part Qa, split_te -0.132515, -0.137579, -0.140020 at n = 16, 32, 64 (observed
    order 1.05: first order), split_ring -0.141315, -0.141949, -0.142199 (n = 128: -0.142274);
    the two differ by 8.80e-3, 4.37e-3, 2.18e-3 (halving with h: the first-order term). The
    convective part Qc is the same in both (second order, 2.04-2.08)."""
    te = [_unsteady_force(n, "split_te") for n in (16, 32, 64)]
    ring = [_unsteady_force(n, "split_ring") for n in (16, 32, 64)]
    diff = [abs(a[0] - b[0]) for a, b in zip(te, ring)]
    # the difference is first order: ratios 2.01, 2.00
    for d0, d1 in zip(diff[:-1], diff[1:]):
        assert 1.9 < d0 / d1 < 2.1
    # split_ring's own changes shrink faster than first order (6.3e-4, 2.5e-4: ratio 2.5)
    steps = [abs(ring[1][0] - ring[0][0]), abs(ring[2][0] - ring[1][0])]
    assert steps[0] / steps[1] > 2.3
    # and at n = 32 it sits 14x closer to the finest value than split_te does (measured
    # 3.25e-4 against 4.70e-3 from the n = 128 split_ring value)
    ref = _unsteady_force(128, "split_ring")[0]
    assert abs(ring[1][0] - ref) < 0.1 * abs(te[1][0] - ref)
    for a, b in zip(te, ring):
        assert a[1] == pytest.approx(b[1], rel=1e-12)


def test_uniform_nodes_change_only_the_trailing_edge_ring():
    # uniform nodes: every ring is one panel long but the last (3/4: it ends at the TE)
    st = Stencil(6, 3, "split_ring")
    np.testing.assert_array_equal(st.ring, [1, 1, 1, 1, 1, 0.75])
