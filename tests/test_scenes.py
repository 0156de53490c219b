"""Config validation and scene expansion (solver.study.scenes) and the config schema."""

import copy
import math
from pathlib import Path

import pytest
import yaml
from snakemake.exceptions import WorkflowError

from solver.case import Case
from solver.study.cost import COST, estimate_mem_mb, estimate_runtime_minutes, work_estimate
from solver.study.scenes import CASE_FIELDS, KINDS, ConfigError, Sweep, load_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"

BASE = {
    "defaults": {"n_chord": 8, "n_span": 8, "t_end": 20.0},
    "scenes": {
        "mosaic": {
            "kind": "phase_mosaic",
            "fixed": {"bc": "FFFF", "nu": 0.0},
            "axes": {"R1": {"log10": [-1, 1]}, "T0": {"log10": [-0.3, -0.75]}},
        }
    },
}


def cfg_with(**scene_changes):
    cfg = copy.deepcopy(BASE)
    cfg["scenes"]["mosaic"].update(scene_changes)
    return cfg


def schema_validate(cfg):
    from snakemake.utils import validate

    validate(copy.deepcopy(cfg), str(SCHEMA))


# ----- rejection with clear messages ----------------------------------------------------------


BAD = [
    # (config, fragments the message must contain, also rejected by the schema?)
    pytest.param(
        {**BASE, "scenez": {}},
        ["config", "'scenez'", "did you mean 'scenes'", "allowed keys"],
        True,
        id="unknown-top-key",
    ),
    pytest.param(
        cfg_with(axes={"R_1": [0.1, 1.0]}),
        [
            "scene 'mosaic'",
            "'R_1' is not a Case field",
            "did you mean 'R1'",
            "allowed Case fields are",
            "T0c",
            "wake_length",
        ],
        True,
        id="axis-typo",
    ),
    pytest.param(
        cfg_with(fixed={"bc": "FFFF", "Nu": 0.5}),
        ["scene 'mosaic': fixed", "'Nu' is not a Case field", "did you mean 'nu'"],
        True,
        id="fixed-typo",
    ),
    pytest.param(
        {**BASE, "defaults": {"n_chord": 8.5}},
        ["defaults.n_chord", "'n_chord' = 8.5", "wrong type", "allowed an integer"],
        True,
        id="wrong-type-int",
    ),
    pytest.param(
        cfg_with(fixed={"bc": 3}),
        ["scene 'mosaic': fixed.bc", "'bc' = 3", "wrong type", "string"],
        True,
        id="wrong-type-str",
    ),
    pytest.param(
        cfg_with(fixed={"bc": "FRRF"}), ["'bc' = 'FRRF'", "allowed one of FFFF, FRFR"], True, id="bad-choice"
    ),
    pytest.param(
        cfg_with(fixed={"bc": "FFFF", "wrinkling": "stein"}),
        ["'wrinkling' = 'stein'", "allowed one of none, tension_field"],
        True,
        id="bad-wrinkling",
    ),
    pytest.param(
        cfg_with(fixed={"sigma": "1e-5"}),
        ["'sigma' = '1e-5'", "wrong type", "write 1.0e-5"],
        True,
        id="yaml-number-as-text",
    ),
    pytest.param(
        cfg_with(axes={"R1": [-1.0, 1.0], "T0": [0.3]}),
        ["scene 'mosaic'", "R1=-1.0", "'R1' = -1.0 is invalid", "> 0"],
        False,
        id="negative-mass-axis",
    ),
    pytest.param(
        cfg_with(fixed={"R1": -0.1}, axes={"T0": [0.3]}),
        ["scene 'mosaic'", "'R1' = -0.1 is invalid", "> 0"],
        True,
        id="negative-mass-fixed",
    ),
    pytest.param(
        cfg_with(axes={"R1": [], "T0": [0.3]}),
        ["scene 'mosaic'", "axis 'R1' is empty"],
        True,
        id="empty-axis",
    ),
    pytest.param(
        cfg_with(axes={"R1": {"log10": []}, "T0": [0.3]}), ["axis 'R1' is empty"], True, id="empty-log10-axis"
    ),
    pytest.param(
        cfg_with(axes={"R1": {"log10_range": [1, -1, 0.5]}, "T0": [0.3]}),
        ["log10_range", "is empty", "towards stop"],
        False,
        id="empty-range",
    ),
    pytest.param(
        cfg_with(axes={"R1": [0.1, 0.1], "T0": [0.3]}),
        ["axis 'R1' has duplicated value 0.1"],
        True,
        id="duplicated-values",
    ),
    pytest.param(
        cfg_with(axes={"R1": {"log10": [-0.5, -0.5]}, "T0": [0.3]}),
        ["duplicated value"],
        True,
        id="duplicated-log10",
    ),
    pytest.param(
        cfg_with(axes={"R1": [0.1, {"log10": -1}], "T0": [0.3]}),
        ["duplicated value"],
        False,
        id="duplicated-mixed-forms",
    ),
    pytest.param(
        cfg_with(axes={}, points=[{"R1": 0.1, "T0": 0.3}, {"R1": 0.1, "T0": 0.3}]),
        ["appears twice"],
        False,
        id="duplicated-points",
    ),
    pytest.param(
        cfg_with(kind="mosiac"),
        ["scene 'mosaic'", "kind 'mosiac' is unknown", "phase_mosaic", "stability_map"],
        True,
        id="unknown-kind",
    ),
    pytest.param(
        cfg_with(plot={"n_snapshot": 5}),
        ["plot (kind phase_mosaic)", "'n_snapshot'", "did you mean 'n_snapshots'"],
        False,
        id="unknown-plot-option",
    ),
    pytest.param(
        cfg_with(plot={"x": "chi"}), ["plot.x = 'chi'", "allowed: R1, T0"], False, id="plot-x-not-axis"
    ),
    pytest.param(
        cfg_with(fixed={"R1": 0.1}), ["'R1' is given both in fixed and in axes"], False, id="fixed-and-axis"
    ),
    pytest.param(
        cfg_with(axez={}),
        ["scene 'mosaic'", "unknown key 'axez'", "did you mean 'axes'"],
        True,
        id="unknown-scene-key",
    ),
    pytest.param(
        {"scenes": {"runs": BASE["scenes"]["mosaic"]}},
        ["scene name 'runs' is reserved"],
        True,
        id="reserved-name",
    ),
    pytest.param({"scenes": {}}, ["'scenes' is required", "non-empty"], True, id="no-scenes"),
    pytest.param(
        {**BASE, "classify": {"late_fractoin": 0.2}},
        ["classify", "'late_fractoin'", "did you mean 'late_fraction'"],
        False,
        id="classify-typo",
    ),
    pytest.param(
        {**BASE, "cost": {"seconds_per_interaction": -1}},
        ["cost.seconds_per_interaction", ">= 0"],
        True,
        id="negative-cost",
    ),
    pytest.param(
        cfg_with(fixed={"T0c": 0.3}, axes={"R1": [0.1]}),
        ["T0s", "must be given together"],
        False,
        id="half-anisotropic-pretension",
    ),
    pytest.param(
        cfg_with(variants=[{}, {"R1": 2.0}]),
        ["'R1' is given both in variants and in axes"],
        False,
        id="variant-and-axis",
    ),
    pytest.param(cfg_with(variants=[{}, {"dt": 0.05}]), ["appears twice"], False, id="duplicated-variant"),
    pytest.param(cfg_with(variants=[]), ["variants must be a non-empty list"], True, id="empty-variants"),
    pytest.param(
        cfg_with(kind="stability_map", plot={"method": "eigne"}),
        ["plot.method = 'eigne'", "allowed 'eigen'", "'time_domain'"],
        False,
        id="stability-method",
    ),
    pytest.param(
        cfg_with(kind="stability_map", fixed={"fluid": "none"}),
        ["linear stability engine needs", "'vortex_lattice'"],
        False,
        id="eigen-in-vacuo",
    ),
    pytest.param(
        cfg_with(kind="stability_boundary", axes={"R1": [0.1, 1.0], "T0": [0.3]}),
        ["'stability_boundary' needs at least two values of 'T0'"],
        False,
        id="boundary-one-T0",
    ),
    pytest.param(
        cfg_with(
            kind="stability_boundary", plot={"y": "chi"}, axes={"R1": [0.1], "chi": [1.0, 2.0], "T0": [0.3]}
        ),
        ["plot.y = 'chi'", "scans a membrane parameter"],
        False,
        id="boundary-scan-chi",
    ),
    pytest.param(
        cfg_with(variants=[{"dtt": 0.1}]),
        ["variants[0]", "'dtt' is not a Case field", "did you mean 'dt'"],
        True,
        id="variant-typo",
    ),
    pytest.param(
        cfg_with(kind="accuracy"), ["kind 'accuracy' needs 'variants'"], False, id="accuracy-without-variants"
    ),
    pytest.param(
        cfg_with(kind="accuracy", variants=[{}, {"dt": 0.1}], plot={"reference": 2}),
        ["plot.reference = 2 is invalid", "0 .. 1"],
        False,
        id="accuracy-reference-out-of-range",
    ),
]


