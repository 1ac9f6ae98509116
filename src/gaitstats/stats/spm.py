"""Statistical parametric mapping (SPM) of gait-cycle curves with spm1d: where in the cycle conditions differ.

The peak tests of :mod:`gaitstats.stats` compare one number per curve.  SPM tests the whole
curve, node by node, and controls the family-wise error over the cycle (Pataky 2010, 2012;
Pataky, Vanrenterghem & Robinson 2015): the test statistic is computed at every node of the
0-100 % cycle (SPM{t} or SPM{F}), its critical threshold is the height that a smooth Gaussian
field of the estimated smoothness exceeds anywhere with probability ``alpha`` (random field
theory, parametric) or that the maximum over the cycle of the permuted statistic exceeds in a
fraction ``alpha`` of the permutations (nonparametric; Nichols & Holmes 2002), and each
supra-threshold cluster gets a p-value.

Designs (:data:`DESIGNS`), each a function here:

* ``paired_t``       two conditions, one curve per subject and condition (subject means);
* ``rm_anova``       three or more conditions, one curve per subject and condition, one-way
                     repeated-measures ANOVA; post-hoc paired t-tests at Šidák's alpha;
* ``two_sample_t``   two conditions of one subject, the cycles as independent observations
                     (a single-subject design: it says nothing about other subjects);
* ``one_way_anova``  three or more conditions of one subject, on cycles; post-hoc two-sample
                     t-tests at Šidák's alpha.

spm1d computes every parametric test (the SPM, its random-field threshold and cluster p) and
the residuals' normality test.  The nonparametric tests are computed here, by one
maximum-statistic permutation test for all four designs (:func:`_permutation_test`), because
spm1d 0.4.55's ``nonparam.anova1rm`` fails on NumPy 2 (its old permuter passes the removed
``interpolation=`` argument to ``numpy.percentile``) and its ``nonparam.anova1`` takes seconds
per test on 80 cycles (too slow for the 1000-study checks of the tests).  spm1d's RM-ANOVA has
no sphericity correction; where Mauchly's test (:func:`gaitstats.stats.rm_anova`) rejects at the
node of the largest F, the rule of :func:`choose_method` takes the permutation test, whose
threshold comes from the data instead of the F distribution that assumes sphericity.

Curves are arrays of shape ``(n_observations, n_nodes)`` in the signal's unit; nodes are
equally spaced in percent of the gait cycle (``cycle_pct``, 0-100 % at 101 points).
"""

from __future__ import annotations

import contextlib
import itertools
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.stats._common import _check_alpha

__all__ = [
    "DESIGNS",
    "METHODS",
    "SpmCluster",
    "SpmResult",
    "SpmSettings",
    "TooFewPermutations",
    "choose_design",
    "choose_method",
    "compare_conditions",
    "methods_paragraph",
    "residual_normality_rejected",
    "sidak_alpha",
    "spm_one_way_anova",
    "spm_paired_t",
    "spm_rm_anova",
    "spm_tables",
    "spm_two_sample_t",
    "worst_node_mauchly_p",
]

#: Design name -> what it tests (the methods text uses these sentences).
DESIGNS = {
    "paired_t": "paired t-test on each subject's mean curve per condition",
    "rm_anova": "one-way repeated-measures ANOVA on each subject's mean curve per condition, "
                "post-hoc paired t-tests at Šidák-corrected alpha",
    "two_sample_t": "two-sample t-test on the cycles of one subject (single-subject design)",
    "one_way_anova": "one-way ANOVA on the cycles of one subject (single-subject design), "
                     "post-hoc two-sample t-tests at Šidák-corrected alpha",
}
#: How the critical threshold is found.
METHODS = ("parametric", "nonparametric")

#: The fewest observations per condition spm1d's normality test (D'Agostino-Pearson K2) accepts.
_MIN_NORMALITY_N = 8


@dataclass(frozen=True)
class SpmCluster:
    """One supra-threshold cluster: where the statistic exceeds the critical threshold.

    ``start_pct`` and ``end_pct`` are where the statistic crosses the threshold, % of the
    gait cycle (linearly interpolated between nodes, as spm1d does); ``peak`` is the
    statistic at the cluster's most extreme node (signed for t); ``p`` the cluster's
    p-value (random field theory for parametric tests; permutation for nonparametric ones).
    """

    start_pct: float
    end_pct: float
    peak: float
    p: float


@dataclass(frozen=True)
class SpmResult:
    """One SPM test of one signal.

    ``statistic`` is ``"t"`` or ``"F"``; ``z`` its value at each node, shape (n_nodes,);
    ``threshold`` the critical value at ``alpha`` (for a two-tailed t, clusters lie above
    ``threshold`` or below ``-threshold``); ``df`` the degrees of freedom (t: one value,
    F: two); ``fwhm_pct`` the estimated smoothness of the residuals, % of the cycle
    (parametric only, else None); ``iterations`` the permutations used (nonparametric).
    """

    design: str
    statistic: str
    method: str
    alpha: float
    z: np.ndarray
    threshold: float
    clusters: tuple[SpmCluster, ...]
    df: tuple[float, ...]
    n_per_condition: tuple[int, ...]
    fwhm_pct: float | None = None
    iterations: int | None = None

    @property
    def significant(self) -> bool:
        """True when any node exceeds the threshold (the null hypothesis is rejected)."""
        return bool(self.clusters)


