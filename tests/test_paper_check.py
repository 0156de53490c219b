"""Paper checks (solver.study.paper_check): the shape classifier on analytic profiles, switch
times, claim checks on synthetic outcome rows and stores, config validation, the configs, and the
workflow end to end with the synthetic simulator."""

import copy
import re
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from snakemake.exceptions import WorkflowError
from synthetic import synthetic_dataset

from solver.case import Case
from solver.study.attractors import CELL_KEY_EXCLUDED, cell_key
from solver.study.cost import estimate_runtime_minutes
from solver.study.paper_check import (
    ATTRACTOR_FEATURES,
    TABLE_COLUMNS,
    VERDICTS,
    attractor_outcome,
    check_scene,
    crossing_time,
    evaluate,
    is_attractor,
    on_attractors,
    paper_check_table,
    parse_claims,
    profile_shape,
    satisfying_attractors,
    table_columns,
    turning_points,
    verdict_counts,
)
from solver.study.scenes import ConfigError, Sweep, load_config

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
A = np.linspace(-1.0, 1.0, 41)


def gauss(x0, w=0.15):
    return np.exp(-(((A - x0) / w) ** 2))


# ----- the shape classifier ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "profile, shape, signs",
    [
        (np.cos(0.5 * np.pi * A), "single_hump", "+"),  # FFFF single hump
        (-0.3 * np.cos(0.5 * np.pi * A), "single_hump", "-"),  # downward hump
        (0.4 + 0.0 * A, "single_hump", "+"),  # uniform (FRFR, chi large)
        (0.4 + 0.01 * A, "single_hump", "+"),  # nearly uniform: 1 extremum
        (np.sin(np.pi * A), "two_bumps", "-+"),  # trough and peak (fig. 2(c))
        (-np.sin(np.pi * A), "two_bumps", "+-"),
        (A, "two_bumps", "-+"),  # side-to-side tilt, free edges
        (gauss(-0.5) + gauss(0.5), "two_peaks", "++"),  # dip that stays positive
        (0.2 * gauss(-0.6) - 0.2 * gauss(-0.25) + gauss(0.5), "three_extrema", "+-+"),  # fig. 2(b) chord
        (np.sin(1.5 * np.pi * (A + 1)) * np.cos(0.5 * np.pi * A), "three_extrema", "+-+"),
        (np.sin(2 * np.pi * (A + 1)) * np.cos(0.5 * np.pi * A), "multi_extrema", "+-+-"),
        (np.zeros_like(A), "flat", ""),
        (1e-8 * np.cos(0.5 * np.pi * A), "flat", ""),
    ],
)
def test_shape_classifier_on_analytic_profiles(profile, shape, signs):
    out = profile_shape(profile)
    assert out["shape"] == shape and out["signs"] == signs and out["n_extrema"] == len(signs)


def test_shape_classifier_ignores_small_wiggles_and_counts_significant_ones():
    rng = np.random.default_rng(3)
    hump = np.cos(0.5 * np.pi * A)
    assert profile_shape(hump + 0.01 * rng.standard_normal(A.size))["shape"] == "single_hump"
    # a trough of -3 % of the peak near the edge is below the default significance (5 %) ...
    small = hump - 0.19 * gauss(-0.9, 0.05)
    assert -0.05 < small.min() < -0.02
    assert profile_shape(small)["shape"] == "single_hump"
    # ... and counts with a finer one
    assert profile_shape(small, rel=0.01) == {"shape": "two_bumps", "n_extrema": 2, "signs": "-+"}


def test_turning_points_alternate_and_include_the_ends():
    pts = turning_points(np.sin(np.pi * A), 0.1)
    assert [s for _, s in pts] == [1, -1, 1, -1]  # the ends (z = 0) are a max and a min of the zig-zag
    assert [k for k, _ in pts] == [0, 10, 30, 40]
    assert turning_points(np.ones(5), 0.1) == []


# ----- switch times ------------------------------------------------------------------------------


def test_crossing_time_down_up_interpolated_and_after():
    t = np.arange(0.0, 50.0, 0.5)
    za = np.where(t < 1.0, 0.0, 2.0 / (1.0 + np.exp(t - 30.0)))  # 0 at the flat start, 2, then drops
    tc = crossing_time(t, za, 0.1, "down")
    assert abs(tc - (30.0 + np.log(19.0))) < 0.05  # 2 / (1 + e^x) = 0.1 at x = ln 19
    assert crossing_time(t, za, 0.1, "up") == pytest.approx(0.75, abs=0.3)  # the jump from 0 to 2
    assert crossing_time(t, za, 0.1, "up", after=5.0) is None
    assert crossing_time(t, za, 3.0, "down") is None
    assert crossing_time(t[:1], za[:1], 0.1) is None


# ----- claims on synthetic outcome rows -----------------------------------------------------------

CASE = Case(R1=0.1, T0=0.2, n_chord=8, n_span=8, t_end=100.0)


def checks(expect, case=CASE):
    (claim,) = parse_claims(
        "scene 'x': points[0]", {"id": "c", "figure": "5", "quote": "q", "expect": expect}, case
    )
    return claim["checks"]


OK_ROW = {
    "status": "ok",
    "stability": "unstable",
    "instability": "divergence",
    "long_time": "periodic",
    "symmetry": "asymmetric",
    "sidedness": "one_sided_down",
    "waves": "travelling",
    "z_center_mean": -0.45,
    "frequency": 0.12,
    "wave_nodes": 3,
}


