"""Metrics of one trial (gaitstats.pipeline.compute_trial_metrics)."""

from gaitstats import pipeline
from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    subject, trial = pipeline.trial_context(snakemake.config, snakemake.wildcards.subject, snakemake.wildcards.trial)
    tables = {name: read_table(path) for name, path in snakemake.input.items()}
    write_table(pipeline.compute_trial_metrics(subject, trial, snakemake.config, **tables), snakemake.output[0])
