"""Thesis figure 5.8: normalised strap forces and migration of the SA, PPC and PSC braces.

Section 5.5 of the dissertation shows, for the three constrained knee braces, the mean
normalised peak interaction force at the top strap and at the bottom strap
(``F* = (f* - f0) / f0``, eq. 5.2) and the mean normalised device migration
(``M_i = (m_i - m_Control) / m_Control``, eq. 5.1), each with +-1 SD ticks.  Pairs
that differ under Fisher's LSD carry ``*`` (p < 0.05) or ``**`` (p < 0.005).

The bars come from the metric table of
:func:`gaitstats.metrics.brace.brace_metrics_table`; the marks come unchanged from the
``posthoc`` tables of :func:`gaitstats.stats.summary_tables` (their ``mark`` column),
one per metric.  The means use the same complete-case subjects as the statistics
(listwise over the braces shown), and every contrast's estimate is checked against the
difference of those means, so a post-hoc table of another metric or subject set is refused.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._style import COLORS, figure_style, new_figure
from gaitstats.stats import significance_mark

__all__ = ["COLUMNS", "NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig5_8_brace_forces_and_migration"
THESIS_FIGURE = "5.8"
TITLE = "Normalised peak strap forces (top, bottom) and normalised migration of the SA, PPC and PSC braces (§5.5)"

#: metric -> (figure_panel, panel title, y-axis label), in the thesis' order.
_PANELS = {
    "force_top_norm": ("left", "Top strap", "Normalised peak force F* [-]"),
    "force_bottom_norm": ("middle", "Bottom strap", "Normalised peak force F* [-]"),
    "migration_norm": ("right", "Migration", "Normalised migration M [-]"),
}
_POSTHOC_COLUMNS = ("contrast", "condition_a", "condition_b", "p", "estimate", "flag", "protected", "definition")
_UNPROTECTED_COLOR = "0.55"
_ESTIMATE_RTOL = 1e-6  # the CSV keeps 10 significant digits; a wrong table differs by far more
_ESTIMATE_ATOL = 1e-9

#: Columns of :func:`figure_data`, in order.
COLUMNS = (
    "row_type", "figure_panel", "metric", "brace", "x", "mean", "sd", "n",
    "contrast", "condition_a", "condition_b", "x_a", "x_b", "p", "mark", "bracket", "protected",
    "flag", "definition",
)


def _text(value) -> str:
    """A string cell read back from CSV: NaN/None (an empty cell) becomes ''."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    return str(value)


def _as_bool(value, *, what) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    text = _text(value).strip().lower()
    if text in ("true", "1"):
        return True
    if text in ("false", "0"):
        return False
    raise GaitDataError(f"{what}: expected True or False; found {value!r}.")


def _bars(metrics, metric, *, within, conditions):
    """Mean, SD (ddof = 1) and n per brace over the subjects with a value for every brace shown."""
    rows = metrics[metrics[within].astype(str).isin(conditions)]
    values = pd.to_numeric(rows[metric], errors="coerce")
    wide = rows.assign(**{metric: values}).pivot(index="subject", columns=within, values=metric)
    wide = wide.reindex(columns=list(conditions)).dropna()
    if len(wide) < 2:
        raise GaitDataError(
            f"metrics: {metric}: {len(wide)} subject(s) have a value for every brace {list(conditions)}; "
            "mean and SD need at least 2."
        )
    return wide


def _contrasts(posthoc, metric, *, conditions, means):
    key = f"posthoc_{metric}"
    missing = [c for c in _POSTHOC_COLUMNS if c not in posthoc.columns]
    if missing:
        raise GaitDataError(
            f"{key}: missing column(s) {missing}; expected the posthoc table of gaitstats.stats.summary_tables."
        )
    out = []
    for row in posthoc.itertuples(index=False):
        a, b = str(row.condition_a), str(row.condition_b)
        if a not in conditions or b not in conditions:
            raise GaitDataError(f"{key}: contrast {row.contrast!r} names a brace outside {list(conditions)}.")
        p = pd.to_numeric(pd.Series([row.p]), errors="coerce").iloc[0]
        p = None if pd.isna(p) else float(p)
        mark = _text(getattr(row, "mark", None)) if "mark" in posthoc.columns else significance_mark(p)
        if mark not in ("", "*", "**"):
            raise GaitDataError(f"{key}: contrast {row.contrast!r} has mark {mark!r}; expected '', '*' or '**'.")
        estimate = pd.to_numeric(pd.Series([row.estimate]), errors="coerce").iloc[0]
        if not pd.isna(estimate):
            expected = means[a] - means[b]
            if not math.isclose(float(estimate), expected, rel_tol=_ESTIMATE_RTOL, abs_tol=_ESTIMATE_ATOL):
                raise GaitDataError(
                    f"{key}: contrast {row.contrast!r} has estimate {float(estimate):.6g}, but the mean "
                    f"difference of {metric} in metrics is {expected:.6g}; the post-hoc table is not of "
                    "this metric or of these subjects."
                )
        flag = _text(row.flag)
        protected = _as_bool(row.protected, what=f"{key}: contrast {row.contrast!r}: column protected") and not flag
        out.append({
            "row_type": "contrast", "contrast": str(row.contrast), "condition_a": a, "condition_b": b,
            "x_a": float(conditions.index(a)), "x_b": float(conditions.index(b)), "p": p, "mark": mark,
            "bracket": mark != "", "protected": protected, "flag": flag, "definition": _text(row.definition),
        })
    pairs = [(r["condition_a"], r["condition_b"]) for r in out]
    if len(set(pairs)) != len(pairs):
        raise GaitDataError(f"{key}: a contrast appears twice ({pairs}).")
    return out


