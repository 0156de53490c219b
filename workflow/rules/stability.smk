# Eigen scenes (stability_map with method eigen, stability_boundary): one job per line of points
# that differ only in the scanned y (solver.study.stability_scene.compute_line); no runs.


rule stability_line:
    output:
        "results/stability/{line_id}.json",
    params:
        line=line_spec,
    log:
        "results/logs/stability/{line_id}.log",
    benchmark:
        "results/benchmarks/stability/{line_id}.tsv"
    resources:
        runtime=lambda wc, attempt: SWEEP.line_runtime_minutes(LINES[wc.line_id], attempt),
        mem_mb=2000,
    conda:
        "../../environment.yml"
    script:
        "../scripts/stability_line.py"
