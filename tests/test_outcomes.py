"""Outcome classification on synthetic runs of each class (solver.study.outcomes)."""

import json
import math

import numpy as np
import pytest
from synthetic import synthetic_dataset, synthetic_simulate

from solver.case import Case
from solver.diagnostics import series
from solver.store import error_dataset
from solver.study import outcomes as O

CASE = Case(R1=1.0, T0=0.3, n_chord=8, n_span=8, t_end=200.0, output_every=4)


def hump(a1, a2, chi=1.0):
    return np.cos(0.5 * np.pi * a1) * np.cos(0.5 * np.pi * a2 / chi)


def chord(a1):
    return np.cos(0.5 * np.pi * a1)


def sat(t, lam=0.1, A0=1e-4, As=0.3):
    """Exponential growth at rate lam from A0, saturating at As (logistic)."""
    g = np.exp(lam * t)
    return A0 * g / (1 + A0 * (g - 1) / As)


def noisy(f, rel=0.0, absn=0.0, seed=0):
    rng = np.random.default_rng(seed)

    def g(t, a1, a2):
        z = f(t, a1, a2) * np.ones(np.broadcast_shapes(t.shape, a1.shape, a2.shape))
        s = np.abs(z).max(axis=(1, 2), keepdims=True)
        return z + rel * s * rng.standard_normal(z.shape) + absn * rng.standard_normal(z.shape)

    return g


def classify(zf, case=CASE, **kw):
    return O.classify(synthetic_dataset(case, zf, **kw))


# ----- growth phase --------------------------------------------------------------------------


def test_stable_decay_rate_and_frequency():
    row = classify(lambda t, a1, a2: 1e-3 * np.exp(-0.05 * t) * np.cos(2 * np.pi * 0.1 * t) * hump(a1, a2))
    assert row["stability"] == "stable"
    assert row["growth_rate"] == pytest.approx(-0.05, rel=0.05)
    assert row["growth_frequency"] == pytest.approx(0.1, rel=0.02)
    assert row["instability"] is None
    assert row["long_time"] == "flat"
    assert row["symmetry"] is None and row["waves"] is None


def test_stable_decay_into_noise_floor():
    f = noisy(
        lambda t, a1, a2: 1e-3 * np.exp(-0.1 * t) * np.cos(2 * np.pi * 0.1 * t) * hump(a1, a2), absn=1e-10
    )
    row = classify(f)
    assert row["stability"] == "stable"
    assert row["growth_rate"] == pytest.approx(-0.1, rel=0.05)
    assert row["growth_frequency"] == pytest.approx(0.1, rel=0.05)


def test_neutral_oscillation():
    row = classify(lambda t, a1, a2: 1e-3 * np.cos(2 * np.pi * 0.3 * t) * hump(a1, a2))
    assert row["stability"] == "neutral"
    assert abs(row["growth_rate"]) < 1e-3
    assert row["long_time"] == "periodic"
    assert row["frequency"] == pytest.approx(0.3, rel=0.01)
    assert row["sidedness"] == "up_down"


@pytest.mark.parametrize("rel", [0.0, 0.01])
def test_divergence_to_steady(rel):
    row = classify(noisy(lambda t, a1, a2: sat(t) * hump(a1, a2), rel=rel * 0.1))
    assert row["stability"] == "unstable"
    assert row["growth_rate"] == pytest.approx(0.1, rel=0.05)
    assert row["instability"] == "divergence"
    assert row["growth_frequency"] is None
    assert row["long_time"] == "steady"
    assert row["frequency"] is None
    assert row["symmetry"] == "symmetric"
    assert row["sidedness"] == "one_sided_up"
    assert row["waves"] == "none"
    assert row["amplitude"] == pytest.approx(0.3, rel=0.01)


def test_divergence_downward():
    row = classify(lambda t, a1, a2: -sat(t) * hump(a1, a2))
    assert row["instability"] == "divergence"
    assert row["sidedness"] == "one_sided_down"
    assert row["z_center_mean"] == pytest.approx(-0.3, rel=0.01)


def _approach(t, a1, a2):
    """Growth to a hump at 0.3 and a decaying oscillation about it from t = 70 (0.03 at t = 77,
    rate 0.14, period 20): a run that the solver's ``settled`` check stops at t = 110, 3e-4 from
    its state."""
    wobble = 0.03 * np.exp(-0.14 * (t - 77.0)) * np.cos(2 * np.pi * t / 20) * (t > 70)
    return -(sat(t, lam=0.3) + wobble) * hump(a1, a2)


