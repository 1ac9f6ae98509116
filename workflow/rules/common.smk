# Functions only: config validation, subject discovery and the input functions of the rules.
import json
import os
import sys
from pathlib import Path

from snakemake.io import report as _report

from gaitstats import manifest
from gaitstats.config import check_config
from gaitstats.workflow import jobs, provenance
from gaitstats.workflow.joblog import failure_summary
from gaitstats.workflow import impedance as _impedance
from gaitstats.figures import catalog
from gaitstats.errors import GaitDataError

try:
    # against workflow/schemas/config.schema.yaml, with its defaults filled in: what
    # snakemake.utils.validate would do, once (it cost another 0.2 s at every start)
    config.update(check_config(config, source="config/config.yaml"))
    RAW = Path(config["raw_dir"])
    SUBJECTS = manifest.find_subjects(RAW, studies=config["studies"])
    SUBJECT_INFO = {
        s: manifest.load_subject(RAW, s, studies=config["studies"]) for s in SUBJECTS
    }
    KIND = {
        (s, t.id): manifest.trial_kind(t)
        for s in SUBJECTS
        for t in SUBJECT_INFO[s].trials
    }
    jobs.check_spm_config(
        config,
        {
            t.study
            for s in SUBJECTS
            for t in SUBJECT_INFO[s].trials
            if KIND[(s, t.id)] == "gait"
        },
        {t.study for s in SUBJECTS for t in SUBJECT_INFO[s].trials},
    )
except GaitDataError as exc:  # bad raw data or config: one clear message, no traceback
    sys.exit(f"gaitstats: the raw data or config cannot be used:\n{exc}")

STUDIES = sorted({t.study for s in SUBJECTS for t in SUBJECT_INFO[s].trials})


def subject_raw_files(subject_id):
    """subject.yaml and every data file of a subject: what its job reads."""
    subject = SUBJECT_INFO[subject_id]
    files = [subject.folder / "subject.yaml"]
    files += [path for t in subject.trials for path in t.files.values()]
    return [str(f) for f in files]


def excluded_trials():
    """Trials that subject.yaml excludes, with the reason (results/report/excluded.csv)."""
    return [
        {"subject": s, "trial": t.id, "study": t.study, "reason": t.exclude}
        for s in SUBJECTS
        for t in SUBJECT_INFO[s].excluded
    ]


def all_raw_files():
    """Every subject.yaml and data file the run reads (for the provenance record)."""
    return [f for s in SUBJECTS for f in subject_raw_files(s)]


def subject_output_files(subject_id):
    """Every file a subject's job writes (gaitstats.workflow.jobs.subject_outputs)."""
    return jobs.subject_outputs(SUBJECT_INFO[subject_id], config)


# The settings each job reads, passed as a param: Snakemake re-runs a job when its params
# change, so editing config/config.yaml re-runs exactly the jobs whose settings changed.
# Canonical JSON (sorted keys), so reordering the YAML re-runs nothing.
_STUDY_KEYS = ("studies", "stats", "healthy_reference", "impedance", "spm")


def _canonical(settings):
    return json.dumps(settings, sort_keys=True, default=str)


#: Python and package versions: upgrading any of them re-runs every job (a param of each rule).
SOFTWARE = _canonical(provenance.software_versions())


def subject_settings(subject_id):
    """What a subject's job reads: every reader/filter/event/cycle setting and its studies."""
    studies = sorted({t.study for t in SUBJECT_INFO[subject_id].trials})
    settings = {k: v for k, v in config.items() if k not in _STUDY_KEYS}
    settings["studies"] = {s: config["studies"][s] for s in studies}
    return _canonical(settings)


def study_settings(study):
    """What a study's job reads: the study's settings, the statistics and the healthy reference."""
    return _canonical(
        {
            "studies": {study: config["studies"][study]},
            "stats": config.get("stats"),
            "healthy_reference": config.get("healthy_reference"),
            **({"spm": config["spm"]} if jobs.spm_wanted(study, config) else {}),
        }
    )


def healthy_reference_file():
    """A lab's own healthy-reference table, when config names one (an input of the study jobs)."""
    path = config.get("healthy_reference")
    return [path] if path else []


# Job priorities: a study's tables and figures run as soon as its subjects are done, the
# subjects with the most raw data start first, and the coefficient figures (which need no
# data, a job each) fill the free cores at the end.  Snakemake runs the ready job of highest priority first.
# The impedance fits need only their reference table and are the longest job of the demo
# (10-12 s): they start first, on one core, beside the subjects, instead of ending the run
# alone on one core.
PRIORITY_STUDY = 1000
PRIORITY_IMPEDANCE = 2000


def subject_priority(subject_id):
    """Subjects with more raw data first (1 per MB), so no big one is left for the end."""
    size = sum(os.path.getsize(f) for f in subject_raw_files(subject_id))
    return 1 + size // 1_000_000


def trials_of(study=None, kind=None):
    """(subject, trial) pairs of a study (all studies when None), in subject then manifest order."""
    out = []
    for s in SUBJECTS:
        for t in SUBJECT_INFO[s].trials:
            if study in (None, t.study) and kind in (None, KIND[(s, t.id)]):
                out.append((s, t.id))
    return out


def _trial_object(pair):
    return SUBJECT_INFO[pair[0]].trial(pair[1])


def study_input_files(study):
    """The per-trial files a study's job reads (gaitstats.workflow.jobs.study_inputs)."""
    return [
        path
        for pair in trials_of(study)
        for path in jobs.study_inputs(_trial_object(pair), config).values()
    ]


