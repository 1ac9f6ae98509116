"""Thesis figure 3.1, published vs re-derived: ankle K and D of sets A-D from table A.1 and from a reference fit.

Solid: the optimized (untuned) quartics of table A.1 (section 3.2.1), N*m/rad of the thesis's
subject.  Dashed: the discrete fit (eq. 3.2-3.8, :func:`gaitstats.impedance.reference.discrete_set_fits`)
of the same sets to one condition of the configured reference (by default the Schwartz 2008
Free group, typically developing **children**), per kg times ``mass_kg``, each at that
condition's own toe off.  Made from ``results/impedance/discrete_fits.csv``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.figures._rederived import REDERIVED_STYLE, coeffs
from gaitstats.figures._style import COLORS, figure_style, new_figure
from gaitstats.impedance import published

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_1_ankle_impedance_by_set_rederived"
THESIS_FIGURE = "3.1"
TITLE = "Ankle stiffness and damping of sets A-D: table A.1 vs re-derived from the reference (eq. 3.2-3.8)"

_PANELS = {  # parameter -> (figure_panel, axis label, unit, coefficient prefix, per-kg unit)
    "stiffness": ("top", "Ankle stiffness [N·m/rad]", "N·m/rad", "k", "Nm_per_rad_per_kg"),
    "damping": ("bottom", "Ankle damping [N·m·s/rad]", "N·m·s/rad", "d", "Nms_per_rad_per_kg"),
}


def figure_data(inputs, *, mass_kg: float = 70.0, n_points: int = 101) -> pd.DataFrame:
    """Return published and re-derived ankle K(t), D(t) of each set as a long table.

    Parameters
    ----------
    inputs : mapping
        ``{'discrete_fits': DataFrame}`` (``results/impedance/discrete_fits.csv``).
    mass_kg : float
        Body mass, kg, the per-kg fits are multiplied by.
    n_points : int
        Samples over the gait cycle, 0-100 % inclusive; the last instant before each toe off is added.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel``, ``parameter`` ('stiffness', 'damping'), ``set``, ``source``
        ('published': table A.1; 're-derived'), ``condition`` (of the reference; '' for
        published), ``cycle_pct``, ``value``, ``unit`` and ``toe_off_pct``.
    """
    fits = inputs["discrete_fits"]
    stance_end = published.coefficients()["stance_end"]
    base = np.linspace(0.0, 1.0, int(n_points))
    frames = []
    for _, row in fits.iterrows():
        name, phi = row["set"], float(row["stance_end"])
        t_pub = np.union1d(base, [np.nextafter(stance_end, 0.0)])
        t_fit = np.union1d(base, [np.nextafter(phi, 0.0)])
        K, D, _ = published.level_set_parameters(name, t_pub, tuned=False)
        for parameter, (panel, _, unit, prefix, per_kg) in _PANELS.items():
            frames.append(pd.DataFrame({
                "figure_panel": panel, "parameter": parameter, "set": name, "source": "published", "condition": "",
                "cycle_pct": 100.0 * t_pub, "value": K if parameter == "stiffness" else D, "unit": unit,
                "toe_off_pct": 100.0 * stance_end}))
            frames.append(pd.DataFrame({
                "figure_panel": panel, "parameter": parameter, "set": name, "source": "re-derived",
                "condition": str(row["condition"]), "cycle_pct": 100.0 * t_fit,
                "value": mass_kg * published.stance_polynomial(coeffs(row, prefix, per_kg), t_fit, stance_end=phi), "unit": unit,
                "toe_off_pct": 100.0 * phi}))
    return pd.concat(frames, ignore_index=True)


def build(data: pd.DataFrame):
    """Draw the overlay from :func:`figure_data`: stiffness on top, damping below.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes sharing the gait-cycle axis; color = set, solid = table A.1, dashed = re-derived.
    """
    from matplotlib.lines import Line2D

    sets = list(dict.fromkeys(data["set"]))
    condition = data.loc[data["source"] == "re-derived", "condition"].iloc[0]
    with figure_style():
        fig, axes = new_figure(2, 1, width_in=6.5, height_in=4.6, sharex=True)
        for ax, (parameter, (_, label, *_)) in zip(axes[:, 0], _PANELS.items()):
            rows = data[data["parameter"] == parameter]
            for i, name in enumerate(sets):
                for source, style in (("published", "-"), ("re-derived", REDERIVED_STYLE)):
                    curve = rows[(rows["set"] == name) & (rows["source"] == source)]
                    ax.plot(curve["cycle_pct"], curve["value"], color=COLORS[i], linestyle=style)
            for source in ("published", "re-derived"):
                toe_off = float(rows.loc[rows["source"] == source, "toe_off_pct"].iloc[0])
                ax.axvline(toe_off, color="0.6", linewidth=0.6, linestyle=":")
            ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
            ax.set_ylabel(label)
            ax.set_xlim(0.0, 100.0)
        axes[-1, 0].set_xlabel("Gait cycle [%]")
        handles = [Line2D([], [], color=COLORS[i], label=f"Set {s}") for i, s in enumerate(sets)]
        handles += [Line2D([], [], color="0.3", label="published (table A.1)"),
                    Line2D([], [], color="0.3", linestyle=REDERIVED_STYLE, label=f"re-derived ({condition})")]
        axes[0, 0].legend(handles=handles, loc="upper left", ncols=3, frameon=False)
    return fig
