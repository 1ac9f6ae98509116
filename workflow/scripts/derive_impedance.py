# The derive_impedance job (workflow/rules/): Snakemake runs this script with its `snakemake` object.
from gaitstats.workflow.entrypoints import derive_impedance

derive_impedance(snakemake)  # noqa: F821 (set by Snakemake)