@pytest.mark.parametrize(
    "expect, verdict, measured",
    [
        ({"stability": "unstable"}, "agree", "unstable"),
        ({"stability": "stable"}, "disagree", "unstable"),
        ({"long_time": ["periodic", "nonperiodic"]}, "agree", "periodic"),
        ({"sidedness": "up_down"}, "disagree", "one_sided_down"),
        ({"sidedness": ["one_sided_up", "one_sided_down"]}, "agree", "one_sided_down"),
        ({"z_center_mean": {"min": 0.4, "max": 0.6, "abs": True}}, "agree", "-0.45"),
        ({"z_center_mean": {"min": 0.4, "max": 0.6}}, "disagree", "-0.45"),
        ({"frequency": {"value": 0.1, "tol": 0.03}}, "agree", "0.12"),
        ({"wave_nodes": {"value": 3, "tol": 0}}, "agree", "3"),
        ({"growth_rate": {"min": 0.0}}, "disagree", "none"),  # not in the row: measured none
        ({"wave_direction": "inward"}, "disagree", "none (long_time periodic)"),
        ({"instability": "divergence"}, "agree", "divergence"),
    ],
)
def test_claim_checks_agree_and_disagree(expect, verdict, measured):
    (ch,) = checks(expect)
    res = evaluate(ch, OK_ROW)
    assert (res["verdict"], res["measured"]) == (verdict, measured)


def test_empty_class_names_why():
    (ch,) = checks({"instability": "divergence"})
    res = evaluate(ch, {"status": "ok", "stability": "stable", "long_time": "flat"})
    assert res == {"measured": "none (stability stable)", "verdict": "disagree", "value": None}
    (ch,) = checks({"symmetry": "symmetric"})
    assert evaluate(ch, {"status": "ok", "long_time": "flat"})["measured"] == "none (long_time flat)"


@pytest.mark.parametrize(
    "row",
    [
        None,
        {"status": "compressed", "t_reached": 4.3, "stability": "unstable"},
        {"status": "not_converged"},
        {"status": "error"},
    ],
)
def test_claims_of_failed_or_missing_runs_are_not_computed(row):
    for ch in checks({"stability": "unstable", "shape": "single_hump"}):
        assert evaluate(ch, row)["verdict"] == "not computed"


def test_expected_text_is_readable():
    from solver.study.paper_check import expected_text

    texts = [
        expected_text(c)
        for c in checks(
            {
                "long_time": ["steady", "periodic"],
                "z_center_mean": {"min": 0.4, "max": 0.6, "abs": True},
                "shape": {"is": "two_bumps", "at": 50},
                "growth_rate": {"min": 0},
                "wave_nodes": {"value": 3, "tol": 0},
                "switch_time": {"series": "z_asymm", "level": 0.1, "direction": "down", "max": 45},
            }
        )
    ]
    assert texts == [
        "steady | periodic",
        "|value| [0.4, 0.6]",
        "two_bumps (span, t = 50)",
        ">= 0",
        "= 3",
        "first z_asymm < 0.1 at t <= 45",
    ]


# ----- claims on synthetic stores ----------------------------------------------------------------


def hump_then_switch(t, a1, a2, chi=1.0, t_switch=30.0):
    """Antisymmetric two bumps along the span, switching to a symmetric single hump at t_switch."""
    s = 1.0 / (1.0 + np.exp(-(t - t_switch)))
    return (
        0.3
        * np.cos(0.5 * np.pi * a1)
        * ((1 - s) * np.sin(np.pi * a2 / chi) + s * np.cos(0.5 * np.pi * a2 / chi))
    )


def scene_spec(points, name="pc"):
    cfg = {"scenes": {name: {"kind": "paper_check", "points": points}}}
    return Sweep(cfg).scenes[name].spec()


def test_check_scene_on_synthetic_stores(tmp_path):
    claim = {
        "id": "sw",
        "figure": "2",
        "panel": "(a)",
        "quote": "switches near t = 29",
        "expect": {
            "switch_time": {"series": "z_asymm", "level": 0.1, "direction": "down", "min": 23, "max": 35},
            "shape": {"is": "single_hump", "at": "last"},
        },
    }
    early = {
        "id": "early",
        "figure": "2",
        "quote": "two bumps first",
        "expect": {
            "shape": {"is": "two_bumps", "at": 10.0},
            "symmetry": "symmetric",
            "switch_time": {"series": "z_asymm", "level": 0.1, "direction": "down", "max": 20},
        },
    }
    spec = scene_spec(
        [
            {"R1": 0.1, "T0": 0.2, "n_chord": 6, "n_span": 8, "t_end": 60.0, "claim": [claim, early]},
            {
                "R1": 0.1,
                "T0": 0.3,
                "n_chord": 6,
                "n_span": 8,
                "t_end": 60.0,
                "claim": {"id": "failed", "figure": "5", "quote": "q", "expect": {"symmetry": "symmetric"}},
            },
            {
                "R1": 0.1,
                "T0": 0.4,
                "n_chord": 6,
                "n_span": 8,
                "t_end": 60.0,
                "claim": {"id": "missing", "figure": "5", "quote": "q", "expect": {"stability": "stable"}},
            },
        ]
    )
    (rid0, _), (rid1, _), (rid2, _) = spec["runs"]
    case0 = Case.from_dict({"R1": 0.1, "T0": 0.2, "n_chord": 6, "n_span": 8, "t_end": 60.0})
    ds = synthetic_dataset(case0, hump_then_switch)
    store = tmp_path / f"{rid0}.zarr"
    ds.to_zarr(store)
    table = pd.DataFrame(
        [
            {"run_id": rid0, "status": "ok", "symmetry": "symmetric", "t_reached": 60.0},
            {"run_id": rid1, "status": "compressed", "t_reached": 4.3, "reason": "tension -0.4 at t = 4.3"},
        ]
    )
    rows = pd.DataFrame(check_scene(spec, table, lambda r: str(tmp_path / f"{r}.zarr")))
    assert list(rows.columns) == TABLE_COLUMNS
    got = {(r.claim_id, r.quantity): (r.verdict, r.measured) for r in rows.itertuples()}
    v, m = got[("sw", "switch_time")]
    tc = crossing_time(ds["t"].values, ds["z_asymm"].values, 0.1, "down")
    assert 30.0 < tc < 35.0 and v == "agree" and m == f"t = {tc:.4g}"
    assert got[("sw", "shape")] == ("agree", "single_hump (t = 60, extrema +)")
    assert got[("early", "shape")][0] == "agree" and "two_bumps (t = 10" in got[("early", "shape")][1]
    assert got[("early", "symmetry")] == ("agree", "symmetric")
    assert got[("early", "switch_time")][0] == "disagree"
    assert got[("failed", "symmetry")] == ("not computed", "")
    assert got[("missing", "stability")] == ("not computed", "")
    failed = rows[rows.claim_id == "failed"].iloc[0]
    assert failed.status == "compressed" and "run compressed at t = 4.3" in failed.note
    assert rows[rows.claim_id == "missing"].iloc[0].status == "missing"
    assert set(rows.resolution) == {"6 x 8, dt = 0.05"} and set(rows.t_end) == {60.0}
    # the whole table from CSV paths, as the workflow calls it
    (tmp_path / "pc.csv").write_text(table.to_csv(index=False))
    df = paper_check_table([spec], {"pc": str(tmp_path / "pc.csv")}, lambda r: str(tmp_path / f"{r}.zarr"))
    assert len(df) == len(rows) and list(df.verdict) == list(rows.verdict)


