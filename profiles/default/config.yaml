# Used automatically by `snakemake` in this folder (Snakemake picks workflow/profiles/default).
# A run that was killed leaves incomplete outputs; re-running simply redoes those jobs.
rerun-incomplete: true
# No input checksums in Snakemake's job records: it would read every input of a job once per
# output when the job ends (write_provenance: 570 inputs x 13 outputs, 1.1 s on one core at the
# end of every run; benchmarks/README.md). Without them a job whose input was rewritten with
# identical bytes re-runs instead of being skipped; new and changed inputs re-run as before.
max-checksum-file-size: 0
# Each job's run: block runs in a thread of Snakemake's own process and hands the job to the
# run's pre-imported worker (gaitstats.workflow.worker.run_rule): no Python process per job.
# Without this, Snakemake would start a whole Snakemake process for each run: job.
force-use-threads: true
# The scheduler's integer programme (when more jobs are ready than cores) solved in-process by
# HiGHS (highspy, in environment.lock) instead of a CBC process forked from Snakemake's 170-MB
# process, which also writes its problem to /tmp: the demo's 24 solves took 0.33 s of
# Snakemake's main thread with CBC and 0.15 s with HiGHS (cProfile of a cold run;
# benchmarks/README.md). Same objective, same constraints.
scheduler-ilp-solver: HiGHS