@pytest.mark.parametrize("cfg, fragments, schema_rejects", BAD)
def test_bad_config_is_rejected_with_clear_message(cfg, fragments, schema_rejects):
    with pytest.raises(ConfigError) as info:
        Sweep(cfg)
    msg = str(info.value)
    for frag in fragments:
        assert frag in msg, f"{frag!r} not in message: {msg}"
    if schema_rejects:
        with pytest.raises(WorkflowError):
            schema_validate(cfg)


def test_good_configs_pass_schema():
    schema_validate(BASE)
    for name in ("config.yaml", "paper.yaml"):
        schema_validate(yaml.safe_load(open(ROOT / "config" / name)))


def test_schema_lists_exactly_the_case_fields():
    schema = yaml.safe_load(open(SCHEMA))
    assert set(schema["$defs"]["overrides"]["properties"]) == set(CASE_FIELDS)
    assert set(schema["$defs"]["case_field"]["enum"]) == set(CASE_FIELDS)
    assert set(schema["$defs"]["scene"]["properties"]["kind"]["enum"]) == set(KINDS)
    assert set(schema["properties"]["cost"]["properties"]) == set(COST)


# ----- expansion ---------------------------------------------------------------------------------


def test_log10_axes_and_product():
    cfg = cfg_with(
        axes={
            "R1": {"log10_range": [-2, 2, 0.5]},
            "T0": {"log10": [-0.3, -0.75]},
            "ic": ["skewed", "symmetric"],
        }
    )
    sc = Sweep(cfg).scenes["mosaic"]
    assert sc.axes["R1"] == pytest.approx([10.0**k for k in (-2, -1.5, -1, -0.5, 0, 0.5, 1, 1.5, 2)])
    assert sc.axes["R1"][0] == 0.01 and sc.axes["R1"][-1] == 100.0
    assert sc.axes["T0"] == pytest.approx([10**-0.3, 10**-0.75])
    assert len(sc.runs) == 9 * 2 * 2
    r = sc.runs[0]
    assert r.case.bc == "FFFF" and r.case.n_chord == 8 and r.case.t_end == 20.0
    assert set(r.coords) == {"R1", "T0", "ic"}