def test_shape_sections_of_a_store(tmp_path):
    case = Case(R1=0.1, T0=0.2, n_chord=8, n_span=10, t_end=20.0)

    def z(t, a1, a2):  # chordwise +-+ (three extrema), spanwise single hump, steady
        chord = (
            0.2 * np.exp(-(((a1 + 0.6) / 0.15) ** 2))
            - 0.2 * np.exp(-(((a1 + 0.2) / 0.15) ** 2))
            + np.exp(-(((a1 - 0.5) / 0.2) ** 2))
        )
        return 0.1 * chord * np.cos(0.5 * np.pi * a2) + 0 * t

    ds = synthetic_dataset(case, z)
    row = {"status": "ok"}
    for section, shape in (
        ("midspan", "three_extrema"),
        ("span", "single_hump"),
        ("midchord", "single_hump"),
    ):
        for at in ("mean", "last", 10.0):
            (ch,) = checks({"shape": {"is": shape, "section": section, "at": at}}, case)
            assert evaluate(ch, row, ds)["verdict"] == "agree", (section, at)


# ----- the cell's attractors (issue 37) ----------------------------------------------------------


def cell_of(**kw):
    """The cell key of a case at the attractor tests' resolution (6 x 8, R1 = 0.1)."""
    return cell_key(Case.from_dict({"R1": 0.1, "n_chord": 6, "n_span": 8, **kw}))


def att_row(key, attractor, long_time, symmetry=None, sidedness=None, scene="census", **kw):
    """A synthetic row of results/tables/attractors.csv (the columns the paper check reads)."""
    row = {
        "scene": scene,
        "cell_id": "0" * 16,
        "cell_key": key,
        "attractor": attractor,
        "long_time": long_time,
        "symmetry": symmetry,
        "sidedness": sidedness,
        "z_center_mean": None,
        "z_center_amp": None,
        "amplitude": None,
        "frequency": None,
        "z_asymm": None,
        "n_runs": 1,
        "stability": None,
    }
    row.update(kw)
    return row


def test_cell_key_is_the_case_without_its_start_and_run_length():
    base = Case(R1=0.1, T0=0.2, n_chord=6, n_span=8)
    same = [
        base.replace(ic="symmetric", sigma=1e-5),
        base.replace(ic="flat", perturbation_seed=2, perturbation_amplitude=1e-2),
        base.replace(asymmetry_seed=-1e-3, t_end=300.0, stop="settled", output_every=5),
        base.replace(T0=None, T0c=0.2, T0s=0.2),  # the isotropic pretension is the pair (T0, T0)
    ]
    other = [
        base.replace(T0=0.3),
        base.replace(n_chord=8),
        base.replace(dt=0.025),
        base.replace(panel_scheme="cubic_te"),
        base.replace(bc="FRFR"),
        base.replace(nu=0.5),
        base.replace(chi=2.0),
        base.replace(T0=None, T0c=0.2, T0s=0.3),
    ]
    assert {cell_key(c) for c in same} == {cell_key(base)}
    assert len({cell_key(c) for c in [base, *other]}) == 1 + len(other)
    assert not set(CELL_KEY_EXCLUDED) & {
        "bc",
        "R1",
        "T0",
        "nu",
        "chi",
        "n_chord",
        "n_span",
        "dt",
        "panel_scheme",
    }
    # a claim's entry carries its cell's key
    spec = scene_spec(
        [{"R1": 0.1, "T0": 0.2, "n_chord": 6, "n_span": 8, "ic": "symmetric", "claim": CLAIM_SYM}]
    )
    assert spec["claims"][0]["cell_key"] == cell_key(base)


CLAIM_SYM = {"id": "sym", "figure": "2", "quote": "q", "expect": {"symmetry": "symmetric"}}


def test_satisfying_attractors_maps_the_features_and_needs_every_check():
    key = cell_of(T0=0.2)
    rows = [
        att_row(
            key, "A1", "periodic", "asymmetric", "up_down", frequency=0.12, z_asymm=0.8, z_center_mean=0.01
        ),
        att_row(key, "A2", "steady", "symmetric", "one_sided_down", z_center_mean=-0.45, z_asymm=0.001),
        att_row(
            key, "A3", "steady", "symmetric", "one_sided_up", z_center_mean=0.45, n_runs=0, stability="stable"
        ),
        # not attractors: an unstable steady state, a Newton state of untested stability, the unresolved starts
        att_row(
            key,
            "U1",
            "steady",
            "symmetric",
            "one_sided_up",
            z_center_mean=0.2,
            n_runs=0,
            stability="unstable",
        ),
        att_row(
            key,
            "A4",
            "steady",
            "symmetric",
            "one_sided_up",
            z_center_mean=0.3,
            n_runs=0,
            stability="untested",
        ),
        att_row(key, "unresolved", "growing", n_runs=2),
    ]
    assert [is_attractor(r) for r in rows] == [True, True, True, False, False, False]
    assert attractor_outcome(rows[0])["z_asymm_late"] == 0.8  # the table's z_asymm
    assert satisfying_attractors(checks({"long_time": "steady"}), rows) == ["A2", "A3"]
    assert satisfying_attractors(checks({"z_center_mean": {"min": 0.4, "abs": True}}), rows) == ["A2", "A3"]
    assert satisfying_attractors(checks({"z_center_mean": {"min": 0.1}}), rows) == ["A3"]
    assert satisfying_attractors(checks({"z_asymm_late": {"min": 0.1}}), rows) == ["A1"]
    assert satisfying_attractors(checks({"frequency": {"value": 0.1, "tol": 0.03}}), rows) == ["A1"]
    # the paper's state is the conjunction: up-down and symmetric is none of them
    assert satisfying_attractors(checks({"sidedness": "up_down", "symmetry": "symmetric"}), rows) == []
    assert satisfying_attractors(checks({"sidedness": "up_down"}), rows) == ["A1"]
    (one,) = checks({"symmetry": "asymmetric"})
    assert satisfying_attractors(one, rows) == ["A1"]  # one check
    for quantity in ("stability", "waves", "period", "shape", "switch_time"):
        assert quantity not in ATTRACTOR_FEATURES
    (shape,) = checks({"shape": "single_hump"})
    assert not on_attractors(shape)
    with pytest.raises(ValueError, match="judged on the run only"):
        satisfying_attractors(shape, rows)


