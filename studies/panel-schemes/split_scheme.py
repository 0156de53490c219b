"""The split_te panel scheme against the default cubic_te (issue 10; studies/panel-schemes/README.md,
"`split_te`: each part of the pressure where it lives (solver 0.1 option, default 0.2–0.6)"):

    python studies/panel-schemes/split_scheme.py thresholds [--n 8 12 16 20]   # T0*, FFFF/FRFR, chi 1, 2, 4
    python studies/panel-schemes/split_scheme.py aero [--n 16 32 64]           # smooth-mode stiffness, damping
    python studies/panel-schemes/split_scheme.py mode [--n 12 20 32 48]        # near-boundary mode, T0 = 10^-0.25
    python studies/panel-schemes/split_scheme.py boundary [--n 12 20 32 48]    # flutter boundary along T0, R1 = 1

(each with --out FILE for JSON lines). thresholds: n x 2n panels, solver.linear; aero: the
generalized aerodynamic force on the first membrane mode (tests/test_stability.py) at omega = 0
and 0.23, n x 16; mode and boundary: the linear engine, FFFF chi = 1 nu = 0, n x 16.
"""

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py

from jsonl import emit, open_out  # noqa: E402

from solver import Case  # noqa: E402

SCHEMES = ("cubic_te", "split_te")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["thresholds", "aero", "mode", "boundary"])
    ap.add_argument("--n", nargs="*", type=int, default=None)
    ap.add_argument("--R1", type=float, default=1.0)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    if a.what == "thresholds":
        from solver.linear import divergence_threshold

        for chi in (1.0, 2.0, 4.0):
            for bc in ("FFFF", "FRFR"):
                for n in a.n or (8, 12, 16, 20):
                    res = {"what": "T0_star", "bc": bc, "chi": chi, "n": f"{n} x {2 * n}"}
                    for sch in SCHEMES:
                        c = Case(bc=bc, chi=chi, R1=1.0, T0=0.3, n_chord=n, n_span=2 * n, panel_scheme=sch)
                        res[sch] = divergence_threshold(c)[0]
                    emit(res, out)
    elif a.what == "aero":
        sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests"))
        from test_stability import generalized_aero_force

        for sch in SCHEMES:
            for n in a.n or (16, 32, 64):
                q0 = generalized_aero_force(n, 0.0, sch)
                q = generalized_aero_force(n, 0.23, sch)
                emit(
                    {
                        "what": "aero",
                        "scheme": sch,
                        "n": f"{n} x 16",
                        "stiffness": q0.real,
                        "damping_0.23": q.imag,
                    },
                    out,
                )
    elif a.what == "mode":
        from solver.stability import modes

        for sch in SCHEMES:
            for n in a.n or (12, 20, 32, 48):
                df = modes(
                    Case(bc="FFFF", R1=a.R1, T0=10**-0.25, n_chord=n, n_span=16, panel_scheme=sch),
                    k=3,
                    max_frequency=2.0,
                )
                emit(
                    {
                        "what": "mode",
                        "scheme": sch,
                        "R1": a.R1,
                        "n": f"{n} x 16",
                        "modes": df[["growth_rate", "frequency"]].values.tolist(),
                    },
                    out,
                )
    else:
        from solver.stability import crossing

        for sch in SCHEMES:
            for n in a.n or (12, 20, 32, 48):
                c = Case(bc="FFFF", R1=a.R1, T0=10**-0.25, n_chord=n, n_span=16, panel_scheme=sch)
                t0 = time.perf_counter()
                try:
                    r = crossing(c, "T0", 10**-0.25, 10**0.3, xtol=1e-4, max_frequency=2.0)
                    r.pop("flow")
                    res = {
                        "log10_T0_crit": math.log10(r["critical"]),
                        "crossing": r["crossing"],
                        "frequency": r["frequency"],
                    }
                except ValueError as err:  # no sign change in the bracket
                    res = {"log10_T0_crit": None, "reason": str(err)}
                emit(
                    {
                        "what": "boundary",
                        "scheme": sch,
                        "R1": a.R1,
                        "n": f"{n} x 16",
                        **res,
                        "wall_s": round(time.perf_counter() - t0, 1),
                    },
                    out,
                )


if __name__ == "__main__":
    main()
