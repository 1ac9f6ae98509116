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
cores: 8                         # CPUs of the widest cluster job (a group); caps threads too
latency-wait: 60                 # s to wait for outputs to appear on a shared file system
rerun-incomplete: true
printshellcmds: true
slurm-init-seconds-before-status-checks: 20   # s before the first sacct; plugin default 40
slurm-logdir: results/logs/slurm               # sbatch logs; kept only for failed jobs

# No cpus_per_task here: the plugin then asks for each job's threads, which `cores` caps.
# A default cpus_per_task is summed over a group's parallel jobs with no cap (3 one-CPU
# jobs became one 3-CPU request that a 2-CPU node can never run: PENDING, PartitionConfig).
default-resources:
  runtime: 10                    # min
  mem_mb: 2000
  ?if os.environ.get("SBATCH_PARTITION"):
    slurm_partition: ?os.environ["SBATCH_PARTITION"]
  ?if os.environ.get("SBATCH_ACCOUNT"):
    slurm_account: ?os.environ["SBATCH_ACCOUNT"]

set-resources:
  # the per-subject (process_<subject>) and per-study (analyse_<study>) rules are named after
  # the subject or study, so they take the default resources above; a long study can be given
  # more with, for example, --set-resources analyse_brace:runtime=60
  write_provenance: {runtime: 10, mem_mb: 1000}
  evaluate_findings: {runtime: 10, mem_mb: 1000}

# The per-subject jobs share the group `subjects` (set in workflow/rules/subjects.smk). They do
# not depend on each other, so each is one component; group-components bundles that many into
# one cluster job, which asks for `cores` CPUs, runs up to that many subjects at once, and
# requests a runtime of (subjects / cores, rounded up) x the default runtime.
group-components:
  subjects: 20
