"""One-way repeated-measures ANOVA, Mauchly's test and the Greenhouse-Geisser and Huynh-Feldt epsilons."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gaitstats.stats._common import (
    _CROSS_CHECK_RTOL,
    _MIN_SUBJECTS,
    _ZERO_ERROR_RTOL,
    COMPUTED,
    _all_equal,
    _check_correction,
    _not_computed,
)
from gaitstats.stats.design import _check_data

__all__ = ["RmAnovaResult", "SphericityResult", "rm_anova"]


@dataclass(frozen=True)
class SphericityResult:
    """Mauchly's test and the Greenhouse-Geisser and Huynh-Feldt corrections.

    ``status`` is :data:`COMPUTED`, ``"not applicable: ..."`` (two conditions: a single
    difference score, sphericity holds trivially and no correction applies) or
    ``"not computed: ..."``.  ``mauchly_status`` and ``hf_status`` say separately
    whether Mauchly's test (it needs at least as many subjects as conditions) and the
    Huynh-Feldt epsilon (it needs n - 1 > (k - 1) * GG epsilon) could be computed; the
    fields of a part not computed are ``None``.
    ``hf_epsilon`` is the Huynh-Feldt epsilon capped at 1 (as afex uses it for
    ``p_hf``); ``hf_epsilon_uncapped`` is the raw estimate (as car prints it).
    """

    status: str
    mauchly_status: str
    hf_status: str
    mauchly_w: float | None = None
    mauchly_chi2: float | None = None
    mauchly_df: int | None = None
    mauchly_p: float | None = None
    gg_epsilon: float | None = None
    gg_df1: float | None = None
    gg_df2: float | None = None
    p_gg: float | None = None
    hf_epsilon_uncapped: float | None = None
    hf_epsilon: float | None = None
    hf_df1: float | None = None
    hf_df2: float | None = None
    p_hf: float | None = None


@dataclass(frozen=True)
class RmAnovaResult:
    """One-way repeated-measures ANOVA of one within-subject factor.

    Sums of squares are in the dv's unit squared.  When ``status`` is not
    :data:`COMPUTED` every number except the counts is ``None``.
    """

    n_subjects: int
    n_conditions: int
    status: str
    f: float | None = None
    df1: int | None = None
    df2: int | None = None
    p: float | None = None
    ss_effect: float | None = None
    ss_subject: float | None = None
    ss_error: float | None = None
    ss_total: float | None = None
    ms_error: float | None = None
    partial_eta_sq: float | None = None
    generalized_eta_sq: float | None = None
    sphericity: SphericityResult | None = None

    def omnibus_p(self, correction="none"):
        """Return the p-value of the chosen correction (a key of :data:`CORRECTIONS`), or None."""
        _check_correction(correction)
        if self.status != COMPUTED:
            return None
        if correction == "none" or self.sphericity.status != COMPUTED:
            return self.p  # two conditions: epsilon = 1, the uncorrected p is exact
        return self.sphericity.p_gg if correction == "greenhouse-geisser" else self.sphericity.p_hf


def _helmert(k):
    """Orthonormal contrasts, shape (k, k - 1): columns sum to zero, unit length, orthogonal."""
    c = np.zeros((k, k - 1))
    for j in range(1, k):
        c[:j, j - 1] = 1.0
        c[j, j - 1] = -float(j)
        c[:, j - 1] /= math.sqrt(j * (j + 1))
    return c


def _mauchly(cov, *, n_subjects):
    """Mauchly's W, its chi-square and p for the covariance of k - 1 orthonormal differences."""
    from scipy import stats

    q = cov.shape[0]
    k = q + 1
    nu = n_subjects - 1  # residual df of the multivariate model
    rho = 1.0 - (2 * q * q + q + 2) / (6.0 * q * nu) if nu > 0 else 0.0
    w = float(np.linalg.det(cov) / (np.trace(cov) / q) ** q) if nu >= q else 0.0
    if nu < q or rho <= 0.0 or w <= 0.0:
        return {
            "status": _not_computed(
                f"{n_subjects} subjects for {k} conditions; the covariance of the differences "
                f"is singular (Mauchly's test needs at least {k} subjects and no collinear differences)"
            )
        }
    chi2 = -nu * rho * math.log(w)
    dof = q * (q + 1) // 2 - 1
    # Second-order term of the chi-square expansion.  R's car/afex write the cubic as
    # 2q^3 + 6q^2 + 3k + 2 (k = number of conditions) where Anderson's expansion has 3q;
    # we follow car so that p matches R.  The term vanishes for 3 conditions (q = 2).
    omega2 = (q + 2) * (q - 1) * (q - 2) * (2 * q**3 + 6 * q**2 + 3 * k + 2) / (288.0 * (nu * q * rho) ** 2)
    p1, p2 = stats.chi2.sf(chi2, dof), stats.chi2.sf(chi2, dof + 4)
    return {
        "status": COMPUTED,
        "mauchly_w": w,
        "mauchly_chi2": chi2,
        "mauchly_df": dof,
        "mauchly_p": float(p1 + omega2 * (p2 - p1)),
    }


