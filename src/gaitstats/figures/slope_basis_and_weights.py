"""Thesis figure 4.2: basis joint-parameter functions and their weights against slope.

Section 4.2.2 of the dissertation reduces the stiffness and damping functions optimized
for each slope to two principal components per joint and parameter (coefficients per kg
of body mass, table A.3) whose weights are functions of the slope angle psi (table 4.2);
eq. 4.10-4.11 combine them.  Left column (A1-D1): the basis polynomials over stance
(ankle stiffness, ankle damping, knee stiffness, knee damping); right column (A2-D2):
their weights from -10 to +10 deg.  The ankle weights w_K1 and w_D1 act on downslopes
only and are 0 from psi = 0 on, so w_K1 steps at 0 deg.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.impedance import published
from gaitstats.figures._style import COLORS, figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig4_2_slope_basis_and_weights"
THESIS_FIGURE = "4.2"
TITLE = "Basis stiffness and damping functions per kg (table A.3) and their slope weights (table 4.2)"

_ROWS = (  # (panel letter, joint, parameter, weight prefix, unit per kg, axis label)
    ("A", "ankle", "stiffness", "w_K", "N·m/rad/kg", "Ankle stiffness\n[N·m/rad/kg]"),
    ("B", "ankle", "damping", "w_D", "N·m·s/rad/kg", "Ankle damping\n[N·m·s/rad/kg]"),
    ("C", "knee", "stiffness", "w_K", "N·m/rad/kg", "Knee stiffness\n[N·m/rad/kg]"),
    ("D", "knee", "damping", "w_D", "N·m·s/rad/kg", "Knee damping\n[N·m·s/rad/kg]"),
)
_COMPONENT_COLORS = {1: COLORS[0], 2: COLORS[1]}


def _slope_range_deg() -> tuple[float, float]:
    slopes = published.coefficients()["slopes"]["reference_angles_deg"]["slopes_deg"]
    return float(min(slopes)), float(max(slopes))


def figure_data(inputs=None, *, n_points: int = 101, n_slopes: int = 81) -> pd.DataFrame:
    """Return the basis functions (stance) and their weights (slope) as one long table.

    Parameters
    ----------
    inputs : None
        Unused: the figure is made from the published coefficients only.
    n_points : int
        Samples over the gait cycle, 0-100 % inclusive; those in stance (``t < 0.63``)
        are kept, plus the last instant before toe off.
    n_slopes : int
        Slope samples from -10 to +10 deg inclusive (the range of table 4.1); the
        largest float below 0 is added so that the step of the downslope-only ankle
        weights is drawn vertical.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` ('A1'-'D1': basis functions, 'A2'-'D2': weights),
        ``joint``, ``parameter`` ('stiffness', 'damping'), ``quantity`` ('basis' or
        'weight'), ``component`` (1 or 2), ``series`` ('Comp1', 'Comp2', 'w_K1', ...),
        ``cycle_pct`` (basis rows; NaN for weights), ``slope_deg`` (weight rows; NaN for
        basis), ``value`` and ``unit`` ('N·m/rad/kg', 'N·m·s/rad/kg', or '1' for weights).
    """
    if int(n_points) < 2 or int(n_slopes) < 2:
        raise ValueError(f"n_points and n_slopes must be 2 or more; got {n_points} and {n_slopes}.")
    c = published.coefficients()
    stance_end = c["stance_end"]
    t = np.linspace(0.0, 1.0, int(n_points))
    t = np.union1d(t[t < stance_end], [np.nextafter(stance_end, 0.0)])
    low, high = _slope_range_deg()
    psi = np.union1d(np.linspace(low, high, int(n_slopes)), [np.nextafter(0.0, -1.0)])
    frames = []
    for letter, joint, parameter, prefix, unit, _ in _ROWS:
        basis = c["slopes"]["basis_coeffs_per_kg"][joint][parameter]
        weights = [published.slope_weights(joint, slope_deg=float(p)) for p in psi]
        for component in (1, 2):
            frames.append(pd.DataFrame({
                "figure_panel": f"{letter}1", "joint": joint, "parameter": parameter, "quantity": "basis",
                "component": component, "series": f"Comp{component}", "cycle_pct": 100.0 * t,
                "slope_deg": np.nan, "value": published.polynomial(basis[f"comp{component}"], t), "unit": unit,
            }))
            name = f"{prefix}{component}"
            frames.append(pd.DataFrame({
                "figure_panel": f"{letter}2", "joint": joint, "parameter": parameter, "quantity": "weight",
                "component": component, "series": name, "cycle_pct": np.nan, "slope_deg": psi,
                "value": [w[name] for w in weights], "unit": "1",
            }))
    return pd.concat(frames, ignore_index=True)


def build(data: pd.DataFrame):
    """Draw figure 4.2 from :func:`figure_data`: basis functions left, weights right.

    Parameters
    ----------
    data : pandas.DataFrame
        The table returned by :func:`figure_data`.

    Returns
    -------
    matplotlib.figure.Figure
        Eight axes, four rows (ankle K, ankle D, knee K, knee D) by two columns; color =
        component (the weight of component 1 has the color of component 1).
    """
    with figure_style():
        fig, axes = new_figure(4, 2, width_in=6.5, height_in=7.6, sharex="col")
        for row, (letter, joint, parameter, prefix, _, label) in enumerate(_ROWS):
            left, right = axes[row]
            for component, color in _COMPONENT_COLORS.items():
                rows = data[(data["joint"] == joint) & (data["parameter"] == parameter)
                            & (data["component"] == component)]
                basis = rows[rows["quantity"] == "basis"].sort_values("cycle_pct")
                left.plot(basis["cycle_pct"], basis["value"], color=color, label=f"Comp. {component}")
                weight = rows[rows["quantity"] == "weight"].sort_values("slope_deg")
                symbol = prefix[2]
                right.plot(weight["slope_deg"], weight["value"], color=color,
                           label=f"$w_{{{symbol}{component}}}(\\psi)$")
            for ax, panel in ((left, f"{letter}1"), (right, f"{letter}2")):
                ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
                ax.set_title(panel, loc="left", fontweight="bold")
                ax.legend(loc="best", frameon=False)
            left.set_ylabel(label)
            right.set_ylabel("Weight [–]")
        axes[-1, 0].set_xlim(0.0, float(data["cycle_pct"].max()))
        axes[-1, 1].set_xlim(float(data["slope_deg"].min()), float(data["slope_deg"].max()))
        axes[-1, 1].set_xticks(np.linspace(*axes[-1, 1].get_xlim(), 5))
        axes[-1, 0].set_xlabel("Gait cycle (stance) [%]")
        axes[-1, 1].set_xlabel("Slope [deg]")
    return fig
