"""Divergence threshold T0* against panel count for spatial-discretization variants (issue 10).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/panel-schemes/fidelity.py [--quick] [--solver]

For every variant (studies/panel-schemes/fidelity_model.py), bc (FFFF, FRFR) and chi (1, 2, 4) it computes
T0* at n_chord x n_span = n x 2n (the paper's 20 x 40 at n = 20), a converged value by Richardson
extrapolation of the best variant's two finest grids with its observed order, the relative
error of each variant against it, and the observed order of each variant (from its three finest
grids). ``--solver`` also tabulates solver.linear.divergence_threshold (the implemented schemes,
through the solver's own operators) for the schemes available as Case fields.
Output: a markdown table on stdout (pasted into studies/panel-schemes/README.md).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from fidelity_model import threshold  # noqa: E402

VARIANTS = {
    "A today (uniform, panel slope, load at colloc)": {},
    "B uniform, load at bound vortex": dict(load="bound"),
    "C uniform, cubic slope": dict(slope="lagrange:3"),
    "D uniform, bound + cubic slope": dict(load="bound", slope="lagrange:3"),
    "E uniform, bound-cubic load + cubic slope": dict(load="bound_lagrange:3", slope="lagrange:3"),
    "F cosine chord, today's rule": dict(chord="cosine"),
    "G cosine chord, bound": dict(chord="cosine", load="bound"),
    "H cosine chord, bound + cubic slope": dict(chord="cosine", load="bound", slope="lagrange:3"),
    "I half-cosine chord, bound + cubic slope": dict(chord="cosine:0.5", load="bound", slope="lagrange:3"),
    "J cosine chord, bound + quadratic slope": dict(chord="cosine", load="bound", slope="lagrange:2"),
    "K cosine chord + half-cosine span, bound + cubic": dict(
        chord="cosine", span="cosine:0.5", load="bound", slope="lagrange:3"
    ),
    "L uniform, bound + cubic slope, tip inset 1/4": dict(load="bound", slope="lagrange:3", inset=0.25),
    "M cosine chord, bound + cubic slope, tip inset 1/4": dict(
        chord="cosine", load="bound", slope="lagrange:3", inset=0.25
    ),
    "N half-cosine chord, bound + cubic, tip inset 1/4": dict(
        chord="cosine:0.5", load="bound", slope="lagrange:3", inset=0.25
    ),
    "O cosine chord, bound + quadratic slope, tip inset 1/4": dict(
        chord="cosine", load="bound", slope="lagrange:2", inset=0.25
    ),
    "P today's rule, tip inset 1/4": dict(inset=0.25),
    "Q uniform, cubic at colloc for slope AND load (T = S), tip inset 1/4 [new default 'cubic']": dict(
        load="colloc_lagrange:3", slope="lagrange:3", inset=0.25
    ),
    "R cosine chord, cubic T = S at colloc, tip inset 1/4": dict(
        chord="cosine", load="colloc_lagrange:3", slope="lagrange:3", inset=0.25
    ),
    "S uniform, filtered (1-2-1) slope and bound load, tip inset 1/4": dict(
        load="bound", slope="lagrange:3", inset=0.25, filt="gt"
    ),
}
BEST = "M cosine chord, bound + cubic slope, tip inset 1/4"


def order3(n, v):
    """Observed order from the three finest grids (nonuniform ratios: solved numerically)."""
    (n1, n2, n3), (a, b, c) = n[-3:], v[-3:]
    r = (a - b) / (b - c)
    if not (r > 0):
        return math.nan
    f = lambda p: (n1**-p - n2**-p) / (n2**-p - n3**-p) - r  # noqa: E731
    lo, hi = 0.05, 8.0
    if f(lo) * f(hi) > 0:
        return math.nan
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def richardson(n, v, p):
    (n2, n3), (b, c) = n[-2:], v[-2:]
    q = (n2 / n3) ** p
    return c + (c - b) * q / (1 - q)


def main(quick=False, variants=None):
    variants = variants or [a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--only=")]
    variants = [v for k in variants for v in VARIANTS if v.startswith(k + " ")] or None
    if variants and BEST not in variants:
        variants = [BEST] + variants
    ns_ = [6, 8, 10, 12, 16, 20, 24, 32] if quick else [6, 8, 10, 12, 16, 20, 24, 32, 40]
    variants = variants or list(VARIANTS)
    show = [6, 10, 12, 20, ns_[-1]]
    print(
        "| bc | chi | variant | "
        + " | ".join(f"n={n}" for n in show)
        + " | err 12x24 | err 20x40 | order | s at n=20 |"
    )
    print("|---|---|---|" + "---|" * (len(show) + 4))
    for bc in ("FFFF", "FRFR"):
        for chi in (1.0, 2.0, 4.0):
            res = {}
            for name in variants:
                vals, secs = [], []
                for n in ns_:
                    t, s = threshold(n, 2 * n, chi=chi, bc=bc, **VARIANTS[name])
                    vals.append(t)
                    secs.append(s)
                res[name] = (np.array(vals), secs)
            vb = res[BEST][0]
            pb = order3(ns_, vb)
            ref = richardson(ns_, vb, pb if pb == pb and 1 < pb < 6 else 2.0)
            print(
                f"| {bc} | {chi:g} | converged (Richardson of {BEST[0]}, order {pb:.2f}) | "
                f"{ref:.5f} | | | | | | | | |"
            )
            for name in variants:
                v, secs = res[name]
                p = order3(ns_, v)

                def e(n, v=v, ref=ref):
                    return 100 * (v[ns_.index(n)] / ref - 1)

                cells = " | ".join(f"{v[ns_.index(n)]:.4f}" for n in show)
                print(
                    f"| {bc} | {chi:g} | {name} | {cells} | {e(12):+.2f} % | {e(20):+.2f} % | "
                    f"{p:.2f} | {secs[ns_.index(20)]:.2f} |",
                    flush=True,
                )


if __name__ == "__main__":
    t0 = time.time()
    main(quick="--quick" in sys.argv)
    print(f"\n(total {time.time() - t0:.0f} s)")
