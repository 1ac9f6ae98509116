"""Cycles of one trial normalised to 0-100 % (gaitstats.pipeline.normalize_trial_cycles)."""

import json

from gaitstats import pipeline
from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    report = json.loads(open(snakemake.input.report).read())
    cycles, table = pipeline.normalize_trial_cycles(
        read_table(snakemake.input.signals), read_table(snakemake.input.grf), read_table(snakemake.input.events),
        report, snakemake.config)
    write_table(cycles, snakemake.output.cycles)
    write_table(table, snakemake.output.table)
