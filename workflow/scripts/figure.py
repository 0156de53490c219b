"""Rule figure: the figure of one scene (solver.study.figures.draw_scene)."""

import contextlib
import json

import pandas as pd

from solver.study.attractor_figures import load_inputs
from solver.study.figures import draw_scene
from solver.study.stability_scene import load_results

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    spec = json.loads(sm.params.spec)
    table = pd.read_csv(sm.input.table)
    stores = {s.rsplit("/", 1)[-1][: -len(".zarr")]: s for s in sm.input.stores}
    checks = pd.read_csv(sm.input.checks[0]) if sm.input.checks else None  # paper_check scenes
    lines = load_results(sm.input.lines) if sm.input.lines else None  # eigen scenes
    attractors = load_inputs(sm.input.attractors) if sm.input.attractors else None  # attractors scenes
    draw_scene(spec, table, stores.get, out=sm.output[0], checks=checks, lines=lines, attractors=attractors)
    print(f"drew {spec['kind']} of {len(spec['runs'])} {'points' if lines else 'runs'}")
