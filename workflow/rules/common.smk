# Functions only: config validation, subject discovery and the input functions of the rules.
import os
import sys
from pathlib import Path

from snakemake.io import report as _report
from snakemake.utils import validate

from gaitstats import jobs, layout, pipeline
from gaitstats.errors import GaitDataError

try:
    layout.check_config(config, source="config/config.yaml")
    validate(config, "../schemas/config.schema.yaml")
    RAW = Path(config["raw_dir"])
    SUBJECTS = layout.find_subjects(RAW, studies=config["studies"])
    SUBJECT_INFO = {
        s: layout.load_subject(RAW, s, studies=config["studies"]) for s in SUBJECTS
    }
    KIND = {
        (s, t.id): pipeline.trial_kind(t)
        for s in SUBJECTS
        for t in SUBJECT_INFO[s].trials
    }
except GaitDataError as exc:  # bad raw data or config: one clear message, no traceback
    sys.exit(f"gaitstats: the raw data or config cannot be used:\n{exc}")

STUDIES = sorted({t.study for s in SUBJECTS for t in SUBJECT_INFO[s].trials})


wildcard_constraints:
    subject=r"[A-Za-z0-9]+",
    trial=r"[A-Za-z0-9_]+",
    study=r"[a-z0-9_]+",
    metric=r"[A-Za-z0-9_]+",


def subject_raw_files(subject_id):
    """subject.yaml and every data file of a subject: what its job reads."""
    subject = SUBJECT_INFO[subject_id]
    files = [subject.folder / "subject.yaml"]
    files += [path for t in subject.trials for path in t.files.values()]
    return [str(f) for f in files]


def all_raw_files():
    """Every subject.yaml and data file the run reads (for the provenance record)."""
    return [f for s in SUBJECTS for f in subject_raw_files(s)]


def subject_output_files(subject_id):
    """Every file a subject's job writes (gaitstats.jobs.subject_outputs)."""
    return jobs.subject_outputs(SUBJECT_INFO[subject_id], config)


def subject_priority(subject_id):
    """Start the subjects with the most raw data first, so no big one is left for the end."""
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
    """The per-trial files a study's job reads (gaitstats.jobs.study_inputs)."""
    return [
        path
        for pair in trials_of(study)
        for path in jobs.study_inputs(_trial_object(pair), config).values()
    ]


# Captions of the study files shown in the report.
_STUDY_REPORT = {
    "lyapunov": ("../report/lyapunov_table.rst", "Lyapunov exponents", None, None),
    "anova": ("../report/stats_table.rst", "Statistics", "RM-ANOVA", None),
    "posthoc": ("../report/stats_table.rst", "Statistics", "Fisher LSD", None),
    "shapiro": ("../report/stats_table.rst", "Statistics", "Shapiro-Wilk", None),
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
        caption, category, table, _ = _STUDY_REPORT[key]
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


# Thesis figures drawn by workflow/rules/figures.smk: name -> the study they need (None: coefficients).
FIGURES = {
    "fig3_1_ankle_impedance_by_set": None,
    "fig3_3_ankle_curves_by_set": "reference_angle_sets",
    "fig3_5_continuous_parameter_functions": None,
    "fig3_7_discrete_vs_continuous_curves": "continuous_vs_discrete",
    "fig3_8_normalized_peaks_by_scheme": "continuous_vs_discrete",
    "fig3_9_ankle_phase_portrait": "continuous_vs_discrete",
    "fig4_2_slope_basis_and_weights": None,
    "fig4_5_level_walking_speeds": "slopes",
    "fig4_6_amputee_slopes": "slopes",
    "fig4_7_able_bodied_slopes": "slopes",
    "fig4_8_peak_push_off_power_by_slope": "slopes",
    "fig5_8_brace_forces_and_migration": "brace",
    "figA_2_joint_parameters_across_slopes": None,
}


def figure_outputs():
    """PDF of every figure whose study has trials in raw/ (coefficient figures always)."""
    return [
        f"results/figures/{name}.pdf"
        for name, study in FIGURES.items()
        if study is None or study in STUDIES
    ]


def study_files():
    """Every file the study jobs write."""
    return [
        path
        for study in STUDIES
        for path in jobs.study_outputs(
            study, config, [_trial_object(p) for p in trials_of(study)]
        ).values()
    ]


def step_files():
    """Files each results folder holds, by folder: what its provenance record lists."""
    files = {}
    paths = [p for s in SUBJECTS for p in subject_output_files(s)] + study_files()
    for pdf in figure_outputs():
        paths += [pdf, pdf.replace(".pdf", ".png"), pdf.replace(".pdf", ".csv")]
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
        + provenance_records()
    )
