"""The jobs of the workflow: which steps run together, and the files each job writes.

The steps of :mod:`gaitstats.workflow.steps` (read a trial onto one clock, filter it, find its
events, normalise its cycles, compute its metrics and Lyapunov exponent) are small: on the
demo data a step's own work is 0.01-0.3 s, while a Python process started by Snakemake
for it costs 0.5 s before it does anything (interpreter 0.01 s, Snakemake's preamble 0.1 s,
pandas 0.35-0.4 s) plus what its science imports (``scipy.signal`` ~0.7 s for the filters,
``scipy.stats`` ~0.6 s for the statistics, matplotlib ~0.45 s for the figures), and Snakemake's
own bookkeeping of ~0.1 s per job.  So the workflow runs

* one job per **subject** (``process_<subject>``): every step of every trial of that
  subject, writing every intermediate table of every step;
* one job per **study** (``analyse_<study>``): the study's metric table, mean curves,
  Lyapunov table and the statistics of each tested metric, and then the study's thesis
  figures, drawn from the table files the job has just written (see
  :mod:`gaitstats.figures.catalog`; each figure keeps its PDF, PNG and data CSV);
* one job for each figure drawn from the published coefficients alone
  (``render_<figure>``, four short jobs that fill the cores at the end of a run); one (``write_provenance``) for the methods text and the
  provenance records, which read every result of the run; one (``evaluate_findings``) for the
  check of the thesis findings, which reads the result tables and runs beside the last figures
  and ``write_provenance`` instead of before it; and, with an impedance reference, one for the
  impedance fits.

Why the figures are in the study's job: every input of a study's figures is an output of that
study's job, so a separate figure job re-ran whenever the study's job did and never alone; it
only added a process (0.5 s), a matplotlib import it had to pay anyway, a re-read of the tables
and one more link to the chain that adding a subject runs one job after the other (subject,
study, figures, provenance).  The cost: a figure that fails now fails its study's job, and
``snakemake results/figures/<figure>.pdf`` also rebuilds the study's tables (it needed them before
too).  The subject jobs are kept one per subject: putting several subjects in one job would pay
the imports once, but adding a subject would then re-run the other subjects' work.

Adding a subject folder therefore adds one job, and re-runs only its study's job (tables,
statistics, figures), ``evaluate_findings`` and ``write_provenance``, the last two side by side
(benchmarks/README.md has the timings).  This module names the files; the job functions of :mod:`gaitstats.workflow.entrypoints` write them;
the rules in ``workflow/rules/`` declare them with the same functions, so the two cannot drift
apart.
"""

from __future__ import annotations

from typing import Any, Iterator, Mapping

from gaitstats.errors import GaitDataError
from gaitstats.manifest import Subject, Trial, trial_kind

__all__ = [
    "analyse_study",
    "check_declared",
    "for_trial",
    "check_spm_config",
    "lyapunov_wanted",
    "process_subject",
    "process_trial",
    "read_study_inputs",
    "spm_figure_files",
    "spm_wanted",
    "study_inputs",
    "study_outputs",
    "subject_outputs",
    "trial_message",
    "trial_outputs",
]

RESULTS = "results"


def lyapunov_wanted(trial: Trial, config: Mapping) -> bool:
    """Whether a trial's study asks for the toe-off Lyapunov exponent (gait trials only)."""
    return bool(config["studies"][trial.study]["lyapunov"]) and trial_kind(trial) == "gait"


