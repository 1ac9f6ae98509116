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

The package is split by test family, as pingouin is: :mod:`~gaitstats.stats.design`
(validation and the complete-case table), :mod:`~gaitstats.stats.descriptives`,
:mod:`~gaitstats.stats.normality` (Shapiro-Wilk), :mod:`~gaitstats.stats.anova`
(RM-ANOVA, Mauchly, Greenhouse-Geisser, Huynh-Feldt), :mod:`~gaitstats.stats.posthoc`
(Fisher LSD), :mod:`~gaitstats.stats.significance` (figure marks),
:mod:`~gaitstats.stats.report` (settings, the whole stage, the methods text) and
:mod:`~gaitstats.stats.tables` (tidy tables and JSON).  Every public name is importable
from ``gaitstats.stats`` itself.
"""

from __future__ import annotations

from gaitstats.stats._common import COMPUTED, CORRECTIONS
from gaitstats.stats.anova import RmAnovaResult, SphericityResult, rm_anova
from gaitstats.stats.descriptives import Descriptive, describe_conditions
from gaitstats.stats.design import RepeatedMeasures, prepare_repeated_measures
from gaitstats.stats.normality import ShapiroResult, shapiro_wilk, shapiro_wilk_differences
from gaitstats.stats.posthoc import LSD_DEFINITIONS, LsdContrast, LsdResult, lsd_posthoc
from gaitstats.stats.report import StatsReport, StatsSettings, analyze_repeated_measures, methods_paragraph
from gaitstats.stats.significance import significance_mark
from gaitstats.stats.tables import summary_dict, summary_tables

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
