"""A study's tables and statistics from its trials' files, then its figures (gaitstats.workflow.entrypoints).

Run in the run's pre-imported worker when there is one (gaitstats.workflow.worker).
"""

from gaitstats.workflow.worker import run_job

run_job("analyse_study", snakemake)
