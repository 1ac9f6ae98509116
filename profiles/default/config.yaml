# Used automatically by `snakemake` in this folder (Snakemake picks profiles/default).
# A run that was killed leaves incomplete outputs; re-running simply redoes those jobs.
rerun-incomplete: true
