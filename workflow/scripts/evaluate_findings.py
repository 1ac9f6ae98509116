"""The dissertation's findings checked on this run's result tables (gaitstats.workflow.entrypoints).

Run in the run's pre-imported worker when there is one (gaitstats.workflow.worker).
"""

from gaitstats.workflow.worker import run_job

run_job("evaluate_findings", snakemake)
