"""A study's tables and statistics from its trials' files, then its figures (gaitstats.workflow.jobs)."""

from gaitstats.workflow import jobs
from gaitstats.workflow.products import write_product
from gaitstats.workflow.joblog import job_log

with job_log(snakemake.log[0]):
    config, study = snakemake.config, snakemake.params.study
    trials = jobs.read_study_inputs(config, snakemake.params.trials)
    products = jobs.analyse_study(study, config, trials)
    outputs = jobs.study_outputs(study, config, [t for _, t, _ in trials])
    for name, path in outputs.items():
        write_product(products[name], path)
    written = list(outputs.values())
    if snakemake.params.figures:
        from gaitstats.workflow.figures import render_figures

        written += render_figures(snakemake.params.figures)
    jobs.check_declared(written, snakemake.output, job=f"analyse_{study}")
