"""The sweep through a real SLURM scheduler (marker ``cluster``; run with ``pytest -m cluster``).

A private single-node SLURM (tests/cluster/slurm_cluster.py: munge, MariaDB, slurmdbd, slurmctld,
slurmd; one node of 2 CPUs, partition ``standard``) runs a tiny sweep with
``snakemake --executor slurm --profile workflow/profiles/slurm``; the same config runs locally with
``--cores 2`` as the reference. One run ("long", ~1-2 min) is given a time limit below its cost
(``cost: safety_factor`` < 1): SLURM kills it, the profile's ``retries`` resubmit it with a longer
limit, and it resumes from its checkpoint. Everything is driven through snakemake and the result
files; the one import of the package is the shared store comparison (solver.store.store_differences,
the definition of "the same run" for every bit-for-bit test).

Skips (with the reason) when SLURM cannot be brought up here: not root, no apt, no packages.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import time
from datetime import datetime
from pathlib import Path

import pandas as pd
import pytest
import yaml

from solver.store import WALL_ATTRS, WALL_VARS, store_differences

pytestmark = pytest.mark.cluster

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SNAKEFILE = ROOT / "Snakefile"
PROFILE_SLURM = ROOT / "workflow" / "profiles" / "slurm"
PROFILE_LOCAL = ROOT / "workflow" / "profiles" / "default"
sys.path.insert(0, str(HERE))

# tiny cases (~2 s each) and one "long" run (~1-2 min on one core) that gets a 1-minute limit
SMALL = {"n_chord": 4, "n_span": 4, "t_end": 2.0, "wake_length": 2.0, "output_every": 2}
LONG = {
    "n_chord": 10,
    "n_span": 10,
    "t_end": 1500.0,
    "wake_length": 20.0,
    "output_every": 20,
    "checkpoint_every": 500,
    "R1": 0.3,
    "T0": 0.3,
}
CONFIG = {
    "defaults": SMALL,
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
        "long": {"kind": "detail", "points": [LONG], "plot": {"n_snapshots": 3, "colour_windows": 2}},
    },
    # set by _config(): min_runtime_minutes 1 and a safety_factor that gives the long run a
    # 1-minute limit on attempt 1 (0.75 x its estimate), 2 on attempt 2, 3 on attempt 3
    "cost": {"min_runtime_minutes": 1},
}
SACCT_FIELDS = [
    "JobID",
    "JobName",
    "State",
    "Timelimit",
    "ReqMem",
    "ReqCPUS",
    "Comment",
    "Start",
    "End",
    "ElapsedRaw",
    "Account",
    "Partition",
    "NodeList",
]


# ----- helpers -------------------------------------------------------------------------------------
def snakemake(workdir, config_path, *args, env=None, timeout=1200, check=True):
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(SNAKEFILE),
        "--directory",
        str(workdir),
        "--configfile",
        str(config_path),
        *args,
    ]
    t0 = time.time()
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    res.wall = time.time() - t0
    (Path(workdir) / f"snakemake-{int(t0)}.log").write_text(res.stdout + res.stderr)
    if check and res.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed ({res.returncode}):\n"
            f"{res.stdout[-4000:]}\n{res.stderr[-12000:]}"
        )
    return res


def sacct(env):
    """All allocations the accounting store knows (one row per job, -X)."""
    out = subprocess.run(
        [
            "sacct",
            "-X",
            "-n",
            "-P",
            "-a",
            "--starttime",
            "2000-01-01",
            "-o",
            ",".join(f + ("%200" if f == "Comment" else "") for f in SACCT_FIELDS),
        ],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    rows = [dict(zip(SACCT_FIELDS, line.split("|"))) for line in out.splitlines() if line.strip()]
    # peak memory: per step (.batch, .0), so from the query without -X
    steps = subprocess.run(
        ["sacct", "-n", "-P", "-a", "--starttime", "2000-01-01", "-o", "JobID,MaxRSS"],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    peak = {}
    for line in steps.splitlines():
        jid, _, rss = line.partition("|")
        if rss.strip():
            base = jid.split(".")[0]
            peak[base] = max(peak.get(base, 0), mem_mb(rss))
    for r in rows:
        r["peak_mb"] = peak.get(r["JobID"])
        m = re.match(r"rule_([A-Za-z0-9_]+?)(?:_wildcards_(.*))?$", r["Comment"])
        r["rule"], r["wildcards"] = (m.group(1), m.group(2)) if m else (None, None)
    return rows


def minutes(timelimit: str) -> int:
    """sacct Timelimit ([D-]HH:MM:SS) -> minutes."""
    days, _, hms = timelimit.rpartition("-")
    h, m, s = (int(x) for x in hms.split(":"))
    return int(days or 0) * 1440 + h * 60 + m + math.ceil(s / 60)


def mem_mb(reqmem: str) -> int:
    m = re.match(r"(\d+(?:\.\d+)?)([KMGT]?)", reqmem)
    return int(float(m.group(1)) * {"K": 1 / 1024, "M": 1, "G": 1024, "T": 1024**2, "": 1}[m.group(2)])


def dryrun_resources(workdir, config_path, env):
    """run id -> resources Snakemake computes for its simulate job (the cost model's requests)."""
    res = snakemake(workdir, config_path, "-n", "--forceall", "--profile", str(PROFILE_SLURM), env=env)
    out = {}
    for block in (res.stdout + res.stderr).split("rule simulate:")[1:]:
        rid = re.search(r"wildcards: run_id=([0-9a-f]{16})", block).group(1)
        rs = re.search(r"resources: (.*)", block).group(1)
        out[rid] = {k: v for k, v in (kv.split("=", 1) for kv in rs.split(", "))}
    return out


def open_store(path):
    import xarray as xr

    return xr.open_zarr(path, consolidated=True).load()


def assert_same_store(a, b, what, skip_attrs=()):
    """The stores at a and b are the same run bit for bit (solver.store.store_differences: every
    variable by its bytes, attributes NaN-aware), wall-clock fields and ``skip_attrs`` excepted."""
    diffs = store_differences(a, b, ignore_vars=WALL_VARS, ignore_attrs=WALL_ATTRS | set(skip_attrs))
    assert not diffs, f"{what}: the first (cluster) and second (local) store differ: " + "; ".join(diffs)


def same_outcome(a: dict, b: dict) -> list[str]:
    """Keys of two outcome rows (JSON) that differ, NaN equal to NaN (an unmeasured column)."""

    def same(x, y):
        return x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y))

    return sorted(k for k in set(a) | set(b) if not same(a.get(k), b.get(k)))


