"""Shared reading and checking of the CSV logs (controller logs, treadmill exports, brace logs).

Every CSV kind of ``docs/raw-data.md`` is one header line, comma separated, ``.`` as the
decimal mark, optionally gzip-compressed, with a ``time_s`` column.  :func:`read_log_table`
reads such a file once, fast (pandas' C parser), and checks it at the boundary:

* the lab's column names are mapped with the config rename map, then multiplied by the
  config scale factors (docs §5), then the columns are checked;
* every field is a number.  ``nan`` (any case) marks a missing value; an empty field,
  ``NA``, ``null`` or any other text stops with the file, line, column and text;
* no value is infinite;
* ``time_s`` is present in every row and increases strictly; gaps longer than 1.5
  samples (and not explained by a dropped line) are reported;
* the rate measured over the time span -- the number of sample steps between the first
  and last stamp divided by their distance, which is robust to rounded time stamps --
  matches the declared rate;
* a column that must be complete (the caller's ``complete``) holds no missing value;
  runs of missing values in the other columns are reported with their first line and
  length;
* serial-logger damage -- a truncated last line or a garbage line (wrong number of
  fields, control characters or undecodable bytes) -- is dropped with a
  :class:`~gaitstats.errors.GaitDataWarning`; more than a handful of such lines stops.

Line numbers in messages are those of the file as a text editor shows them: the header is
line 1, the first data row line 2.
"""

from __future__ import annotations

import gzip
import io
import math
import re
import warnings
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = ["LogTable", "emit_warnings", "nan_runs", "read_log_table"]

#: Field texts that mark a missing value.  Anything else that is not a number -- an empty
#: field, ``NA``, ``null`` -- is an error: a serial link or a spreadsheet leaves those
#: where a value was lost, not where the logger meant "no value".
_MISSING_TEXT = frozenset({"nan", "NaN", "NAN", "-nan", "-NaN", "+nan"})
#: Control characters (but tab), DEL, C1 controls and the replacement character of
#: undecodable bytes: a line holding one is serial-line noise, not data.
_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\ufffd]")
#: More damaged lines than this, and than ``_MAX_DAMAGED_FRACTION`` of the data lines,
#: is not logger damage.
_MAX_DAMAGED_LINES = 5
_MAX_DAMAGED_FRACTION = 0.001
#: A time step longer than this many declared sample periods is reported as a gap.
_GAP_SAMPLES = 1.5
#: At most this many examples are listed in one message.
_LIST_AT_MOST = 5


@dataclass(frozen=True)
class LogTable:
    """A checked CSV log, in SI units with gaitstats column names.

    Attributes
    ----------
    path : pathlib.Path
        The file that was read.
    data : pandas.DataFrame
        One row per kept sample, columns renamed and scaled (float64), index 0..n-1.
        Damaged lines are dropped, so rows and file lines need not correspond one to one.
    rate_hz_measured : float
        Sampling rate measured over the time span, Hz: sample steps between the first and
        the last stamp over their distance (``(n - 1) / (t_last - t_first)`` when no line
        was lost).
    warnings : tuple of str
        The messages of every :class:`~gaitstats.errors.GaitDataWarning` of the read
        (dropped lines, time gaps, NaN runs), in order.
    line_numbers : ndarray of int, shape (n,)
        File line number of each row of ``data`` (header = line 1).
    dropped_lines : tuple of int
        File line numbers of the damaged lines that were dropped.
    """

    path: Path
    data: pd.DataFrame
    rate_hz_measured: float
    warnings: tuple[str, ...]
    line_numbers: np.ndarray | None = None
    dropped_lines: tuple[int, ...] = ()


def emit_warnings(messages: Sequence[str], *, stacklevel: int = 3) -> None:
    """Issue each message as a :class:`~gaitstats.errors.GaitDataWarning`.

    Readers call this once all their checks have passed, so a file that is refused
    gives its error alone, not the warnings of the read before it.
    """
    for message in messages:
        warnings.warn(message, GaitDataWarning, stacklevel=stacklevel)


def _read_text(path: Path) -> tuple[str, bool]:
    """Return the text of a plain or gzip-compressed file and whether it ends in a newline.

    The gzip stream is recognised by its magic bytes; undecodable bytes become U+FFFD
    (and so mark their line as damaged).
    """
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise GaitDataError(f"{path}: file not found. Check the path in subject.yaml.") from None
    except OSError as exc:
        raise GaitDataError(f"{path}: cannot be read ({exc.strerror or exc}). Check the file.") from None
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError, zlib.error) as exc:
            raise GaitDataError(
                f"{path}: cannot be read (damaged gzip stream: {exc}); expected a complete "
                "gzip file. Re-export the file, or copy it again from the lab."
            ) from None
    elif path.name.endswith(".gz"):
        raise GaitDataError(
            f"{path}: cannot be read (Not a gzipped file): named .gz but not gzip-compressed; "
            "expected a gzip file or a plain .csv name. Re-export the file, or rename it to .csv."
        )
    text = raw.decode("utf-8", errors="replace")
    return text, text.endswith("\n")