def two_bumps(t, a1, a2, chi=1.0):
    """An antisymmetric two-bump shape along the span (steady after t ~ 5)."""
    return 0.3 * (1 - np.exp(-t)) * np.cos(0.5 * np.pi * a1) * np.sin(np.pi * a2 / chi)


def test_verdicts_from_the_attractors_of_the_cell(tmp_path):
    """The three verdicts of a large-amplitude claim, a cell without a census, a census without
    an attractor, and a store-based check judged on the run only."""
    pt = {"R1": 0.1, "n_chord": 6, "n_span": 8, "t_end": 60.0}
    spec = scene_spec(
        [
            # the run shows the paper's state: agree
            {
                **pt,
                "T0": 0.2,
                "claim": {
                    "id": "same",
                    "figure": "2",
                    "quote": "q",
                    "expect": {"long_time": "steady", "symmetry": "asymmetric"},
                },
            },
            # the run swings; the census has the paper's steady symmetric hump (Newton, stable): coexisting
            {
                **pt,
                "T0": 0.3,
                "ic": "symmetric",
                "claim": {
                    "id": "hump",
                    "figure": "2",
                    "quote": "q",
                    "expect": {
                        "long_time": "steady",
                        "symmetry": "symmetric",
                        "shape": "single_hump",
                        "stability": "stable",
                    },
                },
            },
            # no attractor of the cell is up-down and asymmetric: no such attractor
            {
                **pt,
                "T0": 0.4,
                "claim": {
                    "id": "updown",
                    "figure": "5",
                    "quote": "q",
                    "expect": {"sidedness": "up_down", "symmetry": "asymmetric"},
                },
            },
            # the census is at another resolution: no census of this cell
            {
                **pt,
                "T0": 0.5,
                "claim": {"id": "nocensus", "figure": "9", "quote": "q", "expect": {"long_time": "periodic"}},
            },
            # every start of the census unresolved
            {
                **pt,
                "T0": 0.6,
                "claim": {
                    "id": "unsettled",
                    "figure": "9",
                    "quote": "q",
                    "expect": {"long_time": "periodic"},
                },
            },
        ]
    )
    ids = [rid for rid, _ in spec["runs"]]
    ok = {"status": "ok", "t_reached": 60.0, "stability": "unstable"}
    table = pd.DataFrame(
        [
            {
                **ok,
                "run_id": ids[0],
                "long_time": "steady",
                "symmetry": "asymmetric",
                "sidedness": "one_sided_up",
            },
            {
                **ok,
                "run_id": ids[1],
                "long_time": "periodic",
                "symmetry": "asymmetric",
                "sidedness": "up_down",
            },
            {
                **ok,
                "run_id": ids[2],
                "long_time": "steady",
                "symmetry": "asymmetric",
                "sidedness": "one_sided_down",
            },
            {
                **ok,
                "run_id": ids[3],
                "long_time": "steady",
                "symmetry": "symmetric",
                "sidedness": "one_sided_up",
            },
            {
                **ok,
                "run_id": ids[4],
                "long_time": "steady",
                "symmetry": "symmetric",
                "sidedness": "one_sided_up",
            },
        ]
    )
    case1 = Case.from_dict({**pt, "T0": 0.3, "ic": "symmetric"})
    store = tmp_path / f"{ids[1]}.zarr"
    synthetic_dataset(case1, two_bumps).to_zarr(store)
    k2, k3, k4, k6 = (cell_of(T0=t) for t in (0.2, 0.3, 0.4, 0.6))
    census = pd.DataFrame(
        [
            att_row(k2, "A1", "steady", "asymmetric", "one_sided_up"),
            att_row(k3, "A1", "periodic", "asymmetric", "up_down", n_runs=5),
            att_row(k3, "A2", "steady", "symmetric", "one_sided_up", n_runs=0, stability="stable"),
            att_row(k4, "A1", "steady", "asymmetric", "one_sided_down", n_runs=3),
            att_row(k4, "A2", "periodic", "symmetric", "up_down", n_runs=3),
            att_row(k4, "U1", "steady", "asymmetric", "up_down", n_runs=0, stability="unstable"),
            att_row(
                cell_key(Case(R1=0.1, T0=0.5, n_chord=8, n_span=8)), "A1", "periodic", "symmetric", "up_down"
            ),
            att_row(k6, "unresolved", "growing", n_runs=6),
        ]
    )
    path = tmp_path / "attractors.csv"
    census.to_csv(path, index=False)
    df = paper_check_table([spec], {"pc": table}, lambda r: str(tmp_path / f"{r}.zarr"), attractors=str(path))
    assert list(df.columns) == table_columns(census=True)
    assert list(df.columns[7:10]) == ["verdict", "census", "attractor"]
    got = {
        (r.claim_id, r.quantity): (r.verdict, r.census, r.attractor if isinstance(r.attractor, str) else None)
        for r in df.itertuples()
    }
    assert got == {
        ("same", "long_time"): ("agree", True, None),
        ("same", "symmetry"): ("agree", True, None),
        ("hump", "long_time"): ("agree: coexisting attractor", True, "A2"),
        ("hump", "symmetry"): ("agree: coexisting attractor", True, "A2"),
        ("hump", "shape"): ("disagree", True, None),  # needs the store: judged on the run only
        ("hump", "stability"): ("disagree", True, None),  # the growth phase: the run only
        ("updown", "sidedness"): ("disagree: no such attractor", True, None),
        ("updown", "symmetry"): ("agree", True, None),
        ("nocensus", "long_time"): ("disagree", False, None),
        ("unsettled", "long_time"): ("disagree", True, None),
    }
    shape = df[(df.claim_id == "hump") & (df.quantity == "shape")].iloc[0]
    assert shape.measured.startswith("two_bumps")
    note = df[df.claim_id == "unsettled"].iloc[0].note
    assert "census of this cell has no attractor" in note
    counts = verdict_counts(df)
    assert list(counts) == list(VERDICTS)
    assert counts == {
        "agree": 3,
        "agree: coexisting attractor": 2,
        "disagree": 4,
        "disagree: no such attractor": 1,
        "not computed": 0,
    }
    # a cell with censuses in two scenes: the ids say which
    census2 = pd.concat(
        [census, pd.DataFrame([att_row(k3, "A1", "steady", "symmetric", "one_sided_up", scene="fine")])]
    )
    df2 = paper_check_table([spec], {"pc": table}, None, attractors=census2)
    hump = df2[(df2.claim_id == "hump") & (df2.quantity == "long_time")].iloc[0]
    assert (hump.verdict, hump.attractor) == ("agree: coexisting attractor", "census:A2;fine:A1")
    # a table from before cell_key
    with pytest.raises(ValueError, match="cell_key"):
        paper_check_table([spec], {"pc": table}, None, attractors=census.drop(columns="cell_key"))


