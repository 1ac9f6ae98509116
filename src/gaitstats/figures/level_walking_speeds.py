"""Thesis figure 4.5: the amputee's level walking with AMPRO II at two speeds.

Section 4.5.1 of the dissertation shows the amputee walking on level ground with AMPRO II
at the slope-study speed (0.54 m/s) and faster (0.72 m/s): panels A1 and A2 are the
ankle, K1 and K2 the knee.  The thesis text discusses the ankle angle (more terminal
stance dorsiflexion and toe-off plantarflexion at the higher speed); here A1/K1 are the
angles and A2/K2 the torques (internal joint moments) of the ankle and the knee, each the
mean of the analysed cycles (10 in the thesis) with a +-1 SD band.  The curves come
unchanged from the pipeline's ``curves`` table of the ``slopes`` study, selected by
device, slope and speed.
"""

from __future__ import annotations

import pandas as pd

from gaitstats.figures._curves import (
    add_toe_off, curve_rows, draw_curve_grid, require_table, series_subject, study_rows,
)
from gaitstats.figures._style import COLORS

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig4_5_level_walking_speeds"
THESIS_FIGURE = "4.5"
TITLE = "Amputee, level walking with AMPRO II at two speeds: ankle (A1, A2) and knee (K1, K2) angle and torque"

_PANELS = {"A1": "ankle_angle_deg", "A2": "ankle_moment_Nm", "K1": "knee_angle_deg", "K2": "knee_moment_Nm"}
_LAYOUT = [["A1", "A2"], ["K1", "K2"]]
_COLUMNS = ("subject", "trial", "device", "slope_deg", "speed_m_s", "signal", "cycle_pct", "mean", "sd", "n_cycles")


def _signal(stem: str, per_kg: bool) -> str:
    return f"{stem}_per_kg" if per_kg and not stem.endswith("_deg") else stem


def speed_label(speed_m_s: float) -> str:
    """Legend text of a walking speed: ``0.54 m/s``."""
    return f"{float(speed_m_s):.2f} m/s"


def figure_data(inputs, *, study: str | None = "slopes", device: str = "AMPRO II", slope_deg: float = 0.0,
                speeds_m_s=(0.54, 0.72), subject=None, per_kg: bool = True) -> pd.DataFrame:
    """Select the ankle and knee curves of level walking at each speed.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"curves": <curves table>}`` with ``device``, ``slope_deg`` and ``speed_m_s``.
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    device : str
        ``device`` level (the powered prosthesis).
    slope_deg : float
        Treadmill slope, degrees (0: level).
    speeds_m_s : sequence of float
        Walking speeds, m/s, in legend order.
    subject : str, optional
        Subject to draw when several have every speed.
    per_kg : bool
        Torques in N·m/kg (True) or N·m.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` (A1 ankle angle, A2 ankle torque, K1 knee angle, K2
        knee torque), ``signal``, ``series`` ('0.54 m/s'...), ``subject``, ``trial``,
        ``cycle_pct``, ``mean``, ``sd``, ``n_cycles``, ``device``, ``slope_deg``,
        ``speed_m_s``, ``toe_off_pct`` (mean ``stance_pct`` of the trial from the optional
        ``metrics`` input, NaN without it; drawn as a dotted line).

    Raises
    ------
    GaitDataError
        No trial at one of the speeds (the message names it), several trials for one
        speed, or a missing signal.
    """
    figure = THESIS_FIGURE
    curves = study_rows(require_table(inputs, "curves", _COLUMNS, figure=figure), study, name="curves",
                        figure=figure)
    series = [{"device": device, "slope_deg": float(slope_deg), "speed_m_s": float(v)} for v in speeds_m_s]
    who = series_subject(curves, series, subject, what="level walking curves", figure=figure)
    signals = [_signal(stem, per_kg) for stem in _PANELS.values()]
    frames = [curve_rows(curves, conditions={"subject": who, **conditions}, signals=signals, panels=list(_PANELS),
                         series=speed_label(conditions["speed_m_s"]),
                         what=f"{device} at {conditions['speed_m_s']:g} m/s, slope {slope_deg:g} deg", figure=figure)
              for conditions in series]
    return add_toe_off(pd.concat(frames, ignore_index=True), inputs)


def build(data: pd.DataFrame):
    """Draw figure 4.5 from :func:`figure_data`: ankle panels on top, knee below.

    Returns
    -------
    matplotlib.figure.Figure
        Four axes (A1, A2 / K1, K2).
    """
    series = list(dict.fromkeys(data["series"]))
    colors = {name: COLORS[i % len(COLORS)] for i, name in enumerate(series)}
    return draw_curve_grid(data, _LAYOUT, colors, width_in=6.0, height_in=4.6)
