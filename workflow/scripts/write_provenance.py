"""The methods text, the run's provenance record, one record per results folder, the excluded trials,
and the dissertation's findings checked on this run's tables (gaitstats.findings)."""

from pathlib import Path

from gaitstats import findings
from gaitstats.workflow import provenance
from gaitstats.workflow.products import write_json, write_table
from gaitstats.workflow.joblog import job_log

with job_log(snakemake.log[0]):
    config = snakemake.config
    Path(snakemake.output.methods).write_text(provenance.methods_text(config) + "\n", encoding="utf-8")
    record = provenance.provenance(config, snakemake.input.raw)
    write_json(record, snakemake.output.provenance)
    for step, files in snakemake.params.folders.items():
        write_json(provenance.with_outputs(record, files), f"results/{step}/provenance.json")
    write_table(provenance.excluded_table(snakemake.params.excluded), snakemake.output.excluded)
    tables = findings.read_tables(findings.input_tables(list(snakemake.input.results)))
    table = findings.evaluate_findings(findings.load_findings(), tables)
    write_table(table, snakemake.output.findings)
    print(findings.summary(table))