def test_settled_run_is_steady_on_its_final_state():
    t = np.arange(0.0, 110.0 + 1e-9, CASE.dt * CASE.output_every)
    # the last 30 % of the record (t >= 77) still holds the approach: not steady by the window
    plain = classify(_approach, t=t)
    assert plain["long_time"] == "nonperiodic"
    row = classify(_approach, t=t, stop_reason="settled")
    assert row["long_time"] == "steady" and row["frequency"] is None and row["waves"] == "none"
    # the window is the tail within steady_tol of the final field: |wobble| < 0.003 from t ~ 93
    assert 90.0 < row["late_t0"] < 105.0 and row["late_t1"] == pytest.approx(110.0)
    assert row["sidedness"] == "one_sided_down" and row["symmetry"] == "symmetric"
    assert row["z_center_mean"] == pytest.approx(-0.3, rel=0.01)
    assert row["z_center_amp"] < O.DEFAULTS["steady_tol"] * 0.3


def test_settled_slice_keeps_the_final_sample():
    zf = np.array([[0.0, 1.0], [0.5, 2.0], [0.0, 1.0]])
    assert O.settled_slice(zf) == slice(2, 3)
    assert O.settled_slice(np.ones((4, 3))) == slice(0, 4)
    assert O.settled_slice(np.zeros((3, 2))) == slice(0, 3)


@pytest.mark.parametrize("rel", [0.0, 0.05])
def test_flutter_with_divergence(rel):
    row = classify(noisy(lambda t, a1, a2: sat(t) * np.cos(2 * np.pi * 0.05 * t) * hump(a1, a2), rel=rel))
    assert row["stability"] == "unstable"
    assert row["instability"] == "flutter_divergence"
    assert row["growth_rate"] == pytest.approx(0.1, rel=0.1)
    assert row["growth_frequency"] == pytest.approx(0.05, rel=0.03)
    assert row["long_time"] == "periodic"
    assert row["frequency"] == pytest.approx(0.05, rel=0.01)
    assert row["period"] == pytest.approx(20.0, rel=0.02)
    assert row["sidedness"] == "up_down"


def test_irregular_oscillatory_growth():
    # sign changes at irregular intervals during growth (phase jumps): no well-defined frequency
    def phase(t):
        return 2 * np.pi * (0.05 * t + 0.35 * np.floor(t / 13.0) ** 2)

    row = classify(lambda t, a1, a2: sat(t, lam=0.08) * np.cos(phase(t)) * hump(a1, a2))
    assert row["stability"] == "unstable"
    assert row["instability"] == "oscillatory_irregular"


def test_oscillation_helper_counts():
    t = np.linspace(0, 100, 2001)
    assert O.oscillation(t, np.exp(0.01 * t))[0] == "none"
    kind, f = O.oscillation(t, np.sin(2 * np.pi * 0.07 * t))
    assert kind == "regular" and f == pytest.approx(0.07, rel=0.01)


def test_stop_reason_overrides_stability():
    t = np.linspace(0, 10, 101)
    amp = 1e-3 * np.ones_like(t)
    assert O.growth_phase(t, amp, stop_reason="grew")["stability"] == "unstable"
    assert O.growth_phase(t, amp, stop_reason="decayed")["stability"] == "stable"
    assert O.growth_phase(t, amp)["stability"] == "neutral"


def test_growth_measured_run_is_growing():
    # a stop="growth_measured" run ends in the linear phase: late-time classes do not apply
    c = CASE.replace(t_end=60.0)
    t = np.arange(0, 50.0, 0.2)
    row = classify(lambda t, a1, a2: 1e-5 * np.exp(0.1 * t) * hump(a1, a2), case=c, t=t, stop_reason="grew")
    assert row["stability"] == "unstable"
    assert row["growth_rate"] == pytest.approx(0.1, rel=0.02)
    assert row["long_time"] == "growing"
    assert row["symmetry"] is None


# ----- long-time class -------------------------------------------------------------------------


