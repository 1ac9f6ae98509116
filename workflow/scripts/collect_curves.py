"""Mean +- SD curves of every trial of a study (gaitstats.pipeline.collect_curves)."""

from gaitstats import pipeline
from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    items = []
    for key, cycles, table in zip(snakemake.params.trials, snakemake.input.cycles, snakemake.input.tables):
        subject, trial = pipeline.trial_context(snakemake.config, *key)
        items.append((subject, trial, read_table(cycles), read_table(table)))
    write_table(pipeline.collect_curves(items, snakemake.wildcards.study, snakemake.config), snakemake.output[0])
