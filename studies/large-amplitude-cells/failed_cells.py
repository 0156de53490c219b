"""The paper's failed cells at paper resolution: which ones we compute, and to what time.

    python studies/large-amplitude-cells/failed_cells.py [--t-end 150] [--jobs 2] [--n-chord 20 --n-span 40]

Cells where the paper reports failed or unphysical runs (issue 6):
  * fig. 5 lower right: FFFF, chi = 1, nu = 0, T0 = 10^-0.75, R1 = 10^0.5, 10^1, 10^1.5;
  * fig. 9 lower right: FRFR, chi = 1, nu = 0, T0 = 10^-0.5, R1 = 10^0.5 .. 10^2;
  * aspect ratio 4 at R1 >= 1 (section 6): FFFF and FRFR, chi = 4, nu = 0, T0 = 10^-0.5,
    R1 = 1 and 10, with the paper's 40 spanwise panels.
Each cell runs with the defaults (a principal tension below -T0 ends it as "compressed"); a
compressed cell is run again with compression_limit = 1e9, computing through the compression.
Symmetric IC (sigma = 1e-3) so that the large-amplitude state is reached early. Prints a markdown
table (status, time reached, late-time type and amplitude, most negative tension / T0, wall).
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

CELLS = (
    [("fig5", dict(bc="FFFF", chi=1.0, T0=10**-0.75, R1=10**e)) for e in (0.5, 1.0, 1.5)]
    + [("fig9", dict(bc="FRFR", chi=1.0, T0=10**-0.5, R1=10**e)) for e in (0.5, 1.0, 1.5, 2.0)]
    + [("AR4", dict(bc=bc, chi=4.0, T0=10**-0.5, R1=R1)) for bc in ("FFFF", "FRFR") for R1 in (1.0, 10.0)]
)


def run(job):
    from solver import Case, simulate
    from solver.study.outcomes import classify

    label, kw, common, limit = job
    case = Case(**kw, **common, compression_limit=limit)
    t0 = time.perf_counter()
    ds = simulate(case)
    wall = time.perf_counter() - t0
    row = classify(ds)
    T0 = max(case.tensions)
    return {
        "cell": f"{label} {kw['bc']} chi={kw['chi']:g} R1=10^{np.log10(kw['R1']):.2g} "
        f"T0=10^{np.log10(kw['T0']):.3g}",
        "limit": limit,
        "status": ds.attrs["status"],
        "t_reached": ds.attrs["t_reached"],
        "reason": ds.attrs["reason"][:70],
        "long_time": row.get("long_time"),
        "amplitude": row.get("amplitude"),
        "min_tension_over_T0": float(np.nanmin(ds.min_tension)) / T0,
        "rejections": int(ds.attrs["n_rejected"]),
        "it_per_step": row.get("iterations_per_step"),
        "wall_s": wall,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-end", type=float, default=150.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--n-chord", type=int, default=20)
    ap.add_argument("--n-span", type=int, default=40)
    args = ap.parse_args()
    common = dict(
        nu=0.0,
        ic="symmetric",
        sigma=1e-3,
        n_chord=args.n_chord,
        n_span=args.n_span,
        t_end=args.t_end,
        output_every=10,
    )
    rows = []
    with ProcessPoolExecutor(args.jobs) as pool:
        first = list(pool.map(run, [(lab, kw, common, 1.0) for lab, kw in CELLS]))
        again = [(lab, kw, common, 1e9) for (lab, kw), r in zip(CELLS, first) if r["status"] == "compressed"]
        second = list(pool.map(run, again))
    rows = first + second
    keys = list(rows[0])
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for r in rows:
        print(
            "| " + " | ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in r.values()) + " |",
            flush=True,
        )


if __name__ == "__main__":
    main()
