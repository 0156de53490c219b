# Attractors scenes (solver.study.attractors): their starts are ordinary runs (rules simulate,
# classify, tabulate_scene); per cell one engine job (Newton's steady states from the hump
# guesses and the runs' late states, and the modes about each: rule steady_cell), one table of
# every attractor (rule attractor_table) and of each cell's set of attractors by lattice (rule
# attractor_sets, solver.study.attractor_sets), one figure per cell (rule attractor_figure); per scene
# with plot.continuation one branch job (the steady branch along the line from its first cell's
# Newton state, with the stability of every point: rule attractor_branch); the scene's own figure
# is drawn by rule figure. Helpers: attractors_common.smk.


rule steady_cell:
    input:
        stores=cell_stores,
        outcomes=cell_outcomes,
    output:
        "results/attractors/{cell_id}.json",
    params:
        cell=cell_spec,
    log:
        "results/logs/attractors/{cell_id}.log",
    benchmark:
        "results/benchmarks/attractors/{cell_id}.tsv"
    resources:
        runtime=lambda wc, attempt: cell_runtime_minutes(CELLS[wc.cell_id], SWEEP.cost, attempt),
        mem_mb=2000,
    conda:
        "../../environment.yml"
    script:
        "../scripts/steady_cell.py"


rule attractor_branch:
    input:
        cell=branch_cell,
    output:
        "results/attractors/{scene}_branch.csv",
    params:
        plan=branch_params,
    wildcard_constraints:
        scene=BRANCH_SCENE_PATTERN,
    log:
        "results/logs/attractors/{scene}_branch.log",
    benchmark:
        "results/benchmarks/attractors/{scene}_branch.tsv"
    resources:
        runtime=lambda wc, attempt: branch_runtime_minutes(BRANCH_PLANS[wc.scene], SWEEP.cost, attempt),
        mem_mb=2000,
    conda:
        "../../environment.yml"
    script:
        "../scripts/attractor_branch.py"


rule attractor_table:
    input:
        tables=expand("results/tables/{scene}.csv", scene=ATTRACTOR_SCENES),
        cells=expand("results/attractors/{cell_id}.json", cell_id=list(CELLS)),
    output:
        "results/tables/attractors.csv",
    params:
        specs=json.dumps([SWEEP.scenes[s].spec() for s in ATTRACTOR_SCENES], sort_keys=True),
        classify=classify_params(),
        # the table's columns: a table written before a column was added is written again
        columns=",".join(table_columns()),
    log:
        "results/logs/attractor_table.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/attractor_table.py"


rule attractor_sets:
    input:
        "results/tables/attractors.csv",
    output:
        "results/tables/attractor_sets.csv",
    log:
        "results/logs/attractor_sets.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/attractor_sets.py"


rule attractor_figure:
    input:
        attractors=lambda wc: ["results/tables/attractors.csv", f"results/attractors/{wc.cell_id}.json"],
        stores=cell_stores,
    output:
        report(
            "results/figures/{scene}/{cell_id}.png",
            caption="../report/figure.rst",
            category="Attractors",
            labels={"scene": "{scene}", "cell": "{cell_id}"},
        ),
    params:
        spec=scene_spec,
    log:
        "results/logs/figure/{scene}/{cell_id}.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/attractor_figure.py"
