"""Rule runs_index: results/tables/runs.csv (run id -> scenes, every Case field, estimated cost)."""

import contextlib

from solver.study.scenes import Sweep

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    sweep = Sweep(sm.config)
    sweep.runs_table().to_csv(sm.output[0], index=False)
    print(
        f"{len(sweep.runs)} runs in {len(sweep.scenes)} scenes; estimated {sweep.total_cpu_hours():.2f} CPU hours"
    )