def _sphericity(x, *, f, df1, df2):
    from scipy import stats

    n, k = x.shape
    q = k - 1
    if k == 2:
        return SphericityResult(
            status="not applicable: with 2 conditions there is one difference score, so "
            "sphericity holds trivially (epsilon = 1) and the uncorrected p is exact",
            mauchly_status="not applicable: 2 conditions",
            hf_status="not applicable: 2 conditions",
        )
    cov = np.cov(x @ _helmert(k), rowvar=False)  # covariance of orthonormal differences
    trace = float(np.trace(cov))
    gg = trace**2 / (q * float(np.trace(cov @ cov)))
    # Huynh & Feldt (1976) with Lecoutre's (1991) correction; with no between-subject
    # groups both read (n q eps - 2) / (q (n - 1 - q eps)), as in car and afex.
    hf_den = q * (n - 1 - q * gg)
    hf = (n * q * gg - 2.0) / hf_den if hf_den > 0 else None
    hf_used = min(1.0, hf) if hf is not None else None

    mauchly = _mauchly(cov, n_subjects=n)
    mauchly_status = mauchly.pop("status")
    hf_part = {}
    if hf is None:
        hf_status = _not_computed(
            f"Huynh-Feldt epsilon is undefined for {n} subjects and {k} conditions "
            "(n - 1 <= (k - 1) * Greenhouse-Geisser epsilon)"
        )
    else:
        hf_status = COMPUTED
        hf_part = dict(
            hf_epsilon_uncapped=hf,
            hf_epsilon=hf_used,
            hf_df1=hf_used * df1,
            hf_df2=hf_used * df2,
            p_hf=float(stats.f.sf(f, hf_used * df1, hf_used * df2)),
        )
    return SphericityResult(
        status=COMPUTED,
        mauchly_status=mauchly_status,
        hf_status=hf_status,
        gg_epsilon=gg,
        gg_df1=gg * df1,
        gg_df2=gg * df2,
        p_gg=float(stats.f.sf(f, gg * df1, gg * df2)),
        **mauchly,
        **hf_part,
    )


