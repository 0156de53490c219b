"""How much a solver change moves the answers, against what halving dt moves them.

    python studies/time-stepping/answers_vs_dt.py after.json --dt-halving          # this checkout
    PYTHONPATH=<worktree of the old commit> python studies/time-stepping/answers_vs_dt.py before.json
    python studies/time-stepping/answers_vs_dt.py --compare before.json after.json

Three small cases (8 x 8 and 10 x 10 panels, seconds each): A = FFFF, R1 = 0.1, T0 = 0.25,
sigma = 1e-5, t <= 30 (linear growth: rate of max|z| fitted over t in (5, 30), as
tests/test_coupled.py); C = FRFR, R1 = 0.1, T0 = 0.6, the same; B = FFFF, R1 = T0 = 10^-0.5,
10 x 10, t <= 70 (a steady hump: z_center at the end). ``--compare`` prints the relative change
of each quantity between two result files next to the dt-halving change of the second.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from coupled_options import fit_rate as rate  # noqa: E402  the growth-rate fit of that script


def cases():
    from solver import Case

    return {
        "A": Case(
            bc="FFFF",
            R1=0.1,
            T0=0.25,
            n_chord=8,
            n_span=8,
            ic="symmetric",
            sigma=1e-5,
            stop="t_end",
            t_end=30.0,
            output_every=4,
        ),
        "C": Case(
            bc="FRFR",
            R1=0.1,
            T0=0.6,
            n_chord=8,
            n_span=8,
            ic="symmetric",
            sigma=1e-5,
            stop="t_end",
            t_end=30.0,
            output_every=4,
        ),
        "B": Case(
            bc="FFFF",
            R1=10**-0.5,
            T0=10**-0.5,
            ic="symmetric",
            n_chord=10,
            n_span=10,
            t_end=70.0,
            output_every=10,
        ),
    }


def run(out: str, halving: bool) -> None:
    from solver import simulate

    res = {}
    for name, c in cases().items():
        for dt in (0.05, 0.025) if halving else (0.05,):
            cc = c.replace(dt=dt, output_every=c.output_every * round(0.05 / dt))
            t0 = time.perf_counter()
            ds = simulate(cc)
            res[f"{name} dt={dt}"] = {
                "rate": rate(ds) if name != "B" else None,
                "z_center_end": float(ds.z_center.values[-1]),
                "iterations": float(ds.iterations.values.mean()),
                "wall_s": time.perf_counter() - t0,
                "status": ds.attrs["status"],
            }
            print(name, dt, res[f"{name} dt={dt}"], flush=True)
    json.dump(res, open(out, "w"), indent=1)


def compare(before: str, after: str) -> None:
    b, a = json.load(open(before)), json.load(open(after))
    print("| case | quantity | after - before (relative) | dt -> dt/2 (relative) |")
    print("|---|---|---|---|")
    for name in ("A", "C", "B"):
        for q in ("rate", "z_center_end"):
            x0, x1 = b[f"{name} dt=0.05"][q], a[f"{name} dt=0.05"][q]
            if x0 is None:
                continue
            half = a.get(f"{name} dt=0.025", {}).get(q)
            h = f"{abs(half / x1 - 1):.2g}" if half is not None else "-"
            print(f"| {name} | {q} | {abs(x1 / x0 - 1):.2g} | {h} |")


if __name__ == "__main__":
    if sys.argv[1] == "--compare":
        compare(sys.argv[2], sys.argv[3])
    else:
        run(sys.argv[1], "--dt-halving" in sys.argv)
