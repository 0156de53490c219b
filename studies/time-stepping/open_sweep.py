"""Opening a sweep lazily: time and RSS of ``open_sweep`` / ``open_scene`` over many run stores,
and what a reduction over the grid reads.

Writes N synthetic run stores (the solver's store layout, tests/fixtures/synthetic.py; 20 x 40
8 x 8 panels, 201 output times; the open time is set by the number of stores, not their size) into a temporary results folder with a runs.csv, then times

* ``open_sweep(results)`` over all N stores,
* ``open_scene`` of a 2-axis scene (R1 x T0) of ``--scene-runs`` runs,
* the late-time amplitude over that scene's grid (dask task count and bytes read).

    python studies/time-stepping/open_sweep.py --runs 1750 --scene-runs 96
"""

from __future__ import annotations

import argparse
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "fixtures"))

from synthetic import synthetic_simulate  # noqa: E402

from solver.study.scenes import Sweep  # noqa: E402
from solver.study.sweep import open_scene, open_sweep  # noqa: E402


def rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=1750)
    ap.add_argument("--scene-runs", type=int, default=96)
    ap.add_argument("--dir", default=None, help="keep the stores here (reused when present)")
    args = ap.parse_args()
    n_r1 = 12
    n_t0 = max(1, args.scene_runs // n_r1)
    extra = max(0, args.runs - n_r1 * n_t0)
    cfg = {
        "defaults": {"n_chord": 8, "n_span": 8, "t_end": 20.0, "output_every": 2, "R1": 1.0, "T0": 0.3},
        "scenes": {
            "grid": {
                "kind": "phase_mosaic",
                "axes": {
                    "R1": list(np.round(np.logspace(-2, 2, n_r1), 6)),
                    "T0": list(np.round(np.linspace(0.2, 0.6, n_t0), 6)),
                },
            },
            "rest": {
                "kind": "detail",
                "fixed": {"R1": 1.0, "T0": 0.3},
                "axes": {"sigma": list(np.round(np.linspace(1e-4, 1e-2, extra), 8))},
            }
            if extra
            else {"kind": "detail", "points": [{"R1": 1.0, "T0": 0.3}]},
        },
    }
    sweep = Sweep(cfg)
    with tempfile.TemporaryDirectory() as tmp:
        res = Path(args.dir or tmp) / "results"
        (res / "runs").mkdir(parents=True, exist_ok=True)
        (res / "tables").mkdir(exist_ok=True)
        t0 = time.perf_counter()
        for rid, case in sweep.runs.items():
            if not (res / "runs" / f"{rid}.zarr").exists():
                synthetic_simulate(case, store=res / "runs" / f"{rid}.zarr")
        sweep.runs_table().to_csv(res / "tables" / "runs.csv", index=False)
        print(f"wrote {len(sweep.runs)} stores in {time.perf_counter() - t0:.0f} s")
        rss0 = rss_mb()
        t0 = time.perf_counter()
        ds = open_sweep(res)
        t_sweep = time.perf_counter() - t0
        print(
            f"open_sweep: {ds.sizes['run']} runs in {t_sweep:.1f} s, peak RSS {rss_mb():.0f} MB "
            f"(before: {rss0:.0f} MB); r is lazy: {ds.r.chunks is not None}"
        )
        t0 = time.perf_counter()
        sc = open_scene("grid", results=res, config=cfg)
        t_scene = time.perf_counter() - t0
        z = abs(sc.r.sel(xyz="z"))
        late = z.where(sc.t >= 0.7 * sc.t.max()).max(["t", "i", "j"])
        graph = late.data.__dask_graph__()
        t0 = time.perf_counter()
        vals = late.compute()
        t_red = time.perf_counter() - t0
        n_chunks = int(np.prod([len(c) for c in sc.r.chunks]))
        print(
            f"open_scene: {sc.sizes['R1']} x {sc.sizes['T0']} runs in {t_scene:.2f} s; late-time "
            f"amplitude: {len(graph)} dask tasks, {t_red:.2f} s, reading {n_chunks} chunks of r "
            f"({sc.r.nbytes / 1e6:.0f} MB: z shares its chunks with x, y); finite cells: "
            f"{int(np.isfinite(vals.values).sum())}; peak RSS {rss_mb():.0f} MB"
        )


if __name__ == "__main__":
    main()