def rm_anova(data):
    """Run a one-way repeated-measures ANOVA of the condition on the dependent variable.

    Parameters
    ----------
    data : RepeatedMeasures
        From :func:`prepare_repeated_measures`; balanced by construction.

    Returns
    -------
    RmAnovaResult
        F, df1 = k - 1, df2 = (n - 1)(k - 1), p, the sums of squares (effect, subject,
        error, total), MSE, partial eta² = SS_effect / (SS_effect + SS_error),
        generalised eta² = SS_effect / (SS_effect + SS_subject + SS_error) (afex's
        ``ges`` for a design with one within factor and no between factor) and the
        sphericity results.  "Not computed" for fewer than 3 subjects, constant data or
        zero error variance (where statsmodels returns a meaningless F).

    Raises
    ------
    RuntimeError
        If statsmodels' F disagrees with the sums of squares computed here.

    Notes
    -----
    Dissertation §5.4.2: one-way repeated-measures ANOVA (statsmodels ``AnovaRM``) at
    alpha = 0.05.  F, the dfs and p come from ``AnovaRM``; the sums of squares, effect
    sizes, Mauchly's test (Mauchly 1940), the Greenhouse-Geisser (1959) and Huynh-Feldt
    (1976; Lecoutre 1991) epsilons are computed here, on orthonormal (Helmert)
    contrasts, as R's ``car::Anova`` / ``afex`` do.  Mauchly's p uses the chi-square
    approximation with its second-order term written as in car (see ``_mauchly``); for
    three conditions that term is zero.  The Huynh-Feldt epsilon is reported uncapped
    and, capped at 1, used for ``p_hf`` (as afex does).
    """
    _check_data(data)
    x = data.values.to_numpy()
    n, k = x.shape
    if n < _MIN_SUBJECTS:
        return RmAnovaResult(n, k, _not_computed(f"{n} subject(s); the ANOVA needs at least {_MIN_SUBJECTS}"))
    if _all_equal(x):
        return RmAnovaResult(n, k, _not_computed(f"all values are equal ({x.flat[0]:g})"))
    ss_effect, ss_subject, ss_error, ss_total = _sums_of_squares(x)
    if ss_error <= _ZERO_ERROR_RTOL * ss_total:
        return RmAnovaResult(
            n,
            k,
            _not_computed(
                "zero error variance (every subject differs between conditions by the same "
                "amounts), so F is unbounded"
            ),
        )
    df1, df2 = k - 1, (n - 1) * (k - 1)
    ms_error = ss_error / df2
    f, p = _statsmodels_f_and_p(data.values, f_own=(ss_effect / df1) / ms_error, df1=df1, df2=df2)
    return RmAnovaResult(
        n_subjects=n,
        n_conditions=k,
        status=COMPUTED,
        f=f,
        df1=df1,
        df2=df2,
        p=p,
        ss_effect=ss_effect,
        ss_subject=ss_subject,
        ss_error=ss_error,
        ss_total=ss_total,
        ms_error=ms_error,
        partial_eta_sq=ss_effect / (ss_effect + ss_error),
        generalized_eta_sq=ss_effect / (ss_effect + ss_subject + ss_error),
        sphericity=_sphericity(x, f=f, df1=df1, df2=df2),
    )


def _sums_of_squares(x):
    """Return SS effect, subject, error and total of an (n_subjects, n_conditions) array."""
    n, k = x.shape
    grand = x.mean()
    ss_total = float(((x - grand) ** 2).sum())
    ss_effect = float(n * ((x.mean(axis=0) - grand) ** 2).sum())
    ss_subject = float(k * ((x.mean(axis=1) - grand) ** 2).sum())
    resid = x - x.mean(axis=0, keepdims=True) - x.mean(axis=1, keepdims=True) + grand
    ss_error = float((resid**2).sum())
    return ss_effect, ss_subject, ss_error, ss_total


def _statsmodels_f_and_p(values, *, f_own, df1, df2):
    """Return F and p of statsmodels' ``AnovaRM``; raise if its F or dfs disagree with ours."""
    from statsmodels.stats.anova import AnovaRM

    long = values.reset_index(names="subject").melt(
        id_vars="subject", var_name="condition", value_name="value"
    )
    row = AnovaRM(long, "value", "subject", within=["condition"]).fit().anova_table.iloc[0]
    f, p = float(row["F Value"]), float(row["Pr > F"])
    if not (
        math.isclose(f, f_own, rel_tol=_CROSS_CHECK_RTOL) and row["Num DF"] == df1 and row["Den DF"] == df2
    ):
        raise RuntimeError(
            f"statsmodels AnovaRM gives F({row['Num DF']}, {row['Den DF']}) = {f!r}; the sums of "
            f"squares give F({df1}, {df2}) = {f_own!r}. Please report this with the data."
        )
    return f, p
