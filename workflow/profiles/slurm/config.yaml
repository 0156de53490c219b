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
# Tested on a real (single-node) SLURM: tests/cluster, docs/user-guide/cluster.md. Edit the partition and
# account here (or in a copy of this folder). A --default-resources on the command line REPLACES
# this whole block (runtime and mem_mb fall back to none / 1000 MB for jit_warmup), so repeat
# every key there. Set slurm_account where your site requires one: the plugin's guess (sacct)
# fails and it then submits without -A.
default-resources:
  slurm_partition: "standard"
  # slurm_account: "myaccount"
  runtime: 30               # minutes; rule simulate sets its own from the cost model
  mem_mb: 2000
