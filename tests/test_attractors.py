"""Attractors of a cell (solver.study.attractors): the grouping rule on synthetic outcome rows, the
ensemble's starts and the scene's config, the engine job with stand-ins for the engine, the
table, the figures, the branch along a line (its plan and cost, with the stand-in continuation,
and the real one on a 6 x 6 line), the cost statement of config/attractors.yaml, and the scene
end to end through Snakemake with the synthetic simulator and engine
(tests/fixtures/synthetic_attractors.py)."""

import copy
import json
import random
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from solver.study import attractors as att
from solver.study.attractors import (
    ATTRACTOR_COLUMNS,
    TOLERANCES,
    cell_attractors,
    close,
    compute_cell,
    ensemble_starts,
    same_attractor,
)
from solver.study.scenes import ConfigError, Sweep, load_config

ROOT = Path(__file__).resolve().parents[1]


def row(rid, long_time="steady", zc=0.3, amp=None, freq=None, sym="symmetric", side=None, status="ok", **kw):
    """A synthetic outcome row (the classifier's columns that the grouping reads)."""
    if side is None and zc is not None:
        periodic = long_time in ("periodic", "nonperiodic")
        side = "up_down" if periodic else ("one_sided_up" if zc > 0 else "one_sided_down")
    return {
        "run_id": rid,
        "status": status,
        "long_time": long_time,
        "sidedness": side,
        "symmetry": sym,
        "z_center_mean": zc,
        "z_center_amp": kw.get("zc_amp", 0.0),
        "amplitude": (abs(zc) if zc is not None else None) if amp is None else amp,
        "frequency": freq,
        "z_asymm_late": 0.0 if sym == "symmetric" else 0.5,
    }


def state(label, zc, stability="stable", za=0.0, amp=None, growth=None):
    """A state record of compute_cell (what the table reads)."""
    g = growth if growth is not None else (-0.1 if stability == "stable" else 0.05)
    return {
        "label": label,
        "converged": True,
        "residual": 1e-12,
        "z_center": zc,
        "z_asymm": za,
        "amplitude": abs(zc) if amp is None else amp,
        "stability": stability,
        "growth_rate": g,
        "frequency_cycles": 0.0,
        "mode_symmetric": True,
    }


def by_id(out):
    return {a["attractor"]: a for a in out}


# ----- the rule ---------------------------------------------------------------------------------


def test_close_is_absolute_plus_relative():
    assert close(0.30, 0.31, 0.02, 0.0) and not close(0.30, 0.33, 0.02, 0.0)
    assert close(1.0, 1.09, 0.0, 0.1) and not close(1.0, 1.12, 0.0, 0.1)
    assert close(None, None, 0, 0) and not close(None, 0.1, 1, 1)


def test_same_attractor_rule():
    m = att.run_member
    up = m(row("a", zc=0.30))
    assert same_attractor(up, m(row("b", zc=0.315)))  # within z_tol 0.02 + 10 %
    assert not same_attractor(up, m(row("b", zc=0.40)))  # 0.1 apart: beyond 0.02 + 0.04
    assert not same_attractor(up, m(row("b", zc=-0.30)))  # the mirror image: another attractor
    assert not same_attractor(up, m(row("b", zc=0.30, sym="asymmetric")))
    assert not same_attractor(up, m(row("b", zc=0.30, amp=0.5)))  # another shape, same centre
    assert not same_attractor(up, m(row("b", long_time="periodic", zc=0.3, freq=0.2, side="one_sided_up")))
    # a steady state near z_center = 0 (an antisymmetric state): the sign of its z_center is
    # round-off; sidedness is not compared for steady members
    a0 = m(row("c", zc=1e-9, amp=0.2, sym="asymmetric", side="one_sided_up"))
    b0 = m(row("d", zc=-1e-9, amp=0.2, sym="asymmetric", side="one_sided_down"))
    assert same_attractor(a0, b0)
    # periodic: sidedness and the relative frequency count
    p = m(row("e", long_time="periodic", zc=0.0, amp=0.5, freq=0.200))
    assert same_attractor(p, m(row("f", long_time="periodic", zc=0.01, amp=0.52, freq=0.208)))
    assert not same_attractor(p, m(row("f", long_time="periodic", zc=0.0, amp=0.5, freq=0.22)))
    assert not same_attractor(
        p, m(row("f", long_time="periodic", zc=0.0, amp=0.5, freq=0.2, side="one_sided_up"))
    )
    # nonperiodic: the frequency is not compared (its peak moves within one chaotic attractor)
    q = m(row("g", long_time="nonperiodic", zc=0.0, amp=0.5, freq=0.2))
    assert same_attractor(q, m(row("h", long_time="nonperiodic", zc=0.0, amp=0.52, freq=0.35)))
    # flat: one attractor whatever else the row says
    assert same_attractor(
        m(row("i", long_time="flat", zc=0.0, sym=None)), m(row("j", long_time="flat", zc=1e-8))
    )
    # the tolerances are the rule's parameters
    assert same_attractor(up, m(row("b", zc=0.40)), {"z_tol": 0.1})


def test_a_cell_of_six_starts():
    """Two up humps, one down hump (the mirror image), two oscillations, one blown-up run."""
    rows = [
        row("r1", zc=0.350),
        row("r2", long_time="periodic", zc=0.0, amp=0.5, freq=0.2, zc_amp=0.4),
        row("r3", zc=-0.351),
        row("r4", zc=0.352),
        row("r5", long_time="periodic", zc=0.01, amp=0.51, freq=0.201, zc_amp=0.41),
        row("r6", long_time=None, zc=None, status="blew_up", sym=None, side=None),
    ]
    starts = {f"r{k}": f"start {k}" for k in range(1, 7)}
    out = cell_attractors(rows, starts=starts)
    assert [a["attractor"] for a in out] == ["A1", "A2", "A3", "unresolved"]
    assert all(set(a) == set(ATTRACTOR_COLUMNS) for a in out)
    a = by_id(out)
    assert a["A1"]["long_time"] == "steady" and a["A1"]["runs"] == "r1;r4" and a["A1"]["n_runs"] == 2
    assert a["A1"]["z_center_mean"] == pytest.approx(0.351) and a["A1"]["sidedness"] == "one_sided_up"
    assert a["A1"]["starts"] == "start 1;start 4"
    assert a["A2"]["long_time"] == "periodic" and a["A2"]["runs"] == "r2;r5"
    assert a["A2"]["frequency"] == pytest.approx(0.2005)
    assert a["A3"]["z_center_mean"] == pytest.approx(-0.351) and a["A3"]["basin_fraction"] == pytest.approx(
        1 / 6
    )
    assert a["A1"]["mirror"] == "A3" and a["A3"]["mirror"] == "A1" and a["A2"]["mirror"] is None
    assert a["unresolved"]["runs"] == "r6" and a["unresolved"]["long_time"] == "blew_up"
    assert sum(x["basin_fraction"] for x in out) == pytest.approx(1.0)
    assert {x["n_starts"] for x in out} == {6}
    assert a["A1"]["found_by"] == "ensemble" and a["A1"]["stability"] == "untested"  # no Newton
    assert a["A2"]["stability"] is None  # an oscillation has no steady-state stability


