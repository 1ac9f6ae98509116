"""Zero-lag low-pass filtering of one trial (gaitstats.pipeline.filter_trial)."""

import json

from gaitstats import pipeline
from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    report = json.loads(open(snakemake.input.report).read())
    signals, grf = pipeline.filter_trial(read_table(snakemake.input.signals), read_table(snakemake.input.grf),
                                         report, snakemake.config)
    write_table(signals, snakemake.output.signals)
    write_table(grf, snakemake.output.grf)
