"""Subject discovery and the raw-data format (docs/raw-data.md).

The Snakefile calls :func:`find_subjects` and :func:`find_trials` when it parses
the workflow, so every subject folder under ``raw/`` with a ``subject.yaml`` joins
the run without editing anything else.  Metadata are checked here, once, at the
boundary: a folder that does not follow the format stops the run with a message
naming the file and the field.  The contents of the data files are checked by
the readers in :mod:`gaitstats.io` (see :func:`gaitstats.commands.validate.validate_raw`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

from gaitstats.errors import GaitDataError
from gaitstats.schema import load_yaml, schema, schema_problems

__all__ = [
    "FILE_KINDS",
    "Subject",
    "Trial",
    "find_subjects",
    "find_trials",
    "duplicate_key_problems",
    "inspect_table",
    "load_subject",
    "subject_folders",
    "subject_problems",
    "trial_kind",
]

#: The file kinds a trial can have, in the order the pipeline uses them.
FILE_KINDS = ("c3d", "treadmill", "controller_log", "brace_force")
_AMPUTEE_GROUPS = {"transfemoral amputee", "transtibial amputee"}


@dataclass(frozen=True)
class Trial:
    """One trial of a subject, as its manifest entry describes it."""

    subject: str
    id: str
    study: str
    conditions: Mapping[str, Any]
    files: Mapping[str, Path]
    measurements: Mapping[str, Any] = field(default_factory=dict)
    notes: str = ""
    exclude: str | None = None
    exclude_cycles: tuple = ()   # ((cycle number, reason, side or None), ...)
    belt_sides: Mapping[str, str] = field(default_factory=dict)   # belt1 -> left, ... (declared)
    rate_hz: Mapping[str, float] = field(default_factory=dict)   # file kind -> declared rate, Hz
    settings: Mapping[str, Any] = field(default_factory=dict)   # config overrides: the subject's, then the trial's


@dataclass(frozen=True)
class Subject:
    """A subject folder: the contents of ``subject.yaml`` with absolute file paths."""

    id: str
    folder: Path
    sex: str
    height_m: float
    mass_kg: float
    group: str
    device_side: str | None
    age_years: float | None
    knee_width_m: float | None
    simulated: bool
    notes: str
    trials: tuple[Trial, ...]
    excluded: tuple[Trial, ...] = ()
    analysed_side: str | None = None   # left, right, both; None: the device side, else both

    @property
    def sides(self) -> tuple[str, ...]:
        """The sides whose cycles are analysed: ``analysed_side``, else the device side, else both."""
        chosen = self.analysed_side or self.device_side or "both"
        return ("left", "right") if chosen == "both" else (chosen,)

    def for_trial(self, trial: Trial) -> "Subject":
        """This subject as one of its trials is analysed: with the trial's ``settings.analysed_side``."""
        side = trial.settings.get("analysed_side")
        return self if side is None or side == self.analysed_side else replace(self, analysed_side=side)

    def trial(self, trial_id: str) -> Trial:
        """Return the trial called ``trial_id``; GaitDataError if there is none."""
        for t in self.trials:
            if t.id == trial_id:
                return t
        raise GaitDataError(
            f"{self.folder / 'subject.yaml'}: no trial {trial_id!r}; "
            f"the manifest lists {[t.id for t in self.trials]}."
        )


def trial_kind(trial: Trial) -> str:
    """Return ``"brace"`` or ``"gait"`` for a trial, from its file kinds."""
    if "brace_force" in trial.files:
        return "brace"
    if "controller_log" in trial.files or "c3d" in trial.files or "treadmill" in trial.files:
        return "gait"
    raise GaitDataError(
        f"trial {trial.subject}/{trial.id}: expected a controller_log, c3d, treadmill or brace_force file; "
        f"found {sorted(trial.files)}."
    )


def _condition_problems(where: Path, index: int, trial: Mapping, studies: Mapping) -> list[str]:
    study_name = trial.get("study")
    prefix = f"{where}: field trials[{index}]"
    if study_name not in studies:
        return [
            f"{prefix}.study: unknown study {study_name!r}; expected one of {sorted(studies)} "
            "(studies are declared under `studies:` in config/config.yaml)."
        ]
    declared = studies[study_name]["conditions"]
    problems = []
    for label, value in (trial.get("conditions") or {}).items():
        if label not in declared:
            problems.append(
                f"{prefix}.conditions.{label}: unknown condition label for study {study_name!r}; "
                f"expected one of {sorted(declared)}."
            )
            continue
        spec = declared[label]
        is_number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if spec["type"] == "number" and not (is_number and math.isfinite(value)):
            problems.append(f"{prefix}.conditions.{label}: expected a number; found {value!r}.")
        elif spec["type"] == "string" and not isinstance(value, str):
            problems.append(f"{prefix}.conditions.{label}: expected text; found {value!r}.")
        elif "levels" in spec and value not in spec["levels"]:
            problems.append(f"{prefix}.conditions.{label}: expected one of {spec['levels']}; found {value!r}.")
    within = studies[study_name]["within"]
    if within not in (trial.get("conditions") or {}):
        problems.append(
            f"{prefix}.conditions: missing {within!r}, the within-subject factor of study {study_name!r}."
        )
    return problems