def test_starts_from_a_stored_state_show_an_attractor_but_not_a_basin():
    # four ensemble starts on the hump, plus two starts placed on another lattice's states: one
    # swings (an attractor that no ensemble start found), one falls onto the hump, one blows up
    rows = [row(f"r{k}", zc=0.35 + 0.001 * k) for k in range(4)]
    rows += [
        row("t1", long_time="periodic", zc=0.0, amp=0.6, freq=0.08, zc_amp=0.6),
        row("t2", zc=0.349),
        row("t3", long_time=None, zc=None, status="blew_up", sym=None, side=None),
    ]
    out = cell_attractors(rows, states=[state("hump_up", 0.351)], transfers=["t1", "t2", "t3"])
    a = by_id(out)
    assert [x["attractor"] for x in out] == ["A1", "A2", "unresolved"]
    assert a["A1"]["runs"] == "r0;r1;r2;r3" and a["A1"]["transfers"] == "t2"
    assert a["A1"]["found_by"] == "ensemble+transfer+newton" and a["A1"]["basin_fraction"] == 1.0
    assert a["A2"]["long_time"] == "periodic" and a["A2"]["found_by"] == "transfer"
    assert a["A2"]["n_runs"] == 0 and a["A2"]["basin_fraction"] == 0.0 and a["A2"]["transfers"] == "t1"
    assert a["unresolved"]["n_runs"] == 0 and a["unresolved"]["transfers"] == "t3"
    assert a["unresolved"]["found_by"] == "transfer" and a["unresolved"]["basin_fraction"] == 0.0
    assert {x["n_starts"] for x in out} == {4}
    # an attractor that only a transfer reached is one of the model's (the paper check's rule)
    from solver.study.paper_check import is_attractor

    assert is_attractor(a["A2"]) and not is_attractor(a["unresolved"])
    # without transfers the same rows are seven ensemble starts
    plain = by_id(cell_attractors(rows, states=[state("hump_up", 0.351)]))
    assert plain["A1"]["n_runs"] == 5 and plain["A1"]["transfers"] is None and plain["A1"]["n_starts"] == 7


def test_grouping_does_not_depend_on_the_order_of_the_starts():
    rows = [row(f"s{k}", zc=z) for k, z in enumerate((0.30, 0.31, 0.32, -0.3, -0.31, 0.6, 0.61))]
    rows += [
        row("p1", long_time="periodic", zc=0.0, amp=0.5, freq=0.2),
        row("p2", long_time="periodic", zc=0.0, amp=0.5, freq=0.3),
    ]

    def groups(rs):
        return sorted(tuple(sorted(a["runs"].split(";"))) for a in cell_attractors(rs))

    ref = groups(rows)
    assert len(ref) == 5
    rng = random.Random(1)
    for _ in range(5):
        shuffled = rows[:]
        rng.shuffle(shuffled)
        assert groups(shuffled) == ref


def test_single_linkage_chains_close_members():
    """a ~ b and b ~ c make one attractor even where a and c are not within the tolerances
    (the rule's stated single linkage)."""
    rows = [row("a", zc=0.300), row("b", zc=0.330), row("c", zc=0.362)]
    m = [att.run_member(r) for r in rows]
    assert same_attractor(m[0], m[1]) and same_attractor(m[1], m[2]) and not same_attractor(m[0], m[2])
    (one,) = cell_attractors(rows)
    assert one["runs"] == "a;b;c"


def test_flat_runs_are_one_attractor_and_unsettled_runs_none():
    rows = [
        row("f1", long_time="flat", zc=0.0, sym=None, side=None),
        row("f2", long_time="flat", zc=1e-9, sym=None, side=None),
        row("g", long_time="growing", zc=0.01),
        row("u", long_time="undetermined", zc=0.0),
        row("n", status="not_converged", long_time=None),
    ]
    out = by_id(cell_attractors(rows))
    assert out["A1"]["long_time"] == "flat" and out["A1"]["n_runs"] == 2 and out["A1"]["sidedness"] is None
    assert (
        out["unresolved"]["n_runs"] == 3
        and out["unresolved"]["long_time"] == "growing;not_converged;undetermined"
    )


def test_newton_states_join_the_ensemble_by_the_rule():
    rows = [
        row("r1", zc=0.350),
        row("r2", zc=0.352),
        row("r3", long_time="periodic", zc=0.0, amp=0.5, freq=0.2),
    ]
    states = [
        state("r1", 0.349),  # found by Newton from r1's late state
        state("hump_down", -0.349),  # stable, no run reached it
        state("antisym_plus", 0.0, "unstable", za=2.0, amp=0.2),  # unstable: a branch point
    ]
    out = by_id(cell_attractors(rows, states))
    up = out["A1"]
    assert up["found_by"] == "ensemble+newton" and up["newton"] == "r1" and up["stability"] == "stable"
    assert up["z_center_mean"] == pytest.approx(0.351)  # the ensemble's median
    assert up["newton_z_center"] == pytest.approx(0.349) and up["leading_growth_rate"] == -0.1
    down = out["A3"]
    assert down["found_by"] == "newton" and down["n_runs"] == 0 and down["basin_fraction"] == 0
    assert down["stability"] == "stable" and down["mirror"] == "A1"
    assert out["A2"]["long_time"] == "periodic"
    u = out["U1"]
    assert u["stability"] == "unstable" and u["symmetry"] == "asymmetric" and u["sidedness"] is None
    assert "not an attractor" in u["note"]
    assert sum(a["basin_fraction"] for a in out.values()) == pytest.approx(1.0)


def test_states_of_different_stability_are_never_one_attractor():
    """Near a fold the stable and the unstable state are close: two rows, and the run joins the
    stable one."""
    rows = [row("r1", zc=0.30)]
    states = [state("a", 0.305, "stable"), state("b", 0.300, "unstable")]
    out = by_id(cell_attractors(rows, states))
    assert out["A1"]["newton"] == "a" and out["A1"]["runs"] == "r1"
    assert out["U1"]["newton"] == "b" and out["U1"]["n_runs"] == 0


def test_a_run_near_an_unstable_state_only_stays_apart_with_a_note():
    out = by_id(cell_attractors([row("r1", zc=0.30)], [state("saddle", 0.301, "unstable")]))
    assert out["A1"]["found_by"] == "ensemble" and "unstable steady state only" in out["A1"]["note"]
    assert out["A1"]["stability"] == "untested"
    assert out["U1"]["newton"] == "saddle"


