"""Which frequencies do the growing modes of heavy membranes have? The stability engine's cost
at large R1 is set by the frequency band it must cover (solver.stability.MAX_FREQUENCY = 4,
studies/stability-engine-validation/README.md): this lists every growing mode it finds with the full band, per point,
to show how much of the band a heavy membrane's instabilities use.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/heavy_band.py \\
        [--bc FFFF] [--r1 1 1.5 2] [--t0 -1 -0.75 -0.5 -0.25 0 0.25] [--n 20] \\
        [--out studies/stability-engine-validation/heavy_band.jsonl]

One line per point: the growing modes (growth rate, angular frequency, spanwise symmetry), the
highest growing frequency, the frequency below which the search is complete, solves and wall s.
"""

import argparse
import sys
import time
from pathlib import Path

from solver import Case
from solver.stability import MAX_FREQUENCY, SHIFT, _solve_modes

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import commit, emit, open_out  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bc", default="FFFF")
    ap.add_argument("--chi", type=float, default=1.0)
    ap.add_argument("--nu", type=float, default=0.0)
    ap.add_argument("--r1", type=float, nargs="+", default=[1.0, 1.5, 2.0], help="log10 R1")
    ap.add_argument("--t0", type=float, nargs="+", default=[-1, -0.75, -0.5, -0.25, 0, 0.25], help="log10 T0")
    ap.add_argument("--n", type=int, default=20, help="chordwise panels (spanwise 2n)")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for r1 in a.r1:
        flow = None
        for t0 in a.t0:
            case = Case(
                bc=a.bc, chi=a.chi, nu=a.nu, R1=10**r1, T0=10**t0, ic="symmetric", n_chord=a.n, n_span=2 * a.n
            )
            w0 = time.perf_counter()
            # every mode found, not only the k leading (modes() and point() truncate); the
            # returned LinearStep's flow operators are reused at the next T0
            flow, rows, info = _solve_modes(case, 4, SHIFT, MAX_FREQUENCY, flow)
            grow = [
                [round(r["growth_rate"], 5), round(r["frequency"], 4), bool(r["symmetric"])]
                for r in rows
                if r["growth_rate"] > 0
            ]
            emit(
                {
                    "bc": a.bc,
                    "chi": a.chi,
                    "nu": a.nu,
                    "log10_R1": r1,
                    "log10_T0": t0,
                    "n": f"{a.n} x {2 * a.n}",
                    "growing": grow,
                    "max_growing_frequency": max((g[1] for g in grow), default=None),
                    "complete_below_frequency": round(info["complete_below_frequency"], 3),
                    "n_solves": info["n_solves"],
                    "wall_s": round(time.perf_counter() - w0, 1),
                    "commit": commit(),
                },
                out,
            )


if __name__ == "__main__":
    main()
