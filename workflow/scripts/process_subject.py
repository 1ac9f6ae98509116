"""Validate one subject folder and run every step on each of its trials (gaitstats.workflow.jobs)."""

from gaitstats.workflow import jobs
from gaitstats.manifest import load_subject
from gaitstats.workflow.products import write_product
from gaitstats.workflow.validation import write_validation_report
from gaitstats.workflow.joblog import job_log

with job_log(snakemake.log[0]):
    config = snakemake.config
    subject = load_subject(config["raw_dir"], snakemake.params.subject, studies=config["studies"])
    stamp, written, notes = jobs.subject_outputs(subject, config)[0], [], []
    for trial, products in jobs.process_subject(subject, config):
        for name, path in jobs.trial_outputs(trial, config).items():
            write_product(products[name], path)
            written.append(path)
        notes.extend(products["ingest_report"]["warnings"])
    write_validation_report(stamp, folder=subject.folder, notes=notes)
    jobs.check_declared([stamp, *written], snakemake.output, job=f"process_{subject.id}")