def figure_data(inputs, *, within: str = "brace", conditions=("SA", "PPC", "PSC")) -> pd.DataFrame:
    """Return the bars and significance marks of figure 5.8 as one tidy table.

    Parameters
    ----------
    inputs : dict of str to pandas.DataFrame
        ``"metrics"``: the table of :func:`gaitstats.metrics.brace.brace_metrics_table`
        (columns ``subject``, ``<within>``, ``force_top_norm``, ``force_bottom_norm``,
        ``migration_norm``); ``"posthoc_force_top_norm"``, ``"posthoc_force_bottom_norm"``,
        ``"posthoc_migration_norm"``: the ``posthoc`` table of
        :func:`gaitstats.stats.summary_tables` for that metric over ``conditions``, as
        written to and read back from CSV.
    within : str, optional
        Name of the brace column (config ``studies.brace.within``).
    conditions : sequence of str, optional
        Braces shown, left to right (the thesis: SA, PPC, PSC; Control is the reference of
        the migration and is not shown).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS`.  ``row_type = "bar"`` rows (one per panel and brace):
        ``figure_panel`` ('left', 'middle', 'right'), ``metric``, ``brace``, ``x`` (bar
        position, 0, 1, ...), ``mean``, ``sd`` (sample SD, ddof = 1) and ``n`` (subjects;
        those with a value for every brace shown, as in the statistics).
        ``row_type = "contrast"`` rows (one per post-hoc contrast): ``contrast``
        ("A - B"), ``condition_a``, ``condition_b``, their positions ``x_a``, ``x_b``,
        ``p`` (empty when not computed), ``mark`` ('', '*', '**', from the post-hoc
        table), ``bracket`` (True when a bracket is drawn, i.e. mark is not empty),
        ``protected`` (False when the omnibus test did not protect the LSD), ``flag``
        (the post-hoc flag, '' when protected) and ``definition`` (LSD definition).
        Columns that do not apply to a row type are empty.

    Raises
    ------
    GaitDataError
        If an input or column is missing, fewer than 2 subjects have every brace, a
        contrast names another brace or its estimate is not the difference of the means
        (the post-hoc table belongs to another metric or subject set).
    """
    conditions = [str(c) for c in conditions]
    if len(conditions) < 2 or len(set(conditions)) != len(conditions):
        raise ValueError(f"conditions must be 2 or more distinct braces; got {conditions}")
    needed = ["metrics", *(f"posthoc_{m}" for m in _PANELS)]
    missing = [k for k in needed if not inputs or k not in inputs]
    if missing:
        raise GaitDataError(f"figure {NAME}: missing input table(s) {missing}; expected {needed}.")
    metrics = inputs["metrics"]
    absent = [c for c in ("subject", within, *_PANELS) if c not in metrics.columns]
    if absent:
        raise GaitDataError(
            f"metrics: missing column(s) {absent}; expected the table of brace_metrics_table; "
            f"found {list(map(str, metrics.columns))}."
        )
    metrics = metrics.assign(subject=metrics["subject"].astype(str), **{within: metrics[within].astype(str)})
    dup = metrics[metrics[within].isin(conditions)].duplicated(["subject", within])
    if dup.any():
        raise GaitDataError(f"metrics: more than one row per subject and {within}; expected one.")
    absent = [c for c in conditions if c not in set(metrics[within])]
    if absent:
        raise GaitDataError(f"metrics: no row for {within} {absent}; found {sorted(set(metrics[within]))}.")

    rows = []
    for metric, (panel, _, _) in _PANELS.items():
        wide = _bars(metrics, metric, within=within, conditions=conditions)
        means = wide.mean()
        for x, brace in enumerate(conditions):
            rows.append({
                "row_type": "bar", "figure_panel": panel, "metric": metric, "brace": brace, "x": float(x),
                "mean": float(means[brace]), "sd": float(wide[brace].std(ddof=1)), "n": int(len(wide)),
            })
        for contrast in _contrasts(inputs[f"posthoc_{metric}"], metric, conditions=conditions, means=means):
            rows.append({"figure_panel": panel, "metric": metric, **contrast})
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    table["n"] = table["n"].astype("Int64")
    return table


