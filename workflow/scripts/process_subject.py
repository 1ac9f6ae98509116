"""Validate one subject folder and run every step on each of its trials (gaitstats.workflow.entrypoints).

Run in the run's pre-imported worker when there is one (gaitstats.workflow.worker).
"""

from gaitstats.workflow.worker import run_job

run_job("process_subject", snakemake)
