"""Shared pieces of the "published vs re-derived" figures (issue #20): coefficient columns to curves."""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["REDERIVED_STYLE", "coeffs", "stance_curve"]

#: Line style of the re-derived curves (the published ones are solid).
REDERIVED_STYLE = "--"


def coeffs(row: pd.Series, prefix: str, unit: str) -> np.ndarray:
    """``prefix0..prefixN`` columns ``<prefix><i>_<unit>`` of one fit row, constant term first."""
    out, i = [], 0
    while f"{prefix}{i}_{unit}" in row.index:
        out.append(float(row[f"{prefix}{i}_{unit}"]))
        i += 1
    return np.asarray(out)


def stance_curve(c, t, *, stance_end: float, swing_constant: bool = True) -> np.ndarray:
    """``sum c_i t^i`` in stance; the constant term (eq. 3.2-3.3) or NaN from toe off on."""
    t = np.asarray(t, dtype=float)
    value = np.polynomial.polynomial.polyval(t, np.asarray(c, dtype=float))
    return np.where(t < stance_end, value, float(c[0]) if swing_constant else np.nan)
