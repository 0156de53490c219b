"""Observed order of the leading growth rate under refinement (issue 10's growth-rate target), by
the linear stability engine: the smooth FRFR divergence mode (R1 = 0.1, T0 = 0.6) and the FFFF
low-pretension mode (R1 = 0.1, T0 = 0.2, trailing-edge-localized), chi = 1, n x 2n panels, for
the default cubic_te and split_te.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/growth_orders.py [--n 8 12 16 24 32] [--out FILE]
"""

import argparse
import sys
from pathlib import Path

from solver import Case
from solver.stability import modes

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

CASES = {"FRFR smooth": dict(bc="FRFR", R1=0.1, T0=0.6), "FFFF low T0": dict(bc="FFFF", R1=0.1, T0=0.2)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", nargs="*", type=int, default=[8, 12, 16, 24, 32])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for name, kw in CASES.items():
        for sch in ("cubic_te", "split_te"):
            for n in a.n:
                df = modes(Case(n_chord=n, n_span=2 * n, panel_scheme=sch, **kw), k=2)
                emit(
                    {
                        "case": name,
                        "scheme": sch,
                        "n": f"{n} x {2 * n}",
                        "growth_rate": float(df.growth_rate.iloc[0]),
                        "frequency": float(df.frequency.iloc[0]),
                    },
                    out,
                )


if __name__ == "__main__":
    main()
