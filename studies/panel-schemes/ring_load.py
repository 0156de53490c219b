"""The unsteady load on the ring's area (panel_scheme "split_ring") against "split_te": where the
first-order error of the unsteady aerodynamics on clustered nodes comes from, and what it costs.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/panel-schemes/ring_load.py force \
        [--s 0.5 0.05+0.22j] [--c 0 0.5 1] [--n 8 16 32 64 128] [--n-span 16] [--out FILE]
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/panel-schemes/ring_load.py growth \
        [--c 0.5] [--n 12 20 32 48] [--cases smooth te flutter] [--out FILE]
    python studies/panel-schemes/ring_load.py table [--files FILE ...]

``force``: the generalized aerodynamic force of a prescribed smooth mode shape
phi = sin(pi (alpha1 + 1) / 2) cos(pi alpha2 / 2) (FFFF-like, zero on every edge) oscillating as
exp(s t), from the lattice's linear operators of solver.stability.LinearStep (the time stepper's
discretization, dt = 0.05): Q = phi . f with f the nodal force, split into the part that the
unsteady and spanwise pressure terms carry (Qa: d Gamma / dt on the ring, distributed from the
collocation point) and the chordwise convective part (Qc: q1 x the bound vortex). One line per
(scheme, c, s, n).

``growth``: the linear engine's leading growth rate of issue 10's refinement cases on n x 2n
(smooth FRFR mode, trailing-edge mode) and n x 16 panels (the near-boundary flutter mode of the
paper's "divergence with flutter", FFFF R1 = 1, T0 = 10^-0.25), both schemes, with the wall time.

``table``: markdown tables of the lines with the observed orders of consecutive triples.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from solver import Case

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

SCHEMES = ("split_te", "split_ring")
CASES = {
    "smooth": (dict(bc="FRFR", R1=0.1, T0=0.6), 2.0, None),
    "te": (dict(bc="FFFF", R1=0.1, T0=0.2), 2.0, None),
    "flutter": (dict(bc="FFFF", R1=1.0, T0=10**-0.25), None, 16),
}


def generalized_force(nc: int, ns: int, s: complex, c: float, scheme: str):
    """(Qa, Qc) of the mode phi at exp(s t) (module doc; LinearStep.aero_force)."""
    from solver.stability import LinearStep

    m = LinearStep(
        Case(bc="FFFF", R1=1.0, T0=0.5, n_chord=nc, n_span=ns, panel_scheme=scheme, chord_clustering=c)
    )
    X, Y = np.meshgrid(m.mem.alpha1, m.mem.alpha2, indexing="ij")
    phi = (np.sin(np.pi * (X + 1) / 2) * np.cos(np.pi * Y / 2)).ravel()[m.free_z]
    return m.aero_force(phi, s)


def observed_order(n, v):
    """p of v = v_inf + C n^-p through three points (n increasing; nonuniform ratios), or nan."""
    d1, d2 = v[0] - v[1], v[1] - v[2]
    if d1 == 0 or d2 == 0 or d1 * d2 < 0:
        return math.nan

    def f(p):
        return (n[0] ** -p - n[1] ** -p) / (n[1] ** -p - n[2] ** -p) - d1 / d2

    lo, hi = 0.05, 8.0
    if f(lo) * f(hi) > 0:
        return math.nan
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("part", choices=("force", "growth", "table"))
    ap.add_argument("--s", nargs="*", default=["0.5", "0.05+0.22j"])
    ap.add_argument("--c", nargs="*", type=float, default=None)
    ap.add_argument("--n", nargs="*", type=int, default=None)
    ap.add_argument("--n-span", type=int, default=16)
    ap.add_argument("--cases", nargs="*", default=list(CASES))
    ap.add_argument("--schemes", nargs="*", default=list(SCHEMES))
    ap.add_argument("--out", default=None)
    ap.add_argument("--files", nargs="*", default=[str(Path(__file__).with_name("ring_load.jsonl"))])
    a = ap.parse_args()
    if a.part == "table":
        return table(a.files)
    out = open_out(a.out)
    if a.part == "force":
        for sch in a.schemes:
            for c in a.c or [0.0, 0.5, 1.0]:
                for s in a.s:
                    for n in a.n or [8, 16, 32, 64, 128]:
                        t = time.perf_counter()
                        qa, qc = generalized_force(n, a.n_span, complex(s), c, sch)
                        emit(
                            {
                                "part": "force",
                                "scheme": sch,
                                "c": c,
                                "s": s,
                                "n": n,
                                "n_span": a.n_span,
                                "Qa": [qa.real, qa.imag],
                                "Qc": [qc.real, qc.imag],
                                "wall_s": round(time.perf_counter() - t, 2),
                            },
                            out,
                        )
        return None
    from solver.stability import modes

    for name in a.cases:
        kw, span_factor, n_span = CASES[name]
        for sch in a.schemes:
            for c in a.c or [0.5]:
                for n in a.n or [12, 20, 32, 48]:
                    ns = n_span or int(span_factor * n)
                    case = Case(n_chord=n, n_span=ns, chord_clustering=c, panel_scheme=sch, **kw)
                    t = time.perf_counter()
                    df = modes(case, k=4, max_frequency=2.0)
                    pick = df[~df.real] if name == "flutter" else df
                    emit(
                        {
                            "part": "growth",
                            "case": name,
                            "scheme": sch,
                            "c": c,
                            "n": f"{n} x {ns}",
                            "n_chord": n,
                            "growth_rate": float(pick.growth_rate.iloc[0]),
                            "frequency": float(pick.frequency.iloc[0]),
                            "wall_s": round(time.perf_counter() - t, 2),
                        },
                        out,
                    )


def table(paths) -> None:
    rows = [json.loads(line) for p in paths for line in open(p) if line.strip()]
    force = [r for r in rows if r["part"] == "force"]
    keys = sorted({(r["s"], r["c"], r["scheme"]) for r in force})
    if keys:
        print(
            "| s | c | scheme | part | "
            + " | ".join(f"n = {n}" for n in sorted({r["n"] for r in force}))
            + " | observed orders |"
        )
        print("|---" * 5 + "|---" * len({r["n"] for r in force}) + "|")
    for s, c, sch in keys:
        sel = sorted((r for r in force if (r["s"], r["c"], r["scheme"]) == (s, c, sch)), key=lambda r: r["n"])
        n = [r["n"] for r in sel]
        for part, idx in (
            ("Re Qa", ("Qa", 0)),
            ("Im Qa", ("Qa", 1)),
            ("Re Qc", ("Qc", 0)),
            ("Im Qc", ("Qc", 1)),
        ):
            v = [r[idx[0]][idx[1]] for r in sel]
            if max(abs(x) for x in v) < 1e-14:
                continue
            orders = [observed_order(n[i : i + 3], v[i : i + 3]) for i in range(len(v) - 2)]
            print(
                f"| {s} | {c} | {sch} | {part} | "
                + " | ".join(f"{x:.6f}" for x in v)
                + " | "
                + ", ".join(f"{p:.2f}" for p in orders)
                + " |"
            )
    growth = [r for r in rows if r["part"] == "growth"]
    for name in sorted({r["case"] for r in growth}):
        print(
            f"\n{name}:\n\n| scheme | c | "
            + " | ".join(
                sorted({r["n"] for r in growth if r["case"] == name}, key=lambda x: int(x.split()[0]))
            )
            + " | observed orders | wall s (finest) |"
        )
        n_cols = len({r["n"] for r in growth if r["case"] == name})
        print("|---" * (n_cols + 4) + "|")
        for sch, c in sorted({(r["scheme"], r["c"]) for r in growth if r["case"] == name}):
            sel = sorted(
                (r for r in growth if (r["case"], r["scheme"], r["c"]) == (name, sch, c)),
                key=lambda r: r["n_chord"],
            )
            n = [r["n_chord"] for r in sel]
            v = [r["growth_rate"] for r in sel]
            orders = [observed_order(n[i : i + 3], v[i : i + 3]) for i in range(len(v) - 2)]
            print(
                f"| {sch} | {c} | "
                + " | ".join(f"{x:.5f}" for x in v)
                + " | "
                + ", ".join(f"{p:.2f}" for p in orders)
                + f" | {sel[-1]['wall_s']} |"
            )


if __name__ == "__main__":
    main()
