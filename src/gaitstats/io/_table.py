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
from gaitstats.signals.gaps import nan_runs

__all__ = ["LogTable", "emit_warnings", "read_log_table"]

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
#: File line number of the first data row: the header is line 1, as a text editor counts.
_FIRST_DATA_LINE = 2
#: Characters of a damaged line quoted in its warning.
_DAMAGED_LINE_SHOWN = 40
#: The last field of a file without a final newline is a number cut short when it is one of
#: these, or ends in one of the tails (an exponent without its digits).
_CUT_NUMBER_WHOLE = frozenset({"+", "-", "."})
_CUT_NUMBER_TAILS = ("e", "E", "e-", "E-", "e+", "E+")
_MS_PER_S = 1e3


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

    def report(new: Sequence[str]) -> None:
        messages.extend(new)
        if warn:
            emit_warnings(new, stacklevel=4)  # emit_warnings < report < read_log_table < its caller

    text, ends_with_newline = _read_text(path)
    lines = _split_lines(text)
    columns = _header_columns(
        path, lines, kind=kind, required=required, optional=optional, rename=rename, scale=scale, units=units
    )
    body_lines, line_numbers, dropped, damage = _drop_damaged_lines(
        path, lines[1:], n_fields=len(columns), ends_with_newline=ends_with_newline
    )
    report(damage)
    data = _parse_numbers(
        path, body_lines, columns=columns, line_numbers=line_numbers, units=units, scale=scale
    )
    time = data["time_s"].to_numpy()
    step = _time_steps(path, time, line_numbers=line_numbers)
    rate_measured = _measured_rate(
        path, time, step, kind=kind, rate_hz=rate_hz, rate_tolerance_pct=rate_tolerance_pct
    )
    report(_time_gap_messages(path, time, step, line_numbers=line_numbers, rate_hz=rate_hz))
    _check_complete_columns(path, data, complete=complete, line_numbers=line_numbers, kind=kind, units=units)
    report(_nan_run_messages(path, data, columns=columns, complete=complete, line_numbers=line_numbers))
    return LogTable(
        path=path,
        data=data,
        rate_hz_measured=rate_measured,
        warnings=tuple(messages),
        line_numbers=line_numbers,
        dropped_lines=dropped,
    )


# --- columns: rename, then check ------------------------------------------------------


def _expected_columns(required: Sequence[str], units: Mapping[str, str]) -> str:
    """The required columns as messages show them, with their units when all are known."""
    return f"{list(required)}" + (
        f" ({', '.join(units[c] for c in required)})" if all(c in units for c in required) else ""
    )


def _header_columns(path: Path, lines: list[str], *, kind: str, required: Sequence[str],
                    optional: Sequence[str], rename: Mapping[str, str], scale: Mapping[str, float],
                    units: Mapping[str, str]) -> list[str]:
    """Return the gaitstats names of the header's columns; raise unless they are the expected ones."""
    if not lines:
        raise GaitDataError(
            f"{path}: the file is empty. Expected a header line and data rows, with the columns "
            f"{_expected_columns(required, units)}."
        )
    header_lab = [name.strip().strip('"').lstrip("\ufeff") for name in lines[0].split(",")]
    columns = [rename.get(name, name) for name in header_lab]
    duplicated = sorted({name for name in columns if columns.count(name) > 1})
    if duplicated:
        raise GaitDataError(
            f"{path}: column(s) {duplicated} appear more than once (after the rename map "
            f"{kind}.rename). Found {header_lab}. Each gaitstats name must come from one column."
        )
    _check_known_columns(path, header_lab, columns, kind=kind, required=required, optional=optional,
                         units=units)
    unscaled = [name for name in scale if name not in columns]
    if unscaled:
        raise GaitDataError(
            f"{path}: {kind}.scale in config/config.yaml names column(s) {unscaled} that the "
            f"file does not have (after renaming: {columns}). Use the gaitstats names."
        )
    return columns


def _check_known_columns(path: Path, header_lab: list[str], columns: list[str], *, kind: str,
                         required: Sequence[str], optional: Sequence[str],
                         units: Mapping[str, str]) -> None:
    """Raise if a required column is missing or a column is neither required nor optional."""
    found = f"{header_lab}" + (f" (after renaming: {columns})" if columns != header_lab else "")
    missing = [name for name in required if name not in columns]
    if missing:
        raise GaitDataError(
            f"{path}: missing column(s) {missing}. Expected columns {_expected_columns(required, units)}"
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


# --- serial-logger damage: wrong field count, control characters, a cut last value ----


def _is_cut_number(field: str) -> bool:
    """True when the last field of a file without a final newline is a number cut short."""
    return field == "" or field in _CUT_NUMBER_WHOLE or field.endswith(_CUT_NUMBER_TAILS)


def _find_damage(body_lines: list[str], *, n_fields: int, ends_with_newline: bool):
    """Return the field count of each data line, which hold control characters, whether the
    last value is cut short, and which lines are damaged (any of the three)."""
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
        cut_value = _is_cut_number(body_lines[-1].rsplit(",", 1)[-1].strip())
        damaged[-1] |= cut_value
    return counts, control, cut_value, damaged


def _drop_damaged_lines(path: Path, body_lines: list[str], *, n_fields: int, ends_with_newline: bool):
    """Return the undamaged data lines, their file line numbers, the dropped line numbers and
    one message per dropped line; raise if more lines are damaged than logger damage explains."""
    counts, control, cut_value, damaged = _find_damage(
        body_lines, n_fields=n_fields, ends_with_newline=ends_with_newline
    )
    if not damaged.any():
        return body_lines, np.arange(_FIRST_DATA_LINE, len(body_lines) + _FIRST_DATA_LINE), (), []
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
            f"{_join(bad + _FIRST_DATA_LINE)}). Check the delimiter (',') and that the header matches the "
            "data, or copy the file again from the logger."
        )
    last_index = len(body_lines) - 1
    messages = [
        _damage_message(path, body_lines[i], i + _FIRST_DATA_LINE, n_found=counts[i], n_fields=n_fields,
                        control=control[i], cut_value=cut_value and i == last_index, last=i == last_index)
        for i in bad
    ]
    keep = np.flatnonzero(~damaged)
    dropped = tuple(int(i) + _FIRST_DATA_LINE for i in bad)
    return [body_lines[i] for i in keep], keep + _FIRST_DATA_LINE, dropped, messages


