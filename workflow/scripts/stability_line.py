"""Rule stability_line: the leading modes along one line of an eigen scene and its crossings
(solver.study.stability_scene.compute_line)."""

import contextlib
import json
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one job per core: no spinning BLAS threads

from solver.study.stability_scene import compute_line  # noqa: E402

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    line = json.loads(sm.params.line)
    out = compute_line(line, progress=lambda msg: print(msg, flush=True))
    tmp = sm.output[0] + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(out, fh, indent=1)
    os.replace(tmp, sm.output[0])
    print(f"{len(out['points'])} points, {len(out['crossings'])} crossings")
