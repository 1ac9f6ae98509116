# The analyse_study job (workflow/rules/): Snakemake runs this script with its `snakemake` object.
from gaitstats.workflow.entrypoints import analyse_study

analyse_study(snakemake)  # noqa: F821 (set by Snakemake)
