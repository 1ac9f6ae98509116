"""Thesis figure 3.5, published vs re-derived: continuous K, D, theta_ref of ankle and knee.

Solid black: the stance quartics of table A.2 (section 3.3).  Coloured, dashed: the
continuous fit (eq. 3.11-3.20) of every condition of the configured reference (by default the
five Schwartz 2008 speed groups, typically developing **children**), K and D per kg times
``mass_kg``, each over its own stance.  Shaded: the bootstrap band of each fit; hatched where
the band spans more than the configured share of the bound range ("not determined by the
data").  The figure's note names the band method, the resamples and the regularisation.  Made
from ``results/impedance/continuous_fits.csv``, ``continuous_bands.csv`` and
``continuous_identifiability.csv``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.figures._rederived import REDERIVED_STYLE, coeffs
from gaitstats.figures._style import COLORS, figure_style, new_figure
from gaitstats.impedance import published

__all__ = ["NAME", "THESIS_FIGURE", "TITLE", "build", "figure_data"]

NAME = "fig3_5_continuous_parameter_functions_rederived"
THESIS_FIGURE = "3.5"
TITLE = "Continuous stiffness, damping and reference angle: table A.2 vs re-derived per condition (eq. 3.11-3.20)"

_PANELS = {  # parameter -> (axis label, unit, coefficient prefix, coefficient unit, factor: per kg -> shown)
    "stiffness": ("Stiffness [N·m/rad]", "N·m/rad", "k", "Nm_per_rad_per_kg", "mass"),
    "damping": ("Damping [N·m·s/rad]", "N·m·s/rad", "d", "Nms_per_rad_per_kg", "mass"),
    "ref_angle": ("Reference angle [deg]", "deg", "theta_ref", "rad", "deg"),
}


def figure_data(inputs, *, mass_kg: float = 70.0, n_points: int = 101) -> pd.DataFrame:
    """Return stance K(t), D(t), theta_ref(t), published and re-derived, of both joints.

    Parameters
    ----------
    inputs : mapping
        ``{'continuous_fits': DataFrame}`` (``results/impedance/continuous_fits.csv``) and, for the
        bands, ``continuous_bands`` and ``continuous_identifiability``.
    mass_kg : float
        Body mass, kg, the per-kg K and D are multiplied by.
    n_points : int
        Samples over the gait cycle, 0-100 % inclusive (stance samples kept, plus the last instant before toe off).

    Returns
    -------
    pandas.DataFrame
        Columns ``parameter``, ``joint``, ``source`` ('published', 're-derived' or 'band'), ``condition``
        ('' for published), ``condition_value``, ``cycle_pct``, ``value``, ``unit``; band rows also
        ``lower``, ``upper``, ``undetermined`` and ``note`` (method, resamples, regularisation).
    """
    fits = inputs["continuous_fits"]
    stance_end = published.coefficients()["stance_end"]
    base = np.linspace(0.0, 1.0, int(n_points))
    frames = []

    def add(parameter, joint, source, condition, value_c, t, values):
        frames.append(pd.DataFrame({"parameter": parameter, "joint": joint, "source": source, "condition": condition,
                                    "condition_value": value_c, "cycle_pct": 100.0 * t, "value": values,
                                    "unit": _PANELS[parameter][1]}))

    t_pub = np.union1d(base[base < stance_end], [np.nextafter(stance_end, 0.0)])
    for joint in published.JOINTS:
        K, D, ref = published.continuous_parameters(joint, t_pub)
        for parameter, values in (("stiffness", K), ("damping", D), ("ref_angle", np.rad2deg(ref))):
            add(parameter, joint, "published", "", np.nan, t_pub, values)
    for _, row in fits.iterrows():
        phi = float(row["stance_end"])
        t = np.union1d(base[base < phi], [np.nextafter(phi, 0.0)])
        for parameter, (_, _, prefix, unit, factor) in _PANELS.items():
            values = published.stance_polynomial(coeffs(row, prefix, unit), t, stance_end=phi)
            values = mass_kg * values if factor == "mass" else np.rad2deg(values)
            add(parameter, row["joint"], "re-derived", str(row["condition"]), float(row["condition_value"]), t, values)
    bands = inputs.get("continuous_bands")
    ident = inputs.get("continuous_identifiability")
    if bands is not None and ident is not None and "K_lower_Nm_per_rad" in bands.columns:
        note = _note(ident)
        for parameter, (name, column) in _BAND_COLUMNS.items():
            factor = mass_kg if _PANELS[parameter][4] == "mass" else 1.0
            frames.append(pd.DataFrame({
                "parameter": parameter, "joint": bands["joint"], "source": "band",
                "condition": bands["condition"].astype(str), "condition_value": bands["condition_value"],
                "cycle_pct": bands["cycle_pct"], "value": factor * bands[f"{name}_{column}"],
                "unit": _PANELS[parameter][1], "lower": factor * bands[f"{name}_lower_{column}"],
                "upper": factor * bands[f"{name}_upper_{column}"],
                "undetermined": bands[f"{name}_undetermined"].astype(bool), "note": note}))
    return pd.concat(frames, ignore_index=True)


_BAND_COLUMNS = {"stiffness": ("K", "Nm_per_rad"), "damping": ("D", "Nms_per_rad"), "ref_angle": ("theta_ref", "deg")}


def _note(ident: pd.DataFrame) -> str:
    """One line: band method, level, resamples, undetermined rule, regularisation, end constraints."""
    first = ident.iloc[0]
    smooth = str(first["smoothness"])
    reg = "no regularisation (thesis)" if smooth == "none" else f"smoothness penalty, weight {smooth}"
    ends = "eq. 3.16-3.18 on" if bool(first["end_constraints"]) else "eq. 3.16-3.18 off"
    if "band_method" not in ident.columns:
        return f"no bands; {reg}; {ends}"
    return (f"shaded: {100 * float(first['level']):g} % {first['band_method']} ({int(first['resamples'])} "
            f"resamples); hatched: band > half the bound range, not determined by the data\n{reg}; {ends}")


def build(data: pd.DataFrame):
    """Draw the overlay from :func:`figure_data`: rows K, D, theta_ref; columns ankle, knee.

    Returns
    -------
    matplotlib.figure.Figure
        Six axes; black solid = table A.2, color (dashed) = condition of the reference.
    """
    from matplotlib.lines import Line2D

    derived = data[data["source"] == "re-derived"]
    conditions = list(derived.sort_values("condition_value", kind="stable")["condition"].drop_duplicates())
    with figure_style():
        fig, axes = new_figure(3, 2, width_in=6.5, height_in=6.4, sharex=True)
        for r, (parameter, (label, *_)) in enumerate(_PANELS.items()):
            for c, joint in enumerate(published.JOINTS):
                ax = axes[r, c]
                rows = data[(data["parameter"] == parameter) & (data["joint"] == joint)]
                for i, condition in enumerate(conditions):
                    band = rows[(rows["source"] == "band") & (rows["condition"] == condition)]
                    if not band.empty:
                        color = COLORS[i % len(COLORS)]
                        ax.fill_between(band["cycle_pct"], band["lower"], band["upper"], color=color, alpha=0.12,
                                        linewidth=0)
                        ax.fill_between(band["cycle_pct"], band["lower"], band["upper"],
                                        where=band["undetermined"].to_numpy(dtype=bool), facecolor="none",
                                        edgecolor=color, hatch="////", linewidth=0, alpha=0.5)
                    curve = rows[(rows["source"] == "re-derived") & (rows["condition"] == condition)]
                    ax.plot(curve["cycle_pct"], curve["value"], color=COLORS[i % len(COLORS)],
                            linestyle=REDERIVED_STYLE, linewidth=0.9)
                pub = rows[rows["source"] == "published"]
                ax.plot(pub["cycle_pct"], pub["value"], color="black")
                ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
                if r == 0:
                    ax.set_title(joint.capitalize())
                if c == 0:
                    ax.set_ylabel(label)
        for ax in axes[-1]:
            ax.set_xlabel("Gait cycle (stance) [%]")
            ax.set_xlim(0.0, float(data["cycle_pct"].max()))
        handles = [Line2D([], [], color="black", label="published (table A.2)")]
        handles += [Line2D([], [], color=COLORS[i % len(COLORS)], linestyle=REDERIVED_STYLE, label=condition)
                    for i, condition in enumerate(conditions)]
        note = str(data["note"].dropna().iloc[0]) if "note" in data.columns and data["note"].notna().any() else None
        fig.legend(handles=handles, loc="outside upper center", ncols=min(6, len(handles)), frameon=False,
                   title=note, title_fontsize=5.5)
    return fig
