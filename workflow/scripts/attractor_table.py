"""Rule attractor_table: results/tables/attractors.csv, one row per attractor of every cell of the
attractors scenes (solver.study.attractors.attractor_table)."""

import contextlib
import json

from solver.study.attractors import attractor_table, load_results

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    specs = json.loads(sm.params.specs)
    tables = {s.rsplit("/", 1)[-1][: -len(".csv")]: s for s in sm.input.tables}
    df = attractor_table(specs, tables, load_results(sm.input.cells), params=dict(sm.params.classify))
    df.to_csv(sm.output[0], index=False)
    print(df.to_string())
