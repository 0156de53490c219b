"""Rules tabulate and tabulate_scene: outcome rows joined with run parameters (see README.md)."""

import contextlib
import json

from solver.study.tables import outcome_table

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    spec = json.loads(sm.params.spec) if sm.rule == "tabulate_scene" else None
    table = outcome_table(sm.input.outcomes, sm.input.runs, list(sm.params.columns), spec=spec)
    table.to_csv(sm.output[0], index=False)
    print(f"{len(table)} rows, {len(table.columns)} columns")
