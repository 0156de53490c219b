"""The Snakemake pipeline end to end, in temporary directories (Snakefile at the repository root).

The fast variant uses the synthetic simulator (solver.study.outcomes.synthetic_simulate) through the
``simulator:`` config key; the slow one runs the real solver on tiny cases.
"""

import copy
import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from solver.study.outcomes import COLUMNS
from solver.study.scenes import Sweep

ROOT = Path(__file__).resolve().parents[1]
SNAKEFILE = ROOT / "Snakefile"
PROFILE = ROOT / "workflow" / "profiles" / "default"


def snakemake(workdir, *args, config=None, check=True, timeout=600):
    cmd = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "--directory", str(workdir)]
    if config is not None:
        path = Path(workdir) / "config.yaml"
        path.write_text(yaml.safe_dump(config, sort_keys=False))
        cmd += ["--configfile", str(path)]
    cmd += list(args)
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if check and res.returncode != 0:
        raise AssertionError(
            f"snakemake failed ({res.returncode}):\n{res.stdout[-4000:]}\n{res.stderr[-8000:]}"
        )
    return res


def job_counts(output: str) -> dict:
    """Job stats table of a (dry) run: rule -> count."""
    counts = {}
    m = re.search(r"Job stats:\n(.*?)\n\n", output + "\n\n", re.S)
    if m:
        for line in m.group(1).splitlines():
            parts = line.split()
            if len(parts) == 2 and parts[1].isdigit():
                counts[parts[0]] = int(parts[1])
    return counts


def assert_not_blank(png):
    import matplotlib.image as mpimg

    img = mpimg.imread(png)[..., :3]
    assert img.shape[0] > 100 and img.shape[1] > 100
    nonwhite = np.mean(np.any(img < 0.9, axis=-1))
    assert nonwhite > 0.01, f"{png} looks blank ({nonwhite:.4f} non-white)"
    assert img.std() > 0.02


SYNTHETIC = {
    "simulator": "synthetic:synthetic_simulate",
    "on_error": "record",
    "defaults": {"n_chord": 4, "n_span": 4, "t_end": 60.0, "output_every": 2},
    "scenes": {
        "mosaic": {"kind": "phase_mosaic", "fixed": {"bc": "FFFF"}, "axes": {"R1": [0.1], "T0": [0.2, 0.5]}},
        "zasymm": {
            "kind": "zasymm_mosaic",
            "axes": {"R1": [0.1], "T0": [0.2], "ic": ["skewed", "symmetric"]},
        },
        "zcenter": {"kind": "zcenter_mosaic", "axes": {"R1": [0.1], "T0": [0.2, 0.5]}},
        "detail": {
            "kind": "detail",
            "description": "detail scene",
            "points": [
                {"R1": 0.1, "T0": 0.2},
                {"R1": 0.1, "T0": 0.2, "fluid": "none"},
                {"R1": 0.1, "T0": 0.2, "max_iter": 1},
                {"R1": 0.1, "T0": 0.2, "max_iter": 2},
            ],
            "plot": {"n_snapshots": 4, "colour_windows": 2},
        },
        "ic": {
            "kind": "ic_comparison",
            "fixed": {"R1": 0.1, "T0": 0.2},
            "axes": {"ic": ["skewed", "symmetric"]},
            "plot": {"times": 4},
        },
        "stability": {
            "kind": "stability_map",
            "axes": {"bc": ["FFFF"], "R1": [0.1], "T0": [0.2, 0.5]},
            "plot": {"method": "time_domain"},
        },
        "movie": {
            "kind": "movie",
            "fixed": {"R1": 0.1, "T0": 0.2},
            "axes": {"ic": ["skewed"]},
            "plot": {"max_frames": 12, "fps": 10},
        },
        "accuracy": {
            "kind": "accuracy",
            "points": [{"R1": 0.1, "T0": 0.2}],
            "variants": [{"n_chord": 6, "n_span": 6}, {}],
        },
    },
}


