"""Render one thesis figure (gaitstats.figures.render.render_figure)."""

from gaitstats.figures.render import render_figure
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    render_figure(snakemake.params.module, dict(snakemake.input.items()), pdf_path=snakemake.output.pdf,
                  png_path=snakemake.output.png, data_path=snakemake.output.data)
