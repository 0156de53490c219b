"""The critical T0 by the linear stability engine (solver.stability.crossing) against panel count:
the static divergence boundary (light and medium membranes) and the flutter boundary of heavy
membranes, FFFF and FRFR, chi = 1, nu = 0, n x 2n panels, dt = 0.05, Case defaults otherwise.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/eigen_boundary.py --out FILE [n ...]

Each line: bc, R1, n, the scan, the crossing (critical T0, kind, frequency) and the wall time.
"""

import argparse
import math
import sys
import time
from pathlib import Path

from solver import Case
from solver.stability import crossing, point

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

SCAN = [10**-0.75, 10**-0.5, 10**-0.25, 1.0, 10**0.25, 10**0.5]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="*", type=int, default=[8, 10, 14, 20])
    ap.add_argument("--R1", type=float, nargs="*", default=[10**-1.5, 1.0, 10**0.5, 10.0])
    ap.add_argument("--bc", nargs="*", default=["FFFF", "FRFR"])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for n in a.n:
        for bc in a.bc:
            for R1 in a.R1:
                c = Case(bc=bc, R1=R1, T0=SCAN[0], n_chord=n, n_span=2 * n, ic="symmetric")
                t0 = time.perf_counter()
                flow, recs = None, []
                for T0 in SCAN:
                    rec, flow = point(c.replace(T0=T0), flow)
                    recs.append(rec)
                # the largest crossing: stable above it
                res = {
                    "bc": bc,
                    "R1": R1,
                    "n": n,
                    "panels": f"{n} x {2 * n}",
                    "scan_growth": [r["growth_rate"] for r in recs],
                    "scan_type": [r["type"] for r in recs],
                }
                for lo, hi, rl, rh in reversed(list(zip(SCAN[:-1], SCAN[1:], recs[:-1], recs[1:]))):
                    if rl["growth_rate"] * rh["growth_rate"] <= 0:
                        cache = {math.log10(lo): rl, math.log10(hi): rh}
                        x = crossing(c, "T0", lo, hi, flow, xtol=1e-5, cache=cache)
                        x.pop("flow")
                        res.update(
                            critical=x["critical"],
                            log10_critical=math.log10(x["critical"]),
                            crossing=x["crossing"],
                            frequency=x["frequency"],
                            symmetric=x["symmetric"],
                        )
                        break
                res["wall_s"] = round(time.perf_counter() - t0, 1)
                emit(res, out)


if __name__ == "__main__":
    main()
