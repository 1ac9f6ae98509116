"""Thesis figure 3.1: ankle stiffness and damping of the four reference-angle sets.

Section 3.2.1 of the dissertation shows the optimized ankle stiffness (top) and damping
(bottom) of sets A-D (table 3.1) over the gait cycle; the coefficients are those of
table A.1.  Each curve is the quartic for ``t < 0.63`` and its constant term ``k_0`` /
``d_0`` from toe-off on (eq. 3.2-3.3).  Beside the optimized curves this figure draws the
tuned ones, ``alpha K + gamma`` and ``beta D`` (eq. 3.9-3.10, section 3.2.2.3), which
are what the prosthesis ran.  All values come from :func:`gaitstats.impedance.published.level_set_parameters`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.impedance import published
from gaitstats.figures._style import COLORS, figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_1_ankle_impedance_by_set"
THESIS_FIGURE = "3.1"
TITLE = "Ankle stiffness and damping of reference-angle sets A-D, optimized and tuned (table A.1, eq. 3.9-3.10)"

_PANELS = {  # parameter -> (figure_panel, axis label, unit)
    "stiffness": ("top", "Ankle stiffness [N·m/rad]", "N·m/rad"),
    "damping": ("bottom", "Ankle damping [N·m·s/rad]", "N·m·s/rad"),
}
_VARIANTS = {"optimized": "-", "tuned": "--"}  # variant -> line style
_VARIANT_LABELS = {"optimized": "optimized (table A.1)", "tuned": "tuned (eq. 3.9-3.10)"}


def figure_data(inputs=None, *, n_points: int = 101) -> pd.DataFrame:
    """Return the ankle K(t) and D(t) of sets A-D, optimized and tuned, as a long table.

    Parameters
    ----------
    inputs : None
        Unused: the figure is made from the published coefficients only.
    n_points : int
        Samples over the gait cycle, 0-100 % inclusive (101 gives 1 % steps); the last
        instant before toe off (``nextafter(0.63, 0)``) is added to them.

    Returns
    -------
    pandas.DataFrame
        Columns ``figure_panel`` ('top' or 'bottom'), ``parameter`` ('stiffness' or
        'damping'), ``set`` ('A'-'D'), ``variant`` ('optimized': table A.1; 'tuned':
        eq. 3.9-3.10), ``cycle_pct`` (0-100), ``value``, ``unit`` ('N·m/rad' or 'N·m·s/rad') and ``toe_off_pct`` (63, the end
        of the polynomials).
    """
    if int(n_points) < 2:
        raise ValueError(f"n_points must be 2 or more; got {n_points}.")
    stance_end = published.coefficients()["stance_end"]
    # the last instant before toe off, so that the step to k_0 / d_0 is drawn vertical
    phase = np.union1d(np.linspace(0.0, 1.0, int(n_points)), [np.nextafter(stance_end, 0.0)])
    frames = []
    for set_name in published.LEVEL_SETS:
        for variant in _VARIANTS:
            stiffness, damping, _ = published.level_set_parameters(set_name, phase, tuned=variant == "tuned")
            for parameter, values in (("stiffness", stiffness), ("damping", damping)):
                panel, _, unit = _PANELS[parameter]
                frames.append(pd.DataFrame({
                    "figure_panel": panel, "parameter": parameter, "set": set_name, "variant": variant,
                    "cycle_pct": 100.0 * phase, "value": values, "unit": unit,
                    "toe_off_pct": 100.0 * stance_end,
                }))
    return pd.concat(frames, ignore_index=True)


def build(data: pd.DataFrame):
    """Draw figure 3.1 from :func:`figure_data`: stiffness on top, damping below.

    Parameters
    ----------
    data : pandas.DataFrame
        The table returned by :func:`figure_data`.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes sharing the gait-cycle axis; color = set, line style = variant.
    """
    from matplotlib.lines import Line2D

    sets = list(dict.fromkeys(data["set"]))
    toe_off_pct = float(data["toe_off_pct"].iloc[0])
    with figure_style():
        fig, axes = new_figure(2, 1, width_in=6.5, height_in=4.6, sharex=True)
        for ax, (parameter, (_, label, _)) in zip(axes[:, 0], _PANELS.items()):
            rows = data[data["parameter"] == parameter]
            for i, set_name in enumerate(sets):
                for variant, style in _VARIANTS.items():
                    curve = rows[(rows["set"] == set_name) & (rows["variant"] == variant)]
                    ax.plot(curve["cycle_pct"], curve["value"], color=COLORS[i], linestyle=style)
            ax.axvline(toe_off_pct, color="0.6", linewidth=0.6, linestyle=":")
            ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
            ax.set_ylabel(label)
            ax.set_xlim(0.0, 100.0)
        axes[-1, 0].set_xlabel("Gait cycle [%]")
        set_handles = [Line2D([], [], color=COLORS[i], label=f"Set {s}") for i, s in enumerate(sets)]
        variant_handles = [Line2D([], [], color="0.3", linestyle=style, label=_VARIANT_LABELS[variant])
                           for variant, style in _VARIANTS.items()]
        axes[0, 0].legend(handles=set_handles + variant_handles, loc="upper left", ncols=2, frameon=False)
        axes[0, 0].text(toe_off_pct + 1.0, 0.97, "toe off",
                        transform=axes[0, 0].get_xaxis_transform(), va="top", fontsize=7, color="0.4")
    return fig