def test_log10_range_non_integer_steps():
    cfg = cfg_with(axes={"R1": [1.0], "T0": {"log10_range": [-1, 0.5, 0.125]}})
    vals = Sweep(cfg).scenes["mosaic"].axes["T0"]
    assert len(vals) == 13 and vals[0] == pytest.approx(0.1) and vals[-1] == pytest.approx(10**0.5)


def test_points_times_axes_and_scalar_log10():
    cfg = cfg_with(
        axes={"chi": [1.0, 2.0]}, points=[{"R1": {"log10": 0.5}, "T0": {"log10": -0.3}}, {"R1": 1, "T0": 0.3}]
    )
    sc = Sweep(cfg).scenes["mosaic"]
    assert [r.case.R1 for r in sc.runs] == pytest.approx([10**0.5, 10**0.5, 1, 1])
    assert [r.case.chi for r in sc.runs] == [1, 2, 1, 2]
    assert sc.coord_names == ["R1", "T0", "chi"]
    assert isinstance(sc.runs[2].case.R1, float)  # YAML int normalized: same id as 1.0
    assert (
        sc.runs[2].run_id == Case(bc="FFFF", R1=1.0, T0=0.3, chi=1.0, n_chord=8, n_span=8, t_end=20.0).run_id
    )


def test_variants_cross_points_and_override_fixed():
    cfg = cfg_with(
        axes={"T0": [0.3]},
        fixed={"bc": "FFFF", "dt": 0.05},
        points=[{"R1": 0.1}, {"R1": 1.0}],
        variants=[{}, {"dt": 0.025, "n_chord": 12}],
    )
    sc = Sweep(cfg).scenes["mosaic"]
    assert [(r.case.R1, r.case.dt, r.case.n_chord) for r in sc.runs] == [
        (0.1, 0.05, 8),
        (0.1, 0.025, 12),
        (1.0, 0.05, 8),
        (1.0, 0.025, 12),
    ]
    assert [r.coords["variant"] for r in sc.runs[:2]] == ["base", "dt=0.025, n_chord=12"]
    assert sc.coord_names == ["R1", "variant", "T0"]
    assert sc.spec()["variants"] == ["base", "dt=0.025, n_chord=12"]
    # a scene without variants has no variant coordinate
    assert "variant" not in Sweep(BASE).scenes["mosaic"].coord_names


