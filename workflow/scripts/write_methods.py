"""The methods text and the provenance record of the run (gaitstats.methods)."""

from pathlib import Path

from gaitstats import methods
from gaitstats.results import write_json
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    Path(snakemake.output.methods).write_text(methods.methods_text(snakemake.config) + "\n", encoding="utf-8")
    write_json(methods.provenance(snakemake.config, snakemake.input), snakemake.output.provenance)
