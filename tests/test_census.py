"""The census config of the paper check's disagreeing cells (solver.study.census, python -m solver
census): the right cells, each with its claim's cell key (so the paper check finds the census),
the issue's ensemble and run length, and clear errors."""

import pandas as pd
import pytest
import yaml

from solver.cli import main
from solver.study.attractors import cell_key
from solver.study.census import ENSEMBLE, SETTLE_TOL, T_MIN, census_config, disagreeing_cells
from solver.study.config_errors import ConfigError
from solver.study.scenes import Sweep

CLAIM = {"id": "c-sym", "figure": "5", "quote": "up-down", "expect": {"symmetry": "symmetric"}}
CLAIM_GROWTH = {"id": "c-grow", "figure": "19", "quote": "unstable", "expect": {"stability": "unstable"}}
CLAIM_LONG = {"id": "c-long", "figure": "9", "quote": "one-sided", "expect": {"sidedness": "one_sided_up"}}


def pc_config():
    return {
        "defaults": {"n_chord": 6, "n_span": 8, "t_end": 100.0},
        "scenes": {
            "pc": {
                "kind": "paper_check",
                "points": [
                    {"bc": "FFFF", "R1": 0.1, "T0": 0.2, "ic": "symmetric", "claim": CLAIM},
                    {"bc": "FFFF", "R1": 1.0, "T0": 0.5, "sigma": 1.0e-5, "claim": CLAIM_GROWTH},
                    {"bc": "FRFR", "nu": 0.5, "R1": 0.01, "T0": 0.3, "t_end": 500.0, "claim": CLAIM_LONG},
                ],
            }
        },
    }


def run_ids(cfg):
    return {c["id"]: e["run_id"] for e in Sweep(cfg).scenes["pc"].claims for c in e["claims"]}


def table(cfg, rows):
    ids = run_ids(cfg)
    base = {"expected": "x", "measured": "y", "status": "ok"}
    return pd.DataFrame([{**base, **r, "run_id": ids[r["claim_id"]]} for r in rows])


ROWS = [
    {"claim_id": "c-sym", "quantity": "symmetry", "verdict": "disagree"},
    {"claim_id": "c-grow", "quantity": "stability", "verdict": "disagree"},  # the growth phase: the run's
    {"claim_id": "c-long", "quantity": "sidedness", "verdict": "disagree"},
]