def _config(scratch: Path) -> dict:
    """CONFIG with the safety factor that gives the long run 1 / 2 / 3 minutes on attempts 1-3,
    from its estimate in results/tables/runs.csv (a local runs_index job in a scratch dir)."""
    cfg = json.loads(json.dumps(CONFIG))
    scratch.mkdir(parents=True, exist_ok=True)
    p = scratch / "config.yaml"
    p.write_text(yaml.safe_dump(cfg, sort_keys=False))
    snakemake(scratch, p, "--cores", "1", "results/tables/runs.csv")
    runs = pd.read_csv(scratch / "results/tables/runs.csv")
    est = float(runs.loc[runs["scenes"] == "long", "est_runtime_min"].iloc[0])
    cfg["cost"]["safety_factor"] = round(0.75 / est, 6)
    return cfg


# ----- the runs (once per module) ------------------------------------------------------------------
@pytest.fixture(scope="module")
def study(tmp_path_factory):
    if sys.platform != "linux":
        pytest.skip("cluster test: needs Linux (Debian's slurm-wlm)")
    if os.environ.get("PYTEST_XDIST_WORKER"):
        pytest.skip("cluster test: run it without -n (it brings up one SLURM on this machine)")
    from slurm_cluster import SlurmUnavailable, single_node_slurm

    base = tmp_path_factory.mktemp("cluster")
    t_start = time.time()
    cfg = _config(base / "scratch")
    cfg_path = base / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))

    # reference: the same config, local, 2 cores, own numba cache
    local = base / "local"
    local.mkdir()
    env_local = {**os.environ, "NUMBA_CACHE_DIR": str(base / "numba-local")}
    t0 = time.time()
    snakemake(local, cfg_path, "--profile", str(PROFILE_LOCAL), "--cores", "2", env=env_local)
    t_local = time.time() - t0
    runs = pd.read_csv(local / "results/tables/runs.csv")

    try:
        cm = single_node_slurm(log=print)
        cluster = cm.__enter__()
    except SlurmUnavailable as e:
        pytest.skip(f"cluster test: SLURM cannot be set up on this machine: {e}")
    try:
        wd = base / "slurm"
        wd.mkdir()
        cache = base / "numba-cluster"  # fresh: the warm-up job has to fill it
        env = {**cluster["env"], "NUMBA_CACHE_DIR": str(cache)}
        expected = dryrun_resources(wd, cfg_path, env)
        # watch the long run's checkpoint while the scheduler works
        long_id = runs.loc[runs["scenes"] == "long", "run_id"].iloc[0]
        ckpt = wd / f"results/runs/{long_id}.zarr.ckpt"
        args = [
            "--executor",
            "slurm",
            "--profile",
            str(PROFILE_SLURM),
            # poll sacct every 5 s at first (the plugin's default, 40 s, is for real clusters)
            "--slurm-init-seconds-before-status-checks",
            "5",
            "--slurm-keep-successful-logs",
        ]
        t0 = time.time()
        proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "snakemake",
                "-s",
                str(SNAKEFILE),
                "--directory",
                str(wd),
                "--configfile",
                str(cfg_path),
                *args,
            ],
            stdout=open(wd / "snakemake-cluster.log", "w"),
            stderr=subprocess.STDOUT,
            env=env,
        )
        ckpt_seen = []  # (time, mtime) of the checkpoint file while it existed
        while proc.poll() is None:
            if ckpt.exists():
                try:
                    ckpt_seen.append((time.time(), ckpt.stat().st_mtime))
                except FileNotFoundError:
                    pass
            time.sleep(1)
            if time.time() - t0 > 1500:
                proc.terminate()
                raise AssertionError("snakemake --executor slurm did not finish within 25 minutes")
        t_cluster = time.time() - t0
        log1 = (wd / "snakemake-cluster.log").read_text()
        assert proc.returncode == 0, (
            f"snakemake --executor slurm failed ({proc.returncode}):\n{log1[-12000:]}"
        )
        jobs1 = sacct(env)
        cache_files = {str(p.relative_to(cache)): p.stat().st_mtime for p in cache.rglob("*") if p.is_file()}
        second = snakemake(wd, cfg_path, *args, env=env)
        jobs2 = sacct(env)
        versions = {**cluster["versions"], "plugin": _plugin_version(), "snakemake": _snakemake_version()}
        yield {
            "cfg": cfg,
            "local": local,
            "wd": wd,
            "runs": runs,
            "expected": expected,
            "long_id": long_id,
            "ckpt_seen": ckpt_seen,
            "log1": log1,
            "jobs1": jobs1,
            "jobs2": jobs2,
            "second": second,
            "cache": cache,
            "cache_files": cache_files,
            "cluster": cluster,
            "versions": versions,
        }
        print(
            "\nSLURM jobs (sacct): "
            + "; ".join(
                f"{j['JobID']} {j['rule']} {(j['wildcards'] or '')[:8]} {j['State']} limit {j['Timelimit']} "
                f"mem {j['ReqMem']} peak {j['peak_mb']} MB elapsed {j['ElapsedRaw']} s"
                for j in jobs2
            )
        )
        print(
            f"cluster test: local --cores 2 run {t_local:.0f} s, SLURM run {t_cluster:.0f} s, "
            f"second invocation {second.wall:.0f} s, whole module {time.time() - t_start:.0f} s; "
            f"{versions}"
        )
    finally:
        cm.__exit__(None, None, None)