def test_two_newton_states_with_equal_features_are_one_row():
    """A spanwise mirror pair (equal z_center, amplitude, z_asymm): one attractor, noted."""
    states = [state("asym_a", 0.2, za=0.4), state("asym_b", 0.2, za=0.4)]
    (a,) = cell_attractors([], states)
    assert a["newton"] == "asym_a;asym_b" and "2 Newton states" in a["note"] and a["n_starts"] == 0


# ----- the ensemble and the scene's config ----------------------------------------------------


def test_ensemble_starts():
    s = ensemble_starts(
        "scene 'x'", {"asymmetry_seeds": [1e-3], "seed_ics": ["symmetric"], "perturbations": 2}
    )
    assert s == [
        {"ic": "skewed"},
        {"ic": "symmetric"},
        {"ic": "symmetric", "asymmetry_seed": 1e-3},
        {"ic": "symmetric", "asymmetry_seed": -1e-3},
        {"ic": "flat", "perturbation_seed": 1},
        {"ic": "flat", "perturbation_seed": 2},
    ]
    s = ensemble_starts(
        "w", {"ics": [], "perturbations": 1, "perturbation_amplitude": 0.01}, [{"sigma": 0.01}]
    )
    assert s == [{"ic": "flat", "perturbation_seed": 1, "perturbation_amplitude": 0.01}, {"sigma": 0.01}]
    assert ensemble_starts("w", None) == [{"ic": "skewed"}, {"ic": "symmetric"}]


@pytest.mark.parametrize(
    "spec, fragment",
    [
        ({"seeds": [1e-3]}, "unknown key 'seeds' (did you mean 'seed_ics'?)"),
        ({"ics": ["skew"]}, "ensemble.ics = ['skew'] is invalid"),
        ({"asymmetry_seeds": [-1e-3]}, "amplitudes > 0 (each is run with both signs)"),
        ({"perturbations": -1}, "perturbations = -1 is invalid"),
        ({"perturbation_amplitude": 0}, "perturbation_amplitude = 0 is invalid"),
        ({"ics": []}, "no starts"),
        ([1], "must be a mapping"),
    ],
)
def test_bad_ensembles_are_rejected(spec, fragment):
    with pytest.raises(ConfigError) as e:
        ensemble_starts("scene 'x'", spec)
    assert fragment in str(e.value) and "scene 'x'" in str(e.value)


def scene_config(**scene):
    sc = {
        "kind": "attractors",
        "fixed": {"bc": "FFFF", "R1": 0.1},
        "axes": {"T0": [0.2, 0.3]},
        "ensemble": {"asymmetry_seeds": [1e-3], "perturbations": 1},
    }
    sc.update(scene)
    return {"defaults": {"n_chord": 4, "n_span": 4, "t_end": 60.0}, "scenes": {"att": sc}}


def test_scene_expands_into_cells_of_ordinary_runs():
    sw = Sweep(scene_config())
    sc = sw.scenes["att"]
    assert len(sc.runs) == 10 and len(sw.runs) == 10  # 2 cells x 5 starts, each its own run
    assert sc.coord_names == ["variant", "T0"]
    cells = sc.cells()
    assert [c["label"] for c in cells] == ["T0=0.2", "T0=0.3"]
    assert cells[0]["case"] == {"R1": 0.1, "T0": 0.2, "n_chord": 4, "n_span": 4, "t_end": 60.0}
    assert [s for _, s in cells[0]["runs"]] == [
        "ic=skewed",
        "ic=symmetric",
        "ic=skewed, asymmetry_seed=0.001",
        "ic=skewed, asymmetry_seed=-0.001",
        "ic=flat, perturbation_seed=1",
    ]
    assert cells[0]["id"] != cells[1]["id"] and all(len(c["id"]) == 16 for c in cells)
    spec = sc.spec()
    json.dumps(spec)
    assert spec["cells"] == cells and spec["plot"]["z_tol"] == TOLERANCES["z_tol"]
    # the same cell in another scene with the same starts and engine options: the same cell id
    # (one engine job); other options: another
    cfg = scene_config()
    cfg["scenes"]["one"] = {**copy.deepcopy(cfg["scenes"]["att"]), "axes": {"T0": [0.2]}}
    sw2 = Sweep(cfg)
    assert sw2.scenes["one"].cells()[0]["id"] == cells[0]["id"] and len(sw2.runs) == 10
    cfg["scenes"]["one"]["plot"] = {"newton_from": "steady"}
    assert Sweep(cfg).scenes["one"].cells()[0]["id"] != cells[0]["id"]
    assert "transfers" not in cells[0]
    # a start from a stored state is a run of the cell, listed as a transfer
    cfg = scene_config()
    cfg["scenes"]["att"]["variants"] = [{"ic": "state", "start_run": "0123456789abcdef", "start_t": 5.0}]
    cells2 = Sweep(cfg).scenes["att"].cells()
    assert len(cells2[0]["runs"]) == 6 and len(cells2[0]["transfers"]) == 1
    assert cells2[0]["transfers"][0] == cells2[0]["runs"][-1][0]
    assert cells2[0]["runs"][-1][1] == "ic=state, start_run=0123456789abcdef, start_t=5"


@pytest.mark.parametrize(
    "change, fragment",
    [
        ({"axes": {"T0": [0.2], "ic": ["skewed"]}}, "'ic' is given both in variants and in axes"),
        (
            {"ensemble": {"ics": ["skewed"]}, "axes": {"T0": [0.2], "asymmetry_seed": [0.1]}},
            "'asymmetry_seed' is a start field",
        ),
        ({"plot": {"z_tol": -1}}, "plot.z_tol = -1 is invalid"),
        ({"plot": {"newton_from": "some"}}, "plot.newton_from = 'some' is invalid"),
        ({"plot": {"modes": 0}}, "plot.modes = 0 is invalid"),
        ({"plot": {"along": "R1"}}, "plot.along = 'R1' is not a point or axis field"),
        ({"plot": {"tolerance": 1}}, "unknown key 'tolerance'"),
        ({"fixed": {"bc": "FFFF", "R1": 0.1, "fluid": "none"}}, "need membrane 'dynamic' and fluid"),
        (
            {"ensemble": {"perturbations": 1}, "variants": [{"ic": "flat", "perturbation_seed": 1}]},
            "appears twice",
        ),
        # the branch along a line: only on a line in one parameter of the steady problem or R1
        (
            {"axes": {"T0": [0.2]}, "plot": {"continuation": True}},
            "plot.continuation: true needs cells that form a line in one parameter",
        ),
        (
            {
                "fixed": {"bc": "FFFF"},
                "axes": {"T0": [0.2, 0.3], "R1": [0.1, 0.2]},
                "plot": {"continuation": True},
            },
            "plot.continuation: true needs cells that form a line in one parameter (T0, T0c, T0s, nu, R3, "
            "R1); this scene has 4 cells, across which",
        ),
        (
            {
                "fixed": {"bc": "FFFF", "R1": 0.1, "T0": 0.2},
                "axes": {"chi": [1.0, 2.0]},
                "plot": {"continuation": True},
            },
            "plot.continuation: true follows one of T0, T0c, T0s, nu, R3, R1; this scene's line is in 'chi'",
        ),
        ({"plot": {"continuation": True, "newton": False}}, "it needs plot.newton: true"),
        ({"plot": {"continuation": "yes"}}, "plot.continuation = 'yes' is invalid"),
        ({"plot": {"continuation_points": 1}}, "plot.continuation_points = 1 is invalid"),
    ],
)
def test_bad_attractor_scenes_are_rejected(change, fragment):
    cfg = scene_config(**change)
    with pytest.raises(ConfigError) as e:
        Sweep(cfg)
    assert fragment in str(e.value) and "'att'" in str(e.value)


