"""Tables of a sweep: outcome rows (one JSON file per run) joined with the run parameters.

``results/tables/outcomes.csv`` holds every run, ``results/tables/<scene>.csv`` the runs of one
scene in scene order with its coordinates first; the columns are documented in
docs/user-guide/outputs.md, "Tables and their columns".
"""

from __future__ import annotations

import json

from .outcomes import COLUMNS

__all__ = ["outcome_table"]


def outcome_table(outcome_files, runs_csv, columns, spec=None):
    """Outcome rows (JSON files) joined with run parameters from ``runs.csv``.

    Without ``spec`` (outcomes.csv): run_id, scenes, the parameter ``columns``, :data:`COLUMNS`,
    one row per run in runs.csv order. With a scene ``spec`` (results/tables/<scene>.csv): one row
    per scene run in scene order, its coordinates (axes and point fields) first.
    """
    import pandas as pd

    rows = {}
    for path in outcome_files:
        with open(path) as fh:
            row = json.load(fh)
        rows[row["run_id"]] = row
    runs = pd.read_csv(runs_csv, dtype={"run_id": str})
    cols = [c for c in columns if c in runs.columns]
    params = runs.set_index("run_id")
    if spec is None:
        ids = [r for r in runs["run_id"] if r in rows]
        head = pd.DataFrame({"run_id": ids, "scenes": [params.at[r, "scenes"] for r in ids]})
        lead_cols = []
    else:
        ids = [rid for rid, _ in spec["runs"]]
        lead_cols = [c for c in spec["coords"] if c in params.columns]
        # coordinates as the cases have them (a point that leaves a field out has its default)
        head = pd.concat(
            [pd.DataFrame({"run_id": ids}), params.loc[ids, lead_cols].reset_index(drop=True)], axis=1
        )
    rest = [c for c in cols if c not in lead_cols]
    body = params.loc[ids, rest].reset_index(drop=True) if ids else pd.DataFrame(columns=rest)
    outc = pd.DataFrame([{c: rows.get(r, {}).get(c) for c in COLUMNS} for r in ids], columns=COLUMNS)
    return pd.concat([head.reset_index(drop=True), body, outc], axis=1)
