"""Chordwise node clustering (``Case.chord_clustering``, solver.grid) against panel count:
the linear divergence threshold T0* and the leading growth rates of issue 10's two refinement
cases, on the default split_te lattice (n x 2n panels, chi = 1 unless given).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/chord-clustering/clustering.py thresholds \
        [--bc FFFF FRFR] [--chi 1] [--c 0 0.25 0.5 1] [--n 8 12 16 20 28] [--out FILE]
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/chord-clustering/clustering.py growth \
        [--c 0 0.5 1] [--n 8 12 16 24 32] [--out FILE]
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/chord-clustering/clustering.py spectrum \
        [--c 0 0.5 1] [--out FILE]     # leading modes above T0*: no grid-scale flutter
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/chord-clustering/clustering.py startups \
        [--c 0 0.5 1] [--out FILE]     # the paper's hard skewed start-ups at 20 x 40 to t = 12
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/chord-clustering/clustering.py directions \
        [--out FILE]                   # FRFR growth rate: chordwise and spanwise refinement apart
    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/chord-clustering/clustering.py quicklook \
        [--c 0.5] [--n 20 10] [--out FILE]  # the quick look's FFFF mosaic cells, t = 80, classes
    python studies/chord-clustering/clustering.py table [--files FILE ...]   # markdown tables of the lines

One JSON line per (case, c, n) with the wall time; ``table`` prints them as the relative error
against the converged values below (studies/chord-clustering/README.md, "Chordwise clustering").
"""

import argparse
import sys
import time
from pathlib import Path

from solver import Case
from solver.linear import divergence_threshold
from solver.stability import modes

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

