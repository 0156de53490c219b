"""Cost of the modes about a deflected steady state (solver.deflected.deflected_modes), the
stepper's approximate Jacobian against the finite-difference Jacobian of the step at the base
state factored once (``exact_jacobian``), side by side in one process, one thread.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/deflected_cost.py \
        [--n 20 40] [--k 4] [--only exact|approximate] [--out FILE]

(``--out`` defaults to benchmarks/deflected_cost.jsonl beside this script.)

The state: fig. 2's cell (FFFF, R1 = T0 = 10^-0.5, nu = 0, chi = 1), Newton's up hump from the
hump guesses (solver.steady.steady_states). One JSON line per variant: wall seconds of the
modes (the factorization included), applications, steps, quasi-Newton iterations a step, the
leading growth rates and frequencies, and the commit.
"""

import argparse
import time
from pathlib import Path

from jsonl import commit, emit, open_out

from solver import Case
from solver.deflected import deflected_modes
from solver.steady import steady_states


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs=2, default=(20, 40), metavar=("NC", "NS"))
    ap.add_argument("--k", type=int, default=4)
    ap.add_argument("--only", choices=("exact", "approximate"))
    ap.add_argument("--out", default=str(Path(__file__).with_name("deflected_cost.jsonl")))
    a = ap.parse_args()
    out = open_out(a.out)
    case = Case(bc="FFFF", R1=10**-0.5, T0=10**-0.5, nu=0.0, chi=1.0, n_chord=a.n[0], n_span=a.n[1])
    t0 = time.perf_counter()
    hump = steady_states(case)[0]
    newton_s = time.perf_counter() - t0
    variants = [a.only] if a.only else ["approximate", "exact"]
    for name in variants:
        t0 = time.perf_counter()
        df = deflected_modes(case, hump, k=a.k, exact_jacobian=name == "exact")
        wall = time.perf_counter() - t0
        at = df.attrs
        emit(
            {
                "n": f"{a.n[0]} x {a.n[1]}",
                "variant": name,
                "k": a.k,
                "wall_s": round(wall, 2),
                "newton_s": round(newton_s, 2),
                "z_center": round(at["z_center"], 6),
                "n_applied": at["n_applied"],
                "n_steps": at["n_steps"],
                "iterations_per_step": round(at["n_iterations"] / max(at["n_steps"], 1), 3),
                "growth_rates": [float(x) for x in df.growth_rate],
                "frequencies": [float(x) for x in df.frequency],
                "symmetric": [bool(x) for x in df.symmetric],
                "commit": commit(),
            },
            out,
        )


if __name__ == "__main__":
    main()
