"""Gait events of one trial (gaitstats.pipeline.detect_trial_events)."""

import json

from gaitstats import pipeline
from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    report = json.loads(open(snakemake.input.report).read())
    events = pipeline.detect_trial_events(read_table(snakemake.input.signals), read_table(snakemake.input.grf),
                                          report, snakemake.config)
    write_table(events, snakemake.output[0])