#: converged values: thresholds from studies/panel-schemes/README.md, "The flat-state threshold:
#: where the load and the slope live (solver 0.1)" (Richardson of the finest linear-model grids),
#: growth rates extrapolated from the c = 1 and c = 0 series to n = 48 (their limits
#: agree to 0.2 %: 0.4893 / 0.4884, 2.253 / -; studies/chord-clustering/README.md)
CONVERGED = {
    ("threshold", "FFFF"): 0.5256,
    ("threshold", "FRFR"): 0.8417,
    ("growth", "FRFR smooth"): 0.4889,
    ("growth", "FFFF low T0"): 2.253,
}
GROWTH = {"FRFR smooth": dict(bc="FRFR", R1=0.1, T0=0.6), "FFFF low T0": dict(bc="FFFF", R1=0.1, T0=0.2)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument(
        "part", choices=("thresholds", "growth", "spectrum", "startups", "directions", "quicklook", "table")
    )
    ap.add_argument("--bc", nargs="*", default=["FFFF", "FRFR"])
    ap.add_argument("--chi", nargs="*", type=float, default=[1.0])
    ap.add_argument("--c", nargs="*", type=float, default=None)
    ap.add_argument("--n", nargs="*", type=int, default=None)
    ap.add_argument("--scheme", default="split_te")
    ap.add_argument("--out", default=None, help="JSON-lines file to append the results to")
    ap.add_argument(
        "--files",
        nargs="*",
        default=[
            str(Path(__file__).with_name("clustering.jsonl")),
            str(Path(__file__).with_name("clustering_growth.jsonl")),
        ],
        help="table: the JSON-lines files to read",
    )
    a = ap.parse_args()
    if a.part == "table":
        return table(a.files)
    out = open_out(a.out)
    if a.part == "spectrum":
        return spectrum(a.c or [0.0, 0.5, 1.0], out, a.scheme)
    if a.part == "directions":
        for nc, ns in ((32, 16), (32, 32), (32, 64), (32, 128), (12, 64), (16, 64), (24, 64), (48, 64)):
            df = modes(Case(n_chord=nc, n_span=ns, chord_clustering=1.0, **GROWTH["FRFR smooth"]), k=2)
            emit(
                {
                    "part": "directions",
                    "case": "FRFR smooth",
                    "c": 1.0,
                    "n_chord": nc,
                    "n_span": ns,
                    "growth_rate": float(df.growth_rate.iloc[0]),
                },
                out,
            )
        return None
    if a.part == "startups":
        return startups(a.c or [0.0, 0.5, 1.0], out, a.scheme)
    if a.part == "quicklook":
        return quicklook(a.c or [0.5], a.n or [20, 10], out, a.scheme)
    if a.part == "thresholds":
        for bc in a.bc:
            for chi in a.chi:
                for c in a.c or [0.0, 0.25, 0.5, 1.0]:
                    for n in a.n or [8, 12, 16, 20, 28]:
                        case = Case(
                            bc=bc,
                            R1=1.0,
                            T0=0.5,
                            chi=chi,
                            n_chord=n,
                            n_span=2 * n,
                            chord_clustering=c,
                            panel_scheme=a.scheme,
                        )
                        t = time.perf_counter()
                        T, _ = divergence_threshold(case)
                        emit(
                            {
                                "part": "threshold",
                                "bc": bc,
                                "chi": chi,
                                "c": c,
                                "n": n,
                                "scheme": a.scheme,
                                "T0_star": T,
                                "wall_s": round(time.perf_counter() - t, 2),
                            },
                            out,
                        )
    else:
        for name, kw in GROWTH.items():
            for c in a.c or [0.0, 0.5, 1.0]:
                for n in a.n or [8, 12, 16, 24, 32]:
                    t = time.perf_counter()
                    df = modes(
                        Case(n_chord=n, n_span=2 * n, chord_clustering=c, panel_scheme=a.scheme, **kw), k=2
                    )
                    emit(
                        {
                            "part": "growth",
                            "case": name,
                            "c": c,
                            "n": n,
                            "scheme": a.scheme,
                            "growth_rate": float(df.growth_rate.iloc[0]),
                            "frequency": float(df.frequency.iloc[0]),
                            "wall_s": round(time.perf_counter() - t, 2),
                        },
                        out,
                    )


def spectrum(cs, out, scheme="split_te") -> None:
    """The engine's three leading modes at 1.25, 2 and 4 T0* (FFFF, R1 = 1 and 0.1, n x n
    panels, n = 8, 16): growth rate, angular frequency, and the mode's chordwise roughness at
    midspan (max |second difference| / max |z|; a node-to-node sawtooth gives ~4)."""
    import numpy as np

    from solver.stability import mode_shapes

    for n in (8, 16):
        for c in cs:
            base = Case(
                bc="FFFF", R1=1.0, T0=0.5, n_chord=n, n_span=n, chord_clustering=c, panel_scheme=scheme
            )
            Ts = divergence_threshold(base)[0]
            for R1 in (1.0, 0.1):
                for f in (1.25, 2.0, 4.0):
                    ds = mode_shapes(base.replace(R1=R1, T0=f * Ts), k=3)
                    for m in range(min(3, ds.sizes["mode"])):
                        z = (ds.z_real.values[m] + 1j * ds.z_imag.values[m])[:, n // 2]
                        emit(
                            {
                                "part": "spectrum",
                                "n": n,
                                "c": c,
                                "scheme": scheme,
                                "R1": R1,
                                "T0_over_T0star": f,
                                "mode": m,
                                "growth_rate": float(ds.growth_rate[m]),
                                "frequency": float(ds.frequency[m]),
                                "roughness": float(np.abs(np.diff(z, 2)).max() / np.abs(z).max()),
                            },
                            out,
                        )


#: the paper's start-ups that a sawtooth at the trailing edge once ended
#: (studies/panel-schemes/README.md, "The trailing-edge panel: `cubic` → `cubic_te` (solver 0.1)")
STARTUPS = {
    "chi2 hump": dict(bc="FFFF", chi=2.0, R1=1.0, T0=10**-0.3),
    "fig5 R1=10": dict(bc="FFFF", chi=1.0, R1=10.0, T0=10**-0.5),
}


def startups(cs, out, scheme="split_te") -> None:
    import numpy as np

    from solver import simulate

    for c in cs:
        for name, kw in STARTUPS.items():
            t = time.perf_counter()
            ds = simulate(
                Case(
                    ic="skewed",
                    n_chord=20,
                    n_span=40,
                    t_end=12.0,
                    chord_clustering=c,
                    panel_scheme=scheme,
                    **kw,
                )
            )
            emit(
                {
                    "part": "startup",
                    "case": name,
                    "c": c,
                    "scheme": scheme,
                    "status": ds.attrs["status"],
                    "t_reached": ds.attrs["t_reached"],
                    "reason": ds.attrs.get("reason", ""),
                    "compressed_time": ds.attrs.get("compressed_time"),
                    "compressed_min": ds.attrs.get("compressed_min"),
                    "zmax": float(np.abs(ds["r"].values[..., 2]).max()),
                    "iterations_per_step": float(ds["iterations"].values.mean()),
                    "wall_s": round(time.perf_counter() - t, 1),
                },
                out,
            )


#: the cells of config/config.yaml's phase_mosaic (FFFF, chi = 1, nu = 0, symmetric start) with
#: its numerics (t_end 80, tol 1e-4): does the class hold under clustering and resolution?
QUICKLOOK = [dict(R1=R1, T0=10**lt) for R1 in (0.1, 1.0, 10.0) for lt in (-0.3, -0.5)]


def _quicklook_run(args):
    import numpy as np

    from solver import simulate
    from solver.study.outcomes import classify

    c, n, kw, scheme = args
    t = time.perf_counter()
    ds = simulate(
        Case(
            bc="FFFF",
            chi=1.0,
            nu=0.0,
            ic="symmetric",
            n_chord=n,
            n_span=n if n <= 10 else 2 * n,
            t_end=80.0,
            tol=1e-4,
            output_every=4,
            chord_clustering=c,
            panel_scheme=scheme,
            **kw,
        )
    )
    row = classify(ds)
    return {
        "part": "quicklook",
        "c": c,
        "scheme": scheme,
        "n_chord": n,
        "n_span": n if n <= 10 else 2 * n,
        "R1": kw["R1"],
        "log10_T0": round(float(np.log10(kw["T0"])), 6),
        **{
            k: ds.attrs.get(k) for k in ("status", "reason", "t_reached", "compressed_time", "compressed_min")
        },
        **{k: row.get(k) for k in ("stability", "long_time", "symmetry", "sidedness", "amplitude")},
        "iterations_per_step": float(ds["iterations"].values.mean()),
        "wall_s": round(time.perf_counter() - t, 1),
    }


def quicklook(cs, ns, out, scheme="split_te") -> None:
    """The quick look's six FFFF mosaic cells at n x n (n <= 10) or n x 2n panels, two at a time."""
    from concurrent.futures import ProcessPoolExecutor

    jobs = [(c, n, kw, scheme) for c in cs for n in ns for kw in QUICKLOOK]
    with ProcessPoolExecutor(2) as pool:
        for res in pool.map(_quicklook_run, jobs):
            emit(res, out)


def table(paths) -> None:
    import json

    import pandas as pd

    rows = [json.loads(line) for p in paths for line in open(p) if line.strip()]
    df = pd.DataFrame([r for r in rows if r["part"] in ("threshold", "growth")])
    df["what"] = df.get("bc").where(df.part == "threshold", df.get("case"))
    df["ref"] = [CONVERGED[(p, w)] for p, w in zip(df.part, df.what)]
    df["err"] = 100 * (df.T0_star.where(df.part == "threshold", df.growth_rate) / df.ref - 1)
    df = df.drop_duplicates(["part", "what", "c", "n"], keep="last")
    for (part, what), g in df.groupby(["part", "what"], sort=False):
        ns = sorted(g.n.unique())
        print(f"\n{part} {what} (converged {CONVERGED[(part, what)]}): error % at n x 2n panels")
        print("| c | " + " | ".join(f"{n} x {2 * n}" for n in ns) + " |")
        print("|---|" + "---|" * len(ns))
        for c, gc in g.groupby("c"):
            e = dict(zip(gc.n, gc.err))
            print(f"| {c:g} | " + " | ".join(f"{e[n]:+.2f}" if n in e else "" for n in ns) + " |")


if __name__ == "__main__":
    main()
