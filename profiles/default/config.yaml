# Used automatically by `snakemake` in this folder (Snakemake picks profiles/default).
# A run that was killed leaves incomplete outputs; re-running simply redoes those jobs.
rerun-incomplete: true
# One subject's bad data must not stop the other subjects' jobs: they all run, the group results wait for the
# failed ones, and the run ends naming each failed subject with its first error line (Snakefile, onerror).
keep-going: true
