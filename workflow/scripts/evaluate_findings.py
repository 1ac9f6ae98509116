# The evaluate_findings job (workflow/rules/): Snakemake runs this script with its `snakemake` object.
from gaitstats.workflow.entrypoints import evaluate_findings

evaluate_findings(snakemake)  # noqa: F821 (set by Snakemake)
