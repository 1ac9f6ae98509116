"""Thesis figure 4.8: peak ankle push-off power per slope.

Section 4.5 of the dissertation reports the peak ankle push-off power of the amputee
with her microprocessor knee and with AMPRO II, and of the able-bodied subject with
AMPRO II, on every slope each walked; section 4.5.2 notes that it rises monotonically
from -10 to +10 degrees, and section 4.7 that its SDs are large.  Each bar here is a
trial's mean across the analysed cycles (10 in the thesis) with its +-1 SD, taken
unchanged from the ``peak_ankle_power_W_per_kg`` rows of the pipeline's ``metrics``
table of the ``slopes`` study.

The amputee is the subject with rows for both devices at every amputee slope; the
able-bodied subject is the one with powered-prosthesis rows at every able-bodied slope
and no microprocessor-knee rows.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._curves import format_slope, matches, require_table, select_rows, series_subject, study_rows
from gaitstats.figures._style import COLORS, figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig4_8_peak_push_off_power_by_slope"
THESIS_FIGURE = "4.8"
TITLE = "Peak ankle push-off power per slope: amputee with microprocessor knee and AMPRO II, able-bodied with AMPRO II"

METRIC = "peak_ankle_power_W_per_kg"
#: group -> colour, in bar order.
GROUP_COLORS = {
    "Amputee, microprocessor knee": COLORS[2],
    "Amputee, AMPRO II": COLORS[0],
    "Able-bodied, AMPRO II": COLORS[3],
}
_COLUMNS = ("subject", "trial", "device", "slope_deg", "speed_m_s", "metric", "mean", "sd", "n_cycles")
#: Columns of :func:`figure_data`, in order.
COLUMNS = ("group", "subject", "trial", "device", "slope_deg", "speed_m_s", "metric", "mean", "sd", "n_cycles")


def figure_data(inputs, *, study: str | None = "slopes", powered_device: str = "AMPRO II",
                passive_device: str = "microprocessor knee", amputee_slopes_deg=(-5.0, 0.0, 5.0),
                amputee_speed_m_s: float | None = 0.54, able_bodied_slopes_deg=(-10.0, -5.0, 0.0, 5.0, 10.0),
                able_bodied_speed_m_s: float | None = None, amputee=None, able_bodied=None) -> pd.DataFrame:
    """Select the peak push-off power of each group (subject x device) and slope.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"metrics": <metrics table>}`` with ``device``, ``slope_deg``, ``speed_m_s``.
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    powered_device, passive_device : str
        ``device`` levels of AMPRO II and of the amputee's own microprocessor knee.
    amputee_slopes_deg, able_bodied_slopes_deg : sequence of float
        Slopes, degrees, of each subject.
    amputee_speed_m_s, able_bodied_speed_m_s : float or None
        Walking speed of each subject, m/s (None: any, as long as each slope has one trial).
    amputee, able_bodied : str, optional
        Subject ids, when several subjects qualify.

    Returns
    -------
    pandas.DataFrame
        One row per group x slope: :data:`COLUMNS`; ``mean`` and ``sd`` in W/kg
        (``group`` is one of :data:`GROUP_COLORS`).

    Raises
    ------
    GaitDataError
        A device x slope (x speed) without a trial (the message names it), several
        trials for one, or no subject of a group.
    """
    figure = THESIS_FIGURE
    metrics = study_rows(require_table(inputs, "metrics", _COLUMNS, figure=figure), study, name="metrics",
                         figure=figure)
    if not (metrics["metric"].astype(str) == METRIC).any():
        raise GaitDataError(f"figure {figure}: the metrics table has no {METRIC!r} rows.")
    metrics = metrics[metrics["metric"].astype(str) == METRIC]
    amp_series = [{"device": d, "slope_deg": float(s), "speed_m_s": amputee_speed_m_s}
                  for d in (passive_device, powered_device) for s in amputee_slopes_deg]
    amp = series_subject(metrics, amp_series, amputee, what=f"{METRIC} with {passive_device!r} and "
                         f"{powered_device!r} at every slope {[float(s) for s in amputee_slopes_deg]}", figure=figure)
    passive_users = set(metrics.loc[matches(metrics["device"], passive_device), "subject"].astype(str))
    ab_series = [{"device": powered_device, "slope_deg": float(s), "speed_m_s": able_bodied_speed_m_s}
                 for s in able_bodied_slopes_deg]
    ab = series_subject(metrics, ab_series, able_bodied, exclude=sorted(passive_users | {amp}),
                        what=f"{METRIC} with {powered_device!r} at every slope "
                             f"{[float(s) for s in able_bodied_slopes_deg]} and no {passive_device!r} rows",
                        figure=figure)
    groups = (
        (list(GROUP_COLORS)[0], amp, passive_device, amputee_slopes_deg, amputee_speed_m_s),
        (list(GROUP_COLORS)[1], amp, powered_device, amputee_slopes_deg, amputee_speed_m_s),
        (list(GROUP_COLORS)[2], ab, powered_device, able_bodied_slopes_deg, able_bodied_speed_m_s),
    )
    rows = []
    for group, who, device, slopes, speed in groups:
        for s in slopes:
            found = select_rows(metrics, {"subject": who, "device": device, "slope_deg": float(s),
                                          "speed_m_s": speed}, what=group, figure=figure)
            if len(found) != 1:
                raise GaitDataError(f"figure {figure}: {group}: {len(found)} trials at slope {s:g} deg "
                                    f"({sorted(found['trial'].astype(str))}); pass the speed to choose one.")
            r = found.iloc[0]
            rows.append({"group": group, "subject": str(r["subject"]), "trial": str(r["trial"]),
                         "device": str(r["device"]), "slope_deg": float(r["slope_deg"]),
                         "speed_m_s": float(r["speed_m_s"]), "metric": METRIC, "mean": float(r["mean"]),
                         "sd": float(r["sd"]), "n_cycles": int(r["n_cycles"])})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def build(data: pd.DataFrame):
    """Draw figure 4.8 from :func:`figure_data`: bars per slope, one colour per group.

    Returns
    -------
    matplotlib.figure.Figure
        One axes; slopes on the x axis, +-1 SD error bars.
    """
    groups = list(dict.fromkeys(data["group"]))
    slopes = np.sort(data["slope_deg"].unique())
    width = 0.8 / max(len(groups), 1)
    with figure_style():
        fig, axes = new_figure(1, 1, width_in=5.0, height_in=3.0)
        ax = axes[0, 0]
        for i, group in enumerate(groups):
            rows = data[data["group"] == group]
            x = np.searchsorted(slopes, rows["slope_deg"].to_numpy(float)) + (i - (len(groups) - 1) / 2) * width
            n = rows["n_cycles"].astype(int)
            label = f"{group} (n = {n.min()})" if n.min() == n.max() else f"{group} (n = {n.min()}–{n.max()})"
            ax.bar(x, rows["mean"], width=width * 0.92, yerr=rows["sd"].fillna(0.0), capsize=2.0,
                   color=GROUP_COLORS.get(group, "0.5"), error_kw={"linewidth": 0.8}, label=label)
        ax.set_xticks(np.arange(len(slopes)))
        ax.set_xticklabels([format_slope(s).rstrip("°") for s in slopes])
        ax.set_xlabel("Slope [deg]")
        ax.set_ylabel("Peak ankle push-off power [W/kg]")
        ax.set_ylim(bottom=min(0.0, float((data["mean"] - data["sd"].fillna(0.0)).min())))
        ax.axhline(0.0, color="0.5", linewidth=0.6)
        ax.legend(loc="upper left", frameon=False)
    return fig