def test_the_census_holds_the_cells_that_disagree_on_an_attractor_feature():
    cfg = pc_config()
    sw = Sweep(cfg)
    cells = disagreeing_cells(table(cfg, ROWS), sw)
    assert [c["claims"] for c in cells] == [["c-sym"], ["c-long"]]
    out = census_config(table(cfg, ROWS), cfg)
    # c-long's skewed run goes to t = 500 >= T_MIN: the census's skewed start there is that run
    assert list(out["scenes"]) == ["census", "census_skewed"]
    for scene in out["scenes"].values():
        assert scene["kind"] == "attractors" and scene["fixed"] == {
            "stop": "settled",
            "settle_tol": SETTLE_TOL,
        }
    plain, reusing = out["scenes"]["census"], out["scenes"]["census_skewed"]
    assert plain["ensemble"] == ENSEMBLE and "variants" not in plain
    assert reusing["ensemble"] == {**ENSEMBLE, "ics": ["symmetric"]}
    assert reusing["variants"] == [{"ic": "skewed", "stop": "t_end"}]
    census = Sweep(out)
    runs = [r for sc in census.scenes.values() for r in sc.runs]
    # six starts per cell, each to t >= 300 or the claim's time, with the stop rule settled but
    # for the paper check's own run
    assert len(runs) == 2 * 6
    by_cell = {}
    for r in runs:
        by_cell.setdefault(cell_key(r.case), []).append(r)
    claims = {c["claims"][0]: sw.runs[run_ids(cfg)[c["claims"][0]]] for c in cells}
    for case in claims.values():
        starts = by_cell[cell_key(case)]  # the paper check finds the census by the claim's cell key
        assert len(starts) == 6
        assert {s.case.t_end for s in starts} == {max(T_MIN, case.t_end)}
        assert {s.case.ic for s in starts} == {"skewed", "symmetric", "flat"}
    assert {s.case.t_end for s in by_cell[cell_key(claims["c-long"])]} == {500.0}
    assert {(s.case.stop, s.case.settle_tol) for s in by_cell[cell_key(claims["c-sym"])]} == {
        ("settled", SETTLE_TOL)
    }
    long_starts = by_cell[cell_key(claims["c-long"])]
    shared = [s for s in long_starts if s.run_id in sw.runs]
    assert [s.run_id for s in shared] == [run_ids(cfg)["c-long"]]  # the claim's run itself
    assert {s.case.stop for s in long_starts if s not in shared} == {"settled"}
    # the points carry no start field, and all have the same keys
    points = [p for sc in out["scenes"].values() for p in sc["points"]]
    for p in points:
        assert not {"ic", "sigma", "asymmetry_seed", "perturbation_seed"} & set(p)
    assert len({tuple(sorted(p)) for p in points}) == 1
    # asked to run every start to t_end, the census takes the claim's run without a variant
    to_end = census_config(table(cfg, ROWS), cfg, stop="t_end")
    assert list(to_end["scenes"]) == ["census"]
    ids = {r.run_id for sc in Sweep(to_end).scenes.values() for r in sc.runs}
    assert run_ids(cfg)["c-long"] in ids
    assert to_end["scenes"]["census"]["fixed"] == {"stop": "t_end"}
    # another settle_tol gives the settled starts new ids and still reuses the claim's run
    other = census_config(table(cfg, ROWS), cfg, settle_tol=1e-3)
    assert other["scenes"]["census_skewed"]["fixed"]["settle_tol"] == 1e-3
    runs_other = {r.run_id for sc in Sweep(other).scenes.values() for r in sc.runs}
    assert run_ids(cfg)["c-long"] in runs_other
    assert len(runs_other & {r.run_id for r in runs}) == 1


def test_rows_that_agree_failed_or_have_a_census_ask_for_none():
    cfg = pc_config()
    rows = [
        {"claim_id": "c-sym", "quantity": "symmetry", "verdict": "agree"},
        {"claim_id": "c-long", "quantity": "sidedness", "verdict": "not computed", "status": "compressed"},
        {"claim_id": "c-grow", "quantity": "stability", "verdict": "disagree"},
    ]
    with pytest.raises(ConfigError, match="no census to take"):
        census_config(table(cfg, rows), cfg)
    with_census = table(cfg, ROWS).assign(census=[True, False, False])
    assert [c["claims"] for c in disagreeing_cells(with_census, Sweep(cfg))] == [["c-long"]]


def test_a_table_of_another_config_or_not_a_table_is_refused():
    cfg = pc_config()
    t = table(cfg, ROWS)
    t.loc[0, "run_id"] = "0123456789abcdef"
    with pytest.raises(
        ConfigError, match="run 0123456789abcdef of claim 'c-sym' is not a run of this config"
    ):
        census_config(t, cfg)
    with pytest.raises(ConfigError, match="not a paper-check table"):
        census_config(pd.DataFrame({"claim_id": ["a"]}), cfg)


def test_cli_writes_the_census_with_its_header(tmp_path, capsys):
    cfg = pc_config()
    (tmp_path / "pc.yaml").write_text(yaml.safe_dump(cfg))
    table(cfg, ROWS).to_csv(tmp_path / "pc.csv", index=False)
    out = tmp_path / "census.yaml"
    assert (
        main(["census", str(tmp_path / "pc.csv"), "--config", str(tmp_path / "pc.yaml"), "--out", str(out)])
        == 0
    )
    text = out.read_text()
    assert "python -m solver census" in text and "c-sym: symmetry expected x, measured y" in text
    assert "census: 1 cell, 6 runs" in text and "census_skewed: 1 cell, 6 runs" in text
    assert "1 of the runs are the paper check's own" in text
    assert {sc.kind for sc in Sweep(yaml.safe_load(text)).scenes.values()} == {"attractors"}
    assert main(["census", str(tmp_path / "pc.csv"), "--config", str(tmp_path / "missing.yaml")]) == 2
    assert "error:" in capsys.readouterr().err


