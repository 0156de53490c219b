"""The error-controlled step (Case.step_control = "adaptive", solver.stepper).

Checked against things that do not depend on the controller's own numbers: the error estimate
against the exact local error of the r_tt formula on a quartic (the estimate's derivation), the
output grid against the fixed step's, the step growing to dt_max where the solution is at rest,
the error falling with rtol against a fine fixed-step reference (in vacuo: the membrane's time
integration alone), the kill-and-resume bit for bit, and the Case spelling and validation.
"""

import json

import numpy as np
import pytest
from test_stepper import killed_and_resumed, mode_case

from solver import Case, simulate
from solver.store import WALL_ATTRS, store_differences


def test_dt_adaptive_is_short_for_the_adaptive_step_and_fixed_steps_keep_their_ids():
    c = Case(bc="FFFF", R1=1.0, T0=0.3, dt="adaptive")
    assert c.step_control == "adaptive" and c.dt == 0.05
    assert c.run_id == Case(bc="FFFF", R1=1.0, T0=0.3, step_control="adaptive").run_id
    assert c.run_id != Case(bc="FFFF", R1=1.0, T0=0.3).run_id
    # with the fixed step the adaptive settings mean nothing: reset, the id unchanged
    plain = Case(bc="FFFF", R1=1.0, T0=0.3)
    assert Case(bc="FFFF", R1=1.0, T0=0.3, rtol=1e-7, dt_max=1.0).run_id == plain.run_id
    assert Case.from_dict(c.to_dict()) == c


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(step_control="sometimes"), "step_control"),
        (dict(dt="fast"), "dt"),
        (dict(step_control="adaptive", rtol=0.0), "rtol"),
        (dict(step_control="adaptive", dt_min=0.1), "dt_min"),
        (dict(step_control="adaptive", dt_max=0.01), "dt_max"),
    ],
)
def test_bad_adaptive_settings_are_refused_by_name(kw, match):
    with pytest.raises(ValueError, match=match):
        Case(bc="FFFF", R1=1.0, T0=0.3, **kw)


@pytest.mark.parametrize("steps", [(0.05, 0.05, 0.05, 0.05), (0.03, 0.05, 0.02, 0.04)])
def test_error_estimate_is_the_local_error_of_the_acceleration_formula_on_a_quartic(steps):
    """For u(t) = t^4 (every DOF) the cubic extrapolation misses u by prod (t - t_k), and the
    estimate C |u - P3| must equal the r_tt formula's own error on the quartic divided by its
    weight w_0, |sum_k w_k u(t_k) - u''(t)| / w_0 (11/24 h^4 u'''' at equal steps)."""
    from solver.membrane import Membrane
    from solver.stepper import Integrator, fd_weights

    c = mode_case(step_control="adaptive", atol=1.0, rtol=0.0 + 1e-300)
    I = Integrator(c, Membrane.from_case(c), None)
    h = np.asarray(steps)
    t = 1.0 + h.sum()
    I.ts = list(t - np.cumsum(h))  # the four committed times, latest first
    I.u = [np.full(I.mask.size, s**4) for s in I.ts]
    wa = fd_weights(t, [t] + I.ts[:3], 2)
    nodes = np.array([t] + I.ts[:3])
    exact = abs(np.sum(wa * nodes**4) - 12 * t**2) / wa[0]
    u = np.full(I.mask.size, t**4)
    assert I.local_error(u, t, wa) == pytest.approx(exact, rel=1e-6)
    if len(set(steps)) == 1:
        assert exact == pytest.approx(11 / 24 * 24 * steps[0] ** 4, rel=1e-6)


def test_snapshots_lie_on_the_fixed_steps_output_grid_and_the_run_ends_on_t_end():
    kw = dict(mode_amplitude=1e-2, t_end=7.3, output_every=4)
    fixed = simulate(mode_case(**kw))
    ad = simulate(mode_case(**kw, step_control="adaptive", rtol=1e-4))
    np.testing.assert_allclose(ad.t.values, fixed.t.values, rtol=0, atol=1e-12)
    assert ad.attrs["t_reached"] == pytest.approx(7.3, abs=1e-12) and ad.attrs["status"] == "ok"
    assert ad.dt_step.max() > ad.dt_step.min()  # the step did change
    assert ad.sizes["step"] == ad.attrs["n_steps"] == ad.error_step.size
    assert "error_step" not in fixed  # the fixed step's store is as it was