def test_synthetic_end_to_end(tmp_path):
    """One run of the whole pipeline (one test, so that pytest-xdist runs it once), then checks of
    its tables, figures, report, and of cache reuse under a new axis at its default value."""
    t0 = time.perf_counter()
    snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "2", config=SYNTHETIC)
    print(f"synthetic end-to-end: {time.perf_counter() - t0:.1f} s")
    check_tables(tmp_path)
    for scene in SYNTHETIC["scenes"]:
        assert_not_blank(tmp_path / f"results/figures/{scene}.png")
    check_report(tmp_path)
    check_movie(tmp_path)
    check_open_scene(tmp_path)
    check_readme_sweep_examples(tmp_path)
    check_new_axis_keeps_cache(tmp_path)


def check_tables(wd):
    sweep = Sweep(copy.deepcopy(SYNTHETIC))
    assert len(sweep.runs) == 7  # shared runs computed once
    runs = pd.read_csv(wd / "results/tables/runs.csv")
    assert len(runs) == 7 and set(runs["run_id"]) == set(sweep.runs)
    out = pd.read_csv(wd / "results/tables/outcomes.csv")
    assert len(out) == 7 and out["run_id"].is_unique
    for col in ["run_id", "scenes", "bc", "ic", "R1", "T0", "fluid", "max_iter", *COLUMNS]:
        assert col in out.columns, col
    st = out["status"].value_counts().to_dict()
    assert st == {"ok": 5, "not_converged": 1, "error": 1}
    by = {(r.ic, r.T0, r.fluid, r.max_iter): r for r in out.itertuples() if r.n_chord == 4}
    grow = by[("skewed", 0.2, "vortex_lattice", 40)]
    assert grow.stability == "unstable" and grow.long_time == "periodic" and grow.waves == "travelling"
    assert grow.wall_time > 0 and grow.n_steps == 1200 and grow.iterations_per_step == 3.0
    assert "mosaic" in grow.scenes and "detail" in grow.scenes
    assert by[("skewed", 0.5, "vortex_lattice", 40)].stability == "stable"
    assert by[("skewed", 0.2, "none", 40)].stability == "neutral"
    nc = by[("skewed", 0.2, "vortex_lattice", 1)]
    assert nc.status == "not_converged" and nc.stop_reason == "failed" and pd.isna(nc.long_time)
    err = by[("skewed", 0.2, "vortex_lattice", 2)]
    assert err.status == "error" and "synthetic crash" in err.reason
    det = pd.read_csv(wd / "results/tables/detail.csv")
    assert list(det.columns[:5]) == ["run_id", "R1", "T0", "fluid", "max_iter"]
    assert list(det["status"]) == ["ok", "ok", "not_converged", "error"]
    stab = pd.read_csv(wd / "results/tables/stability.csv")
    assert list(stab["stability"]) == ["unstable", "stable"]
    for scene in SYNTHETIC["scenes"]:
        assert len(pd.read_csv(wd / f"results/tables/{scene}.csv")) == len(sweep.scenes[scene].runs)
    acc = pd.read_csv(wd / "results/tables/accuracy_errors.csv")
    assert list(acc["variant"]) == ["n_chord=6, n_span=6", "base"] and list(acc["reference"]) == [True, False]
    # the synthetic motion does not depend on the panels: only the frequency estimate's own
    # grid dependence remains (measured 2.3e-6), both runs ok
    assert acc["err_frequency"].iloc[1] < 1e-4 and set(acc["status"]) == {"ok"}
    # logs and benchmarks of every run
    for rid in sweep.runs:
        assert (wd / f"results/benchmarks/simulate/{rid}.tsv").exists()
        assert "status=" in (wd / f"results/logs/simulate/{rid}.log").read_text()


def check_report(wd):
    snakemake(wd, "--report", "report.html", config=SYNTHETIC)
    html = (wd / "report.html").read_text(errors="ignore")
    assert len(html) > 10000 and "detail" in html