def test_ensemble_only_in_attractors_scenes_and_the_reserved_name():
    cfg = {"scenes": {"d": {"kind": "detail", "fixed": {"R1": 0.1, "T0": 0.2}, "ensemble": {}}}}
    with pytest.raises(ConfigError, match="'ensemble' is allowed only in scenes of kind 'attractors'"):
        Sweep(cfg)
    cfg = scene_config()
    cfg["scenes"]["attractors"] = cfg["scenes"].pop("att")
    with pytest.raises(ConfigError, match="reserved"):
        Sweep(cfg)


def test_schema_accepts_an_attractors_scene():
    from test_scenes import schema_validate

    schema_validate(scene_config(plot={"newton": False, "along": "T0"}))
    schema_validate(load_config(ROOT / "config" / "attractors.yaml"))


# ----- the engine job -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def synthetic_cell(tmp_path_factory):
    """A cell of stand-in runs (tests/fixtures/synthetic_attractors.py) with their stores and
    outcome rows: (scene, cell, stores, outcomes)."""
    import synthetic_attractors as sa

    tmp_path = tmp_path_factory.mktemp("cell")
    sc = Sweep(scene_config(axes={"T0": [0.2]})).scenes["att"]
    (cell,) = sc.cells()
    stores, outcomes = {}, {}
    from solver.study.outcomes import classify

    for r in sc.runs:
        path = tmp_path / f"{r.run_id}.zarr"
        sa.ensemble_simulate(r.case, store=str(path))
        stores[r.run_id] = str(path)
        outcomes[r.run_id] = classify(str(path))
    return sc, cell, stores, outcomes


@pytest.fixture
def engine(monkeypatch):
    """The engine's two functions replaced by the stand-ins (as the real ones would be called)."""
    import synthetic_attractors as sa

    import solver.stability
    import solver.steady

    sa.CALLS.clear()
    monkeypatch.setattr(solver.steady, "steady_states", sa.steady_states, raising=False)
    monkeypatch.setattr(solver.stability, "modes", sa.modes)
    return sa


def test_compute_cell_runs_newton_from_the_late_states_and_modes_about_each(synthetic_cell, engine):
    sc, cell, stores, outcomes = synthetic_cell
    out = compute_cell(cell, stores.get, outcomes.get, progress=lambda m: None)
    assert out["status"] == "ok" and out["cell_id"] == cell["id"]
    (call,) = engine.CALLS
    assert [name for name, _ in call["from_states"]] == [rid for rid, _ in cell["runs"]] == out["from_runs"]
    # the late state is the last stored r minus the flat pre-strained reference
    from solver.membrane import Membrane

    ref = Membrane.from_case(call["case"]).reference()
    from solver.study.outcomes import open_run

    rid0, u0 = call["from_states"][0]
    r_last = open_run(stores[rid0])["r"].isel(t=-1).values
    assert np.allclose(u0, r_last - ref)
    labels = [s["label"] for s in out["states"]]
    assert labels == [cell["runs"][0][0], "hump_down", "antisym_plus"]
    up, down, anti = out["states"]
    assert up["stability"] == "stable" and up["growth_rate"] == -0.1 and up["z_center"] == pytest.approx(0.3)
    assert (
        anti["stability"] == "unstable"
        and anti["mode_symmetric"] is False
        and anti["z_asymm"] == pytest.approx(2.0)
    )
    assert anti["frequency"] == 1.0 and anti["frequency_cycles"] == pytest.approx(1 / (2 * np.pi))
    assert len(up["z"]) == 5 and len(out["alpha1"]) == 5
    json.dumps(out)
    # newton_from steady: only the runs classified steady; none: the guesses only
    engine.CALLS.clear()
    c2 = {**cell, "newton": {**cell["newton"], "from": "steady"}}
    compute_cell(c2, stores.get, outcomes.get, progress=lambda m: None)
    steady = [rid for rid, _ in cell["runs"] if outcomes[rid]["long_time"] == "steady"]
    assert [n for n, _ in engine.CALLS[-1]["from_states"]] == steady and 0 < len(steady) < len(cell["runs"])
    c3 = {**cell, "newton": {**cell["newton"], "from": "none"}}
    compute_cell(c3, stores.get, outcomes.get, progress=lambda m: None)
    assert engine.CALLS[-1]["from_states"] == []


def test_mirror_images_take_the_tested_states_modes(synthetic_cell, engine, monkeypatch):
    # an asymmetric state, its spanwise mirror image and the up-down image of that: the modes are
    # computed about the first only (the coupled map is equivariant under both reflections:
    # tests/test_stability.py), the others name it in stability_of
    import synthetic_attractors as sa

    import solver.steady

    sc, cell, stores, outcomes = synthetic_cell

    def lop(a1, a2):
        return 0.3 * np.cos(0.5 * np.pi * a1) * np.cos(0.5 * np.pi * a2 / 2) * (1 + 0.4 * a2)

    def states(case, guesses=None, from_states=(), tol=1e-10):
        return [
            sa._state(case, "lop", lop),
            sa._state(case, "lop_span", lambda a1, a2: lop(a1, -a2)),
            sa._state(case, "lop_span_down", lambda a1, a2: -lop(a1, -a2)),
            sa._state(case, "lop_other", lambda a1, a2: 1.1 * lop(a1, a2)),  # no image: tested
        ]

    monkeypatch.setattr(solver.steady, "steady_states", states)
    seen = []

    def modes(case, k=4, about=None):
        seen.append(about.label)
        return sa.modes(case, k, about)

    monkeypatch.setattr(solver.stability, "modes", modes)
    out = compute_cell(cell, stores.get, outcomes.get, progress=lambda m: None)
    assert seen == ["lop", "lop_other"]
    rec = {s["label"]: s for s in out["states"]}
    assert rec["lop_span"]["stability_of"] == rec["lop_span_down"]["stability_of"] == "lop"
    assert (
        rec["lop_span"]["growth_rate"] == rec["lop"]["growth_rate"] and "stability_of" not in rec["lop_other"]
    )
    assert rec["lop_span"]["z_asymm"] == pytest.approx(rec["lop"]["z_asymm"]) and rec["lop"]["z_asymm"] > 0.1


