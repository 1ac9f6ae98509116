"""Reader of the brace strap-force log (file kind ``brace_force``, docs/raw-data.md §3.4).

The knee-brace study logged two flexible force sensors, at the top (thigh) and
bottom (shank) strap, through a wireless Arduino/XBee unit whose receiver ran at
90 Hz and whose data a Python serial logger wrote to CSV (thesis §5.4.1).  Such a
logger occasionally writes a damaged line (bytes lost on the serial link) and
may leave a half-written last line when it is stopped.  :func:`read_brace_force`
drops those two kinds of line with a :class:`~gaitstats.errors.GaitDataWarning`;
every other problem stops with a :class:`~gaitstats.errors.GaitDataError` that
names the file and the line or column.

The private helpers (``_read_text``, ``_read_csv_lines``, ``_check_time``,
``_check_finite``, ``_check_sensor``) are generic on purpose: the controller-log
and treadmill readers make the same checks, and the shared parts can later move
into one module.
"""

from __future__ import annotations

import gzip
import io
import math
import re
import warnings
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = ["BRACE_FORCE_COLUMNS", "BraceForceLog", "read_brace_force"]

#: Columns of a brace strap-force log and their units.
BRACE_FORCE_COLUMNS = {"time_s": "s", "strap_top_N": "N", "strap_bottom_N": "N"}

_CONFIG_KEY = "brace_force"
#: More dropped (damaged) lines than this fraction of the data lines means a damaged file.
_MAX_DROPPED_FRACTION = 0.01
#: ... but a handful of dropped lines is accepted even in a short file.
_MAX_DROPPED_ALWAYS = 5
#: A sensor at its maximum reading for at least this long is saturated, s.
_SATURATION_MIN_S = 0.5


@dataclass(frozen=True)
class BraceForceLog:
    """A brace strap-force log, read and checked.

    Attributes
    ----------
    path : Path
        The file read.
    time_s : ndarray, shape (n_samples,)
        Logger clock, s, strictly increasing.  Read-only.
    strap_top_N, strap_bottom_N : ndarray, shape (n_samples,)
        Force at the top (thigh) and bottom (shank) strap sensor, N.  Read-only.
    rate_hz : float
        Sampling rate measured from ``time_s``, Hz (within the tolerance of the declared rate).
    declared_rate_hz : float
        Rate the config declares (``brace_force.rate_hz``), Hz.
    warnings : tuple of str
        Messages of the warnings issued while reading (dropped damaged lines), in file order.
    dropped_lines : tuple of int
        1-based line numbers of the lines dropped.
    """

    path: Path
    time_s: np.ndarray
    strap_top_N: np.ndarray
    strap_bottom_N: np.ndarray
    rate_hz: float
    declared_rate_hz: float
    warnings: tuple[str, ...] = ()
    dropped_lines: tuple[int, ...] = ()

    @property
    def n_samples(self) -> int:
        """Number of samples kept."""
        return int(self.time_s.size)

    def to_frame(self) -> pd.DataFrame:
        """Return the samples as a DataFrame with columns ``time_s, strap_top_N, strap_bottom_N``."""
        return pd.DataFrame(
            {"time_s": self.time_s, "strap_top_N": self.strap_top_N, "strap_bottom_N": self.strap_bottom_N}
        )


# --------------------------------------------------------------------------- generic helpers


def _read_text(path: Path) -> str:
    """Return the text of a plain or gzip-compressed file (damaged bytes become U+FFFD)."""
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise GaitDataError(f"{path}: file not found.") from None
    except OSError as exc:
        raise GaitDataError(f"{path}: cannot be read ({exc.strerror}).") from None
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError, zlib.error) as exc:
            raise GaitDataError(
                f"{path}: damaged gzip file ({exc}); expected a complete .csv.gz. Copy the file again from the lab."
            ) from None
    elif path.suffix == ".gz":
        raise GaitDataError(f"{path}: named .gz but not gzip-compressed; expected a gzip file or a plain .csv name.")
    return raw.decode("utf-8", errors="replace")