def trial_outputs(trial: Trial, config: Mapping) -> dict[str, str]:
    """Every file the steps write for one trial: product name -> path (relative to the workdir).

    Signal tables are Parquet (``*.parquet``, one column per signal, SI units in the
    names); the small tables are CSV so they open anywhere.
    """
    base = f"{trial.subject}/{trial.id}"
    out = {
        "ingest_report": f"{RESULTS}/ingest/{base}.json",
        "ingest_signals": f"{RESULTS}/ingest/{base}.parquet",
        "ingest_grf": f"{RESULTS}/ingest/{base}.grf.parquet",
        "filtered_signals": f"{RESULTS}/filtered/{base}.parquet",
        "filtered_grf": f"{RESULTS}/filtered/{base}.grf.parquet",
    }
    if trial_kind(trial) == "gait":
        out.update(ingest_markers=f"{RESULTS}/ingest/{base}.markers.parquet", events=f"{RESULTS}/events/{base}.csv",
                   cycles=f"{RESULTS}/cycles/{base}.csv.gz", cycle_table=f"{RESULTS}/cycles/{base}.table.csv")
    out["metrics"] = f"{RESULTS}/metrics/{base}.csv"
    if trial_kind(trial) == "gait":
        out["spatiotemporal"] = f"{RESULTS}/spatiotemporal/{base}.csv"
    if lyapunov_wanted(trial, config):
        out.update(lyapunov=f"{RESULTS}/lyapunov/{base}.json", portrait=f"{RESULTS}/portrait/{base}.csv.gz")
    return out


def subject_outputs(subject: Subject, config: Mapping) -> list[str]:
    """The files of a subject's job: its validation stamp, then every trial's files in manifest order."""
    files = [f"{RESULTS}/validated/{subject.id}.txt"]
    for trial in subject.trials:
        files.extend(trial_outputs(trial, config).values())
    return files


def for_trial(subject: Subject, trial: Trial, config: Mapping) -> tuple[Subject, dict]:
    """The subject and the config a trial is analysed with: its subject.yaml ``settings`` applied."""
    from gaitstats.config import trial_config

    source = f"{subject.folder / 'subject.yaml'}, trial {trial.id}"
    return subject.for_trial(trial), trial_config(config, trial.settings, source=source)


def process_trial(subject: Subject, trial: Trial, config: Mapping) -> dict[str, Any]:
    """Run every step of :mod:`gaitstats.workflow.steps` on one trial.

    Returns
    -------
    dict
        Product name (the keys of :func:`trial_outputs`) -> table or dict.
    """
    from gaitstats.workflow import steps as P

    subject, config = for_trial(subject, trial, config)
    signals, grf, report, markers = P.ingest_trial(subject, trial, config)
    filtered, filtered_grf = P.filter_trial(signals, grf, report, config)
    out: dict[str, Any] = {"ingest_report": report, "ingest_signals": signals, "ingest_grf": grf,
                           "filtered_signals": filtered, "filtered_grf": filtered_grf}
    if trial_kind(trial) == "brace":
        out["metrics"] = P.compute_trial_metrics(subject, trial, config, signals=signals, report=report)
        return out
    events = P.detect_trial_events(filtered, filtered_grf, report, config)
    cycles, table = P.normalize_trial_cycles(filtered, filtered_grf, events, report, config)
    out.update(ingest_markers=markers, events=events, cycles=cycles, cycle_table=table,
               metrics=P.compute_trial_metrics(subject, trial, config, cycles=cycles, cycle_table=table),
               spatiotemporal=P.compute_trial_spatiotemporal(subject, trial, config, events=events,
                                                             cycle_table=table, foot_markers=markers,
                                                             report=report))
    if lyapunov_wanted(trial, config):
        out["lyapunov"], out["portrait"] = P.estimate_trial_lyapunov(
            subject, trial, config, signals=filtered, cycles=cycles, cycle_table=table)
    return out


def trial_message(trial: Trial, message: str) -> str:
    """A step's message about a trial (``AB01/walk: ...``) as one naming the trial's file.

    The steps name a trial by subject and id; a lab fixes a file, so the line starts with
    the trial's C3D (else treadmill, controller or brace file) instead.  Other lines are kept.
    """
    tag = f"{trial.subject}/{trial.id}"
    main = next((trial.files[k] for k in ("c3d", "treadmill", "controller_log", "brace_force") if k in trial.files),
                None)
    lines = [f"{main} (trial {trial.id}){line[len(tag):]}" if main is not None and line.startswith(tag) else line
             for line in message.splitlines()]
    return "\n".join(lines)