@dataclass(frozen=True)
class _Settings:
    alpha: float
    method: str
    iterations: int
    seed: int
    node_spacing_pct: float = field(default=1.0)


# ------------------------------------------------------------------------------ checks


def _check_curves(curves, *, label: str) -> np.ndarray:
    y = np.asarray(curves, dtype=float)
    if y.ndim != 2 or y.shape[1] < 2:
        raise GaitDataError(f"{label}: expected curves of shape (n_observations, n_nodes >= 2); found {y.shape}.")
    if y.shape[0] < 2:
        raise GaitDataError(f"{label}: {y.shape[0]} curve(s); a test needs at least 2 per condition.")
    if not np.isfinite(y).all():
        bad = sorted(set(np.argwhere(~np.isfinite(y))[:, 1].tolist()))
        raise GaitDataError(f"{label}: missing or infinite values at nodes {bad[:10]}; "
                            "SPM needs complete curves (drop the cycles with gaps).")
    return y


def _check_method(method: str) -> str:
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}; got {method!r}")
    return method


def _check_not_constant(y: np.ndarray, *, label: str) -> None:
    """Zero variance at every node makes the statistic undefined (spm1d would divide by zero)."""
    if np.all(np.ptp(y, axis=0) == 0.0):
        raise GaitDataError(f"{label}: every curve is the same at every node, so the test statistic is undefined.")