def test_config_attractors_is_the_census_of_fig2s_claims_in_the_paper_check():
    # docs/user-guide/paper-checks.md: run beside config/paper_check.yaml, config/attractors.yaml
    # judges fig. 2's claims (matched by cell key, the paper's 20 x 40)
    from pathlib import Path

    from solver.study.scenes import load_config

    root = Path(__file__).resolve().parents[1]
    pc = Sweep(load_config(root / "config" / "paper_check.yaml"))
    census = Sweep(load_config(root / "config" / "attractors.yaml"))
    keys = {cell_key(r.case) for sc in census.scenes.values() for r in sc.runs}
    found = sorted(
        c["id"] for sc in pc.scenes.values() for e in sc.claims if e["cell_key"] in keys for c in e["claims"]
    )
    assert found == [
        "fig02a-hump",
        "fig02a-hump-chord",
        "fig02a-switch",
        "fig02b-hump",
        "fig02b-three-extrema",
    ]


def test_the_census_of_config_paper_check_takes_the_claims_own_long_runs():
    # every large-amplitude claim of config/paper_check.yaml whose run is the skewed start to
    # t >= T_MIN: its census cell takes that run as its skewed start (the header's "spent by the
    # paper check"), so the census adds five runs there, not six
    from pathlib import Path

    from solver.study.paper_check import ATTRACTOR_FEATURES
    from solver.study.scenes import load_config

    root = Path(__file__).resolve().parents[1]
    cfg = load_config(root / "config" / "paper_check.yaml")
    sw = Sweep(cfg)
    feature = sorted(ATTRACTOR_FEATURES)[0]
    rows = [
        {
            "claim_id": c["id"],
            "quantity": feature,
            "verdict": "disagree",
            "status": "ok",
            "run_id": e["run_id"],
        }
        for sc in sw.scenes.values()
        for e in sc.claims
        for c in e["claims"]
    ]
    t = pd.DataFrame(rows).assign(expected="x", measured="y")
    out = census_config(t, cfg)
    census = Sweep(out)
    long_skewed = {
        rid for rid, c in sw.runs.items() if c.ic == "skewed" and c.t_end >= T_MIN and c.stop == "t_end"
    }
    reused = {r.run_id for sc in census.scenes.values() for r in sc.runs if r.run_id in sw.runs}
    assert long_skewed and reused == long_skewed
    assert {r.case.ic for r in census.scenes["census_skewed"].runs if r.run_id in sw.runs} == {"skewed"}
    for sc in census.scenes.values():  # six starts a cell, one of them at most the paper check's
        for cell in {cell_key(r.case) for r in sc.runs}:
            runs = [r for r in sc.runs if cell_key(r.case) == cell]
            assert len(runs) == 6 and sum(r.run_id in sw.runs for r in runs) <= 1


def test_config_census_is_valid_and_its_cells_are_paper_check_claims():
    # config/census.yaml, written by python -m solver census from the whole paper check on solver
    # 0.8: a valid config whose every cell is the cell of a claim of config/paper_check.yaml
    import copy
    from pathlib import Path

    from snakemake.utils import validate as schema_validate

    from solver.study.scenes import load_config

    root = Path(__file__).resolve().parents[1]
    census_cfg = load_config(root / "config" / "census.yaml")
    schema_validate(copy.deepcopy(census_cfg), str(root / "workflow" / "schemas" / "config.schema.yaml"))
    pc = Sweep(load_config(root / "config" / "paper_check.yaml"))
    claim_cells = {e["cell_key"] for sc in pc.scenes.values() for e in sc.claims}
    census = Sweep(census_cfg)
    keys = {cell_key(r.case) for sc in census.scenes.values() for r in sc.runs}
    assert keys and keys <= claim_cells
    assert all(sc.kind == "attractors" for sc in census.scenes.values())


