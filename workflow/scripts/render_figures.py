"""Draw the figures of one job (gaitstats.workflow.entrypoints).

Run in the run's pre-imported worker when there is one (gaitstats.workflow.worker).
"""

from gaitstats.workflow.worker import run_job

run_job("render_figures", snakemake)
