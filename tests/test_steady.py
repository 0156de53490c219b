"""Steady deflected states by Newton (solver.steady): against the time domain, under refinement."""

import numpy as np
import pytest

from solver import Case, simulate
from solver.membrane import Membrane
from solver.steady import resample, steady_state

# the paper's fig. 2 case (its steady single hump)
FIG2 = dict(bc="FFFF", R1=10**-0.5, T0=10**-0.5, nu=0.0, chi=1.0, ic="symmetric")


def _cosine_start(case, amplitude=0.35):
    mem = Membrane.from_case(case)
    a1, a2 = np.meshgrid(mem.alpha1, mem.alpha2, indexing="ij")
    u0 = np.zeros(mem.reference().shape)
    u0[..., 2] = amplitude * np.cos(np.pi * a1 / 2) * np.cos(np.pi * a2 / (2 * case.chi))
    return u0


def test_newton_hump_is_where_the_time_domain_settles():
    # cubic_te (whose 8 x 8 time domain settles on its hump; split_te's swings up-down, as at fig. 2,
    # studies/fig2-two-attractors/README.md, "Fig. 2(b) in the time domain, by scheme (solver
    # 0.1–0.7)"), 8 x 8: Newton from a cosine hump, and the time stepper from the flat start
    # (symmetric IC) to t = 150. Measured z_center 0.188744 (Newton, 7 iterations) vs 0.188700
    # (time domain, still creeping up by 4e-7 per 20 time units): 4.4e-5 apart, the time domain's
    # finite wake (20 half-chords and a lumped far ring) against the steady solve's 1e5
    c = Case(**FIG2, n_chord=8, n_span=8, t_end=150.0, output_every=20, panel_scheme="cubic_te")
    st = steady_state(c, _cosine_start(c))
    assert st.converged and st.iterations <= 10
    ds = simulate(c)
    assert ds.attrs["status"] == "ok"
    print("Newton", st.z_center, "time domain", float(ds.z_center.values[-1]))
    assert abs(st.z_center - float(ds.z_center.values[-1])) < 1e-4
    assert st.z_center > 0.15  # the hump, not the (unstable) flat state
    # quadratic convergence: rms residual 1.9e-7, then 3.9e-12 before the last (5e-11) step
    # (measured); a linearly converging Newton (a wrong Jacobian) would stall far above 1e-9
    assert st.history[-1][0] < 1e-9 and st.history[-2][0] < 1e-5
    # the fixed edges stay put
    assert np.all(st.u[0] == 0) and np.all(st.u[-1] == 0)


def test_newton_rejects_in_vacuo_and_a_wrong_shape():
    c = Case(**FIG2, n_chord=4, n_span=4)
    with pytest.raises(ValueError, match="u0 has"):
        steady_state(c, np.zeros((3, 3, 3)))
    with pytest.raises(ValueError, match="needs the flow"):
        steady_state(c.replace(fluid="none"), np.zeros((5, 5, 3)))


@pytest.mark.slow
def test_split_te_hump_converges_at_second_order_to_the_common_limit():
    # split_te's steady hump under refinement, each lattice started from the previous solution
    # (8 x 8 from a cosine). Measured z_center 0.38033, 0.37393, 0.36723, 0.36298 at n = 8, 10,
    # 14, 20 (and 0.36073 at 28: order 1.66 from 14/20/28, limit 0.3577, studies/fig2-two-attractors/steady_hump.py)
    # -- the limit both older schemes tended to from opposite sides at first order
    # (studies/fig2-two-attractors/README.md, "The steady hump: converged and stable"); before the
    # bound vortex's line, normal and velocity were taken at it, 0.3963, 0.3838, 0.3756 at 14, 20,
    # 28 (order ~1, +7.3 % at 20).
    u, zs = None, []
    ns = (8, 10, 14, 20)
    for n in ns:
        c = Case(**FIG2, n_chord=n, n_span=n, panel_scheme="split_te")
        u0 = _cosine_start(c) if u is None else resample(u, c.chi, n, n)
        st = steady_state(c, u0)
        assert st.converged
        u = st.u
        zs.append(st.z_center)
    print("split_te humps", zs)
    d = -np.diff(zs)
    assert np.all(d > 0)  # monotone, from above
    from scipy.optimize import brentq

    def f(p):
        return (10.0**-p - 14.0**-p) / (14.0**-p - 20.0**-p) - d[1] / d[2]

    order = brentq(f, 0.2, 5.0)
    print("order (10, 14, 20)", order)
    assert 1.3 < order < 2.5  # measured 1.5 (1.66 from 14, 20, 28)
    assert 0 < zs[-1] / 0.3577 - 1 < 0.02  # measured +1.5 %


def test_newton_krylov_finds_the_state_of_the_exact_jacobian_with_fewer_solves():
    # fig. 2's hump at 6 x 6 from the cosine start: the exact (forward-difference) Jacobian and
    # Newton-Krylov (GMRES on Jacobian-vector products, the quasi-steady lattice Jacobian as
    # preconditioner) reach the same state; measured at 8 x 8: 1041 against 65 steady solves,
    # z_center 0.3849426944 both
    c = Case(**FIG2, n_chord=6, n_span=6)
    fd = steady_state(c, _cosine_start(c), method="fd")
    kr = steady_state(c, _cosine_start(c), method="krylov")
    assert fd.converged and kr.converged and (fd.method, kr.method) == ("fd", "krylov")
    assert np.max(np.abs(fd.u - kr.u)) < 1e-9
    assert kr.residual < 1e-10 and fd.residual < 1e-10
    assert kr.n_fluid_solves < fd.n_fluid_solves / 4


def test_steady_states_are_distinct_and_come_in_up_down_pairs():
    # the problem is symmetric under z -> -z (flat wake in z = 0): the up and down humps are
    # mirror images; a start given twice gives one state, named by the first
    from solver.steady import hump_guesses, steady_states

    c = Case(**FIG2, n_chord=6, n_span=6)
    g = hump_guesses(c)
    states = steady_states(
        c, guesses={"up": g["hump_up"], "down": g["hump_down"]}, from_states=[g["hump_up"]]
    )
    assert [s.label for s in states] == ["up", "down"]
    up, down = states
    assert up.z_center > 0.3 and down.z_center == pytest.approx(-up.z_center, abs=1e-12)
    np.testing.assert_allclose(down.u[..., 2], -up.u[..., 2], atol=1e-10)
    assert all(s.converged and s.residual < 1e-10 for s in states)
