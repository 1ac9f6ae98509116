"""Reader of the brace strap-force log (file kind ``brace_force``, docs/raw-data.md §3.4).

The knee-brace study logged two flexible force sensors, at the top (thigh) and
bottom (shank) strap, through a wireless Arduino/XBee unit whose receiver ran at
90 Hz and whose data a Python serial logger wrote to CSV (thesis §5.4.1).  Such a
logger occasionally writes a damaged line (bytes lost on the serial link) and
may leave a half-written last line when it is stopped.

The file is read and checked by :func:`gaitstats.io._table.read_log_table`, like
the controller log and the treadmill export (damaged and truncated lines dropped
with a :class:`~gaitstats.errors.GaitDataWarning`, text, time and rate errors,
the rate measured over the time span).  Both strap forces must be complete (a
``nan`` is an error, as is an empty field).  On top of that,
:func:`read_brace_force` refuses a dead sensor (0 N throughout, or constant) and
a saturated one (at its maximum for ``saturation_min_s`` or longer) and a clipped
one (its maximum held flat in ``clip_min_flat_tops`` or more separate peaks).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.io._table import emit_warnings, read_log_table

__all__ = ["BRACE_FORCE_COLUMNS", "BraceForceLog", "read_brace_force"]

#: Columns of a brace strap-force log and their units.
BRACE_FORCE_COLUMNS = {"time_s": "s", "strap_top_N": "N", "strap_bottom_N": "N"}

_CONFIG_KEY = "brace_force"
#: Default shortest run at the sensor's maximum reading that counts as saturated, s.
SATURATION_MIN_S = 0.5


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
        Sampling rate measured over the time span of ``time_s`` (sample steps / duration), Hz,
        within the tolerance of the declared rate.
    declared_rate_hz : float
        Rate the config declares (``brace_force.rate_hz``), Hz.
    warnings : tuple of str
        Messages of the warnings issued while reading (dropped damaged lines, time gaps), in
        file order.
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


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Return ``(start, stop)`` index pairs of the runs of True in a 1-D boolean array."""
    padded = np.concatenate(([0], mask.astype(np.int8), [0]))
    edges = np.flatnonzero(np.diff(padded))
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def _check_sensor(path: Path, name: str, values: np.ndarray, line_numbers: np.ndarray, *,
                  rate_hz: float, saturation_min_s: float, clip_min_flat_tops: int | None = None,
                  clip_top_excess: float = 0.0) -> None:
    """Stop on a dead (all zero or constant), saturated or clipped force sensor."""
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
    min_samples = max(2, int(math.ceil(saturation_min_s * rate_hz)))
    if stop - start >= min_samples:
        raise GaitDataError(
            f"{path}: column {name} is saturated: it stays at its maximum {top!r} N for {stop - start} "
            f"consecutive samples ({(stop - start) / rate_hz:.2f} s, lines {line_numbers[start]}-"
            f"{line_numbers[stop - 1]}); expected a varying force below the sensor's range "
            f"(at most {min_samples - 1} samples at the maximum). The peak force of this trial is unknown; "
            "re-record it with the strap refitted or a sensor of larger range."
        )
    if clip_min_flat_tops is not None:
        _check_clipping(path, name, values, line_numbers, top=top, min_flat_tops=int(clip_min_flat_tops),
                        top_excess=float(clip_top_excess))


def _check_clipping(path: Path, name: str, values: np.ndarray, line_numbers: np.ndarray, *, top: float,
                    min_flat_tops: int, top_excess: float) -> None:
    """Stop on peaks cut flat at one value: the sensor's (or the amplifier's) limit.

    A strap force peaks at a different height in every leg raise and stride (thesis §5.4.2: 20 leg
    raises, then walking), so the trial's maximum is reached once: in the bundled data exactly one
    sample holds it.  A flat top -- two or more consecutive samples at exactly the maximum -- in
    ``min_flat_tops`` or more separate peaks means the peaks were cut at a limit, and the peak force,
    the study's metric, is underestimated.  A coarse converter also repeats its top level, so the
    top level must also hold ``top_excess`` times as many samples as the next level below: a cut
    piles every sample above the limit onto it, a quantised peak thins out towards its top.  A sensor
    at its maximum in most samples is stuck, not
    clipped, and is left to the plausibility band (which names an ADC maximum).
    """
    at_top = values == top
    if np.count_nonzero(at_top) > values.size / 2:   # stuck at its limit, not peaks cut: the plausibility band says so
        return
    flat = [(a, b) for a, b in _runs(at_top) if b - a >= 2]
    if len(flat) < min_flat_tops:
        return
    below = values[values < top]
    at_next = np.count_nonzero(values == below.max()) if below.size else 0
    if np.count_nonzero(at_top) < top_excess * max(at_next, 1):   # a quantised peak: the top level is no pile-up
        return
    longest = max(b - a for a, b in flat)
    start, stop = flat[0]
    share = 100.0 * np.count_nonzero(at_top) / values.size
    raise GaitDataError(
        f"{path}: column {name} is clipped: its maximum {top!r} N is held flat in {len(flat)} separate peaks "
        f"(2 to {longest} consecutive samples each, {np.count_nonzero(at_top)} samples at it against {at_next} at the "
        f"next lower value, {share:.1f} % of the samples; the first at lines "
        f"{line_numbers[start]}-{line_numbers[stop - 1]}); expected peaks whose height varies from one leg raise "
        f"or stride to the next (fewer than {min_flat_tops} flat tops at the maximum or no pile-up there, config "
        "brace_force.clip_min_flat_tops and clip_top_excess). Likely cause: the force exceeded the sensor's range or the logger's input "
        "limit, so the peak forces are cut; re-record with a sensor of larger range or a lower amplifier gain."
    )


