# The render_figures job (workflow/rules/): Snakemake runs this script with its `snakemake` object.
from gaitstats.workflow.entrypoints import render_figures

render_figures(snakemake)  # noqa: F821 (set by Snakemake)
