"""Thesis figure 4.2, published vs re-derived: basis functions of K and D and their weights.

Left column: the two basis functions per joint and parameter over normalised stance, solid
from table A.3 (slopes, section 4.2.2), dashed from the uncentred PCA of the configured
reference's continuous fits (by default the Schwartz 2008 speed groups, typically developing
**children**; :func:`gaitstats.impedance.family.fit_family`).  A basis is determined only up to
sign and scale, so each function is drawn divided by its largest absolute value, the
re-derived one with the sign that agrees with the published one; its weights are multiplied by
the same factor, so weight x basis is unchanged.  Middle column: the published weights against
slope (table 4.2); right column: the re-derived weights against the reference's condition
value (dots) and their fitted weight functions (lines).  Made from
``results/impedance/family_basis.csv`` and ``family_weights.csv``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.figures._rederived import REDERIVED_STYLE
from gaitstats.figures._style import COLORS, figure_style, new_figure
from gaitstats.impedance import published

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig4_2_basis_and_weights_rederived"
THESIS_FIGURE = "4.2"
TITLE = "Basis functions of K and D and their weights: tables A.3 and 4.2 (slope) vs re-derived (reference)"

_ROWS = (  # (panel letter, joint, parameter, table parameter, weight prefix, axis label)
    ("A", "ankle", "stiffness", "K", "w_K", "Ankle K basis\n[normalised]"),
    ("B", "ankle", "damping", "D", "w_D", "Ankle D basis\n[normalised]"),
    ("C", "knee", "stiffness", "K", "w_K", "Knee K basis\n[normalised]"),
    ("D", "knee", "damping", "D", "w_D", "Knee D basis\n[normalised]"),
)


def figure_data(inputs, *, mass_kg: float = 70.0, n_points: int = 101, n_slopes: int = 81) -> pd.DataFrame:
    """Return normalised basis functions and scaled weights, published and re-derived, as a long table.

    Parameters
    ----------
    inputs : mapping
        ``{'family_basis': DataFrame, 'family_weights': DataFrame}`` (``results/impedance/``).
    mass_kg : float
        Unused (both bases are per kg); accepted like the other re-derived figures.
    n_points, n_slopes : int
        Samples of normalised stance (0-100 %) and of slope (-10 to +10 deg).

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` ('A1'-'D1' basis, 'A2'-'D2' published weights, 'A3'-'D3'
        re-derived weights), ``joint``, ``parameter``, ``component``, ``source``, ``quantity``
        ('basis', 'weight', 'weight_function'), ``stance_pct`` (basis rows), ``x`` (slope in
        deg for published weights, condition value for re-derived), ``value`` and ``scale``
        (the largest absolute value of the basis function, per kg, that its row was divided by;
        weights are multiplied by it).
    """
    basis_table, weight_table = inputs["family_basis"], inputs["family_weights"]
    c = published.coefficients()
    phi = c["stance_end"]
    u = np.linspace(0.0, 1.0, int(n_points))
    slopes = c["slopes"]["reference_angles_deg"]["slopes_deg"]
    psi = np.union1d(np.linspace(min(slopes), max(slopes), int(n_slopes)), [np.nextafter(0.0, -1.0)])
    frames = []
    for letter, joint, parameter, symbol, prefix, _ in _ROWS:
        weights_pub = [published.slope_weights(joint, slope_deg=float(p)) for p in psi]
        for component in (1, 2):
            b_pub = published.polynomial(c["slopes"]["basis_coeffs_per_kg"][joint][parameter][f"comp{component}"],
                                         u * phi)
            s_pub = float(np.max(np.abs(b_pub)))
            rows = basis_table[(basis_table["joint"] == joint) & (basis_table["parameter"] == symbol)
                               & (basis_table["component"] == component)].sort_values("stance_u")
            w_rows = weight_table[(weight_table["joint"] == joint) & (weight_table["parameter"] == symbol)
                                  & (weight_table["component"] == component)].sort_values("condition_value")
            common = dict(joint=joint, parameter=parameter, component=component)
            frames.append(pd.DataFrame({"figure_panel": f"{letter}1", **common, "source": "published",
                                        "quantity": "basis", "stance_pct": 100.0 * u, "x": np.nan,
                                        "value": b_pub / s_pub, "scale": s_pub}))
            frames.append(pd.DataFrame({"figure_panel": f"{letter}2", **common, "source": "published",
                                        "quantity": "weight", "stance_pct": np.nan, "x": psi,
                                        "value": [w[f"{prefix}{component}"] * s_pub for w in weights_pub],
                                        "scale": s_pub}))
            if rows.empty:
                continue
            b = np.interp(u, rows["stance_u"], rows["value_per_kg"])
            sign = 1.0 if float(np.dot(b, b_pub)) >= 0 else -1.0
            s = float(np.max(np.abs(b)))
            frames.append(pd.DataFrame({"figure_panel": f"{letter}1", **common, "source": "re-derived",
                                        "quantity": "basis", "stance_pct": 100.0 * u, "x": np.nan,
                                        "value": sign * b / s, "scale": s}))
            for quantity, column in (("weight", "weight"), ("weight_function", "weight_function")):
                frames.append(pd.DataFrame({"figure_panel": f"{letter}3", **common, "source": "re-derived",
                                            "quantity": quantity, "stance_pct": np.nan,
                                            "x": w_rows["condition_value"].to_numpy(dtype=float),
                                            "value": sign * s * w_rows[column].to_numpy(dtype=float), "scale": s}))
    return pd.concat(frames, ignore_index=True)


def build(data: pd.DataFrame):
    """Draw the overlay from :func:`figure_data`: basis | published weights | re-derived weights.

    Returns
    -------
    matplotlib.figure.Figure
        Twelve axes, four rows (ankle K, ankle D, knee K, knee D) by three columns; color = component.
    """
    with figure_style():
        fig, axes = new_figure(4, 3, width_in=7.5, height_in=7.6, sharex="col")
        for row, (letter, joint, parameter, symbol, _, label) in enumerate(_ROWS):
            left, middle, right = axes[row]
            for component in (1, 2):
                color = COLORS[component - 1]
                sel = data[(data["joint"] == joint) & (data["parameter"] == parameter)
                           & (data["component"] == component)]
                for source, style in (("published", "-"), ("re-derived", REDERIVED_STYLE)):
                    basis = sel[(sel["quantity"] == "basis") & (sel["source"] == source)]
                    left.plot(basis["stance_pct"], basis["value"], color=color, linestyle=style,
                              label=f"Comp. {component} ({source})")
                pub = sel[sel["figure_panel"] == f"{letter}2"]
                middle.plot(pub["x"], pub["value"], color=color, label=f"$w_{{{symbol}{component}}}$")
                dots = sel[(sel["figure_panel"] == f"{letter}3") & (sel["quantity"] == "weight")]
                line = sel[(sel["figure_panel"] == f"{letter}3") & (sel["quantity"] == "weight_function")]
                right.plot(dots["x"], dots["value"], "o", color=color, markersize=3)
                right.plot(line["x"], line["value"], color=color, linestyle=REDERIVED_STYLE)
            for ax, panel in ((left, f"{letter}1"), (middle, f"{letter}2"), (right, f"{letter}3")):
                ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
                ax.set_title(panel, loc="left", fontweight="bold")
            left.set_ylabel(label)
            middle.set_ylabel("Weight x scale [per kg]")
            if row == 0:
                left.legend(loc="best", frameon=False, fontsize=6)
                middle.legend(loc="best", frameon=False)
        axes[-1, 0].set_xlabel("Stance [%]")
        axes[-1, 1].set_xlabel("Slope [deg] (published)")
        axes[-1, 2].set_xlabel("Condition value (re-derived) [-]")
    return fig