def _damage_message(path: Path, line: str, line_no: int, *, n_found: int, n_fields: int, control: bool,
                    cut_value: bool, last: bool) -> str:
    """The warning for one dropped line."""
    if last and n_found < n_fields and not control:
        return f"{path}: line {line_no} (the last) is truncated ({n_found} of {n_fields} fields); dropped it."
    if cut_value:
        return (f"{path}: line {line_no} (the last) is truncated (an incomplete last value, "
                "no final newline); dropped it.")
    what = (["control characters"] if control else []) + (
        [f"{n_found} fields, expected {n_fields}"] if n_found != n_fields else [])
    return (f"{path}: line {line_no} is damaged ({', '.join(what)}): "
            f"{line[:_DAMAGED_LINE_SHOWN]!r}; dropped it.")


# --- numbers (fast path; locate bad fields only when it fails) --------------------------


def _parse_numbers(path: Path, body_lines: list[str], *, columns: list[str], line_numbers: np.ndarray,
                   units: Mapping[str, str], scale: Mapping[str, float]) -> pd.DataFrame:
    """Return the data lines as float64 columns scaled to SI; raise on text or infinite values."""
    if not body_lines:
        raise GaitDataError(f"{path}: no data rows after the header. Expected samples.")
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
    return data


# --- time -------------------------------------------------------------------------------


def _time_steps(path: Path, time: np.ndarray, *, line_numbers: np.ndarray) -> np.ndarray:
    """Return the steps between time stamps, s; raise unless every stamp is present and they increase."""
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
    return step


def _measured_rate(path: Path, time: np.ndarray, step: np.ndarray, *, kind: str, rate_hz: float,
                   rate_tolerance_pct: float) -> float:
    """Return the sampling rate measured over the time span, Hz; raise if it is off the declared one."""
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
            f"config/config.yaml, or the trial's rate_hz.{kind} in subject.yaml), off by {deviation_pct:.3g} % (tolerance {rate_tolerance_pct:g} %, "
            f"{kind}.rate_tolerance_pct). Check the time unit (s) and the declared rate; a clock in "
            f"ms needs {kind}.scale: {{time_s: 0.001}}."
        )
    return rate_measured


def _time_gap_messages(path: Path, time: np.ndarray, step: np.ndarray, *, line_numbers: np.ndarray,
                       rate_hz: float) -> list[str]:
    """The warning for time steps longer than ``_GAP_SAMPLES`` periods not explained by dropped lines."""
    lost = np.diff(line_numbers) - 1  # dropped lines between consecutive rows
    gaps = np.flatnonzero(step > (_GAP_SAMPLES + lost) / rate_hz)
    if not gaps.size:
        return []
    where = _join(f"line {line_numbers[i + 1]} ({step[i] * _MS_PER_S:.4g} ms after "
                  f"{time[i]:g} s)" for i in gaps)
    return [f"{path}: {gaps.size} time gap(s) longer than {_GAP_SAMPLES} samples of "
            f"{rate_hz:g} Hz: {where}."]


# --- missing values ---------------------------------------------------------------------


def _plural(count: int) -> str:
    return "s" if count > 1 else ""


def _check_complete_columns(path: Path, data: pd.DataFrame, *, complete: Sequence[str],
                            line_numbers: np.ndarray, kind: str, units: Mapping[str, str]) -> None:
    """Raise if a column that must be complete holds a missing value, naming its longest run."""
    for name in complete:
        runs = nan_runs(data[name].to_numpy())
        if not runs:
            continue
        count = sum(length for _, length in runs)
        start, length = max(runs, key=lambda run: run[1])
        lines_of = (f"line {line_numbers[start]}" if length == 1 else
                    f"lines {line_numbers[start]}-{line_numbers[start + length - 1]}")
        if len(runs) == 1:
            where = f"at {lines_of}"
        else:
            where = (f"in {len(runs)} runs, the first at line {line_numbers[runs[0][0]]}, the "
                     f"longest {length} sample{_plural(length)} at {lines_of}")
        raise GaitDataError(
            f"{path}: column '{name}': {count} missing value{_plural(count)} ('nan') "
            f"{where}; expected a number{_unit(units, name)} in every sample (this column of a "
            f"{kind} file must be complete). Re-export the trial, cut it to the part without "
            "missing values, or re-record it."
        )


def _nan_run_messages(path: Path, data: pd.DataFrame, *, columns: list[str], complete: Sequence[str],
                      line_numbers: np.ndarray) -> list[str]:
    """One warning per column (but time and the complete ones) holding runs of missing values."""
    messages = []
    for name in columns:
        if name == "time_s" or name in complete:
            continue
        runs = nan_runs(data[name].to_numpy())
        if runs:
            where = _join(f"line {line_numbers[first]} ({length} sample{_plural(length)})"
                          for first, length in runs)
            messages.append(f"{path}: column '{name}' has {len(runs)} run(s) of missing values "
                            f"starting at {where}.")
    return messages
