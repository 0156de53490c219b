"""One cell's set of attractors across lattices (solver.study.attractor_sets): the kinds, the
folding of up and down, what counts as an attractor, and the comparison by lattice_key."""

import pandas as pd
import pytest

from solver.case import Case
from solver.study.attractor_sets import SET_COLUMNS, attractor_kind, attractor_sets
from solver.study.attractors import cell_key, lattice_key


def rows(scene, cell_id, lattice, attractors, key="k1", n_starts=6):
    scheme, nc, ns = lattice
    base = {"scene": scene, "cell_id": cell_id, "bc": "FFFF", "R1": 0.3, "T0": 0.3, "T0c": None, "T0s": None}
    base.update(nu=0.0, chi=1.0, panel_scheme=scheme, n_chord=nc, n_span=ns, cell_key=f"{cell_id}-key")
    base.update(lattice_key=key, n_starts=n_starts)
    out = []
    for name, long_time, side, sym, n_runs, stability in attractors:
        out.append(
            {
                **base,
                "attractor": name,
                "long_time": long_time,
                "sidedness": side,
                "symmetry": sym,
                "z_center_mean": {"one_sided_up": 0.3, "one_sided_down": -0.3}.get(side, 0.0),
                "n_runs": n_runs,
                "basin_fraction": n_runs / n_starts,
                "stability": stability,
            }
        )
    return out


SWING = ("A1", "periodic", "up_down", "symmetric", 5, None)
SWING_ASYM = ("A2", "periodic", "up_down", "asymmetric", 1, None)
HUMP_UP = ("A1", "steady", "one_sided_up", "symmetric", 6, "stable")
HUMP_DOWN = ("A2", "steady", "one_sided_down", "symmetric", 0, "stable")
SADDLE = ("U1", "steady", "one_sided_up", "symmetric", 0, "unstable")


def test_kind_folds_up_and_down():
    assert attractor_kind(
        {"long_time": "steady", "sidedness": "one_sided_down", "symmetry": "symmetric"}
    ) == ("steady one_sided symmetric")
    assert attractor_kind({"long_time": "periodic", "sidedness": "up_down", "symmetry": "asymmetric"}) == (
        "periodic up_down asymmetric"
    )
    assert attractor_kind({"long_time": "steady", "sidedness": float("nan"), "symmetry": "symmetric"}) == (
        "steady symmetric"
    )


def test_two_lattices_with_different_sets_and_a_third_like_one_of_them():
    df = pd.DataFrame(
        rows("s1", "c1", ("split_ring", 20, 40), [SWING, SWING_ASYM, SADDLE])
        + rows("s2", "c2", ("cubic_te", 20, 40), [HUMP_UP, HUMP_DOWN])
        + rows("s3", "c3", ("split_ring", 28, 56), [SWING, SWING_ASYM])
        + rows("s1", "c4", ("split_ring", 20, 40), [HUMP_UP], key="k2")
    )
    out = attractor_sets(df)
    assert list(out.columns) == SET_COLUMNS
    by = {(r["lattice_key"], r["lattice"]): r for r in out.to_dict("records")}
    ring, cubic, fine = (
        by[("k1", "split_ring 20 x 40")],
        by[("k1", "cubic_te 20 x 40")],
        by[("k1", "split_ring 28 x 56")],
    )
    # the unstable steady state is no attractor; the mirror images are one kind
    assert ring["kinds"] == "periodic up_down asymmetric; periodic up_down symmetric" and ring["n_kinds"] == 2
    assert cubic["kinds"] == "steady one_sided symmetric" and cubic["n_kinds"] == 1
    assert cubic["attractors"] == "steady one_sided symmetric (1.00; stable; z_center +0.300, -0.300)"
    assert ring["same_set"] is False and ring["differs_from"] == "cubic_te 20 x 40"
    assert fine["same_set"] is False and fine["differs_from"] == "cubic_te 20 x 40"
    assert cubic["differs_from"] == "split_ring 20 x 40; split_ring 28 x 56"
    assert {r["n_lattices"] for r in (ring, cubic, fine)} == {3}
    lone = by[("k2", "split_ring 20 x 40")]
    assert lone["n_lattices"] == 1 and pd.isna(lone["same_set"]) and lone["differs_from"] == ""
    assert all(r["complete"] for r in out.to_dict("records"))


def test_same_sets_and_an_incomplete_census():
    unresolved = ("unresolved", "compressed", None, None, 1, None)
    df = pd.DataFrame(
        rows("s1", "c1", ("split_ring", 20, 40), [HUMP_UP])
        + rows(
            "s2",
            "c2",
            ("cubic_te", 20, 40),
            [("A1", "steady", "one_sided_down", "symmetric", 5, "stable"), unresolved],
        )
    )
    out = attractor_sets(df).set_index("lattice")
    assert out["same_set"].tolist() == [True, True]
    assert out.loc["cubic_te 20 x 40", "unresolved"] == pytest.approx(1 / 6)
    assert not out.loc["cubic_te 20 x 40", "complete"] and out.loc["split_ring 20 x 40", "complete"]


def test_an_old_table_and_an_empty_one():
    old = pd.DataFrame(rows("s1", "c1", ("split_ring", 20, 40), [HUMP_UP])).drop(columns="lattice_key")
    with pytest.raises(ValueError, match="no column lattice_key"):
        attractor_sets(old)
    assert list(attractor_sets(pd.DataFrame(columns=["scene", "cell_id"])).columns) == SET_COLUMNS


def test_lattice_key_ignores_the_lattice_and_the_start_only():
    case = Case(bc="FFFF", R1=0.3, T0=0.3, n_chord=6, n_span=8)
    same = [
        case.replace(panel_scheme="cubic_te"),
        case.replace(n_chord=10, n_span=12, chord_clustering=0.0),
        case.replace(ic="symmetric", t_end=300.0),
        case.replace(T0=None, T0c=0.3, T0s=0.3),
    ]
    assert {lattice_key(c) for c in same} == {lattice_key(case)}
    assert len({cell_key(c) for c in same[:2]} | {cell_key(case)}) == 3
    for other in (case.replace(dt=0.02), case.replace(nu=0.5), case.replace(R1=1.0)):
        assert lattice_key(other) != lattice_key(case)