def test_a_census_on_another_lattice_and_a_choice_of_cells():
    # issue 37's repeats: the same cells with panel_scheme cubic_te or at other panel counts; each
    # cell keeps its lattice_key (attractor_sets compares them) and has its own cell_key, so the
    # paper check does not judge its claims on it; none of its starts is the paper check's
    from solver.study.attractors import lattice_key
    from solver.study.census import on_lattice, select_cells

    cfg = pc_config()
    sw = Sweep(cfg)
    cells = disagreeing_cells(table(cfg, ROWS), sw)
    one = select_cells(cells, [cells[1]["cell_key"]])
    assert [c["claims"] for c in one] == [["c-long"]]
    with pytest.raises(ConfigError, match="no disagreeing cell '0123'"):
        select_cells(cells, ["0123"])
    for lattice in ({"panel_scheme": "cubic_te"}, {"n_chord": 20, "n_span": 8}):
        moved = on_lattice(cells, lattice)
        out = census_config(table(cfg, ROWS), cfg, name="repeat", cells=moved)
        assert list(out["scenes"]) == ["repeat"]  # no start reused: no census_skewed
        assert "another lattice" in out["scenes"]["repeat"]["description"]
        runs = [r for sc in Sweep(out).scenes.values() for r in sc.runs]
        assert len(runs) == 12 and not {r.run_id for r in runs} & set(sw.runs)
        for r in runs:
            assert all(getattr(r.case, k) == v for k, v in lattice.items())
        keys = {cell_key(r.case) for r in runs}
        assert keys == {c["cell_key"] for c in moved}
        assert not keys & {c["cell_key"] for c in cells}
        assert {lattice_key(r.case) for r in runs} == {lattice_key(c["case"]) for c in cells}
    # n_chord 20 is Case's default, while the config's defaults say 6: the point states it
    moved = on_lattice(cells, {"n_chord": 20})
    out = census_config(table(cfg, ROWS), cfg, cells=moved)
    assert {r.case.n_chord for sc in Sweep(out).scenes.values() for r in sc.runs} == {20}
    with pytest.raises(ConfigError, match="'dt' is not a lattice field"):
        on_lattice(cells, {"dt": 0.02})
    with pytest.raises(ConfigError, match="lattice"):
        on_lattice(cells, {"panel_scheme": "no_such_scheme"})


def test_cli_census_on_another_lattice(tmp_path, capsys):
    cfg = pc_config()
    (tmp_path / "pc.yaml").write_text(yaml.safe_dump(cfg))
    table(cfg, ROWS).to_csv(tmp_path / "pc.csv", index=False)
    key = disagreeing_cells(table(cfg, ROWS), Sweep(cfg))[0]["cell_key"]
    out = tmp_path / "repeat.yaml"
    argv = ["census", str(tmp_path / "pc.csv"), "--config", str(tmp_path / "pc.yaml"), "--cell", key]
    argv += ["--panel-scheme", "cubic_te", "--n", "8", "10", "--name", "repeat", "--out", str(out)]
    assert main(argv) == 0
    text = out.read_text()
    assert f"--cell {key} --panel-scheme cubic_te --n 8 10 --name repeat" in text
    assert {sc["fixed"]["settle_tol"] for sc in yaml.safe_load(text)["scenes"].values()} == {SETTLE_TOL}
    assert main(argv + ["--settle-tol", "0.003"]) == 0
    assert "--settle-tol 0.003" in out.read_text()
    assert {sc["fixed"]["settle_tol"] for sc in yaml.safe_load(out.read_text())["scenes"].values()} == {0.003}
    assert "the paper check does not judge its claims on them" in text
    assert f"the claims' cell {key}" in text and "repeat: 1 cell, 6 runs" in text
    cases = [r.case for sc in Sweep(yaml.safe_load(text)).scenes.values() for r in sc.runs]
    assert {(c.panel_scheme, c.n_chord, c.n_span) for c in cases} == {("cubic_te", 8, 10)}
    assert main(argv[:-2] + ["--cell", "ffff"]) == 2
    assert "no disagreeing cell 'ffff'" in capsys.readouterr().err
    # a chosen cell whose census has judged its claim can be repeated (with transfers)
    t = table(cfg, ROWS)
    t["census"] = True
    t.loc[t.quantity == "symmetry", "verdict"] = "agree: coexisting attractor"
    t.to_csv(tmp_path / "pc2.csv", index=False)
    sym = disagreeing_cells(table(cfg, ROWS), Sweep(cfg))[0]["cell_key"]
    argv2 = ["census", str(tmp_path / "pc2.csv"), "--config", str(tmp_path / "pc.yaml"), "--cell", sym]
    argv2 += ["--n", "8", "10", "--transfer-from", str(tmp_path / "att.csv"), "--results", str(tmp_path)]
    assert main(argv2 + ["--out", str(out)]) == 2  # no such attractors table: a clear error
    assert "att.csv" in capsys.readouterr().err
    pd.DataFrame(columns=["attractor", "lattice_key", "runs", "panel_scheme", "n_chord", "n_span"]).to_csv(
        tmp_path / "att.csv", index=False
    )
    assert main(argv2 + ["--out", str(out)]) == 0
    assert f"--transfer-from {tmp_path / 'att.csv'} --results {tmp_path}" in out.read_text()
    assert main(argv2[:4] + ["--out", str(out)]) == 2  # without --cell: no cell asks for a census


