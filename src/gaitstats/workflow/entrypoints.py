"""What each Snakemake job does, one function per kind of job (the ``script:`` of each rule).

Each rule of ``workflow/rules/`` runs a three-line script of ``workflow/scripts/`` that calls one
of these functions with Snakemake's ``snakemake`` object (``smk``: input, output, params, log,
config).  A job function moves files: it reads what the rule declares, calls
:mod:`gaitstats.workflow.jobs` and the other orchestration modules, and writes what the rule
declares, inside :func:`~gaitstats.workflow.joblog.job_log` (one log per job, bad data as one
line).  Each function imports what its job needs only, so that a subject's job does not
import matplotlib.
"""

from __future__ import annotations

from pathlib import Path

from gaitstats.workflow.joblog import job_log

__all__ = ["analyse_study", "derive_impedance", "evaluate_findings", "process_subject", "render_figures",
           "write_provenance"]


def process_subject(smk) -> None:
    """Validate one subject folder and run every step on each of its trials (``process_<subject>``)."""
    from gaitstats.manifest import load_subject
    from gaitstats.workflow import jobs
    from gaitstats.workflow.products import write_product
    from gaitstats.workflow.checks import write_validation_report

    with job_log(smk.log[0]):
        config = smk.config
        subject = load_subject(config["raw_dir"], smk.params.subject, studies=config["studies"])
        stamp, written, notes = jobs.subject_outputs(subject, config)[0], [], []
        for trial, products in jobs.process_subject(subject, config):
            for name, path in jobs.trial_outputs(trial, config).items():
                write_product(products[name], path)
                written.append(path)
            notes.extend(products["ingest_report"]["warnings"])
        write_validation_report(stamp, folder=subject.folder, notes=notes)
        jobs.check_declared([stamp, *written], smk.output, job=f"process_{subject.id}")


def analyse_study(smk) -> None:
    """A study's tables and statistics from its trials' files, then its figures (``analyse_<study>``)."""
    from gaitstats.workflow import jobs
    from gaitstats.workflow.products import write_product

    with job_log(smk.log[0]):
        config, study = smk.config, smk.params.study
        trials = jobs.read_study_inputs(config, smk.params.trials)
        products = jobs.analyse_study(study, config, trials)
        outputs = jobs.study_outputs(study, config, [t for _, t, _ in trials])
        for name, path in outputs.items():
            write_product(products[name], path)
        written = list(outputs.values())
        if smk.params.figures:
            from gaitstats.workflow.figures import render_figures as draw

            written += draw(smk.params.figures)
        if jobs.spm_figure_files(study, config):
            from gaitstats.workflow.figures import render_spm_figures

            written += render_spm_figures(study, config)
        jobs.check_declared(written, smk.output, job=f"analyse_{study}")


def render_figures(smk) -> None:
    """Draw the figure of one figure job (``render_<figure>``)."""
    from gaitstats.workflow.figures import render_figures as draw

    with job_log(smk.log[0]):
        draw(smk.params.figures)


def derive_impedance(smk) -> None:
    """``results/impedance/`` for the configured reference (``derive_impedance``)."""
    from gaitstats.workflow import impedance, jobs

    with job_log(smk.log[0]):
        outputs = impedance.impedance_outputs(smk.config)
        written = impedance.write_impedance(smk.config, outputs)
        jobs.check_declared(written, smk.output, job="derive_impedance")


def write_provenance(smk) -> None:
    """The methods text, the provenance records and the excluded trials (``write_provenance``)."""
    from gaitstats.workflow import provenance
    from gaitstats.workflow.products import write_json, write_table

    with job_log(smk.log[0]):
        config = smk.config
        Path(smk.output.methods).write_text(provenance.methods_text(config) + "\n", encoding="utf-8")
        record = provenance.provenance(config, smk.input.raw)
        write_json(record, smk.output.provenance)
        for step, files in smk.params.folders.items():
            write_json(provenance.with_outputs(record, files), f"results/{step}/provenance.json")
        write_table(provenance.excluded_table(smk.params.excluded), smk.output.excluded)


def evaluate_findings(smk) -> None:
    """The dissertation's findings checked on this run's result tables (``evaluate_findings``)."""
    from gaitstats import findings
    from gaitstats.workflow.products import write_table

    with job_log(smk.log[0]):
        table = findings.evaluate_findings(findings.load_findings(), findings.read_tables(list(smk.input.tables)))
        write_table(table, smk.output.findings)
        print(findings.summary(table))
