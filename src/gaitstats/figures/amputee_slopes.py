"""Thesis figure 4.6: the amputee on slopes with AMPRO II and with her microprocessor knee.

Section 4.5.1 of the dissertation compares the amputee's downslope, level and upslope
walking with AMPRO II (panels A) and with her own passive microprocessor knee (panels M;
the thesis refers to its knee angle as panel M3).  Each row here has four panels:
ankle angle, ankle torque, knee angle, knee torque (internal joint moments; for the
microprocessor knee these are the motion-capture model's inverse-dynamics outputs), the
mean of the analysed cycles (10 in the thesis) with a +-1 SD band, one colour per slope.

The amputee is the subject with rows for both devices at every slope and the chosen
speed; rows are selected by ``device``, ``slope_deg`` and ``speed_m_s`` from the
pipeline's ``curves`` table of the ``slopes`` study.
"""

from __future__ import annotations

import pandas as pd

from gaitstats.figures._curves import (
    add_toe_off, curve_rows, draw_curve_grid, format_slope, require_table, series_subject, slope_color, study_rows,
)

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig4_6_amputee_slopes"
THESIS_FIGURE = "4.6"
TITLE = "Amputee on slopes: AMPRO II (A) and microprocessor knee (M) ankle and knee angle and torque"

_SIGNALS = ("ankle_angle_deg", "ankle_moment_Nm", "knee_angle_deg", "knee_moment_Nm")
#: device level -> row prefix of the panels.
_DEVICES = {"AMPRO II": "A", "microprocessor knee": "M"}
_COLUMNS = ("subject", "trial", "device", "slope_deg", "speed_m_s", "signal", "cycle_pct", "mean", "sd", "n_cycles")


def _signal(stem: str, per_kg: bool) -> str:
    return f"{stem}_per_kg" if per_kg and not stem.endswith("_deg") else stem


def figure_data(inputs, *, study: str | None = "slopes", devices=tuple(_DEVICES), slopes_deg=(-5.0, 0.0, 5.0),
                speed_m_s: float | None = 0.54, subject=None, per_kg: bool = True) -> pd.DataFrame:
    """Select the amputee's ankle and knee curves per device and slope.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"curves": <curves table>}`` with ``device``, ``slope_deg`` and ``speed_m_s``.
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    devices : sequence of str
        ``device`` levels, one row of panels each: the powered prosthesis (panels A1-A4)
        and the microprocessor knee (M1-M4).
    slopes_deg : sequence of float
        Slopes, degrees (negative downhill), in legend order.
    speed_m_s : float or None
        Walking speed, m/s (None: any, as long as each slope has one trial).
    subject : str, optional
        Subject to draw when several have every device x slope.
    per_kg : bool
        Torques in N·m/kg (True) or N·m.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` (A1 ankle angle, A2 ankle torque, A3 knee angle, A4 knee
        torque; M1-M4 the same with the second device), ``signal``, ``series`` ('−5°',
        '0°', '+5°'), ``subject``, ``trial``, ``cycle_pct``, ``mean``, ``sd``,
        ``n_cycles``, ``toe_off_pct`` (mean ``stance_pct`` of the trial from the optional
        ``metrics`` input, NaN without it; drawn as a dotted line), ``device``, ``slope_deg``,
        ``speed_m_s``.

    Raises
    ------
    GaitDataError
        A device x slope (x speed) without a trial (the message names the missing
        condition), several trials for one, or a missing signal.
    """
    figure = THESIS_FIGURE
    curves = study_rows(require_table(inputs, "curves", _COLUMNS, figure=figure), study, name="curves",
                        figure=figure)
    prefixes = {d: _DEVICES.get(d, chr(ord("A") + i)) for i, d in enumerate(devices)}
    series = [{"device": d, "slope_deg": float(s), "speed_m_s": speed_m_s} for d in devices for s in slopes_deg]
    who = series_subject(curves, series, subject, what=f"curves of every device {list(devices)} x slope "
                         f"{[float(s) for s in slopes_deg]}", figure=figure)
    signals = [_signal(stem, per_kg) for stem in _SIGNALS]
    frames = []
    for conditions in series:
        d, s = conditions["device"], conditions["slope_deg"]
        panels = [f"{prefixes[d]}{k}" for k in range(1, len(signals) + 1)]
        frames.append(curve_rows(curves, conditions={"subject": who, **conditions}, signals=signals, panels=panels,
                                 series=format_slope(s), what=f"{d} at slope {s:g} deg", figure=figure))
    return add_toe_off(pd.concat(frames, ignore_index=True), inputs)


def build(data: pd.DataFrame):
    """Draw figure 4.6 from :func:`figure_data`: one row of four panels per device.

    Returns
    -------
    matplotlib.figure.Figure
        Eight axes (A1-A4 / M1-M4).
    """
    rows = list(dict.fromkeys(data["device"].astype(str)))
    layout = [list(dict.fromkeys(data.loc[data["device"].astype(str) == d, "figure_panel"])) for d in rows]
    slopes = data.drop_duplicates("series").sort_values("slope_deg")
    colors = {name: slope_color(v) for name, v in zip(slopes["series"], slopes["slope_deg"])}
    titles = [d[:1].upper() + d[1:] for d in rows]
    return draw_curve_grid(data, layout, colors, row_titles=titles, width_in=7.0, height_in=4.4)
