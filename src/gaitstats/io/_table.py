"""Shared reading and checking of the CSV logs (controller logs, treadmill exports).

Every CSV kind of ``docs/raw-data.md`` is one header line, comma separated, ``.`` as the
decimal mark, optionally gzip-compressed, with a ``time_s`` column.  :func:`read_log_table`
reads such a file once, fast (pandas' C parser), and checks it at the boundary:

* the lab's column names are mapped with the config rename map, then multiplied by the
  config scale factors (docs §5), then the columns are checked;
* every value is a number (text in a numeric column stops with the file, line and text);
* ``time_s`` increases strictly; gaps longer than 1.5 samples are reported;
* the rate measured from the median time step matches the declared rate;
* runs of missing values (NaN) are reported with their first line and length;
* serial-logger damage -- a truncated last line or a garbage line (wrong number of fields
  or control characters) -- is dropped with a :class:`~gaitstats.errors.GaitDataWarning`.

Line numbers in messages are those of the file as a text editor shows them: the header is
line 1, the first data row line 2.
"""

from __future__ import annotations

import gzip
import io
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = ["LogTable", "read_log_table", "nan_runs"]

#: Field texts that mean "missing" rather than "text in a numeric column".
_MISSING_TEXT = frozenset({"", "nan", "NaN", "NAN", "NA", "N/A", "null", "NULL"})
#: Control characters (and the Unicode replacement character of undecodable bytes):
#: a line holding one is serial-line noise, not data.
_CONTROL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f\ufffd]")
#: More damaged lines than this (and more than 0.1 % of the rows) is not logger damage.
_MAX_DAMAGED_LINES = 10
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
        Sampling rate from the median step of ``time_s``, Hz.
    warnings : tuple of str
        The messages of every :class:`~gaitstats.errors.GaitDataWarning` issued while
        reading (dropped lines, time gaps, NaN runs), in order.
    line_numbers : ndarray of int, shape (n,)
        File line number of each row of ``data`` (header = line 1).
    """

    path: Path
    data: pd.DataFrame
    rate_hz_measured: float
    warnings: tuple[str, ...]
    line_numbers: np.ndarray | None = None


def _read_text(path: Path) -> str:
    try:
        if path.name.endswith(".gz"):
            with gzip.open(path, "rb") as handle:
                raw = handle.read()
        else:
            raw = path.read_bytes()
    except FileNotFoundError:
        raise GaitDataError(f"{path}: file not found. Check the path in subject.yaml.") from None
    except (OSError, EOFError) as exc:  # a damaged gzip stream
        raise GaitDataError(f"{path}: cannot be read ({exc}). Re-export the file.") from None
    return raw.decode("utf-8", errors="replace")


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


def _locate_text(path: Path, body: str, columns: list[str], line_numbers: np.ndarray) -> None:
    """Raise a GaitDataError naming the first non-numeric fields (the slow path)."""
    table = pd.read_csv(
        io.StringIO(body), header=None, names=columns, dtype=str, keep_default_na=False
    )
    found = []
    for column in columns:
        text = table[column].str.strip()
        numbers = pd.to_numeric(text, errors="coerce")
        bad = np.flatnonzero(numbers.isna().to_numpy() & ~text.isin(_MISSING_TEXT).to_numpy())
        found.extend((int(line_numbers[i]), column, text.iloc[i]) for i in bad[:_LIST_AT_MOST])
    if not found:  # pandas refused the body for another reason; let its message through
        raise GaitDataError(f"{path}: cannot be parsed as numbers. Check the file.")
    found.sort()
    where = _join(f"line {line} column '{column}': {value!r}" for line, column, value in found)
    raise GaitDataError(
        f"{path}: text in a numeric column at {where}. Expected numbers with '.' as the "
        "decimal mark (empty or 'nan' for a missing value). Fix or remove those lines."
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
) -> LogTable:
    """Read and check one CSV log of the raw-data format.

    Parameters
    ----------
    path : str or pathlib.Path
        A ``.csv`` or ``.csv.gz`` file: one header line, comma separated.
    kind : str
        The file kind, as in config (``controller_log``, ``treadmill``); used in messages
        to name the config keys ``<kind>.rename``, ``<kind>.scale`` and ``<kind>.rate_hz``.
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

    Returns
    -------
    LogTable
        The data as float64 columns in SI units, and what was reported while reading.

    Raises
    ------
    GaitDataError
        Missing file, missing or unknown columns, text in a numeric column, time not
        strictly increasing, missing time stamps, a rate outside the tolerance, or more
        damaged lines than logger damage explains.

    Warns
    -----
    GaitDataWarning
        A truncated last line or a garbage line was dropped; the time step has gaps longer
        than 1.5 samples; a column holds runs of missing values.
    """
    path = Path(path)
    rename = dict(rename or {})
    scale = dict(scale or {})
    messages: list[str] = []

    def report(message: str) -> None:
        messages.append(message)
        warnings.warn(message, GaitDataWarning, stacklevel=3)

    lines = _split_lines(_read_text(path))
    if not lines:
        raise GaitDataError(f"{path}: the file is empty. Expected a header line and data rows.")
    header_lab = [name.strip() for name in lines[0].split(",")]
    columns = [rename.get(name, name) for name in header_lab]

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
            f"{path}: missing column(s) {missing}. Expected {list(required)}"
            + (f" (optional: {list(optional)})" if optional else "")
            + f"; found {header_lab}. If the lab uses other names, map them under "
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

    # --- serial-logger damage: wrong field count or control characters ---------------
    n_fields = len(columns)
    body_lines = lines[1:]
    counts = np.fromiter((line.count(",") + 1 for line in body_lines), dtype=np.int64,
                         count=len(body_lines))
    damaged = counts != n_fields
    if _CONTROL.search("\n".join(body_lines)):
        damaged |= np.fromiter((_CONTROL.search(line) is not None for line in body_lines),
                               dtype=bool, count=len(body_lines))
    if damaged.any():
        bad = np.flatnonzero(damaged)
        if bad.size > max(_MAX_DAMAGED_LINES, 0.001 * len(body_lines)):
            raise GaitDataError(
                f"{path}: {bad.size} lines do not have the {n_fields} fields of the header "
                f"(first at line {_join(bad + 2)}). This is more than logger damage; check "
                "the delimiter (',') and that the header matches the data."
            )
        for i in bad:
            line_no = i + 2
            if i == len(body_lines) - 1 and counts[i] < n_fields:
                report(f"{path}: line {line_no} (the last) is truncated ({counts[i]} of "
                       f"{n_fields} fields); dropped it.")
            else:
                report(f"{path}: line {line_no} is damaged ({counts[i]} of {n_fields} fields"
                       + (", control characters" if _CONTROL.search(body_lines[i]) else "")
                       + f": {body_lines[i][:40]!r}); dropped it.")
        keep = np.flatnonzero(~damaged)
        body_lines = [body_lines[i] for i in keep]
        line_numbers = keep + 2
    else:
        line_numbers = np.arange(2, len(body_lines) + 2)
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
        _locate_text(path, body, columns, line_numbers)  # always raises
    for name, factor in scale.items():
        data[name] = data[name] * float(factor)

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
        where = _join(f"line {line_numbers[i + 1]} ({time[i + 1]:g} s after {time[i]:g} s)"
                      for i in back)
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
    rate_measured = 1.0 / float(np.median(step))
    deviation_pct = abs(rate_measured - rate_hz) / rate_hz * 100.0
    if deviation_pct > rate_tolerance_pct:
        raise GaitDataError(
            f"{path}: sampling rate {rate_measured:.6g} Hz (from the median time step), "
            f"declared {rate_hz:g} Hz ({kind}.rate_hz in config/config.yaml), off by "
            f"{deviation_pct:.3g} % (tolerance {rate_tolerance_pct:g} %, "
            f"{kind}.rate_tolerance_pct). Check the time unit (s) and the declared rate."
        )
    gaps = np.flatnonzero(step > _GAP_SAMPLES / rate_hz)
    if gaps.size:
        where = _join(f"line {line_numbers[i + 1]} ({step[i] * 1e3:.4g} ms after "
                      f"{time[i]:g} s)" for i in gaps)
        report(f"{path}: {gaps.size} time gap(s) longer than {_GAP_SAMPLES} samples of "
               f"{rate_hz:g} Hz: {where}.")

    # --- missing values --------------------------------------------------------------------
    for name in columns:
        if name == "time_s":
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
    )
