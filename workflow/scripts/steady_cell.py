"""Rule steady_cell: one cell's steady states and their stability (solver.study.attractors.compute_cell)."""

import contextlib
import json
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one job per core: no spinning BLAS threads

from solver.study.attractors import compute_cell  # noqa: E402

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    cell = json.loads(sm.params.cell)
    stores = {s.rsplit("/", 1)[-1][: -len(".zarr")]: s for s in sm.input.stores}
    outcomes = {}
    for path in sm.input.outcomes:
        with open(path) as fh:
            row = json.load(fh)
        outcomes[row["run_id"]] = row
    out = compute_cell(cell, stores.get, outcomes.get, progress=lambda msg: print(msg, flush=True))
    tmp = sm.output[0] + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(out, fh)
    os.replace(tmp, sm.output[0])
    print(f"{out['status']}: {len(out['states'])} steady states ({out.get('reason', '')})")