#: Characters that do not occur in a line of a CSV log: control characters (but tab), DEL, C1 controls, U+FFFD.
_GARBAGE_CHARACTERS = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f\ufffd]")


def _is_garbage(line: str) -> bool:
    """True for a line with undecodable bytes or control characters (serial-link damage)."""
    return _GARBAGE_CHARACTERS.search(line) is not None


def _read_csv_lines(
    path: Path,
    *,
    required: Mapping[str, str],
    rename: Mapping[str, str],
    scale: Mapping[str, Any],
    config_key: str,
):
    """Parse a one-header CSV log into float columns, dropping damaged lines.

    Parameters
    ----------
    path : Path
        The file (``.csv`` or ``.csv.gz``).
    required : mapping of str to str
        Gaitstats column names the file must have (after renaming) and their units.
    rename, scale : mapping
        The lab's column name to the gaitstats name; gaitstats name to the factor that
        converts it to SI (applied after renaming).
    config_key : str
        Config section holding ``rename``/``scale``, named in messages.

    Returns
    -------
    columns : dict of str to ndarray
        The required columns, scaled, as floats (NaN where the file says ``nan``).
    line_numbers : ndarray of int
        1-based file line of every sample.
    notes : list of str
        Messages of the warnings issued (each also sent through ``warnings.warn``).
    dropped : list of int
        Line numbers of the dropped lines.
    """
    rename = dict(rename or {})
    scale = dict(scale or {})
    text = _read_text(path)
    lines = text.split("\n")
    ends_with_newline = lines[-1] == ""
    if ends_with_newline:
        lines.pop()
    lines = [line[:-1] if line.endswith("\r") else line for line in lines]
    expected = list(required)
    units = [required[c] for c in expected]
    if not lines or not lines[0].strip():
        raise GaitDataError(
            f"{path}: empty file; expected a header line with the columns {expected} ({', '.join(units)}) "
            "and one line per sample."
        )
    found = [h.strip().strip('"').lstrip("\ufeff") for h in lines[0].split(",")]
    names = [rename.get(h, h) for h in found]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise GaitDataError(
            f"{path}: line 1: column(s) {duplicates} appear more than once after renaming; found header {found}. "
            f"Expected each of {expected} once; fix {config_key}.rename in config/config.yaml."
        )
    missing = [c for c in expected if c not in names]
    if missing:
        shown = f"{found} (after rename: {names})" if rename else f"{found}"
        raise GaitDataError(
            f"{path}: missing column(s) {missing}. Expected columns {expected} ({', '.join(units)}); "
            f"found {shown}. If the lab names them differently, add a rename (the lab's name: the gaitstats name) "
            f"under {config_key}.rename in config/config.yaml."
        )
    for col, factor in scale.items():
        if col not in expected:
            raise GaitDataError(
                f"{path}: {config_key}.scale in config/config.yaml names column {col!r}, which this kind does not "
                f"have; expected one of {expected} (gaitstats names, after renaming). Fix {config_key}.scale."
            )
        if isinstance(factor, bool) or not isinstance(factor, (int, float)) or not math.isfinite(factor) or factor == 0:
            raise GaitDataError(
                f"{path}: {config_key}.scale.{col} in config/config.yaml is {factor!r}; expected a finite, "
                "non-zero number (the factor converting the file's unit to SI)."
            )
    index = {c: names.index(c) for c in expected}
    n_fields = len(found)

    fast = _parse_clean(lines[1:], n_fields=n_fields)
    if fast is not None:  # the common case: no damaged line, every value a number
        data = fast[:, [index[c] for c in expected]]
        columns = {col: data[:, j] * float(scale.get(col, 1.0)) for j, col in enumerate(expected)}
        return columns, np.arange(2, len(lines) + 1), [], []

    rows: list[list[float]] = []
    line_numbers: list[int] = []
    notes: list[str] = []
    dropped: list[int] = []
    last = len(lines)  # 1-based number of the last line

    def drop(line_no: int, why: str) -> None:
        message = f"{path}: line {line_no}: {why}; the line was dropped."
        notes.append(message)
        dropped.append(line_no)
        warnings.warn(message, GaitDataWarning, stacklevel=4)

    for line_no, line in enumerate(lines[1:], start=2):
        is_last = line_no == last
        if _is_garbage(line):
            drop(line_no, f"damaged line (unreadable bytes or control characters) {line[:40]!r}")
            continue
        fields = line.split(",")
        if len(fields) != n_fields:
            if is_last and len(fields) < n_fields:
                drop(line_no, f"truncated last line ({len(fields)} of {n_fields} fields) {line[:40]!r}")
            elif not line.strip():
                drop(line_no, "empty line")
            else:
                drop(line_no, f"damaged line ({len(fields)} fields, expected {n_fields}) {line[:40]!r}")
            continue
        values = []
        for col in expected:
            cell = fields[index[col]].strip()
            try:
                values.append(float(cell))
            except ValueError:
                if is_last and not ends_with_newline and (cell == "" or cell in "+-." or cell.endswith(("e", "E"))):
                    values = None
                    break
                raise GaitDataError(
                    f"{path}: line {line_no}, column {col}: expected a number ({required[col]}); "
                    f"found {cell!r}. Fix or remove the line."
                ) from None
        if values is None:
            drop(line_no, f"truncated last line (an incomplete value) {line[:40]!r}")
            continue
        rows.append(values)
        line_numbers.append(line_no)

    n_data = len(lines) - 1
    if len(dropped) > max(_MAX_DROPPED_ALWAYS, _MAX_DROPPED_FRACTION * n_data):
        raise GaitDataError(
            f"{path}: {len(dropped)} of {n_data} data lines are damaged (first at lines {dropped[:5]}); "
            f"expected at most {max(_MAX_DROPPED_ALWAYS, int(_MAX_DROPPED_FRACTION * n_data))}. "
            "The file is too damaged to use; copy it again from the logger."
        )
    data = np.asarray(rows, dtype=float).reshape(-1, len(expected))
    columns = {}
    for j, col in enumerate(expected):
        x = data[:, j].copy()
        if col in scale:
            x *= float(scale[col])
        columns[col] = x
    return columns, np.asarray(line_numbers, dtype=int), notes, dropped