def movie_frames(path) -> int:
    """Frame count of an MP4 (decoded by imageio-ffmpeg's ffmpeg) or a GIF (pillow)."""
    if str(path).endswith(".gif"):
        from PIL import Image

        return Image.open(path).n_frames
    import imageio_ffmpeg

    res = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-i", str(path), "-map", "0:v:0", "-f", "null", "-"],
        capture_output=True,
        text=True,
    )
    return int(re.findall(r"frame=\s*(\d+)", res.stderr)[-1])


def check_movie(wd):
    """The movie scene: one movie per run with the requested number of frames (the run has 601
    stored times, thinned to max_frames = 12), and the CLI's movie of the same store."""
    sweep = Sweep(copy.deepcopy(SYNTHETIC))
    (rid,) = [r.run_id for r in sweep.scenes["movie"].runs]
    (movie,) = list((wd / "results/movies/movie").glob(f"{rid}.*"))
    assert movie.stat().st_size > 1000 and movie_frames(movie) == 12
    out = wd / "cli_movie.gif"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "solver",
            "movie",
            str(wd / f"results/runs/{rid}.zarr"),
            "--out",
            str(out),
            "--frames",
            "5",
        ],
        check=True,
        capture_output=True,
    )
    assert movie_frames(out) == 5


def check_open_scene(wd):
    """A scene as one dataset: axes as dimensions, failed runs as NaN with their status, the
    solver CLI's summaries."""
    from solver.study.sweep import open_scene, open_sweep

    cfg = copy.deepcopy(SYNTHETIC)
    ds = open_scene("zasymm", results=wd / "results", config=cfg)
    assert ds["z_center"].dims[:3] == ("R1", "T0", "ic") and list(ds["ic"].values) == ["skewed", "symmetric"]
    assert ds["z_center"].chunks is not None  # lazy (dask)
    assert set(ds["r"].dims) == {"R1", "T0", "ic", "t", "i", "j", "xyz"}
    det = open_scene("detail", results=wd / "results", config=cfg)
    assert list(det["status"].values) == ["ok", "ok", "not_converged", "error"]
    assert list(det["max_iter"].values) == [40, 40, 1, 2] and det["fluid"].values[1] == "none"
    zc_end = det["z_center"].sel(t=60.0).values
    assert np.isfinite(zc_end[:2]).all() and np.isnan(zc_end[2:]).all()  # stopped early / no data
    assert 0 < det["n_steps"].values[2] < det["n_steps"].values[0]  # the not_converged run stopped early
    acc = open_scene("accuracy", results=wd / "results", config=cfg)
    assert acc.sizes["variant"] == 2 and "r" not in acc and "z_center" in acc  # node counts differ
    sw = open_sweep(wd / "results")
    assert sw.sizes["run"] == 7 and set(sw["status"].values) == {"ok", "not_converged", "error"}
    assert int((sw.T0 == 0.5).sum()) == 1
    show = subprocess.run(
        [sys.executable, "-m", "solver", "show", str(wd / "results/runs" / f"{det.run_id.values[0]}.zarr")],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "status: ok (t_end)" in show and "outcome: stability unstable" in show and "R1=0.1" in show
    (wd / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "solver",
            "scene",
            "detail",
            "--results",
            str(wd / "results"),
            "--config",
            str(wd / "cfg.yaml"),
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "status: ok 2, not_converged 1, error 1" in out


def check_readme_sweep_examples(wd):
    """The "Reading a sweep" examples of README.md, run as written on the synthetic results."""
    text = (ROOT / "README.md").read_text()
    block = re.search(r"## Reading a sweep.*?```python\n(.*?)```", text, re.S).group(1)
    cfg = copy.deepcopy(SYNTHETIC)
    block = block.replace('config="config/config.yaml"', "config=CFG").replace('"phase_mosaic"', '"mosaic"')
    ns = {"CFG": cfg, "__name__": "readme"}
    cwd = Path.cwd()
    try:
        import os

        os.chdir(wd)
        exec(compile(block, "README.md", "exec"), ns)
    finally:
        os.chdir(cwd)
    assert ns["late"].dims == ("R1", "T0") and np.isfinite(ns["late"].values).all()
    assert len(ns["joined"]) == 2


def check_new_axis_keeps_cache(wd):
    cfg = copy.deepcopy(SYNTHETIC)
    cfg["scenes"]["mosaic"]["axes"]["chi"] = [1.0]  # new axis at its default value
    res = snakemake(wd, "-n", "--profile", str(PROFILE), config=cfg)
    counts = job_counts(res.stdout + res.stderr)
    assert "simulate" not in counts and "classify" not in counts, counts
    assert counts.get("tabulate_scene", 0) >= 1  # the scene's table gains the chi column
    from solver.study.sweep import open_scene

    ds = open_scene("mosaic", results=wd / "results", config=cfg)  # the new axis: a new dimension
    assert ds["z_center"].dims[:3] == ("R1", "T0", "chi") and list(ds["status"].values.ravel()) == [
        "ok",
        "ok",
    ]
    cfg["scenes"]["mosaic"]["axes"]["chi"] = [1.0, 2.0]
    counts = job_counts(snakemake(wd, "-n", "--profile", str(PROFILE), config=cfg).stdout)
    assert counts.get("simulate") == 2


def test_tooling_crash_fails_job_but_sweep_goes_on(tmp_path):
    cfg = {
        "simulator": "synthetic:synthetic_simulate",
        "defaults": {"n_chord": 4, "n_span": 4, "t_end": 20.0},
        "scenes": {
            "d": {"kind": "detail", "points": [{"R1": 0.1, "T0": 0.2}, {"R1": 0.1, "T0": 0.2, "max_iter": 2}]}
        },
    }
    res = snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "2", config=cfg, check=False)
    assert res.returncode != 0
    sw = Sweep(copy.deepcopy(cfg))
    good, bad = (r.run_id for r in sw.scenes["d"].runs)
    assert (tmp_path / f"results/outcomes/{good}.json").exists()  # --keep-going: the rest went on
    assert not (tmp_path / f"results/runs/{bad}.zarr").exists()
    assert "synthetic crash" in (tmp_path / f"results/logs/simulate/{bad}.log").read_text()


def test_bad_config_stops_snakemake_with_message(tmp_path):
    cfg = copy.deepcopy(SYNTHETIC)
    cfg["scenes"]["mosaic"]["axes"]["R_1"] = cfg["scenes"]["mosaic"]["axes"].pop("R1")
    res = snakemake(tmp_path, "-n", config=cfg, check=False)
    assert res.returncode != 0
    assert "'R_1' is not a Case field (did you mean 'R1'?)" in res.stdout + res.stderr


def test_lint_has_no_findings(tmp_path):
    res = snakemake(tmp_path, "--lint", check=False)
    text = res.stdout + res.stderr
    assert res.returncode == 0, text
    assert "Lints for" not in text and "good condition" in text


def test_paper_dag(tmp_path):
    t0 = time.perf_counter()
    res = snakemake(tmp_path, "-n", "--quiet", "rules", "--configfile", str(ROOT / "config" / "paper.yaml"))
    wall = time.perf_counter() - t0
    counts = job_counts(res.stdout + res.stderr)
    paper = Sweep.from_config(ROOT / "config" / "paper.yaml")
    assert counts["simulate"] == counts["classify"] == len(paper.runs)
    assert counts["figure"] == counts["tabulate_scene"] == len(paper.scenes)
    print(f"paper DAG: {counts.get('total')} jobs in {wall:.1f} s")


def test_default_config_dag(tmp_path):
    res = snakemake(tmp_path, "-n", "--quiet", "rules")
    counts = job_counts(res.stdout + res.stderr)
    assert counts["simulate"] == len(Sweep.from_config(ROOT / "config" / "config.yaml").runs)


@pytest.mark.slow
def test_real_solver_end_to_end(tmp_path):
    cfg = {
        "defaults": {"n_chord": 4, "n_span": 4, "t_end": 2.0, "wake_length": 2.0, "output_every": 2},
        "scenes": {
            "detail": {
                "kind": "detail",
                "fixed": {"R1": 0.3, "T0": 0.3},
                "points": [{"ic": "skewed"}, {"ic": "symmetric"}, {"ic": "skewed", "fluid": "none"}],
                "plot": {"n_snapshots": 3, "colour_windows": 2},
            },
            "stability": {
                "kind": "stability_map",
                "fixed": {"ic": "symmetric"},
                "axes": {"R1": [0.3], "T0": [0.3, 1.0]},
                "plot": {"method": "time_domain"},
            },
        },
    }
    snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "2", config=cfg)
    out = pd.read_csv(tmp_path / "results/tables/outcomes.csv")
    assert len(out) == 4
    assert set(out["status"]) <= {"ok", "not_converged", "blew_up", "compressed", "error"}
    assert (out["status"] == "ok").all(), out[["run_id", "status", "reason"]]
    assert (out["solver_version"] != "synthetic").all()
    for scene in cfg["scenes"]:
        assert_not_blank(tmp_path / f"results/figures/{scene}.png")
    for rid in out["run_id"]:
        meta = json.loads((tmp_path / f"results/outcomes/{rid}.json").read_text())
        assert meta["n_steps"] > 0


