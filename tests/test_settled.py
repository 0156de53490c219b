"""The settled stop rule (Case.stop = "settled", solver.simulation._Run.check_settled): a run ends
once it sits within settle_tol of a steady state that the engine finds linearly stable, and not
on one that is unstable or untested."""

import json

import pandas as pd
import pytest

from solver import Case, simulate

# cubic_te at 4 x 4: fig. 2's symmetric start decays to the flat state (measured: the check at
# t = 20 finds it 7.2e-4 away, Newton converges to it, the flat engine's leading rate -0.0434)
DECAYS = dict(
    bc="FFFF", ic="symmetric", R1=10**-0.5, T0=10**-0.5, n_chord=4, n_span=4, t_end=200.0,
    output_every=20, panel_scheme="cubic_te",
)  # fmt: skip


def test_a_run_stops_on_a_stable_steady_state_and_says_which():
    ds = simulate(Case(**DECAYS, stop="settled"))
    assert ds.attrs["status"] == "ok" and ds.attrs["stop_reason"] == "settled"
    assert ds.attrs["t_reached"] < 50.0
    rec = json.loads(ds.attrs["settle"])
    assert rec["state"]["growth_rate"] < 0 and rec["state"]["distance"] < 1e-3
    assert rec["state"]["t"] == pytest.approx(ds.attrs["t_reached"])
    assert ds.t.values[-1] == pytest.approx(ds.attrs["t_reached"])  # the last state is stored


def test_a_run_does_not_stop_on_a_steady_state_the_engine_finds_unstable(monkeypatch):
    import solver.stability

    calls = []

    def unstable(case, k=6, **kw):
        calls.append(case.run_id)
        return pd.DataFrame([{"growth_rate": 0.1, "frequency": 0.0, "symmetric": True}])

    monkeypatch.setattr(solver.stability, "modes", unstable)
    ds = simulate(Case(**{**DECAYS, "t_end": 60.0}, stop="settled"))
    assert ds.attrs["stop_reason"] == "t_end" and ds.attrs["t_reached"] == pytest.approx(60.0)
    rec = json.loads(ds.attrs["settle"])
    assert rec["state"] is None and len(rec["tested"]) == 1
    ((z_center, rate),) = rec["tested"]
    assert abs(z_center) < 1e-12 and rate == 0.1  # the flat state, tested once
    assert len(calls) == 1  # each steady state is tested once, however often the run is on it


def test_the_runs_of_one_cell_share_their_steady_states_verdicts(tmp_path, monkeypatch):
    # two starts of DECAYS's cell with one steady cache: the first tests the flat state with the
    # engine and writes it there; the second finds it within settle_tol and takes its rate, and
    # stops where it stops without the cache (measured: both at t = 20)
    import solver.stability

    calls, real = [], solver.stability.modes

    def counted(case, k=6, **kw):
        calls.append(case.run_id)
        return real(case, k=k, **kw)

    monkeypatch.setattr(solver.stability, "modes", counted)
    a = Case(**DECAYS, stop="settled")
    b = Case(**{**DECAYS, "asymmetry_seed": 1e-3}, stop="settled")
    alone = simulate(b)
    assert calls == [b.run_id]
    ds_a = simulate(a, steady_cache=tmp_path)
    ds_b = simulate(b, steady_cache=tmp_path)
    assert calls == [b.run_id, a.run_id]  # the second run of the cache ran no engine
    assert [f.name for f in tmp_path.glob("*.npz")] == [f"{a.run_id}-1.npz"]
    rec_a, rec_b = json.loads(ds_a.attrs["settle"]), json.loads(ds_b.attrs["settle"])
    assert rec_a["shared"] == [] and rec_b["shared"] == [a.run_id]
    assert ds_b.attrs["stop_reason"] == alone.attrs["stop_reason"] == "settled"
    assert ds_b.attrs["t_reached"] == alone.attrs["t_reached"]
    assert rec_b["state"]["growth_rate"] == pytest.approx(
        json.loads(alone.attrs["settle"])["state"]["growth_rate"], abs=1e-9
    )


def test_the_settled_record_is_only_in_settled_runs():
    ds = simulate(Case(**{**DECAYS, "t_end": 2.0}))
    assert "settle" not in ds.attrs and ds.attrs["stop_reason"] == "t_end"
    with pytest.raises(ValueError, match="settle_tol"):
        Case(**DECAYS, stop="settled", settle_tol=0.0)


@pytest.mark.slow
def test_a_run_stops_on_a_stable_hump():
    # cubic_te at 6 x 6: fig. 2's symmetric start settles on its hump. Measured: stopped at
    # t = 30 of 200, 7.3e-4 from Newton's hump (z_center 0.1764), the deflected engine's leading
    # rate -0.0726; the check cost ~45 s on a loaded 2-core machine, the run to t = 30 ~9 s
    c = Case(**{**DECAYS, "n_chord": 6, "n_span": 6}, stop="settled")
    ds = simulate(c)
    assert ds.attrs["stop_reason"] == "settled" and ds.attrs["t_reached"] < 60.0
    rec = json.loads(ds.attrs["settle"])["state"]
    assert rec["z_center"] > 0.1 and rec["growth_rate"] < 0 and rec["distance"] < 1e-3
