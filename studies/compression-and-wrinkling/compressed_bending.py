"""The paper-check runs that fail as `compressed` in the start-up
(docs/findings/compression-and-wrinkling.md, "Evidence": the wide membranes chi = 2, 4 at
20 x 40, skewed start) rerun with a small bending rigidity
(Case.bending): does a bending term, which the bending-free model lacks, carry them through
the compression? Per run: status, t reached, compression record, wall time.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/compression-and-wrinkling/compressed_bending.py \
        [--D 1e-3] [--wrinkling none tension_field] [--cases 0 1 2 3] [--extra 10] [--out FILE]

``--wrinkling tension_field``: the compressive stresses relaxed (Case.wrinkling), with or
without bending (``--D 0``).
"""

import argparse
import sys
import time
from pathlib import Path

from solver import Case, simulate

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

# (bc, chi, R1, T0, nu, t at which the bending-free run failed), config/paper_check.yaml
CASES = [
    ("FFFF", 4.0, 1.0, 10**-0.3, 0.0, 16.75),
    ("FFFF", 2.0, 1.0, 10**-0.5, 0.0, 2.09),
    ("FRFR", 2.0, 10**-0.5, 10**-0.5, 0.0, 6.23),
    ("FRFR", 2.0, 10**-0.5, 10**-0.5, 0.5, 1.73),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--D", nargs="*", type=float, default=[1e-3])
    ap.add_argument("--wrinkling", nargs="*", default=["none"])
    ap.add_argument("--cases", nargs="*", type=int, default=list(range(len(CASES))))
    ap.add_argument("--extra", type=float, default=10.0, help="time units past the failure")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for D, wr, k in ((D, wr, k) for D in a.D for wr in a.wrinkling for k in a.cases):
        bc, chi, R1, T0, nu, t_fail = CASES[k]
        c = Case(
            bc=bc,
            ic="skewed",
            R1=R1,
            T0=T0,
            nu=nu,
            chi=chi,
            bending=D,
            wrinkling=wr,
            t_end=round(t_fail + a.extra, 1),
            output_every=10,
        )
        t0 = time.perf_counter()
        ds = simulate(c)
        at = ds.attrs
        res = {
            "bc": bc,
            "chi": chi,
            "R1": R1,
            "T0": T0,
            "nu": nu,
            "D": D,
            "wrinkling": wr,
            "panel_scheme": c.panel_scheme,
            "chord_clustering": c.chord_clustering,
            "t_fail_without": t_fail,
            "status": at.get("status"),
            "t_reached": float(at.get("t_reached", float("nan"))),
            "compressed_first_t": at.get("compressed_first_t"),
            "compressed_time": at.get("compressed_time"),
            "compressed_min": at.get("compressed_min"),
            "max_abs_z": float(abs(ds.r.sel(xyz="z")).max()),
            "reason": at.get("reason", ""),
            "wall_s": round(time.perf_counter() - t0, 1),
        }
        emit(res, out)


if __name__ == "__main__":
    main()