def _bracket_heights(spans, top, x, *, gap, step):
    """Height of each bracket: above the bars it spans and above every narrower bracket it overlaps."""
    order = sorted(range(len(spans)), key=lambda i: (spans[i][1] - spans[i][0], spans[i][0]))
    heights, placed = [0.0] * len(spans), []
    for i in order:
        lo, hi = spans[i]
        y = float(top[(x >= lo) & (x <= hi)].max()) + gap
        for l2, h2, y2 in placed:
            if lo < h2 and hi > l2:  # brackets sharing only an end point sit side by side
                y = max(y, y2 + step)
        heights[i] = y
        placed.append((lo, hi, y))
    return heights


def build(data: pd.DataFrame):
    """Draw figure 5.8 from :func:`figure_data`: three panels of mean +-1 SD with LSD brackets.

    Parameters
    ----------
    data : pandas.DataFrame
        The table returned by :func:`figure_data`.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes (top strap, bottom strap, migration); one colour per brace; a bracket
        with ``*`` / ``**`` over each pair with a mark, grey when the LSD is unprotected.
    """
    bars_all = data[data["row_type"] == "bar"]
    contrasts_all = data[data["row_type"] == "contrast"]
    braces = list(dict.fromkeys(bars_all["brace"]))
    definitions = sorted({d for d in contrasts_all["definition"].dropna() if d})
    any_unprotected = bool((contrasts_all["bracket"].astype(bool) & ~contrasts_all["protected"].astype(bool)).any())
    n_all = sorted({int(v) for v in bars_all["n"]})
    with figure_style():
        fig, axes = new_figure(1, 3, width_in=6.5, height_in=2.8)
        for ax, (metric, (_panel, title, ylabel)) in zip(axes[0, :], _PANELS.items()):
            bars = bars_all[bars_all["metric"] == metric].sort_values("x")
            x, mean, sd = (bars[c].to_numpy(dtype=float) for c in ("x", "mean", "sd"))
            colors = [COLORS[braces.index(b) % len(COLORS)] for b in bars["brace"]]
            ax.bar(x, mean, width=0.62, color=colors, edgecolor="none", zorder=2)
            ax.errorbar(x, mean, yerr=sd, fmt="none", ecolor="0.15", elinewidth=0.9, capsize=3.5, capthick=0.9,
                        zorder=3)
            ax.axhline(0.0, color="0.3", linewidth=0.6, zorder=1)
            ax.set_xticks(x, list(bars["brace"]))
            ax.set_xlim(-0.6, len(x) - 0.4)
            ax.set_title(title if len(n_all) == 1 else f"{title} (n = {int(bars['n'].iloc[0])})")
            ax.set_ylabel(ylabel)
            top = np.maximum(mean + sd, 0.0)
            low = min(0.0, float(np.min(mean - sd)))
            span = max(float(top.max()) - low, 1e-12)
            step, tick = 0.11 * span, 0.025 * span
            marked = contrasts_all[(contrasts_all["metric"] == metric) & contrasts_all["bracket"].astype(bool)]
            spans = [tuple(sorted((float(r.x_a), float(r.x_b)))) for r in marked.itertuples()]
            heights = _bracket_heights(spans, top, x, gap=0.06 * span, step=step)
            y_max = float(top.max())
            for r, (lo, hi), y in zip(marked.itertuples(), spans, heights):
                color = "0.1" if bool(r.protected) else _UNPROTECTED_COLOR
                ax.plot([lo + 0.06, lo + 0.06, hi - 0.06, hi - 0.06], [y - tick, y, y, y - tick],
                        color=color, linewidth=0.8, zorder=4)
                ax.text((lo + hi) / 2, y, r.mark, ha="center", va="bottom", color=color, fontsize=9, zorder=4)
                y_max = max(y_max, y + 0.07 * span)
            ax.set_ylim(low - (0.04 * span if low < 0 else 0.0), y_max + 0.04 * span)

        note = "Bars: mean" + (f" of n = {n_all[0]} subjects" if len(n_all) == 1 else "")
        note += "; ticks: ±1 SD.  * p < 0.05, ** p < 0.005 (Fisher LSD"
        note += f", {' / '.join(definitions)})." if definitions else ")."
        if any_unprotected:
            note += "\nGrey marks: unprotected LSD (omnibus test not significant or not computed)."
        fig.supxlabel(note, fontsize=7, color="0.25")
    return fig
