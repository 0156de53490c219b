"""The runs of a probe config (swing_28x56.yaml, hump_28x56.yaml), one row each, from their stores.

A probe starts a cell on one attractor (``ic: state``) and asks whether it stays there: a run that
settles (stop reason ``settled``) sits on a stable steady state, whose leading growth rate the
settled check's engine measured (``settled_rate``); a run that reaches t_end and keeps changing
sign of z_center is on a swing. Per run: its cell and lattice, the source (``start_run``,
``start_t``: empty for the source's last stored field), status, stop reason and the time
reached, z_center at the end, its range and its number of sign changes over the last 50 time
units, the settled check's rate, and the wall time (s).

    python studies/census-by-lattice/probe_runs.py studies/census-by-lattice/hump_28x56.yaml \
        [--results results] [--out studies/census-by-lattice/hump_28x56.csv]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

COLUMNS = [
    "run_id", "bc", "R1", "T0", "panel_scheme", "n_chord", "n_span", "start_run", "start_t",
    "status", "stop_reason", "t_reached", "z_center_end", "z_center_min_last50",
    "z_center_max_last50", "sign_changes_last50", "settled_rate", "wall_s",
]  # fmt: skip


def probe_row(run_id: str, case, store) -> dict:
    """One row (module doc) from a run's Case and its open store (xarray Dataset)."""
    t = store["t"].values
    zc = store["z_center"].values
    last = t >= t[-1] - 50.0
    s = np.sign(zc[last])
    s = s[s != 0]
    settle = json.loads(store.attrs.get("settle") or "{}")
    tested = settle.get("tested") or []
    settled = store.attrs.get("stop_reason") == "settled"
    return {
        "run_id": run_id,
        "bc": case.bc,
        "R1": case.R1,
        "T0": case.T0,
        "panel_scheme": case.panel_scheme,
        "n_chord": case.n_chord,
        "n_span": case.n_span,
        "start_run": case.start_run,
        "start_t": case.start_t,
        "status": store.attrs.get("status"),
        "stop_reason": store.attrs.get("stop_reason"),
        "t_reached": float(store.attrs.get("t_reached")),
        "z_center_end": float(zc[-1]),
        "z_center_min_last50": float(zc[last].min()),
        "z_center_max_last50": float(zc[last].max()),
        "sign_changes_last50": int(np.count_nonzero(np.diff(s))),
        "settled_rate": float(tested[-1][1]) if settled and tested else None,
        "wall_s": round(float(store.attrs.get("wall_time"))),
    }


def main(argv=None):
    import pandas as pd
    import xarray as xr

    from solver.study.scenes import Sweep, load_config

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("config")
    ap.add_argument("--results", default="results", help="the results folder with the probe's runs")
    ap.add_argument("--out", default=None, help="CSV to write (default: print)")
    a = ap.parse_args(argv)
    rows, missing = [], []
    for sc in Sweep(load_config(a.config)).scenes.values():
        for r in sc.runs:
            path = Path(a.results) / "runs" / f"{r.run_id}.zarr"
            if not path.exists():
                missing.append(f"{sc.name} {r.run_id}")
                continue
            rows.append(probe_row(r.run_id, r.case, xr.open_zarr(path)))
    df = pd.DataFrame(rows, columns=COLUMNS)
    if a.out:
        df.to_csv(a.out, index=False)
        print(f"wrote {a.out}: {len(df)} runs")
    else:
        print(df.to_string(index=False))
    for m in missing:
        print(f"not run: {m}")


if __name__ == "__main__":
    main()
