"""The dissertation's findings checked on this run's tables (gaitstats.findings)."""

from gaitstats import findings
from gaitstats.workflow.joblog import job_log
from gaitstats.workflow.products import write_table

with job_log(snakemake.log[0]):
    table = findings.evaluate_findings(findings.load_findings(), findings.read_tables(snakemake.input))
    write_table(table, snakemake.output.table)
    print(findings.summary(table))
