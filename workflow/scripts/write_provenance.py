# The write_provenance job (workflow/rules/): Snakemake runs this script with its `snakemake` object.
from gaitstats.workflow.entrypoints import write_provenance

write_provenance(snakemake)  # noqa: F821 (set by Snakemake)
