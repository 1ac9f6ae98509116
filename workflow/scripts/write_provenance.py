"""The methods text, the run's provenance record, one record per results folder and the excluded
trials (gaitstats.workflow.entrypoints).

Run in the run's pre-imported worker when there is one (gaitstats.workflow.worker).
"""

from gaitstats.workflow.worker import run_job

run_job("write_provenance", snakemake)
