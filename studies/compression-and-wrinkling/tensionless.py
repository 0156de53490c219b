"""Is the coupled bending-free membrane well posed where its chordwise tension vanishes?

The linear stability engine (solver.stability.modes) on the flat state of an FFFF membrane,
chi = 1, nu = 0, R1 = 1, spanwise tension T0s = 10^-0.75 (the paper's lowest), with the
chordwise tension T0c either the same or almost zero (1e-3: the state of a wrinkled,
tension-field cell whose compressed direction is chordwise), against the chordwise panel count
(8 spanwise panels) and the bending rigidity D (Case.bending). A well-posed model's leading
growth rate converges under refinement; an ill-posed one's grows without bound (the fastest
mode is the grid's). One JSON line per point.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/compression-and-wrinkling/tensionless.py [--out FILE]
"""

import argparse
import sys
import time
from pathlib import Path

from solver import Case
from solver.stability import modes

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

#: the strip searched is centred on this growth rate (the defaults' 0.5 would miss the fast
#: grid modes); 12 at 64 panels without bending
SHIFTS = {64: 12.0}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--T0c", nargs="*", type=float, default=[10**-0.75, 1e-3])
    ap.add_argument("--D", nargs="*", type=float, default=[0.0, 1e-4, 1e-3])
    ap.add_argument("--n", nargs="*", type=int, default=[8, 16, 32, 64])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for T0c in a.T0c:
        for D in a.D:
            for nc in a.n:
                c = Case(
                    bc="FFFF",
                    ic="symmetric",
                    R1=1.0,
                    T0c=T0c,
                    T0s=10**-0.75,
                    nu=0.0,
                    chi=1.0,
                    n_chord=nc,
                    n_span=8,
                    bending=D,
                )
                t = time.perf_counter()
                df = modes(c, k=3, shift=SHIFTS.get(nc, 8.0) if D == 0 else 8.0, max_frequency=60.0)
                emit(
                    {
                        "T0c": T0c,
                        "T0s": 10**-0.75,
                        "bending": D,
                        "n_chord": nc,
                        "n_span": 8,
                        "R1": 1.0,
                        "growth_rate": float(df.growth_rate[0]),
                        "frequency": float(df.frequency[0]),
                        "modes": [
                            [round(float(g), 4), round(float(w), 3)]
                            for g, w in zip(df.growth_rate, df.frequency)
                        ],
                        "scheme": c.panel_scheme,
                        "chord_clustering": c.chord_clustering,
                        "wall_s": round(time.perf_counter() - t, 1),
                    },
                    out,
                )


if __name__ == "__main__":
    main()