def test_table_unchanged_without_attractors(tmp_path):
    """Without an attractors table the paper check is the run-only table (the default pipeline,
    which has no census); with a census of other cells only the two columns are added."""
    spec = scene_spec(
        [
            {
                "R1": 0.1,
                "T0": 0.2,
                "n_chord": 6,
                "n_span": 8,
                "claim": {
                    "id": "a",
                    "figure": "2",
                    "quote": "q",
                    "expect": {"long_time": "steady", "symmetry": "symmetric"},
                },
            },
            {
                "R1": 0.1,
                "T0": 0.3,
                "n_chord": 6,
                "n_span": 8,
                "claim": {"id": "b", "figure": "2", "quote": "q", "expect": {"stability": "stable"}},
            },
        ]
    )
    ids = [rid for rid, _ in spec["runs"]]
    table = pd.DataFrame(
        [
            {
                "run_id": ids[0],
                "status": "ok",
                "long_time": "periodic",
                "symmetry": "symmetric",
                "t_reached": 100.0,
            }
        ]
    )
    plain = paper_check_table([spec], {"pc": table}, None)
    assert list(plain.columns) == TABLE_COLUMNS
    assert list(plain.verdict) == ["disagree", "agree", "not computed"]
    other = pd.DataFrame([att_row(cell_of(T0=0.9), "A1", "steady", "symmetric", "one_sided_up")])
    with_census = paper_check_table([spec], {"pc": table}, None, attractors=other)
    assert list(with_census.columns) == table_columns(census=True)
    assert not with_census.census.any() and with_census.attractor.isna().all()
    pd.testing.assert_frame_equal(with_census[TABLE_COLUMNS], plain)
    assert plain.to_csv(index=False) == with_census[TABLE_COLUMNS].to_csv(index=False)
    empty = paper_check_table([spec], {"pc": table}, None, attractors=other.iloc[:0])
    assert list(empty.columns) == table_columns(census=True)
    assert verdict_counts(plain) == {
        "agree": 1,
        "agree: coexisting attractor": 0,
        "disagree": 1,
        "disagree: no such attractor": 0,
        "not computed": 1,
    }


