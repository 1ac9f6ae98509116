"""Thesis figure A.2: joint-parameter functions of the sloped-walking controller across slopes.

Appendix A.2 of the dissertation shows (A) ankle stiffness, (B) knee stiffness and
(C) knee damping at the slopes of the experiments.  Here they are rebuilt from the basis
functions (table A.3) and their weights (table 4.2) with eq. 4.10-4.11, through
:func:`gaitstats.impedance.published.slope_parameters`: the polynomials until toe off and their
constant terms after it (eq. 4.1-4.2).  By default the functions are per kg of body
mass and untuned (``alpha = beta = 1``, ``gamma = 0``), as the optimization produced
them; given ``mass_kg`` they are the tuned functions of section 4.5 for that mass.

The controller's states end at the same phases (0.13, 0.40, 0.63) on every slope
(:func:`gaitstats.impedance.published.slope_state_bounds`; section 4.7 names slope-dependent toe-off
timing as future work).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.impedance import published
from gaitstats.figures._curves import format_slope, slope_color
from gaitstats.figures._style import figure_style, new_figure

__all__ = ["NAME", "SLOPES_DEG", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "figA_2_joint_parameters_across_slopes"
THESIS_FIGURE = "A.2"
TITLE = "Ankle stiffness, knee stiffness and knee damping at slopes -10 to +10 deg (eq. 4.10-4.11)"

#: Slopes drawn, deg (upslope +): those of table 4.1.
SLOPES_DEG = (-10.0, -5.0, 0.0, 5.0, 10.0)

_PANELS = (  # (figure_panel, joint, parameter, quantity in the axis label, unit N*m based)
    ("A", "ankle", "stiffness", "Ankle stiffness", "N·m/rad"),
    ("B", "knee", "stiffness", "Knee stiffness", "N·m/rad"),
    ("C", "knee", "damping", "Knee damping", "N·m·s/rad"),
)


def figure_data(inputs=None, *, n_points: int = 101, slopes_deg=SLOPES_DEG, mass_kg: float | None = None
                ) -> pd.DataFrame:
    """Return ankle K, knee K and knee D over the gait cycle at each slope (long table).

    Parameters
    ----------
    inputs : None
        Unused: the figure is made from the published coefficients only.
    n_points : int
        Samples over the gait cycle, 0-100 % inclusive; the last instant before each
        slope's toe off is added so that the step to the swing constant is drawn vertical.
    slopes_deg : sequence of float
        Slope angles psi, deg, within -10 to +10 (the range of tables 4.1-4.2).
    mass_kg : float or None
        None: per-kg, untuned functions (units per kg).  A body mass, kg: the tuned
        functions of section 4.5 (alpha = 1, 0.67 downslope; beta = 1; gamma = 50) for it.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` ('A', 'B', 'C'), ``joint``, ``parameter`` ('stiffness',
        'damping'), ``slope_deg``, ``variant`` ('per_kg_untuned' or 'tuned'),
        ``mass_kg`` (NaN per kg), ``cycle_pct`` (0-100), ``value``, ``unit``
        ('N·m/rad/kg', 'N·m·s/rad/kg', or without '/kg') and ``toe_off_pct``.

    Raises
    ------
    ValueError
        For a slope outside the tabulated range or a mass that is not positive.
    """
    if int(n_points) < 2:
        raise ValueError(f"n_points must be 2 or more; got {n_points}.")
    tabulated = published.coefficients()["slopes"]["reference_angles_deg"]["slopes_deg"]
    low, high = float(min(tabulated)), float(max(tabulated))
    bad = [float(s) for s in slopes_deg if not low <= float(s) <= high]
    if bad:
        raise ValueError(f"slopes_deg must lie within the tabulated {low:g} to {high:g} deg; got {bad}.")
    if mass_kg is not None and not (np.isfinite(mass_kg) and mass_kg > 0):
        raise ValueError(f"mass_kg must be a positive body mass in kg (or None for per kg); got {mass_kg}.")
    tuned = mass_kg is not None
    frames = []
    for slope in slopes_deg:
        toe_off = published.slope_state_bounds(slope_deg=float(slope))[2]
        t = np.union1d(np.linspace(0.0, 1.0, int(n_points)), [np.nextafter(toe_off, 0.0)])
        params = {joint: published.slope_parameters(joint, t, slope_deg=float(slope),
                                                     mass_kg=1.0 if mass_kg is None else float(mass_kg), tuned=tuned)
                  for joint in published.JOINTS}
        for panel, joint, parameter, _, unit in _PANELS:
            stiffness, damping, _ = params[joint]
            frames.append(pd.DataFrame({
                "figure_panel": panel, "joint": joint, "parameter": parameter, "slope_deg": float(slope),
                "variant": "tuned" if tuned else "per_kg_untuned",
                "mass_kg": float(mass_kg) if tuned else np.nan, "cycle_pct": 100.0 * t,
                "value": stiffness if parameter == "stiffness" else damping,
                "unit": unit if tuned else f"{unit}/kg", "toe_off_pct": 100.0 * toe_off,
            }))
    return pd.concat(frames, ignore_index=True)


def build(data: pd.DataFrame):
    """Draw figure A.2 from :func:`figure_data`: (A) ankle K, (B) knee K, (C) knee D.

    Parameters
    ----------
    data : pandas.DataFrame
        The table returned by :func:`figure_data`.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes sharing the gait-cycle axis; one line per slope, in the slope colors
        of the chapter 4 figures (:func:`gaitstats.figures._curves.slope_color`).
    """
    slopes = sorted(dict.fromkeys(data["slope_deg"]))
    tuned = bool((data["variant"] == "tuned").any())
    with figure_style():
        fig, axes = new_figure(3, 1, width_in=6.5, height_in=6.0, sharex=True)
        for ax, (panel, joint, parameter, quantity, _) in zip(axes[:, 0], _PANELS):
            rows = data[(data["joint"] == joint) & (data["parameter"] == parameter)]
            for slope in slopes:
                curve = rows[rows["slope_deg"] == slope].sort_values("cycle_pct")
                ax.plot(curve["cycle_pct"], curve["value"], color=slope_color(slope), label=format_slope(slope))
            ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
            ax.set_ylabel(f"{quantity} [{rows['unit'].iloc[0]}]")
            ax.set_title(panel, loc="left", fontweight="bold")
            ax.set_xlim(0.0, 100.0)
        axes[-1, 0].set_xlabel("Gait cycle [%]")
        handles, labels = axes[0, 0].get_legend_handles_labels()
        note = (f"tuned as in section 4.5 for {data['mass_kg'].iloc[0]:g} kg" if tuned
                else "per kg body mass, untuned")
        fig.legend(handles, labels, loc="outside upper center", ncols=len(labels), frameon=False,
                   title=f"Slope; {note}")
    return fig