def test_engine_failures_are_data(synthetic_cell, engine, monkeypatch):
    import solver.stability
    import solver.steady

    sc, cell, stores, outcomes = synthetic_cell

    def broken_modes(case, k=4, about=None):
        raise RuntimeError("ARPACK did not converge")

    monkeypatch.setattr(solver.stability, "modes", broken_modes)
    out = compute_cell(cell, stores.get, outcomes.get, progress=lambda m: None)
    assert out["status"] == "ok" and {s["stability"] for s in out["states"]} == {"untested"}
    assert all("ARPACK" in s["modes_status"] for s in out["states"])

    def broken_newton(case, guesses=None, from_states=(), tol=1e-10):
        raise np.linalg.LinAlgError("singular Jacobian")

    monkeypatch.setattr(solver.steady, "steady_states", broken_newton)
    out = compute_cell(cell, stores.get, outcomes.get, progress=lambda m: None)
    assert out["status"] == "failed" and "singular Jacobian" in out["reason"] and out["states"] == []
    skipped = compute_cell({**cell, "newton": {**cell["newton"], "enabled": False}}, stores.get)
    assert skipped["status"] == "skipped"


def test_table_and_figures_of_a_cell(synthetic_cell, tmp_path, engine):
    from solver.study.attractor_figures import draw_attractor_scene, draw_cell_file

    sc, cell, stores, outcomes = synthetic_cell
    res = compute_cell(cell, stores.get, outcomes.get, progress=lambda m: None)
    spec = sc.spec()
    table = pd.DataFrame([{"run_id": k, **v} for k, v in outcomes.items()])
    df = att.attractor_table([spec], {"att": table}, {cell["id"]: res})
    assert list(df.columns[:6]) == ["scene", "cell_id", "cell", "bc", "R1", "T0"]
    assert list(df["attractor"]) == ["A1", "A2", "A3", "U1"]
    assert list(df["n_runs"]) == [2, 2, 1, 0] and df["basin_fraction"].sum() == pytest.approx(1.0)
    assert list(df["stability"].fillna("")) == ["stable", "stable", "", "unstable"]
    assert list(df["long_time"]) == ["steady", "steady", "periodic", "steady"]
    assert df.loc[2, "frequency"] == pytest.approx(0.2, rel=0.02) and df.loc[2, "sidedness"] == "up_down"
    A = {"table": df, "results": {cell["id"]: res}}
    draw_cell_file(spec, cell["id"], stores.get, A, tmp_path / "cell.png")
    draw_attractor_scene(spec, stores.get, A, out=tmp_path / "scene.png")
    from test_workflow import assert_not_blank

    assert_not_blank(tmp_path / "cell.png") and assert_not_blank(tmp_path / "scene.png")
    # Newton failed: the ensemble's rows, with the reason noted
    failed = {"cell_id": cell["id"], "status": "failed", "reason": "LinAlgError: singular", "states": []}
    df2 = att.attractor_table([spec], {"att": table}, {cell["id"]: failed})
    assert list(df2["attractor"]) == ["A1", "A2", "A3"] and df2["note"].str.contains("Newton failed").all()
    assert set(df2["stability"].dropna()) == {"untested"}


def test_compute_cell_with_the_real_newton_at_4x4(tmp_path, monkeypatch):
    """The real steady_states at 4 x 4 (a few seconds) from the hump guesses and a real run's
    late state; the modes about each state stubbed (the deflected map costs ~1 min at 4 x 4)."""
    import solver.stability
    from solver import simulate
    from solver.steady import SteadyState

    cfg = {
        "defaults": {"n_chord": 4, "n_span": 4, "t_end": 2.0, "wake_length": 2.0},
        "scenes": {
            "att": {
                "kind": "attractors",
                "fixed": {"bc": "FFFF", "R1": 10**-0.5, "T0": 10**-0.5},
                "ensemble": {"ics": ["symmetric"]},
            }
        },
    }
    sc = Sweep(cfg).scenes["att"]
    (cell,) = sc.cells()
    (run,) = sc.runs
    store = tmp_path / f"{run.run_id}.zarr"
    simulate(run.case, store=str(store))
    seen = []

    def modes(case, k=4, about=None):
        seen.append(about)
        return pd.DataFrame(
            [{"growth_rate": -0.01, "frequency": 0.0, "frequency_cycles": 0.0, "symmetric": True}]
        )

    monkeypatch.setattr(solver.stability, "modes", modes)
    out = compute_cell(cell, {run.run_id: str(store)}.get, progress=lambda m: None)
    assert out["status"] == "ok" and out["from_runs"] == [run.run_id]
    zc = {s["label"]: s["z_center"] for s in out["states"]}
    assert {"hump_up", "hump_down"} <= set(zc) and zc["hump_up"] == pytest.approx(-zc["hump_down"], rel=1e-6)
    assert zc["hump_up"] > 0.1
    for s in out["states"]:
        assert s["converged"] and s["residual"] < 1e-10 and s["stability"] == "stable"
    up = next(s for s in out["states"] if s["label"] == "hump_up")
    assert up["z_asymm"] < 1e-8 and up["amplitude"] >= abs(up["z_center"])
    # the down hump is the up hump's mirror image: its modes are not computed again
    assert all(isinstance(a, SteadyState) for a in seen) and [a.label for a in seen] == ["hump_up"]
    down = next(s for s in out["states"] if s["label"] == "hump_down")
    assert down["stability_of"] == "hump_up" and down["growth_rate"] == up["growth_rate"]
    assert "stability_of" not in up


# ----- the branch along a line -----------------------------------------------------------------


def test_branch_plan_follows_the_line_from_its_first_cell():
    from solver.continuation import AXES

    assert att.BRANCH_AXES == (*AXES, "R1")
    sc = Sweep(scene_config(plot={"continuation": True, "continuation_points": 5})).scenes["att"]
    plan = att.branch_plan(sc)
    first = sc.cells()[0]
    assert plan == att.branch_plan(sc.spec())  # from the scene or its spec (the rule's)
    assert (plan["axis"], plan["log"], plan["cell"], plan["case"]) == ("T0", True, first["id"], first["case"])
    assert plan["start"] == 0.2 and plan["until"] == [0.2, 0.3] and plan["directions"] == [1]
    assert att.branch_points(plan) == 5 and plan["k"] == 4 and plan["engine"] is None
    json.dumps(plan)
    # a first cell inside the range: both ways; along R1: values spread in log10, no directions
    mid = Sweep(scene_config(axes={"T0": [0.3, 0.2, 0.4]}, plot={"continuation": True})).scenes["att"]
    assert att.branch_plan(mid)["directions"] == [-1, 1] and att.branch_points(att.branch_plan(mid)) == 40
    r1 = Sweep(
        scene_config(fixed={"bc": "FFFF", "T0": 0.2}, axes={"R1": [0.01, 1.0]}, plot={"continuation": True})
    )
    plan = att.branch_plan(r1.scenes["att"])
    assert plan["axis"] == "R1" and plan["directions"] == [] and len(plan["values"]) == 20
    assert plan["values"][0] == pytest.approx(0.01) and plan["values"][10] == pytest.approx(
        10**-0.947, rel=1e-3
    )
    # off (the default): no plan, and the cells (their ids: the engine jobs) do not depend on it
    off = Sweep(scene_config()).scenes["att"]
    assert att.branch_plan(off) is None and off.plot["continuation"] is False
    assert [c["id"] for c in off.cells()] == [c["id"] for c in sc.cells()]


