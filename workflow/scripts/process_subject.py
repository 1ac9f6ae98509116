# The process_subject job (workflow/rules/): Snakemake runs this script with its `snakemake` object.
from gaitstats.workflow.entrypoints import process_subject

process_subject(snakemake)  # noqa: F821 (set by Snakemake)
