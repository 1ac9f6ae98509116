"""Spatio-temporal gait parameters of each cycle: times from the events, distances from the heel markers.

Per gait cycle of a foot (its heel strike to its next one; the thesis's cycle, §2.1):

* ``stride_time_s``; ``cadence_steps_per_min`` = 120 / stride time (two steps a stride);
* ``step_time_s``: from the other foot's heel strike inside the cycle to this foot's next
  heel strike (the step this foot ends the cycle with);
* ``stance_pct`` and ``swing_pct`` of the cycle (toe-off of this foot);
* ``double_support_pct``: both feet on the ground, initial (this foot's strike to the other
  foot's toe-off) plus terminal (the other foot's strike to this foot's toe-off), % of the cycle;
* with heel markers of both feet, at this foot's closing heel strike: ``step_length_m``, the
  distance from the other heel to this heel along the walking direction, and ``step_width_m``,
  across it on the floor; ``stride_length_m``, this heel's travel over the cycle relative to
  the ground it walks on (the belt on a treadmill: plus belt speed x stride time); and
  ``walking_speed_m_s`` = stride length / stride time.

These are the standard definitions of clinical gait analysis (e.g. Perry & Burnfield,
*Gait Analysis*, 2010, ch. 1; Hollman et al. 2011, Gait & Posture 34:111).  Units are in the
column names; a value the data do not allow is NaN and the trial's report says why.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

__all__ = ["SPATIOTEMPORAL_COLUMNS", "cycle_spatiotemporal", "forward_direction", "heel_at"]

#: The per-cycle parameters, in the order of the table.
SPATIOTEMPORAL_COLUMNS = ("stride_time_s", "step_time_s", "cadence_steps_per_min", "stance_pct", "swing_pct",
                          "double_support_pct", "step_length_m", "step_width_m", "stride_length_m",
                          "walking_speed_m_s")
_OTHER = {"left": "right", "right": "left"}


def heel_at(time_s: np.ndarray, heel_m: np.ndarray, at_s: float) -> np.ndarray:
    """A heel marker's position at a time, m: linear interpolation between frames (NaN in a gap).

    Examples
    --------
    >>> heel_at(np.array([0.0, 0.1]), np.array([[0.0, 0, 0], [1.0, 0, 0]]), 0.05)
    array([0.5, 0. , 0. ])
    """
    time = np.asarray(time_s, dtype=float)
    xyz = np.asarray(heel_m, dtype=float)
    if not time.size or not time[0] <= at_s <= time[-1]:
        return np.full(3, np.nan)
    if time.size == 1:
        return xyz[0].copy()
    k = int(np.clip(np.searchsorted(time, at_s) - 1, 0, time.size - 2))
    w = (at_s - time[k]) / (time[k + 1] - time[k])
    return (1.0 - w) * xyz[k] + w * xyz[k + 1]


def forward_direction(heels_m: Mapping[str, np.ndarray], toes_m: Mapping[str, np.ndarray] | None, *,
                      vertical_axis: int, stationary_speed_m_s: float, time_s: np.ndarray
                      ) -> tuple[np.ndarray | None, bool, str]:
    """The horizontal walking direction, and whether the subject walks in place (a treadmill).

    Overground, the direction of the heels' mean travel over the trial; when the heels'
    midpoint travels slower than ``stationary_speed_m_s`` on average, the subject walks in
    place (treadmill) and the direction is the mean heel-to-toe direction of the feet.

    Returns
    -------
    (direction, in_place, how) : (ndarray shape (3,) or None, bool, str)
        ``direction`` is a unit vector with no vertical component, None when it cannot be told.
    """
    time = np.asarray(time_s, dtype=float)
    mid = np.nanmean(np.stack([np.asarray(v, dtype=float) for v in heels_m.values()]), axis=0)
    ok = np.isfinite(mid).all(axis=1)
    if ok.sum() < 2:
        return None, False, "no heel marker frames"
    first, last = np.flatnonzero(ok)[[0, -1]]
    travel = mid[last] - mid[first]
    travel[vertical_axis] = 0.0
    duration = time[last] - time[first]
    speed = float(np.linalg.norm(travel) / duration) if duration > 0 else 0.0
    if speed >= stationary_speed_m_s:
        return travel / np.linalg.norm(travel), False, f"heels travel {speed:.2f} m/s: overground"
    if toes_m:
        foot = np.concatenate([np.asarray(toes_m[s], dtype=float) - np.asarray(heels_m[s], dtype=float)
                               for s in heels_m if s in toes_m])
        foot = foot[np.isfinite(foot).all(axis=1)]
        if len(foot):
            d = foot.mean(axis=0)
            d[vertical_axis] = 0.0
            if np.linalg.norm(d) > 0:
                return d / np.linalg.norm(d), True, (f"heels travel {speed:.2f} m/s: walking in place (treadmill); "
                                                     "direction from heel to toe")
    return None, True, f"heels travel {speed:.2f} m/s: walking in place, and no toe markers give the direction"


def _first_between(times: np.ndarray, start: float, end: float) -> float:
    inside = times[(times > start) & (times < end)]
    return float(inside[0]) if inside.size else np.nan


def cycle_spatiotemporal(cycle_table: pd.DataFrame, events: pd.DataFrame, *, heels_m: Mapping[str, np.ndarray] | None,
                         point_time_s: np.ndarray | None, forward: np.ndarray | None, vertical_axis: int | None,
                         belt_speed_m_s: float) -> pd.DataFrame:
    """The spatio-temporal parameters of every cycle (module docstring).

    Parameters
    ----------
    cycle_table : DataFrame
        ``side, cycle, start_s, end_s, stance_pct`` (the cycle table of the trial).
    events : DataFrame
        ``side, kind, time_s`` of both feet (``heel_strike`` / ``toe_off``).
    heels_m : mapping of str to ndarray, shape (n, 3), or None
        Heel marker per side (``left``, ``right``), lab frame, m.
    point_time_s : ndarray, shape (n,), or None
        Times of the marker frames, s.
    forward : ndarray, shape (3,), or None
        Horizontal walking direction (:func:`forward_direction`).
    vertical_axis : int or None
        Lab vertical axis.
    belt_speed_m_s : float
        Belt speed on a treadmill (0 overground; NaN when a treadmill's speed is unknown).

    Returns
    -------
    DataFrame
        ``side, cycle`` and :data:`SPATIOTEMPORAL_COLUMNS`, one row per cycle.

    Examples
    --------
    >>> table = pd.DataFrame({"side": ["left"], "cycle": [0], "start_s": [0.0], "end_s": [1.0],
    ...                       "stance_pct": [60.0]})
    >>> ev = pd.DataFrame({"side": ["left", "right", "right", "left"], "kind": ["heel_strike", "toe_off",
    ...                    "heel_strike", "toe_off"], "time_s": [0.0, 0.1, 0.5, 0.6]})
    >>> row = cycle_spatiotemporal(table, ev, heels_m=None, point_time_s=None, forward=None, vertical_axis=None,
    ...                            belt_speed_m_s=0.0).iloc[0]
    >>> float(row["step_time_s"]), float(row["double_support_pct"]), float(row["cadence_steps_per_min"])
    (0.5, 20.0, 120.0)
    """
    rows = []
    has_space = heels_m is not None and forward is not None and point_time_s is not None \
        and set(heels_m) >= {"left", "right"}
    if has_space:
        up = np.zeros(3)
        up[vertical_axis] = 1.0
        lateral = np.cross(up, forward)
    for side, cycle, start, end, stance in cycle_table[["side", "cycle", "start_s", "end_s", "stance_pct"]].itertuples(
            index=False):
        other = _OTHER[side]
        mine = events[events["side"] == side]
        theirs = events[events["side"] == other]
        stride = float(end - start)
        other_strike = _first_between(theirs.loc[theirs["kind"] == "heel_strike", "time_s"].to_numpy(float),
                                      start, end)
        other_off = _first_between(theirs.loc[theirs["kind"] == "toe_off", "time_s"].to_numpy(float),
                                   start, other_strike if np.isfinite(other_strike) else end)
        my_off = _first_between(mine.loc[mine["kind"] == "toe_off", "time_s"].to_numpy(float), start, end)
        double = ((other_off - start) + (my_off - other_strike)) / stride * 100.0
        row = {"side": side, "cycle": int(cycle), "stride_time_s": stride, "step_time_s": end - other_strike,
               "cadence_steps_per_min": 120.0 / stride, "stance_pct": float(stance),
               "swing_pct": 100.0 - float(stance), "double_support_pct": double,
               "step_length_m": np.nan, "step_width_m": np.nan, "stride_length_m": np.nan,
               "walking_speed_m_s": np.nan}
        if has_space:
            lead_end = heel_at(point_time_s, heels_m[side], end)
            lead_start = heel_at(point_time_s, heels_m[side], start)
            trail = heel_at(point_time_s, heels_m[other], end)
            row["step_length_m"] = float((lead_end - trail) @ forward)
            row["step_width_m"] = float(abs((lead_end - trail) @ lateral))
            row["stride_length_m"] = float((lead_end - lead_start) @ forward + belt_speed_m_s * stride)
            row["walking_speed_m_s"] = row["stride_length_m"] / stride
        rows.append(row)
    return pd.DataFrame(rows, columns=["side", "cycle", *SPATIOTEMPORAL_COLUMNS])