def test_scene_cost_counts_the_branch_job():
    """points per direction x (a corrector + the modes about the point), at the first cell."""
    from solver import Case
    from solver.study.cost import (
        CONTINUATION_COST,
        deflected_modes_minutes,
        estimate_continuation_minutes,
    )

    off = att.scene_cost(Sweep(scene_config()).scenes["att"])
    assert off["branch_minutes"] == 0 and off["branch_points"] == 0
    assert off["total_minutes"] == pytest.approx(off["run_minutes"] + off["steady_minutes"])
    sc = Sweep(scene_config(plot={"continuation": True, "continuation_points": 5})).scenes["att"]
    on = att.scene_cost(sc)
    case0 = Case.from_dict(sc.cells()[0]["case"])
    assert on["branch_points"] == 5
    assert on["branch_minutes"] == pytest.approx(estimate_continuation_minutes(case0, 5))
    assert on["total_minutes"] == pytest.approx(off["total_minutes"] + on["branch_minutes"])
    assert {k: on[k] for k in ("runs", "run_minutes", "steady_minutes")} == {
        k: off[k] for k in ("runs", "run_minutes", "steady_minutes")
    }
    # the estimate: the modes about each point dominate (~8 min a point at 20 x 40)
    fig2 = Case(bc="FFFF", R1=10**-0.5, T0=10**-0.5)
    est = estimate_continuation_minutes(fig2, 20)
    per_point = CONTINUATION_COST["continuation_seconds_per_point"] / 60 + deflected_modes_minutes(fig2)
    assert est == pytest.approx(0.1 + 20 * per_point) and 4 < est / 20 < 15
    assert estimate_continuation_minutes(fig2, 20, stability=False) < 0.05 * est
    assert att.branch_runtime_minutes(att.branch_plan(sc)) >= 5


def cell_result(cell, zc=0.3, label="hump_up", stability="stable"):
    """A compute_cell record of one state, the stand-in hump of z_center zc on the cell's lattice."""
    from solver import Case

    c = Case.from_dict(cell["case"])
    a1 = np.linspace(-1, 1, c.n_chord + 1)[:, None]
    a2 = np.linspace(-c.chi, c.chi, c.n_span + 1)[None, :]
    z = zc * np.cos(0.5 * np.pi * a1) * np.cos(0.5 * np.pi * a2 / c.chi)
    st = {**state(label, zc, stability), "z": z.tolist()}
    return {"cell_id": cell["id"], "status": "ok", "states": [st]}


def test_branch_with_the_stand_in_engine_and_its_figure(tmp_path, monkeypatch):
    from test_workflow import assert_not_blank

    from solver.study.attractor_figures import draw_attractor_scene, load_inputs

    cfg = scene_config(
        plot={"continuation": True, "continuation_points": 4, "engine": "synthetic_attractors"}
    )
    sc = Sweep(cfg).scenes["att"]
    spec, cells = sc.spec(), sc.cells()
    plan = att.branch_plan(sc)
    results = {c["id"]: cell_result(c) for c in cells}
    # the start: the stable state of the largest max |z| (then the up one), not an unstable one
    states = [state("d", -0.3), state("u", 0.3), state("x", 0.5, "unstable"), state("noz", 0.4)]
    two = {"status": "ok", "states": [{**s, "z": [[0.0]]} for s in states[:3]] + states[3:]}
    assert att.branch_start(two)["label"] == "u" and att.branch_start({"status": "failed"}) is None
    df = att.compute_branch(plan, results[plan["cell"]], progress=lambda m: None)
    assert list(df.columns) == att.BRANCH_COLUMNS and df.attrs["status"] == "ok" and len(df) == 4
    assert (
        df.attrs["start"] == "hump_up" and set(df["start"]) == {"hump_up"} and set(df["parameter"]) == {"T0"}
    )
    assert df["value"].iloc[0] == pytest.approx(0.2) and df["value"].iloc[-1] == pytest.approx(0.3)
    assert list(df["direction"]) == [0, 1, 1, 1] and df["z_center"].iloc[0] == pytest.approx(0.3)
    # the stand-in's mode grows above T0 = 0.25: one stability change, between the 2nd and 3rd
    assert list(df["stable"]) == [True, True, False, False] and list(df["stability_change"]) == [0, 0, 1, 0]
    assert (df["stable"] == (df["growth_rate"] < 0)).all() and set(df["stability_status"]) == {"ok"}
    # the job's CSV is what the figure reads; the figure with it, a fold and an untested point
    df.loc[1, "fold"] = True
    df["stable"] = df["stable"].astype(object)
    df.loc[3, ["stable", "growth_rate", "stability_status"]] = [None, np.nan, "failed: ArpackNoConvergence"]
    df.to_csv(tmp_path / "att_branch.csv", index=False)
    table = pd.DataFrame([row(rid, zc=0.3) for c in cells for rid, _ in c["runs"]])
    att.attractor_table([spec], {"att": table}, results).to_csv(tmp_path / "attractors.csv", index=False)
    for c in cells:
        (tmp_path / f"{c['id']}.json").write_text(json.dumps(results[c["id"]]))
    paths = [
        tmp_path / "attractors.csv",
        *(tmp_path / f"{c['id']}.json" for c in cells),
        tmp_path / "att_branch.csv",
    ]
    A = load_inputs(paths)
    assert len(A["branch"]) == 4 and len(A["results"]) == 2
    fig = draw_attractor_scene(spec, None, A)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert {"branch: stable", "branch: unstable", "branch: untested", "fold"} <= set(labels)
    assert any(lab.startswith("stability change") for lab in labels)
    draw_attractor_scene(spec, None, A, out=tmp_path / "line.png")
    assert_not_blank(tmp_path / "line.png")
    # a point whose stability fails is data; a direction whose continuation fails is left out
    import synthetic_attractors as sa

    real = sa.stability_along

    def flaky(case, start, axis, values, k=2):
        if values[0] > 0.28:
            raise RuntimeError("ARPACK did not converge")
        return real(case, start, axis, values, k)

    monkeypatch.setattr(sa, "stability_along", flaky)
    part = att.compute_branch(plan, results[plan["cell"]], progress=lambda m: None)
    assert part["stability_status"].iloc[-1] == "failed: RuntimeError: ARPACK did not converge"
    assert pd.isna(part["stable"].iloc[-1]) and not part["stability_change"].iloc[-1]
    assert (part["stability_status"].iloc[:-1] == "ok").all() and part.attrs["status"] == "ok"

    def broken(case, start, **kw):
        raise RuntimeError("Newton did not converge at the start")

    monkeypatch.setattr(sa, "continue_branch", broken)
    none = att.compute_branch(plan, results[plan["cell"]], progress=lambda m: None)
    assert len(none) == 0 and none.attrs["status"] == "failed" and "direction +1" in none.attrs["reason"]
    # no start state: no rows, the reason in attrs; the figure notes it
    empty = att.compute_branch(plan, {"status": "failed", "states": []}, progress=lambda m: None)
    assert len(empty) == 0 and empty.attrs["status"] == "failed" and list(empty.columns) == att.BRANCH_COLUMNS
    fig = draw_attractor_scene(spec, None, {**A, "branch": empty})
    assert any("no branch" in t.get_text() for t in fig.axes[0].texts)


