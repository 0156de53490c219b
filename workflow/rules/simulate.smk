import sys

# One job per run id. Numerical failure is data (the store records the status); only a crash of
# the tooling fails the job (config on_error: record turns a simulator exception into an
# "error" store too).


rule jit_warmup:
    output:
        touch("results/.jit_warmup"),
    params:
        python=sys.executable,
    log:
        "results/logs/jit_warmup.log",
    conda:
        "../../environment.yml"
    shell:
        "{params.python} -m solver.warmup > {log} 2>&1"


rule simulate:
    input:
        ancient("results/.jit_warmup"),
        start=start_store,
    output:
        directory("results/runs/{run_id}.zarr"),
    params:
        case=case_params,
    log:
        "results/logs/simulate/{run_id}.log",
    benchmark:
        "results/benchmarks/simulate/{run_id}.tsv"
    threads: config.get("threads_per_run", 1)
    resources:
        runtime=lambda wc, attempt: SWEEP.runtime_minutes(wc.run_id, attempt),
        mem_mb=lambda wc: SWEEP.mem_mb(wc.run_id),
    conda:
        "../../environment.yml"
    script:
        "../scripts/simulate.py"
