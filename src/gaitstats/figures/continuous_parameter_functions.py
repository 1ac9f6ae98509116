"""Thesis figure 3.5: continuous control-parameter functions of the ankle and the knee.

Section 3.3 of the dissertation replaces the piecewise-constant reference angles of
section 3.2 by stance polynomials for K(t), D(t) and theta_ref(t) of both joints
(eq. 3.11, coefficients table A.2, optimization bounds table 3.4).  Impedance control
runs in stance only, so K and D are drawn for ``t < 0.63``; panel C joins the stance
reference to the swing reference.  The thesis joins it to healthy swing trajectories
(its reference [45]), which are not published with it; here the swing part is the
controller's own bridge (:func:`gaitstats.impedance.published.swing_bridge` without a trajectory:
a cubic Hermite curve matching the stance polynomial's value and slope at toe-off and
theta_ref(0) at the next heel strike), drawn dashed.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.impedance import published
from gaitstats.figures._style import COLORS, figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_5_continuous_parameter_functions"
THESIS_FIGURE = "3.5"
TITLE = "Continuous stiffness, damping and reference angle of the ankle and knee (table A.2, eq. 3.11)"

_PANELS = {  # parameter -> (figure_panel, axis label, unit)
    "stiffness": ("A", "Stiffness [N·m/rad]", "N·m/rad"),
    "damping": ("B", "Damping [N·m·s/rad]", "N·m·s/rad"),
    "ref_angle": ("C", "Reference angle [deg]", "deg"),
}
_JOINT_COLORS = {"ankle": COLORS[0], "knee": COLORS[1]}


def figure_data(inputs=None, *, n_points: int = 101) -> pd.DataFrame:
    """Return K(t), D(t) in stance and theta_ref(t) over the cycle of both joints (long table).

    Parameters
    ----------
    inputs : None
        Unused: the figure is made from the published coefficients only.
    n_points : int
        Samples over the gait cycle, 0-100 % inclusive; the last instant before toe off
        (``nextafter(0.63, 0)``) is added so that the stance curves end at toe off.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` ('A', 'B', 'C'), ``parameter`` ('stiffness',
        'damping', 'ref_angle'), ``joint`` ('ankle', 'knee'), ``phase`` ('stance' for
        ``t < 0.63``, 'swing' after; stiffness and damping have stance rows only),
        ``cycle_pct`` (0-100), ``value`` and ``unit`` ('N·m/rad', 'N·m·s/rad', 'deg';
        dorsiflexion and knee flexion positive).
    """
    if int(n_points) < 2:
        raise ValueError(f"n_points must be 2 or more; got {n_points}.")
    stance_end = published.coefficients()["stance_end"]
    # the last stance instant, so that the stance curves reach toe off
    t = np.union1d(np.linspace(0.0, 1.0, int(n_points)), [np.nextafter(stance_end, 0.0)])
    stance = t < stance_end
    phase = np.where(stance, "stance", "swing")
    frames = []
    for joint in published.JOINTS:
        stiffness, damping, ref_rad = published.continuous_parameters(joint, t)
        for parameter, values, keep in (("stiffness", stiffness, stance), ("damping", damping, stance),
                                        ("ref_angle", np.rad2deg(ref_rad), np.ones_like(stance))):
            panel, _, unit = _PANELS[parameter]
            frames.append(pd.DataFrame({
                "figure_panel": panel, "parameter": parameter, "joint": joint, "phase": phase[keep],
                "cycle_pct": 100.0 * t[keep], "value": values[keep], "unit": unit,
            }))
    return pd.concat(frames, ignore_index=True)


def build(data: pd.DataFrame):
    """Draw figure 3.5 from :func:`figure_data`: (A) stiffness, (B) damping, (C) reference angle.

    Parameters
    ----------
    data : pandas.DataFrame
        The table returned by :func:`figure_data`.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes sharing the gait-cycle axis; color = joint; the swing part of the
        reference angle is dashed and starts from the last stance sample.
    """
    from matplotlib.lines import Line2D

    swing_start = float(data.loc[data["phase"] == "swing", "cycle_pct"].min())
    with figure_style():
        fig, axes = new_figure(3, 1, width_in=6.5, height_in=6.0, sharex=True)
        for ax, (parameter, (panel, label, _)) in zip(axes[:, 0], _PANELS.items()):
            rows = data[data["parameter"] == parameter]
            for joint, color in _JOINT_COLORS.items():
                curve = rows[rows["joint"] == joint].sort_values("cycle_pct")
                stance = curve[curve["phase"] == "stance"]
                ax.plot(stance["cycle_pct"], stance["value"], color=color)
                swing = curve[curve["phase"] == "swing"]
                if not swing.empty:
                    joined = pd.concat([stance.tail(1), swing])
                    ax.plot(joined["cycle_pct"], joined["value"], color=color, linestyle="--")
            ax.axvspan(swing_start, 100.0, color="0.93", zorder=0, linewidth=0)
            ax.text(0.99, 0.95, "swing", transform=ax.transAxes, ha="right", va="top", fontsize=7, color="0.4")
            ax.set_ylabel(label)
            ax.set_title(panel, loc="left", fontweight="bold")
            ax.set_xlim(0.0, 100.0)
        axes[-1, 0].set_xlabel("Gait cycle [%]")
        handles = [Line2D([], [], color=color, label=joint.capitalize()) for joint, color in _JOINT_COLORS.items()]
        handles += [Line2D([], [], color="0.3", label="stance (table A.2)"),
                    Line2D([], [], color="0.3", linestyle="--", label="swing reference (cubic bridge)")]
        fig.legend(handles=handles, loc="outside upper center", ncols=4, frameon=False)
    return fig
