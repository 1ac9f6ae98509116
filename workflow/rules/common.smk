# Functions only: config validation, subject discovery and the input functions of the rules.
import sys
from pathlib import Path

from snakemake.utils import validate

from gaitstats import layout, pipeline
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


def _trial(wildcards):
    return SUBJECT_INFO[wildcards.subject].trial(wildcards.trial)


def subject_inputs(wildcards):
    """subject.yaml and every data file of a subject: what validating it reads."""
    subject = SUBJECT_INFO[wildcards.subject]
    files = [subject.folder / "subject.yaml"]
    files += [path for t in subject.trials for path in t.files.values()]
    return [str(f) for f in files]


def all_raw_files():
    """Every subject.yaml and data file the run reads (for the provenance record)."""
    files = []
    for s in SUBJECTS:
        files.append(str(SUBJECT_INFO[s].folder / "subject.yaml"))
        files += [str(p) for t in SUBJECT_INFO[s].trials for p in t.files.values()]
    return files


def subject_folder(wildcards):
    """The raw folder of a subject."""
    return str(RAW / wildcards.subject)


def trial_raw_files(wildcards):
    """The raw files of one trial and its subject's validation stamp."""
    files = {kind: str(path) for kind, path in _trial(wildcards).files.items()}
    files["validated"] = f"results/validated/{wildcards.subject}.txt"
    return files


def trial_metric_inputs(wildcards):
    """What a trial's metrics are computed from: its cycles (gait) or its filtered signals (brace)."""
    base = f"{wildcards.subject}/{wildcards.trial}"
    if KIND[(wildcards.subject, wildcards.trial)] == "brace":
        return {"signals": f"results/filtered/{base}.csv.gz"}
    return {
        "cycles": f"results/cycles/{base}.csv.gz",
        "cycle_table": f"results/cycles/{base}.table.csv",
    }


def trials_of(study=None, kind=None):
    """(subject, trial) pairs of a study (all studies when None), in subject then manifest order."""
    out = []
    for s in SUBJECTS:
        for t in SUBJECT_INFO[s].trials:
            if study in (None, t.study) and kind in (None, KIND[(s, t.id)]):
                out.append((s, t.id))
    return out


def _paths(pattern, pairs):
    return [pattern.format(subject=s, trial=t) for s, t in pairs]


def study_metric_tables(wildcards):
    """Per-trial metric tables of a study."""
    return _paths("results/metrics/{subject}/{trial}.csv", trials_of(wildcards.study))


def study_cycle_tables(wildcards):
    """Cycle tables of the gait trials of a study."""
    pairs = trials_of(wildcards.study, kind="gait")
    return {
        "cycles": _paths("results/cycles/{subject}/{trial}.csv.gz", pairs),
        "tables": _paths("results/cycles/{subject}/{trial}.table.csv", pairs),
    }


def study_gait_trials(wildcards):
    """(subject, trial) keys of the gait trials of a study, matching study_cycle_tables."""
    return trials_of(wildcards.study, kind="gait")


def study_lyapunov_files(wildcards):
    """Lyapunov summaries and portraits of a study's gait trials."""
    pairs = trials_of(wildcards.study, kind="gait")
    return {
        "summaries": _paths("results/lyapunov/{subject}/{trial}.json", pairs),
        "portraits": _paths("results/portrait/{subject}/{trial}.csv.gz", pairs),
    }


def lyapunov_studies():
    """Studies whose config asks for the toe-off Lyapunov exponent and that have gait trials."""
    return [
        s
        for s in STUDIES
        if config["studies"][s].get("lyapunov") and trials_of(s, kind="gait")
    ]


def stats_targets():
    """One statistics JSON per study and tested metric."""
    return [
        f"results/stats/{study}/{metric}.json"
        for study in STUDIES
        for metric in config["studies"][study].get("stats_metrics", [])
    ]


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


def step_files():
    """Files each results folder holds, by folder: what its provenance record lists."""
    gait = trials_of(kind="gait")
    every = trials_of()
    lyap = [
        pair for study in lyapunov_studies() for pair in trials_of(study, kind="gait")
    ]
    gait_studies = [s for s in STUDIES if trials_of(s, kind="gait")]
    stats = stats_targets()
    files = {
        "validated": validated_subjects(),
        "ingest": [
            p
            for ext in (".csv.gz", ".grf.csv.gz", ".json")
            for p in _paths(f"results/ingest/{{subject}}/{{trial}}{ext}", every)
        ],
        "filtered": [
            p
            for ext in (".csv.gz", ".grf.csv.gz")
            for p in _paths(f"results/filtered/{{subject}}/{{trial}}{ext}", every)
        ],
        "events": _paths("results/events/{subject}/{trial}.csv", gait),
        "cycles": [
            p
            for ext in (".csv.gz", ".table.csv")
            for p in _paths(f"results/cycles/{{subject}}/{{trial}}{ext}", gait)
        ],
        "metrics": _paths("results/metrics/{subject}/{trial}.csv", every)
        + expand("results/metrics/{study}.csv", study=STUDIES),
        "curves": expand("results/curves/{study}.csv", study=gait_studies),
        "lyapunov": _paths("results/lyapunov/{subject}/{trial}.json", lyap)
        + expand("results/lyapunov/{study}.csv", study=lyapunov_studies()),
        "portrait": _paths("results/portrait/{subject}/{trial}.csv.gz", lyap)
        + expand("results/portrait/{study}.csv", study=lyapunov_studies()),
        "stats": [
            p
            for target in stats
            for p in (
                target,
                target.replace(".json", ".csv"),
                target.replace(".json", ".posthoc.csv"),
                target.replace(".json", ".shapiro.csv"),
            )
        ],
        "figures": [
            p
            for pdf in figure_outputs()
            for p in (pdf, pdf.replace(".pdf", ".png"), pdf.replace(".pdf", ".csv"))
        ],
    }
    return {step: paths for step, paths in files.items() if paths}


def folder_inputs(wildcards):
    """The files of one results folder."""
    return step_files()[wildcards.step]


def provenance_records():
    """One provenance record per results folder that this run fills."""
    return [f"results/{step}/provenance.json" for step in step_files()]


def validated_subjects():
    """One validation stamp per subject."""
    return expand("results/validated/{subject}.txt", subject=SUBJECTS)


def all_outputs():
    """Everything `snakemake` builds by default."""
    gait_studies = [s for s in STUDIES if trials_of(s, kind="gait")]
    return (
        validated_subjects()
        + expand("results/metrics/{study}.csv", study=STUDIES)
        + expand("results/curves/{study}.csv", study=gait_studies)
        + expand("results/lyapunov/{study}.csv", study=lyapunov_studies())
        + stats_targets()
        + figure_outputs()
        + ["results/report/methods.txt", "results/provenance.json"]
        + provenance_records()
    )
