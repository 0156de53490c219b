"""Rules tabulate, tabulate_scene and crossing_table: outcome rows joined with run parameters;
for an eigen scene the rows of its lines (see README.md, docs/user-guide/outputs.md, "Tables and
their columns" and "Eigen scenes")."""

import contextlib
import json

from solver.study.stability_scene import crossing_table, load_results, point_table
from solver.study.tables import outcome_table

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    spec = json.loads(sm.params.spec) if sm.rule in ("tabulate_scene", "crossing_table") else None
    if spec is not None and "lines" in spec:
        results = load_results(sm.input.lines)
        if sm.rule == "crossing_table" or spec["kind"] == "stability_boundary":
            table = crossing_table(spec, results)
        else:
            table = point_table(spec, results)
    else:
        table = outcome_table(sm.input.outcomes, sm.input.runs, list(sm.params.columns), spec=spec)
    table.to_csv(sm.output[0], index=False)
    print(f"{len(table)} rows, {len(table.columns)} columns")
