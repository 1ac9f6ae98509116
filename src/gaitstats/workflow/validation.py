"""Deep validation of a raw-data folder: metadata and the contents of every file.

:func:`gaitstats.manifest.find_subjects` checks the metadata only (it runs each
time Snakemake parses the workflow and must be fast).  :func:`validate_raw`
also opens every data file with the reader of its kind, so that ``gaitstats
validate raw/`` finds a damaged file before the pipeline does.
"""

from __future__ import annotations

import importlib
import warnings
from pathlib import Path
from typing import Any, Mapping

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.manifest import _subject_folders, load_subject, subject_problems

__all__ = ["read_trial_file", "validate_raw", "validate_subject", "write_validation_report"]

# kind -> (module, function, config section with the reader's settings)
_READERS = {
    "c3d": ("gaitstats.io.c3d", "read_c3d", "c3d"),
    "treadmill": ("gaitstats.io.treadmill", "read_treadmill_csv", "treadmill"),
    "controller_log": ("gaitstats.io.prosthesis_log", "read_controller_log", "controller_log"),
    "brace_force": ("gaitstats.io.brace", "read_brace_force", "brace_force"),
}


def read_trial_file(kind: str, path: Path, config: Mapping[str, Any] | None = None):
    """Read one raw file with the reader of its kind and the reader settings of ``config``.

    Raises
    ------
    GaitDataError
        For any problem in the file (from the reader), or an unknown kind.
    """
    if kind not in _READERS:
        raise GaitDataError(f"{path}: unknown file kind {kind!r}; expected one of {sorted(_READERS)}.")
    module, function, section = _READERS[kind]
    reader = getattr(importlib.import_module(module), function)
    settings = dict((config or {}).get(section) or {}) if section else {}
    return reader(Path(path), **settings)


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
        for kind, path in trial.files.items():
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", GaitDataWarning)
                try:
                    read_trial_file(kind, path, config)
                except GaitDataError as exc:
                    problems.extend(str(exc).splitlines())
            notes.extend(str(w.message) for w in caught if issubclass(w.category, GaitDataWarning))
    return problems, notes


def validate_raw(raw_dir: Path, *, config: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """Check every subject folder under ``raw_dir`` (or ``raw_dir`` itself if it is one)."""
    raw_dir = Path(raw_dir)
    if (raw_dir / "subject.yaml").is_file():
        folders = [raw_dir]
    else:
        folders = _subject_folders(raw_dir)
        if not folders:
            return [f"{raw_dir}: no subject folders (expected {raw_dir}/<SUBJECT>/subject.yaml)."], []
    problems: list[str] = []
    notes: list[str] = []
    for folder in folders:
        p, n = validate_subject(folder, config=config)
        problems.extend(p)
        notes.extend(n)
    return problems, notes


def write_validation_report(path: Path, *, folder: Path, notes: list[str]) -> None:
    """Write the stamp of a validated subject folder: the folder and any reader warnings."""
    lines = [f"{folder}: ok"] + [f"warning: {n}" for n in notes]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
