"""Rule classify: one outcome row (JSON) from a run store (solver.study.outcomes.classify)."""

import contextlib
import json

from solver.store import quarantine_store, verify_store
from solver.study.outcomes import classify

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    problem = verify_store(sm.input[0], sm.wildcards.run_id, deep=True)
    if problem:  # never tabulate a damaged run: move it aside so that the next invocation reruns it
        dest = quarantine_store(sm.input[0], problem)
        raise RuntimeError(
            f"run store {sm.input[0]} is corrupt ({problem}); moved to {dest}; "
            "run the workflow again to recompute it"
        )
    row = classify(sm.input[0], params=dict(sm.params.classify))
    row["run_id"] = row.get("run_id") or sm.wildcards.run_id
    with open(sm.output[0], "w") as fh:
        json.dump(row, fh, indent=1, allow_nan=False)
    print(json.dumps(row))
