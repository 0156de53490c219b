"""The paper-check claims evaluated on run stores of any resolution (issue 10): does a refined run
of a checked point give the paper's class?

    python studies/large-amplitude-cells/paper_check_stores.py STORE.zarr [STORE.zarr ...] \\
        [--config config/paper_check.yaml] [--free panel_scheme ...] [--out studies/large-amplitude-cells/F.csv]

A store matches a claim's point when its case equals the point's case up to the resolution
(n_chord, n_span), the bookkeeping fields t_end, output_every and checkpoint_every, and the
Case fields named by ``--free`` (e.g. panel_scheme: another lattice of the same point); each
match is checked exactly as the pipeline checks it (solver.study.paper_check.check_scene, the
classifier's default thresholds); the classifier's late window is that of the store's own
record (the last 30 % of its t_end). One row per check (the columns of
results/tables/paper_check.csv, then the store's panel_scheme and chord_clustering); a store
that matches no point is reported and skipped.
"""

import argparse
import dataclasses
import json
import sys

import pandas as pd

from solver import Case
from solver.study.outcomes import classify, open_run
from solver.study.paper_check import TABLE_COLUMNS, case_summary, check_scene
from solver.study.scenes import Sweep

#: fields a refined run of a checked point may change
FREE = ("n_chord", "n_span", "t_end", "output_every", "checkpoint_every")


def _key(case: Case, free=()) -> Case:
    fields = Case.__dataclass_fields__
    return dataclasses.replace(case, **{f: fields[f].default for f in (*FREE, *free)})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("stores", nargs="+")
    ap.add_argument("--config", default="config/paper_check.yaml")
    ap.add_argument(
        "--free",
        nargs="*",
        default=(),
        metavar="FIELD",
        help="further Case fields a store may change (e.g. panel_scheme)",
    )
    ap.add_argument("--out", default=None, help="CSV (default: print the table)")
    a = ap.parse_args()
    unknown = [f for f in a.free if f not in Case.__dataclass_fields__]
    if unknown:
        ap.error(f"--free: not Case fields: {', '.join(unknown)}")
    sweep = Sweep.from_config(a.config)
    points = [
        (sc, entry, run)
        for sc in sweep.scenes.values()
        if sc.kind == "paper_check"
        for entry, run in zip(sc.claims, sc.runs)
    ]
    rows = []
    for path in a.stores:
        ds = open_run(path)
        try:
            case = Case.from_dict(json.loads(ds.attrs["case"]))
            key = _key(case, a.free)
            hits = [(sc, entry, run) for sc, entry, run in points if _key(run.case, a.free) == key]
            row = classify(ds) if hits else None
        finally:
            ds.close()
        if not hits:
            print(f"{path}: matches no checked point of {a.config}", file=sys.stderr)
            continue
        for sc, entry, _run in hits:
            spec = {"name": sc.name, "claims": [{**entry, "run_id": case.run_id, "case": case_summary(case)}]}
            rows += [
                {**r, "panel_scheme": case.panel_scheme, "chord_clustering": case.chord_clustering}
                for r in check_scene(spec, pd.DataFrame([row]), lambda rid, p=path: p)
            ]
    df = pd.DataFrame(rows, columns=[*TABLE_COLUMNS, "panel_scheme", "chord_clustering"])
    if a.out:
        df.to_csv(a.out, index=False)
    with pd.option_context("display.width", 200, "display.max_colwidth", 48):
        print(
            df[
                [
                    "claim_id",
                    "panel_scheme",
                    "resolution",
                    "expected",
                    "measured",
                    "verdict",
                    "status",
                    "t_reached",
                ]
            ].to_string(index=False)
        )


if __name__ == "__main__":
    main()
