"""The weakly damped low-frequency mode just above the divergence threshold under refinement
(issue 10 item 4, the paper's "divergence with flutter" at T0 = 10^-0.25): the linear engine's
leading oscillatory mode of FFFF, chi = 1, nu = 0 at (R1, T0) on n x (span_factor n) panels.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/near_boundary_mode.py \
        [--R1 1] [--log-T0 -0.25] [--n 16 20 24 28 32 40] [--span-factor 2 | --n-span NS]
        [--clustering C] [--out FILE]
"""

import argparse
import sys
import time
from pathlib import Path

from solver import Case
from solver.stability import modes

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--R1", type=float, default=1.0)
    ap.add_argument("--log-T0", type=float, default=-0.25)
    ap.add_argument("--bc", default="FFFF")
    ap.add_argument("--n", nargs="*", type=int, default=[16, 20, 24, 28, 32, 40])
    ap.add_argument("--span-factor", type=float, default=2.0)
    ap.add_argument("--n-span", type=int, default=None, help="fixed spanwise panels")
    ap.add_argument("--max-frequency", type=float, default=2.0)
    ap.add_argument("--clustering", type=float, default=0.0, help="Case.chord_clustering")
    ap.add_argument("--scheme", default="split_te", help="Case.panel_scheme")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for n in a.n:
        c = Case(
            bc=a.bc,
            R1=a.R1,
            T0=10**a.log_T0,
            n_chord=n,
            n_span=a.n_span or int(round(a.span_factor * n)),
            chord_clustering=a.clustering,
            panel_scheme=a.scheme,
        )
        t0 = time.perf_counter()
        df = modes(c, k=4, max_frequency=a.max_frequency)
        osc = df[~df.real]
        res = {
            "bc": a.bc,
            "R1": a.R1,
            "log10_T0": a.log_T0,
            "n": f"{c.n_chord} x {c.n_span}",
            "chord_clustering": a.clustering,
            "scheme": a.scheme,
            "leading": [float(df.growth_rate.iloc[0]), float(df.frequency.iloc[0])],
            "oscillatory": [
                float(osc.growth_rate.iloc[0]),
                float(osc.frequency.iloc[0]),
                bool(osc.symmetric.iloc[0]),
            ]
            if len(osc)
            else None,
            "modes": df[["growth_rate", "frequency"]].round(5).values.tolist(),
            "wall_s": round(time.perf_counter() - t0, 1),
        }
        emit(res, out)


if __name__ == "__main__":
    main()
