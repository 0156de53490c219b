"""What the shared settled verdicts save: one start of a cell alone, against the same start after
another start of the cell tested the state (``simulate(steady_cache=...)``), whole runs.

The cell is fig. 2's on ``cubic_te`` at 20 × 40 (its hump is stable; the symmetric starts settle
at t = 40). ``--role alone`` runs start B with no cache; ``--role shared`` runs start A with a fresh
cache and then B with it. Run the two roles side by side, one per core:

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/settle_share.py --role alone &
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/settle_share.py --role shared

Writes one line a run to benchmarks/settle_share.jsonl: the role, the start, t_reached, the wall
time, the settled checks' wall time, the runs whose verdict it took.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from jsonl import commit, emit, open_out  # noqa: E402

CELL = dict(
    bc="FFFF", R1=10**-0.5, T0=10**-0.5, panel_scheme="cubic_te", t_end=300.0, stop="settled", output_every=10
)
STARTS = {"A": dict(ic="symmetric"), "B": dict(ic="symmetric", asymmetry_seed=1e-3)}


def run(start: str, role: str, cache, out) -> None:
    from solver import Case, simulate

    case = Case(**CELL, **STARTS[start])
    ds = simulate(case, steady_cache=cache)
    rec = json.loads(ds.attrs["settle"])
    emit(
        {
            "role": role,
            "start": start,
            "run_id": case.run_id,
            "stop_reason": ds.attrs["stop_reason"],
            "t_reached": float(ds.attrs["t_reached"]),
            "wall_s": round(float(ds.attrs["wall_time"]), 1),
            "settle_wall_s": round(float(ds.attrs["settle_wall"]), 1),
            "shared_from": rec.get("shared", []),
            "growth_rate": rec["state"]["growth_rate"] if rec["state"] else None,
            "commit": commit(),
        },
        out,
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--role", choices=("alone", "shared"), required=True)
    ap.add_argument("--out", default=str(Path(__file__).with_suffix(".jsonl")))
    a = ap.parse_args(argv)
    out = open_out(a.out)
    if a.role == "alone":
        run("B", "alone", None, out)
    else:
        with tempfile.TemporaryDirectory() as cache:
            run("A", "shared", cache, out)
            run("B", "shared", cache, out)


if __name__ == "__main__":
    main()
