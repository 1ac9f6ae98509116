"""Statistics for one within-subject factor: Shapiro-Wilk, repeated-measures ANOVA, Fisher LSD.

This is the statistics stage of the knee-brace comparison (dissertation §5.4.2 and
§5.5): each condition is checked for normality with the Shapiro-Wilk test, the effect
of the condition (brace) is tested with a one-way repeated-measures ANOVA, and pairs
of conditions are compared with Fisher's least significant difference (LSD).

The input is any long-format table with one row per subject and condition.
:func:`prepare_repeated_measures` validates it once and fixes the set of subjects
(complete cases); every later function uses exactly that set.  The numbers agree
with R 4.2.2 (``afex``, ``car``, ``emmeans``, ``shapiro.test``, ``t.test``) to
1e-6 relative (Shapiro-Wilk to about 3e-9, the difference between the two
implementations of Royston's algorithm).

A result that cannot be computed (too few subjects, constant data, zero error
variance) carries ``status = "not computed: <reason>"`` and ``None`` in place of
every number, so that nothing that looks like a real value reaches a table.
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = [
    "COMPUTED",
    "CORRECTIONS",
    "LSD_DEFINITIONS",
    "Descriptive",
    "LsdContrast",
    "LsdResult",
    "RepeatedMeasures",
    "RmAnovaResult",
    "ShapiroResult",
    "SphericityResult",
    "StatsReport",
    "StatsSettings",
    "analyze_repeated_measures",
    "describe_conditions",
    "lsd_posthoc",
    "methods_paragraph",
    "prepare_repeated_measures",
    "rm_anova",
    "shapiro_wilk",
    "shapiro_wilk_differences",
    "significance_mark",
    "summary_dict",
    "summary_tables",
]

#: ``status`` of every result that holds real numbers.
COMPUTED = "computed"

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


# --------------------------------------------------------------------------- preparation


@dataclass(frozen=True, eq=False)
class RepeatedMeasures:
    """A validated, complete, balanced subject × condition table.

    Attributes
    ----------
    values : pandas.DataFrame, shape (n_subjects, n_conditions)
        The dependent variable, float, in the units of the input column.  Index: the
        subjects used (as strings), columns: the conditions (as strings) in analysis order.
    subject, within, dv : str
        Names of the subject, condition and dependent-variable columns of the input.
    dropped : dict of str to str
        Subjects left out listwise, each with the reason (which cells were missing).
    source : str
        Where the table came from (a file name), used in messages.
    """

    values: pd.DataFrame
    subject: str
    within: str
    dv: str
    dropped: dict[str, str] = field(default_factory=dict)
    source: str = "table"

    @property
    def conditions(self) -> tuple[str, ...]:
        """Condition labels in analysis order."""
        return tuple(self.values.columns)

    @property
    def subjects(self) -> tuple[str, ...]:
        """Subjects used in every test."""
        return tuple(self.values.index)

    @property
    def n_subjects(self) -> int:
        """Number of subjects used."""
        return len(self.values.index)


def _format_cells(pairs, limit=8):
    text = ", ".join(f"{s}/{c}" for s, c in pairs[:limit])
    return text + (f" and {len(pairs) - limit} more" if len(pairs) > limit else "")


def prepare_repeated_measures(table, *, subject, within, dv, conditions=None, source="table"):
    """Validate a long table and return the complete-case subject × condition values.

    Parameters
    ----------
    table : pandas.DataFrame
        Long format: one row per subject and condition.  Other columns are ignored.
    subject, within, dv : str
        Column names of the subject identifier, the within-subject condition and the
        dependent variable (numeric, any unit; the unit is carried through unchanged).
    conditions : sequence of str, optional
        Conditions to analyse, in this order.  Rows of other conditions are ignored.
        Default: every condition, in order of first appearance.
    source : str, optional
        Name of the table's file, used in error and warning messages.

    Returns
    -------
    RepeatedMeasures
        Values of the subjects with every cell present and finite, and the subjects
        dropped listwise with the reason.

    Raises
    ------
    GaitDataError
        If a column is missing, a key is empty, the dependent variable is not numeric or
        infinite, a subject has more than one row for a condition, a requested condition
        is absent, or fewer than two conditions remain.

    Warns
    -----
    GaitDataWarning
        When subjects are dropped listwise; the message names them.

    Notes
    -----
    Listwise deletion keeps one subject set for Shapiro-Wilk, the ANOVA and the
    post-hoc tests, as a repeated-measures ANOVA needs every subject in every condition.
    """
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"table must be a pandas DataFrame, not {type(table).__name__}")
    names = {"subject": subject, "within": within, "dv": dv}
    if len(set(names.values())) < 3:
        raise GaitDataError(f"{source}: the subject, within and dv columns must differ; got {names}.")
    missing = [col for col in names.values() if col not in table.columns]
    if missing:
        raise GaitDataError(
            f"{source}: no column {missing}. Expected subject={subject!r}, within={within!r} "
            f"and dv={dv!r}; found {list(map(str, table.columns))}. "
            "Pass the right names with --subject/--within/--dv."
        )
    if table.empty:
        raise GaitDataError(f"{source}: the table has no rows; expected one row per subject and condition.")
    for role in ("subject", "within"):
        empty = table[names[role]].isna()
        if empty.any():
            rows = [int(i) for i in np.flatnonzero(empty.to_numpy())[:8]]
            raise GaitDataError(
                f"{source}: column {names[role]!r} is empty in data row(s) {rows} (0-based); "
                "every row needs a subject and a condition."
            )
    long = pd.DataFrame(
        {
            "subject": table[subject].astype(str).to_numpy(),
            "condition": table[within].astype(str).to_numpy(),
            "raw": table[dv].to_numpy(),
        }
    )
    long["value"] = pd.to_numeric(long["raw"], errors="coerce").astype(float)
    not_numeric = long["value"].isna() & long["raw"].notna()
    if not_numeric.any():
        bad = long[not_numeric]
        shown = ", ".join(
            f"{s}/{c}: {r!r}" for s, c, r in bad[["subject", "condition", "raw"]].to_numpy()[:5]
        )
        raise GaitDataError(
            f"{source}: column {dv!r} must be numeric; found {shown}. "
            "Leave a missing value empty (NaN) instead."
        )
    infinite = np.isinf(long["value"].to_numpy())
    if infinite.any():
        cells = list(map(tuple, long.loc[infinite, ["subject", "condition"]].to_numpy()))
        raise GaitDataError(f"{source}: column {dv!r} is infinite for {_format_cells(cells)}.")

    present = list(pd.unique(long["condition"]))
    subjects = list(
        pd.unique(long["subject"])
    )  # before filtering: a subject lacking all requested cells is dropped
    if conditions is None:
        levels = present
    else:
        levels = [str(c) for c in conditions]
        absent = [c for c in levels if c not in present]
        if absent:
            raise GaitDataError(
                f"{source}: condition(s) {absent} not found in column {within!r}; found {present}."
            )
        if len(set(levels)) != len(levels):
            raise GaitDataError(f"{source}: conditions {levels} list a condition twice.")
        long = long[long["condition"].isin(levels)]
    if len(levels) < 2:
        raise GaitDataError(
            f"{source}: column {within!r} has {len(levels)} condition(s) {levels}; "
            "a repeated-measures comparison needs at least 2."
        )

    counts = long.groupby(["subject", "condition"], sort=False).size()
    repeated = counts[counts > 1]
    if not repeated.empty:
        cells = [f"{s}/{c} ({n} rows)" for (s, c), n in repeated.items()]
        raise GaitDataError(
            f"{source}: {len(cells)} subject × condition cell(s) have more than one row: "
            f"{', '.join(cells[:8])}{' ...' if len(cells) > 8 else ''}. Expected one row per "
            f"{subject!r} and {within!r}; average repeated trials before the statistics."
        )

    wide = long.pivot(index="subject", columns="condition", values="value")
    wide = wide.reindex(index=subjects, columns=levels)
    has_row = long.assign(one=1).pivot(index="subject", columns="condition", values="one")
    has_row = has_row.reindex(index=subjects, columns=levels).notna()

    dropped = {}
    for subj in subjects:
        no_row = [c for c in levels if not has_row.at[subj, c]]
        nan_value = [c for c in levels if has_row.at[subj, c] and np.isnan(wide.at[subj, c])]
        reasons = []
        if no_row:
            reasons.append(f"no row for condition(s) {', '.join(no_row)}")
        if nan_value:
            reasons.append(f"{dv} is missing (NaN) for condition(s) {', '.join(nan_value)}")
        if reasons:
            dropped[subj] = "; ".join(reasons)
    if dropped:
        warnings.warn(
            f"{source}: dropped {len(dropped)} subject(s) listwise for missing cells: "
            + "; ".join(f"{s} ({r})" for s, r in dropped.items()),
            GaitDataWarning,
            stacklevel=2,
        )
    values = wide.drop(index=list(dropped)).astype(float)
    values.index.name = subject
    values.columns.name = within
    return RepeatedMeasures(
        values=values, subject=subject, within=within, dv=dv, dropped=dropped, source=source
    )


def _check_alpha(alpha):
    if not 0.0 < float(alpha) < 1.0:
        raise ValueError(f"alpha must lie strictly between 0 and 1; got {alpha!r}")
    return float(alpha)


def _check_data(data):
    if not isinstance(data, RepeatedMeasures):
        raise TypeError(
            "expected the RepeatedMeasures returned by prepare_repeated_measures, "
            f"not {type(data).__name__}"
        )


# --------------------------------------------------------------------------- descriptives


@dataclass(frozen=True)
class Descriptive:
    """Mean and sample standard deviation (ddof = 1) of one condition, in the dv's unit."""

    condition: str
    n: int
    mean: float | None
    sd: float | None


