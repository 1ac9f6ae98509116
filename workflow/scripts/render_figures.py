"""Draw the figures of one job (gaitstats.figures.catalog, gaitstats.workflow.figures)."""

from gaitstats.figures import catalog
from gaitstats.workflow.figures import render_figure
from gaitstats.workflow.joblog import job_log

with job_log(snakemake.log[0]):
    specs = {spec.name: spec for spec in catalog.FIGURES}
    for name in snakemake.params.figures:
        spec, files = specs[name], catalog.figure_files(specs[name])
        render_figure(spec.module, catalog.figure_inputs(spec), pdf_path=files["pdf"], png_path=files["png"],
                      data_path=files["data"])