@pytest.mark.parametrize("rel", [0.0, 0.02])
def test_periodic_travelling_wave(rel):
    def f(t, a1, a2):
        return sat(t) * (hump(a1, a2) + 0.3 * np.sin(np.pi * a2 - 2 * np.pi * 0.1 * t) * chord(a1))

    row = classify(noisy(f, rel=rel))
    assert row["long_time"] == "periodic"
    assert row["frequency"] == pytest.approx(0.1, rel=0.01)
    assert row["period"] == pytest.approx(10.0, rel=0.01)
    assert row["waves"] == "travelling"
    assert row["travelling_index"] > 0.8
    assert row["wave_direction"] == "+"
    assert row["wave_speed"] == pytest.approx(0.2, rel=0.05)  # omega / k = 2 pi 0.1 / pi
    assert row["symmetry"] == "asymmetric"
    assert row["sidedness"] == "one_sided_up"


def test_travelling_wave_negative_direction():
    row = classify(
        lambda t, a1, a2: sat(t) * (hump(a1, a2) + 0.3 * np.sin(np.pi * a2 + 2 * np.pi * 0.1 * t) * chord(a1))
    )
    assert row["waves"] == "travelling"
    assert row["wave_direction"] == "-"


def test_inward_travelling_waves_are_symmetric():
    def f(t, a1, a2):
        return sat(t) * (
            hump(a1, a2) + 0.3 * np.sin(2 * np.pi * np.abs(a2) + 2 * np.pi * 0.1 * t) * chord(a1)
        )

    row = classify(f, case=CASE.replace(n_span=16))
    assert row["waves"] == "travelling"
    assert row["wave_direction"] == "inward"
    assert row["symmetry"] == "symmetric"
    assert row["wave_speed"] == pytest.approx(0.1, rel=0.1)


@pytest.mark.parametrize("rel", [0.0, 0.02])
def test_standing_wave(rel):
    def f(t, a1, a2):
        return sat(t) * (hump(a1, a2) + 0.3 * np.sin(np.pi * a2) * np.cos(2 * np.pi * 0.1 * t) * chord(a1))

    row = classify(noisy(f, rel=rel))
    assert row["long_time"] == "periodic"
    assert row["waves"] == "standing"
    assert row["travelling_index"] < 0.1
    assert row["wave_nodes"] == 1
    assert row["wave_direction"] is None


def test_standing_wave_four_nodes():
    def f(t, a1, a2):
        return sat(t) * (
            hump(a1, a2) + 0.3 * np.cos(2 * np.pi * a2) * np.cos(2 * np.pi * 0.1 * t) * chord(a1)
        )

    row = classify(f, case=CASE.replace(n_span=16))
    assert row["waves"] == "standing"
    assert row["wave_nodes"] == 4  # cos(2 pi alpha2) on [-1, 1]: zeros at +-1/4, +-3/4


def test_in_phase_oscillation():
    row = classify(lambda t, a1, a2: sat(t) * (1 + 0.2 * np.cos(2 * np.pi * 0.1 * t)) * hump(a1, a2))
    assert row["long_time"] == "periodic"
    assert row["waves"] == "in_phase"
    assert row["sidedness"] == "one_sided_up"


@pytest.mark.parametrize("rel", [0.0, 0.01])
def test_nonperiodic_quasiperiodic(rel):
    def f(t, a1, a2):
        return (
            sat(t)
            * hump(a1, a2)
            * (1 + 0.3 * np.sin(2 * np.pi * 0.1 * t) + 0.3 * np.sin(2 * np.pi * 0.1 * math.sqrt(5) * t))
        )

    row = classify(noisy(f, rel=rel))
    assert row["long_time"] == "nonperiodic"
    assert row["period"] is None
    assert row["frequency"] == pytest.approx(0.1 * math.sqrt(5), rel=0.02) or row[
        "frequency"
    ] == pytest.approx(0.1, rel=0.02)


def test_nonperiodic_chaotic():
    # a logistic-map-driven (chaotic) amplitude modulation, interpolated smoothly in time
    x, xs = 0.3, []
    for _ in range(400):
        x = 3.9 * x * (1 - x)
        xs.append(x)
    tk = np.linspace(0, 200, 400)

    def f(t, a1, a2):
        m = np.interp(t, tk, xs)
        return sat(t) * hump(a1, a2) * (1 + 0.5 * (m - 0.5))

    row = classify(f)
    assert row["long_time"] == "nonperiodic"


def test_periodic_with_harmonics_and_subharmonic():
    # period-2 waveform: the fundamental is the subharmonic 0.05, the strongest line is 0.1
    def f(t, a1, a2):
        w = (
            np.sin(2 * np.pi * 0.1 * t)
            + 0.3 * np.sin(2 * np.pi * 0.05 * t)
            + 0.2 * np.sin(2 * np.pi * 0.3 * t)
        )
        return sat(t) * hump(a1, a2) * (1 + 0.2 * w)

    row = classify(f)
    assert row["long_time"] == "periodic"
    assert row["period"] == pytest.approx(20.0, rel=0.02)


