"""Rule attractor_figure: the figure of one cell of an attractors scene
(solver.study.attractor_figures.draw_cell_file)."""

import contextlib
import json

from solver.study.attractor_figures import draw_cell_file, load_inputs

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    spec = json.loads(sm.params.spec)
    stores = {s.rsplit("/", 1)[-1][: -len(".zarr")]: s for s in sm.input.stores}
    draw_cell_file(spec, sm.wildcards.cell_id, stores.get, load_inputs(sm.input.attractors), sm.output[0])
    print(f"drew cell {sm.wildcards.cell_id} of {spec['name']}")
