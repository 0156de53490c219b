"""Continuation of steady branches (solver.continuation) against independent results: the
flat state's divergence threshold (solver.linear) and Newton at fixed parameter (solver.steady)."""

import numpy as np
import pytest

from solver import Case
from solver.continuation import continue_branch, stability_along
from solver.linear import divergence_threshold
from solver.steady import hump_guesses, steady_state

FIG2 = dict(bc="FFFF", R1=10**-0.5, T0=10**-0.5, nu=0.0, chi=1.0, n_chord=6, n_span=6)


@pytest.fixture(scope="module")
def hump():
    c = Case(**FIG2)
    return c, steady_state(c, hump_guesses(c)["hump_up"])


def test_the_hump_branch_leaves_the_flat_state_at_its_divergence_threshold(hump):
    # supercritical pitchfork: the hump shrinks as T0 rises and the branch ends on the flat
    # state where the linear theory puts the static instability. Measured at 6 x 6: pitchfork
    # (max|z|^2 extrapolated to 0) 0.527620 against T0* = 0.527686 (1.3e-4), 16 points, no fold
    c, st = hump
    up = continue_branch(c, st, until=(0.1, 1.0), direction=+1, ds=0.01, ds_max=0.02)
    assert up["max_abs_z"].iloc[-1] < 1e-4 and (up["max_abs_z"].iloc[:-1] > 1e-2).all()
    assert np.all(np.diff(up["T0"]) > 0) and np.all(np.diff(up["max_abs_z"]) < 0) and not up["fold"].any()
    assert up.attrs["pitchfork"] == pytest.approx(divergence_threshold(c)[0], rel=1e-3)
    assert (up["residual"] < 1e-12).all()


def test_every_branch_point_is_a_steady_state_at_its_parameter(hump):
    # Newton at the point's T0, started from the point, has nothing left to do (the corrector's
    # bordering row did not pull the state off the problem). Not from the cosine guess: at
    # 6 x 6 and T0 = 0.226 it finds another hump, z_center 0.342 against the branch's 0.535
    c, st = hump
    down = continue_branch(c, st, until=(10**-0.7, 1.0), direction=-1, ds=0.05)
    assert down["T0"].iloc[-1] < 10**-0.7 + 0.02 and np.all(np.diff(down["z_center"]) > 0)
    for k in (1, len(down) // 2, len(down) - 1):
        t0, u = float(down["T0"].iloc[k]), down.attrs["states"][k]
        again = steady_state(c.replace(T0=t0), u)
        assert again.converged and again.iterations <= 2 and np.max(np.abs(again.u - u)) < 1e-9


def test_continuation_refuses_what_the_steady_problem_does_not_depend_on(hump):
    c, st = hump
    with pytest.raises(ValueError, match="R1 does not enter"):
        continue_branch(c, st, axis="R1")
    with pytest.raises(ValueError, match="outside"):
        continue_branch(c, st, until=(0.6, 1.0))
    assert callable(stability_along)
