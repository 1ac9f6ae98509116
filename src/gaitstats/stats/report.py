"""The statistics stage of one dependent variable: its settings, every test, and the methods text."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from gaitstats.stats._common import CORRECTIONS, _check_alpha, _check_correction
from gaitstats.stats.anova import RmAnovaResult, rm_anova
from gaitstats.stats.descriptives import Descriptive, describe_conditions
from gaitstats.stats.design import RepeatedMeasures, prepare_repeated_measures
from gaitstats.stats.normality import ShapiroResult, shapiro_wilk, shapiro_wilk_differences
from gaitstats.stats.posthoc import LSD_DEFINITIONS, LsdResult, lsd_posthoc

__all__ = ["StatsReport", "StatsSettings", "analyze_repeated_measures", "methods_paragraph"]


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
        _check_correction(self.correction)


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
