"""Shared selection and drawing helpers of the gait-curve figures (thesis ch. 3 and 4).

The curve figures are drawn from the pipeline's ``curves`` table (one row per subject x
trial x signal x ``cycle_pct``: the ``mean`` and ``sd`` across the trial's analysed cycles
and their number ``n_cycles``) and the bar figures from its ``metrics`` table.  These
helpers only select and relabel rows; nothing is recomputed from raw data.

Rows are chosen by their condition values (``set``, ``controller``, ``device``,
``slope_deg``, ``speed_m_s``), never by subject or trial ids, so the figures work on a
user's own study.  An empty selection raises :class:`~gaitstats.errors.GaitDataError`
naming the missing condition; a selection that holds more than one trial for one curve
(two subjects, two speeds) raises too and says which parameter to pass.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._style import COLORS

__all__ = [
    "CONTROLLER_COLORS",
    "CURVE_COLUMNS",
    "add_toe_off",
    "SIGNAL_LABELS",
    "curve_rows",
    "draw_curves",
    "draw_curve_grid",
    "format_slope",
    "label_panel",
    "legend_label",
    "matches",
    "n_cycles_text",
    "one_subject",
    "require_table",
    "select_rows",
    "series_subject",
    "study_rows",
    "slope_color",
    "toe_off_handle",
    "subjects_with",
]

#: Axis label per curve signal (moments are labelled "torque" as in the thesis).
SIGNAL_LABELS = {
    "ankle_angle_deg": "Ankle angle [deg]",
    "ankle_velocity_deg_per_s": "Ankle velocity [deg/s]",
    "ankle_moment_Nm": "Ankle torque [N·m]",
    "ankle_moment_Nm_per_kg": "Ankle torque [N·m/kg]",
    "ankle_power_W": "Ankle power [W]",
    "ankle_power_W_per_kg": "Ankle power [W/kg]",
    "knee_angle_deg": "Knee angle [deg]",
    "knee_velocity_deg_per_s": "Knee velocity [deg/s]",
    "knee_moment_Nm": "Knee torque [N·m]",
    "knee_moment_Nm_per_kg": "Knee torque [N·m/kg]",
    "knee_power_W": "Knee power [W]",
    "knee_power_W_per_kg": "Knee power [W/kg]",
    "grf_vertical_N": "Vertical GRF [N]",
    "grf_vertical_BW": "Vertical GRF [BW]",
}

#: Colour of each control scheme of section 3.3, the same in figures 3.7-3.9.
CONTROLLER_COLORS = {"discrete": COLORS[1], "continuous": COLORS[0]}

#: Colour of each slope in degrees (figures 4.6-4.8): blue downhill, black level, orange uphill.
_SLOPE_COLORS = {-10.0: COLORS[5], -5.0: COLORS[0], 0.0: COLORS[7], 5.0: COLORS[1], 10.0: COLORS[4]}

#: Columns every curve figure's data table has, in order (panel keys first).
CURVE_COLUMNS = ("figure_panel", "signal", "series", "subject", "trial", "cycle_pct", "mean", "sd", "n_cycles")

_TOL = 1e-6  # condition values read back from CSV (slopes, speeds) compare to this tolerance


def require_table(inputs, name: str, columns: Sequence[str], *, figure: str) -> pd.DataFrame:
    """Return ``inputs[name]`` after checking it is there and has ``columns``."""
    if not inputs or name not in inputs or inputs[name] is None:
        raise GaitDataError(f"figure {figure}: needs the {name!r} table as input; got "
                            f"{sorted(inputs) if inputs else 'no tables'}.")
    table = inputs[name]
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise GaitDataError(f"figure {figure}: the {name!r} table has no column(s) {missing}; found "
                            f"{list(table.columns)}.")
    return table


def matches(column: pd.Series, value) -> pd.Series:
    """Rows of ``column`` equal to ``value``: numbers within ``_TOL``, anything else as text."""
    if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool):
        numeric = pd.to_numeric(column, errors="coerce")
        return (numeric - float(value)).abs() <= _TOL
    return column.astype(str) == str(value)


def select_rows(table: pd.DataFrame, conditions: Mapping, *, what: str, figure: str) -> pd.DataFrame:
    """Rows of ``table`` matching every ``column: value`` of ``conditions``.

    A value that is a list or tuple accepts any of its members.  ``None`` values are
    ignored.  An empty result raises :class:`GaitDataError` naming the first condition
    no row satisfies (with the values the table holds).
    """
    mask = np.ones(len(table), dtype=bool)   # each condition is tested on the rows the ones before kept
    for column, value in conditions.items():
        if value is None:
            continue
        if column not in table.columns:
            raise GaitDataError(f"figure {figure}: {what}: the table has no column {column!r} "
                                f"(needed for {column} = {value!r}); found {list(table.columns)}.")
        values = value if isinstance(value, (list, tuple)) else [value]
        kept = table[column][mask]
        this = np.zeros(len(kept), dtype=bool)
        for v in values:
            this |= matches(kept, v).to_numpy(dtype=bool)
        if not this.any():
            held = sorted(map(str, kept.dropna().unique()))
            raise GaitDataError(
                f"figure {figure}: {what}: no rows with {column} = {value!r} "
                f"(among rows with {_describe(conditions, column)}: {column} holds {held})."
            )
        mask[mask] = this
    return table[mask]


def _describe(conditions: Mapping, stop: str) -> str:
    parts = []
    for column, value in conditions.items():
        if column == stop:
            break
        if value is not None:
            parts.append(f"{column} = {value!r}")
    return ", ".join(parts) if parts else "no other condition"


def subjects_with(table: pd.DataFrame, conditions: Mapping) -> list[str]:
    """Subjects having at least one row for every ``column: value`` in ``conditions`` separately."""
    subjects = None
    for column, value in conditions.items():
        values = value if isinstance(value, (list, tuple)) else [value]
        for v in values:
            have = set(table.loc[matches(table[column], v), "subject"].astype(str).unique())
            subjects = have if subjects is None else subjects & have
    return sorted(subjects or ())


def study_rows(table: pd.DataFrame, study, *, name: str, figure: str) -> pd.DataFrame:
    """Rows of ``table`` whose ``study`` is ``study`` (all rows when ``study`` is None)."""
    if study is None:
        return table
    if "study" not in table.columns or not (table["study"].astype(str) == str(study)).any():
        held = sorted(table["study"].dropna().astype(str).unique()) if "study" in table.columns else []
        raise GaitDataError(f"figure {figure}: the {name} table has no rows of study {study!r} (it holds "
                            f"{held}); pass study=<name> (or None for all rows).")
    return table[table["study"].astype(str) == str(study)]


def series_subject(table: pd.DataFrame, series: Sequence[Mapping], subject=None, *, exclude: Sequence[str] = (),
                   what: str, figure: str) -> str:
    """The one subject having rows for every condition set in ``series``.

    Each mapping of ``series`` is checked with :func:`select_rows` first, so a condition
    no row has raises an error that names it.  ``exclude`` drops subjects (for example
    the amputee when the able-bodied subject is wanted).
    """
    common = None
    for conditions in series:
        rows = select_rows(table, conditions, what=what, figure=figure)
        have = set(rows["subject"].astype(str).unique())
        common = have if common is None else common & have
    candidates = sorted((common or set()) - {str(x) for x in exclude})
    return one_subject(candidates, subject, what=what, figure=figure)


def one_subject(candidates: Sequence[str], subject, *, what: str, figure: str) -> str:
    """The single subject a figure shows: ``subject`` if given, else the only candidate."""
    if subject is not None:
        if str(subject) not in candidates:
            raise GaitDataError(f"figure {figure}: subject {subject!r} has no {what}; subjects that do: "
                                f"{list(candidates)}.")
        return str(subject)
    if not candidates:
        raise GaitDataError(f"figure {figure}: no subject has {what}.")
    if len(candidates) > 1:
        raise GaitDataError(f"figure {figure}: {len(candidates)} subjects have {what} ({list(candidates)}); "
                            "pass subject=<id> to choose one.")
    return candidates[0]


def curve_rows(curves: pd.DataFrame, *, conditions: Mapping, signals: Sequence[str], panels: Sequence[str],
               series: str, what: str, figure: str) -> pd.DataFrame:
    """The curves of one series (one trial) for the given signals, tagged with panel names.

    Parameters
    ----------
    curves : pandas.DataFrame
        The pipeline's curve table.
    conditions : mapping
        ``column: value`` pairs that select exactly one trial.
    signals, panels : sequence of str
        Signal names and the ``figure_panel`` of each.
    series : str
        The legend label of this trial's curves.
    what : str
        Description of the selection for error messages.

    Returns
    -------
    pandas.DataFrame
        :data:`CURVE_COLUMNS` plus the condition columns of ``conditions``, sorted by
        panel and ``cycle_pct``.
    """
    rows = select_rows(curves, conditions, what=what, figure=figure)
    trials = rows[["subject", "trial"]].drop_duplicates()
    if len(trials) != 1:
        listed = [f"{s}/{t}" for s, t in trials.astype(str).itertuples(index=False)]
        raise GaitDataError(f"figure {figure}: {what}: {len(trials)} trials match ({listed}); one curve needs "
                            "exactly one (pass subject=, or a speed/slope condition).")
    frames = []
    for panel, signal in zip(panels, signals):
        part = rows[rows["signal"].astype(str) == signal]
        if part.empty:
            have = sorted(rows["signal"].astype(str).unique())
            raise GaitDataError(f"figure {figure}: {what}: trial {trials.iloc[0, 0]}/{trials.iloc[0, 1]} has no "
                                f"signal {signal!r}; it has {have}.")
        if part["cycle_pct"].duplicated().any():
            raise GaitDataError(f"figure {figure}: {what}: signal {signal!r} has repeated cycle_pct values.")
        part = part.assign(figure_panel=panel, series=series).sort_values("cycle_pct")
        frames.append(part)
    out = pd.concat(frames, ignore_index=True)
    extra = [c for c in conditions if c in out.columns and c not in CURVE_COLUMNS]
    return out[[*CURVE_COLUMNS, *extra]]


def add_toe_off(data: pd.DataFrame, inputs) -> pd.DataFrame:
    """Add ``toe_off_pct``: the mean ``stance_pct`` of each curve's trial from the metrics table.

    The metrics table is optional: without it (or without a ``stance_pct`` row for a
    trial) the column is NaN and no toe-off line is drawn for that curve.
    """
    out = data.copy()
    out["toe_off_pct"] = np.nan
    metrics = inputs.get("metrics") if inputs else None
    if metrics is None or not {"subject", "trial", "metric", "mean"} <= set(metrics.columns):
        return out
    stance = metrics[metrics["metric"].astype(str) == "stance_pct"]
    if stance.duplicated(["subject", "trial"]).any():
        raise GaitDataError("metrics table: more than one stance_pct row for one subject and trial.")
    lookup = {(str(a), str(b)): float(v) for a, b, v in stance[["subject", "trial", "mean"]].itertuples(index=False)}
    out["toe_off_pct"] = [lookup.get((str(a), str(b)), np.nan) for a, b in zip(out["subject"], out["trial"])]
    return out


def draw_curves(ax, rows: pd.DataFrame, colors: Mapping[str, str], *, band: bool = True, linestyle="-",
                label: bool = True) -> None:
    """Draw each series of ``rows`` (one panel) as a mean line with a +-1 SD band."""
    for name, color in colors.items():
        curve = rows[rows["series"] == name].sort_values("cycle_pct")
        if curve.empty:
            continue
        x = curve["cycle_pct"].to_numpy(float)
        mean = curve["mean"].to_numpy(float)
        sd = np.nan_to_num(curve["sd"].to_numpy(float))
        if band:
            ax.fill_between(x, mean - sd, mean + sd, color=color, alpha=0.18, linewidth=0)
        ax.plot(x, mean, color=color, linestyle=linestyle, label=name if label else None)
        if "toe_off_pct" in curve.columns and np.isfinite(curve["toe_off_pct"].iloc[0]):
            ax.axvline(float(curve["toe_off_pct"].iloc[0]), color=color, linestyle=":", linewidth=0.7, alpha=0.9)
    ax.axhline(0.0, color="0.8", linewidth=0.5, zorder=0)
    ax.set_xlim(0.0, 100.0)


def label_panel(ax, text: str) -> None:
    """Write a bold panel label (``A``, ``K1``) at the top left, outside the axes."""
    ax.text(-0.02, 1.02, text, transform=ax.transAxes, ha="right", va="bottom", fontweight="bold", fontsize=9)


def slope_color(slope_deg: float) -> str:
    """Colour of a slope (the same in every chapter-4 figure)."""
    for value, color in _SLOPE_COLORS.items():
        if abs(float(slope_deg) - value) <= _TOL:
            return color
    return COLORS[6]


def format_slope(slope_deg: float) -> str:
    """``-5°``, ``0°``, ``+10°``."""
    value = float(slope_deg)
    text = f"{value:+g}" if abs(value) > _TOL else "0"
    return f"{text}°".replace("-", "−")


def n_cycles_text(rows: pd.DataFrame) -> str:
    """``n = 20`` or ``n = 18-22`` cycles of the series in ``rows``."""
    n = pd.to_numeric(rows["n_cycles"], errors="coerce").dropna().astype(int)
    if n.empty:
        return ""
    lo, hi = int(n.min()), int(n.max())
    return f"{lo}" if lo == hi else f"{lo}–{hi}"


def toe_off_handle(data: pd.DataFrame) -> list:
    """A legend entry for the dotted toe-off lines, if any are drawn."""
    from matplotlib.lines import Line2D

    if "toe_off_pct" not in data.columns or not np.isfinite(data["toe_off_pct"]).any():
        return []
    return [Line2D([], [], color="0.4", linestyle=":", linewidth=0.8, label="toe off (mean)")]


def legend_label(rows: pd.DataFrame, name: str) -> str:
    """Legend text of one series: its name and its number of cycles."""
    n = n_cycles_text(rows[rows["series"] == name])
    return f"{name} (n = {n})" if n else name


def draw_curve_grid(data: pd.DataFrame, layout: Sequence[Sequence[str]], colors: Mapping[str, str], *,
                    row_titles: Sequence[str] | None = None, width_in: float = 6.5, height_in: float = 4.0):
    """A grid of curve panels: ``layout[r][c]`` is the ``figure_panel`` drawn in that cell.

    Each panel's y label comes from its signal (:data:`SIGNAL_LABELS`); the bottom row
    carries the gait-cycle axis.  One legend (series in the order of ``colors``, with
    their number of cycles) goes below the panels.
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    from gaitstats.figures._style import figure_style

    with figure_style():
        fig = Figure(figsize=(width_in, height_in))
        axes = fig.subplots(len(layout), len(layout[0]), squeeze=False, sharex=True)
        for r, names in enumerate(layout):
            for c, panel in enumerate(names):
                ax = axes[r, c]
                rows = data[data["figure_panel"] == panel]
                if rows.empty:
                    raise GaitDataError(f"figure data: no rows for panel {panel!r}.")
                draw_curves(ax, rows, colors, label=False)
                signal = str(rows["signal"].iloc[0])
                ax.set_ylabel(SIGNAL_LABELS.get(signal, signal))
                label_panel(ax, panel)
                if r == len(layout) - 1:
                    ax.set_xlabel("Gait cycle [%]")
            if row_titles is not None:
                axes[r, 0].annotate(row_titles[r], xy=(0.0, 1.0), xycoords="axes fraction", xytext=(14, 4),
                                    textcoords="offset points", ha="left", va="bottom", fontweight="bold")
        present = [name for name in colors if (data["series"] == name).any()]
        handles = [Line2D([], [], color=colors[name], label=legend_label(data, name)) for name in present]
        handles += toe_off_handle(data)
        fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), frameon=False)
    return fig