def test_branch_both_ways_and_along_r1_with_the_stand_in(monkeypatch):
    """A first cell inside the line: down (reversed) then up, one start row, the folds of the
    reversed part moved to the row after the limit point; along R1 the state stays."""
    import synthetic_attractors as sa

    opts = {"continuation": True, "continuation_points": 3, "engine": "synthetic_attractors"}
    sc = Sweep(scene_config(axes={"T0": [0.3, 0.2, 0.4]}, plot=opts)).scenes["att"]
    plan = att.branch_plan(sc)
    res = cell_result(sc.cells()[0])
    df = att.compute_branch(plan, res, progress=lambda m: None)
    assert list(df["direction"]) == [-1, -1, 0, 1, 1] and np.all(np.diff(df["value"]) > 0)
    assert df["value"].iloc[2] == pytest.approx(0.3) and df["z_center"].iloc[2] == pytest.approx(0.3)
    assert df["value"].iloc[0] == pytest.approx(0.2) and df["value"].iloc[-1] == pytest.approx(0.4)

    real = sa.continue_branch

    def with_fold(*a, **kw):  # a limit point between the first and second step towards -1
        out = real(*a, **kw)
        if kw["direction"] < 0:
            out.loc[2, "fold"] = True
        return out

    monkeypatch.setattr(sa, "continue_branch", with_fold)
    folded = att.compute_branch(plan, res, progress=lambda m: None)
    monkeypatch.undo()
    assert list(folded["fold"]) == [False, True, False, False, False]  # between rows 0 and 1
    r1 = Sweep(scene_config(fixed={"bc": "FFFF", "T0": 0.2}, axes={"R1": [0.1, 0.4]}, plot=opts))
    sc = r1.scenes["att"]
    along = att.compute_branch(att.branch_plan(sc), cell_result(sc.cells()[0]), progress=lambda m: None)
    assert list(along["value"]) == pytest.approx([0.1, 0.2, 0.4]) and set(along["direction"]) == {0}
    assert np.allclose(along["z_center"], 0.3) and list(along["stable"]) == [True, True, False]
    assert along["stability_change"].sum() == 1 and not along["fold"].any()


def test_branch_of_a_real_6x6_line():
    """The real continuation and stability at 6 x 6 (dt 0.2: the modes about a point take ~6 s on
    this machine, 25-50 s at dt 0.05) from fig. 2's cell's Newton hump, three points up in T0."""
    from solver import Case
    from solver.steady import hump_guesses, steady_state

    cfg = {
        "defaults": {"n_chord": 6, "n_span": 6, "dt": 0.2, "t_end": 10.0},
        "scenes": {
            "att": {
                "kind": "attractors",
                "fixed": {"bc": "FFFF", "R1": {"log10": -0.5}, "nu": 0.0, "chi": 1.0},
                "axes": {"T0": {"log10": [-0.5, -0.35]}},
                "ensemble": {"ics": ["symmetric"]},
                "plot": {"continuation": True, "continuation_points": 3, "modes": 1},
            }
        },
    }
    sc = Sweep(cfg).scenes["att"]
    plan = att.branch_plan(sc)
    case = Case.from_dict(plan["case"])
    st = steady_state(case, hump_guesses(case)["hump_up"])
    assert st.converged
    result = {
        "status": "ok",
        "states": [
            {"label": "hump_up", "converged": True, "z": st.r[..., 2].tolist(), "z_center": st.z_center,
             "amplitude": float(np.abs(st.u[..., 2]).max()), "stability": "unstable"}
        ],
    }  # fmt: skip
    df = att.compute_branch(plan, result, progress=lambda m: None)
    assert list(df.columns) == att.BRANCH_COLUMNS and df.attrs["status"] == "ok" and len(df) == 3
    assert df["value"].iloc[0] == pytest.approx(10**-0.5) and np.all(np.diff(df["value"]) > 0)
    assert df["value"].iloc[-1] >= 10**-0.4  # first step half the span (0.075 decades), then 1.5x
    # continuous: the hump shrinks smoothly as T0 rises (~0.4 -> ~0.3), no fold, converged
    z = df["z_center"].to_numpy()
    assert z[0] == pytest.approx(st.z_center, abs=1e-9) and np.all(np.diff(z) < 0)
    assert np.abs(np.diff(z)).max() < 0.1 and not df["fold"].any() and (df["residual"] < 1e-10).all()
    assert (df["max_abs_z"] >= np.abs(df["z_center"])).all()
    # stable is the sign of the leading growth rate, at every point
    assert set(df["stability_status"]) == {"ok"} and df["growth_rate"].notna().all()
    assert (df["stable"] == (df["growth_rate"] < 0)).all()
    assert np.allclose(df["frequency_cycles"], df["frequency"] / (2 * np.pi))


# ----- cost -------------------------------------------------------------------------------------


