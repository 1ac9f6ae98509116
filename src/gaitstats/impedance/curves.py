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

__all__ = ["joint_curves", "read_curves"]

_ANGLE = {"_angle_rad": 1.0, "_angle_deg": np.pi / 180.0}
_VELOCITY = {"_velocity_rad_s": 1.0, "_velocity_deg_per_s": np.pi / 180.0}
_MOMENT = ("_moment_Nm_per_kg", "_moment_Nm")


def read_curves(path) -> pd.DataFrame:
    """Read a curves table and check ``cycle_pct``; the joint columns are checked by :func:`joint_curves`."""
    path = Path(path)
    table = pd.read_csv(path, comment="#")
    if "cycle_pct" not in table.columns:
        raise GaitDataError(f"{path}: no 'cycle_pct' column (% of the gait cycle, 0-100); "
                            f"found {list(table.columns)}.")
    pct = pd.to_numeric(table["cycle_pct"], errors="coerce")
    if pct.isna().any() or pct.min() < 0 or pct.max() > 100:
        raise GaitDataError(f"{path}: column 'cycle_pct' must be numbers within 0-100 (% of the gait cycle); "
                            f"found {pct.min()} to {pct.max()}. A 0-1 phase column must be multiplied by 100.")
    table.attrs["source"] = str(path)
    return table


def _pick(table, joint, options, quantity, source):
    for suffix in options:
        if f"{joint}{suffix}" in table.columns:
            return f"{joint}{suffix}", suffix
    wanted = [f"{joint}{s}" for s in options]
    raise GaitDataError(f"{source}: no {joint} {quantity} column. Expected one of {wanted}; "
                        f"found {list(table.columns)}.")


def joint_curves(table: pd.DataFrame, joint: str):
    """Return ``phase, angle_rad, velocity_rad_s, moment, moment_unit`` of one joint (one condition).

    Raises
    ------
    GaitDataError
        A missing column (naming the expected names), non-numeric values, or an angle column
        in rad whose values look like degrees (|angle| above 2 pi).
    """
    source = table.attrs.get("source", "curves table")
    a_col, a_sfx = _pick(table, joint, _ANGLE, "angle", source)
    v_col, v_sfx = _pick(table, joint, _VELOCITY, "angular velocity", source)
    m_col, m_sfx = _pick(table, joint, _MOMENT, "moment", source)
    values = {}
    for col in (a_col, v_col, m_col):
        v = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
        if np.isnan(v).any():
            raise GaitDataError(f"{source}: column {col!r} has {int(np.isnan(v).sum())} missing or non-numeric value(s).")
        values[col] = v
    if a_sfx == "_angle_rad" and np.max(np.abs(values[a_col])) > 2 * np.pi:
        raise GaitDataError(f"{source}: column {a_col!r} reaches {np.max(np.abs(values[a_col])):.4g}, more than "
                            f"2 pi rad; the values look like degrees. Rename it {joint}_angle_deg.")
    phase = table["cycle_pct"].to_numpy(dtype=float) / 100.0
    return (phase, values[a_col] * _ANGLE[a_sfx], values[v_col] * _VELOCITY[v_sfx], values[m_col],
            "N*m/kg" if m_sfx == "_moment_Nm_per_kg" else "N*m")