# The study files shown in the report: product (last part of its name) -> caption, category, table label.
_STUDY_REPORT = {
    "lyapunov": ("../report/lyapunov_table.rst", "Lyapunov exponents", None),
    "anova": ("../report/stats_table.rst", "Statistics", "RM-ANOVA"),
    "posthoc": ("../report/stats_table.rst", "Statistics", "Fisher LSD"),
    "shapiro": ("../report/stats_table.rst", "Statistics", "Shapiro-Wilk"),
    "clusters": ("../report/spm_table.rst", "Statistics", "SPM clusters"),
    "tests": ("../report/spm_table.rst", "Statistics", "SPM tests"),
}


def study_output_files(study):
    """Every file a study's job writes, the tables of the report wrapped with their captions."""
    outputs = jobs.study_outputs(
        study, config, [_trial_object(p) for p in trials_of(study)]
    )
    files = []
    for name, path in outputs.items():
        key = name.split(".")[-1]
        if key not in _STUDY_REPORT:
            files.append(path)
            continue
        caption, category, table = _STUDY_REPORT[key]
        if table is None:
            files.append(_report(path, caption=caption, category=category))
        else:
            labels = {"metric": name.split(".")[1], "table": table}
            files.append(
                _report(
                    path,
                    caption=caption,
                    category=category,
                    subcategory=study,
                    labels=labels,
                )
            )
    return files


FIGURE_SETS = catalog.figure_sets(STUDIES)


def study_files_of(study):
    """Every file a study's tables and statistics fill (gaitstats.workflow.jobs.study_outputs)."""
    return list(
        jobs.study_outputs(
            study, config, [_trial_object(p) for p in trials_of(study)]
        ).values()
    )


def _drawn_in_study_job(spec):
    """A study's figure is drawn in the study's job when that job writes every table it reads."""
    made = set(study_files_of(spec.study))
    return set(catalog.figure_inputs(spec).values()) <= made


def study_figures(study):
    """Names of the figures drawn in a study's job, from the tables that job writes."""
    return [
        spec.name
        for spec in FIGURE_SETS.get(study, [])
        if study in STUDIES and _drawn_in_study_job(spec)
    ]


#: The figures drawn by a job of their own, one job per figure (by figure name): the
#: coefficient figures (no study data), and a study's figure whose tables its study does not
#: write under this config (e.g. the phase portrait with lyapunov: false), which then fails
#: for a missing input.  One job each, not one for them all: short jobs fill the free cores
#: beside the run's last chain (the brace study, then the findings).
OWN_FIGURE_JOBS = {
    spec.name: [spec]
    for name, specs in FIGURE_SETS.items()
    for spec in specs
    if name not in STUDIES or not _drawn_in_study_job(spec)
}


def _study_figure_outputs(study):
    """PDF, PNG and data CSV of the figures drawn in a study's job."""
    return figure_outputs(
        [s for s in FIGURE_SETS.get(study, []) if s.name in study_figures(study)]
    )


def spm_figure_outputs(study):
    """PDF, PNG (in the report) and data CSV of the SPM figure of each signal a study tests."""
    files = []
    for signal, paths in jobs.spm_figure_files(study, config).items():
        png = _report(
            paths["png"],
            caption="../report/spm_figure.rst",
            category="Figures",
            subcategory="SPM",
            labels={"study": study, "signal": signal},
        )
        files += [paths["pdf"], png, paths["data"]]
    return files


def figure_set_inputs(name):
    """The tables the figure(s) of figure job ``name`` (OWN_FIGURE_JOBS) are drawn from."""
    return sorted(
        {
            p
            for spec in OWN_FIGURE_JOBS[name]
            for p in catalog.figure_inputs(spec).values()
        }
    )


def figure_outputs(specs):
    """PDF, PNG (in the report, with its caption) and data CSV of each figure of ``specs``."""
    files = []
    for spec in specs:
        paths = catalog.figure_files(spec)
        png = _report(
            paths["png"],
            caption=f"../report/{spec.name}.rst",
            category="Figures",
            subcategory=spec.chapter,
        )
        files += [paths["pdf"], png, paths["data"]]
    return files


def figure_files():
    """Every figure file of the run."""
    return [
        p
        for specs in FIGURE_SETS.values()
        for spec in specs
        for p in catalog.figure_files(spec).values()
    ]


def impedance_files():
    """Every file the impedance job writes (none when impedance.reference is null)."""
    return list(_impedance.impedance_outputs(config).values())


def study_files():
    """Every table the study jobs write (their figures are in figure_files)."""
    return [path for study in STUDIES for path in study_files_of(study)]


def step_files():
    """Files each results folder holds, by folder: what its provenance record lists."""
    files = {}
    paths = [p for s in SUBJECTS for p in subject_output_files(s)] + study_files()
    paths += figure_files() + impedance_files()
    paths += [
        p
        for st in STUDIES
        for f in jobs.spm_figure_files(st, config).values()
        for p in f.values()
    ]
    for path in paths:
        files.setdefault(path.split("/")[1], []).append(path)
    return files


def provenance_records():
    """One provenance record per results folder that this run fills."""
    return [f"results/{step}/provenance.json" for step in step_files()]


def all_outputs():
    """Everything `snakemake` builds by default: every job's files and the provenance records."""
    return (
        [p for paths in step_files().values() for p in paths]
        + ["results/report/methods.txt", "results/provenance.json"]
        + ["results/report/thesis-findings.csv"]
        + provenance_records()
    )