def duplicate_key_problems(path: Path) -> list[str]:
    """Keys that appear twice in one mapping of a YAML file (YAML itself keeps the last, silently).

    Returns
    -------
    list of str
        One message per repeated key, naming the file, both lines and the field; empty when the
        file has none or is not valid YAML (:func:`gaitstats.schema.load_yaml` reports that).
    """
    import yaml

    try:
        root = yaml.compose(Path(path).read_text(encoding="utf-8-sig"), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except (yaml.YAMLError, OSError, UnicodeDecodeError):
        return []
    problems: list[str] = []

    def walk(node, where: str) -> None:
        if isinstance(node, yaml.MappingNode):
            seen: dict[str, int] = {}
            for key, value in node.value:
                name = str(key.value)
                line = key.start_mark.line + 1
                field_name = f"{where}.{name}" if where else name
                if name in seen:
                    problems.append(f"{path}: line {line}: field {field_name} appears twice (also line {seen[name]}); "
                                    "YAML would keep the last value silently. Expected each field once: delete one.")
                else:
                    seen[name] = line
                walk(value, field_name)
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                walk(item, f"{where}[{i}]")

    walk(root, "")
    return problems


#: Body fields whose schema bounds suggest a unit when a value falls outside: field -> (unit, bounds).
_BODY_BOUNDS = {"mass_kg": ("kg", (10.0, 300.0)), "height_m": ("m", (0.5, 2.5))}


def _with_causes(problems: list[str], data: Mapping, where: Path) -> list[str]:
    """Add the likely unit mistake (grams, pounds, cm) to a schema problem of mass_kg or height_m."""
    from gaitstats.plausibility import likely_cause

    out = []
    for line in problems:
        for name, (unit, bounds) in _BODY_BOUNDS.items():
            value = data.get(name)
            if line.startswith(f"{where}: field {name}:") and isinstance(value, (int, float)) and value > 0:
                cause = likely_cause(float(value), float(value), bounds, unit=unit)
                if cause:
                    line = f"{line} Likely cause: {cause}."
        out.append(line)
    return out


def _non_latin(text: str) -> str:
    """Name the first character of ``text`` outside ``[A-Za-z0-9_]`` (1-based position), e.g. a look-alike letter.

    Examples
    --------
    >>> _non_latin("\u0410MP01")
    'U+0410 CYRILLIC CAPITAL LETTER A at position 1'
    >>> _non_latin("AMP01")
    ''
    """
    import unicodedata

    for position, char in enumerate(text, start=1):
        if not (char.isascii() and (char.isalnum() or char == "_")):
            name = unicodedata.name(char, "unnamed character")
            return f"U+{ord(char):04X} {name} at position {position}"
    return ""


def _id_problems(problems: list[str], data: Mapping, where: Path, folder: Path) -> list[str]:
    """Name the offending character of an id that breaks its pattern (a look-alike Cyrillic or Greek letter).

    A subject id typed with a non-Latin letter that looks Latin (U+0410 CYRILLIC CAPITAL LETTER A for
    A) breaks the id pattern and also differs from the folder name; both lines have one cause, so
    the folder-name line is dropped and the pattern line names the character and its position.
    """
    value = data.get("id")
    if not isinstance(value, str):
        return problems
    odd = _non_latin(value)
    if not odd:
        return problems
    out = []
    for line in problems:
        if line.startswith(f"{where}: field id: expected text matching"):
            line = (f"{line} Found {odd}; expected Latin letters and digits only. Likely cause: a look-alike "
                    "letter from another alphabet (a keyboard layout or a copied id); retype the id.")
        elif line.startswith(f"{where}: field id: expected the folder name"):
            continue
        out.append(line)
    return out


def subject_problems(folder: Path, *, studies: Mapping[str, Any] | None = None) -> list[str]:
    """Return every problem of a subject folder's metadata, one message per problem.

    Parameters
    ----------
    folder : Path
        The subject folder, holding ``subject.yaml``.
    studies : mapping, optional
        The ``studies`` section of the config; when given, each trial's study and
        condition labels are checked against it.

    Returns
    -------
    list of str
        Empty when the folder follows docs/raw-data.md.  Each message names the file
        and the field, says what was expected and what was found.
    """
    folder = Path(folder)
    where = folder / "subject.yaml"
    try:
        data = load_yaml(where)
    except GaitDataError as exc:
        return [str(exc)]
    if not isinstance(data, dict):
        return [f"{where}: expected a mapping of fields (id, sex, mass_kg, ..., trials); found {type(data).__name__}."]
    problems = duplicate_key_problems(where) + _with_causes(schema_problems(data, schema("subject.schema.yaml"), where),
                                                            data, where)
    if data.get("id") is not None and data.get("id") != folder.name:
        problems.append(f"{where}: field id: expected the folder name {folder.name!r}; found {data.get('id')!r}.")
    problems = _id_problems(problems, data, where, folder)
    if data.get("group") in _AMPUTEE_GROUPS and not data.get("device_side"):
        problems.append(f"{where}: field device_side: expected left or right for group {data['group']!r}; found none.")
    trials = data.get("trials") if isinstance(data.get("trials"), list) else []
    seen: dict[str, int] = {}
    listed: dict[str, tuple[int, str]] = {}
    for i, trial in enumerate(trials):
        if not isinstance(trial, dict):
            continue
        tid = trial.get("id")
        repeated_id = tid in seen
        if repeated_id:
            problems.append(f"{where}: field trials[{i}].id: duplicate trial id {tid!r} (also trials[{seen[tid]}]).")
        else:
            seen[tid] = i
        for kind, rel in (trial.get("files") or {}).items():
            if not isinstance(rel, str):
                continue
            target = (folder / rel).resolve()
            if not target.is_relative_to(folder.resolve()):
                problems.append(f"{where}: field trials[{i}].files.{kind}: {rel!r} points outside the subject folder.")
            elif not target.is_file():
                problems.append(f"{where}: field trials[{i}].files.{kind}: file {rel!r} does not exist in {folder}.")
            elif str(target) in listed and listed[str(target)][0] != i and not repeated_id:
                problems.append(f"{where}: field trials[{i}].files.{kind}: {rel!r} is also listed as "
                                f"{listed[str(target)][1]}; expected one file per trial (one recording, one "
                                "condition).")
                break
            else:
                listed.setdefault(str(target), (i, f"trials[{i}].files.{kind}"))
        if studies is not None:
            problems.extend(_condition_problems(where, i, trial, studies))
        if trial.get("study") == "brace":
            meas = trial.get("measurements") or {}
            for key in ("brace_f0_top_N", "brace_f0_bottom_N", "migration_mm"):
                if key not in meas:
                    problems.append(f"{where}: field trials[{i}].measurements.{key}: required for a brace trial; missing.")
    return problems


def merged_settings(subject_settings: Mapping[str, Any] | None, trial_settings: Mapping[str, Any] | None) -> dict:
    """A trial's ``settings``: the subject's, with the trial's over them section by section.

    Examples
    --------
    >>> merged_settings({"events": {"source": "auto"}, "markers": {"preset": "bts"}},
    ...                 {"events": {"source": "markers"}})
    {'events': {'source': 'markers'}, 'markers': {'preset': 'bts'}}
    """
    out = {key: dict(value) if isinstance(value, Mapping) else value for key, value in (subject_settings or {}).items()}
    for key, value in (trial_settings or {}).items():
        out[key] = {**out.get(key, {}), **value} if isinstance(value, Mapping) else value
    return out


def load_subject(raw_dir: Path, subject: str, *, studies: Mapping[str, Any] | None = None) -> Subject:
    """Read and check ``raw_dir/subject/subject.yaml``.

    Raises
    ------
    GaitDataError
        With every problem :func:`subject_problems` finds, one per line.
    """
    folder = Path(raw_dir) / subject
    problems = subject_problems(folder, studies=studies)
    if problems:
        raise GaitDataError("\n".join(problems))
    data = load_yaml(folder / "subject.yaml")
    trials = tuple(
        Trial(
            subject=data["id"],
            id=t["id"],
            study=t["study"],
            conditions=dict(t.get("conditions") or {}),
            files={kind: folder / rel for kind, rel in t["files"].items()},
            measurements=dict(t.get("measurements") or {}),
            notes=t.get("notes") or "",
            exclude=t.get("exclude"),
            exclude_cycles=tuple((int(c["cycle"]), str(c["reason"]), c.get("side"))
                                 for c in t.get("exclude_cycles") or ()),
            belt_sides=dict(t.get("belt_sides") or {}),
            rate_hz={kind: float(rate) for kind, rate in (t.get("rate_hz") or {}).items()},
            settings=merged_settings(data.get("settings"), t.get("settings")),
        )
        for t in data["trials"]
    )
    return Subject(
        id=data["id"],
        folder=folder,
        sex=data["sex"],
        height_m=float(data["height_m"]),
        mass_kg=float(data["mass_kg"]),
        group=data["group"],
        device_side=data.get("device_side"),
        age_years=data.get("age_years"),
        knee_width_m=data.get("knee_width_m"),
        simulated=bool(data.get("simulated", False)),
        notes=data.get("notes") or "",
        trials=tuple(t for t in trials if t.exclude is None),
        excluded=tuple(t for t in trials if t.exclude is not None),
        analysed_side=data.get("analysed_side"),
    )


def subject_folders(raw_dir: Path) -> list[Path]:
    """Return the subject folders under ``raw_dir`` (directories holding ``subject.yaml``), sorted.

    Hidden folders and folders whose name starts with ``_`` are skipped; the metadata are not checked.

    Raises
    ------
    GaitDataError
        If ``raw_dir`` is not a folder.
    """
    raw_dir = Path(raw_dir)
    if not raw_dir.is_dir():
        raise GaitDataError(f"{raw_dir}: raw-data folder not found (set raw_dir in config/config.yaml).")
    return sorted(
        p for p in raw_dir.iterdir() if p.is_dir() and not p.name.startswith((".", "_")) and (p / "subject.yaml").is_file()
    )


def find_subjects(raw_dir: Path, *, studies: Mapping[str, Any] | None = None) -> list[str]:
    """Return the ids of the subject folders under ``raw_dir``, sorted.

    A subject folder is a directory holding ``subject.yaml``; other folders and
    files (``README.md``) are ignored.

    Raises
    ------
    GaitDataError
        If any subject folder does not follow the format, naming the file and the
        field of every problem found; or if no subject folder exists.
    """
    folders = subject_folders(raw_dir)
    problems = [msg for folder in folders for msg in subject_problems(folder, studies=studies)]
    if problems:
        raise GaitDataError("\n".join(problems))
    if not folders:
        raise GaitDataError(f"{raw_dir}: no subject folders (expected {raw_dir}/<SUBJECT>/subject.yaml).")
    return [p.name for p in folders]


def find_trials(raw_dir: Path, subject: str) -> list[str]:
    """Return the trial ids of one subject in manifest order."""
    return [t.id for t in load_subject(raw_dir, subject).trials]


# Column that identifies each CSV kind (docs/raw-data.md section 3).
_KIND_MARKERS = {
    "controller_log": "ankle_angle_rad",
    "treadmill": "belt1_Fz_N",
    "brace_force": "strap_top_N",
}


def inspect_table(path: Path) -> dict:
    """Describe a CSV raw file: detected kind, columns, sampling rate and duration.

    Parameters
    ----------
    path : Path
        A ``.csv`` or ``.csv.gz`` file of one of the kinds in docs/raw-data.md.

    Returns
    -------
    dict
        ``kind``, ``columns``, ``n_samples``, ``rate_hz`` (from the median time step),
        ``duration_s``, ``time_start_s``.

    Raises
    ------
    GaitDataError
        If the file cannot be parsed, has no ``time_s`` column or matches no kind.
    """
    import pandas as pd

    path = Path(path)
    try:
        table = pd.read_csv(path)
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError, EOFError) as exc:
        raise GaitDataError(f"{path}: cannot be read as CSV ({exc}).") from None
    columns = [str(c) for c in table.columns]
    kinds = [kind for kind, marker in _KIND_MARKERS.items() if marker in columns]
    if len(kinds) != 1 or "time_s" not in columns:
        raise GaitDataError(
            f"{path}: unknown file kind; expected a time_s column and one of "
            f"{sorted(_KIND_MARKERS.values())} (docs/raw-data.md); found columns {columns}."
        )
    time = pd.to_numeric(table["time_s"], errors="coerce").to_numpy(dtype=float)
    # mean step over the whole file: robust to time stamps rounded to a few decimals
    step = float((time[-1] - time[0]) / (time.size - 1)) if time.size > 1 else float("nan")
    return {
        "file": str(path),
        "kind": kinds[0],
        "columns": columns,
        "n_samples": int(time.size),
        "rate_hz": round(1.0 / step, 3) if step > 0 else None,
        "time_start_s": float(time[0]) if time.size else None,
        "duration_s": float(time[-1] - time[0]) if time.size > 1 else 0.0,
    }