# ----- symmetry and sidedness helpers ---------------------------------------------------------


def test_symmetry_threshold():
    assert O.symmetry(np.full(10, 1e-8))["symmetry"] == "symmetric"
    assert O.symmetry(np.full(10, 0.5))["symmetry"] == "asymmetric"
    assert O.symmetry([np.nan, np.nan])["symmetry"] is None


def test_small_noise_keeps_symmetry():
    row = classify(noisy(lambda t, a1, a2: sat(t) * hump(a1, a2), rel=1e-4))
    assert row["symmetry"] == "symmetric"


def test_asymmetric_side_to_side_shape():
    row = classify(
        lambda t, a1, a2: sat(t) * chord(a1) * np.sin(np.pi * a2) * (1 + 0.3 * np.sin(2 * np.pi * 0.1 * t))
    )
    assert row["symmetry"] == "asymmetric"
    assert row["z_asymm_late"] > 1.0


def test_sidedness_helper():
    t = np.linspace(0, 50, 501)
    assert O.sidedness(np.sin(t))["sidedness"] == "up_down"
    assert O.sidedness(0.3 + 0.1 * np.sin(t))["sidedness"] == "one_sided_up"
    assert O.sidedness(-0.3 + 0.1 * np.sin(t))["sidedness"] == "one_sided_down"
    # mostly up with brief shallow dips below zero: still one-sided
    assert O.sidedness(0.3 + 0.32 * np.sin(t))["sidedness"] == "one_sided_up"


def test_waves_none_for_tiny_fluctuation():
    t = np.linspace(0, 50, 251)
    a2 = np.linspace(-1, 1, 9)
    zc = 0.3 * np.cos(0.5 * np.pi * a2)[None, :] * (1 + 1e-4 * np.sin(t))[:, None]
    assert O.spanwise_waves(t, zc, a2)["waves"] == "none"


# ----- status passthrough, stores, tables ------------------------------------------------------


def test_failed_run_status_passthrough():
    t = np.arange(0, 80.0, 0.2)
    row = classify(
        lambda t, a1, a2: sat(t) * hump(a1, a2),
        t=t,
        status="not_converged",
        reason="quasi-Newton did not converge",
        stop_reason="failed",
    )
    assert row["status"] == "not_converged"
    assert row["reason"] == "quasi-Newton did not converge"
    assert row["stop_reason"] == "failed"
    assert row["t_reached"] == pytest.approx(t[-1])
    assert row["stability"] == "unstable"  # the linear phase is still informative
    assert row["long_time"] is None and row["symmetry"] is None and row["amplitude"] is None


def test_error_run_without_data():
    row = O.classify(error_dataset(CASE, "RuntimeError: boom", 1.5))
    assert row["status"] == "error"
    assert row["reason"] == "RuntimeError: boom"
    assert row["stability"] is None
    assert row["wall_time"] == 1.5
    assert set(O.COLUMNS) <= set(row)


def test_cost_columns():
    row = classify(lambda t, a1, a2: sat(t) * hump(a1, a2), iterations=4, wall_time=12.5)
    assert row["n_steps"] == 4000
    assert row["n_iterations"] == 16000
    assert row["iterations_per_step"] == 4.0
    assert row["iterations_max"] == 4
    assert row["wall_time"] == 12.5


def test_row_is_json_serializable():
    row = classify(lambda t, a1, a2: sat(t) * np.cos(2 * np.pi * 0.05 * t) * hump(a1, a2))
    json.dumps(row, allow_nan=False)
    assert list(row)[:2] == ["run_id", "status"]


def test_store_roundtrip_and_synthetic_simulate(tmp_path):
    c = Case(R1=0.1, T0=0.2, n_chord=4, n_span=4, t_end=60.0, output_every=2)
    ds = synthetic_simulate(c, store=tmp_path / "run.zarr")
    assert (tmp_path / "run.zarr").is_dir() and not list(tmp_path.glob("run.zarr.partial*"))
    a = O.classify(ds)
    b = O.classify(tmp_path / "run.zarr")
    assert a == b
    assert b["run_id"] == c.run_id and b["status"] == "ok"
    st = O.open_run(tmp_path / "run.zarr")
    assert st["r"].dims == ("t", "i", "j", "xyz")
    assert json.loads(st.attrs["case"])["R1"] == 0.1


