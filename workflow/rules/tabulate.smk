# Index of runs, the table of all outcomes (one row per run) and one table per scene.


rule runs_index:
    output:
        "results/tables/runs.csv",
    params:
        digest=SWEEP.digest(),
    log:
        "results/logs/runs_index.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/runs_index.py"


rule tabulate:
    input:
        runs="results/tables/runs.csv",
        outcomes=expand("results/outcomes/{run_id}.json", run_id=RUN_IDS),
    output:
        "results/tables/outcomes.csv",
    params:
        columns=SWEEP.param_columns,
    log:
        "results/logs/tabulate.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/tabulate.py"


rule tabulate_scene:
    input:
        runs="results/tables/runs.csv",
        outcomes=scene_outcomes,
        lines=scene_lines,
    output:
        "results/tables/{scene}.csv",
    params:
        spec=scene_spec,
        columns=SWEEP.param_columns,
    log:
        "results/logs/tabulate/{scene}.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/tabulate.py"


rule accuracy_table:
    input:
        table="results/tables/{scene}.csv",
        stores=scene_stores,
    output:
        "results/tables/{scene}_errors.csv",
    params:
        spec=scene_spec,
    log:
        "results/logs/accuracy/{scene}.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/accuracy_table.py"


# The paper's claims of every paper_check scene against the outcomes (solver.study.paper_check).
# Built as an input of those scenes' figures (rule figure), so the default target makes it. With
# attractors scenes in the config, also against their census (results/tables/attractors.csv:
# the verdicts 'agree: coexisting attractor' and 'disagree: no such attractor'); without, the
# input is empty and the table is as before.
localrules:
    paper_check,


rule paper_check:
    input:
        tables=expand("results/tables/{scene}.csv", scene=PAPER_CHECK_SCENES),
        stores=paper_check_stores(),
        attractors=attractor_table_files(),
    output:
        "results/tables/paper_check.csv",
    params:
        specs=paper_check_specs(),
        classify=classify_params(),
    log:
        "results/logs/paper_check.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/paper_check.py"


# The crossings (root-found boundary) of an eigen stability_map scene; a stability_boundary scene's
# own table is its crossings.
rule crossing_table:
    input:
        lines=scene_lines,
    output:
        "results/tables/crossings/{scene}.csv",
    params:
        spec=scene_spec,
    log:
        "results/logs/tabulate/crossings/{scene}.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/tabulate.py"
