"""Shapiro-Wilk tests of each condition and of each paired difference."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitstats.stats._common import COMPUTED, _MIN_SUBJECTS, _all_equal, _check_alpha, _not_computed, _pairs
from gaitstats.stats.design import _check_data

__all__ = ["ShapiroResult", "shapiro_wilk", "shapiro_wilk_differences"]


@dataclass(frozen=True)
class ShapiroResult:
    """Shapiro-Wilk test of one sample.

    ``normal`` is True when normality is not rejected (``p >= alpha``).  When
    ``status`` is not :data:`COMPUTED`, ``w``, ``p`` and ``normal`` are ``None``.
    """

    label: str
    n: int
    w: float | None
    p: float | None
    normal: bool | None
    alpha: float
    status: str


def _shapiro_sample(x, *, label, alpha):
    from scipy import stats

    x = np.asarray(x, dtype=float)
    n = x.size
    if n < _MIN_SUBJECTS:
        reason = f"n = {n} values, Shapiro-Wilk needs at least {_MIN_SUBJECTS}"
    elif _all_equal(x):
        reason = f"all {n} values are equal ({x[0]:g}), so W is undefined"
    else:
        res = stats.shapiro(x)
        w, p = float(res.statistic), float(res.pvalue)
        return ShapiroResult(label, n, w, p, bool(p >= alpha), alpha, COMPUTED)
    return ShapiroResult(label, n, None, None, None, alpha, _not_computed(reason))


def shapiro_wilk(data, *, alpha=0.05):
    """Test each condition for normality with the Shapiro-Wilk test.

    Parameters
    ----------
    data : RepeatedMeasures
        From :func:`prepare_repeated_measures`; the subjects used everywhere.
    alpha : float, optional
        Significance level; normality is rejected when ``p < alpha``.

    Returns
    -------
    tuple of ShapiroResult
        One per condition (``label`` is the condition), in analysis order.  For fewer
        than 3 subjects or a constant condition the result is "not computed" (SciPy
        would return NaN, or W = 1 and p = 1, neither of which is a test result).

    Notes
    -----
    Dissertation §5.4.2: every metric was checked per condition at alpha = 0.05 with
    SciPy's ``shapiro`` (Royston's 1995 algorithm, as R's ``shapiro.test``).
    """
    _check_data(data)
    alpha = _check_alpha(alpha)
    return tuple(_shapiro_sample(data.values[c].to_numpy(), label=c, alpha=alpha) for c in data.conditions)


def shapiro_wilk_differences(data, *, alpha=0.05):
    """Test the paired differences of each pair of conditions for normality.

    This is the normality assumption of the paired LSD t-tests (and, for the
    ANOVA, of the difference scores), in addition to the per-condition test.

    Parameters
    ----------
    data : RepeatedMeasures
        From :func:`prepare_repeated_measures`.
    alpha : float, optional
        Significance level.

    Returns
    -------
    tuple of ShapiroResult
        One per pair, labelled ``"A - B"`` (A before B in analysis order), tested on
        A minus B; "not computed" as in :func:`shapiro_wilk`.
    """
    _check_data(data)
    alpha = _check_alpha(alpha)
    v = data.values
    return tuple(
        _shapiro_sample((v[a] - v[b]).to_numpy(), label=f"{a} - {b}", alpha=alpha)
        for a, b in _pairs(data.conditions)
    )
