"""Whole runs of item 3's light FRFR cells from t = 0 under predictor orders / fluid updates
(issue 10; studies/time-stepping/README.md, "The predictor (solver 0.8: order 2 again)";
docs/findings/predictor-instability.md).

    python studies/time-stepping/light_runs.py --R1 -2 -1.5 -1 --orders 2 4 [--t-end 40] [--n 20x40]
    python studies/time-stepping/light_runs.py --R1 -2 --orders 4 --case-kw '{"fluid_update": "iterate"}' \
        --t-end 32

FRFR, chi = 1, nu = 0.5, T0 = 10^-0.5, skewed start (--ic symmetric: the paper's other start,
fig. 4 (b, d, f)), Case defaults otherwise. Prints per run the status, the rejected steps
(count, first time, reasons), the iterations a step (all, t > 20), the finite-difference
Jacobians, z_center and z_asymm every SERIES_EVERY time units and the wall time. Run the orders
of one cell side by side (two processes) to compare their times.
"""

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

#: time units between the printed z_center / z_asymm values
SERIES_EVERY = 25.0


def run(lr1, order, n, t_end, case_kw, store=None, ic="skewed"):
    from solver import Case, simulate

    nc, ns = (int(x) for x in n.split("x"))
    c = Case(
        bc="FRFR",
        ic=ic,
        R1=10**lr1,
        T0=10**-0.5,
        nu=0.5,
        chi=1.0,
        output_every=10,
        n_chord=nc,
        n_span=ns,
        t_end=t_end,
        predictor_order=order,
        **case_kw,
    )
    t0 = time.perf_counter()
    ds = simulate(c, store=store)
    it, ts = ds["iterations"].values, ds["t_step"].values
    t, zc, za = ds.t.values, ds["z_center"].values, ds["z_asymm"].values
    every = max(1, int(round(SERIES_EVERY / (c.dt * c.output_every))))
    return {
        "what": "light_run",
        "ic": ic,
        "log10_R1": lr1,
        "predictor_order": order,
        "n": n,
        "case_kw": case_kw,
        "status": ds.attrs["status"],
        "t_reached": ds.attrs["t_reached"],
        "n_rejected": ds.attrs["n_rejected"],
        "reasons": json.loads(ds.attrs["rejection_reasons"]),
        "first_rejection": float(ds["rejected_t"].values[0]) if ds.attrs["n_rejected"] else None,
        "iters_per_step": round(float(it.mean()), 2),
        "iters_t>20": round(float(it[ts > 20].mean()), 2) if (ts > 20).any() else None,
        "n_fd": ds.attrs["n_fd_jacobians"],
        "z_center": [(round(float(a)), round(float(b), 4)) for a, b in zip(t[::every], zc[::every])],
        "z_asymm": [(round(float(a)), f"{b:.1e}") for a, b in zip(t[::every], za[::every])],
        "wall_s": round(time.perf_counter() - t0, 1),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--R1", nargs="*", type=float, default=[-2.0], help="log10 R1 (several)")
    ap.add_argument("--orders", nargs="*", type=int, default=[2, 4])
    ap.add_argument("--t-end", type=float, default=40.0)
    ap.add_argument("--n", default="20x40")
    ap.add_argument("--ic", default="skewed", choices=["skewed", "symmetric"])
    ap.add_argument("--case-kw", default="{}", help="other Case fields, as JSON")
    ap.add_argument("--store", default=None, help="directory for the trajectories")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    case_kw = json.loads(a.case_kw)
    for lr1 in a.R1:
        for order in a.orders:
            store = f"{a.store}/{a.ic}_R1_{lr1}_order{order}.zarr" if a.store else None
            emit(run(lr1, order, a.n, a.t_end, case_kw, store, a.ic), out)


if __name__ == "__main__":
    main()
