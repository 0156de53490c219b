"""The paper's appendix statements on the linear phase (FFFF, chi = 1, nu = 0) by the stability
engine at the paper's 20 x 40 panels: T0 = 10^-0.25 grows with oscillation ("divergence with
flutter", close to the stability boundary), 10^-0.3 grows without sign changes, 10^-0.5 diverges,
over R1 = 10^-1.5 ... 10 (issue 10's target; studies/stability-engine-validation/README.md,
"What it finds").

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/appendix_linear.py \\
        [--c 0.5 1] [--n 20x40] [--out studies/stability-engine-validation/appendix_linear.jsonl]

One JSON line per point: the point's type (stable / divergence / flutter / flutter_divergence),
the leading mode (growth rate, angular frequency, symmetric) and the four leading modes; the
statement holds where the leading mode at 10^-0.25 grows with a frequency > 0 and at 10^-0.3 and
10^-0.5 the leading mode is real and growing.
"""

import argparse
import math
import sys
import time
from pathlib import Path

from solver import Case
from solver.stability import point

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

R1S = (10**-1.5, 1.0, 10.0)
LOG_T0 = (-0.25, -0.3, -0.5)


def holds(log_t0: float, rec: dict) -> bool:
    grows = rec["growth_rate"] > 0
    return grows and (rec["frequency"] > 0 if log_t0 == -0.25 else rec["real"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--c", nargs="*", type=float, default=[0.5], help="chord_clustering values")
    ap.add_argument("--n", default="20x40")
    ap.add_argument("--scheme", default=Case.panel_scheme, help="Case.panel_scheme")
    ap.add_argument("--out", default=None, help="JSON-lines file to append the results to")
    a = ap.parse_args()
    nc, ns = (int(x) for x in a.n.split("x"))
    out = open_out(a.out)
    for c in a.c:
        for R1 in R1S:
            flow = None
            for lt in LOG_T0:
                t = time.perf_counter()
                rec, flow = point(
                    Case(
                        bc="FFFF",
                        chi=1.0,
                        nu=0.0,
                        R1=R1,
                        T0=10**lt,
                        n_chord=nc,
                        n_span=ns,
                        chord_clustering=c,
                        panel_scheme=a.scheme,
                    ),
                    flow,
                )
                emit(
                    {
                        "c": c,
                        "scheme": a.scheme,
                        "n": a.n,
                        "log10_R1": round(math.log10(R1), 3),
                        "log10_T0": lt,
                        "type": rec["type"],
                        "growth_rate": round(rec["growth_rate"], 5),
                        "frequency": round(rec["frequency"], 4),
                        "symmetric": rec["symmetric"],
                        "holds": holds(lt, rec),
                        "modes": [[round(g, 4), round(f, 3), s] for g, f, s in rec["modes"]],
                        "complete_below_frequency": rec["complete_below_frequency"],
                        "wall_s": round(time.perf_counter() - t, 1),
                    },
                    out,
                )


if __name__ == "__main__":
    main()
