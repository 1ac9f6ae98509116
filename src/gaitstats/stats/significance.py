"""The significance marks of the figures."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["significance_mark"]

_TWO_STAR_P = 0.005  # dissertation figure 5.8: "**" below this p
_ONE_STAR_P = 0.05  # dissertation figure 5.8: "*" below this p


def significance_mark(p):
    """Return the figure mark for a p-value: ``"**"`` below 0.005, ``"*"`` below 0.05.

    Parameters
    ----------
    p : float or None
        A p-value; ``None`` or NaN (a test not computed) gives ``""``.

    Returns
    -------
    str
        ``"**"``, ``"*"`` or ``""``.

    Notes
    -----
    The convention of dissertation figure 5.8 (§5.5), fixed whatever alpha is.

    Examples
    --------
    >>> significance_mark(0.004), significance_mark(0.02), significance_mark(0.05)
    ('**', '*', '')
    """
    if p is None or (isinstance(p, float) and math.isnan(p)):
        return ""
    if not isinstance(p, (int, float, np.floating, np.integer)) or isinstance(p, bool):
        raise TypeError(f"p must be a number or None, not {type(p).__name__}")
    if p < _TWO_STAR_P:
        return "**"
    if p < _ONE_STAR_P:
        return "*"
    return ""

