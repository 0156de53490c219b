# One outcome row per run, from its store (solver.study.outcomes.classify).


rule classify:
    input:
        "results/runs/{run_id}.zarr",
    output:
        "results/outcomes/{run_id}.json",
    params:
        classify=classify_params(),
    log:
        "results/logs/classify/{run_id}.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/classify.py"