def test_layers_defaults_fixed_point_axis():
    cfg = {
        "defaults": {"n_chord": 8, "T0": 0.3, "t_end": 50.0},
        "scenes": {
            "a": {
                "kind": "detail",
                "fixed": {"t_end": 10.0, "R1": 1.0},
                "points": [{"T0c": 0.5, "T0s": 0.2}, {"T0": 0.4}],
            },
        },
    }
    runs = Sweep(cfg).scenes["a"].runs
    # the anisotropic point drops the isotropic default T0, the other point overrides it
    assert runs[0].case.tensions == (0.5, 0.2) and runs[0].case.T0 is None
    assert runs[1].case.T0 == 0.4
    assert all(r.case.t_end == 10.0 and r.case.n_chord == 8 for r in runs)


def test_shared_runs_are_deduplicated():
    cfg = copy.deepcopy(BASE)
    cfg["scenes"]["zasymm"] = {
        "kind": "zasymm_mosaic",
        "fixed": {"bc": "FFFF", "nu": 0.0},
        "axes": {"R1": {"log10": [-1, 1]}, "T0": {"log10": [-0.3, -0.75]}, "ic": ["skewed", "symmetric"]},
    }
    cfg["scenes"]["detail"] = {
        "kind": "detail",
        "fixed": {"bc": "FFFF"},
        "points": [{"R1": 0.1, "T0": {"log10": -0.3}}],
    }
    sw = Sweep(cfg)
    assert sum(len(s.runs) for s in sw.scenes.values()) == 4 + 8 + 1
    assert len(sw.runs) == 8  # mosaic (skewed) and detail runs are part of zasymm
    shared = [rid for rid, sc in sw.scenes_of.items() if len(sc) > 1]
    assert len(shared) == 4
    rid = sw.scenes["detail"].runs[0].run_id
    assert sw.scenes_of[rid] == ["mosaic", "zasymm", "detail"]
    table = sw.runs_table()
    assert len(table) == 8 and table["run_id"].is_unique
    assert {"run_id", "scenes", "est_runtime_min"} | set(CASE_FIELDS) <= set(table.columns)


def test_new_axis_at_default_keeps_run_ids():
    before = Sweep(BASE)
    ids = {r.run_id for r in before.scenes["mosaic"].runs}
    # the same scene with a new axis at its default value
    after = Sweep(cfg_with(axes={**BASE["scenes"]["mosaic"]["axes"], "chi": [1.0]}))
    assert {r.run_id for r in after.scenes["mosaic"].runs} == ids
    assert "chi" in after.param_columns
    # ... and extended beyond the default: the old ids remain a subset
    wider = Sweep(cfg_with(axes={**BASE["scenes"]["mosaic"]["axes"], "chi": [1.0, 2.0]}))
    assert ids < {r.run_id for r in wider.scenes["mosaic"].runs}
    # a default written out explicitly changes nothing either
    cfg = copy.deepcopy(BASE)
    cfg["defaults"].update({"strain": "green_lagrange", "inplane": True, "dt": 0.05})
    assert set(Sweep(cfg).runs) == set(before.runs)