def _join(items: Sequence, at_most: int = _LIST_AT_MOST) -> str:
    items = list(items)
    text = ", ".join(str(item) for item in items[:at_most])
    if len(items) > at_most:
        text += f" and {len(items) - at_most} more"
    return text


def nan_runs(values: np.ndarray) -> list[tuple[int, int]]:
    """Return the runs of NaN in a 1-D array.

    Parameters
    ----------
    values : ndarray, shape (n,)
        Any float array.

    Returns
    -------
    list of (int, int)
        ``(first_index, length)`` of each run of consecutive NaN values, in order.

    Examples
    --------
    >>> nan_runs(np.array([0.0, np.nan, np.nan, 1.0, np.nan]))
    [(1, 2), (4, 1)]
    """
    missing = np.isnan(np.asarray(values, dtype=float)).astype(np.int8)
    edges = np.diff(np.concatenate(([0], missing, [0])))
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1)
    return [(int(a), int(b - a)) for a, b in zip(starts, stops, strict=True)]


def _split_lines(text: str) -> list[str]:
    lines = text.split("\n")
    lines = [line[:-1] if line.endswith("\r") else line for line in lines]
    while lines and lines[-1].strip() == "":  # trailing newline(s)
        lines.pop()
    return lines


def _unit(units: Mapping[str, str], column: str) -> str:
    return f" ({units[column]})" if column in units else ""


def _locate_text(path: Path, body: str, columns: list[str], line_numbers: np.ndarray,
                 units: Mapping[str, str]) -> None:
    """Raise a GaitDataError naming the first non-numeric fields (the slow path)."""
    table = pd.read_csv(
        io.StringIO(body), header=None, names=columns, dtype=str, keep_default_na=False
    )
    found = []
    for column in columns:
        text = table[column].str.strip()
        numbers = pd.to_numeric(text, errors="coerce")
        bad = np.flatnonzero(numbers.isna().to_numpy() & ~text.isin(_MISSING_TEXT).to_numpy())
        found.extend((int(line_numbers[i]), column, text.iloc[i]) for i in bad)
    if not found:  # pandas refused the body for another reason
        raise GaitDataError(f"{path}: cannot be parsed as numbers. Check the file.")
    found.sort()
    if all(column == "time_s" and value == "" for _, column, value in found):
        raise GaitDataError(
            f"{path}: time_s is missing at line(s) {_join(line for line, _, _ in found)}. Every row "
            "needs a time stamp; remove those rows or re-export the file."
        )
    if all(value == "" for _, _, value in found):
        where = _join(f"line {line} column '{column}'{_unit(units, column)}" for line, column, _ in found)
        raise GaitDataError(
            f"{path}: empty field(s) at {where}. Expected a number in every field; an empty "
            "field is not read as missing ('nan' marks a missing value). Fix or remove those "
            "lines, or re-export the file."
        )
    where = _join(f"line {line} column '{column}'{_unit(units, column)}: {value!r}"
                  for line, column, value in found)
    raise GaitDataError(
        f"{path}: text in a numeric column at {where}. Expected numbers with '.' as the "
        "decimal mark, 'nan' for a missing value (an empty field, 'NA' or 'null' is not "
        "read as missing). Fix or remove those lines."
    )


