"""The provenance record of one results folder (gaitstats.methods.provenance)."""

from gaitstats import methods
from gaitstats.results import write_json
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    write_json(methods.provenance(snakemake.config, snakemake.params.raw, outputs=snakemake.input),
               snakemake.output[0])
