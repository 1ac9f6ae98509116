"""Fisher's least significant difference (LSD) for every pair of conditions."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gaitstats.stats._common import COMPUTED, CORRECTIONS, _all_equal, _check_alpha, _not_computed, _pairs
from gaitstats.stats.anova import rm_anova
from gaitstats.stats.design import _check_data
from gaitstats.stats.significance import significance_mark

__all__ = ["LSD_DEFINITIONS", "LsdContrast", "LsdResult", "lsd_posthoc"]

#: The two Fisher LSD definitions, each with the one-sentence description every result carries.
LSD_DEFINITIONS = {
    "paired": (
        "Unadjusted two-sided paired t-test on the difference scores of each pair of "
        "conditions, with its own standard error and df = n - 1 (as SPSS and afex/emmeans "
        "with the multivariate model report)."
    ),
    "pooled": (
        "Unadjusted two-sided t-test of each difference of condition means against the "
        "pooled ANOVA error, t = difference / sqrt(2 * MSE / n), with the ANOVA error df."
    ),
}


@dataclass(frozen=True)
class LsdContrast:
    """One pairwise comparison ``condition_a - condition_b``.

    ``estimate`` and ``se`` are in the dv's unit.  ``p_holm`` and ``p_bonferroni``
    adjust ``p`` over the family of computed contrasts (for comparison only: the LSD
    itself is unadjusted).  ``flag`` is ``"unprotected"`` (with the reason) when the
    omnibus test was not significant or not computed, else ``""``.
    """

    contrast: str
    condition_a: str
    condition_b: str
    status: str
    flag: str
    estimate: float | None = None
    se: float | None = None
    df: int | None = None
    t: float | None = None
    p: float | None = None
    p_holm: float | None = None
    p_bonferroni: float | None = None
    significant: bool | None = None
    mark: str = ""


@dataclass(frozen=True)
class LsdResult:
    """All pairwise Fisher LSD comparisons under one definition."""

    definition: str
    description: str
    alpha: float
    correction: str
    omnibus_p: float | None
    protected: bool
    contrasts: tuple[LsdContrast, ...]


def _holm(p):
    order = np.argsort(p, kind="stable")
    m = len(p)
    adj = np.maximum.accumulate((m - np.arange(m)) * np.asarray(p)[order])
    out = np.empty(m)
    out[order] = np.minimum(adj, 1.0)
    return out


def lsd_posthoc(data, *, definition="paired", alpha=0.05, anova=None, correction="none"):
    """Compare every pair of conditions with Fisher's least significant difference.

    Parameters
    ----------
    data : RepeatedMeasures
        From :func:`prepare_repeated_measures`.
    definition : {"paired", "pooled"}, optional
        ``"paired"``: unadjusted paired t-tests, df = n - 1 (SPSS; afex/emmeans with the
        multivariate model).  ``"pooled"``: t = difference / sqrt(2 MSE / n) with the
        ANOVA error df (the textbook LSD; emmeans with the univariate model).
    alpha : float, optional
        Significance level of the omnibus test (protection) and of each contrast.
    anova : RmAnovaResult, optional
        The omnibus result for ``data``; computed when not given.
    correction : {"none", "greenhouse-geisser", "huynh-feldt"}, optional
        Which omnibus p protects the LSD.

    Returns
    -------
    LsdResult
        The definition, its one-sentence description, the omnibus p, whether the LSD is
        protected (omnibus p < alpha) and one :class:`LsdContrast` per pair, labelled
        ``"A - B"`` with A before B in analysis order and estimate = mean(A) - mean(B).
        When not protected every row is still computed but flagged ``"unprotected"``.
        A row is "not computed" when its standard error is zero or undefined (fewer
        than 2 subjects, or for ``"pooled"`` an ANOVA that was not computed).

    Notes
    -----
    Dissertation §5.4.2 names Fisher's LSD as the post-hoc test but not which error term
    it used; both are offered.  LSD controls the family-wise error only for three
    conditions and only when protected by a significant omnibus test (Fisher 1935;
    Hayter 1986).
    """
    _check_data(data)
    alpha = _check_alpha(alpha)
    if definition not in LSD_DEFINITIONS:
        raise ValueError(f"definition must be one of {list(LSD_DEFINITIONS)}; got {definition!r}")
    if anova is None:
        anova = rm_anova(data)
    omnibus_p = anova.omnibus_p(correction)
    protected = omnibus_p is not None and omnibus_p < alpha
    flag = _protection_flag(
        anova, omnibus_p=omnibus_p, protected=protected, alpha=alpha, correction=correction
    )
    v = data.values
    rows = [
        _contrast_row(
            (v[a] - v[b]).to_numpy(),
            condition_a=a,
            condition_b=b,
            definition=definition,
            anova=anova,
            flag=flag,
            alpha=alpha,
        )
        for a, b in _pairs(data.conditions)
    ]
    _add_adjusted_p(rows)
    return LsdResult(
        definition=definition,
        description=LSD_DEFINITIONS[definition],
        alpha=alpha,
        correction=correction,
        omnibus_p=omnibus_p,
        protected=protected,
        contrasts=tuple(LsdContrast(**r) for r in rows),
    )


def _protection_flag(anova, *, omnibus_p, protected, alpha, correction):
    """Return ``""`` for a protected LSD, else ``"unprotected: <why>"``."""
    if anova.status != COMPUTED:
        return f"unprotected: omnibus test {anova.status}"
    if omnibus_p is None:
        return f"unprotected: {CORRECTIONS[correction]} could not be computed"
    if not protected:
        return f"unprotected: omnibus p = {omnibus_p:.3g} >= alpha = {alpha:g}"
    return ""


def _standard_error(d, *, definition, anova):
    """Return (df, se, why): the t-test's df and SE of the differences ``d``, or se None and the reason."""
    n = d.size
    if definition == "paired":
        df = n - 1
        se = float(d.std(ddof=1) / math.sqrt(n)) if n >= 2 else None
        why = f"{n} subject(s); a paired t-test needs at least 2"
        if se is not None and _all_equal(d):
            se, why = None, "the difference is the same for every subject (SE = 0), so t is undefined"
    else:
        df = anova.df2
        se = math.sqrt(2.0 * anova.ms_error / n) if anova.status == COMPUTED else None
        why = f"the pooled error needs the ANOVA, which was {anova.status}"
    return df, se, why


def _contrast_row(d, *, condition_a, condition_b, definition, anova, flag, alpha):
    """Return the fields of one :class:`LsdContrast` for the differences ``d`` = A - B, one per subject."""
    from scipy import stats

    row = dict(contrast=f"{condition_a} - {condition_b}", condition_a=condition_a, condition_b=condition_b)
    estimate = float(d.mean()) if d.size else None
    df, se, why = _standard_error(d, definition=definition, anova=anova)
    if se is None:
        return dict(row, status=_not_computed(why), flag=flag)
    t = estimate / se
    p = float(2.0 * stats.t.sf(abs(t), df))
    return dict(
        row,
        status=COMPUTED,
        flag=flag,
        estimate=estimate,
        se=se,
        df=int(df),
        t=t,
        p=p,
        significant=bool(p < alpha),
        mark=significance_mark(p),
    )


def _add_adjusted_p(rows):
    """Set ``p_holm`` and ``p_bonferroni`` over the family of computed rows, in place."""
    done = [r for r in rows if r["status"] == COMPUTED]
    if done:
        ps = np.array([r["p"] for r in done])
        for r, holm, bonf in zip(done, _holm(ps), np.minimum(ps * len(ps), 1.0)):
            r["p_holm"], r["p_bonferroni"] = float(holm), float(bonf)
