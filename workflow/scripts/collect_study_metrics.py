"""One table of the metrics of every trial of a study (gaitstats.pipeline.collect_study_metrics)."""

from gaitstats import pipeline
from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    tables = [read_table(path) for path in snakemake.input]
    write_table(pipeline.collect_study_metrics(tables, snakemake.wildcards.study, snakemake.config),
                snakemake.output[0])
