"""Gait cycles: heel strike to the next heel strike of the same foot, 0-100 %.

:func:`cycle_table` lists the cycles of one foot with their duration, toe-off, stance
fraction and outlier flag; :func:`normalize_to_cycles` resamples signals to ``n_points``
per cycle (101 by default, 0-100 % inclusive, config ``cycles.n_points``);
:func:`cycle_mean_sd` averages across cycles.

Cycles are numbered 0, 1, ... in the order of the heel strikes; a cycle keeps its number
when other cycles are dropped, so the tables of one trial join on ``cycle``.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.signals.filtering import filter_kind

__all__ = [
    "CYCLE_TABLE_COLUMNS",
    "MAD_TO_SD",
    "cycle_mean_sd",
    "cycle_signal_columns",
    "cycle_table",
    "label_samples_by_cycle",
    "missing_in_cycles",
    "normalize_to_cycles",
    "robust_z",
]

#: Columns of :func:`cycle_table` (before any ``<signal>_at_toe_off`` columns).
CYCLE_TABLE_COLUMNS = ("cycle", "start_s", "end_s", "duration_s", "toe_off_s", "stance_pct",
                       "duration_robust_z", "outlier")
#: Scale from the median absolute deviation to the SD of a normal distribution.
MAD_TO_SD = 1.4826


def _heel_strikes(heel_strikes_s, what="heel_strikes_s") -> np.ndarray:
    strikes = np.asarray(heel_strikes_s, dtype=float).ravel()
    if not np.isfinite(strikes).all():
        raise GaitDataError(f"{what}: heel-strike times contain NaN or infinite values.")
    if (np.diff(strikes) <= 0).any():
        raise GaitDataError(f"{what}: heel strikes must be strictly increasing times of one "
                            "foot; sort them and give one foot at a time.")
    return strikes


def robust_z(values) -> np.ndarray:
    """Return ``|value - median| / (1.4826 · MAD)`` for each value.

    Parameters
    ----------
    values : array_like, shape (n,)
        Any quantity (here: cycle durations, s).

    Returns
    -------
    ndarray, shape (n,)
        Robust z-scores (dimensionless).  If the MAD is 0, values equal to the median
        score 0 and all others infinity.
    """
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return values.copy()
    deviation = np.abs(values - np.median(values))
    mad = np.median(deviation)
    if mad == 0:
        return np.where(deviation == 0, 0.0, np.inf)
    return deviation / (MAD_TO_SD * mad)


def _value_at(time_s, values, instants_s):
    values = np.asarray(values)
    if np.issubdtype(values.dtype, np.integer) or values.dtype == bool:
        # a state: the last sample at or before the instant
        index = np.clip(np.searchsorted(time_s, instants_s, side="right") - 1, 0, len(time_s) - 1)
        out = values[index].astype(float)
    else:
        out = np.interp(instants_s, time_s, values.astype(float))
    out[np.isnan(instants_s) | (instants_s < time_s[0]) | (instants_s > time_s[-1])] = np.nan
    return out


def cycle_table(heel_strikes_s, *, toe_offs_s=(), outlier_max_robust_z: float = 3.5,
                time_s=None, signals: Mapping[str, np.ndarray] | None = None) -> pd.DataFrame:
    """List the gait cycles of one foot.

    Parameters
    ----------
    heel_strikes_s : array_like, shape (n,)
        Heel strikes of one foot, strictly increasing, s.  n heel strikes give n - 1
        cycles; the stretches before the first and after the last are not cycles.
    toe_offs_s : array_like, optional
        Toe-offs of the same foot, s.  A cycle's toe-off is the first one inside it.
    outlier_max_robust_z : float, optional
        A cycle is an outlier when its duration's robust z (:func:`robust_z`) exceeds this
        (config ``cycles.outlier_max_robust_z``).
    time_s : array_like, shape (m,), optional
        Sample times of ``signals``, s.
    signals : mapping of str to array_like, optional
        Signals (name with unit suffix -> shape (m,)) whose value at toe-off is wanted:
        the "toe-off state" of each cycle, e.g. ``{"ankle_angle_rad": ...,
        "ankle_velocity_rad_s": ...}``.  Float signals are interpolated linearly; integer
        signals (``state``) take the last sample at or before toe-off.

    Returns
    -------
    pandas.DataFrame
        One row per cycle: ``cycle`` (0, 1, ...), ``start_s``, ``end_s``, ``duration_s``,
        ``toe_off_s`` (NaN if none in the cycle), ``stance_pct`` (toe-off as % of the
        cycle, NaN if none), ``duration_robust_z``, ``outlier`` (bool) and, per signal,
        ``<name>_at_toe_off``.
    """
    strikes = _heel_strikes(heel_strikes_s)
    starts, ends = strikes[:-1], strikes[1:]
    offs = np.sort(np.asarray(toe_offs_s, dtype=float).ravel())
    candidate = np.full(starts.size, np.nan)
    index = np.searchsorted(offs, starts, side="right")  # first toe-off after the start
    found = index < offs.size
    candidate[found] = offs[index[found]]
    toe_off = np.where(candidate < ends, candidate, np.nan)
    duration = ends - starts
    z = robust_z(duration)
    table = pd.DataFrame({
        "cycle": np.arange(starts.size, dtype=np.int64),
        "start_s": starts,
        "end_s": ends,
        "duration_s": duration,
        "toe_off_s": toe_off,
        "stance_pct": 100.0 * (toe_off - starts) / duration,
        "duration_robust_z": z,
        "outlier": z > outlier_max_robust_z,
    })
    if signals:
        if time_s is None:
            raise TypeError("cycle_table: signals need time_s")
        time_s = np.asarray(time_s, dtype=float)
        for name, values in signals.items():
            if np.shape(values) != time_s.shape:
                raise GaitDataError(f"signal {name!r} has shape {np.shape(values)}; expected "
                                    f"{time_s.shape} like time_s.")
            table[f"{name}_at_toe_off"] = _value_at(time_s, values, toe_off)
    return table


def missing_in_cycles(time_s, signals: Mapping[str, np.ndarray], starts_s, ends_s) -> dict[str, np.ndarray]:
    """Which cycles have a missing sample (NaN) of each signal between their start and end.

    Parameters
    ----------
    time_s : array_like, shape (m,)
        Sample times, s, increasing.
    signals : mapping of str to array_like, shape (m,)
    starts_s, ends_s : array_like, shape (n,)
        The cycles' heel strikes, s.

    Returns
    -------
    dict of str to ndarray of bool, shape (n,)
        True where a sample the cycle's resampling needs (those from the last one at or
        before the start to the first one at or after the end) is missing.

    Examples
    --------
    >>> t = np.arange(10.0); x = np.ones(10); x[6] = np.nan
    >>> missing_in_cycles(t, {"x": x}, [0.0, 4.0], [4.0, 8.0])["x"].tolist()
    [False, True]
    """
    time_s = np.asarray(time_s, dtype=float)
    starts, ends = np.asarray(starts_s, dtype=float), np.asarray(ends_s, dtype=float)
    # an event a rounding error away from a sample (C3D event times are float32) is on that sample
    snap = 1e-3 * float(np.median(np.diff(time_s))) if time_s.size > 1 else 0.0
    first = np.maximum(np.searchsorted(time_s, starts + snap, side="right") - 1, 0)
    last = np.minimum(np.searchsorted(time_s, ends - snap, side="left") + 1, time_s.size)
    out = {}
    for name, values in signals.items():
        count = np.concatenate(([0], np.cumsum(np.isnan(np.asarray(values, dtype=float)))))
        out[name] = (count[last] - count[first]) > 0 if starts.size else np.zeros(0, dtype=bool)
    return out


def normalize_to_cycles(time_s, signals: Mapping[str, np.ndarray], heel_strikes_s, *,
                        n_points: int = 101, source: str = "trial") -> pd.DataFrame:
    """Resample signals to ``n_points`` per gait cycle (0-100 %).

    Parameters
    ----------
    time_s : array_like, shape (m,)
        Sample times of the signals, strictly increasing, s.
    signals : mapping of str to array_like
        Column name -> signal, shape (m,).  Names carry their unit (``knee_angle_rad``,
        ``ankle_torque_Nm``) and become the columns of the result.
    heel_strikes_s : array_like, shape (n,)
        Heel strikes of one foot, s (same clock as ``time_s``).
    n_points : int, optional
        Samples per cycle, 0 % and 100 % included (config ``cycles.n_points``).
    source : str, optional
        Trial name for messages.

    Returns
    -------
    pandas.DataFrame
        Tidy long table, one row per cycle × point: ``cycle`` (int, numbered as in
        :func:`cycle_table`), ``cycle_pct`` (0 to 100 in ``n_points`` equal steps),
        ``time_s`` (the resampled instant) and one column per signal.

    Raises
    ------
    GaitDataError
        ``n_points`` < 2, a signal of the wrong length, or no complete cycle.

    Warns
    -----
    GaitDataWarning
        Cycles dropped because a signal has NaN inside them.

    Notes
    -----
    Values are interpolated linearly between the two neighbouring samples.  Cycles not
    wholly inside ``time_s`` (before the first or after the last sample) are incomplete
    and dropped without a warning.
    """
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)) or n_points < 2:
        raise GaitDataError(f"{source}: n_points must be an integer >= 2; got {n_points!r}.")
    time_s = np.asarray(time_s, dtype=float)
    if time_s.ndim != 1 or time_s.size < 2 or not (np.diff(time_s) > 0).all():
        raise GaitDataError(f"{source}: time_s must be a strictly increasing 1-D array.")
    arrays = {}
    for name, values in signals.items():
        values = np.asarray(values, dtype=float)
        if values.shape != time_s.shape:
            raise GaitDataError(f"{source}: signal {name!r} has shape {values.shape}; expected "
                                f"{time_s.shape} like time_s.")
        if name in ("cycle", "cycle_pct", "time_s"):
            raise GaitDataError(f"{source}: signal name {name!r} clashes with a key column.")
        arrays[name] = values
    strikes = _heel_strikes(heel_strikes_s, f"{source} heel strikes")
    starts, ends = strikes[:-1], strikes[1:]
    numbers = np.arange(starts.size)
    inside = (starts >= time_s[0]) & (ends <= time_s[-1])
    fraction = np.linspace(0.0, 1.0, n_points)
    grid = starts[inside, None] + (ends - starts)[inside, None] * fraction[None, :]
    kept = numbers[inside]
    columns = {name: np.interp(grid, time_s, values) for name, values in arrays.items()}
    # a cycle with a NaN sample anywhere inside it is incomplete
    complete = np.ones(kept.size, dtype=bool)
    for values in arrays.values():
        missing = np.cumsum(np.concatenate(([0], np.isnan(values).astype(np.int64))))
        first = np.searchsorted(time_s, starts[inside], side="right") - 1
        last = np.searchsorted(time_s, ends[inside], side="left") + 1
        complete &= (missing[np.minimum(last, time_s.size)] - missing[np.maximum(first, 0)]) == 0
    if (~complete).any():
        warnings.warn(f"{source}: dropped cycle(s) {kept[~complete].tolist()}: a signal has "
                      "missing values inside them.", GaitDataWarning, stacklevel=2)
    if not complete.any():
        raise GaitDataError(
            f"{source}: no complete gait cycle: {strikes.size} heel strikes, signals from "
            f"{time_s[0]:g} to {time_s[-1]:g} s. A cycle needs two heel strikes of one foot "
            "inside the recording and no missing values."
        )
    grid = grid[complete]
    table = {
        "cycle": np.repeat(kept[complete], n_points).astype(np.int64),
        "cycle_pct": np.tile(100.0 * fraction, grid.shape[0]),
        "time_s": grid.ravel(),
    }
    for name, values in columns.items():
        table[name] = values[complete].ravel()
    return pd.DataFrame(table)


def cycle_mean_sd(long_table: pd.DataFrame, columns: Sequence[str], *,
                  by: Sequence[str] = ()) -> pd.DataFrame:
    """Return the mean and SD across cycles at each ``cycle_pct``.

    Parameters
    ----------
    long_table : pandas.DataFrame
        Output of :func:`normalize_to_cycles` (optionally with key columns such as
        ``subject``, ``trial``, ``condition``).
    columns : sequence of str
        Signal columns to average.
    by : sequence of str, optional
        Further key columns to group by (each group averaged separately).

    Returns
    -------
    pandas.DataFrame
        One row per group × ``cycle_pct``: the keys, ``n_cycles`` and, per column,
        ``<column>_mean`` and ``<column>_sd`` (sample SD, ddof = 1; NaN for one cycle),
        in the column's unit.
    """
    missing = [c for c in [*by, "cycle", "cycle_pct", *columns] if c not in long_table.columns]
    if missing:
        raise GaitDataError(f"cycle_mean_sd: columns {missing} not in the table; found "
                            f"{list(long_table.columns)}.")
    keys = [*by, "cycle_pct"]
    grouped = long_table.groupby(keys, sort=True)
    out = grouped["cycle"].nunique().rename("n_cycles").to_frame()
    for column in columns:
        out[f"{column}_mean"] = grouped[column].mean()
        out[f"{column}_sd"] = grouped[column].std(ddof=1)
    return out.reset_index()


def cycle_signal_columns(columns: Sequence[str]) -> list[str]:
    """Return the columns that are resampled per cycle: joint angles, velocities, moments, powers.

    Controller parameters, phase, state and sensor columns stay on the time axis.

    Examples
    --------
    >>> cycle_signal_columns(["time_s", "ankle_angle_rad", "ankle_stiffness_Nm_per_rad", "ankle_power_W"])
    ['ankle_angle_rad', 'ankle_power_W']
    """
    return [c for c in columns if c != "time_s" and filter_kind(c) in ("kinematics", "kinetics")
            or c.endswith("_power_W")]


def label_samples_by_cycle(time_s, cycles: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which chosen cycle, and which half of the chosen cycles, each sample belongs to.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Time of each sample, s.
    cycles : DataFrame
        The chosen cycles in order (``cycle``, ``start_s``, ``end_s``); the first
        ``len(cycles) // 2`` form half ``"A"``, the next as many half ``"B"`` and an odd
        last cycle neither (the two trajectories of the Lyapunov estimate, thesis §3.3.4).

    Returns
    -------
    inside : ndarray of bool, shape (n,)
        The sample lies in a chosen cycle (``start_s <= t < end_s``).
    cycle_of : ndarray of int, shape (n,)
        Its cycle number, -1 outside.
    half_of : ndarray of object, shape (n,)
        ``"A"``, ``"B"`` or ``""``.
    """
    time = np.asarray(time_s, dtype=float)
    inside = np.zeros(time.size, dtype=bool)
    half_of = np.full(time.size, "", dtype=object)
    cycle_of = np.full(time.size, -1)
    n_half = len(cycles) // 2
    for i, row in enumerate(cycles.itertuples()):
        mask = (time >= row.start_s) & (time < row.end_s)
        inside |= mask
        cycle_of[mask] = row.cycle
        half_of[mask] = "A" if i < n_half else ("B" if i < 2 * n_half else "")
    return inside, cycle_of, half_of
