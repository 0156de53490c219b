"""Faults: corrupt or partial run stores are detected, moved aside (nothing deleted) and rerun."""

import os
from pathlib import Path

import pytest
from synthetic import synthetic_simulate
from test_workflow import snakemake

from solver import Case
from solver.store import quarantine_store, verify_store

CASE = Case(R1=0.1, T0=0.2, n_chord=4, n_span=4, t_end=10.0, output_every=2)


@pytest.fixture
def store(tmp_path):
    p = tmp_path / f"{CASE.run_id}.zarr"
    synthetic_simulate(CASE, store=p)
    return p


def test_good_store_passes(store):
    assert verify_store(store, CASE.run_id, deep=True) is None


def test_wrong_run_id_is_detected(store):
    assert "does not match" in verify_store(store, "0" * 16)


def test_missing_metadata_is_detected(store):
    for f in store.rglob("*"):
        if f.name in (".zattrs", ".zmetadata", "zarr.json"):
            f.unlink()
    assert verify_store(store, CASE.run_id) is not None


def test_damaged_chunk_is_detected_by_the_deep_check(store):
    chunks = [
        f
        for f in (store / "r").rglob("*")
        if f.is_file() and not f.name.startswith(".") and f.name != "zarr.json"
    ]
    assert chunks
    chunks[0].write_bytes(b"garbage")
    assert "unreadable" in verify_store(store, CASE.run_id, deep=True)


def test_quarantine_keeps_the_data(store):
    dest = quarantine_store(store, "test reason")
    assert not store.exists() and dest.is_dir()
    assert "test reason" in Path(str(dest) + ".txt").read_text()
    dest2 = (synthetic_simulate(CASE, store=store), quarantine_store(store, "again"))[1]
    assert dest2 != dest and dest2.is_dir()


def test_workflow_reruns_a_corrupt_store(tmp_path):
    cfg = {
        "simulator": "synthetic:synthetic_simulate",
        "defaults": {"n_chord": 4, "n_span": 4, "t_end": 20.0, "output_every": 2},
        "scenes": {"z": {"kind": "zcenter_mosaic", "axes": {"R1": [0.1], "T0": [0.2, 0.5]}}},
    }
    snakemake(tmp_path, "--cores", "2", config=cfg)
    runs = sorted((tmp_path / "results" / "runs").glob("*.zarr"))
    assert len(runs) == 2
    victim = runs[0]
    for f in victim.rglob("*"):  # destroy its metadata
        if f.name in (".zattrs", ".zmetadata", "zarr.json"):
            f.unlink()
    snakemake(tmp_path, "--cores", "2", config=cfg)
    assert verify_store(victim, victim.name[:-5], deep=True) is None  # recomputed
    assert list(victim.parent.glob(victim.name + ".corrupt-*"))  # the damaged one kept aside


def test_killed_workflow_restarts_without_redoing_finished_runs(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    import yaml
    from test_workflow import SNAKEFILE

    cfg = {
        "defaults": {"n_chord": 4, "n_span": 4, "t_end": 40.0, "output_every": 10, "checkpoint_every": 200},
        "scenes": {
            "z": {
                "kind": "zcenter_mosaic",
                "fixed": {"ic": "symmetric"},
                "axes": {"R1": [0.1, 1.0], "T0": [0.1, 0.2]},
            }
        },
    }
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(SNAKEFILE),
        "--directory",
        str(tmp_path),
        "--configfile",
        str(tmp_path / "config.yaml"),
        "--cores",
        "1",
    ]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    runs = tmp_path / "results" / "runs"
    deadline = time.time() + 300
    while time.time() < deadline and p.poll() is None:
        if (
            runs.is_dir()
            and list(runs.glob("*.zarr"))
            and list(runs.glob("*.partial-*")) + list(runs.glob("*.ckpt"))
        ):
            break
        time.sleep(0.05)
    assert p.poll() is None, "the workflow finished before it could be killed"
    os.killpg(p.pid, signal.SIGKILL)  # the whole workflow, jobs included
    p.wait()
    finished = {f.name: f.stat().st_mtime for f in runs.glob("*.zarr")}
    assert finished and len(finished) < 4
    for f in runs.glob("*.zarr"):  # whatever looks finished is complete
        assert verify_store(f, f.name[:-5], deep=True) is None
    # Snakemake keeps its directory lock after a kill: unlock once, then the same command
    subprocess.run(cmd + ["--unlock"], capture_output=True, check=True, timeout=120)
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    assert len(list(runs.glob("*.zarr"))) == 4
    for name, mtime in finished.items():  # finished runs were not redone
        assert (runs / name).stat().st_mtime == mtime
    assert not list(runs.glob("*.partial-*")) and not list(runs.glob("*.ckpt"))
    assert (tmp_path / "results" / "tables" / "outcomes.csv").exists()


def test_a_completed_store_removes_partials_of_killed_writers(tmp_path):
    """A writer killed while writing leaves <store>.partial-<pid>; the next complete write of the
    same store removes it (its pid is gone), and never a live writer's partial."""
    import subprocess
    import sys

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()  # a pid that no longer exists
    store = tmp_path / "run.zarr"
    stale = tmp_path / f"run.zarr.partial-{dead.pid}"
    live = tmp_path / f"run.zarr.partial-{os.getpid()}x"  # not a pid: left alone
    stale.mkdir()
    live.mkdir()
    synthetic_simulate(CASE, store=store)
    assert verify_store(store, CASE.run_id) is None
    assert not stale.exists() and live.exists()
