"""Fig. 4(a)'s sustained free-edge oscillation: a mode of the hump, or a limit cycle about it?

At fig. 4(a)'s cell (FRFR, R1 = 10^-1.5, T0 = 10^-0.5, nu = 0.5) the runs settle near the
one-sided hump, but a node next to a free side edge keeps oscillating at ~0.72 cycles per time
unit with ~0.0093 peak-to-peak to t = 600 (docs/findings/large-amplitude-classes.md). This
script asks the engine. For each lattice it finds the hump by Newton (from a run's late state
when a store is given, else from the hump guesses), computes the leading modes of the map
linearized about it (solver.deflected.deflected_modes), and prints them: a mode at the run's
frequency with growth rate >= 0 means the hump is unstable there (a Hopf point passed: the
run's motion is a small limit cycle, the model's periodic state); a clearly negative rate means
the run's oscillation should die out and is not explained by the hump's spectrum.
A lattice mode shows as a frequency that moves with the panel count; a resolved one converges.

    python studies/large-amplitude-cells/edge_mode.py [--store results/runs/40e2ac784528949c.zarr] [--n 20 40] [--n 28 56] [--dt 0.05] [--k 8]
    python studies/large-amplitude-cells/edge_mode.py --td a.zarr b.zarr   # the edge oscillation of stored runs

Appends one JSON line per lattice to edge_mode.jsonl (the hump's z_center, Newton's residual,
the modes: growth rate, cycles, parity, z on the nodes of the leading mode's largest entry).
Cost: a few CPU min at 20 x 40 (Newton-Krylov ~20 s, the modes ~3 min), about 4x at 28 x 56.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
#: fig. 4(a)'s cell as the paper check runs it (config/paper_check.yaml, fig04a-final)
CELL = dict(bc="FRFR", R1=10**-1.5, T0=10**-0.5, nu=0.5, chi=1.0, R3=1.0, dt=0.05)


def late_state(path, case):
    """The last stored displacements of a run (r minus the flat pre-strained reference),
    resampled to ``case``'s lattice when the store has another."""
    from solver.membrane import Membrane
    from solver.steady import resample
    from solver.study.outcomes import open_run

    ds = open_run(path)
    src = Case_from_store(ds)
    r = np.asarray(ds["r"].isel(t=-1).values, float)
    u = r - Membrane.from_case(src).reference()
    if (src.n_chord, src.n_span) != (case.n_chord, case.n_span):
        u = resample(u, case.chi, case.n_chord, case.n_span, src.chord_clustering, case.chord_clustering)
    return float(ds["t"].values[-1]), u


def Case_from_store(ds):
    from solver.case import Case

    return Case.from_dict(json.loads(ds.attrs["case"]))


def analyse(case, u0, k: int) -> dict:
    """Newton from u0 (or the hump guesses), then the k leading modes about the hump found."""
    from solver.deflected import deflected_modes
    from solver.steady import hump_guesses, steady_state

    w = time.process_time()
    st = steady_state(case, u0 if u0 is not None else hump_guesses(case)["hump_up"], label="hump")
    newton_cpu = time.process_time() - w
    out = {
        "n": [case.n_chord, case.n_span],
        "converged": bool(st.converged),
        "residual": float(st.residual),
        "z_center": float(st.z_center),
        "newton_cpu_s": round(newton_cpu, 1),
    }
    if not st.converged:
        return out
    w = time.process_time()
    df = deflected_modes(case, st, k=k)
    out["modes_cpu_s"] = round(time.process_time() - w, 1)
    shapes = df.attrs["_shapes"]
    out["modes"] = []
    for (_, row), z in zip(df.iterrows(), shapes):
        a = np.abs(np.asarray(z))
        i, j = np.unravel_index(int(np.argmax(a)), a.shape)
        out["modes"].append(
            {
                "growth_rate": float(row["growth_rate"]),
                "frequency_cycles": float(row["frequency_cycles"]),
                "symmetric": row["symmetric"],
                "z_fraction": float(row["z_fraction"]),
                "peak_node": [int(i), int(j)],
                "peak_alpha": [float(case_alpha(case)[0][i]), float(case_alpha(case)[1][j])],
            }
        )
    return out


