"""Constants and small checks shared by the test families of :mod:`gaitstats.stats`."""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["COMPUTED", "CORRECTIONS"]

#: ``status`` of every result that holds real numbers.
COMPUTED = "computed"

#: Which omnibus p-value protects the LSD and is named in the methods text.
CORRECTIONS = {
    "none": "the uncorrected p-value",
    "greenhouse-geisser": "the Greenhouse-Geisser corrected p-value",
    "huynh-feldt": "the Huynh-Feldt corrected p-value (epsilon capped at 1)",
}

_MIN_SUBJECTS = 3  # Shapiro-Wilk needs n >= 3; the ANOVA is not reported below that either
_ZERO_ERROR_RTOL = 1e-10  # SS_error below this fraction of SS_total counts as zero (F unbounded)
_EQUAL_RTOL = 1e-12  # values spread less than this fraction of their magnitude count as equal
_CROSS_CHECK_RTOL = 1e-8  # own F against statsmodels AnovaRM: both are exact sums of squares


def _not_computed(reason):
    return f"not computed: {reason}"


def _all_equal(x):
    """True when the values are equal up to floating-point rounding (so spread-based tests are undefined)."""
    x = np.asarray(x, dtype=float)
    return bool(np.ptp(x) <= _EQUAL_RTOL * np.max(np.abs(x)))


def _check_alpha(alpha):
    if not 0.0 < float(alpha) < 1.0:
        raise ValueError(f"alpha must lie strictly between 0 and 1; got {alpha!r}")
    return float(alpha)


def _check_correction(correction):
    if correction not in CORRECTIONS:
        raise ValueError(f"correction must be one of {list(CORRECTIONS)}; got {correction!r}")


def _pairs(conditions):
    return list(itertools.combinations(conditions, 2))
