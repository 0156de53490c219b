"""Rule simulate: run one case and store it (thin wrapper; see workflow/rules/simulate.smk)."""

import contextlib
import importlib
import os
import time
import traceback

os.environ.setdefault("NUMBA_NUM_THREADS", str(snakemake.threads))  # noqa: F821 (before numba)

from solver.case import Case  # noqa: E402
from solver.store import error_dataset, write_store  # noqa: E402

sm = snakemake  # noqa: F821
out = sm.output[0]
case = Case.from_dict(dict(sm.params.case))
target = sm.config.get("simulator") or "solver:simulate"
on_error = sm.config.get("on_error") or "fail"

with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    print(f"run {case.run_id} with {target}: {case.to_dict(drop_defaults=True)}", flush=True)
    mod, fn = target.split(":")
    simulate = getattr(importlib.import_module(mod), fn)
    kw = {}
    if case.stop == "settled" and target == "solver:simulate":
        # the runs of one cell share their tested steady states (solver.simulation.simulate)
        from solver.study.attractors import cell_key

        kw["steady_cache"] = os.path.join(
            os.path.dirname(os.path.dirname(out)), "steady_cache", cell_key(case)
        )
    if case.ic == "state":  # the stored run it starts from (rule input start)
        kw["start"] = sm.input.start[0]
    t0 = time.perf_counter()
    try:
        ds = simulate(case, store=out, progress=False, **kw)
    except Exception as err:
        traceback.print_exc()
        if on_error != "record":
            raise
        ds = error_dataset(case, f"{type(err).__name__}: {err}", time.perf_counter() - t0)
        write_store(ds, out)
    if not os.path.isdir(out):
        write_store(ds, out)
    a = ds.attrs
    print(
        f"status={a.get('status')} stop_reason={a.get('stop_reason')} t_reached={a.get('t_reached')} "
        f"steps={a.get('n_steps')} iterations={a.get('n_iterations')} wall={a.get('wall_time')}",
        flush=True,
    )
    if a.get("reason"):
        print(f"reason: {a['reason']}", flush=True)