def _parse_clean(lines: list[str], *, n_fields: int):
    """Parse data lines with NumPy's C reader; None if any line needs the line-by-line parser."""
    if not lines or any(_is_garbage(line) for line in (lines[0], lines[-1])):
        return None
    text = "\n".join(lines)
    if _is_garbage(text):
        return None
    try:
        data = np.loadtxt(io.StringIO(text), delimiter=",", comments=None, dtype=float, ndmin=2)
    except ValueError:
        return None
    return data if data.shape == (len(lines), n_fields) else None


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Return ``(start, stop)`` index pairs of the runs of True in a 1-D boolean array."""
    padded = np.concatenate(([0], mask.astype(np.int8), [0]))
    edges = np.flatnonzero(np.diff(padded))
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def _check_finite(path: Path, name: str, values: np.ndarray, line_numbers: np.ndarray, *, unit: str) -> None:
    """Stop on NaN or infinite values, naming the runs of missing samples."""
    bad = ~np.isfinite(values)
    if not bad.any():
        return
    runs = _runs(bad)
    start, stop = max(runs, key=lambda r: r[1] - r[0])
    raise GaitDataError(
        f"{path}: column {name}: {int(bad.sum())} missing or infinite value(s) in {len(runs)} run(s), "
        f"the first at line {line_numbers[runs[0][0]]}, the longest {stop - start} sample(s) at lines "
        f"{line_numbers[start]}-{line_numbers[stop - 1]}; expected a finite value ({unit}) in every sample. "
        "The logger lost the signal there; cut the trial or re-record it."
    )


def _check_time(
    path: Path,
    time_s: np.ndarray,
    line_numbers: np.ndarray,
    *,
    rate_hz: float,
    rate_tolerance_pct: float,
    config_key: str,
) -> float:
    """Check a time column (finite, strictly increasing, at the declared rate); return the measured rate, Hz.

    The measured rate counts the sampling steps between the first and last sample,
    so a gap left by a dropped line does not bias it.
    """
    if time_s.size < 2:
        raise GaitDataError(f"{path}: {time_s.size} sample(s); expected at least 2 lines of data after the header.")
    _check_finite(path, "time_s", time_s, line_numbers, unit="s")
    dt = np.diff(time_s)
    bad = np.flatnonzero(dt <= 0)
    if bad.size:
        i = int(bad[0])
        how = "repeats" if dt[i] == 0 else "goes back from"
        raise GaitDataError(
            f"{path}: line {line_numbers[i + 1]}: time_s {how} the previous stamp: {float(time_s[i + 1])!r} s after "
            f"{float(time_s[i])!r} s at line {line_numbers[i]}; expected strictly increasing time stamps "
            f"({bad.size} such place(s) in the file). The logger clock was reset or lines were duplicated; "
            "fix the file or split it into separate trials."
        )
    step_s = float(np.median(dt))
    steps = float(np.maximum(np.rint(dt / step_s), 1.0).sum())
    measured_hz = steps / float(time_s[-1] - time_s[0])
    off_pct = abs(measured_hz - rate_hz) / rate_hz * 100.0
    if off_pct > rate_tolerance_pct:
        raise GaitDataError(
            f"{path}: sampling rate measured from time_s is {measured_hz:.4g} Hz; expected the declared "
            f"{rate_hz:g} Hz within {rate_tolerance_pct:g} % (found {off_pct:.1f} % off). Set "
            f"{config_key}.rate_hz in config/config.yaml to the logger's rate, or, if time_s is not in seconds, "
            f"convert it with {config_key}.scale."
        )
    return measured_hz


def _check_sensor(path: Path, name: str, values: np.ndarray, line_numbers: np.ndarray, *, rate_hz: float) -> None:
    """Stop on a dead (all zero or constant) or saturated force sensor."""
    _check_finite(path, name, values, line_numbers, unit="N")
    where = f"lines {line_numbers[0]}-{line_numbers[-1]}"
    if np.all(values == 0.0):
        raise GaitDataError(
            f"{path}: column {name} is 0 N in all {values.size} samples ({where}); expected a strap force. "
            "The sensor was unplugged or the column is the wrong one (see brace_force.rename in config/config.yaml)."
        )
    if np.ptp(values) == 0.0:
        raise GaitDataError(
            f"{path}: column {name} is constant at {float(values[0])!r} N in all {values.size} samples ({where}); "
            "expected a varying strap force. The sensor or its channel is stuck; re-record the trial."
        )
    top = float(values.max())
    start, stop = max(_runs(values == top), key=lambda r: r[1] - r[0])
    min_samples = max(2, int(math.ceil(_SATURATION_MIN_S * rate_hz)))
    if stop - start >= min_samples:
        raise GaitDataError(
            f"{path}: column {name} is saturated: it stays at its maximum {top!r} N for {stop - start} "
            f"consecutive samples ({(stop - start) / rate_hz:.2f} s, lines {line_numbers[start]}-"
            f"{line_numbers[stop - 1]}); expected a varying force below the sensor's range "
            f"(at most {min_samples - 1} samples at the maximum). The peak force of this trial is unknown; "
            "re-record it with the strap refitted or a sensor of larger range."
        )


# --------------------------------------------------------------------------- public reader


def read_brace_force(path, *, rate_hz=90.0, rate_tolerance_pct=2.0, rename=None, scale=None) -> BraceForceLog:
    """Read and check a brace strap-force log (``brace/<trial>.csv[.gz]``).

    Parameters
    ----------
    path : str or Path
        The CSV file, plain or gzip-compressed; one header line with ``time_s``,
        ``strap_top_N`` and ``strap_bottom_N`` (other columns are ignored).
    rate_hz : float, optional
        Declared sampling rate, Hz (config ``brace_force.rate_hz``; the thesis logger: 90 Hz).
    rate_tolerance_pct : float, optional
        Largest accepted difference between the measured and declared rate, % of the declared rate.
    rename : mapping of str to str, optional
        The lab's column name to the gaitstats name (config ``brace_force.rename``), applied first.
    scale : mapping of str to float, optional
        Gaitstats column name to the factor converting it to SI (config ``brace_force.scale``),
        applied after renaming, e.g. ``{"time_s": 0.001}`` for a clock in ms.

    Returns
    -------
    BraceForceLog
        Time (s), both strap forces (N), the measured rate and the warnings issued.

    Raises
    ------
    GaitDataError
        If the file is missing or unreadable; a required column is missing after renaming;
        a value is not a number (naming line, column and the text); a value is missing
        (NaN) or infinite; time is not strictly increasing (naming the line); the measured
        rate differs from ``rate_hz`` by more than ``rate_tolerance_pct``; a sensor reads
        0 N throughout, is constant, or stays at its maximum for 0.5 s or more (saturated);
        or more than 1 % of the lines (at least 5) are damaged.
    TypeError
        If ``rename`` or ``scale`` is not a mapping.

    Warns
    -----
    GaitDataWarning
        For each dropped line, naming the file and the line: a damaged line from the
        serial logger (undecodable bytes or control characters, or a wrong number of
        fields) anywhere, and a truncated last line (fewer fields, or an incomplete
        value with no final newline).  A line with the right number of fields and
        readable text that is not a number is an error, not a warning.

    Examples
    --------
    >>> log = read_brace_force("raw/BR01/brace/brace_sa.csv.gz")  # doctest: +SKIP
    >>> log.rate_hz, log.strap_top_N.max()  # doctest: +SKIP
    """
    path = Path(path)
    for name, value in (("rename", rename), ("scale", scale)):
        if value is not None and not isinstance(value, Mapping):
            raise TypeError(f"{name} must be a mapping (config {_CONFIG_KEY}.{name}), not {type(value).__name__}")
    for name, value in (("rate_hz", rate_hz), ("rate_tolerance_pct", rate_tolerance_pct)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeError(f"{name} must be a number, not {type(value).__name__}")
        if not math.isfinite(value) or value < 0 or (name == "rate_hz" and value == 0):
            raise GaitDataError(
                f"{path}: {_CONFIG_KEY}.{name} in config/config.yaml is {value!r}; expected a positive number."
            )
    columns, line_numbers, notes, dropped = _read_csv_lines(
        path, required=BRACE_FORCE_COLUMNS, rename=rename or {}, scale=scale or {}, config_key=_CONFIG_KEY
    )
    time_s = columns["time_s"]
    measured_hz = _check_time(
        path,
        time_s,
        line_numbers,
        rate_hz=float(rate_hz),
        rate_tolerance_pct=float(rate_tolerance_pct),
        config_key=_CONFIG_KEY,
    )
    for name in ("strap_top_N", "strap_bottom_N"):
        _check_sensor(path, name, columns[name], line_numbers, rate_hz=measured_hz)
    for x in columns.values():
        x.flags.writeable = False
    return BraceForceLog(
        path=path,
        time_s=time_s,
        strap_top_N=columns["strap_top_N"],
        strap_bottom_N=columns["strap_bottom_N"],
        rate_hz=float(measured_hz),
        declared_rate_hz=float(rate_hz),
        warnings=tuple(notes),
        dropped_lines=tuple(dropped),
    )