def fine_after_the_start(case, h):
    """z of every node at the output times of ``case`` (fixed step), with the paper's start at
    case.dt and then steps h: the dt -> 0 reference of the same initial condition (the
    prescribed start lasts 3 dt, so a run at a smaller dt starts from another state)."""
    from solver.simulation import _Run

    I = _Run(case, None).integ
    I.start()
    every = case.output_every * case.dt
    out = {}
    while I.t < case.t_end - 1e-9:
        I.dt_cur, I.good_steps = min(h, case.t_end - I.t), -(10**9)
        I.step()
        k = round(I.t / every)
        if abs(I.t - k * every) < 1e-9:
            out[k] = I.r_of(I.u[0])[..., 2].copy()
    return out


def test_the_error_falls_with_rtol_against_a_fine_fixed_step():
    """In vacuo (the membrane's integration alone; mode (1, 1) at 1e-2, t <= 10): each tenfold
    tighter rtol costs more steps and is closer to the same start followed by steps of 0.003125
    (max over the nodes and the output times; atol far below). Measured: rtol 1e-2 / 1e-3 /
    1e-4: 47 / 72 / 132 steps, error 5.4e-3 / 1.9e-3 / 5.6e-4 (2.8 and 3.5x a decade); the fixed
    dt = 0.05: 197 steps, 6.5e-4."""
    c = mode_case(mode_amplitude=1e-2, t_end=10.0, output_every=4)
    ref = fine_after_the_start(c, 0.003125)
    steps, errs = [], []
    for rtol in (1e-2, 1e-3, 1e-4):
        ds = simulate(c.replace(step_control="adaptive", rtol=rtol, atol=1e-10))
        steps.append(ds.attrs["n_steps"])
        z = ds.r.values[..., 2]
        errs.append(max(float(np.max(np.abs(z[k] - ref[k]))) for k in ref))
    print("steps", steps, "errors", errs)
    assert steps[0] < steps[1] < steps[2], steps
    assert errs[0] > 2 * errs[1] and errs[1] > 2 * errs[2], errs


def test_the_step_grows_as_the_deflection_decays_below_the_atol_floor():
    """A stable case (FFFF, R1 = 1, T0 = 10^0.5, 6 x 6, symmetric start sigma = 1e-3): max|z|
    decays from 7.7e-4 to 1.2e-5 by t = 80, below atol / rtol, so the tolerance becomes absolute
    and the step grows with the decay (atol = 1e-6 here). Measured: median step by quarter of the
    run 0.036, 0.049, 0.089, 0.161 (largest 0.29); 924 steps against the fixed step's 1600, 25
    rejected."""
    kw = dict(bc="FFFF", ic="symmetric", R1=1.0, T0=10**0.5, n_chord=6, n_span=6, t_end=80.0)
    ds = simulate(Case(**kw, step_control="adaptive", dt_max=0.4, atol=1e-6))
    assert ds.attrs["status"] == "ok"
    d = ds.dt_step.values
    print("quarters", [float(np.median(d[k * d.size // 4 : (k + 1) * d.size // 4])) for k in range(4)], d.max(),
          ds.attrs["n_steps"], ds.attrs["n_rejected"])  # fmt: skip
    n = d.size
    assert np.median(d[3 * n // 4 :]) > 3 * np.median(d[: n // 4])
    assert ds.attrs["n_steps"] < 0.7 * round(80.0 / 0.05)


def test_adaptive_run_killed_after_a_checkpoint_resumes_bit_for_bit(tmp_path, monkeypatch):
    c = Case(
        bc="FFFF", ic="symmetric", sigma=0.05, R1=1.0, T0=0.3, n_chord=6, n_span=6, t_end=4.0,
        output_every=5, checkpoint_every=30, step_control="adaptive", rtol=1e-4,
    )  # fmt: skip
    clean = simulate(c, store=tmp_path / "clean.zarr")
    assert clean.dt_step.max() > clean.dt_step.min()
    resumed = killed_and_resumed(c, tmp_path, monkeypatch)
    assert store_differences(resumed, clean, ignore_attrs=WALL_ATTRS | {"resumed_from"}) == []
    assert json.loads(resumed.attrs["resumed_from"])
