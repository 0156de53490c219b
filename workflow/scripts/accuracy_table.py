"""Rule accuracy_table: errors against the reference variant of an accuracy scene (solver.study.accuracy)."""

import contextlib
import json

import pandas as pd

from solver.study.accuracy import error_table

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    spec = json.loads(sm.params.spec)
    stores = {s.rsplit("/", 1)[-1][: -len(".zarr")]: s for s in sm.input.stores}
    df = error_table(spec, pd.read_csv(sm.input.table), stores.get)
    df.to_csv(sm.output[0], index=False)
    print(df.to_string())
