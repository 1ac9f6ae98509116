"""The methods text, the run's provenance record, one record per results folder, the excluded trials,
and the dissertation's findings checked on this run's tables (gaitstats.workflow.entrypoints).

Run in the run's pre-imported worker when there is one (gaitstats.workflow.worker).
"""

from gaitstats.workflow.worker import run_job

run_job("write_provenance", snakemake)