def test_param_columns_follow_the_axes():
    sw = Sweep(cfg_with(axes={"R1": [0.1], "T0": [0.3], "wake_length": [10.0, 20.0]}))
    cols = sw.param_columns
    assert cols[:3] == ["bc", "ic", "R1"] and "wake_length" in cols and "n_chord" not in cols


def test_scene_spec_is_json_and_has_plot_defaults():
    import json

    spec = Sweep(BASE).scenes["mosaic"].spec()
    json.dumps(spec)
    assert spec["plot"]["n_snapshots"] == KINDS["phase_mosaic"]["n_snapshots"]
    assert len(spec["runs"]) == 4 and spec["coords"] == ["R1", "T0"]


def test_embedded_configs_expand():
    small = Sweep(load_config(ROOT / "config" / "config.yaml"))
    # paper_check scenes live in config/paper_check.yaml (tests/test_paper_check.py); the
    # default config has a reduced one, commented out; attractors scenes in
    # config/attractors.yaml (tests/test_attractors.py)
    assert {s.kind for s in small.scenes.values()} | {"paper_check", "attractors"} == set(KINDS)
    assert small.total_cpu_hours() * 60 / 2 < 20  # ~15 min on 2 cores (cost model estimate)
    paper = Sweep(load_config(ROOT / "config" / "paper.yaml"))
    figs = {int(n[3:5]) for n in paper.scenes if n.startswith("fig")}
    assert figs == set(range(2, 21))
    assert {s.kind for s in paper.scenes.values()} | {"paper_check", "attractors"} == set(KINDS)
    acc = paper.scenes["accuracy_panels"]
    assert acc.runs[0].case.n_span == 64 and acc.runs[1].case.n_span == 40
    assert paper.scenes["accuracy"].runs[0].case.dt == 0.025
    big = paper.scenes["fig19"]
    assert len(big.runs) == 2 * 2 * 3 * 9 * 13
    # the appendix's map by the stability engine: no runs, 108 lines of 13 T0 values at 20 x 40
    cfg = load_config(ROOT / "config" / "paper.yaml")
    for name in ("fig19", "fig19_boundary"):
        del cfg["scenes"][name]
    assert big.eigen and set(Sweep(cfg).runs) == set(paper.runs)  # the engine's points add no run
    lines = big.lines()
    assert len(lines) == 2 * 2 * 3 * 9 and all(len(ln["points"]) == 13 for ln in lines)
    assert all(r.case.n_chord == 20 and r.case.n_span == 40 for r in big.runs)
    assert paper.scenes["fig05_mosaic"].runs[0].case.n_span == 40
    assert len(paper.runs) < sum(len(s.runs) for s in paper.scenes.values())


# ----- cost model --------------------------------------------------------------------------------


def test_cost_model_iterations_follow_the_tolerance():
    from solver.study.cost import DEFAULT_TOL, iterations_per_step

    c = Case(R1=1.0, T0=0.3)
    assert DEFAULT_TOL == c.tol
    base, per = COST["iterations_per_step"], COST["iterations_per_decade"]
    assert iterations_per_step(c) == pytest.approx(base)
    assert iterations_per_step(c.replace(tol=DEFAULT_TOL / 100)) == pytest.approx(base + 2 * per)
    assert iterations_per_step(c, {"iterations_per_decade": 0.0}) == pytest.approx(base)
    assert iterations_per_step(c.replace(tol=1e13 * DEFAULT_TOL)) == 1.0  # at least one
    # a tighter tolerance costs more time
    assert estimate_runtime_minutes(c.replace(tol=1e-8)) > estimate_runtime_minutes(c)
    # ... a higher-order predictor fewer (flat beyond 6)
    from solver.study.cost import DEFAULT_ORDER

    assert DEFAULT_ORDER == c.predictor_order == 2
    per_order = COST["iterations_per_order"]
    assert iterations_per_step(c.replace(predictor_order=4)) == pytest.approx(base - 2 * per_order)
    assert iterations_per_step(c.replace(predictor_order=8)) == pytest.approx(base - 4 * per_order)
    assert estimate_runtime_minutes(c.replace(predictor_order=4)) < estimate_runtime_minutes(c)


