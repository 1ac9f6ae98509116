"""A study's tables and statistics from its trials' files (gaitstats.workflow.jobs.analyse_study)."""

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
    jobs.check_declared(list(outputs.values()), snakemake.output, job=f"analyse_{study}")