def process_subject(subject: Subject, config: Mapping) -> Iterator[tuple[Trial, dict[str, Any]]]:
    """Process the trials of a subject one at a time; report every bad trial, not just the first.

    Yields ``(trial, products)`` for each trial that worked.  Each raw file is read once:
    the readers' checks are the validation.  After the last trial, if any trial failed,
    raises one :class:`GaitDataError` with every problem found (one line each, naming the
    file), so a damaged folder is fixed in one go.
    """
    problems: list[str] = []
    for trial in subject.trials:
        try:
            products = process_trial(subject, trial, config)
        except GaitDataError as exc:
            problems.extend(trial_message(trial, str(exc)).splitlines())
            continue
        yield trial, products
    if problems:
        from gaitstats.workflow.checks import one_line_per_cause

        raise GaitDataError("\n".join(one_line_per_cause(problems)))


#: The products of a trial that its study's job reads.
STUDY_INPUTS = ("metrics", "cycles", "cycle_table", "lyapunov", "portrait", "spatiotemporal")


def study_inputs(trial: Trial, config: Mapping) -> dict[str, str]:
    """The files of one trial that its study's job reads: product name -> path."""
    return {k: v for k, v in trial_outputs(trial, config).items() if k in STUDY_INPUTS}


def read_study_inputs(config: Mapping, pairs) -> list[tuple[Subject, Trial, dict[str, Any]]]:
    """The trials of a study with the products its job reads, each subject's manifest loaded once.

    Parameters
    ----------
    pairs : iterable of (str, str)
        ``(subject id, trial id)`` of the study's trials, in the order to keep.
    """
    from gaitstats.manifest import load_subject
    from gaitstats.workflow.products import read_product

    subjects: dict[str, Subject] = {}
    out = []
    for subject_id, trial_id in pairs:
        if subject_id not in subjects:
            subjects[subject_id] = load_subject(config["raw_dir"], subject_id, studies=config["studies"])
        trial = subjects[subject_id].trial(trial_id)
        products = {name: read_product(path) for name, path in study_inputs(trial, config).items()}
        out.append((subjects[subject_id], trial, products))
    return out


#: The SPM tables of a study (:func:`gaitstats.stats.spm.spm_tables`), ``results/stats/<study>/spm_<table>.csv``.
SPM_TABLES = ("tests", "clusters", "curves", "means")


def spm_wanted(study: str, config: Mapping) -> bool:
    """Whether the SPM step tests the curves of ``study`` (config ``spm.enabled`` and ``spm.studies``)."""
    return bool(config["spm"]["enabled"]) and study in config["spm"]["studies"]


def check_spm_config(config: Mapping, gait_studies, run_studies=None) -> None:
    """Each study named under ``spm.studies`` exists and, when this run has its trials, has gait trials.

    ``run_studies``: the studies with trials in this run (None: every study named); a study
    without trials in the run has no job and is not checked further.
    """
    if not config["spm"]["enabled"]:
        return
    for study in config["spm"]["studies"]:
        where = f"config/config.yaml: spm.studies.{study}"
        if study not in config["studies"]:
            raise GaitDataError(f"{where}: no such study; the studies are {sorted(config['studies'])}.")
        if run_studies is not None and study not in run_studies:
            continue
        if study not in gait_studies:
            raise GaitDataError(f"{where}: the study has no gait trials, so no gait-cycle curves to test "
                                "(the brace study logs strap forces without gait events); remove it.")


def spm_figure_files(study: str, config: Mapping) -> dict[str, dict[str, str]]:
    """Signal -> the PDF, PNG and data CSV of its SPM figure (``results/figures/spm_<study>_<signal>.*``)."""
    if not spm_wanted(study, config):
        return {}
    out = {}
    for signal in config["spm"]["studies"][study]["signals"]:
        stem = f"{RESULTS}/figures/spm_{study}_{signal}"
        out[signal] = {"pdf": f"{stem}.pdf", "png": f"{stem}.png", "data": f"{stem}.csv"}
    return out


