"""One cell of the paper's fig. 5 mosaic (FFFF, chi = 1, nu = 0, skewed start) at the paper's
20 x 40 panels (or ``--n``), with optional Case fields (a panel scheme, a clustering), from t = 0: status,
compression bookkeeping, the outcome's class columns and z_center / z_asymm per time window.
Which lattice computes the paper's late-time state, and which one fails? Another figure's cell:
put its bc, nu, chi or ic in the JSON (e.g. '{"bc": "FRFR"}' for fig. 3(a)).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/large-amplitude-cells/fig5_cells.py LOG10_T0 LOG10_R1 \\
        T_END ['{"panel_scheme": "cubic_te"}'] [--n N_CHORD N_SPAN] [--out studies/large-amplitude-cells/fig5_cells.jsonl] \\
        [--store runs/cell.zarr]

With ``--store`` the run is written there and checkpointed (``<store>.ckpt``, every
``Case.checkpoint_every`` steps): a long run stopped early resumes from its checkpoint, bit for bit.

Lines in studies/large-amplitude-cells/fig5_cells.jsonl (studies/large-amplitude-cells/README.md,
"One cell under refinement: R1 = 10^-1.5, T0 = 10^-0.5 (solver 0.4)").
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from solver import Case, simulate
from solver.study.outcomes import classify

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import commit, emit, open_out  # noqa: E402

WINDOWS = (0, 20, 40, 60, 80, 100, 150, 200, 300, 500, 1000)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log10_T0", type=float)
    ap.add_argument("log10_R1", type=float)
    ap.add_argument("t_end", type=float)
    ap.add_argument("case_kw", nargs="?", default="{}", help="extra Case fields as JSON")
    ap.add_argument(
        "--n",
        type=int,
        nargs=2,
        default=(20, 40),
        metavar=("N_CHORD", "N_SPAN"),
        help="panels (default: the paper's 20 x 40)",
    )
    ap.add_argument("--out", default=None)
    ap.add_argument("--store", default=None, help="Zarr store of the run (checkpointed, resumable)")
    a = ap.parse_args()
    kw = json.loads(a.case_kw)
    base = dict(bc="FFFF", chi=1.0, nu=0.0, ic="skewed")  # case_kw may change these too
    case = Case(
        **{**base, **kw}, R1=10**a.log10_R1, T0=10**a.log10_T0, n_chord=a.n[0], n_span=a.n[1], t_end=a.t_end
    )
    t0 = time.perf_counter()
    ds = simulate(case, store=a.store, progress=False)
    wall = time.perf_counter() - t0
    at, t = ds.attrs, ds.t.values
    cls = classify(ds)
    windows = []
    for lo, hi in zip(WINDOWS[:-1], WINDOWS[1:]):
        m = (t > lo) & (t <= hi)
        if m.any():
            zc, za = ds.z_center.values[m], ds.z_asymm.values[m]
            windows.append(
                {
                    "t": [lo, hi],
                    "z_center": [float(zc.min()), float(zc.max())],
                    "z_asymm_median": float(np.median(za)),
                }
            )
    emit(
        {
            "log10_T0": a.log10_T0,
            "log10_R1": a.log10_R1,
            "n": list(a.n),
            "case_kw": kw,
            "commit": commit(),
            "status": at["status"],
            "reason": at.get("reason", ""),
            "t_reached": at["t_reached"],
            "wall_s": round(float(at.get("wall_time", wall)), 1),  # resumed runs: all sittings
            "resumed_from": at.get("resumed_from", "[]"),
            "iterations": float(ds.iterations.values.mean()),
            "compressed_time": at.get("compressed_time"),
            "min_tension_over_T0": float(np.nanmin(ds.min_tension.values)) / case.tensions[0],
            **{k: cls.get(k) for k in ("long_time", "symmetry", "sidedness", "amplitude")},
            "windows": windows,
        },
        open_out(a.out),
    )


if __name__ == "__main__":
    main()