def test_scene_cost_and_the_config_header():
    """config/attractors.yaml's header states the cost model's estimate of each scene."""
    from solver.study.cost import COST, estimate_runtime_minutes, estimate_steady_minutes

    sw = Sweep(scene_config())
    e = att.scene_cost(sw.scenes["att"])
    runs = sum(estimate_runtime_minutes(c) for c in sw.runs.values())
    assert e["runs"] == 10 and e["cells"] == 2 and e["run_minutes"] == pytest.approx(runs)
    case0 = sw.scenes["att"].runs[0].case
    assert e["steady_minutes"] == pytest.approx(2 * estimate_steady_minutes(case0, 5))
    # the steady job's estimate at the paper's lattice: 4 guesses + 6 runs, 15 s a Newton start,
    # modes about 2 of the 4 expected states (their mirror images take theirs), ~6.4 minutes each
    # by the run cost model (133 applications of 40 steps at 3 iterations a step; measured 6.6)
    from solver import Case
    from solver.study.cost import deflected_modes_minutes

    fig2 = Case(bc="FFFF", R1=10**-0.5, T0=10**-0.5)
    modes = deflected_modes_minutes(fig2)
    assert 5 < modes < 8
    est = estimate_steady_minutes(fig2, 6)
    assert est == pytest.approx(
        COST["overhead_minutes"] + 10 * COST["newton_seconds_per_start"] / 60 + 2 * modes
    )
    cfg = load_config(ROOT / "config" / "attractors.yaml")
    sw = Sweep(cfg)
    header = (ROOT / "config" / "attractors.yaml").read_text().split("\nscenes:")[0]
    for name, sc in sw.scenes.items():
        e = att.scene_cost(sc, sw.cost)
        line = next(ln for ln in header.splitlines() if ln.startswith(f"#   {name}"))
        stated = [
            float(x) for x in line.split(":", 1)[1].replace(",", " ").split() if x.replace(".", "").isdigit()
        ]
        assert stated[:4] == [
            e["runs"],
            round(e["run_minutes"]),
            round(e["steady_minutes"]),
            round(e["total_minutes"]),
        ], line


def test_attractors_config_cell_is_fig2s():
    sw = Sweep(load_config(ROOT / "config" / "attractors.yaml"))
    sc = sw.scenes["fig02_attractors"]
    (cell,) = sc.cells()
    c = sc.runs[0].case
    assert (c.bc, c.nu, c.chi, c.n_chord, c.n_span, c.t_end) == ("FFFF", 0.0, 1.0, 20, 40, 300.0)
    assert c.R1 == pytest.approx(10**-0.5) and c.T0 == pytest.approx(10**-0.5)
    assert len(cell["runs"]) >= 6
    assert {r.case.ic for r in sc.runs} >= {"skewed", "symmetric", "flat"}
    assert any(r.case.asymmetry_seed < 0 for r in sc.runs) and any(r.case.asymmetry_seed > 0 for r in sc.runs)
    # the default pipeline has no attractors scene (its tables stay as they were)
    default = Sweep(load_config(ROOT / "config" / "config.yaml"))
    assert all(s.kind != "attractors" for s in default.scenes.values())


# ----- end to end -------------------------------------------------------------------------------


E2E = {
    "simulator": "synthetic_attractors:ensemble_simulate",
    "defaults": {"n_chord": 4, "n_span": 4, "t_end": 60.0, "output_every": 2},
    "scenes": {
        # a line of two cells, and one of its cells again as a scene of its own
        "line": {
            "kind": "attractors",
            "fixed": {"bc": "FFFF", "R1": 0.1},
            "axes": {"T0": [0.2, 0.3]},
            "ensemble": {"perturbations": 1},
            "plot": {"engine": "synthetic_attractors", "continuation": True, "continuation_points": 4},
        },
        "one": {
            "kind": "attractors",
            "fixed": {"bc": "FFFF", "R1": 0.1},
            "points": [{"T0": 0.2}],
            "ensemble": {"perturbations": 1},
            "plot": {"engine": "synthetic_attractors"},
        },
    },
}


def sw_first_run(cfg) -> str:
    """The run id of the line's first start (the stand-in engine labels the up hump by it)."""
    return Sweep(copy.deepcopy(cfg)).scenes["line"].cells()[0]["runs"][0][0]


def test_attractors_scene_end_to_end(tmp_path):
    """Through Snakemake with the synthetic simulator and the stand-in engine: 6 runs (2 cells x
    3 starts: skewed -> the up hump, symmetric -> the up-down oscillation, a random flat start
    -> the down hump; at T0 = 0.3 all reach the up hump), 2 engine jobs (the cell that both
    scenes have, once), the line's branch job (the stand-in continuation), the table, the scene
    and cell figures, and a second invocation that has nothing to do."""
    from test_workflow import PROFILE, assert_not_blank, job_counts, snakemake

    res = snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "2", config=E2E)
    counts = job_counts(res.stdout + res.stderr)
    assert counts["simulate"] == 6 and counts["steady_cell"] == 2 and counts["attractor_figure"] == 3
    assert counts["attractor_branch"] == 1  # the line's; the one-cell scene has none
    branch = pd.read_csv(tmp_path / "results/attractors/line_branch.csv")
    assert list(branch.columns) == att.BRANCH_COLUMNS and len(branch) == 4
    assert set(branch["start"]) == {sw_first_run(E2E)} and branch["value"].iloc[0] == pytest.approx(0.2)
    assert list(branch["stable"]) == [True, True, False, False] and branch["stability_change"].sum() == 1
    assert not (tmp_path / "results/attractors/one_branch.csv").exists()
    sw = Sweep(copy.deepcopy(E2E))
    df = pd.read_csv(tmp_path / "results/tables/attractors.csv", dtype={"cell_id": str})
    assert set(df["scene"]) == {"line", "one"}
    for _, g in df.groupby(["scene", "cell_id"]):
        assert g["basin_fraction"].sum() == pytest.approx(1.0)
    low = df[(df.scene == "line") & (df.T0 == 0.2)]
    assert list(low["attractor"]) == ["A1", "A2", "A3", "U1"]
    assert list(low["found_by"]) == ["ensemble+newton", "ensemble+newton", "ensemble", "newton"]
    high = df[(df.scene == "line") & (df.T0 == 0.3)]
    assert list(high["n_runs"]) == [3, 0] and list(high["stability"]) == ["stable", "stable"]
    one = df[df.scene == "one"].drop(columns="scene").reset_index(drop=True)
    pd.testing.assert_frame_equal(one, low.drop(columns="scene").reset_index(drop=True))
    for scene in ("line", "one"):
        assert_not_blank(tmp_path / f"results/figures/{scene}.png")
        for cell in sw.scenes[scene].cells():
            assert_not_blank(tmp_path / f"results/figures/{scene}/{cell['id']}.png")
            rec = json.loads((tmp_path / f"results/attractors/{cell['id']}.json").read_text())
            assert rec["status"] == "ok" and len(rec["from_runs"]) == 3
    # the sets by lattice: one lattice here, so three cell rows (the shared cell in each scene)
    # with nothing to compare
    sets = pd.read_csv(tmp_path / "results/tables/attractor_sets.csv")
    assert len(sets) == 3 and set(sets["n_lattices"]) == {1} and sets["same_set"].isna().all()
    assert set(sets["lattice_key"]) == set(df["lattice_key"]) and sets["lattice_key"].nunique() == 2
    # the scene's own table is the ordinary outcome table of its runs
    assert len(pd.read_csv(tmp_path / "results/tables/line.csv")) == 6
    again = snakemake(tmp_path, "-n", "--profile", str(PROFILE), config=E2E)
    assert "Nothing to be done" in again.stdout + again.stderr