@contextlib.contextmanager
def _spm1d_quiet():
    """spm1d's notices that are not about the data: the single-response RM design (see spm_rm_anova)."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"\s*WARNING:  Only one observation per subject")
        yield


def _import_spm1d():
    try:
        import spm1d
    except ImportError:
        raise GaitDataError("SPM needs spm1d (GPL-3.0), an optional dependency: pip install 'gaitstats[spm]', "
                            "or switch the step off with spm: {enabled: false} in config/config.yaml.") from None
    return spm1d


# ------------------------------------------------------------------------------ rules


def sidak_alpha(alpha: float, n_comparisons: int) -> float:
    """Per-comparison alpha that keeps the family-wise error of ``n_comparisons`` tests at ``alpha``.

    Parameters
    ----------
    alpha : float
        Family-wise significance level, 0 < alpha < 1.
    n_comparisons : int
        Number of post-hoc tests (k (k - 1) / 2 pairs of k conditions), >= 1.

    Returns
    -------
    float
        ``1 - (1 - alpha) ** (1 / n_comparisons)`` (Šidák 1967).

    Examples
    --------
    >>> round(sidak_alpha(0.05, 3), 6)
    0.016952
    """
    alpha = _check_alpha(alpha)
    if int(n_comparisons) < 1:
        raise ValueError(f"n_comparisons must be >= 1; got {n_comparisons!r}")
    return 1.0 - (1.0 - alpha) ** (1.0 / int(n_comparisons))


def choose_design(*, n_subjects: int, n_conditions: int, min_subjects: int) -> str:
    """The design of :data:`DESIGNS` for a study's curves.

    Parameters
    ----------
    n_subjects : int
        Subjects with curves under every condition.
    n_conditions : int
        Conditions compared, >= 2.
    min_subjects : int
        Fewest subjects for a test across subjects (config ``spm.min_subjects``); with fewer,
        each subject is tested on its own cycles.

    Returns
    -------
    str
        ``paired_t`` / ``rm_anova`` across subjects, else ``two_sample_t`` / ``one_way_anova``.
    """
    if n_conditions < 2:
        raise GaitDataError(f"{n_conditions} condition(s); SPM compares at least 2.")
    across = n_subjects >= min_subjects
    if n_conditions == 2:
        return "paired_t" if across else "two_sample_t"
    return "rm_anova" if across else "one_way_anova"


def residual_normality_rejected(design: str, groups: list[np.ndarray], *, alpha: float) -> bool | None:
    """spm1d's D'Agostino-Pearson K2 test of the model residuals, over the whole cycle.

    Parameters
    ----------
    design : str
        A key of :data:`DESIGNS`.
    groups : list of ndarray, each shape (n, n_nodes)
        One array per condition; for the within-subject designs the rows are the same
        subjects in the same order.
    alpha : float
        Significance level.

    Returns
    -------
    bool or None
        True when normality is rejected at any node (SPM{X²} above its threshold); None
        when there are fewer than 8 residuals (the test's minimum).

    Notes
    -----
    Residuals: each curve minus its condition's mean (independent designs), the paired
    differences minus their mean (paired t), or the curves with condition and subject
    means removed (RM-ANOVA), as spm1d's ``normality`` module forms them.
    """
    spm1d = _import_spm1d()
    if design == "paired_t":
        d = groups[0] - groups[1]
        resid = d - d.mean(axis=0)
    elif design == "rm_anova":
        y = np.stack(groups, axis=1)                   # (n_subjects, k, q)
        resid = (y - y.mean(axis=0, keepdims=True) - y.mean(axis=1, keepdims=True)
                 + y.mean(axis=(0, 1), keepdims=True)).reshape(-1, y.shape[2])
    else:
        resid = np.vstack([g - g.mean(axis=0) for g in groups])
    if resid.shape[0] < _MIN_NORMALITY_N:
        return None
    return bool(spm1d.stats.normality.residuals(resid).inference(alpha).h0reject)


def worst_node_mauchly_p(groups: list[np.ndarray]) -> float | None:
    """Mauchly's p at the node where the RM-ANOVA F is largest (None when it cannot be computed).

    Parameters
    ----------
    groups : list of ndarray, each shape (n_subjects, n_nodes)
        One array per condition (k >= 3), rows the same subjects.
    """
    import pandas as pd

    from gaitstats.stats.anova import rm_anova
    from gaitstats.stats.design import prepare_repeated_measures

    y = np.stack(groups, axis=1)                       # (n, k, q)
    node = int(np.argmax(_rm_f(y)))
    n, k = y.shape[:2]
    table = pd.DataFrame({"subject": np.repeat(np.arange(n), k), "condition": np.tile([f"c{i}" for i in range(k)], n),
                          "value": y[:, :, node].ravel()})
    data = prepare_repeated_measures(table, subject="subject", within="condition", dv="value",
                                     source="SPM worst node")
    sph = rm_anova(data).sphericity
    return None if sph is None or sph.mauchly_p is None else float(sph.mauchly_p)


def choose_method(rule: str, *, n_min: int, min_sample: int, normality_rejected: bool | None,
                  mauchly_p: float | None = None, alpha: float = 0.05) -> tuple[str, str]:
    """Parametric or nonparametric inference, by the rule of config ``spm.nonparametric``.

    Parameters
    ----------
    rule : {"auto", "never", "always"}
        ``auto``: nonparametric when the smallest condition has fewer than ``min_sample``
        observations, when the residuals fail the normality test, or (RM-ANOVA) when
        Mauchly's test rejects sphericity at the node of the largest F; else parametric.
    n_min : int
        Observations (subjects or cycles) of the smallest condition.
    min_sample : int
        Config ``spm.min_sample``.
    normality_rejected : bool or None
        From :func:`residual_normality_rejected` (None: not testable, counts as small).
    mauchly_p : float, optional
        From :func:`worst_node_mauchly_p` (RM-ANOVA only).
    alpha : float
        Level of the normality and sphericity tests.

    Returns
    -------
    (str, str)
        The method (:data:`METHODS`) and the reason, for the tables and the report.
    """
    if rule == "never":
        return "parametric", "config spm.nonparametric: never"
    if rule == "always":
        return "nonparametric", "config spm.nonparametric: always"
    if rule != "auto":
        raise ValueError(f"rule must be auto, never or always; got {rule!r}")
    if n_min < min_sample:
        return "nonparametric", f"{n_min} observations per condition < spm.min_sample = {min_sample}"
    if normality_rejected is None:
        return "nonparametric", f"fewer than {_MIN_NORMALITY_N} residuals: normality cannot be tested"
    if normality_rejected:
        return "nonparametric", f"residuals not normal (spm1d D'Agostino-Pearson K2, alpha = {alpha:g})"
    if mauchly_p is not None and mauchly_p < alpha:
        return "nonparametric", f"Mauchly's test rejects sphericity at the node of largest F (p = {mauchly_p:.3g})"
    return "parametric", "normal residuals" + (", sphericity not rejected" if mauchly_p is not None else "")


# ------------------------------------------------------------------------------ tests


def _clusters(z: np.ndarray, spm_clusters, *, two_tailed: bool, spacing_pct: float, origin_pct: float):
    out = []
    for c in spm_clusters:
        x0, x1 = (float(v) for v in c.endpoints)
        nodes = np.arange(math.ceil(x0), math.floor(x1) + 1)
        nodes = nodes[(nodes >= 0) & (nodes < z.size)]
        sign = c.csign if two_tailed else 1
        peak = float(z[nodes][np.argmax(sign * z[nodes])]) if nodes.size else float(c.threshold)
        out.append(SpmCluster(origin_pct + spacing_pct * x0, origin_pct + spacing_pct * x1, peak, float(c.P)))
    return tuple(sorted(out, key=lambda c: c.start_pct))


class TooFewPermutations(GaitDataError):
    """A permutation test cannot reach its alpha: fewer distinct permutations than 1 / alpha."""


def _iterations(n_total: float, wanted: int, alpha: float, *, label: str) -> int:
    """Permutations to draw: all of them when there are no more than wanted (spm1d's -1)."""
    if n_total < 1.0 / alpha:
        raise TooFewPermutations(f"{label}: only {int(n_total)} distinct permutations; a permutation test at "
                            f"alpha = {alpha:g} needs at least {math.ceil(1 / alpha)} (more observations).")
    return -1 if n_total <= wanted else int(wanted)


def _df(design: str, n) -> tuple[float, ...]:
    """Degrees of freedom of a design with ``n`` observations per condition."""
    k, total = len(n), sum(n)
    return {"paired_t": (n[0] - 1.0,), "two_sample_t": (total - 2.0,), "one_way_anova": (k - 1.0, total - float(k)),
            "rm_anova": (k - 1.0, (n[0] - 1.0) * (k - 1.0))}[design]


def _from_spm1d(design, spm, ti, *, settings: _Settings, two_tailed: bool, n, iterations=None) -> SpmResult:
    z = np.asarray(spm.z, dtype=float)
    stat = "t" if spm.STAT == "T" else "F"
    df = _df(design, n)
    fwhm = getattr(spm, "fwhm", None)
    return SpmResult(design=design, statistic=stat, method=settings.method, alpha=settings.alpha, z=z,
                     threshold=float(ti.zstar), df=df, n_per_condition=tuple(int(v) for v in n),
                     clusters=_clusters(z, ti.clusters, two_tailed=two_tailed, spacing_pct=settings.node_spacing_pct,
                                        origin_pct=0.0),
                     fwhm_pct=None if fwhm is None or settings.method == "nonparametric"
                     else float(fwhm) * settings.node_spacing_pct,
                     iterations=iterations)


def _settings(alpha, method, iterations, seed, node_spacing_pct) -> _Settings:
    return _Settings(_check_alpha(alpha), _check_method(method), int(iterations), int(seed), float(node_spacing_pct))


def spm_paired_t(curves_a, curves_b, *, alpha: float = 0.05, method: str = "parametric", iterations: int = 1000,
                 seed: int = 0, node_spacing_pct: float = 1.0) -> SpmResult:
    """Two-tailed paired t-test of two conditions at every node (SPM{t}).

    Parameters
    ----------
    curves_a, curves_b : array_like, shape (n_subjects, n_nodes)
        One curve per subject, the same subjects in the same row order; any unit.
    alpha : float
        Family-wise significance level over the cycle.
    method : {"parametric", "nonparametric"}
        Random field theory, or sign-flip permutations (``iterations`` of them, or all
        2**n when there are no more).
    seed : int
        Seed of the permutations.
    node_spacing_pct : float
        Distance between nodes, % of the cycle (1.0 for 101 points).

    Returns
    -------
    SpmResult
        t = mean(a - b) / (sd(a - b) / sqrt(n)) at each node, df = n - 1.
    """
    s = _settings(alpha, method, iterations, seed, node_spacing_pct)
    a, b = _check_curves(curves_a, label="condition A"), _check_curves(curves_b, label="condition B")
    if a.shape != b.shape:
        raise GaitDataError(f"paired t-test: condition A has shape {a.shape}, B {b.shape}; pairs need the same.")
    _check_not_constant(a - b, label="paired differences")
    spm1d = _import_spm1d()
    if s.method == "parametric":
        spm = spm1d.stats.ttest_paired(a, b)
        return _from_spm1d("paired_t", spm, spm.inference(s.alpha, two_tailed=True), settings=s, two_tailed=True,
                           n=(a.shape[0], b.shape[0]))
    return _permutation_test("paired_t", [a, b], s)


def spm_two_sample_t(curves_a, curves_b, *, alpha: float = 0.05, method: str = "parametric",
                     iterations: int = 1000, seed: int = 0, node_spacing_pct: float = 1.0) -> SpmResult:
    """Two-tailed two-sample t-test (equal variances) at every node (SPM{t}).

    Parameters
    ----------
    curves_a, curves_b : array_like, shapes (n_a, n_nodes), (n_b, n_nodes)
        Independent curves (the cycles of one subject under two conditions).
    alpha, method, iterations, seed, node_spacing_pct
        As in :func:`spm_paired_t`; permutations relabel the pooled curves.

    Returns
    -------
    SpmResult
        Student's t with the pooled variance, df = n_a + n_b - 2.
    """
    s = _settings(alpha, method, iterations, seed, node_spacing_pct)
    a, b = _check_curves(curves_a, label="condition A"), _check_curves(curves_b, label="condition B")
    if a.shape[1] != b.shape[1]:
        raise GaitDataError(f"two-sample t-test: {a.shape[1]} nodes in condition A, {b.shape[1]} in B.")
    _check_not_constant(np.vstack([a - a.mean(0), b - b.mean(0)]), label="two-sample residuals")
    spm1d = _import_spm1d()
    if s.method == "parametric":
        spm = spm1d.stats.ttest2(a, b, equal_var=True)
        return _from_spm1d("two_sample_t", spm, spm.inference(s.alpha, two_tailed=True), settings=s,
                           two_tailed=True, n=(a.shape[0], b.shape[0]))
    return _permutation_test("two_sample_t", [a, b], s)


def spm_one_way_anova(groups, *, alpha: float = 0.05, method: str = "parametric", iterations: int = 1000,
                      seed: int = 0, node_spacing_pct: float = 1.0) -> SpmResult:
    """One-way ANOVA of independent curves at every node (SPM{F}).

    Parameters
    ----------
    groups : sequence of array_like, each shape (n_i, n_nodes)
        One array per condition (>= 3 conditions; 2 work too).
    alpha, method, iterations, seed, node_spacing_pct
        As in :func:`spm_paired_t`; permutations relabel the pooled curves.

    Returns
    -------
    SpmResult
        F = MS_between / MS_within, df = (k - 1, N - k), equal variances assumed.
    """
    s = _settings(alpha, method, iterations, seed, node_spacing_pct)
    ys = [_check_curves(g, label=f"condition {i + 1}") for i, g in enumerate(groups)]
    if len({y.shape[1] for y in ys}) != 1:
        raise GaitDataError(f"one-way ANOVA: the conditions have different node counts {[y.shape[1] for y in ys]}.")
    _check_not_constant(np.vstack([y - y.mean(0) for y in ys]), label="one-way ANOVA residuals")
    spm1d = _import_spm1d()
    y = np.vstack(ys)
    labels = np.concatenate([np.full(g.shape[0], i) for i, g in enumerate(ys)])
    n = tuple(g.shape[0] for g in ys)
    if s.method == "parametric":
        spm = spm1d.stats.anova1(y, labels, equal_var=True)
        return _from_spm1d("one_way_anova", spm, spm.inference(s.alpha), settings=s, two_tailed=False, n=n)
    return _permutation_test("one_way_anova", ys, s)


def _rm_f(y: np.ndarray) -> np.ndarray:
    """F of the one-way RM-ANOVA at each node of y, shape (n_subjects, k, n_nodes)."""
    n, k = y.shape[:2]
    grand = y.mean(axis=(0, 1))
    cond = y.mean(axis=0)
    subj = y.mean(axis=1)
    ss_effect = n * ((cond - grand) ** 2).sum(axis=0)
    resid = y - cond[None] - subj[:, None] + grand
    ss_error = (resid ** 2).sum(axis=(0, 1))
    return (ss_effect / (k - 1)) / (ss_error / ((n - 1) * (k - 1)))


def _t_paired(d: np.ndarray) -> np.ndarray:
    return d.mean(axis=0) / (d.std(axis=0, ddof=1) / np.sqrt(d.shape[0]))


def _t_two_sample(y: np.ndarray, labels: np.ndarray) -> np.ndarray:
    a, b = y[labels == 0], y[labels == 1]
    na, nb = len(a), len(b)
    pooled = ((na - 1) * a.var(axis=0, ddof=1) + (nb - 1) * b.var(axis=0, ddof=1)) / (na + nb - 2)
    return (a.mean(axis=0) - b.mean(axis=0)) / np.sqrt(pooled * (1 / na + 1 / nb))


def _f_one_way(y: np.ndarray, labels: np.ndarray, k: int) -> np.ndarray:
    grand = y.mean(axis=0)
    between = np.zeros(y.shape[1])
    within = np.zeros(y.shape[1])
    for i in range(k):
        g = y[labels == i]
        m = g.mean(axis=0)
        between += len(g) * (m - grand) ** 2
        within += ((g - m) ** 2).sum(axis=0)
    return (between / (k - 1)) / (within / (len(y) - k))


def _distinct_assignments(n: tuple[int, ...]):
    """Every distinct labelling of sum(n) curves with n[i] of label i (multinomial many; never n! tuples)."""
    counts = list(n)
    out = [0] * sum(n)

    def fill(pos):
        if pos == len(out):
            yield tuple(out)
            return
        for label, left in enumerate(counts):
            if left:
                counts[label] -= 1
                out[pos] = label
                yield from fill(pos + 1)
                counts[label] += 1

    return fill(0)


def _permutation_test(design: str, arrays: list[np.ndarray], s: _Settings) -> SpmResult:
    """Maximum-statistic permutation test of a design (Nichols & Holmes 2002).

    Permutations: sign flips of the paired differences (paired t), relabelling of the pooled
    curves (two-sample t, one-way ANOVA), reordering of the conditions within each subject
    (RM-ANOVA); the observed labelling is the first.  The threshold is the (1 - alpha)
    quantile (``midpoint``, as spm1d) of the largest statistic over the cycle (of |t| for the two-tailed
    t); a cluster's p is the fraction of permutations whose largest statistic reaches the
    cluster's peak.
    """
    rng = np.random.default_rng(s.seed)
    n = tuple(len(a) for a in arrays)
    k = len(arrays)
    if design == "paired_t":
        d = arrays[0] - arrays[1]
        total = 2.0 ** len(d)
        it = _iterations(total, s.iterations, s.alpha, label="paired t-test")
        signs = (np.array(list(itertools.product((1.0, -1.0), repeat=len(d)))) if it == -1 else
                 np.vstack([np.ones(len(d)), rng.choice((1.0, -1.0), size=(it - 1, len(d)))]))
        z = _t_paired(d)
        maxima = np.array([np.abs(_t_paired(d * sg[:, None])).max() for sg in signs])
    elif design == "rm_anova":
        y3 = np.stack(arrays, axis=1)
        total = float(math.factorial(k)) ** n[0]
        it = _iterations(total, s.iterations, s.alpha, label="RM-ANOVA")
        orders = np.array(list(itertools.permutations(range(k))))
        draws = (np.array(list(itertools.product(range(len(orders)), repeat=n[0]))) if it == -1 else
                 np.vstack([np.zeros((1, n[0]), dtype=int), rng.integers(0, len(orders), size=(it - 1, n[0]))]))
        rows = np.arange(n[0])[:, None]
        z = _rm_f(y3)
        maxima = np.array([_rm_f(y3[rows, orders[dr]]).max() for dr in draws])
    else:
        y = np.vstack(arrays)
        labels = np.concatenate([np.full(m, i) for i, m in enumerate(n)])
        total = math.factorial(sum(n)) / math.prod(math.factorial(m) for m in n)
        it = _iterations(total, s.iterations, s.alpha, label=design.replace("_", " "))
        if it == -1:   # few enough to list: every distinct assignment of the labels
            perms = np.array(list(_distinct_assignments(n)))
        else:
            perms = np.vstack([labels, [rng.permutation(labels) for _ in range(it - 1)]])
        if design == "two_sample_t":
            z = _t_two_sample(y, labels)
            maxima = np.array([np.abs(_t_two_sample(y, lab)).max() for lab in perms])
        else:
            z = _f_one_way(y, labels, k)
            maxima = np.array([_f_one_way(y, lab, k).max() for lab in perms])
    two_tailed = design in ("paired_t", "two_sample_t")
    # midpoint (as spm1d): with N permutations the observed labelling exceeds it when it ranks in the top
    # alpha * N, so the test's size is alpha; "higher" would reject only in the top alpha * N - 1
    threshold = float(np.quantile(maxima, 1.0 - s.alpha, method="midpoint"))
    clusters = []
    score = np.abs(z) if two_tailed else z
    for start, stop in _runs(score > threshold):
        x0 = _crossing(score, start - 1, start, threshold) if start > 0 else float(start)
        x1 = _crossing(score, stop - 1, stop, threshold) if stop < z.size else float(stop - 1)
        node = start + int(np.argmax(score[start:stop]))
        clusters.append(SpmCluster(s.node_spacing_pct * x0, s.node_spacing_pct * x1, float(z[node]),
                                   float(np.mean(maxima >= score[node]))))
    return SpmResult(design, "t" if two_tailed else "F", s.method, s.alpha, z, threshold, tuple(clusters),
                     _df(design, n), n, None, len(maxima))


def spm_rm_anova(groups, *, alpha: float = 0.05, method: str = "parametric", iterations: int = 1000,
                 seed: int = 0, node_spacing_pct: float = 1.0) -> SpmResult:
    """One-way repeated-measures ANOVA of curves at every node (SPM{F}).

    Parameters
    ----------
    groups : sequence of array_like, each shape (n_subjects, n_nodes)
        One array per condition, rows the same subjects in the same order.
    alpha, method, iterations, seed, node_spacing_pct
        As in :func:`spm_paired_t`; permutations reorder the conditions within each subject.

    Returns
    -------
    SpmResult
        F = MS_condition / MS_condition×subject, df = (k - 1, (n - 1)(k - 1)).  No sphericity
        correction (spm1d has none); see :func:`choose_method`.

    Notes
    -----
    Parametric: spm1d ``stats.anova1rm`` (one curve per subject and condition; spm1d warns
    that its residuals for the smoothness estimate are then approximate, which is this design
    and is not repeated here).  Nonparametric: :func:`_permutation_test` (module docstring).
    """
    s = _settings(alpha, method, iterations, seed, node_spacing_pct)
    ys = [_check_curves(g, label=f"condition {i + 1}") for i, g in enumerate(groups)]
    if len({y.shape for y in ys}) != 1:
        raise GaitDataError(f"RM-ANOVA: the conditions have shapes {[y.shape for y in ys]}; every subject "
                            "needs one curve per condition.")
    y3 = np.stack(ys, axis=1)
    n, k, q = y3.shape
    resid = y3 - y3.mean(axis=0, keepdims=True) - y3.mean(axis=1, keepdims=True) + y3.mean(axis=(0, 1), keepdims=True)
    _check_not_constant(resid.reshape(-1, q), label="RM-ANOVA residuals")
    spm1d = _import_spm1d()
    if s.method == "parametric":
        y = y3.transpose(1, 0, 2).reshape(-1, q)            # condition-major rows
        labels, subjects = np.repeat(np.arange(k), n), np.tile(np.arange(n), k)
        with _spm1d_quiet():
            spm = spm1d.stats.anova1rm(y, labels, subjects)
        return _from_spm1d("rm_anova", spm, spm.inference(s.alpha), settings=s, two_tailed=False, n=(n,) * k)
    return _permutation_test("rm_anova", ys, s)


def _runs(mask: np.ndarray):
    """(start, stop) of each run of True."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def _crossing(z, i, j, u) -> float:
    """Node coordinate where the line from z[i] to z[j] crosses u."""
    return float(i + (u - z[i]) / (z[j] - z[i]) * (j - i))


_TESTS = {"paired_t": spm_paired_t, "two_sample_t": spm_two_sample_t, "rm_anova": spm_rm_anova,
          "one_way_anova": spm_one_way_anova}
_POSTHOC = {"rm_anova": spm_paired_t, "one_way_anova": spm_two_sample_t}


def compare_conditions(design: str, curves: dict, *, alpha: float, method: str, iterations: int = 1000,
                    seed: int = 0, node_spacing_pct: float = 1.0) -> dict[str, SpmResult]:
    """The omnibus test of a design and, for three or more conditions, its post-hoc t-tests.

    Parameters
    ----------
    design : str
        A key of :data:`DESIGNS` (:func:`choose_design`).
    curves : dict of str to ndarray, each shape (n, n_nodes)
        Condition label -> curves, in the order to compare.
    alpha : float
        Family-wise level of the omnibus test; each post-hoc test runs at
        :func:`sidak_alpha` of it over the k (k - 1) / 2 pairs.
    method, iterations, seed, node_spacing_pct
        As in :func:`spm_paired_t`.

    Returns
    -------
    dict of str to SpmResult or str
        ``"omnibus"``, then ``"A - B"`` for each pair (A before B in ``curves`` order); a post-hoc
        permutation test with fewer distinct permutations than 1 / (Šidák alpha) is the string
        ``"not computed: <reason>"`` instead.

    Raises
    ------
    TooFewPermutations
        When the omnibus permutation test cannot reach ``alpha``.
    """
    if design not in _TESTS:
        raise ValueError(f"design must be one of {list(_TESTS)}; got {design!r}")
    labels = list(curves)
    kw = dict(method=method, iterations=iterations, seed=seed, node_spacing_pct=node_spacing_pct)
    arrays = [curves[c] for c in labels]
    if design in _POSTHOC:
        out = {"omnibus": _TESTS[design](arrays, alpha=alpha, **kw)}
        pairs = list(itertools.combinations(labels, 2))
        a_pc = sidak_alpha(alpha, len(pairs))
        for a, b in pairs:
            try:
                out[f"{a} - {b}"] = _POSTHOC[design](curves[a], curves[b], alpha=a_pc, **kw)
            except TooFewPermutations as exc:
                out[f"{a} - {b}"] = f"not computed: {exc}"
        return out
    return {"omnibus": _TESTS[design](*arrays, alpha=alpha, **kw)}


# ------------------------------------------------------------------------------ a study's curves


@dataclass(frozen=True)
class SpmSettings:
    """The SPM choices of config ``spm`` (and ``stats.alpha``); see the config schema for each."""

    alpha: float = 0.05
    min_subjects: int = 6
    nonparametric: str = "auto"
    min_sample: int = 10
    iterations: int = 1000
    seed: int = 0


def _groups(cycles, *, within: str, by: list[str], min_subjects: int, levels: list):
    """(label, design, {level: curves-source rows}) of a study: across subjects, or one per subject and side."""
    complete = [s for s, rows in cycles.groupby("subject", sort=False) if set(levels) <= set(rows[within])]
    across = len(complete) >= min_subjects
    keys = list(by) if across else ["subject", "side", *by]
    out = []
    for values, rows in cycles.groupby(keys, sort=True) if keys else [((), cycles)]:
        values = values if isinstance(values, tuple) else (values,)
        label = " / ".join(map(str, values)) if values else "all subjects"
        if across:
            label = f"all subjects / {label}" if values else label
            rows = rows[rows["subject"].isin(complete)]
        out.append((label, across, rows))
    return out


def _curves_of(rows, *, signal: str, within: str, level, across: bool, n_nodes: int):
    """Curves (n, n_nodes) of one level: its cycles, or each subject's mean over its cycles."""
    sel = rows[rows[within] == level]
    wide = sel.pivot_table(index=["subject", "trial", "side", "cycle"], columns="cycle_pct", values=signal,
                           aggfunc="first", dropna=False).sort_index()
    if wide.shape[1] != n_nodes:
        raise GaitDataError(f"{signal}, {within} = {level}: {wide.shape[1]} nodes per cycle; expected {n_nodes}.")
    complete = wide.dropna()
    dropped = len(wide) - len(complete)
    if across:
        complete = complete.groupby(level="subject", sort=True).mean()
    return complete.to_numpy(), dropped


def spm_tables(cycles, *, signals, within: str, levels: list, by: list[str], settings: SpmSettings,
               source: str) -> dict:
    """SPM of every signal of a study's cycles, by the design its subjects and conditions call for.

    Parameters
    ----------
    cycles : pandas.DataFrame
        The study's analysed cycles, long: ``subject, trial, side, cycle, cycle_pct``, the
        ``within`` condition, the ``by`` conditions and one column per signal (the units of
        :func:`gaitstats.metrics.gait.curve_signals`).  Cycles with a missing value of a
        signal (kinetics of a cycle without a clean plate strike) are left out of that
        signal's test and counted in ``n_cycles_dropped``.
    signals : list of str
        The signals to test (columns of ``cycles``).
    within : str
        The condition compared; ``levels`` its levels, in the order of the tables.
    by : list of str
        Conditions tested separately (e.g. ``device``).
    settings : SpmSettings
        Alpha, the design and method rules, permutations and seed.
    source : str
        What the tables are made from, for error messages.

    Returns
    -------
    dict of str to pandas.DataFrame
        ``tests`` (one row per signal, group and test: omnibus, then post-hoc pairs),
        ``clusters`` (one row per supra-threshold cluster), ``curves`` (the statistic and its
        threshold at each node of each test) and ``means`` (mean and SD curve of each
        condition, over the observations the test used).

    Notes
    -----
    A study with at least ``settings.min_subjects`` subjects that walked every level is tested
    across subjects (each subject's mean curve per level: its sides, trials and cycles
    averaged); otherwise each subject and side is tested on its own cycles (a single-subject
    design), cycles of repeated trials of one level pooled.  The parametric or nonparametric
    method is chosen once per signal and group by :func:`choose_method` on the omnibus design
    and used for its post-hoc tests as well.
    """
    import pandas as pd

    missing = [c for c in ["subject", "trial", "side", "cycle", "cycle_pct", within, *by, *signals]
               if c not in cycles.columns]
    if missing:
        raise GaitDataError(f"{source}: no column(s) {missing} for SPM; found {sorted(cycles.columns)}. "
                            "Name signals under spm.studies in config/config.yaml that the study's curves have.")
    pct = np.sort(cycles["cycle_pct"].unique())
    spacing = float(np.diff(pct).mean()) if pct.size > 1 else 1.0
    tests, clusters, curves, means = [], [], [], []
    for label, across, rows in _groups(cycles, within=within, by=by, min_subjects=settings.min_subjects,
                                       levels=levels):
        present = [lvl for lvl in levels if (rows[within] == lvl).any()]
        for signal in signals:
            key = {"signal": signal, "group": label}
            if len(present) < 2:
                tests.append({**key, "test": "omnibus", "status": f"not computed: {len(present)} level(s) of "
                              f"{within} in this group ({present}); SPM compares at least 2"})
                continue
            data, dropped = {}, 0
            for lvl in present:
                data[lvl], d = _curves_of(rows, signal=signal, within=within, level=lvl, across=across,
                                          n_nodes=pct.size)
                dropped += d
            if across:   # complete cases over the present levels (subject means are sorted by subject)
                if len({len(v) for v in data.values()}) != 1:
                    raise GaitDataError(f"{source}: {signal}, {label}: subjects lack clean cycles of some levels; "
                                        "a within-subject SPM needs every subject under every level.")
            n_min = min(len(v) for v in data.values())
            if n_min < 2:
                tests.append({**key, "test": "omnibus", "status": f"not computed: {n_min} usable curve(s) of a "
                              f"level of {within}; each needs at least 2"})
                continue
            design = choose_design(n_subjects=n_min if across else 1, n_conditions=len(present),
                                   min_subjects=1 if across else 2)
            where = f"{source}: {signal}, {label}"
            try:
                normal_bad = residual_normality_rejected(design, list(data.values()), alpha=settings.alpha)
                mauchly = worst_node_mauchly_p(list(data.values())) if design == "rm_anova" else None
                method, reason = choose_method(settings.nonparametric, n_min=n_min, min_sample=settings.min_sample,
                                               normality_rejected=normal_bad, mauchly_p=mauchly, alpha=settings.alpha)
                results = compare_conditions(design, data, alpha=settings.alpha, method=method,
                                             iterations=settings.iterations, seed=settings.seed,
                                             node_spacing_pct=spacing)
            except TooFewPermutations as exc:
                tests.append({**key, "test": "omnibus", "status": f"not computed: {exc}"})
                continue
            except GaitDataError as exc:
                raise GaitDataError(f"{where}: {exc}") from None
            for lvl, y in data.items():
                means.append(pd.DataFrame({**key, "condition": lvl, "cycle_pct": pct, "mean": y.mean(axis=0),
                                           "sd": y.std(axis=0, ddof=1), "n": len(y)}))
            for test, r in results.items():
                if isinstance(r, str):
                    tests.append({**key, "test": test, "status": r, "method": method, "method_reason": reason})
                    continue
                row = {**key, "test": test, "status": "computed", "design": r.design, "statistic": r.statistic,
                       "method": r.method, "method_reason": reason, "alpha": r.alpha,
                       "conditions": " | ".join(map(str, present if test == "omnibus" else test.split(" - "))),
                       "n_per_condition": " ".join(map(str, r.n_per_condition)), "n_cycles_dropped": dropped,
                       "df1": r.df[0], "df2": r.df[1] if len(r.df) > 1 else None, "threshold": r.threshold,
                       "fwhm_pct": r.fwhm_pct, "iterations": r.iterations, "normality_rejected": normal_bad,
                       "mauchly_p_worst_node": mauchly, "n_clusters": len(r.clusters),
                       "p_min": min((c.p for c in r.clusters), default=None)}
                tests.append(row)
                for i, c in enumerate(r.clusters, start=1):
                    clusters.append({**key, "test": test, "design": r.design, "statistic": r.statistic,
                                     "method": r.method, "alpha": r.alpha, "threshold": r.threshold, "cluster": i,
                                     "start_pct": c.start_pct, "end_pct": c.end_pct, "peak": c.peak, "p": c.p})
                curves.append(pd.DataFrame({**key, "test": test, "statistic": r.statistic, "cycle_pct": pct,
                                            "value": r.z, "threshold": r.threshold}))
    test_cols = ["signal", "group", "test", "status", "design", "statistic", "method", "method_reason", "alpha",
                 "conditions", "n_per_condition", "n_cycles_dropped", "df1", "df2", "threshold", "fwhm_pct",
                 "iterations", "normality_rejected", "mauchly_p_worst_node", "n_clusters", "p_min"]
    cluster_cols = ["signal", "group", "test", "design", "statistic", "method", "alpha", "threshold", "cluster",
                    "start_pct", "end_pct", "peak", "p"]
    return {"tests": pd.DataFrame(tests).reindex(columns=test_cols),
            "clusters": pd.DataFrame(clusters).reindex(columns=cluster_cols),
            "curves": pd.concat(curves, ignore_index=True) if curves else
            pd.DataFrame(columns=["signal", "group", "test", "statistic", "cycle_pct", "value", "threshold"]),
            "means": pd.concat(means, ignore_index=True) if means else
            pd.DataFrame(columns=["signal", "group", "condition", "cycle_pct", "mean", "sd", "n"])}


def methods_paragraph(settings: SpmSettings, studies: list[str]) -> str:
    """The methods text of the SPM step (config ``spm``) for the studies it tests."""
    designs = "; ".join(f"{name.replace('_', ' ')}: {text}" for name, text in DESIGNS.items())
    return (
        "Whole gait-cycle curves were compared with statistical parametric mapping (spm1d 0.4.55; Pataky 2012) in "
        f"{', '.join(studies)}. A study with at least {settings.min_subjects} subjects who walked every condition "
        "was tested across subjects, otherwise each subject and side on its own cycles (a single-subject design "
        f"that does not generalise to other subjects). Designs: {designs}. The family-wise error over the cycle "
        f"was held at alpha = {settings.alpha:g} by random field theory (parametric) or by permutation of the "
        f"condition labels with the maximum statistic over the cycle ({settings.iterations} permutations, seed "
        f"{settings.seed}; nonparametric); rule {settings.nonparametric!r}: nonparametric when a condition had "
        f"fewer than {settings.min_sample} observations, when spm1d's D'Agostino-Pearson test rejected normality "
        "of the residuals anywhere in the cycle, or, for the repeated-measures ANOVA (which spm1d computes without "
        "a sphericity correction), when Mauchly's test rejected sphericity at the node of the largest F. "
        "Clusters are reported with their start and end (% of the cycle), peak statistic and p-value."
    )
