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
