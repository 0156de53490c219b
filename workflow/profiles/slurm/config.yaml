# Cluster runs: snakemake --executor slurm --profile workflow/profiles/slurm
# One SLURM job per run (rule simulate); its runtime (minutes) and mem_mb come from the cost model
# solver.study.cost.estimate_runtime_minutes (x safety_factor, x attempt on a retry); classify, tables
# and figures run on the submitting node (localrules).
executor: slurm
jobs: 200                 # jobs queued at once
local-cores: 4
keep-going: true
rerun-incomplete: true
retries: 2                # a run killed at its time limit resumes from its checkpoint (longer limit)
latency-wait: 60
show-failed-logs: true
rerun-triggers: [mtime, params, input]
default-resources:
  slurm_partition: "standard"   # edit for your cluster (or pass --default-resources slurm_partition=...)
  # slurm_account: "myaccount"
  runtime: 30
  mem_mb: 2000
