"""Chordwise node clustering (``Case.chord_clustering``, solver.grid) against panel count:
the linear divergence threshold T0* and the leading growth rates of issue 10's two refinement
cases, on the default split_te lattice (n x 2n panels, chi = 1 unless given).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/clustering.py thresholds \
        [--bc FFFF FRFR] [--chi 1] [--c 0 0.25 0.5 1] [--n 8 12 16 20 28] [--out FILE]
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/clustering.py growth \
        [--c 0 0.5 1] [--n 8 12 16 24 32] [--out FILE]

One JSON line per (case, c, n) with the wall time; benchmarks/FIDELITY.md tabulates them.
"""

import argparse
import time

from jsonl import emit, open_out
from solver import Case
from solver.linear import divergence_threshold
from solver.stability import modes

GROWTH = {"FRFR smooth": dict(bc="FRFR", R1=0.1, T0=0.6),
          "FFFF low T0": dict(bc="FFFF", R1=0.1, T0=0.2)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("part", choices=("thresholds", "growth"))
    ap.add_argument("--bc", nargs="*", default=["FFFF", "FRFR"])
    ap.add_argument("--chi", nargs="*", type=float, default=[1.0])
    ap.add_argument("--c", nargs="*", type=float, default=None)
    ap.add_argument("--n", nargs="*", type=int, default=None)
    ap.add_argument("--scheme", default="split_te")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    if a.part == "thresholds":
        for bc in a.bc:
            for chi in a.chi:
                for c in a.c or [0.0, 0.25, 0.5, 1.0]:
                    for n in a.n or [8, 12, 16, 20, 28]:
                        case = Case(bc=bc, R1=1.0, T0=0.5, chi=chi, n_chord=n, n_span=2 * n,
                                    chord_clustering=c, panel_scheme=a.scheme)
                        t = time.perf_counter()
                        T, _ = divergence_threshold(case)
                        emit({"part": "threshold", "bc": bc, "chi": chi, "c": c, "n": n,
                              "scheme": a.scheme, "T0_star": T,
                              "wall_s": round(time.perf_counter() - t, 2)}, out)
    else:
        for name, kw in GROWTH.items():
            for c in a.c or [0.0, 0.5, 1.0]:
                for n in a.n or [8, 12, 16, 24, 32]:
                    t = time.perf_counter()
                    df = modes(Case(n_chord=n, n_span=2 * n, chord_clustering=c,
                                    panel_scheme=a.scheme, **kw), k=2)
                    emit({"part": "growth", "case": name, "c": c, "n": n, "scheme": a.scheme,
                          "growth_rate": float(df.growth_rate.iloc[0]),
                          "frequency": float(df.frequency.iloc[0]),
                          "wall_s": round(time.perf_counter() - t, 2)}, out)


if __name__ == "__main__":
    main()
