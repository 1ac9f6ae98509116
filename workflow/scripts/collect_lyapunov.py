"""One table of the toe-off Lyapunov exponents of a study, and the portraits."""

import json

import pandas as pd

from gaitstats import pipeline
from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    summaries = [json.loads(open(path).read()) for path in snakemake.input.summaries]
    write_table(pipeline.collect_lyapunov(summaries), snakemake.output.table)
    write_table(pd.concat([read_table(p) for p in snakemake.input.portraits], ignore_index=True),
                snakemake.output.portrait)
