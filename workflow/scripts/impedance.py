"""results/impedance/ for the configured reference (gaitstats.workflow.impedance)."""

from gaitstats.workflow import impedance, jobs
from gaitstats.workflow.joblog import job_log

with job_log(snakemake.log[0]):
    outputs = impedance.impedance_outputs(snakemake.config)
    written = impedance.write_impedance(snakemake.config, outputs)
    jobs.check_declared(written, snakemake.output, job="derive_impedance")
