"""Rule figure: the figure of one scene (solver.study.figures.draw_scene)."""

import contextlib
import json

import pandas as pd

from solver.study.figures import draw_scene

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    spec = json.loads(sm.params.spec)
    table = pd.read_csv(sm.input.table)
    stores = {s.rsplit("/", 1)[-1][: -len(".zarr")]: s for s in sm.input.stores}
    checks = pd.read_csv(sm.input.checks[0]) if sm.input.checks else None  # paper_check scenes
    draw_scene(spec, table, stores.get, out=sm.output[0], checks=checks)
    print(f"drew {spec['kind']} of {len(spec['runs'])} runs")
