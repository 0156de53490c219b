"""Cost per stability-map point: the linear stability engine (solver.stability.point, as the eigen
stability_map scenes run it: max_frequency 4) against the time-domain probe (sigma = 1e-5 run with
stop = growth_measured, stop_growth = 100, as the time-domain stability_map scenes run it, capped
at t_end), same case, same resolution, same dt, one thread, side by side in one process.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/stability_cost.py [n_chord] [--out FILE]

(``--out`` defaults to benchmarks/stability_cost.jsonl beside this script.)

Points: the twelve of config/paper_check.yaml's pc_stability scene (the appendix's claims, both
BCs, nu = 0 / 0.5, chi = 1 / 2 / 4) unless --quick (four of them); ``--heavy`` adds three heavy
membranes of the appendix's map (R1 = 10, 10^1.5, 100: crowded spectra). ``--eigen-only`` skips
the time-domain probe (to compare two versions of the engine side by side: run the script with
PYTHONPATH pointing at each). ``--parity-ab`` runs the engine at each point twice in one
process, once searching the whole map and once the symmetric and antisymmetric modes apart
(solver.stability.SPLIT_PARITY), and records both. Writes one JSON line per point.
"""

import argparse
import time
from pathlib import Path

from jsonl import emit, open_out

from solver import Case, simulate
from solver.stability import point
from solver.study.outcomes import classify

POINTS = [  # bc, chi, nu, R1, log10 T0
    ("FFFF", 1.0, 0.0, 1.0, -0.25),
    ("FFFF", 1.0, 0.0, 1.0, -0.3),
    ("FFFF", 1.0, 0.0, 10**-1.5, -0.5),
    ("FFFF", 1.0, 0.0, 1.0, -0.75),
    ("FFFF", 1.0, 0.0, 1.0, 0.0),
    ("FFFF", 1.0, 0.5, 10**0.5, -0.3),
    ("FRFR", 1.0, 0.0, 0.1, -0.375),
    ("FRFR", 1.0, 0.5, 1.0, -0.1),
    ("FFFF", 2.0, 0.0, 1.0, -0.5),
    ("FRFR", 2.0, 0.5, 1.0, -0.375),
    ("FFFF", 4.0, 0.5, 10**-0.5, -0.3),
    ("FRFR", 4.0, 0.0, 1.0, -0.25),
]
QUICK = [0, 1, 6, 8]
HEAVY = [("FFFF", 1.0, 0.0, 10.0, -0.25), ("FRFR", 1.0, 0.0, 10**1.5, 0.0), ("FFFF", 1.0, 0.0, 100.0, -0.5)]


def parity_ab(c, res: dict) -> dict:
    """The engine on the whole map and on the two parities apart, one after the other."""
    import solver.stability as st

    keep = st.SPLIT_PARITY
    try:
        for split, name in ((False, "whole"), (True, "split")):
            st.SPLIT_PARITY = split
            t0 = time.perf_counter()
            rec, _ = point(c)
            res.update(
                {
                    f"{name}_s": round(time.perf_counter() - t0, 2),
                    f"{name}_type": rec["type"],
                    f"{name}_growth_rate": rec["growth_rate"],
                    f"{name}_frequency": rec["frequency"],
                    f"{name}_n_solves": rec["n_solves"],
                    f"{name}_complete_below": rec["complete_below_frequency"],
                }
            )
    finally:
        st.SPLIT_PARITY = keep
    res["split_over_whole"] = round(res["split_s"] / res["whole_s"], 3)
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n_chord", nargs="?", type=int, default=20)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--t-end", type=float, default=150.0)
    ap.add_argument("--out", default=str(Path(__file__).with_name("stability_cost.jsonl")))
    ap.add_argument("--heavy", action="store_true")
    ap.add_argument("--eigen-only", action="store_true")
    ap.add_argument("--label", default="")
    ap.add_argument("--parity-ab", action="store_true")
    a = ap.parse_args()
    n = a.n_chord
    simulate(Case(R1=1.0, T0=0.3, n_chord=4, n_span=4, ic="symmetric", t_end=0.5))  # JIT
    out = open_out(a.out)
    points = [POINTS[k] for k in (QUICK if a.quick else range(len(POINTS)))]
    for bc, chi, nu, R1, lt in points + (HEAVY if a.heavy else []):
        c = Case(
            bc=bc,
            chi=chi,
            nu=nu,
            R1=R1,
            T0=10.0**lt,
            n_chord=n,
            n_span=2 * n,
            ic="symmetric",
            sigma=1e-5,
            stop="growth_measured",
            stop_growth=100.0,
            t_end=a.t_end,
            output_every=2,
        )
        if a.parity_ab:
            emit(
                parity_ab(
                    c,
                    {
                        "label": a.label,
                        "bc": bc,
                        "chi": chi,
                        "nu": nu,
                        "R1": R1,
                        "log10_T0": lt,
                        "n": f"{n} x {2 * n}",
                    },
                ),
                out,
            )
            continue
        t0 = time.perf_counter()
        rec, _ = point(c)
        t_eig = time.perf_counter() - t0
        res = {
            "label": a.label,
            "bc": bc,
            "chi": chi,
            "nu": nu,
            "R1": R1,
            "log10_T0": lt,
            "n": f"{n} x {2 * n}",
            "eigen_s": round(t_eig, 2),
            "eigen_type": rec["type"],
            "eigen_growth_rate": rec["growth_rate"],
            "eigen_frequency": rec["frequency"],
            "complete_below_frequency": rec["complete_below_frequency"],
            "n_solves": rec["n_solves"],
        }
        if a.eigen_only:
            emit(res, out)
            continue
        t0 = time.perf_counter()
        ds = simulate(c)
        t_td = time.perf_counter() - t0
        row = classify(ds)
        res = {
            "label": a.label,
            "bc": bc,
            "chi": chi,
            "nu": nu,
            "R1": R1,
            "log10_T0": lt,
            "n": f"{n} x {2 * n}",
            "eigen_s": round(t_eig, 2),
            "eigen_type": rec["type"],
            "eigen_growth_rate": rec["growth_rate"],
            "eigen_frequency": rec["frequency"],
            "complete_below_frequency": rec["complete_below_frequency"],
            "n_solves": rec["n_solves"],
            "td_s": round(t_td, 2),
            "td_t_reached": float(ds.attrs.get("t_reached", float("nan"))),
            "td_stability": row["stability"],
            "td_instability": row["instability"],
            "td_growth_rate": row["growth_rate"],
            "ratio": round(t_eig / t_td, 3),
        }
        emit(res, out)


if __name__ == "__main__":
    main()
