__use_yte__: true
__definitions__:
  - import os
# gaitstats on a SLURM cluster with the official executor plugin (docs/slurm.md):
#   export SBATCH_PARTITION=<your partition> SBATCH_ACCOUNT=<your account>
#   snakemake --workflow-profile workflow/profiles/slurm
# Partition and account come from you, never from this file. They are read from the two
# variables sbatch itself honours, because a `--default-resources ...` on the command line
# (or in a --profile) replaces this profile's whole default-resources list, runtime and
# memory included. Rule names that do not exist (yet) are ignored by Snakemake.
executor: slurm
jobs: 100                        # cluster jobs queued or running at once
latency-wait: 60                 # s to wait for outputs to appear on a shared file system
rerun-incomplete: true
printshellcmds: true
slurm-init-seconds-before-status-checks: 20   # s before the first sacct; plugin default 40
slurm-logdir: results/logs/slurm               # sbatch logs; kept only for failed jobs

default-resources:
  runtime: 15                    # min: every per-trial step takes seconds
  mem_mb: 2000
  cpus_per_task: 1
  ?if os.environ.get("SBATCH_PARTITION"):
    slurm_partition: ?os.environ["SBATCH_PARTITION"]
  ?if os.environ.get("SBATCH_ACCOUNT"):
    slurm_account: ?os.environ["SBATCH_ACCOUNT"]

set-resources:                   # rules that read many trials at once
  collect_study_metrics: {runtime: 30, mem_mb: 4000}
  compute_stats: {runtime: 30, mem_mb: 4000}
  compute_lyapunov: {runtime: 60, mem_mb: 4000}
  render_figures: {runtime: 30, mem_mb: 4000}

# The many small per-subject and per-trial jobs share one group. Each subject's chain
# (validate, then every trial) is one connected component; group-components bundles that
# many components into one cluster job, which runs them one after the other on its 1 CPU.
groups:
  validate_subject: trials
  ingest_trial: trials
  filter_trial: trials
  detect_events: trials
  normalize_cycles: trials
  compute_trial_metrics: trials
group-components:
  trials: 20