def test_cost_model_counts_the_adaptive_steps_by_phase():
    """The adaptive step's steps: the measured steps per unit time of each phase (start-up to
    t = 10, growth to 50, late) over the run's span in it, times (rtol / 1e-3)^(-1/4); the fixed
    step's t_end / dt; mem and the output count keep the nominal grid."""
    from solver.study.cost import estimate_mem_mb, steps_estimate

    s, g, late = COST["adaptive_steps_per_time"]
    c = Case(R1=1.0, T0=0.3, t_end=200.0, step_control="adaptive")
    assert steps_estimate(c.replace(step_control="fixed")) == 4000
    assert steps_estimate(c) == pytest.approx(10 * s + 40 * g + 150 * late)
    assert steps_estimate(c.replace(t_end=30.0)) == pytest.approx(10 * s + 20 * g)
    assert steps_estimate(c.replace(rtol=1e-7)) == pytest.approx(10 * steps_estimate(c))
    assert steps_estimate(c, {"adaptive_steps_per_time": (0.0, 0.0, 5.0)}) == pytest.approx(750.0)
    fixed = c.replace(step_control="fixed")
    ratio = estimate_runtime_minutes(c, {"overhead_minutes": 0}) / estimate_runtime_minutes(
        fixed, {"overhead_minutes": 0}
    )
    assert 0.2 < ratio < 5.0
    assert estimate_mem_mb(c) == estimate_mem_mb(fixed)


def test_cost_model_formula_and_monotonicity():
    c = Case(R1=1.0, T0=0.3, n_chord=8, n_span=8, dt=0.05, t_end=40.0, wake_length=10.0)
    w = work_estimate(c)
    assert w["steps"] == 800 and w["points"] == 81 and w["body_segments"] == 144
    # without coarsening: the mean of min(t, 10)/dt + 1 rows over t in [0, 40], times 2 ns + 1
    full = work_estimate(c.replace(wake_coarsening=0.0))["wake_segments"]
    assert full == pytest.approx((200 * (1 - 10 / 80) + 1) * 17, rel=1e-3)
    assert w["wake_segments"] < 0.5 * full
    per_step = 81 * (144 + w["wake_segments"]) * COST["seconds_per_interaction"] + COST[
        "iterations_per_step"
    ] * (81**2 * COST["seconds_per_point2"] + COST["seconds_per_iteration"])
    refactor = (
        (COST["refactorizations"] + COST["refactorizations_per_step"] * 800)
        * 81**3
        * COST["seconds_per_point3"]
    )
    expect = COST["overhead_minutes"] + (800 * per_step + refactor) / 60
    assert estimate_runtime_minutes(c) == pytest.approx(expect)
    assert estimate_runtime_minutes(c.replace(n_span=16)) > estimate_runtime_minutes(c)
    assert estimate_runtime_minutes(c.replace(t_end=80.0)) > estimate_runtime_minutes(c)
    assert estimate_runtime_minutes(c.replace(wake_length=20.0)) > estimate_runtime_minutes(c)
    assert estimate_runtime_minutes(c.replace(fluid="none")) < estimate_runtime_minutes(c)
    zero = {
        "seconds_per_interaction": 0.0,
        "seconds_per_point2": 0.0,
        "seconds_per_iteration": 0.0,
        "seconds_per_point3": 0.0,
    }
    assert estimate_runtime_minutes(c, zero) == COST["overhead_minutes"]
    assert (
        estimate_runtime_minutes(c.replace(fluid_update="iterate"))
        > estimate_runtime_minutes(c.replace(fluid_update="wake_per_step"))
        > estimate_runtime_minutes(c)
    )
    assert estimate_runtime_minutes(
        c.replace(wake_coarsening=0.0, wake_length=20.0)
    ) > estimate_runtime_minutes(c.replace(wake_length=20.0))
    assert estimate_mem_mb(c) >= COST["mem_mb_base"]