def study_outputs(study: str, config: Mapping, trials: list[Trial]) -> dict[str, str]:
    """The files of a study's job: product name -> path.

    ``metrics``; with gait trials ``curves`` and ``spatiotemporal``; when the study asks for it ``lyapunov`` and
    ``portrait``; and for each tested metric ``stats.<metric>.<table>`` with the tables
    ``json``, ``anova``, ``posthoc``, ``shapiro``; with gait trials and :func:`spm_wanted`
    ``spm.<table>`` for the tables of :data:`SPM_TABLES`.
    """
    cfg = config["studies"][study]
    out = {"metrics": f"{RESULTS}/metrics/{study}.csv"}
    if any(trial_kind(t) == "gait" for t in trials):
        out["curves"] = f"{RESULTS}/curves/{study}.csv"
        out["spatiotemporal"] = f"{RESULTS}/spatiotemporal/{study}.csv"
        if cfg["lyapunov"]:
            out.update(lyapunov=f"{RESULTS}/lyapunov/{study}.csv", portrait=f"{RESULTS}/portrait/{study}.csv")
        if spm_wanted(study, config):
            out.update({f"spm.{t}": f"{RESULTS}/stats/{study}/spm_{t}.csv" for t in SPM_TABLES})
    for metric in cfg["stats_metrics"]:
        stem = f"{RESULTS}/stats/{study}/{metric}"
        out.update({f"stats.{metric}.json": f"{stem}.json", f"stats.{metric}.anova": f"{stem}.csv",
                    f"stats.{metric}.posthoc": f"{stem}.posthoc.csv", f"stats.{metric}.shapiro": f"{stem}.shapiro.csv"})
    return out


def analyse_study(study: str, config: Mapping, trials: list[tuple[Subject, Trial, Mapping[str, Any]]],
                  ) -> dict[str, Any]:
    """A study's tables and statistics from the per-trial products of its trials.

    Parameters
    ----------
    trials : list of (Subject, Trial, dict)
        Each trial of the study with its products as read back from the files of
        :func:`trial_outputs` (``metrics``; gait trials ``cycles`` and ``cycle_table``;
        with Lyapunov ``lyapunov`` and ``portrait``).

    Returns
    -------
    dict
        Product name (the keys of :func:`study_outputs`) -> table or dict.
    """
    import pandas as pd

    from gaitstats.workflow import steps as P
    from gaitstats import stats

    heights = {s.id: s.height_m for s, _, _ in trials}
    out: dict[str, Any] = {"metrics": P.collect_study_metrics([p["metrics"] for _, _, p in trials], study, config,
                                                              heights_m=heights)}
    gait = [(s, t, p) for s, t, p in trials if "cycles" in p]
    if gait:
        out["curves"] = P.collect_curves([(s, t, p["cycles"], p["cycle_table"]) for s, t, p in gait], study, config)
        out["spatiotemporal"] = P.collect_spatiotemporal(
            [(s, t, p["spatiotemporal"], p["cycle_table"]) for s, t, p in gait], study, config)
        if config["studies"][study]["lyapunov"]:
            out["lyapunov"] = P.collect_lyapunov([p["lyapunov"] for _, _, p in gait])
            out["portrait"] = pd.concat([p["portrait"] for _, _, p in gait], ignore_index=True)
        if spm_wanted(study, config):
            tables = P.compute_study_spm([(s, t, p["cycles"], p["cycle_table"]) for s, t, p in gait], study, config)
            out.update({f"spm.{name}": table for name, table in tables.items()})
    for metric in config["studies"][study]["stats_metrics"]:
        report = P.compute_study_stats(out["metrics"], study, metric, config)
        tables = stats.summary_tables(report)
        out[f"stats.{metric}.json"] = stats.summary_dict(report)
        out[f"stats.{metric}.anova"] = P.stats_summary_row(report, tables)
        out[f"stats.{metric}.posthoc"] = tables["posthoc"]
        out[f"stats.{metric}.shapiro"] = tables["shapiro"]
    return out


def check_declared(written: list[str], declared: list[str], *, job: str) -> None:
    """Fail loudly if a job wrote other files than its rule declares (a bug, not bad data)."""
    if sorted(map(str, written)) != sorted(map(str, declared)):
        missing = sorted(set(map(str, declared)) - set(map(str, written)))
        extra = sorted(set(map(str, written)) - set(map(str, declared)))
        raise RuntimeError(f"{job}: files written differ from the rule's outputs; missing {missing}, extra {extra}.")