def _plugin_version():
    from importlib.metadata import version

    return version("snakemake-executor-plugin-slurm")


def _snakemake_version():
    from importlib.metadata import version

    return version("snakemake")


def _simulate_jobs(jobs):
    return [j for j in jobs if j["rule"] == "simulate"]


# ----- the checks --------------------------------------------------------------------------------
def test_every_simulate_job_went_through_sbatch_with_cost_model_resources(study):
    jobs, runs, exp, cfg = study["jobs1"], study["runs"], study["expected"], study["cfg"]
    sim = _simulate_jobs(jobs)
    by_run = {}
    for j in sim:
        by_run.setdefault(j["wildcards"], []).append(j)
    assert set(by_run) == set(runs["run_id"]), (
        f"sacct lists simulate jobs for {sorted(by_run)}, the sweep has {sorted(runs['run_id'])}"
    )
    est = dict(zip(runs["run_id"], runs["est_runtime_min"]))
    sf, mn = cfg["cost"]["safety_factor"], cfg["cost"]["min_runtime_minutes"]
    for rid, js in by_run.items():
        js.sort(key=lambda j: int(j["JobID"]))
        for attempt, j in enumerate(js, start=1):
            # the cost model's time limit: max(min, ceil(attempt x safety_factor x estimate))
            want = max(mn, math.ceil(attempt * sf * est[rid] - 1e-9))
            assert minutes(j["Timelimit"]) == want, (
                f"run {rid} attempt {attempt}: SLURM time limit {j['Timelimit']}, the cost model asks "
                f"{want} min (estimate {est[rid]} min x {sf} x attempt {attempt})"
            )
            if attempt == 1:
                assert int(exp[rid]["runtime"]) == want, (rid, exp[rid], want)
            assert mem_mb(j["ReqMem"]) == int(exp[rid]["mem_mb"]), (
                f"run {rid}: SLURM ReqMem {j['ReqMem']}, Snakemake's mem_mb {exp[rid]['mem_mb']}"
            )
            assert j["Partition"] == study["cluster"]["partition"], j
            assert j["ReqCPUS"] == "1", f"run {rid}: {j['ReqCPUS']} CPUs requested, threads_per_run is 1"
        assert js[-1]["State"] == "COMPLETED", f"run {rid}: last job {js[-1]['State']}"
        for j in js:
            assert j["peak_mb"], f"run {rid}: sacct has no MaxRSS for job {j['JobID']}"
            assert j["peak_mb"] < mem_mb(j["ReqMem"]), (
                f"run {rid}: peak RSS {j['peak_mb']} MB above the request {j['ReqMem']}"
            )