def test_a_state_start_runs_after_the_run_it_starts_from(tmp_path):
    # ic: state names its source run; rule simulate takes that store as input, so snakemake runs
    # the source first, and the start on another lattice begins on its resampled last field
    from solver.study.outcomes import open_run

    defaults = {"n_chord": 4, "n_span": 4, "t_end": 2.0, "wake_length": 2.0, "output_every": 2}
    source = {"kind": "detail", "fixed": {"R1": 0.3, "T0": 0.3}, "points": [{"ic": "symmetric"}]}
    (src_id,) = Sweep({"defaults": defaults, "scenes": {"source": source}}).runs
    start = {"ic": "state", "start_run": src_id, "n_chord": 6, "n_span": 6}
    cfg = {
        "defaults": defaults,
        "scenes": {"source": source, "start": {**source, "points": [start]}},
    }
    (st_id,) = set(Sweep(cfg).runs) - {src_id}
    dry = snakemake(tmp_path, "-n", "--cores", "1", config=cfg)
    assert job_counts(dry.stdout)["simulate"] == 2
    snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "2", config=cfg)
    src, run = (open_run(tmp_path / f"results/runs/{i}.zarr") for i in (src_id, st_id))
    assert src.attrs["status"] == run.attrs["status"] == "ok"
    # the start's z_center at t = 0 is the source's last (the middle node lies on both lattices)
    assert float(run.z_center[0]) == pytest.approx(float(src.z_center[-1]), rel=1e-5)
    assert run.r.shape[1:] == (7, 7, 3)  # the start's own lattice


