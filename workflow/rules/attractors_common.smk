# Helpers of the attractors scenes' rules (workflow/rules/attractors.smk) and of rule figure
# (attractor_inputs_of): the cells of every attractors scene (solver.study.attractors).
import json

from solver.study.attractors import branch_plan, branch_runtime_minutes, cell_runtime_minutes, table_columns

ATTRACTOR_SCENES = [s for s in SCENES if SWEEP.scenes[s].kind == "attractors"]
CELL_IDS = {s: [c["id"] for c in SWEEP.scenes[s].cells()] for s in ATTRACTOR_SCENES}
CELLS = {c["id"]: c for s in ATTRACTOR_SCENES for c in SWEEP.scenes[s].cells()}
# the scenes with plot.continuation: the plan of each one's branch job (attractors.smk)
BRANCH_PLANS = {s: p for s in ATTRACTOR_SCENES if (p := branch_plan(SWEEP.scenes[s])) is not None}
# the branch job's {scene} wildcard: those scenes only (a pattern that matches nothing without any)
BRANCH_SCENE_PATTERN = "|".join(BRANCH_PLANS) or "(?!)"


wildcard_constraints:
    cell_id="[0-9a-f]{16}",


def cell_run_ids(wildcards):
    return [rid for rid, _ in CELLS[wildcards.cell_id]["runs"]]


def cell_stores(wildcards):
    return expand("results/runs/{run_id}.zarr", run_id=cell_run_ids(wildcards))


def cell_outcomes(wildcards):
    return expand("results/outcomes/{run_id}.json", run_id=cell_run_ids(wildcards))


def cell_spec(wildcards):
    return json.dumps(CELLS[wildcards.cell_id], sort_keys=True)


def attractor_table_files():
    """results/tables/attractors.csv and attractor_sets.csv, where the config has attractors scenes."""
    return ["results/tables/attractors.csv", "results/tables/attractor_sets.csv"] if ATTRACTOR_SCENES else []


def attractor_figure_files():
    """results/figures/<scene>/<cell_id>.png of every attractors scene."""
    return [f"results/figures/{s}/{cid}.png" for s in ATTRACTOR_SCENES for cid in CELL_IDS[s]]


def branch_params(wildcards):
    return json.dumps(BRANCH_PLANS[wildcards.scene], sort_keys=True)


def branch_cell(wildcards):
    """The branch starts from the line's first cell's engine result."""
    return f"results/attractors/{BRANCH_PLANS[wildcards.scene]['cell']}.json"


def attractor_inputs_of(wildcards):
    """The figure of an attractors scene draws results/tables/attractors.csv and its cells'
    engine results, and with plot.continuation its branch; other kinds need nothing more."""
    if SWEEP.scenes[wildcards.scene].kind != "attractors":
        return []
    branch = [f"results/attractors/{wildcards.scene}_branch.csv"] if wildcards.scene in BRANCH_PLANS else []
    return (
        ["results/tables/attractors.csv"]
        + expand("results/attractors/{cell_id}.json", cell_id=CELL_IDS[wildcards.scene])
        + branch
    )
