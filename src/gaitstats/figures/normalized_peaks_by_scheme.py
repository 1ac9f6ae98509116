"""Thesis figure 3.8: peak dorsiflexion, GRF and push-off power relative to healthy walking.

Section 3.3.4 of the dissertation shows three peak metrics of the discrete and the
continuous control scheme as dimensionless ratios to healthy walking (its references
[42, 43]): peak ankle dorsiflexion in stance, peak vertical ground reaction force and
peak ankle push-off power, each the mean of 30 cycles with +-1 SD error bars.

The bars are the ``mean_norm`` and ``sd_norm`` columns of the pipeline's ``metrics``
table (trial mean and SD across cycles divided by the healthy mean), unchanged.  The
thesis does not say which GRF peak it shows; by default this figure shows the first
peak (initial stance / weight acceptance, ``grf_peak1_BW``; the thesis notes higher
peaks "at initial stance and push-off" with the continuous scheme).  The second
(push-off) peak can be chosen with ``grf_metric``.  The
larger of the two peaks per cycle is not in the table and is not recomputed here.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._curves import (
    CONTROLLER_COLORS, one_subject, require_table, select_rows, study_rows, subjects_with,
)
from gaitstats.figures._style import figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_8_normalized_peaks_by_scheme"
THESIS_FIGURE = "3.8"
TITLE = "Peak ankle dorsiflexion, vertical GRF and push-off power relative to healthy walking, discrete vs continuous"

_LABELS = {
    "peak_dorsiflexion_deg": "Peak ankle\ndorsiflexion",
    "grf_peak1_BW": "Peak vertical GRF\n(initial stance)",
    "grf_peak2_BW": "Peak vertical GRF\n(push-off)",
    "peak_ankle_power_W_per_kg": "Peak push-off\npower",
}
_SCHEMES = ("discrete", "continuous")
_COLUMNS = ("subject", "trial", "controller", "metric", "mean", "sd", "n_cycles", "mean_norm", "sd_norm",
            "healthy_mean")
#: Columns of :func:`figure_data`, in order.
COLUMNS = ("metric", "metric_label", "series", "controller", "subject", "trial", "mean_norm", "sd_norm", "mean",
           "sd", "healthy_mean", "n_cycles", "healthy")


def figure_data(inputs, *, study: str | None = "continuous_vs_discrete", schemes=_SCHEMES,
                grf_metric: str = "grf_peak1_BW", subject=None) -> pd.DataFrame:
    """Select the healthy-normalised peaks of each control scheme.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"metrics": <metrics table>}`` with a ``controller`` condition column and the
        healthy-normalised columns filled.
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    schemes : sequence of str
        ``controller`` levels, in bar order.
    grf_metric : {'grf_peak1_BW', 'grf_peak2_BW'}
        Which vertical-GRF peak to show.
    subject : str, optional
        Subject to draw when several have every scheme.

    Returns
    -------
    pandas.DataFrame
        One row per metric x scheme: :data:`COLUMNS` (``mean_norm`` and ``sd_norm`` are
        the bar and its error bar, dimensionless; ``mean``, ``sd`` and ``healthy_mean``
        in the metric's unit).

    Raises
    ------
    GaitDataError
        A scheme or metric is missing, one has several trials, or its normalised value
        is empty (no healthy reference for it).
    """
    figure = THESIS_FIGURE
    if grf_metric not in ("grf_peak1_BW", "grf_peak2_BW"):
        raise GaitDataError(f"figure {figure}: grf_metric must be 'grf_peak1_BW' or 'grf_peak2_BW'; "
                            f"got {grf_metric!r}.")
    metrics = require_table(inputs, "metrics", _COLUMNS, figure=figure)
    metrics = study_rows(metrics, study, name="metrics", figure=figure)
    schemes = [str(s) for s in schemes]
    for s in schemes:
        if not (metrics["controller"].astype(str) == s).any():
            raise GaitDataError(f"figure {figure}: no metrics with controller = {s!r}; the table holds "
                                f"{sorted(metrics['controller'].dropna().astype(str).unique())}.")
    who = one_subject(subjects_with(metrics, {"controller": schemes}), subject,
                      what=f"metrics of every controller {schemes}", figure=figure)
    rows = []
    for metric in ("peak_dorsiflexion_deg", grf_metric, "peak_ankle_power_W_per_kg"):
        for s in schemes:
            found = select_rows(metrics, {"subject": who, "controller": s, "metric": metric},
                                what=f"controller {s}", figure=figure)
            if len(found) != 1:
                raise GaitDataError(f"figure {figure}: {len(found)} rows of metric {metric!r} for controller "
                                    f"{s!r} (subject {who}); expected one trial.")
            r = found.iloc[0]
            if not np.isfinite(pd.to_numeric(r["mean_norm"], errors="coerce")):
                raise GaitDataError(f"figure {figure}: metric {metric!r} of controller {s!r} has no mean_norm; "
                                    "the metrics table must be normalised to the healthy reference "
                                    "(healthy_speed_group of the study in the config).")
            rows.append({"metric": metric, "metric_label": _LABELS[metric].replace("\n", " "),
                         "series": s.capitalize(), "controller": s, "subject": r["subject"], "trial": r["trial"],
                         "mean_norm": float(r["mean_norm"]), "sd_norm": float(r["sd_norm"]),
                         "mean": float(r["mean"]), "sd": float(r["sd"]), "healthy_mean": float(r["healthy_mean"]),
                         "n_cycles": int(r["n_cycles"]), "healthy": _healthy_note(r)})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def _healthy_note(row) -> str:
    """Which healthy reference and group a row was divided by (empty when the table does not say)."""
    parts = [str(row[c]) for c in ("healthy_reference", "healthy_group") if c in row.index and isinstance(row[c], str)]
    return ", ".join(parts)


def build(data: pd.DataFrame):
    """Draw figure 3.8 from :func:`figure_data`: grouped bars with +-1 SD, healthy = 1.

    Returns
    -------
    matplotlib.figure.Figure
        One axes.
    """
    metrics = list(dict.fromkeys(data["metric"]))
    series = list(dict.fromkeys(data["series"]))
    width = 0.8 / max(len(series), 1)
    with figure_style():
        fig, axes = new_figure(1, 1, width_in=4.6, height_in=3.0)
        ax = axes[0, 0]
        ax.axhline(1.0, color="0.5", linewidth=0.8, linestyle="--", zorder=0, label="healthy = 1")
        for i, name in enumerate(series):
            rows = data[data["series"] == name].set_index("metric").reindex(metrics)
            x = np.arange(len(metrics)) + (i - (len(series) - 1) / 2) * width
            n = rows["n_cycles"].dropna().astype(int)
            label = f"{name} (n = {n.min()})" if len(n) and n.min() == n.max() else name
            ax.bar(x, rows["mean_norm"], width=width * 0.92, yerr=rows["sd_norm"].fillna(0.0), capsize=2.5,
                   color=CONTROLLER_COLORS.get(name.lower(), "0.5"), error_kw={"linewidth": 0.8}, label=label)
        ax.set_xticks(np.arange(len(metrics)))
        ax.set_xticklabels([_LABELS.get(m, m) for m in metrics])
        ax.set_ylabel("Measured / healthy [-]")
        ax.set_ylim(bottom=min(0.0, float((data["mean_norm"] - data["sd_norm"].fillna(0.0)).min())))
        ax.legend(loc="upper left", frameon=False, ncols=3, bbox_to_anchor=(0.0, 1.12))
        notes = sorted({n for n in data["healthy"].dropna() if n}) if "healthy" in data else []
        if notes:
            ax.set_xlabel("Healthy: " + "; ".join(notes), fontsize=6, color="0.3")
    return fig