def test_a_state_start_whose_source_is_in_no_config_stops_with_a_message(tmp_path):
    # the source run's store is the start's input, so snakemake needs the source's config too
    defaults = {"n_chord": 4, "n_span": 4, "t_end": 2.0, "wake_length": 2.0, "output_every": 2}
    source = {"kind": "detail", "fixed": {"R1": 0.3, "T0": 0.3}, "points": [{"ic": "symmetric"}]}
    (src_id,) = Sweep({"defaults": defaults, "scenes": {"source": source}}).runs
    start = {**source, "points": [{"ic": "state", "start_run": src_id}]}
    cfg = {"defaults": defaults, "scenes": {"start": start}}
    (st_id,) = Sweep(cfg).runs
    res = snakemake(tmp_path, "-n", "--cores", "1", config=cfg, check=False)
    assert res.returncode != 0
    assert f"run {src_id} is not a run of the given configs, but {st_id} start from its store" in (
        res.stdout + res.stderr
    )


def test_settled_runs_of_one_cell_share_the_engines_verdict(tmp_path):
    # two starts of one cell (cubic_te at 4 x 4: both decay to the flat state and settle by
    # t = 20), run one after the other: the first tests the flat state with the engine and
    # writes it to results/steady_cache/<cell_key>/, the second takes its verdict from there
    from solver.case import Case
    from solver.study.attractors import cell_key
    from solver.study.outcomes import open_run

    fixed = {"bc": "FFFF", "ic": "symmetric", "R1": 10**-0.5, "T0": 10**-0.5, "n_chord": 4, "n_span": 4}
    fixed.update(t_end=60.0, output_every=20, panel_scheme="cubic_te", stop="settled")
    cfg = {"scenes": {"two": {"kind": "detail", "fixed": fixed, "points": [{}, {"asymmetry_seed": 1e-3}]}}}
    snakemake(tmp_path, "--profile", str(PROFILE), "--cores", "1", config=cfg)
    cache = tmp_path / "results" / "steady_cache" / cell_key(Case(**fixed))
    assert len(list(cache.glob("*.npz"))) == 1
    out = pd.read_csv(tmp_path / "results/tables/outcomes.csv")
    assert (out["stop_reason"] == "settled").all() and (out["long_time"] == "flat").all()
    shared = []
    for rid in out["run_id"]:
        rec = json.loads(open_run(tmp_path / f"results/runs/{rid}.zarr").attrs["settle"])
        shared.append(rec["shared"])
    assert sorted(map(len, shared)) == [0, 1]


