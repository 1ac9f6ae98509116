"""``gaitstats validate [RAW_DIR]``: check subject folders and every file against the format.

:func:`gaitstats.manifest.find_subjects` checks the metadata only (it runs each
time Snakemake parses the workflow and must be fast).  :func:`validate_raw`
also opens every data file with the reader of its kind and runs the per-trial steps
of the subject's job, with every check they make (:mod:`gaitstats.workflow.checks`),
so that ``gaitstats validate raw/`` finds a damaged file before the pipeline does.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path
from typing import Any, Mapping

from gaitstats.config import load_config
from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.manifest import load_subject, subject_folders, subject_problems, trial_kind
from gaitstats.workflow import steps
from gaitstats.workflow.checks import one_line_per_cause, read_trial_file

__all__ = ["HELP", "NAME", "add_arguments", "run", "validate_raw", "validate_subject"]

NAME = "validate"
HELP = "check subject folders and their files against the raw-data format (docs/raw-data.md)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``validate`` arguments to ``parser``."""
    parser.add_argument("raw_dir", nargs="?", default="raw", type=Path,
                        help="folder of subject folders, or one subject folder (default: raw)")
    parser.add_argument("--config", type=Path, default=Path("config/config.yaml"),
                        help="config with the declared studies and reader settings (default: config/config.yaml)")
    parser.add_argument("--metadata-only", action="store_true",
                        help="check subject.yaml files only, without opening the data files")
    parser.add_argument("--quiet", action="store_true", help="print problems only")


def run(args: argparse.Namespace) -> int:
    """Check ``args.raw_dir`` and print one line per problem; return the exit code (1 if any)."""
    config = load_config(args.config)
    if args.metadata_only:
        folders = [args.raw_dir] if (args.raw_dir / "subject.yaml").is_file() else subject_folders(args.raw_dir)
        problems = [m for f in folders for m in subject_problems(f, studies=config["studies"])]
        notes: list[str] = []
    else:
        problems, notes = validate_raw(args.raw_dir, config=config)
    for note in notes:
        print(f"warning: {note}", file=sys.stderr)
    for problem in problems:
        print(f"error: {problem}", file=sys.stderr)
    if problems:
        print(f"{args.raw_dir}: {len(problems)} problem(s).", file=sys.stderr)
        return 1
    if not args.quiet:
        print(f"{args.raw_dir}: ok")
    return 0


def validate_raw(raw_dir: Path, *, config: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """Check every subject folder under ``raw_dir`` (or ``raw_dir`` itself if it is one)."""
    raw_dir = Path(raw_dir)
    if (raw_dir / "subject.yaml").is_file():
        folders = [raw_dir]
    else:
        folders = subject_folders(raw_dir)
        if not folders:
            return [f"{raw_dir}: no subject folders (expected {raw_dir}/<SUBJECT>/subject.yaml)."], []
    problems: list[str] = []
    notes: list[str] = []
    for folder in folders:
        p, n = validate_subject(folder, config=config)
        problems.extend(p)
        notes.extend(n)
    return problems, notes


def validate_subject(folder: Path, *, config: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """Check one subject folder: metadata first, then every file of every trial.

    Returns
    -------
    problems, notes : list of str, list of str
        ``problems`` are errors (one line each, naming the file); ``notes`` are
        warnings the readers issued (a dropped damaged line, for example).
    """
    folder = Path(folder)
    problems = subject_problems(folder, studies=config.get("studies"))
    if problems:
        return problems, []
    subject = load_subject(folder.parent, folder.name, studies=config.get("studies"))
    notes: list[str] = []
    for trial in subject.trials:
        n_problems = len(problems)
        for kind, path in trial.files.items():
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", GaitDataWarning)
                try:
                    read_trial_file(kind, path, config, rate_hz=trial.rate_hz.get(kind))
                except GaitDataError as exc:
                    problems.extend(str(exc).splitlines())
            notes.extend(str(w.message) for w in caught if issubclass(w.category, GaitDataWarning))
        if len(problems) == n_problems:   # every file reads: the checks of the subject's job
            p, n = _job_checks(subject, trial, config)
            problems.extend(p)
            notes.extend(m for m in n if m not in notes)
    return one_line_per_cause(problems), notes


def _job_checks(subject, trial, config: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """Run the per-trial steps of the subject's job up to the cycles: every check they make.

    Ingest (plausibility, cross-checks, clock alignment, belt identification), filtering,
    events and cycles (``n_cycles_expected``).  The study's cycle selection is left to the
    run: it depends on how many cycles the study asks for, not on the folder.
    """
    from gaitstats.workflow.jobs import for_trial, trial_message

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", GaitDataWarning)
            subject, config = for_trial(subject, trial, config)
            signals, grf, report, _ = steps.ingest_trial(subject, trial, config)
            if trial_kind(trial) == "gait":
                filtered, filtered_grf = steps.filter_trial(signals, grf, report, config)
                events = steps.detect_trial_events(filtered, filtered_grf, report, config)
                steps.normalize_trial_cycles(filtered, filtered_grf, events, report, config)
    except GaitDataError as exc:
        return trial_message(trial, str(exc)).splitlines(), []
    return [], list(report["warnings"]) + [str(w.message) for w in caught if issubclass(w.category, GaitDataWarning)]
