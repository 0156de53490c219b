"""Rule attractor_branch: the steady branch of an attractors scene along its line, with the
stability of every point (solver.study.attractors.compute_branch)."""

import contextlib
import json
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one job per core: no spinning BLAS threads

from solver.study.attractors import compute_branch  # noqa: E402

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    plan = json.loads(sm.params.plan)
    with open(sm.input.cell) as fh:
        result = json.load(fh)
    df = compute_branch(plan, result, progress=lambda msg: print(msg, flush=True))
    tmp = sm.output[0] + ".tmp"
    df.to_csv(tmp, index=False)
    os.replace(tmp, sm.output[0])
    a = df.attrs
    print(
        f"{a['status']}: {len(df)} points in {plan['axis']} from {a['start'] or '(no state)'}, "
        f"{a['wall_s']:.1f} s" + (f" ({a['reason']})" if a["reason"] else "")
    )