@pytest.mark.parametrize(
    "name, lattice",
    [("census_cubic_te", ("cubic_te", 20, 40)), ("census_28x56", ("split_ring", 28, 56))],
)
def test_config_census_repeats_three_census_cells(name, lattice):
    # config/census_cubic_te.yaml and census_28x56.yaml: config/census.yaml's scene census (three
    # cells) with cubic_te, and at 28 x 56
    from pathlib import Path

    from solver.study.attractors import lattice_key
    from solver.study.scenes import load_config

    root = Path(__file__).resolve().parents[1]
    census = Sweep(load_config(root / "config" / "census.yaml")).scenes["census"]
    repeat = Sweep(load_config(root / "config" / f"{name}.yaml")).scenes[name]
    assert {lattice_key(r.case) for r in repeat.runs} == {lattice_key(r.case) for r in census.runs}
    assert {(r.case.panel_scheme, r.case.n_chord, r.case.n_span) for r in repeat.runs} == {lattice}
    assert len(repeat.runs) == len(census.runs) == 18


def _merged(*paths):
    from pathlib import Path

    from snakemake.utils import update_config

    from solver.study.scenes import load_config

    root = Path(__file__).resolve().parents[1]
    cfg = {}
    for p in paths:  # as snakemake merges several --configfile
        update_config(cfg, load_config(root / p))
    return cfg


CENSUS_CONFIGS = [
    "config/attractors.yaml",
    "config/census.yaml",
    "config/census_cubic_te.yaml",
    "config/census_28x56.yaml",
    "studies/fig2-two-attractors/census_20x40_cubic_te/config.yaml",
    "studies/fig2-two-attractors/census_28x56/config.yaml",
    "studies/census-by-lattice/census_split_ring.yaml",
    "studies/census-by-lattice/census_frfr_steady.yaml",
    "studies/census-by-lattice/census_frfr_fig4a.yaml",
    "studies/census-by-lattice/census_rest.yaml",
    "studies/census-by-lattice/swing_28x56.yaml",
    "studies/census-by-lattice/hump_28x56.yaml",
]


@pytest.mark.parametrize("path", CENSUS_CONFIGS)
def test_census_configs_merge_without_changing_other_runs(path):
    # run beside config/paper_check.yaml and the other censuses (snakemake merges the configs'
    # defaults too), a census config changes no run of theirs, and they none of its
    alone = {n: {r.run_id for r in sc.runs} for n, sc in Sweep(_merged(path)).scenes.items()}
    for other in ["config/paper_check.yaml"] + [p for p in CENSUS_CONFIGS if p != path]:
        base = {n: {r.run_id for r in sc.runs} for n, sc in Sweep(_merged(other)).scenes.items()}
        both = {n: {r.run_id for r in sc.runs} for n, sc in Sweep(_merged(other, path)).scenes.items()}
        assert {n: both[n] for n in base if n not in alone} == {
            n: v for n, v in base.items() if n not in alone
        }
        assert {n: both[n] for n in alone} == alone


