"""Thesis figure 3.7: ankle and knee curves and vertical GRF, discrete vs continuous control.

Section 3.3.4 of the dissertation compares the *discrete* reference-angle scheme (three
stance states, as set A) with the *continuous* one (stance polynomials, eq. 3.11) on the
amputee walking with AMPRO II: ankle and knee angle, torque and power and the vertical
ground reaction force of the prosthetic side over the gait cycle, the mean of 30 cycles
with a +-1 SD band.  The curves come unchanged from the pipeline's ``curves`` table of the
``continuous_vs_discrete`` study, one trial per scheme.
"""

from __future__ import annotations

import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._curves import (
    CONTROLLER_COLORS, SIGNAL_LABELS, add_toe_off, curve_rows, draw_curves, label_panel, legend_label,
    one_subject, require_table, study_rows, subjects_with, toe_off_handle,
)
from gaitstats.figures._style import figure_style

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_7_discrete_vs_continuous_curves"
THESIS_FIGURE = "3.7"
TITLE = "Ankle and knee angle, torque and power and vertical GRF, discrete vs continuous control (mean ± 1 SD; §3.3.4)"

#: figure_panel -> signal stem, laid out as columns ankle | knee and rows angle, torque, power; G below.
_PANELS = {
    "A": "ankle_angle_deg", "B": "knee_angle_deg",
    "C": "ankle_moment_Nm", "D": "knee_moment_Nm",
    "E": "ankle_power_W", "F": "knee_power_W",
    "G": "grf_vertical",
}
_MOSAIC = [["A", "B"], ["C", "D"], ["E", "F"], ["G", "G"]]
_SCHEMES = ("discrete", "continuous")
_COLUMNS = ("subject", "trial", "controller", "signal", "cycle_pct", "mean", "sd", "n_cycles")


def _signal(stem: str, per_kg: bool) -> str:
    if stem == "grf_vertical":
        return "grf_vertical_BW" if per_kg else "grf_vertical_N"
    return f"{stem}_per_kg" if per_kg and not stem.endswith("_deg") else stem


def figure_data(inputs, *, study: str | None = "continuous_vs_discrete", schemes=_SCHEMES, subject=None,
                per_kg: bool = True) -> pd.DataFrame:
    """Select the ankle, knee and GRF curves of each control scheme.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"curves": <curves table>}`` with a ``controller`` condition column.
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    schemes : sequence of str
        ``controller`` levels, in legend order.
    subject : str, optional
        Subject to draw when several have every scheme.
    per_kg : bool
        Torque in N·m/kg, power in W/kg and GRF in body weights (True), or N·m, W, N.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` (A ankle angle, B knee angle, C ankle torque, D knee
        torque, E ankle power, F knee power, G vertical GRF), ``signal``, ``series``
        ('Discrete', 'Continuous'), ``subject``, ``trial``, ``cycle_pct``, ``mean``,
        ``sd``, ``n_cycles``, ``controller``, ``toe_off_pct`` (mean ``stance_pct`` of the trial
        from the optional ``metrics`` input, NaN without it; drawn as a dotted line).

    Raises
    ------
    GaitDataError
        A scheme, a signal or the study is missing, or one scheme has several trials.
    """
    figure = THESIS_FIGURE
    curves = require_table(inputs, "curves", _COLUMNS, figure=figure)
    curves = study_rows(curves, study, name="curves", figure=figure)
    schemes = [str(s) for s in schemes]
    for s in schemes:
        if not (curves["controller"].astype(str) == s).any():
            raise GaitDataError(f"figure {figure}: no curves with controller = {s!r}; the table holds "
                                f"{sorted(curves['controller'].dropna().astype(str).unique())}.")
    who = one_subject(subjects_with(curves, {"controller": schemes}), subject,
                      what=f"curves of every controller {schemes}", figure=figure)
    signals = [_signal(stem, per_kg) for stem in _PANELS.values()]
    frames = [curve_rows(curves, conditions={"subject": who, "controller": s}, signals=signals,
                         panels=list(_PANELS), series=s.capitalize(), what=f"controller {s}", figure=figure)
              for s in schemes]
    return add_toe_off(pd.concat(frames, ignore_index=True), inputs)


def build(data: pd.DataFrame):
    """Draw figure 3.7 from :func:`figure_data`.

    Returns
    -------
    matplotlib.figure.Figure
        Seven axes: ankle (left) and knee (right) angle, torque, power, and the vertical
        GRF across the bottom.
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    series = list(dict.fromkeys(data["series"]))
    colors = {name: CONTROLLER_COLORS.get(name.lower(), "0.3") for name in series}
    with figure_style():
        fig = Figure(figsize=(6.5, 7.6))
        axes = fig.subplot_mosaic(_MOSAIC, sharex=True, height_ratios=[1, 1, 1, 0.9])
        for panel, ax in axes.items():
            rows = data[data["figure_panel"] == panel]
            draw_curves(ax, rows, colors, label=False)
            ax.set_ylabel(SIGNAL_LABELS.get(rows["signal"].iloc[0], rows["signal"].iloc[0]))
            label_panel(ax, panel)
        for panel in ("A", "B"):
            axes[panel].set_title("Ankle" if panel == "A" else "Knee", fontweight="bold")
        for panel in ("E", "F", "G"):
            axes[panel].set_xlabel("Gait cycle [%]")
            axes[panel].tick_params(labelbottom=True)
        handles = [Line2D([], [], color=colors[name], label=legend_label(data, name)) for name in series]
        handles += toe_off_handle(data)
        axes["G"].legend(handles=handles, loc="upper right", frameon=False)
    return fig