def test_scheduler_runtime_safety_and_cap():
    cfg = cfg_with(axes={"R1": [1.0], "T0": [0.3]})
    cfg["cost"] = {"max_runtime_minutes": 100}
    sw = Sweep(cfg)
    rid = next(iter(sw.runs))
    est = estimate_runtime_minutes(sw.runs[rid], sw.cost)
    assert sw.runtime_minutes(rid) == max(COST["min_runtime_minutes"], math.ceil(2 * est))
    assert sw.runtime_minutes(rid, attempt=10_000) == 100


@pytest.mark.parametrize(
    "ratio,near,length",
    [(0.1, 2.0, 20.0), (0.3, 2.0, 20.0), (0.1, 2.0, 8.0), (0.05, 2.0, 20.0), (0.0, 2.0, 20.0)],
)
def test_cost_model_wake_rows_match_the_coarsened_wake(ratio, near, length):
    import numpy as np

    from solver.fluid.wake import coarsen_wake
    from solver.study.cost import wake_rows

    c = Case(R1=1.0, T0=0.3, wake_coarsening=ratio, wake_near=near, wake_length=length)
    n = int(round(length / c.dt))
    offsets = np.concatenate([[0.5 * c.dt], 0.5 * c.dt + c.dt * np.arange(1, n + 1), [1e5]])
    lines, _ = coarsen_wake(offsets, np.zeros((n + 1, 2)), ratio, near, keep_last=True)
    # measured: 64/65.2, 50/49.8, 55/55.5, 84/88.2, 401/401 rows (coarsened / model)
    assert wake_rows(length, c) == pytest.approx(len(lines) - 1, rel=0.06)


def test_eigen_scenes_add_no_runs_and_group_points_into_lines():
    cfg = copy.deepcopy(BASE)
    axes = {"bc": ["FFFF", "FRFR"], "R1": {"log10": [-1, 1]}, "T0": {"log10": [-0.75, -0.3, 0.0]}}
    cfg["scenes"]["map"] = {"kind": "stability_map", "axes": axes}
    cfg["scenes"]["bnd"] = {"kind": "stability_boundary", "axes": axes}
    cfg["scenes"]["td"] = {"kind": "stability_map", "axes": axes, "plot": {"method": "time_domain"}}
    sw = Sweep(cfg)
    assert sw.scenes["map"].eigen and sw.scenes["bnd"].eigen and not sw.scenes["td"].eigen
    td_ids = {r.run_id for r in sw.scenes["td"].runs}
    mosaic_ids = {r.run_id for r in sw.scenes["mosaic"].runs}
    assert set(sw.runs) == td_ids | mosaic_ids  # the eigen scenes' points are not runs
    lines = sw.scenes["map"].lines()
    assert len(lines) == 4 and all(len(ln["points"]) == 3 for ln in lines)
    for ln in lines:
        T0 = [Case.from_dict(cd).T0 for _, _, cd in ln["points"]]
        assert T0 == sorted(T0) and ln["axis"] == "T0"
        assert len({(c["bc"], c["R1"]) for _, c, _ in ln["points"]}) == 1
    # the same points and options give the same line ids (the two kinds share results)
    assert [ln["id"] for ln in lines] == [ln["id"] for ln in sw.scenes["bnd"].lines()]
    assert set(sw.eigen_lines()) == {ln["id"] for ln in lines}
    spec = sw.scenes["map"].spec()
    assert spec["lines"] == lines and spec["plot"]["method"] == "eigen"
    cfg["scenes"]["map"]["plot"] = {"max_frequency": 2.0}
    assert Sweep(cfg).scenes["map"].lines()[0]["id"] != lines[0]["id"]
    assert sw.line_runtime_minutes(lines[0]) >= COST["min_runtime_minutes"]
