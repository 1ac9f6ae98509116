"""Read the raw files of one trial onto one clock (gaitstats.pipeline.ingest_trial)."""

from gaitstats import pipeline
from gaitstats.results import write_json, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    subject, trial = pipeline.trial_context(snakemake.config, snakemake.wildcards.subject, snakemake.wildcards.trial)
    signals, grf, report = pipeline.ingest_trial(subject, trial, snakemake.config)
    write_table(signals, snakemake.output.signals)
    write_table(grf, snakemake.output.grf)
    write_json(report, snakemake.output.report)
