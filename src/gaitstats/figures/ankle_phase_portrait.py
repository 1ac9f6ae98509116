"""Thesis figure 3.9: ankle phase portraits of the discrete and continuous schemes.

Section 3.3.4 of the dissertation splits the 30-cycle trial of each control scheme into
two halves, treats them as two trajectories from different initial conditions and draws
the ankle phase portrait (angle against angular velocity) of both, with a circle at
each cycle's toe-off.  How fast the toe-off points of the two halves approach each
other is the Kantz estimate of the largest Lyapunov exponent (thesis: -0.0428 per cycle
discrete, -0.1059 continuous), printed in each panel with its 95 % confidence interval.

The trajectories and toe-off points are the pipeline's ``portrait`` table (rows with
``is_toe_off = 1`` are the toe-off instants); the exponent is its ``lyapunov`` table,
both unchanged.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._curves import one_subject, require_table, select_rows, study_rows, subjects_with
from gaitstats.figures._style import COLORS, figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_9_ankle_phase_portrait"
THESIS_FIGURE = "3.9"
TITLE = "Ankle phase portrait of the two half-trials, discrete vs continuous control, with the Kantz exponent (§3.3.4)"

#: Colour of each half-trial trajectory.
HALF_COLORS = {"A": COLORS[2], "B": COLORS[3]}
_SCHEMES = ("discrete", "continuous")
_PORTRAIT_COLUMNS = ("subject", "trial", "controller", "cycle", "half", "time_s", "ankle_angle_deg",
                     "ankle_velocity_deg_per_s", "is_toe_off")
_LYAPUNOV_COLUMNS = ("subject", "trial", "exponent_per_cycle", "ci95_low", "ci95_high")
#: Columns of :func:`figure_data`, in order.
COLUMNS = ("figure_panel", "series", "controller", "subject", "trial", "cycle", "half", "time_s",
           "ankle_angle_deg", "ankle_velocity_deg_per_s", "is_toe_off", "exponent_per_cycle", "ci95_low",
           "ci95_high", "n_pairs")


def figure_data(inputs, *, study: str | None = "continuous_vs_discrete", schemes=_SCHEMES,
                subject=None) -> pd.DataFrame:
    """Select the phase-portrait samples and the Kantz exponent of each scheme.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``{"portrait": <portrait table>, "lyapunov": <lyapunov table>}``, both with a
        ``controller`` condition column (the exponent is matched by subject and trial).
    study : str or None
        Keep rows of this ``study`` only (None: all rows).
    schemes : sequence of str
        ``controller`` levels, one panel each, left to right.
    subject : str, optional
        Subject to draw when several have every scheme.

    Returns
    -------
    pandas.DataFrame
        :data:`COLUMNS`: the portrait rows of each scheme's trial (``figure_panel`` 'A',
        'B', ...; ``is_toe_off`` 0/1) with that trial's exponent and 95 % CI repeated.

    Raises
    ------
    GaitDataError
        A scheme is missing from either table, a scheme has several trials, a half or
        the toe-off points are missing, or the trial has no exponent.
    """
    figure = THESIS_FIGURE
    portrait = require_table(inputs, "portrait", _PORTRAIT_COLUMNS, figure=figure)
    lyapunov = require_table(inputs, "lyapunov", _LYAPUNOV_COLUMNS, figure=figure)
    portrait = study_rows(portrait, study, name="portrait", figure=figure)
    lyapunov = study_rows(lyapunov, study, name="lyapunov", figure=figure)
    schemes = [str(s) for s in schemes]
    for s in schemes:
        if not (portrait["controller"].astype(str) == s).any():
            raise GaitDataError(f"figure {figure}: no portrait rows with controller = {s!r}; the table holds "
                                f"{sorted(portrait['controller'].dropna().astype(str).unique())}.")
    who = one_subject(subjects_with(portrait, {"controller": schemes}), subject,
                      what=f"portrait rows of every controller {schemes}", figure=figure)
    frames = []
    for k, s in enumerate(schemes):
        rows = select_rows(portrait, {"subject": who, "controller": s}, what=f"controller {s}", figure=figure)
        trials = rows["trial"].astype(str).unique()
        if len(trials) != 1:
            raise GaitDataError(f"figure {figure}: controller {s!r} (subject {who}) has {len(trials)} portrait "
                                f"trials {sorted(trials)}; expected one.")
        halves = set(rows["half"].astype(str).unique())
        if not {"A", "B"} <= halves:
            raise GaitDataError(f"figure {figure}: controller {s!r}: the portrait needs both halves A and B; "
                                f"found {sorted(halves)}.")
        toe = pd.to_numeric(rows["is_toe_off"], errors="coerce")
        if not toe.isin([0, 1]).all():
            raise GaitDataError(f"figure {figure}: controller {s!r}: is_toe_off must be 0 or 1.")
        if not (toe == 1).any():
            raise GaitDataError(f"figure {figure}: controller {s!r}: no toe-off points (is_toe_off = 1).")
        exponent = lyapunov[(lyapunov["subject"].astype(str) == who) & (lyapunov["trial"].astype(str) == trials[0])]
        if len(exponent) != 1:
            raise GaitDataError(f"figure {figure}: the lyapunov table has {len(exponent)} rows for "
                                f"{who}/{trials[0]} (controller {s!r}); expected one.")
        e = exponent.iloc[0]
        part = rows.assign(figure_panel=chr(ord("A") + k), series=s.capitalize(), is_toe_off=toe.astype(int),
                           exponent_per_cycle=float(e["exponent_per_cycle"]), ci95_low=float(e["ci95_low"]),
                           ci95_high=float(e["ci95_high"]),
                           n_pairs=e["n_pairs"] if "n_pairs" in exponent.columns else np.nan)
        frames.append(part.sort_values(["cycle", "time_s"], kind="stable"))
    return pd.concat(frames, ignore_index=True)[list(COLUMNS)]


def _signed(value: float) -> str:
    return f"{value:.4f}".replace("-", "−")


def build(data: pd.DataFrame):
    """Draw figure 3.9 from :func:`figure_data`: one phase portrait per scheme.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per scheme (shared axes); half A and half B in two colours, toe-off
        instants as circles, the exponent and its 95 % CI in the corner.
    """
    from matplotlib.lines import Line2D

    panels = list(dict.fromkeys(data["figure_panel"]))
    with figure_style():
        fig, axes = new_figure(1, len(panels), width_in=6.5, height_in=3.4, sharex=True, sharey=True)
        for ax, panel in zip(axes[0], panels):
            rows = data[data["figure_panel"] == panel]
            path = rows[rows["is_toe_off"] == 0]
            toe = rows[rows["is_toe_off"] == 1]
            angle = path["ankle_angle_deg"].to_numpy(float)
            velocity = path["ankle_velocity_deg_per_s"].to_numpy(float)
            # one line per cycle of each half, in (half, cycle) order; the arrays, not a frame per cycle
            for (half, _), at in path.groupby(["half", "cycle"], sort=True).indices.items():   # sorted, as groupby
                ax.plot(angle[at], velocity[at], color=HALF_COLORS.get(str(half), "0.4"), linewidth=0.5, alpha=0.55)
            for half, points in toe.groupby("half", sort=True):
                ax.scatter(points["ankle_angle_deg"], points["ankle_velocity_deg_per_s"], s=14, zorder=3,
                           facecolor=HALF_COLORS.get(str(half), "0.4"), edgecolor="black", linewidth=0.5)
            first = rows.iloc[0]
            ax.set_title(str(first["series"]), fontweight="bold")
            ax.text(0.03, 0.97,
                    f"{rows['cycle'].nunique()} cycles\n"
                    f"λ = {_signed(first['exponent_per_cycle'])} per cycle\n"
                    f"95 % CI [{_signed(first['ci95_low'])}, {_signed(first['ci95_high'])}]",
                    transform=ax.transAxes, va="top", ha="left", fontsize=7)
            ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
            ax.set_xlabel("Ankle angle [deg]")
        axes[0, 0].set_ylabel("Ankle velocity [deg/s]")
        handles = [Line2D([], [], color=HALF_COLORS["A"], label="first half (A)"),
                   Line2D([], [], color=HALF_COLORS["B"], label="second half (B)"),
                   Line2D([], [], linestyle="none", marker="o", markerfacecolor="white", markeredgecolor="black",
                          markersize=4, label="toe off")]
        fig.legend(handles=handles, loc="outside lower center", ncols=3, frameon=False)
    return fig