def test_fig2s_censuses_are_one_cell_on_three_lattices():
    from solver.study.attractors import lattice_key

    paths = CENSUS_CONFIGS[:1] + [
        p for p in CENSUS_CONFIGS if p.startswith("studies/") and "fig2-two-attractors" in p
    ]
    cells = [c for p in paths for sc in Sweep(_merged(p)).scenes.values() for c in sc.cells()]
    assert len(cells) == 3
    cases = [next(r.case for sc in Sweep(_merged(p)).scenes.values() for r in sc.runs) for p in paths]
    assert len({lattice_key(c) for c in cases}) == 1 and len({cell_key(c) for c in cases}) == 3
    assert {(c.panel_scheme, c.n_chord, c.n_span) for c in cases} == {
        ("split_ring", 20, 40),
        ("cubic_te", 20, 40),
        ("split_ring", 28, 56),
    }


def test_the_28x56_swing_probe_starts_on_split_rings_swinging_runs():
    # studies/census-by-lattice/swing_28x56.yaml: each cell at 28 x 56 on both schemes starts on
    # a 20 x 40 split_ring run of the same cell (its lattice key) in the censuses that found it
    from solver.study.attractors import lattice_key

    sources = Sweep(
        _merged("config/attractors.yaml", "studies/census-by-lattice/census_split_ring.yaml")
    ).runs
    probe = Sweep(_merged("studies/census-by-lattice/swing_28x56.yaml"))
    assert len(probe.runs) == 6
    for sc in probe.scenes.values():
        assert {r.case.panel_scheme for r in sc.runs} == {"split_ring", "cubic_te"}
        for r in sc.runs:
            src = sources[r.case.start_run]
            assert (r.case.ic, r.case.n_chord, r.case.n_span) == ("state", 28, 56)
            assert (src.ic, src.panel_scheme, src.n_chord, src.n_span) == ("symmetric", "split_ring", 20, 40)
            assert lattice_key(src) == lattice_key(r.case)


def test_the_28x56_hump_probe_starts_on_a_hump_of_the_same_cell():
    # studies/census-by-lattice/hump_28x56.yaml: split_ring 28 x 56 starts on cubic_te 28 x 56's
    # settled hump (the swing probe's runs), the chi = 4 cell on split_ring 20 x 40's settled one
    sources = Sweep(
        _merged(
            "studies/census-by-lattice/census_split_ring.yaml", "studies/census-by-lattice/swing_28x56.yaml"
        )
    ).runs
    probe = Sweep(_merged("studies/census-by-lattice/hump_28x56.yaml"))
    assert len(probe.runs) == 4
    for c in probe.runs.values():
        src = sources[c.start_run]
        assert (c.ic, c.n_chord, c.n_span, c.stop) == ("state", 28, 56, "settled")
        phys = ("bc", "R1", "R3", "T0c", "T0s", "nu", "chi")
        assert [getattr(src, k) for k in phys] == [getattr(c, k) for k in phys]
        if c.chi == 1.0:  # the FRFR cells: split_ring on cubic_te's hump
            assert (c.panel_scheme, src.panel_scheme, src.n_chord) == ("split_ring", "cubic_te", 28)
        else:
            assert (src.panel_scheme, src.n_chord, src.stop) == ("split_ring", 20, "settled")


def _store(path, rid, t, zc):
    import numpy as np
    import xarray as xr

    ds = xr.Dataset({"z_center": ("t", np.asarray(zc, float))}, coords={"t": np.asarray(t, float)})
    ds.attrs["run_id"] = rid
    ds.to_zarr(str(path), mode="w")


