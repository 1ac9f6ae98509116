"""Thesis figure 3.3: ankle angle, torque and power of reference-angle sets A-D.

Section 3.2.4 of the dissertation compares the four discrete reference-angle sets of
table 3.1 on the ankle of AMPRO II: (A) angle, (B) torque, (C) power over the gait
cycle, each the mean of 15-20 consecutive cycles with a +-1 SD band.  The torque panel
enlarges the two instants where the reference angle of set A (and B) switches, foot
drop (13 % of the cycle) and heel off (40 %), where section 3.2.4.2 notes abrupt torque
changes.  The curves come unchanged from the pipeline's ``curves`` table of the
``reference_angle_sets`` study, one trial per set.
"""

from __future__ import annotations

import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._curves import (
    SIGNAL_LABELS, add_toe_off, curve_rows, draw_curves, label_panel, legend_label, one_subject,
    require_table, study_rows, subjects_with, toe_off_handle,
)
from gaitstats.figures._style import COLORS, figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_3_ankle_curves_by_set"
THESIS_FIGURE = "3.3"
TITLE = "Ankle angle, torque and power with reference-angle sets A-D (mean ± 1 SD; §3.2.4)"

#: figure_panel -> signal stem (``_per_kg`` is added to torque and power unless ``per_kg=False``).
_PANELS = {"A": "ankle_angle_deg", "B": "ankle_moment_Nm", "C": "ankle_power_W"}
#: Enlarged torque windows, % of the gait cycle: (name, centre, half-width, inset position
#: [x0, y0, width, height] in axes fractions; placed where the stance torque is small).
ZOOMS = (("foot drop", 13.0, 5.0, (0.10, 0.52, 0.22, 0.43)), ("heel off", 40.0, 5.0, (0.72, 0.52, 0.22, 0.43)))
_SETS = ("A", "B", "C", "D")
_COLUMNS = ("subject", "trial", "set", "signal", "cycle_pct", "mean", "sd", "n_cycles")


def _signal(stem: str, per_kg: bool) -> str:
    return f"{stem}_per_kg" if per_kg and not stem.endswith("_deg") else stem


def figure_data(inputs, *, study: str | None = "reference_angle_sets", sets=_SETS, subject=None,
                per_kg: bool = True) -> pd.DataFrame:
    """Select the ankle curves of each reference-angle set.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"curves": <curves table>}`` (columns ``subject, trial, study, set, signal,
        cycle_pct, mean, sd, n_cycles``).
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    sets : sequence of str
        The ``set`` levels to draw, in legend order.
    subject : str, optional
        Subject to draw when several have all the sets.
    per_kg : bool
        Torque in N·m/kg and power in W/kg (True) or N·m and W.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` (A angle, B torque, C power), ``signal``, ``series``
        ('Set A'...), ``subject``, ``trial``, ``cycle_pct``, ``mean``, ``sd``,
        ``n_cycles``, ``toe_off_pct`` (mean ``stance_pct`` of the trial from the optional
        ``metrics`` input, NaN without it; drawn as a dotted line), ``set``.

    Raises
    ------
    GaitDataError
        A set, a signal or the study is missing, or one set has several trials.
    """
    figure = THESIS_FIGURE
    curves = require_table(inputs, "curves", _COLUMNS, figure=figure)
    curves = study_rows(curves, study, name="curves", figure=figure)
    sets = [str(s) for s in sets]
    candidates = subjects_with(curves, {"set": sets})
    if subject is None and not candidates:
        for s in sets:  # name the first missing set
            if not (curves["set"].astype(str) == s).any():
                raise GaitDataError(f"figure {figure}: no curves of set = {s!r}; the table holds sets "
                                    f"{sorted(curves['set'].dropna().astype(str).unique())}.")
    who = one_subject(candidates, subject, what=f"curves of every set {sets}", figure=figure)
    signals = [_signal(stem, per_kg) for stem in _PANELS.values()]
    frames = [curve_rows(curves, conditions={"subject": who, "set": s}, signals=signals, panels=list(_PANELS),
                         series=f"Set {s}", what=f"set {s}", figure=figure) for s in sets]
    return add_toe_off(pd.concat(frames, ignore_index=True), inputs)


def build(data: pd.DataFrame):
    """Draw figure 3.3 from :func:`figure_data`: angle, torque (with two insets), power.

    Returns
    -------
    matplotlib.figure.Figure
        Three main axes (A, B, C) and two inset axes in B.
    """
    from matplotlib.lines import Line2D

    series = list(dict.fromkeys(data["series"]))
    colors = {name: COLORS[i % len(COLORS)] for i, name in enumerate(series)}
    with figure_style():
        fig, axes = new_figure(3, 1, width_in=5.0, height_in=6.6, sharex=True)
        for ax, panel in zip(axes[:, 0], _PANELS):
            rows = data[data["figure_panel"] == panel]
            draw_curves(ax, rows, colors, label=False)
            ax.set_ylabel(SIGNAL_LABELS.get(rows["signal"].iloc[0], rows["signal"].iloc[0]))
            label_panel(ax, panel)
        axes[-1, 0].set_xlabel("Gait cycle [%]")
        handles = [Line2D([], [], color=colors[name], label=legend_label(data, name)) for name in series]
        handles += toe_off_handle(data)
        fig.legend(handles=handles, loc="outside upper center", ncols=3, frameon=False)
        torque_ax = axes[1, 0]
        torque = data[data["figure_panel"] == "B"]
        for name, centre, half, where in ZOOMS:
            inset = torque_ax.inset_axes(list(where))
            window = torque[(torque["cycle_pct"] >= centre - half) & (torque["cycle_pct"] <= centre + half)]
            draw_curves(inset, window, colors, label=False)
            inset.set_xlim(centre - half, centre + half)
            inset.set_xticks([centre - half, centre, centre + half])
            lo = (window["mean"] - window["sd"].fillna(0)).min()
            hi = (window["mean"] + window["sd"].fillna(0)).max()
            pad = 0.08 * (hi - lo) if hi > lo else 0.05
            inset.set_ylim(lo - pad, hi + pad)
            inset.axvline(centre, color="0.5", linewidth=0.6, linestyle=":")
            inset.set_title(f"{name} ({centre:g} %)", fontsize=6, pad=2)
            inset.tick_params(labelsize=5.5, length=2)
            torque_ax.indicate_inset_zoom(inset, edgecolor="0.5", linewidth=0.6)
    return fig
