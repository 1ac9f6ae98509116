"""Fit figure in the form of thesis figure A.1: fitted impedance torque against the data's torque.

One panel per fit of the impedance job: the discrete sets of table 3.1 fitted to one condition
of the configured reference (ankle, eq. 3.2-3.8, over the whole cycle) and the continuous fits
(eq. 3.11-3.20, over stance) of the ankle and the knee for the same condition.  Data black,
fit coloured; the title gives the RMS error as a percentage of the peak torque.  By default the
reference is the Schwartz 2008 speed groups, typically developing **children**; torques are per
kg.  Made from ``results/impedance/torque_fits.csv``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.figures._style import COLORS, figure_style, new_figure

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "figA_1_impedance_fit_torque"
THESIS_FIGURE = "A.1"
TITLE = "Fitted impedance torque against the reference torque, discrete sets and continuous fits"


def figure_data(inputs, *, mass_kg: float = 70.0) -> pd.DataFrame:
    """Return the data and fitted torque of every panel.

    Parameters
    ----------
    inputs : mapping
        ``{'torque_fits': DataFrame, 'discrete_fits': DataFrame}`` (``results/impedance/``).
    mass_kg : float
        Unused (torques stay per kg); accepted like the other re-derived figures.

    Returns
    -------
    pandas.DataFrame
        Columns ``panel`` ('ankle, set A', ..., 'ankle, continuous', 'knee, continuous'),
        ``joint``, ``condition``, ``cycle_pct``, ``torque_data_Nm_per_kg``,
        ``torque_fit_Nm_per_kg`` and ``rms_error_pct_of_peak`` (of the panel's fit).
    """
    torques = inputs["torque_fits"]
    condition = str(inputs["discrete_fits"]["condition"].iloc[0])
    frames = []
    for (joint, scheme, set_name), rows in torques.groupby(["joint", "scheme", "set"], sort=False, dropna=False):
        rows = rows[rows["condition"].astype(str) == condition]
        if rows.empty:
            continue
        name = f"set {set_name}" if scheme == "discrete" else "continuous"
        error = rows["torque_fit_Nm_per_kg"] - rows["torque_data_Nm_per_kg"]
        rms = 100.0 * float(np.sqrt(np.mean(error**2)) / np.max(np.abs(rows["torque_data_Nm_per_kg"])))
        frames.append(pd.DataFrame({"panel": f"{joint}, {name}", "joint": joint, "condition": condition,
                                    "cycle_pct": rows["cycle_pct"].to_numpy(dtype=float),
                                    "torque_data_Nm_per_kg": rows["torque_data_Nm_per_kg"].to_numpy(dtype=float),
                                    "torque_fit_Nm_per_kg": rows["torque_fit_Nm_per_kg"].to_numpy(dtype=float),
                                    "rms_error_pct_of_peak": rms}))
    return pd.concat(frames, ignore_index=True)


def build(data: pd.DataFrame):
    """Draw one panel per fit from :func:`figure_data`, two columns.

    Returns
    -------
    matplotlib.figure.Figure
        ``ceil(n_panels / 2)`` rows of two axes; black = data, colour = fit.
    """
    panels = list(dict.fromkeys(data["panel"]))
    nrows = (len(panels) + 1) // 2
    with figure_style():
        fig, axes = new_figure(nrows, 2, width_in=6.5, height_in=1.9 * nrows + 0.6, sharex=True)
        for i, ax in enumerate(axes.ravel()):
            if i >= len(panels):
                ax.set_visible(False)
                continue
            rows = data[data["panel"] == panels[i]]
            ax.plot(rows["cycle_pct"], rows["torque_data_Nm_per_kg"], color="black", label="data")
            ax.plot(rows["cycle_pct"], rows["torque_fit_Nm_per_kg"], color=COLORS[i % len(COLORS)],
                    linestyle="--", label="fit")
            ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
            ax.set_title(f"{panels[i]}: RMS {rows['rms_error_pct_of_peak'].iloc[0]:.1f} % of peak", loc="left")
            ax.set_xlim(0.0, 100.0)
            if i % 2 == 0:
                ax.set_ylabel("Torque [N·m/kg]")
            if i == 0:
                ax.legend(loc="best", frameon=False)
        for ax in axes[-1]:
            ax.set_xlabel("Gait cycle [%]")
        fig.suptitle(f"Condition {data['condition'].iloc[0]}", fontsize=8)
    return fig
