"""The first instability as T0 decreases, against R1, FFFF and FRFR, chi = 1, nu = 0 (issue 10
item 4), by the linear stability engine: a scan of the leading growth rate over T0 (log10 from
``--hi`` down to ``--lo`` in ``--step``), then the highest sign change root-found
(solver.stability.crossing, xtol 1e-4). One JSON line per (bc, R1, lattice, scheme).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/flutter_boundary.py \
        [--bc FFFF FRFR] [--scheme split_te] [--n 20x40 32x32] [--clustering 0 1] [--out FILE]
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

R1S = [10**-1.5, 10**-1, 10**-0.5, 1.0, 10**0.5, 10.0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bc", nargs="*", default=["FFFF", "FRFR"])
    ap.add_argument("--scheme", nargs="*", default=["split_te"])
    ap.add_argument("--n", nargs="*", default=["20x40"])
    ap.add_argument("--R1", nargs="*", type=float, default=R1S)
    ap.add_argument("--lo", type=float, default=-0.5)
    ap.add_argument("--hi", type=float, default=0.5)
    ap.add_argument("--step", type=float, default=0.125)
    ap.add_argument("--max-frequency", type=float, default=4.0)
    ap.add_argument("--clustering", nargs="*", type=float, default=[0.0], help="Case.chord_clustering values")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for bc in a.bc:
        for sch in a.scheme:
            for lat, cl in ((lat, cl) for lat in a.n for cl in a.clustering):
                nc, ns = (int(x) for x in lat.split("x"))
                for R1 in a.R1:
                    t0 = time.perf_counter()
                    base = Case(
                        bc=bc, R1=R1, T0=1.0, n_chord=nc, n_span=ns, panel_scheme=sch, chord_clustering=cl
                    )
                    k = round((a.hi - a.lo) / a.step)
                    grid = [a.hi - i * a.step for i in range(k + 1)]
                    flow, scan = None, []
                    for lt in grid:
                        rec, flow = point(base.replace(T0=10**lt), flow, max_frequency=a.max_frequency)
                        scan.append((lt, rec["growth_rate"], rec["type"]))
                    res = {
                        "bc": bc,
                        "scheme": sch,
                        "n": lat,
                        "chord_clustering": cl,
                        "R1": R1,
                        "log10_R1": round(math.log10(R1), 3),
                        "scan": [[round(x, 4), round(g, 5), t] for x, g, t in scan],
                    }
                    pair = next(((s0, s1) for s0, s1 in zip(scan[:-1], scan[1:]) if s0[1] < 0 <= s1[1]), None)
                    if pair is None:
                        res["reason"] = "no stable-to-unstable change in the scan"
                    else:
                        x = crossing(
                            base,
                            "T0",
                            10 ** pair[1][0],
                            10 ** pair[0][0],
                            flow,
                            xtol=1e-4,
                            max_frequency=a.max_frequency,
                        )
                        res.update(
                            log10_T0_crit=math.log10(x["critical"]),
                            crossing=x["crossing"],
                            frequency=x["frequency"],
                            type=x["type"],
                            symmetric=x["symmetric"],
                        )
                    res["wall_s"] = round(time.perf_counter() - t0, 1)
                    emit(res, out)


if __name__ == "__main__":
    main()