def test_local_rules_ran_locally(study):
    rules = {j["rule"] for j in study["jobs1"]}
    assert rules == {"jit_warmup", "simulate"}, (
        f"rules submitted to SLURM: {sorted(rules)}; only jit_warmup and simulate should be"
    )
    wd = study["wd"]
    for f in [
        "results/tables/runs.csv",
        "results/tables/outcomes.csv",
        "results/tables/long.csv",
        "results/figures/detail.png",
        *(f"results/outcomes/{r}.json" for r in study["runs"]["run_id"]),
    ]:
        assert (wd / f).exists(), f"local rule output {f} missing"


def test_outputs_equal_the_local_run(study):
    wd, local = study["wd"], study["local"]
    for rid in study["runs"]["run_id"]:
        if rid != study["long_id"]:  # the killed and resumed one: test_time_limit_kill_retry_and_resume
            assert_same_store(
                wd / f"results/runs/{rid}.zarr", local / f"results/runs/{rid}.zarr", f"store {rid}"
            )
        a = json.loads((wd / f"results/outcomes/{rid}.json").read_text())
        b = json.loads((local / f"results/outcomes/{rid}.json").read_text())
        for k in WALL_ATTRS:
            a.pop(k, None), b.pop(k, None)
        note = " (the run killed at its limit and resumed)" if rid == study["long_id"] else ""
        differ = same_outcome(a, b)
        assert not differ, f"outcome {rid}{note}: {differ} differ"
    tables = sorted(p.name for p in (local / "results/tables").glob("*.csv"))
    assert tables == sorted(p.name for p in (wd / "results/tables").glob("*.csv"))
    for name in tables:
        a, b = pd.read_csv(wd / "results/tables" / name), pd.read_csv(local / "results/tables" / name)
        a, b = (t.drop(columns=[c for c in t.columns if c in WALL_ATTRS]) for t in (a, b))
        pd.testing.assert_frame_equal(a, b, check_exact=True, obj=f"table {name}")