def _check_settings(path: Path, kind: str, rate_hz, rate_tolerance_pct, rename, scale) -> None:
    for name, value in (("rename", rename), ("scale", scale)):
        if value is not None and not isinstance(value, Mapping):
            raise TypeError(f"{name} must be a mapping (config {kind}.{name}), not {type(value).__name__}")
    for name, value in (("rate_hz", rate_hz), ("rate_tolerance_pct", rate_tolerance_pct)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeError(f"{name} must be a number (config {kind}.{name}), not {type(value).__name__}")
        if not math.isfinite(value) or value < 0 or (name == "rate_hz" and value == 0):
            raise GaitDataError(
                f"{path}: {kind}.{name} in config/config.yaml is {value!r}; expected a positive number."
            )
    for column, factor in (scale or {}).items():
        if isinstance(factor, bool) or not isinstance(factor, (int, float)) or not math.isfinite(factor) \
                or factor == 0:
            raise GaitDataError(
                f"{path}: {kind}.scale.{column} in config/config.yaml is {factor!r}; expected a finite, "
                "non-zero number (the factor converting the file's unit to SI)."
            )


def read_log_table(
    path,
    *,
    kind: str,
    required: Sequence[str],
    optional: Sequence[str] = (),
    rate_hz: float,
    rate_tolerance_pct: float,
    rename: Mapping[str, str] | None = None,
    scale: Mapping[str, float] | None = None,
    complete: Sequence[str] = (),
    units: Mapping[str, str] | None = None,
    warn: bool = True,
) -> LogTable:
    """Read and check one CSV log of the raw-data format.

    Parameters
    ----------
    path : str or pathlib.Path
        A ``.csv`` or ``.csv.gz`` file: one header line, comma separated.
    kind : str
        The file kind, as in config (``controller_log``, ``treadmill``, ``brace_force``);
        used in messages to name the config keys ``<kind>.rename``, ``<kind>.scale`` and
        ``<kind>.rate_hz``.
    required : sequence of str
        gaitstats column names that must be present (after renaming); must include
        ``time_s``.
    optional : sequence of str, optional
        Further gaitstats column names that may be present.  Any other column stops the
        read (docs §5).
    rate_hz : float
        Declared sampling rate, Hz.
    rate_tolerance_pct : float
        Largest accepted difference between the measured and the declared rate, % of the
        declared rate.
    rename : mapping of str to str, optional
        The lab's column name -> the gaitstats name, applied first.  Names not in the file
        are ignored.
    scale : mapping of str to float, optional
        gaitstats column name -> factor to SI, applied after renaming.
    complete : sequence of str, optional
        Columns that must hold a number in every row: a missing value (``nan``) in one of
        them is an error instead of a reported run.
    units : mapping of str to str, optional
        Unit of each column, shown in messages.
    warn : bool, optional
        Issue the warnings while reading.  A reader that makes further checks passes
        False and calls :func:`emit_warnings` with ``LogTable.warnings`` once they pass.

    Returns
    -------
    LogTable
        The data as float64 columns in SI units, and what was reported while reading.

    Raises
    ------
    GaitDataError
        Missing file, missing or unknown columns, a bad scale factor, text (or an empty
        field) in a numeric column, an infinite value, time not strictly increasing,
        missing time stamps, a rate outside the tolerance, a missing value in a
        ``complete`` column, or more damaged lines than logger damage explains (more than
        5 and more than 0.1 % of the data lines).
    TypeError
        ``rename`` or ``scale`` is not a mapping, or a rate is not a number.

    Warns
    -----
    GaitDataWarning
        A truncated last line or a garbage line was dropped; the time step has gaps longer
        than 1.5 samples; a column holds runs of missing values.
    """
    path = Path(path)
    _check_settings(path, kind, rate_hz, rate_tolerance_pct, rename, scale)
    rename = dict(rename or {})
    scale = dict(scale or {})
    units = dict(units or {})
    messages: list[str] = []

    def report(message: str) -> None:
        messages.append(message)
        if warn:
            warnings.warn(message, GaitDataWarning, stacklevel=3)

    text, ends_with_newline = _read_text(path)
    lines = _split_lines(text)
    expected = f"{list(required)}" + (
        f" ({', '.join(units[c] for c in required)})" if all(c in units for c in required) else ""
    )
    if not lines:
        raise GaitDataError(
            f"{path}: the file is empty. Expected a header line and data rows, with the columns "
            f"{expected}."
        )
    header_lab = [name.strip().strip('"').lstrip("\ufeff") for name in lines[0].split(",")]
    columns = [rename.get(name, name) for name in header_lab]
    found = f"{header_lab}" + (f" (after renaming: {columns})" if columns != header_lab else "")

    # --- columns: rename, then check --------------------------------------------------
    duplicated = sorted({name for name in columns if columns.count(name) > 1})
    if duplicated:
        raise GaitDataError(
            f"{path}: column(s) {duplicated} appear more than once (after the rename map "
            f"{kind}.rename). Found {header_lab}. Each gaitstats name must come from one column."
        )
    missing = [name for name in required if name not in columns]
    if missing:
        raise GaitDataError(
            f"{path}: missing column(s) {missing}. Expected columns {expected}"
            + (f" (optional: {list(optional)})" if optional else "")
            + f"; found {found}. If the lab uses other names, map them under "
            f"{kind}.rename in config/config.yaml (the lab's name: the gaitstats name)."
        )
    known = set(required) | set(optional)
    unknown = [lab for lab, name in zip(header_lab, columns, strict=True) if name not in known]
    if unknown:
        raise GaitDataError(
            f"{path}: unknown column(s) {unknown}. Expected {list(required)}"
            + (f" (optional: {list(optional)})" if optional else "")
            + f". Map them to gaitstats names under {kind}.rename in config/config.yaml, "
            "or remove them from the export."
        )
    unscaled = [name for name in scale if name not in columns]
    if unscaled:
        raise GaitDataError(
            f"{path}: {kind}.scale in config/config.yaml names column(s) {unscaled} that the "
            f"file does not have (after renaming: {columns}). Use the gaitstats names."
        )

    # --- serial-logger damage: wrong field count, control characters, a cut last value --
    n_fields = len(columns)
    body_lines = lines[1:]
    counts = np.fromiter((line.count(",") + 1 for line in body_lines), dtype=np.int64,
                         count=len(body_lines))
    damaged = counts != n_fields
    control = np.zeros(len(body_lines), dtype=bool)
    if _CONTROL.search("\n".join(body_lines)):
        control = np.fromiter((_CONTROL.search(line) is not None for line in body_lines),
                              dtype=bool, count=len(body_lines))
        damaged |= control
    cut_value = False
    if body_lines and not ends_with_newline and not damaged[-1]:
        last = body_lines[-1].rsplit(",", 1)[-1].strip()
        cut_value = last == "" or last in {"+", "-", "."} or last.endswith(("e", "E", "e-", "E-", "e+", "E+"))
        damaged[-1] |= cut_value
    if damaged.any():
        bad = np.flatnonzero(damaged)
        limit = max(_MAX_DAMAGED_LINES, int(_MAX_DAMAGED_FRACTION * len(body_lines)))
        if bad.size > limit:
            wrong = int((counts != n_fields).sum())
            parts = []
            if wrong:
                parts.append(f"{wrong} lines do not have the {n_fields} fields of the header")
            if control.any():
                parts.append(f"{int(control.sum())} hold control characters or unreadable bytes")
            raise GaitDataError(
                f"{path}: {bad.size} of {len(body_lines)} data lines are damaged, more than logger "
                f"damage explains (at most {limit}): {', '.join(parts)} (first at line "
                f"{_join(bad + 2)}). Check the delimiter (',') and that the header matches the "
                "data, or copy the file again from the logger."
            )
        for i in bad:
            line_no = i + 2
            is_last = i == len(body_lines) - 1
            if is_last and counts[i] < n_fields and not control[i]:
                report(f"{path}: line {line_no} (the last) is truncated ({counts[i]} of "
                       f"{n_fields} fields); dropped it.")
            elif is_last and cut_value:
                report(f"{path}: line {line_no} (the last) is truncated (an incomplete last value, "
                       "no final newline); dropped it.")
            else:
                what = (["control characters"] if control[i] else []) + (
                    [f"{counts[i]} fields, expected {n_fields}"] if counts[i] != n_fields else [])
                report(f"{path}: line {line_no} is damaged ({', '.join(what)}): "
                       f"{body_lines[i][:40]!r}; dropped it.")
        keep = np.flatnonzero(~damaged)
        body_lines = [body_lines[i] for i in keep]
        line_numbers = keep + 2
        dropped = tuple(int(i) + 2 for i in bad)
    else:
        line_numbers = np.arange(2, len(body_lines) + 2)
        dropped = ()
    if not body_lines:
        raise GaitDataError(f"{path}: no data rows after the header. Expected samples.")

    # --- numbers (fast path; locate bad fields only when it fails) --------------------
    body = "\n".join(body_lines)
    data = None
    try:
        data = pd.read_csv(
            io.StringIO(body), header=None, names=columns, dtype=np.float64,
            na_values=sorted(_MISSING_TEXT), keep_default_na=False, engine="c",
            skipinitialspace=True, skip_blank_lines=False,
        )
    except ValueError:
        pass
    if data is None:
        _locate_text(path, body, columns, line_numbers, units)  # always raises
    for name, factor in scale.items():
        data[name] = data[name] * float(factor)
    values = data.to_numpy()
    infinite = np.isinf(values)
    if infinite.any():
        rows, cols = np.nonzero(infinite)
        where = _join(f"line {line_numbers[r]} column '{columns[c]}' ({values[r, c]:g})"
                      for r, c in zip(rows, cols, strict=True))
        raise GaitDataError(
            f"{path}: infinite value(s) at {where}. Expected finite numbers; the logger "
            "overflowed there. Fix or remove those lines, or re-export the file."
        )

    # --- time ---------------------------------------------------------------------------
    time = data["time_s"].to_numpy()
    if np.isnan(time).any():
        lines_nan = line_numbers[np.isnan(time)]
        raise GaitDataError(
            f"{path}: time_s is missing at line(s) {_join(lines_nan)}. Every row needs a time "
            "stamp; remove those rows or re-export the file."
        )
    if time.size < 2:
        raise GaitDataError(f"{path}: only {time.size} sample; at least 2 are needed.")
    step = np.diff(time)
    if (step < 0).any():
        back = np.flatnonzero(step < 0)
        where = _join(f"line {line_numbers[i + 1]} ({time[i + 1]:g} s after {time[i]:g} s at line "
                      f"{line_numbers[i]})" for i in back)
        raise GaitDataError(
            f"{path}: time_s goes backwards at {where}. Expected strictly increasing time "
            "stamps; the log may hold two recordings (split it) or be out of order."
        )
    if (step == 0).any():
        same = np.flatnonzero(step == 0)
        where = _join(f"lines {line_numbers[i]} and {line_numbers[i + 1]} ({time[i]:g} s)"
                      for i in same)
        raise GaitDataError(
            f"{path}: duplicated time stamps at {where}. Expected strictly increasing "
            "time_s; remove the repeated rows."
        )
    # Steps over the span: robust to rounded stamps (unlike 1 / median step), and a gap
    # counts as the samples it lost, so a dropped line does not bias the rate.
    typical = float(np.median(step))
    n_steps = int(np.maximum(np.rint(step / typical), 1.0).sum())
    span = float(time[-1] - time[0])
    rate_measured = n_steps / span
    deviation_pct = abs(rate_measured - rate_hz) / rate_hz * 100.0
    if deviation_pct > rate_tolerance_pct:
        raise GaitDataError(
            f"{path}: sampling rate {rate_measured:.6g} Hz (measured from time_s: {n_steps} "
            f"steps over {span:.6g} s), declared {rate_hz:g} Hz ({kind}.rate_hz in "
            f"config/config.yaml), off by {deviation_pct:.3g} % (tolerance {rate_tolerance_pct:g} %, "
            f"{kind}.rate_tolerance_pct). Check the time unit (s) and the declared rate; a clock in "
            f"ms needs {kind}.scale: {{time_s: 0.001}}."
        )
    lost = np.diff(line_numbers) - 1  # dropped lines between consecutive rows
    gaps = np.flatnonzero(step > (_GAP_SAMPLES + lost) / rate_hz)
    if gaps.size:
        where = _join(f"line {line_numbers[i + 1]} ({step[i] * 1e3:.4g} ms after "
                      f"{time[i]:g} s)" for i in gaps)
        report(f"{path}: {gaps.size} time gap(s) longer than {_GAP_SAMPLES} samples of "
               f"{rate_hz:g} Hz: {where}.")

    # --- missing values --------------------------------------------------------------------
    for name in complete:
        runs = nan_runs(data[name].to_numpy())
        if runs:
            count = sum(length for _, length in runs)
            start, length = max(runs, key=lambda run: run[1])
            lines_of = (f"line {line_numbers[start]}" if length == 1 else
                        f"lines {line_numbers[start]}-{line_numbers[start + length - 1]}")
            if len(runs) == 1:
                where = f"at {lines_of}"
            else:
                where = (f"in {len(runs)} runs, the first at line {line_numbers[runs[0][0]]}, the "
                         f"longest {length} sample{'s' if length > 1 else ''} at {lines_of}")
            raise GaitDataError(
                f"{path}: column '{name}': {count} missing value{'s' if count > 1 else ''} ('nan') "
                f"{where}; expected a number{_unit(units, name)} in every sample (this column of a "
                f"{kind} file must be complete). Re-export the trial, cut it to the part without "
                "missing values, or re-record it."
            )
    for name in columns:
        if name == "time_s" or name in complete:
            continue
        runs = nan_runs(data[name].to_numpy())
        if runs:
            where = _join(f"line {line_numbers[first]} ({length} sample"
                          f"{'s' if length > 1 else ''})" for first, length in runs)
            report(f"{path}: column '{name}' has {len(runs)} run(s) of missing values "
                   f"starting at {where}.")

    return LogTable(
        path=path,
        data=data,
        rate_hz_measured=rate_measured,
        warnings=tuple(messages),
        line_numbers=line_numbers,
        dropped_lines=dropped,
    )
