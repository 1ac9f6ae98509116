"""Draw the figures of one job (gaitstats.figures.catalog, gaitstats.workflow.figures)."""

from gaitstats.workflow.figures import render_figures
from gaitstats.workflow.joblog import job_log

with job_log(snakemake.log[0]):
    render_figures(snakemake.params.figures)