def test_eigen_scenes_end_to_end(tmp_path):
    """stability_map (method eigen) and stability_boundary by the real engine on a 6 x 6 lattice
    with a short wake: tables, crossings and figures, and no run store."""
    axes = {"bc": ["FFFF", "FRFR"], "R1": [0.3, 3.0], "T0": [0.2, 0.5, 6.0]}
    cfg = {
        "defaults": {"n_chord": 6, "n_span": 6, "wake_length": 4.0},
        "scenes": {
            "map": {"kind": "stability_map", "axes": axes},
            "bnd": {"kind": "stability_boundary", "axes": axes},
        },
    }
    snakemake(tmp_path, "--cores", "2", config=cfg)
    assert not (tmp_path / "results/runs").exists()
    pts = pd.read_csv(tmp_path / "results/tables/map.csv")
    assert len(pts) == 12 and (pts.status == "ok").all()
    assert set(pts.type) <= {"stable", "divergence", "flutter", "flutter_divergence"}
    assert ((pts.growth_rate > 0) == (pts.stability == "unstable")).all()
    # stable at the largest pretension, unstable (divergence) at the smallest, for each line (the
    # 6 x 6 split_te lattice still flutters weakly at T0 = 2, R1 = 3, at frequency 3.7: a
    # coarse-lattice mode; measured -0.002 at T0 = 4 and -0.004 .. -0.063 at 6)
    for _, g in pts.groupby(["bc", "R1"]):
        g = g.sort_values("T0")
        assert g.stability.iloc[0] == "unstable" and g.stability.iloc[-1] == "stable"
    bnd = pd.read_csv(tmp_path / "results/tables/bnd.csv")
    assert len(bnd) >= 4 and (bnd.status == "ok").all()
    crossings = pd.read_csv(tmp_path / "results/tables/crossings/map.csv")
    pd.testing.assert_frame_equal(crossings, bnd)  # the same lines (same ids): the same crossings
    for b in bnd.itertuples():
        lo, hi = b.lo, b.hi
        assert lo < b.critical < hi
    for name in ("map", "bnd"):
        assert_not_blank(tmp_path / f"results/figures/{name}.png")
