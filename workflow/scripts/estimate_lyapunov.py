"""Toe-off Lyapunov exponent of one trial (gaitstats.pipeline.estimate_trial_lyapunov)."""

from gaitstats import pipeline
from gaitstats.results import read_table, write_json, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    subject, trial = pipeline.trial_context(snakemake.config, snakemake.wildcards.subject, snakemake.wildcards.trial)
    summary, portrait = pipeline.estimate_trial_lyapunov(
        subject, trial, snakemake.config, signals=read_table(snakemake.input.signals),
        cycles=read_table(snakemake.input.cycles), cycle_table=read_table(snakemake.input.table))
    write_json(summary, snakemake.output.summary)
    write_table(portrait, snakemake.output.portrait)
