"""Thesis figure 4.7: the able-bodied subject on slopes up to +-10 degrees with AMPRO II.

Section 4.5.2 of the dissertation shows the able-bodied subject walking with AMPRO II on
an L-shape simulator from -10 to +10 degrees: panels U compare upslopes (0, +5, +10) and
panels D downslopes (0, -5, -10).  The text discusses ankle dorsiflexion at the start
and end of the cycle, toe-off plantarflexion, knee flexion in early stance and ankle
and knee extension torque; each row here is ankle angle, ankle torque, knee angle and
knee torque (internal joint moments), the mean of the analysed cycles (10 in the
thesis) with a +-1 SD band, one colour per slope.

The subject is the one with AMPRO II curves at every slope shown and no
microprocessor-knee rows (that is the amputee); rows are selected by ``device`` and
``slope_deg`` from the pipeline's ``curves`` table of the ``slopes`` study.
"""

from __future__ import annotations

import pandas as pd

from gaitstats.figures._curves import (
    add_toe_off, curve_rows, draw_curve_grid, format_slope, matches, require_table, series_subject, slope_color,
    study_rows,
)

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig4_7_able_bodied_slopes"
THESIS_FIGURE = "4.7"
TITLE = "Able-bodied subject with AMPRO II on upslopes (U) and downslopes (D): ankle and knee angle and torque"

_SIGNALS = ("ankle_angle_deg", "ankle_moment_Nm", "knee_angle_deg", "knee_moment_Nm")
_COLUMNS = ("subject", "trial", "device", "slope_deg", "speed_m_s", "signal", "cycle_pct", "mean", "sd", "n_cycles")
_ROW_TITLES = {"U": "Upslope", "D": "Downslope"}


def _signal(stem: str, per_kg: bool) -> str:
    return f"{stem}_per_kg" if per_kg and not stem.endswith("_deg") else stem


def figure_data(inputs, *, study: str | None = "slopes", device: str = "AMPRO II",
                upslopes_deg=(0.0, 5.0, 10.0), downslopes_deg=(0.0, -5.0, -10.0), speed_m_s: float | None = None,
                exclude_device: str | None = "microprocessor knee", subject=None,
                per_kg: bool = True) -> pd.DataFrame:
    """Select the able-bodied subject's ankle and knee curves on up- and downslopes.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"curves": <curves table>}`` with ``device``, ``slope_deg`` and ``speed_m_s``.
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    device : str
        ``device`` level (the powered prosthesis).
    upslopes_deg, downslopes_deg : sequence of float
        Slopes of the U and the D row, degrees, in legend order.
    speed_m_s : float or None
        Walking speed, m/s (None: any, as long as each slope has one trial).
    exclude_device : str or None
        Subjects with rows of this device (the amputee's own prosthesis) are not candidates.
    subject : str, optional
        Subject to draw when several qualify.
    per_kg : bool
        Torques in N·m/kg (True) or N·m.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` (U1 ankle angle, U2 ankle torque, U3 knee angle, U4 knee
        torque; D1-D4 the same downslope), ``signal``, ``series`` ('0°', '+5°'...),
        ``subject``, ``trial``, ``cycle_pct``, ``mean``, ``sd``, ``n_cycles``,
        ``device``, ``slope_deg``, ``speed_m_s``, ``toe_off_pct`` (mean ``stance_pct`` of the
        trial from the optional ``metrics`` input, NaN without it; drawn as a dotted line).

    Raises
    ------
    GaitDataError
        A slope without a trial (the message names it), several trials for one slope
        (pass ``speed_m_s`` or ``subject``), or a missing signal.
    """
    figure = THESIS_FIGURE
    curves = study_rows(require_table(inputs, "curves", _COLUMNS, figure=figure), study, name="curves",
                        figure=figure)
    rows = {"U": [float(s) for s in upslopes_deg], "D": [float(s) for s in downslopes_deg]}
    series = [{"device": device, "slope_deg": s, "speed_m_s": speed_m_s} for slopes in rows.values() for s in slopes]
    exclude = []
    if exclude_device is not None and subject is None:
        exclude = sorted(set(curves.loc[matches(curves["device"], exclude_device), "subject"].astype(str)))
    who = series_subject(curves, series, subject, exclude=exclude,
                         what=f"{device} curves at every slope {rows['U'] + rows['D'][1:]}"
                              + (f" and no {exclude_device!r} rows" if exclude else ""), figure=figure)
    signals = [_signal(stem, per_kg) for stem in _SIGNALS]
    frames = []
    for prefix, slopes in rows.items():
        panels = [f"{prefix}{k}" for k in range(1, len(signals) + 1)]
        for s in slopes:
            frames.append(curve_rows(curves, conditions={"subject": who, "device": device, "slope_deg": s,
                                                         "speed_m_s": speed_m_s},
                                     signals=signals, panels=panels, series=format_slope(s),
                                     what=f"{device} at slope {s:g} deg", figure=figure))
    return add_toe_off(pd.concat(frames, ignore_index=True), inputs)


def build(data: pd.DataFrame):
    """Draw figure 4.7 from :func:`figure_data`: the U row above the D row.

    Returns
    -------
    matplotlib.figure.Figure
        Eight axes (U1-U4 / D1-D4).
    """
    prefixes = list(dict.fromkeys(data["figure_panel"].str[0]))
    layout = [list(dict.fromkeys(data.loc[data["figure_panel"].str[0] == p, "figure_panel"])) for p in prefixes]
    slopes = data.drop_duplicates("series").sort_values("slope_deg")
    colors = {name: slope_color(v) for name, v in zip(slopes["series"], slopes["slope_deg"])}
    return draw_curve_grid(data, layout, colors, row_titles=[_ROW_TITLES.get(p, p) for p in prefixes],
                           width_in=7.0, height_in=4.4)