def test_docs_generator_counts_the_verdicts_of_the_csv():
    """docs/_ext/paper_check_table.py (the page docs/paper.md) counts every verdict of
    solver.study.paper_check, the attractor verdicts where the snapshot has a census."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("pct", ROOT / "docs" / "_ext" / "paper_check_table.py")
    pct = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pct)
    assert pct.VERDICTS == VERDICTS
    plain = [{"verdict": "agree"}, {"verdict": "disagree"}]
    assert pct.shown_verdicts(plain) == ("agree", "disagree", "not computed")
    rows = [
        {"verdict": "agree", "census": "True", "attractor": ""},
        {"verdict": "agree: coexisting attractor", "census": "True", "attractor": "A2"},
        {"verdict": "disagree", "census": "False", "attractor": ""},
        {"verdict": "disagree: no such attractor", "census": "True", "attractor": ""},
    ]
    assert pct.shown_verdicts(rows) == VERDICTS
    assert pct.counts(rows) == {v: (0 if v == "not computed" else 1) for v in VERDICTS}
    assert [pct.verdict_text(r) for r in rows] == [
        "agree",
        "agree: coexisting attractor (A2)",
        "disagree (no census)",
        "disagree: no such attractor",
    ]


def test_docs_generator_snapshots_and_shows_the_attractor_sets(tmp_path):
    """The refresh copies results/tables/attractor_sets.csv beside the paper check (and removes a
    stale copy when the run has none); the page shows the cells with more than one lattice."""
    import importlib.util

    import pandas as pd
    from test_attractor_sets import HUMP_UP, SWING, rows

    from solver.study.attractor_sets import attractor_sets

    spec = importlib.util.spec_from_file_location("pct", ROOT / "docs" / "_ext" / "paper_check_table.py")
    pct = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pct)
    tables = tmp_path / "results" / "tables"
    tables.mkdir(parents=True)
    pd.DataFrame([{"run_id": "r1", "scene": "pc", "verdict": "agree"}]).to_csv(
        tables / "paper_check.csv", index=False
    )
    pd.DataFrame([{"run_id": "r1", "solver_version": "9.9"}]).to_csv(tables / "outcomes.csv", index=False)
    sets = attractor_sets(
        pd.DataFrame(
            rows("s1", "c1", ("split_ring", 20, 40), [SWING])
            + rows("s2", "c2", ("cubic_te", 20, 40), [HUMP_UP])
            + rows("s1", "c3", ("split_ring", 20, 40), [HUMP_UP], key="k2")
        )
    )
    sets.to_csv(tables / "attractor_sets.csv", index=False)
    data = tmp_path / "data"
    meta = pct.refresh(tmp_path / "results", "config/pc.yaml", "snakemake", data=data)
    assert meta["attractor_sets"] and (data / "attractor_sets.csv").exists()
    n, same, body = pct.lattice_rows(pct.read_rows(data / "attractor_sets.csv"))
    assert (n, same) == (1, 0) and [b[1] for b in body] == ["cubic_te 20 x 40", "split_ring 20 x 40"]
    assert {b[4] for b in body} == {"no"} and body[0][3].startswith("steady one_sided symmetric (1.00")
    (tables / "attractor_sets.csv").unlink()
    assert not pct.refresh(tmp_path / "results", "config/pc.yaml", "snakemake", data=data)["attractor_sets"]
    assert not (data / "attractor_sets.csv").exists()


# ----- config validation -------------------------------------------------------------------------

GOOD_CLAIM = {
    "id": "fig05-a",
    "figure": "5",
    "panel": "(a)",
    "quote": "up-down oscillation",
    "expect": {"sidedness": "up_down", "symmetry": "symmetric"},
}


def pc_config(**point_changes):
    point = {"R1": 0.1, "T0": 0.2, "claim": copy.deepcopy(GOOD_CLAIM)}
    point.update(point_changes)
    return {
        "defaults": {"n_chord": 4, "n_span": 4, "t_end": 60.0},
        "scenes": {"pc": {"kind": "paper_check", "fixed": {"bc": "FFFF"}, "points": [point]}},
    }


def with_claim(**changes):
    claim = copy.deepcopy(GOOD_CLAIM)
    for k, v in changes.items():
        if v is None:
            claim.pop(k)
        else:
            claim[k] = v
    return pc_config(claim=claim)


BAD = [
    pytest.param(pc_config(claim=None) | {}, ["scene 'pc'", "points[0]"], id="null-claim"),
    pytest.param(
        with_claim(quote=None), ["scene 'pc': points[0]: claim", "'quote' is required"], id="no-quote"
    ),
    pytest.param(
        with_claim(expect={"symetry": "symmetric"}),
        ["scene 'pc': points[0]: claim.expect", "unknown quantity 'symetry'", "did you mean 'symmetry'"],
        id="quantity-typo",
    ),
    pytest.param(
        with_claim(expect={"sidedness": "updown"}),
        ["points[0]: claim.expect.sidedness", "'updown' is not allowed", "up_down"],
        id="bad-class",
    ),
    pytest.param(
        with_claim(expect={"frequency": {"min": 2, "max": 1}}),
        ["claim.expect.frequency", "min = 2 > max = 1"],
        id="empty-window",
    ),
    pytest.param(
        with_claim(expect={"frequency": 0.1}),
        ["claim.expect.frequency", "{min: a, max: b}"],
        id="numeric-not-window",
    ),
    pytest.param(
        with_claim(expect={"shape": {"is": "hump"}}),
        ["claim.expect.shape.is", "'hump' is not allowed", "single_hump"],
        id="bad-shape",
    ),
    pytest.param(
        with_claim(expect={"shape": {"is": "single_hump", "at": 80.0}}),
        ["claim.expect.shape.at = 80.0 is after the point's t_end = 60"],
        id="shape-after-t_end",
    ),
    pytest.param(
        with_claim(expect={"switch_time": {"series": "z_asymm", "level": 0.1, "max": 45}}),
        ["claim.expect.switch_time", "'direction' is required"],
        id="switch-no-direction",
    ),
    pytest.param(
        with_claim(expect={"switch_time": {"series": "zasym", "level": 0.1, "direction": "down"}}),
        ["claim.expect.switch_time.series = 'zasym'", "z_asymm"],
        id="switch-bad-series",
    ),
    pytest.param(with_claim(id="has space"), ["claim.id = 'has space' is invalid"], id="bad-id"),
    pytest.param(
        with_claim(fig="5"),
        ["points[0]: claim: unknown key 'fig'", "did you mean 'figure'"],
        id="claim-key-typo",
    ),
    pytest.param(with_claim(expect={}), ["claim.expect must be a non-empty mapping"], id="empty-expect"),
]


@pytest.mark.parametrize("cfg, fragments", BAD)
def test_malformed_claims_name_scene_point_and_key(cfg, fragments):
    with pytest.raises(ConfigError) as err:
        Sweep(cfg)
    for f in fragments:
        assert f in str(err.value), (f, str(err.value))


def test_scene_level_errors():
    cfg = pc_config()
    del cfg["scenes"]["pc"]["points"][0]["claim"]
    with pytest.raises(ConfigError, match=r"scene 'pc': points\[0\]: 'claim' is required"):
        Sweep(cfg)
    cfg = pc_config()
    cfg["scenes"]["pc"]["axes"] = {"T0": [0.2, 0.3]}
    with pytest.raises(ConfigError, match="kind 'paper_check' takes no 'axes'"):
        Sweep(cfg)
    cfg = pc_config()
    del cfg["scenes"]["pc"]["points"]
    with pytest.raises(ConfigError, match="kind 'paper_check' needs 'points'"):
        Sweep(cfg)
    cfg = pc_config()
    cfg["scenes"]["d"] = {"kind": "detail", "points": [{"R1": 0.1, "T0": 0.2, "claim": GOOD_CLAIM}]}
    with pytest.raises(
        ConfigError, match=r"scene 'd': points\[0\]: 'claim' is allowed only in scenes of kind 'paper_check'"
    ):
        Sweep(cfg)
    cfg = pc_config()
    cfg["scenes"]["pc2"] = copy.deepcopy(cfg["scenes"]["pc"])
    cfg["scenes"]["pc2"]["points"][0]["T0"] = 0.3
    with pytest.raises(
        ConfigError, match=r"scene 'pc2': points\[0\]: claim id 'fig05-a' is used twice \(first in scene 'pc'"
    ):
        Sweep(cfg)
    cfg = pc_config()
    cfg["scenes"]["pc"]["points"].append(copy.deepcopy(cfg["scenes"]["pc"]["points"][0]))
    cfg["scenes"]["pc"]["points"][1]["claim"]["id"] = "other"
    with pytest.raises(ConfigError, match="appears twice.*a list under 'claim'"):
        Sweep(cfg)
    cfg = {
        "scenes": {
            "paper_check": {"kind": "paper_check", "points": [{"R1": 0.1, "T0": 0.2, "claim": GOOD_CLAIM}]}
        }
    }
    with pytest.raises(ConfigError, match="reserved"):
        Sweep(cfg)


def schema_validate(cfg):
    from snakemake.utils import validate

    validate(copy.deepcopy(cfg), str(SCHEMA))


def test_schema_accepts_claims_and_rejects_malformed_ones():
    schema_validate(pc_config())
    cfg = pc_config()
    cfg["scenes"]["pc"]["points"][0]["claim"] = [GOOD_CLAIM, {**GOOD_CLAIM, "id": "b"}]
    schema_validate(cfg)
    for bad in (
        with_claim(quote=None),
        with_claim(expect={"symetry": "x"}),
        with_claim(fig="5"),
        pc_config(R_1=0.3),
    ):
        with pytest.raises(WorkflowError):
            schema_validate(bad)
    cfg = pc_config()
    cfg["scenes"]["pc"]["axes"] = {"T0": [0.2]}
    with pytest.raises(WorkflowError):
        schema_validate(cfg)
    cfg = pc_config()
    cfg["scenes"]["d"] = {"kind": "detail", "points": [{"R1": 0.1, "T0": 0.2, "claim": GOOD_CLAIM}]}
    with pytest.raises(WorkflowError):
        schema_validate(cfg)
    schema = yaml.safe_load(open(SCHEMA))
    from solver.study.paper_check import QUANTITIES
    from solver.study.scenes import CASE_FIELDS

    assert set(schema["$defs"]["paper_point"]["properties"]) == set(CASE_FIELDS) | {"claim"}
    assert set(schema["$defs"]["claim"]["properties"]["expect"]["propertyNames"]["enum"]) == set(QUANTITIES)


# ----- the configs -------------------------------------------------------------------------------


def test_paper_check_config_covers_the_paper_and_states_its_cost():
    cfg = load_config(ROOT / "config" / "paper_check.yaml")
    schema_validate(cfg)
    sw = Sweep(cfg)
    assert {s.kind for s in sw.scenes.values()} == {"paper_check"}
    entries = [e for s in sw.scenes.values() for e in s.claims]
    claims = [(c, e["case"]) for e in entries for c in e["claims"]]
    assert len(claims) >= 25
    assert {k["bc"] for _, k in claims} == {"FFFF", "FRFR"}
    assert {k["nu"] for _, k in claims} == {0.0, 0.5}
    assert {k["chi"] for _, k in claims} == {1.0, 2.0, 4.0}
    assert {int(c["figure"]) for c, _ in claims} >= set(range(2, 17)) | {19, 20}
    for case in sw.runs.values():  # the paper's resolution
        assert (case.n_chord, case.n_span, case.dt, case.R3) == (20, 40, 0.05, 1.0)
        assert case.asymmetry_seed == 0.0  # studies/fig2-two-attractors/README.md: no seed
    for _, k in claims:  # small-amplitude claims from the appendix's start
        if k["stop"] == "growth_measured":
            assert k["ic"] == "symmetric" and k["sigma"] == 1e-5
    # the header's cost is the cost model's
    header = (ROOT / "config" / "paper_check.yaml").read_text().split("\n\n")[0]
    m = re.search(
        r"(\d+) runs, (\d+) CPU minutes \(([\d.]+) CPU hours\), about (\d+) minutes on 2 cores", header
    )
    assert m, header
    minutes = sum(estimate_runtime_minutes(c, sw.cost) for c in sw.runs.values())
    assert int(m.group(1)) == len(sw.runs)
    assert int(m.group(2)) == round(minutes) and int(m.group(4)) == round(minutes / 2)
    n = re.search(r"(\d+) claims, (\d+) checks", header)
    assert int(n.group(1)) == len(claims) and int(n.group(2)) == sum(len(c["checks"]) for c, _ in claims)


def test_reduced_subset_in_the_default_config_adds_no_runs():
    cfg = load_config(ROOT / "config" / "config.yaml")
    assert "paper_check_quick" in cfg["scenes"]  # part of the default
    schema_validate(cfg)
    sw = Sweep(copy.deepcopy(cfg))
    base_cfg = copy.deepcopy(cfg)
    del base_cfg["scenes"]["paper_check_quick"]
    base = Sweep(base_cfg)
    scene = sw.scenes["paper_check_quick"]
    assert 3 <= sum(len(e["claims"]) for e in scene.claims) <= 5
    assert set(sw.runs) == set(base.runs)  # every claim is about a run the default already makes


# ----- end to end with the synthetic simulator ---------------------------------------------------


E2E = {
    "simulator": "synthetic:synthetic_simulate",
    "on_error": "record",
    "defaults": {"n_chord": 4, "n_span": 4, "t_end": 60.0, "output_every": 2},
    "scenes": {
        "checks": {
            "kind": "paper_check",
            "description": "synthetic claims",
            "fixed": {"bc": "FFFF", "R1": 0.1},
            "points": [
                {
                    "T0": 0.2,
                    "claim": [
                        {
                            "id": "grows",
                            "figure": "5",
                            "panel": "(a)",
                            "quote": "grows and oscillates",
                            "expect": {
                                "stability": "unstable",
                                "long_time": "periodic",
                                "waves": "travelling",
                                "sidedness": "up_down",
                                "shape": "single_hump",
                            },
                        },
                        {
                            "id": "asym",
                            "figure": "9",
                            "quote": "asymmetry rises",
                            "expect": {
                                "switch_time": {
                                    "series": "z_asymm",
                                    "level": 0.01,
                                    "direction": "up",
                                    "min": 0.0,
                                    "max": 60.0,
                                }
                            },
                        },
                    ],
                },
                {
                    "T0": 0.5,
                    "claim": {
                        "id": "decays",
                        "figure": "19",
                        "quote": "stable",
                        "expect": {"stability": "stable", "instability": "divergence"},
                    },
                },
                {
                    "T0": 0.2,
                    "max_iter": 1,
                    "claim": {
                        "id": "fails",
                        "figure": "6",
                        "quote": "q",
                        "expect": {"long_time": "periodic"},
                    },
                },
                {
                    "T0": 0.2,
                    "max_iter": 2,
                    "claim": {
                        "id": "crashes",
                        "figure": "6",
                        "quote": "q",
                        "expect": {"stability": "unstable"},
                    },
                },
            ],
        },
    },
}


def test_synthetic_end_to_end_paper_check_table(tmp_path):
    from test_workflow import PROFILE, assert_not_blank, job_counts, snakemake

    (tmp_path / "results").mkdir()
    (tmp_path / "results/.jit_warmup").touch()  # the synthetic simulator needs no JIT
    t0 = time.perf_counter()
    snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "2", config=E2E)
    print(f"paper_check end to end: {time.perf_counter() - t0:.1f} s")
    df = pd.read_csv(tmp_path / "results/tables/paper_check.csv")
    assert list(df.columns) == TABLE_COLUMNS
    got = {(r.claim_id, r.quantity): r.verdict for r in df.itertuples()}
    assert got == {
        ("grows", "stability"): "agree",
        ("grows", "long_time"): "agree",
        ("grows", "waves"): "agree",
        ("grows", "sidedness"): "disagree",
        ("grows", "shape"): "agree",
        ("asym", "switch_time"): "agree",
        ("decays", "stability"): "agree",
        ("decays", "instability"): "disagree",
        ("fails", "long_time"): "not computed",
        ("crashes", "stability"): "not computed",
    }
    st = dict(zip(df.claim_id, df.status))
    assert st["fails"] == "not_converged" and st["crashes"] == "error" and st["grows"] == "ok"
    assert set(df.resolution) == {"4 x 4, dt = 0.05"} and set(df.scene) == {"checks"}
    assert_not_blank(tmp_path / "results/figures/checks.png")
    # a changed claim reruns the table and the figures (the runs index hashes every scene spec), no run
    cfg = copy.deepcopy(E2E)
    cfg["scenes"]["checks"]["points"][1]["claim"]["quote"] = "stable (changed)"
    counts = job_counts(snakemake(tmp_path, "-n", "--profile", str(PROFILE), config=cfg).stdout)
    assert counts.get("paper_check") == 1 and counts.get("figure", 0) >= 1
    assert "simulate" not in counts and "classify" not in counts


def test_paper_check_config_dag(tmp_path):
    """Dry run of config/paper_check.yaml: one run per point, one table, one figure per scene."""
    from test_workflow import job_counts, snakemake

    res = snakemake(
        tmp_path, "-n", "--quiet", "rules", "--configfile", str(ROOT / "config" / "paper_check.yaml")
    )
    counts = job_counts(res.stdout + res.stderr)
    sw = Sweep.from_config(ROOT / "config" / "paper_check.yaml")
    assert counts["simulate"] == counts["classify"] == len(sw.runs)
    assert counts["paper_check"] == 1 and counts["figure"] == counts["tabulate_scene"] == len(sw.scenes)


E2E_CENSUS = {
    "simulator": "synthetic_attractors:ensemble_simulate",
    "defaults": {"n_chord": 4, "n_span": 4, "t_end": 60.0, "output_every": 2},
    "scenes": {
        "census": {
            "kind": "attractors",
            "fixed": {"bc": "FFFF", "R1": 0.1},
            "points": [{"T0": 0.2}],
            "ensemble": {"perturbations": 1},
            "plot": {"engine": "synthetic_attractors"},
        },
        "checks": {
            "kind": "paper_check",
            "fixed": {"bc": "FFFF", "R1": 0.1},
            "points": [
                {
                    "T0": 0.2,
                    "ic": "symmetric",
                    "claim": [
                        {
                            "id": "hump",
                            "figure": "2",
                            "quote": "a steady symmetric hump",
                            "expect": {"long_time": "steady", "symmetry": "symmetric"},
                        },
                        {"id": "chaos", "figure": "5", "quote": "q", "expect": {"long_time": "nonperiodic"}},
                    ],
                },
                {
                    "T0": 0.5,
                    "claim": {
                        "id": "nocensus",
                        "figure": "9",
                        "quote": "q",
                        "expect": {"long_time": "periodic"},
                    },
                },
            ],
        },
    },
}


def test_synthetic_end_to_end_paper_check_reads_the_census(tmp_path):
    """Through Snakemake with the synthetic attractors simulator and stand-in engine: a config
    with an attractors scene builds results/tables/attractors.csv before the paper check, which
    then has the columns census and attractor and the attractor verdicts (the symmetric start
    swings up and down; the census has the steady humps)."""
    from test_workflow import PROFILE, assert_not_blank, snakemake

    snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "2", config=E2E_CENSUS)
    df = pd.read_csv(tmp_path / "results/tables/paper_check.csv")
    assert list(df.columns) == table_columns(census=True)
    got = {(r.claim_id, r.quantity): (r.verdict, r.census) for r in df.itertuples()}
    assert got == {
        ("hump", "long_time"): ("agree: coexisting attractor", True),
        ("hump", "symmetry"): ("agree", True),
        ("chaos", "long_time"): ("disagree: no such attractor", True),
        ("nocensus", "long_time"): ("disagree", False),
    }
    att = pd.read_csv(tmp_path / "results/tables/attractors.csv", dtype={"cell_key": str})
    hump = df[(df.claim_id == "hump") & (df.quantity == "long_time")].iloc[0]
    steady = att[(att.long_time == "steady") & att.attractor.str.startswith("A")]
    assert hump.attractor.split(";") == list(steady.attractor)
    assert_not_blank(tmp_path / "results/figures/checks.png")
