"""The report of the statistics stage as tidy tables and as plain JSON-ready objects."""

from __future__ import annotations

import math
from dataclasses import asdict

import numpy as np
import pandas as pd

from gaitstats.stats._common import _not_computed
from gaitstats.stats.anova import SphericityResult
from gaitstats.stats.report import methods_paragraph
from gaitstats.stats.significance import significance_mark

__all__ = ["summary_dict", "summary_tables"]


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
