"""Does `cubic_te` have `split_ring`'s up–down swing? A start on the swing, on both lattices.

At fig. 2's cell and the two FRFR cells (ν = 0, T0 = 10^-0.25), `split_ring` at 20 × 40 has a
periodic up–down swing that five of six starts take, and `cubic_te` has none: all six of its
starts settle on the hump. Six starts do not prove that an attractor is absent. This script
starts each lattice on the swing itself: the displacements of `split_ring`'s swinging run (the
symmetric start of the census) at a turning point of z_center late in the run, at rest, on the
steady wake of that shape (solver.steady.integrator_at_rest). On `split_ring` this start is a
control: it must swing again, or the start at rest is what ends the swing. Each run goes on
for ``--t`` time units; its z_center is sampled every time unit.

    python studies/census-by-lattice/swing_transfer.py [--t 150] [--results results]
    python studies/census-by-lattice/swing_transfer.py --summary

Writes swing_transfer.jsonl (one line per run: the cell, the lattice, the start, the sign
changes of z_center and its range over the last third, |dz/dt| at the end, the z_center series).
Cost: about 4 CPU min a run at 20 × 40 for t = 150.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
#: the swinging runs: each cell's symmetric start on split_ring at 20 x 40 (results/tables/attractors.csv)
SWINGS = {
    "fig. 2 (FFFF, R1 = T0 = 10^-0.5)": "88de206a3ddd0f8a",
    "FRFR, R1 = 10^-1.5, T0 = 10^-0.25": "8e8201bf820198e7",
    "FRFR, R1 = 10^-1, T0 = 10^-0.25": "f2d04f45ba50696f",
}
SCHEMES = ("split_ring", "cubic_te")


def turning_point(ds, t_from: float) -> tuple[float, np.ndarray]:
    """(t, displacements (nc+1, ns+1, 3)) at the largest |z_center| of the record after t_from
    (a turning point of the swing, where the membrane is nearly at rest)."""
    t = ds["t"].values.astype(float)
    zc = ds["z_center"].values.astype(float)
    late = np.nonzero(t >= t_from)[0]
    k = int(late[np.argmax(np.abs(zc[late]))])
    r = ds["r"].isel(t=k).values.astype(float)
    ref = np.zeros_like(r)  # the flat reference (alpha1, alpha2, 0) of the store's nodes
    ref[..., 0] = ds["alpha1"].values[:, None]
    ref[..., 1] = ds["alpha2"].values[None, :]
    return float(t[k]), r - ref


def run_from(case, u, t_run: float) -> dict:
    """Step ``case`` from the displacements u at rest for t_run; z_center each time unit."""
    from solver import diagnostics
    from solver.steady import integrator_at_rest

    I, mem = integrator_at_rest(case, u)
    shape = mem.reference().shape
    t0, zc, w = I.t, [], time.process_time()
    while I.t < t0 + t_run - 1e-9:
        I.step()
        k = I.t - t0
        if abs(k - round(k)) < 1e-6:
            z = I.u[0].reshape(shape)[..., 2]
            zc.append((round(k, 3), float(diagnostics.z_center(z))))
    z0 = I.u[0].reshape(shape)[..., 2]
    z1 = I.u[1].reshape(shape)[..., 2]
    rate = float(np.abs(z0 - z1).max() / (I.ts[0] - I.ts[1]))
    tt = np.array([a for a, _ in zc])
    yy = np.array([b for _, b in zc])
    last = yy[tt >= 2 * t_run / 3]
    return {
        "z_center": zc,
        "sign_changes_last_third": int(np.sum(np.diff(np.sign(last)) != 0)),
        "z_center_range_last_third": [float(last.min()), float(last.max())],
        "max_dzdt_end": rate,
        "cpu_s": round(time.process_time() - w, 1),
    }


def arrival(zc, rel=0.01) -> float | None:
    """The time after which z_center stays within rel x |final| of its final value (None if it
    never does before the last sample, e.g. a swing)."""
    t = np.array([a for a, _ in zc])
    y = np.array([b for _, b in zc])
    off = np.abs(y - y[-1]) > rel * abs(y[-1])
    if not off.any():
        return float(t[0])
    k = len(y) - int(np.argmax(off[::-1]))
    return float(t[k]) if k < len(y) - 1 else None


def summary(path) -> None:
    """One line per run of swing_transfer.jsonl."""
    for line in Path(path).read_text().splitlines():
        r = json.loads(line)
        lo, hi = r["z_center_range_last_third"]
        t_in = arrival(r["z_center"])
        end = (
            f"within 1 % of z_center {r['z_center'][-1][1]:+.4f} from t = {t_in:g}"
            if t_in is not None
            else "swinging"
        )
        print(
            f"{r['cell']}, {r['panel_scheme']}: {r['sign_changes_last_third']} sign changes in the last third, "
            f"z_center {lo:+.3f} .. {hi:+.3f}; {end} ({r['cpu_s']:.0f} CPU s)"
        )


def main(argv=None):
    from solver.case import Case
    from solver.study.outcomes import open_run

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--t", type=float, default=150.0, help="time units from the start (default 150)")
    ap.add_argument("--results", default="results", help="the results folder with the census runs")
    ap.add_argument("--out", default=str(HERE / "swing_transfer.jsonl"))
    ap.add_argument("--summary", action="store_true", help="print the runs of --out and exit")
    a = ap.parse_args(argv)
    if a.summary:
        return summary(a.out)
    with open(a.out, "a") as fh:
        for cell, rid in SWINGS.items():
            ds = open_run(Path(a.results) / "runs" / f"{rid}.zarr")
            base = Case.from_dict(json.loads(ds.attrs["case"])).to_dict()
            t_turn, u = turning_point(ds, t_from=float(ds["t"].values[-1]) - 100.0)
            for scheme in SCHEMES:
                case = Case.from_dict({**base, "panel_scheme": scheme})
                res = run_from(case, u, a.t)
                line = {
                    "cell": cell,
                    "from_run": rid,
                    "t_turn": t_turn,
                    "panel_scheme": scheme,
                    "n": [case.n_chord, case.n_span],
                    "t_run": a.t,
                    **res,
                }
                fh.write(json.dumps(line) + "\n")
                fh.flush()
                print(
                    f"{cell} from {rid} t = {t_turn:.1f} on {scheme}: "
                    f"{res['sign_changes_last_third']} sign changes of z_center in the last third, "
                    f"range {res['z_center_range_last_third']}, |dz/dt| {res['max_dzdt_end']:.1e} "
                    f"({res['cpu_s']} CPU s)",
                    flush=True,
                )


if __name__ == "__main__":
    main()