def describe_conditions(data):
    """Return the mean and standard deviation of each condition over the subjects used.

    Parameters
    ----------
    data : RepeatedMeasures
        From :func:`prepare_repeated_measures`.

    Returns
    -------
    tuple of Descriptive
        One per condition, in analysis order.  ``sd`` is ``None`` for fewer than two
        subjects and ``mean`` for none.
    """
    _check_data(data)
    n = data.n_subjects
    out = []
    for cond in data.conditions:
        x = data.values[cond].to_numpy()
        out.append(
            Descriptive(
                condition=cond,
                n=n,
                mean=float(np.mean(x)) if n >= 1 else None,
                sd=float(np.std(x, ddof=1)) if n >= 2 else None,
            )
        )
    return tuple(out)


# --------------------------------------------------------------------------- Shapiro-Wilk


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


def _pairs(conditions):
    return list(itertools.combinations(conditions, 2))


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


# --------------------------------------------------------------------------- RM-ANOVA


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
        if correction not in CORRECTIONS:
            raise ValueError(f"correction must be one of {list(CORRECTIONS)}; got {correction!r}")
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

    grand = x.mean()
    ss_total = float(((x - grand) ** 2).sum())
    ss_effect = float(n * ((x.mean(axis=0) - grand) ** 2).sum())
    ss_subject = float(k * ((x.mean(axis=1) - grand) ** 2).sum())
    resid = x - x.mean(axis=0, keepdims=True) - x.mean(axis=1, keepdims=True) + grand
    ss_error = float((resid**2).sum())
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
    f_own = (ss_effect / df1) / ms_error

    from statsmodels.stats.anova import AnovaRM

    long = data.values.reset_index(names="subject").melt(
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


# --------------------------------------------------------------------------- Fisher LSD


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
    if p < 0.005:
        return "**"
    if p < 0.05:
        return "*"
    return ""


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
    from scipy import stats

    _check_data(data)
    alpha = _check_alpha(alpha)
    if definition not in LSD_DEFINITIONS:
        raise ValueError(f"definition must be one of {list(LSD_DEFINITIONS)}; got {definition!r}")
    if anova is None:
        anova = rm_anova(data)
    omnibus_p = anova.omnibus_p(correction)
    protected = omnibus_p is not None and omnibus_p < alpha
    if anova.status != COMPUTED:
        flag = f"unprotected: omnibus test {anova.status}"
    elif omnibus_p is None:
        flag = f"unprotected: {CORRECTIONS[correction]} could not be computed"
    elif not protected:
        flag = f"unprotected: omnibus p = {omnibus_p:.3g} >= alpha = {alpha:g}"
    else:
        flag = ""

    v = data.values
    n = data.n_subjects
    rows = []
    for a, b in _pairs(data.conditions):
        label = f"{a} - {b}"
        d = (v[a] - v[b]).to_numpy()
        estimate = float(d.mean()) if n else None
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
        if se is None:
            rows.append(
                dict(contrast=label, condition_a=a, condition_b=b, status=_not_computed(why), flag=flag)
            )
            continue
        t = estimate / se
        p = float(2.0 * stats.t.sf(abs(t), df))
        rows.append(
            dict(
                contrast=label,
                condition_a=a,
                condition_b=b,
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
        )
    done = [r for r in rows if r["status"] == COMPUTED]
    if done:
        ps = np.array([r["p"] for r in done])
        for r, holm, bonf in zip(done, _holm(ps), np.minimum(ps * len(ps), 1.0)):
            r["p_holm"], r["p_bonferroni"] = float(holm), float(bonf)
    return LsdResult(
        definition=definition,
        description=LSD_DEFINITIONS[definition],
        alpha=alpha,
        correction=correction,
        omnibus_p=omnibus_p,
        protected=protected,
        contrasts=tuple(LsdContrast(**r) for r in rows),
    )


# --------------------------------------------------------------------------- report


@dataclass(frozen=True)
class StatsSettings:
    """Choices of the statistics stage (``stats:`` in ``config/config.yaml``).

    Attributes
    ----------
    alpha : float
        Significance level of every test.
    lsd : {"paired", "pooled"}
        Fisher LSD definition, see :data:`LSD_DEFINITIONS`.
    correction : {"none", "greenhouse-geisser", "huynh-feldt"}
        Which omnibus p is used for the protected LSD and named in the methods text.
        ``"none"`` reproduces the dissertation (statsmodels' uncorrected p); every
        correction is reported whatever is chosen.
    """

    alpha: float = 0.05
    lsd: str = "paired"
    correction: str = "none"

    def __post_init__(self):
        _check_alpha(self.alpha)
        if self.lsd not in LSD_DEFINITIONS:
            raise ValueError(f"lsd must be one of {list(LSD_DEFINITIONS)}; got {self.lsd!r}")
        if self.correction not in CORRECTIONS:
            raise ValueError(f"correction must be one of {list(CORRECTIONS)}; got {self.correction!r}")


@dataclass(frozen=True, eq=False)
class StatsReport:
    """Everything the statistics stage found for one dependent variable."""

    data: RepeatedMeasures
    settings: StatsSettings
    descriptives: tuple[Descriptive, ...]
    shapiro: tuple[ShapiroResult, ...]
    shapiro_differences: tuple[ShapiroResult, ...]
    anova: RmAnovaResult
    posthoc: LsdResult


def _settings(settings):
    if isinstance(settings, StatsSettings):
        return settings
    if isinstance(settings, Mapping):
        return StatsSettings(**settings)
    raise TypeError(f"settings must be a StatsSettings or a mapping, not {type(settings).__name__}")


def analyze_repeated_measures(table, *, subject, within, dv, settings=None, conditions=None, source="table"):
    """Validate a long table and run every test of the statistics stage on it.

    Parameters
    ----------
    table : pandas.DataFrame
        Long format, one row per subject and condition.
    subject, within, dv : str
        Column names, as in :func:`prepare_repeated_measures`.
    settings : StatsSettings or mapping, optional
        alpha, LSD definition and correction; default ``StatsSettings()``.
    conditions : sequence of str, optional
        Conditions to analyse, in order (default: all, in order of first appearance).
    source : str, optional
        Name of the table's file, for messages.

    Returns
    -------
    StatsReport
        Descriptives, Shapiro-Wilk per condition and per paired difference, the ANOVA
        with sphericity and the LSD, all on the same complete-case subjects.
    """
    settings = _settings(StatsSettings() if settings is None else settings)
    data = prepare_repeated_measures(
        table, subject=subject, within=within, dv=dv, conditions=conditions, source=source
    )
    anova = rm_anova(data)
    return StatsReport(
        data=data,
        settings=settings,
        descriptives=describe_conditions(data),
        shapiro=shapiro_wilk(data, alpha=settings.alpha),
        shapiro_differences=shapiro_wilk_differences(data, alpha=settings.alpha),
        anova=anova,
        posthoc=lsd_posthoc(
            data, definition=settings.lsd, alpha=settings.alpha, anova=anova, correction=settings.correction
        ),
    )


def _native(value):
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _anova_row(report):
    anova, data = report.anova, report.data
    row = {"within": data.within, "dv": data.dv}
    row.update({k: v for k, v in asdict(anova).items() if k != "sphericity"})
    sph = anova.sphericity
    if sph is None:
        why = _not_computed("the ANOVA was not computed")
        sph = SphericityResult(status=why, mauchly_status=why, hf_status=why)
    row.update({f"sphericity_{k}" if k == "status" else k: v for k, v in asdict(sph).items()})
    row["correction"] = report.settings.correction
    row["omnibus_p"] = anova.omnibus_p(report.settings.correction)
    row["mark"] = significance_mark(row["omnibus_p"])
    return row


def summary_tables(report):
    """Return the report as tidy tables, ready for ``DataFrame.to_csv``.

    Parameters
    ----------
    report : StatsReport
        From :func:`analyze_repeated_measures`.

    Returns
    -------
    dict of str to pandas.DataFrame
        ``"subjects"`` (subject, used, reason), ``"descriptives"`` (condition, n, mean,
        sd), ``"shapiro"`` and ``"shapiro_differences"`` (label, n, w, p, normal, alpha,
        status), ``"anova"`` (one row: F, dfs, p, sums of squares, effect sizes,
        sphericity, the omnibus p of the chosen correction and its mark) and
        ``"posthoc"`` (one row per contrast, with the definition and its description).
        Numbers that were not computed are empty (``None``).
    """
    data = report.data
    subjects = [{"subject": s, "used": True, "reason": ""} for s in data.subjects]
    subjects += [{"subject": s, "used": False, "reason": r} for s, r in data.dropped.items()]
    ph = report.posthoc
    posthoc = [
        {
            "definition": ph.definition,
            **asdict(c),
            "protected": ph.protected,
            "alpha": ph.alpha,
            "description": ph.description,
        }
        for c in ph.contrasts
    ]
    tables = {
        "subjects": pd.DataFrame(subjects, columns=["subject", "used", "reason"]),
        "descriptives": pd.DataFrame([asdict(d) for d in report.descriptives]),
        "shapiro": pd.DataFrame([asdict(s) for s in report.shapiro]),
        "shapiro_differences": pd.DataFrame([asdict(s) for s in report.shapiro_differences]),
        "anova": pd.DataFrame([_anova_row(report)]),
        "posthoc": pd.DataFrame(posthoc),
    }
    return {name: t.astype(object).where(t.notna(), None) for name, t in tables.items()}


def summary_dict(report):
    """Return the report as plain Python objects, ready for ``json.dump(..., allow_nan=False)``.

    Parameters
    ----------
    report : StatsReport
        From :func:`analyze_repeated_measures`.

    Returns
    -------
    dict
        ``source``, ``subject``/``within``/``dv`` column names, ``conditions``,
        ``subjects_used``, ``subjects_dropped`` (subject to reason), ``settings``,
        ``methods`` (the text of :func:`methods_paragraph`) and one list of row dicts per
        table of :func:`summary_tables` (``anova`` is a single dict).
    """
    data = report.data

    def rows(items):
        return [{k: _native(v) for k, v in asdict(item).items()} for item in items]

    ph = report.posthoc
    return {
        "source": data.source,
        "subject": data.subject,
        "within": data.within,
        "dv": data.dv,
        "conditions": list(data.conditions),
        "subjects_used": list(data.subjects),
        "subjects_dropped": dict(data.dropped),
        "settings": asdict(report.settings),
        "methods": methods_paragraph(report.settings),
        "descriptives": rows(report.descriptives),
        "shapiro": rows(report.shapiro),
        "shapiro_differences": rows(report.shapiro_differences),
        "anova": {k: _native(v) for k, v in _anova_row(report).items()},
        "posthoc": {
            "definition": ph.definition,
            "description": ph.description,
            "alpha": ph.alpha,
            "correction": ph.correction,
            "omnibus_p": _native(ph.omnibus_p),
            "protected": ph.protected,
            "contrasts": rows(ph.contrasts),
        },
    }


def methods_paragraph(settings):
    """Write a short methods paragraph from the settings actually used.

    Parameters
    ----------
    settings : StatsSettings or mapping
        alpha, LSD definition and correction (e.g. ``config["stats"]``).

    Returns
    -------
    str
        One paragraph naming the tests, the alpha, the sphericity statistics reported,
        which omnibus p protects the post-hoc tests and the LSD definition.
    """
    s = _settings(settings)
    lsd = {
        "paired": "unadjusted two-sided paired t-tests on each pair of conditions (df = n - 1)",
        "pooled": "unadjusted two-sided t-tests of each difference of condition means against "
        "the pooled ANOVA error, t = d / sqrt(2 MSE / n), with the ANOVA error degrees of freedom",
    }[s.lsd]
    return (
        f"Subjects without a value in every condition were excluded listwise, so that all "
        f"tests used the same subjects. Each condition was tested for normality with the "
        f"Shapiro-Wilk test. The effect of condition was tested with a one-way "
        f"repeated-measures ANOVA; Mauchly's test of sphericity and the Greenhouse-Geisser "
        f"and Huynh-Feldt epsilons (the latter capped at 1) are reported, and "
        f"{CORRECTIONS[s.correction]} was taken as the omnibus test. Pairs of conditions "
        f"were compared with Fisher's least significant difference, computed as {lsd}, and "
        f"interpreted only when the omnibus test was significant. The significance level "
        f"was alpha = {s.alpha:g} throughout; effect sizes are partial and generalised eta "
        f"squared. Computed with gaitstats (SciPy and statsmodels)."
    )
