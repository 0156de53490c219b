"""Rule paper_check: results/tables/paper_check.csv, the paper's claims against the outcomes
(solver.study.paper_check)."""

import contextlib
import json

from solver.study.paper_check import paper_check_table, verdict_counts

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    specs = json.loads(sm.params.specs)
    tables = {s.rsplit("/", 1)[-1][: -len(".csv")]: s for s in sm.input.tables}
    stores = {s.rsplit("/", 1)[-1][: -len(".zarr")]: s for s in sm.input.stores}
    census = list(getattr(sm.input, "attractors", None) or [])  # the attractors table, if any
    df = paper_check_table(
        specs, tables, stores.get, params=dict(sm.params.classify), attractors=census[0] if census else None
    )
    df.to_csv(sm.output[0], index=False)
    print(f"{len(df)} checks of {df['claim_id'].nunique()} claims: {verdict_counts(df)}")