def test_reads_consolidated_zarr_v2_store(tmp_path):
    # the solver writes zarr format 2 with consolidated metadata
    ds = synthetic_dataset(CASE, lambda t, a1, a2: sat(t) * hump(a1, a2))
    ds.to_zarr(tmp_path / "v2.zarr", mode="w", consolidated=True, zarr_format=2)
    assert O.classify(tmp_path / "v2.zarr")["long_time"] == "steady"


def test_synthetic_simulate_failure_and_stop_rule():
    c = Case(R1=0.1, T0=0.2, n_chord=4, n_span=4, t_end=60.0, max_iter=1)
    ds = synthetic_simulate(c)
    assert ds.attrs["status"] == "not_converged" and ds.attrs["stop_reason"] == "failed"
    g = synthetic_simulate(c.replace(max_iter=40, stop="growth_measured"))
    assert g.attrs["stop_reason"] == "grew" and g.attrs["t_reached"] < 60.0
    d = synthetic_simulate(c.replace(max_iter=40, stop="growth_measured", T0=0.6, t_end=200.0))
    assert d.attrs["stop_reason"] == "decayed"
    assert O.classify(d)["stability"] == "stable"


def test_diagnostics_match_definitions():
    a1 = np.linspace(-1, 1, 9)
    a2 = np.linspace(-1, 1, 9)
    z = (np.cos(0.5 * np.pi * a1)[:, None] * (1 + 0.5 * a2)[None, :])[None]
    zc, za, zm = series(z, a1, a2)
    assert zc[0] == pytest.approx(1.0)
    # z - z_refl = a2 * cos, |.| integral / |z| integral = int|a2| / int(1 + 0.5 a2) = 1 / 2 (trapezoid exact here)
    assert za[0] == pytest.approx(0.5, rel=1e-12)
    assert zm[0, 4] == pytest.approx(0.5 * np.trapezoid(np.cos(0.5 * np.pi * a1), a1))


def test_unknown_classify_parameter():
    with pytest.raises(ValueError, match="unknown classify parameter"):
        O.classify(error_dataset(CASE, "x"), params={"late_fractoin": 0.2})


def test_short_late_window_is_undetermined():
    c = CASE.replace(t_end=2.0, output_every=2)
    row = classify(lambda t, a1, a2: 1e-3 * np.exp(t) * np.sin(np.pi * a2) * chord(a1), case=c)
    assert row["stability"] in ("unstable", "undetermined")
    assert row["long_time"] == "undetermined"
    assert row["period"] is None and row["waves"] is None


def test_period_is_positive_and_bounded_by_window():
    rng = np.random.default_rng(3)
    for _ in range(20):
        n = int(rng.integers(20, 200))
        t = np.arange(n) * 0.5
        X = rng.standard_normal((n, 5)).cumsum(axis=0)
        out = O.long_time(t, X)
        assert out["period"] is None or 0 < out["period"] <= t[-1] / 2 + 1e-9


def test_growth_after_large_transient_is_unstable():
    # a start-up transient of 0.05 decays to 0.03, then the membrane settles at 0.2 (< 10x the minimum)
    def f(t, a1, a2):
        A = 0.05 * np.exp(-t) + 0.03 + 0.17 * (1 - np.exp(-np.maximum(t - 5, 0) / 5))
        return A * hump(a1, a2)

    row = classify(f)
    assert row["stability"] == "unstable"
    assert row["growth_rate"] > 0
    assert row["long_time"] == "steady"


def test_slow_growth_in_linear_range_is_growing():
    row = classify(lambda t, a1, a2: 1e-4 * np.exp(0.01 * t) * np.cos(2 * np.pi * 0.2 * t) * hump(a1, a2))
    assert row["stability"] == "unstable"
    assert row["instability"] == "flutter_divergence"
    assert row["growth_frequency"] == pytest.approx(0.2, rel=0.02)
    assert row["long_time"] == "growing"


def test_large_amplitude_from_the_start_is_unstable_without_rate():
    row = classify(
        lambda t, a1, a2: 0.15 * (1 + 0.3 * np.sin(2 * np.pi * 0.1 * t)) * hump(a1, a2) * (t > 0.5)
    )
    assert row["stability"] == "unstable"
    assert row["growth_rate"] is None and row["instability"] is None
    assert row["long_time"] == "periodic"