def test_time_limit_kill_retry_and_resume(study):
    rid = study["long_id"]
    js = sorted(
        (j for j in _simulate_jobs(study["jobs1"]) if j["wildcards"] == rid), key=lambda j: int(j["JobID"])
    )
    states = [j["State"] for j in js]
    retries = yaml.safe_load((PROFILE_SLURM / "config.yaml").read_text())["retries"]
    assert states[0] == "TIMEOUT", (
        f"the long run was not killed at its {js[0]['Timelimit']} limit (states {states}); "
        "the machine ran it faster than the limit: make LONG longer"
    )
    assert states[-1] == "COMPLETED" and all(s == "TIMEOUT" for s in states[:-1]), states
    assert len(js) <= retries + 1, f"{len(js)} attempts, the profile allows {retries + 1}"
    limits = [minutes(j["Timelimit"]) for j in js]
    assert limits == sorted(limits) and limits[0] < limits[-1], f"retry limits not growing: {limits}"
    # resumed, not restarted: a checkpoint existed before the kill, and the store says it
    # resumed from one (attrs resumed_from: the checkpoint times, solver.simulation)
    kill = datetime.fromisoformat(js[0]["End"]).timestamp()
    assert any(t <= kill + 2 for t, _ in study["ckpt_seen"]), "no checkpoint existed when the run was killed"
    ds = open_store(study["wd"] / f"results/runs/{rid}.zarr")
    assert ds.attrs["status"] == "ok", ds.attrs.get("reason")
    resumed = json.loads(ds.attrs.get("resumed_from", "[]"))
    assert resumed and resumed[0] > 0, (
        f"resumed_from = {resumed}: it restarted instead of resuming from its checkpoint"
    )
    assert not (study["wd"] / f"results/runs/{rid}.zarr.ckpt").exists(), "checkpoint left behind"
    assert not list((study["wd"] / "results/runs").glob("*.partial-*")), "partial stores left behind"
    # the same result as the uninterrupted local run, bit for bit
    assert_same_store(
        study["wd"] / f"results/runs/{rid}.zarr",
        study["local"] / f"results/runs/{rid}.zarr",
        f"the run resumed after {len(js) - 1} kill(s) (store {rid}) vs the uninterrupted one",
        skip_attrs={"resumed_from"},
    )  # the one attribute that says it resumed


def test_jit_warmup_once_and_no_cache_race(study):
    jobs = study["jobs1"]
    warm = [j for j in jobs if j["rule"] == "jit_warmup"]
    assert len(warm) == 1 and warm[0]["State"] == "COMPLETED", f"jit_warmup jobs: {warm}"
    end = datetime.fromisoformat(warm[0]["End"]).timestamp()
    for j in _simulate_jobs(jobs):
        assert datetime.fromisoformat(j["Start"]).timestamp() >= end, (
            f"simulate job {j['JobID']} started before the JIT warm-up ended"
        )
    files = study["cache_files"]
    index = [f for f in files if f.endswith(".nbi")]
    assert index, f"the warm-up wrote no numba cache into {study['cache']}"
    late = {f: round(m - end, 1) for f, m in files.items() if m > end + 1}
    assert not late, (
        f"numba cache files written after the warm-up job ended (a simulate job "
        f"compiled, so jobs race on the cache): {late}"
    )


def test_second_invocation_submits_no_job(study):
    new = {j["JobID"] for j in study["jobs2"]} - {j["JobID"] for j in study["jobs1"]}
    text = study["second"].stdout + study["second"].stderr
    assert not new, f"the second invocation submitted jobs {sorted(new)}:\n{text[-3000:]}"
    assert "Nothing to be done" in text, text[-3000:]