def case_alpha(case):
    from solver.membrane import Membrane

    m = Membrane.from_case(case)
    return np.asarray(m.alpha1, float), np.asarray(m.alpha2, float)


def time_domain(path, nodes=((15, 39), (15, 1), (10, 20)), window: float = 10.0) -> dict:
    """The edge oscillation in a stored run: per node (i, j), the peak-to-peak of z over
    consecutive windows, and the dominant frequency (cycles per time unit) of z over the second
    half of the record (store every step: output_every 1, or the frequency aliases)."""
    from solver.study.outcomes import open_run

    ds = open_run(path)
    t = ds["t"].values.astype(float)
    z = ds["r"].values[..., 2].astype(float)
    out = {"store": str(path), "dt_out": float(t[1] - t[0]), "nodes": {}}
    for i, j in nodes:
        zz = z[:, i, j]
        ptp = [
            [float(a), float(np.ptp(zz[(t >= a) & (t < a + window)]))]
            for a in np.arange(t[0], t[-1] - 1e-9, window)
        ]
        late = t >= 0.5 * t[-1]
        f = np.fft.rfftfreq(int(late.sum()), t[1] - t[0])
        P = np.abs(np.fft.rfft(zz[late] - zz[late].mean()))
        out["nodes"][f"{i},{j}"] = {"ptp": ptp, "peak_cycles": float(f[1 + int(np.argmax(P[1:]))])}
    return out


def main(argv=None):
    from solver.case import Case

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--store", help="a run at this cell whose last state starts Newton")
    ap.add_argument(
        "--n", nargs=2, type=int, action="append", metavar=("NC", "NS"), help="lattice (repeatable)"
    )
    ap.add_argument(
        "--k", type=int, default=8, help="eigenvalues asked of ARPACK (a complex pair counts twice)"
    )
    ap.add_argument("--dt", type=float, default=None, help="time step (default: the store's, or 0.05)")
    ap.add_argument("--out", default=str(HERE / "edge_mode.jsonl"))
    ap.add_argument(
        "--td", nargs="+", metavar="STORE", help="only print the edge oscillation of these stored runs"
    )
    a = ap.parse_args(argv)
    if a.td:
        for path in a.td:
            r = time_domain(path)
            print(f"{path} (stored every {r['dt_out']:g}):")
            for node, v in r["nodes"].items():
                ptp = ", ".join(f"{p:.2e}" for _, p in v["ptp"])
                print(
                    f"  node {node}: z peak-to-peak by 10 time units {ptp}; peak {v['peak_cycles']:.3f} cycles"
                )
        return
    base = Case(**CELL)
    if a.store is not None:
        from solver.study.outcomes import open_run

        base = Case_from_store(open_run(a.store))
    for nc, ns in a.n or [(20, 40)]:
        case = dataclasses.replace(base, n_chord=nc, n_span=ns, **({} if a.dt is None else {"dt": a.dt}))
        t_from, u0 = (None, None) if a.store is None else late_state(a.store, case)
        res = analyse(case, u0, a.k)
        res.update(
            dt=case.dt,
            cell={k: getattr(case, k) for k in ("bc", "R1", "T0", "nu", "chi")},
            store=a.store,
            store_t=t_from,
        )
        with open(a.out, "a") as f:
            f.write(json.dumps(res) + "\n")
        print(
            f"{nc} x {ns}, dt {case.dt:g}: hump z_center {res['z_center']:+.4f} (residual {res['residual']:.1e})"
        )
        for m in res.get("modes", []):
            print(
                f"  rate {m['growth_rate']:+.5f}, {m['frequency_cycles']:.4f} cycles, "
                f"{'symmetric' if m['symmetric'] else 'antisymmetric'}, peak at alpha {m['peak_alpha']}"
            )


if __name__ == "__main__":
    main()