def test_turning_time_is_a_turning_point_of_a_swing_and_the_end_of_a_steady_run(tmp_path):
    import numpy as np

    from solver.study.census import turning_time
    from solver.study.outcomes import open_run

    t = np.arange(0.0, 300.5, 0.5)
    _store(tmp_path / "s.zarr", "s", t, 0.3 + 0.2 * np.exp(-t / 20))
    _store(tmp_path / "w.zarr", "w", t, 0.6 * np.sin(2 * np.pi * 0.0578 * t) * (1 + t / 3000))
    assert turning_time(open_run(tmp_path / "s.zarr")) == 300.0
    tw = turning_time(open_run(tmp_path / "w.zarr"))
    # the largest |z_center| of the last third: a crest of the growing swing, near its end
    assert 200.0 <= tw <= 300.0 and abs(np.cos(2 * np.pi * 0.0578 * tw)) < 0.1


def test_transfer_starts_put_a_repeat_on_the_other_lattices_attractors(tmp_path):
    # a census cell moved to 8 x 8: it starts on every attractor that a run of its census on the
    # claims' lattice reached (each attractor's first run, at a turning point), none of its own
    # lattice's, no unresolved row; the starts are a scene of their own, outside the basins
    import numpy as np

    from solver.study.attractors import lattice_key
    from solver.study.census import on_lattice, transfer_starts

    cfg = pc_config()
    cells = disagreeing_cells(table(cfg, ROWS), Sweep(cfg))
    moved = on_lattice(cells, {"n_chord": 8, "n_span": 8})
    lk = lattice_key(cells[0]["case"])
    home = {"panel_scheme": "split_ring", "n_chord": 6, "n_span": 8}
    att = pd.DataFrame(
        [
            {
                **home,
                "lattice_key": lk,
                "attractor": "A1",
                "runs": "a" * 16 + ";" + "c" * 16,
                "transfers": None,
            },
            {**home, "lattice_key": lk, "attractor": "A2", "runs": "b" * 16, "transfers": None},
            {**home, "lattice_key": lk, "attractor": "unresolved", "runs": "d" * 16, "transfers": None},
            {**home, "lattice_key": lk, "attractor": "U1", "runs": None, "transfers": None},
            {**home, "n_chord": 8, "lattice_key": lk, "attractor": "A1", "runs": "e" * 16, "transfers": None},
            {**home, "lattice_key": "other", "attractor": "A1", "runs": "f" * 16, "transfers": None},
        ]
    )
    t = np.arange(0.0, 100.5, 0.5)
    (tmp_path / "runs").mkdir()
    _store(tmp_path / "runs" / f"{'a' * 16}.zarr", "a" * 16, t, np.full_like(t, 0.35))
    _store(tmp_path / "runs" / f"{'b' * 16}.zarr", "b" * 16, t, 0.6 * np.sin(0.4 * t))
    for x in "def":
        _store(tmp_path / "runs" / f"{x * 16}.zarr", x * 16, t, np.zeros_like(t))
    tr = transfer_starts(att, moved, results=tmp_path)
    starts = tr[moved[0]["cell_key"]]
    assert [s["start_run"] for s in starts] == ["a" * 16, "b" * 16]
    assert starts[0] == {"ic": "state", "start_run": "a" * 16, "start_t": 100.0}
    assert 200.0 / 3 <= starts[1]["start_t"] <= 100.0 and abs(np.sin(0.4 * starts[1]["start_t"])) > 0.99
    assert moved[1]["cell_key"] not in tr  # its lattice key has no rows
    out = census_config(table(cfg, ROWS), cfg, name="repeat", cells=moved, transfers=tr)
    assert list(out["scenes"]) == ["repeat_1", "repeat"]
    sc = out["scenes"]["repeat_1"]
    assert sc["variants"] == starts and "2 starts on another lattice's attractors" in sc["description"]
    runs = Sweep(out).scenes["repeat_1"].runs
    assert len(runs) == 8 and sum(r.case.ic == "state" for r in runs) == 2
    assert {r.case.n_chord for r in runs} == {8}
    cells_1 = Sweep(out).scenes["repeat_1"].cells()
    assert len(cells_1[0]["transfers"]) == 2
    with pytest.raises(ConfigError, match="not an attractors table"):
        transfer_starts(pd.DataFrame({"attractor": ["A1"]}), moved, results=tmp_path)
