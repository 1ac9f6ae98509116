"""Shared pieces of the "published vs re-derived" figures (issue #20): coefficient columns to curves."""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["REDERIVED_STYLE", "coeffs"]

#: Line style of the re-derived curves (the published ones are solid).
REDERIVED_STYLE = "--"


def coeffs(row: pd.Series, prefix: str, unit: str) -> np.ndarray:
    """``prefix0..prefixN`` columns ``<prefix><i>_<unit>`` of one fit row, constant term first."""
    out, i = [], 0
    while f"{prefix}{i}_{unit}" in row.index:
        out.append(float(row[f"{prefix}{i}_{unit}"]))
        i += 1
    return np.asarray(out)

