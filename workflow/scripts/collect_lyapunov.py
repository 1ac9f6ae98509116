"""One table of the toe-off Lyapunov exponents of a study, and the portraits."""

import json

import pandas as pd

from gaitstats.results import read_table, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    rows = [json.loads(open(path).read()) for path in snakemake.input.summaries]
    first = ["subject", "trial", "study"]
    skip = set(first) | {"separations", "cycles", "nolds_lyap_r_settings", "axis_sd"}
    keep = first + [k for k in rows[0] if k not in skip]
    write_table(pd.DataFrame(rows)[keep], snakemake.output.table)
    write_table(pd.concat([read_table(p) for p in snakemake.input.portraits], ignore_index=True),
                snakemake.output.portrait)