# --------------------------------------------------------------------------- public reader


def read_brace_force(path, *, rate_hz=90.0, rate_tolerance_pct=2.0, rename=None, scale=None,
                     saturation_min_s=SATURATION_MIN_S, clip_min_flat_tops=None, clip_top_excess=None) -> BraceForceLog:
    """Read and check a brace strap-force log (``brace/<trial>.csv[.gz]``).

    Parameters
    ----------
    path : str or Path
        The CSV file, plain or gzip-compressed; one header line with exactly the columns
        ``time_s``, ``strap_top_N`` and ``strap_bottom_N`` (after renaming).
    rate_hz : float, optional
        Declared sampling rate, Hz (config ``brace_force.rate_hz``; the thesis logger: 90 Hz).
    rate_tolerance_pct : float, optional
        Largest accepted difference between the measured and declared rate, % of the declared rate.
    rename : mapping of str to str, optional
        The lab's column name to the gaitstats name (config ``brace_force.rename``), applied first.
    scale : mapping of str to float, optional
        Gaitstats column name to the factor converting it to SI (config ``brace_force.scale``),
        applied after renaming, e.g. ``{"time_s": 0.001}`` for a clock in ms.
    saturation_min_s : float, optional
        A sensor at its maximum reading for at least this long is saturated, s.
    clip_min_flat_tops : int, optional
        A sensor whose maximum is held flat (two or more consecutive samples) in this many separate
        peaks or more is clipped (config ``brace_force.clip_min_flat_tops``); None: not checked.
    clip_top_excess : float, optional
        ... provided its top level holds at least this many times the samples of the next level below
        (config ``brace_force.clip_top_excess``; needed with ``clip_min_flat_tops``).

    Returns
    -------
    BraceForceLog
        Time (s), both strap forces (N), the measured rate and the warnings issued.

    Raises
    ------
    GaitDataError
        Everything :func:`gaitstats.io._table.read_log_table` refuses (a missing file or
        column, an unknown column, text or an empty field where a number belongs, naming
        line, column and text; time not strictly increasing; a rate outside the tolerance;
        more than 5 damaged lines and more than 0.1 % of them); a missing value (``nan``)
        in a strap force; a sensor that reads 0 N throughout, is constant, or stays at its
        maximum for ``saturation_min_s`` or more (saturated), or holds its maximum flat in
        ``clip_min_flat_tops`` or more peaks (clipped).
    TypeError
        If ``rename`` or ``scale`` is not a mapping, or a rate is not a number.

    Warns
    -----
    GaitDataWarning
        Only when the file is accepted: for each dropped line, naming the file and the
        line -- a damaged line from the serial logger (undecodable bytes or control
        characters, or a wrong number of fields) anywhere, and a truncated last line
        (fewer fields, or an incomplete value with no final newline) -- and for a time
        gap that no dropped line explains.  A line with the right number of fields and
        readable text that is not a number is an error, not a warning.

    Examples
    --------
    >>> log = read_brace_force("raw/BR01/brace/brace_sa.csv.gz")  # doctest: +SKIP
    >>> log.rate_hz, log.strap_top_N.max()  # doctest: +SKIP
    """
    if clip_min_flat_tops is not None and clip_top_excess is None:
        raise TypeError("clip_min_flat_tops needs clip_top_excess (config brace_force.clip_top_excess)")
    if isinstance(saturation_min_s, bool) or not isinstance(saturation_min_s, (int, float)):
        raise TypeError(f"saturation_min_s must be a number, not {type(saturation_min_s).__name__}")
    table = read_log_table(
        path, kind=_CONFIG_KEY, required=list(BRACE_FORCE_COLUMNS), rate_hz=rate_hz,
        rate_tolerance_pct=rate_tolerance_pct, rename=rename, scale=scale,
        complete=["strap_top_N", "strap_bottom_N"], units=BRACE_FORCE_COLUMNS, warn=False,
    )
    columns = {name: table.data[name].to_numpy(dtype=float, copy=True) for name in BRACE_FORCE_COLUMNS}
    for name in ("strap_top_N", "strap_bottom_N"):
        _check_sensor(table.path, name, columns[name], table.line_numbers,
                      rate_hz=table.rate_hz_measured, saturation_min_s=float(saturation_min_s),
                      clip_min_flat_tops=clip_min_flat_tops, clip_top_excess=clip_top_excess)
    for x in columns.values():
        x.flags.writeable = False
    emit_warnings(table.warnings)
    return BraceForceLog(
        path=table.path,
        time_s=columns["time_s"],
        strap_top_N=columns["strap_top_N"],
        strap_bottom_N=columns["strap_bottom_N"],
        rate_hz=float(table.rate_hz_measured),
        declared_rate_hz=float(rate_hz),
        warnings=table.warnings,
        dropped_lines=table.dropped_lines,
    )
