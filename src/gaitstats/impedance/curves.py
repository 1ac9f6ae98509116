"""Curves tables for the impedance fits: one row per % of the gait cycle, one column per curve.

Columns: ``cycle_pct`` (0-100), and per joint (``ankle``, ``knee``) an angle
``<joint>_angle_rad`` or ``<joint>_angle_deg`` (dorsiflexion / flexion +), a velocity
``<joint>_velocity_rad_s`` or ``<joint>_velocity_deg_per_s``, and a moment
``<joint>_moment_Nm`` or ``<joint>_moment_Nm_per_kg`` (internal, plantarflexor / extensor +).
An optional ``condition`` column holds several conditions (one fit each).  Units are
converted to rad and rad/s here, once (STYLE.md section 6).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError

__all__ = ["STRIDE_BAND_S", "check_order", "joint_curves", "read_curves"]

_ANGLE = {"_angle_rad": 1.0, "_angle_deg": np.pi / 180.0}
_VELOCITY = {"_velocity_rad_s": 1.0, "_velocity_deg_per_s": np.pi / 180.0}
_MOMENT = ("_moment_Nm_per_kg", "_moment_Nm")


def _lines(rows) -> str:
    """'row 5 (line 7)' style names of table rows (header is line 1; comment lines not counted)."""
    rows = [int(r) for r in rows]
    shown = ", ".join(str(r + 2) for r in rows[:5]) + (" ..." if len(rows) > 5 else "")
    return f"line{'s' if len(rows) > 1 else ''} {shown}"


def read_curves(path) -> pd.DataFrame:
    """Read a curves table and check ``cycle_pct``; the joint columns are checked by :func:`joint_curves`.

    Raises
    ------
    GaitDataError
        An empty or header-only file, no ``cycle_pct`` column, a missing / non-numeric
        ``cycle_pct`` (naming the lines), or values outside 0-100.
    """
    path = Path(path)
    try:
        table = pd.read_csv(path, comment="#")
    except pd.errors.EmptyDataError:
        raise GaitDataError(f"{path}: the file is empty. Expected a header with cycle_pct and the joint columns "
                            "(docs/impedance.md) and one row per sample of the gait cycle.") from None
    if "cycle_pct" not in table.columns:
        raise GaitDataError(f"{path}: no 'cycle_pct' column (% of the gait cycle, 0-100); "
                            f"found {list(table.columns)}.")
    if table.empty:
        raise GaitDataError(f"{path}: a header and no data rows. Expected one row per sample of the gait cycle "
                            "(cycle_pct 0-100).")
    pct = pd.to_numeric(table["cycle_pct"], errors="coerce")
    if pct.isna().any():
        raise GaitDataError(f"{path}: column 'cycle_pct' is NaN (missing or not a number) on "
                            f"{_lines(np.flatnonzero(pct.isna().to_numpy()))}. Every row needs its % of the gait cycle.")
    if pct.min() < 0 or pct.max() > 100:
        raise GaitDataError(f"{path}: column 'cycle_pct' must be numbers within 0-100 (% of the gait cycle); "
                            f"found {pct.min()} to {pct.max()}. A 0-1 phase column must be multiplied by 100.")
    table.attrs["source"] = str(path)
    return table


def check_order(table: pd.DataFrame, *, within: str = "") -> None:
    """Refuse a block whose ``cycle_pct`` does not increase from row to row (out of order or reversed).

    The rows are not sorted: a reversed phase column or shuffled rows mean the file was written
    wrongly, and a sorted version of it may pair a phase with the wrong angle.

    Raises
    ------
    GaitDataError
        Naming the file, the block (``within``), the first line that does not increase and the values.
    """
    source = table.attrs.get("source", "curves table")
    pct = table["cycle_pct"].to_numpy(dtype=float)
    bad = np.flatnonzero(np.diff(pct) <= 0)
    if bad.size:
        i = int(bad[0])
        index = table.index.to_numpy()
        how = "decreases throughout (a reversed phase column?)" if np.all(np.diff(pct) < 0) else "does not increase"
        raise GaitDataError(f"{source}: column 'cycle_pct'{within} {how}: {pct[i]:g} on line {int(index[i]) + 2} is "
                            f"followed by {pct[i + 1]:g} on line {int(index[i + 1]) + 2}. Rows must be in "
                            "increasing cycle_pct order (they are not sorted for you).")


def _pick(table, joint, options, quantity, source):
    for suffix in options:
        if f"{joint}{suffix}" in table.columns:
            return f"{joint}{suffix}", suffix
    wanted = [f"{joint}{s}" for s in options]
    raise GaitDataError(f"{source}: no {joint} {quantity} column. Expected one of {wanted}; "
                        f"found {list(table.columns)}.")


#: Stride times a curves table's angle and velocity may imply, s (:func:`joint_curves`): 0.4 s is
#: faster than sprinting cadence, 4 s slower than the slowest Schwartz 2008 child (about 1.6 s).
STRIDE_BAND_S = (0.4, 4.0)
#: The implied stride time is judged only when the velocity explains this share of the angle slope.
_STRIDE_R2 = 0.8


def joint_curves(table: pd.DataFrame, joint: str, *, angle_band_rad=None):
    """Return ``phase, angle_rad, velocity_rad_s, moment, moment_unit`` of one joint (one condition).

    Parameters
    ----------
    table : DataFrame
        One block of a curves table (one condition, or one cycle), rows in increasing ``cycle_pct``.
    joint : {'ankle', 'knee'}
    angle_band_rad : (float, float) or None
        Plausible band of the joint angle, rad (config ``plausibility.joint_angle_rad``; None: the
        schema default).

    Raises
    ------
    GaitDataError
        A missing column (naming the expected names), NaN or non-numeric values (naming the
        lines), ``cycle_pct`` not increasing, an angle outside the plausible band (degrees in a
        ``_rad`` column are named as such), or an angle and a velocity whose ratio implies a
        stride time outside :data:`STRIDE_BAND_S` (one of them in the wrong unit, at any scale).
    """
    from gaitstats.plausibility import fit_scale, range_problem

    source = table.attrs.get("source", "curves table")
    check_order(table)
    a_col, a_sfx = _pick(table, joint, _ANGLE, "angle", source)
    v_col, v_sfx = _pick(table, joint, _VELOCITY, "angular velocity", source)
    m_col, m_sfx = _pick(table, joint, _MOMENT, "moment", source)
    values = {}
    for col in (a_col, v_col, m_col):
        v = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
        if np.isnan(v).any():
            rows = table.index.to_numpy()[np.isnan(v)]
            raise GaitDataError(f"{source}: column {col!r} is NaN (missing or not a number) on {_lines(rows)}.")
        values[col] = v
    phase = table["cycle_pct"].to_numpy(dtype=float) / 100.0
    angle, velocity = values[a_col] * _ANGLE[a_sfx], values[v_col] * _VELOCITY[v_sfx]
    if angle_band_rad is None:
        from gaitstats.config import apply_defaults

        angle_band_rad = apply_defaults({})["plausibility"]["joint_angle_rad"][joint]
    problem = range_problem(angle, band=angle_band_rad, column=a_col, unit="rad", source=source,
                            setting=f"joint_angle_rad.{joint}")
    if problem:
        if a_sfx == "_angle_rad":
            problem += f" If the values are degrees, rename the column {joint}_angle_deg."
        raise GaitDataError(problem)
    # velocity = d angle / d phase / stride time: the two columns imply a stride time, whatever their scale
    slope = np.gradient(angle, phase)
    stride_s, _, r2 = fit_scale(velocity, slope)
    if np.isfinite(r2) and r2 >= _STRIDE_R2 and not STRIDE_BAND_S[0] <= stride_s <= STRIDE_BAND_S[1]:
        raise GaitDataError(
            f"{source}: columns {a_col!r} and {v_col!r} disagree: d angle / d phase over the velocity gives a stride "
            f"time of {stride_s:.3g} s, outside {STRIDE_BAND_S[0]:g}-{STRIDE_BAND_S[1]:g} s. One of them is in the "
            f"wrong unit (x57.3 gives {stride_s / 57.3:.3g} s or {stride_s * 57.3:.3g} s): degrees in a _rad column "
            "or deg/s in a _rad_s column.")
    return (phase, angle, velocity, values[m_col], "N*m/kg" if m_sfx == "_moment_Nm_per_kg" else "N*m")
