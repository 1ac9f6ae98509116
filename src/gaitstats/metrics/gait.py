"""Gait metrics per cycle and per trial (dissertation §3.2.4, §3.3.4, §4.5).

The input is the normalised cycle table of one trial (one row per cycle x point,
columns ``cycle``, ``cycle_pct`` and signals with unit suffixes, SI units) and
its per-cycle table (``cycle``, ``stance_pct``).  Windows are expressed in
percent of the gait cycle and, where the event matters, relative to that cycle's
toe-off (``stance_pct``), so a slower or faster stance moves the window with it.

Which peaks, and where (each row of :data:`GAIT_METRICS`):

* peak ankle push-off power, W/kg: largest generated ankle power from heel-off
  (30 % of the cycle) to 10 % after toe-off;
* peak ankle dorsiflexion, deg: largest ankle angle from 10 % to toe-off
  (mid and terminal stance);
* peak ankle plantarflexion at push-off, deg: smallest ankle angle within 15 % of toe-off;
* peak knee flexion in early stance, deg: largest knee angle from 0 to 30 %;
* peak vertical GRF at initial stance and at push-off, N and body weights: largest
  vertical force in the first and the second half of stance;
* peak knee power generated in stance, W/kg, where the knee is recorded.

A metric whose signal is absent from the table (a controller log without a knee,
a trial without GRF) is simply not computed; a metric whose window is empty or
NaN for a cycle is an error, never a silent NaN.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
import pandas as pd

from gaitstats.conventions import STANDARD_GRAVITY_M_S2, body_weight_N
from gaitstats.errors import GaitDataError

__all__ = [
    "GAIT_METRICS",
    "GaitMetric",
    "LEG_LENGTH_PER_HEIGHT",
    "analysed_cycles",
    "curve_signals",
    "dimensionless_speed",
    "gait_cycle_metrics",
    "load_healthy_reference",
    "normalize_to_healthy",
    "select_cycles",
    "summarize_trial_metrics",
]


@dataclass(frozen=True)
class GaitMetric:
    """One peak metric: which signal, which window, max or min, and its output unit."""

    name: str
    column: str
    mode: str  # "max" or "min"
    window: Callable[[float], tuple[float, float]]  # stance_pct -> (start_pct, end_pct)
    convert: str  # "deg", "per_kg", "N" (also writes _BW)
    description: str


def _pushoff(stance):
    return 30.0, min(100.0, stance + 10.0)


def _mid_terminal(stance):
    return 10.0, stance


def _around_toe_off(stance):
    return max(0.0, stance - 15.0), min(100.0, stance + 15.0)


def _early_stance(stance):
    return 0.0, 30.0


def _first_half(stance):
    return 0.0, stance / 2.0


def _second_half(stance):
    return stance / 2.0, stance


def _stance(stance):
    return 0.0, stance


#: The gait metrics gaitstats computes, in report order.
GAIT_METRICS: tuple[GaitMetric, ...] = (
    GaitMetric("peak_ankle_power_W_per_kg", "ankle_power_W", "max", _pushoff, "per_kg",
               "peak ankle push-off power (heel-off to 10 % after toe-off)"),
    GaitMetric("peak_dorsiflexion_deg", "ankle_angle_rad", "max", _mid_terminal, "deg",
               "peak ankle dorsiflexion in mid and terminal stance"),
    GaitMetric("peak_plantarflexion_deg", "ankle_angle_rad", "min", _around_toe_off, "deg",
               "peak ankle plantarflexion at push-off (within 15 % of toe-off)"),
    GaitMetric("peak_ankle_moment_Nm_per_kg", "ankle_moment_Nm", "max", _stance, "per_kg",
               "peak plantarflexor moment in stance"),
    GaitMetric("peak_knee_flexion_stance_deg", "knee_angle_rad", "max", _early_stance, "deg",
               "peak knee flexion in early stance (0-30 %)"),
    GaitMetric("peak_knee_power_W_per_kg", "knee_power_W", "max", _stance, "per_kg",
               "peak knee power generated in stance"),
    GaitMetric("grf_peak1_N", "grf_vertical_N", "max", _first_half, "N",
               "peak vertical GRF at initial stance (first half of stance)"),
    GaitMetric("grf_peak2_N", "grf_vertical_N", "max", _second_half, "N",
               "peak vertical GRF at push-off (second half of stance)"),
)


def _window_peak(pct: np.ndarray, values: np.ndarray, start: float, end: float, mode: str) -> float:
    inside = (pct >= start) & (pct <= end)
    if not inside.any():
        return float("nan")
    chosen = values[inside]
    return float(np.max(chosen) if mode == "max" else np.min(chosen))


def gait_cycle_metrics(cycles: pd.DataFrame, cycle_table: pd.DataFrame, *, mass_kg: float,
                       source: str = "cycle table") -> pd.DataFrame:
    """Return the peak metrics of every cycle of one trial.

    Parameters
    ----------
    cycles : DataFrame
        Long table, one row per cycle x point: ``cycle``, ``cycle_pct`` (0-100) and
        signals in SI units (``ankle_angle_rad``, ``ankle_moment_Nm``,
        ``ankle_power_W``, ``knee_angle_rad``, ``knee_power_W``, ``grf_vertical_N``...).
    cycle_table : DataFrame
        One row per cycle: ``cycle`` and ``stance_pct`` (toe-off, % of the cycle).
    mass_kg : float
        Body mass, kg, for W/kg, N*m/kg and body weights.
    source : str
        Name of the table in error messages.

    Returns
    -------
    DataFrame
        One row per cycle: ``cycle`` and one column per metric whose signal is present
        (GRF peaks also in body weights, ``grf_peak1_BW``).

    Raises
    ------
    GaitDataError
        If a required column is missing, the mass is not positive, or a cycle's window
        holds no finite sample.
    """
    if not (np.isfinite(mass_kg) and mass_kg > 0):
        raise GaitDataError(f"{source}: body mass must be a positive number of kg; found {mass_kg!r}.")
    for col in ("cycle", "cycle_pct"):
        if col not in cycles.columns:
            raise GaitDataError(f"{source}: missing column {col!r}; found {list(cycles.columns)}.")
    if "stance_pct" not in cycle_table.columns:
        raise GaitDataError(f"{source}: per-cycle table has no 'stance_pct' column.")
    stance = cycle_table.set_index("cycle")["stance_pct"]
    no_kinetics = (set(cycle_table.loc[cycle_table["kinetics_excluded"].fillna("").astype(str) != "", "cycle"])
                   if "kinetics_excluded" in cycle_table.columns else set())
    metrics = [m for m in GAIT_METRICS if m.column in cycles.columns]
    rows = []
    for cycle, group in cycles.groupby("cycle", sort=True):
        if cycle not in stance.index or not np.isfinite(stance[cycle]):
            raise GaitDataError(f"{source}: cycle {cycle} has no toe-off (stance_pct) in the per-cycle table.")
        pct = group["cycle_pct"].to_numpy(dtype=float)
        row = {"cycle": int(cycle)}
        for m in metrics:
            start, end = m.window(float(stance[cycle]))
            column = group[m.column].to_numpy(dtype=float)
            if cycle in no_kinetics and np.isnan(column).all():   # no clean plate strike: not measured
                row[m.name] = float("nan")
                if m.convert not in ("deg", "per_kg"):
                    row[m.name.replace("_N", "_BW")] = float("nan")
                continue
            value = _window_peak(pct, column, start, end, m.mode)
            if not np.isfinite(value):
                raise GaitDataError(
                    f"{source}: cycle {cycle}: no finite {m.column} between {start:.0f} and {end:.0f} % "
                    f"for {m.description}."
                )
            if m.convert == "deg":
                row[m.name] = float(np.rad2deg(value))
            elif m.convert == "per_kg":
                row[m.name] = value / mass_kg
            else:
                row[m.name] = value
                row[m.name.replace("_N", "_BW")] = value / body_weight_N(mass_kg)
        rows.append(row)
    if not rows:
        raise GaitDataError(f"{source}: no complete gait cycles.")
    return pd.DataFrame(rows)


def select_cycles(per_cycle: pd.DataFrame, *, first: int = 0, count: int | None = None,
                  exclude: Sequence[int] = (), source: str = "trial") -> pd.DataFrame:
    """Return ``count`` consecutive usable cycles starting at the ``first``-th one.

    Parameters
    ----------
    per_cycle : DataFrame
        Per-cycle metrics with a ``cycle`` column.
    first : int
        Index (0-based, in cycle order) of the first cycle to keep.
    count : int, optional
        How many cycles to keep (the dissertation used 10, 15-20 or 30 consecutive
        cycles); all remaining cycles when None.
    exclude : sequence of int
        Cycle numbers not to use (outliers flagged by the cycle stage).

    Raises
    ------
    GaitDataError
        If fewer than ``count`` usable cycles exist.
    """
    usable = per_cycle[~per_cycle["cycle"].isin(list(exclude))].sort_values("cycle")
    chosen = usable.iloc[first:] if count is None else usable.iloc[first:first + count]
    if count is not None and len(chosen) < count:
        raise GaitDataError(
            f"{source}: {count} consecutive usable cycles requested from cycle index {first}; "
            f"only {len(chosen)} available ({len(per_cycle)} cycles, {len(exclude)} excluded)."
        )
    return chosen


def summarize_trial_metrics(per_cycle: pd.DataFrame) -> pd.DataFrame:
    """Return mean, SD and n of every metric column: one row per metric.

    A metric not measured in some cycles (NaN: kinetics of a cycle without a clean plate
    strike) is summarised over the cycles that have it (``n_cycles``); a metric measured
    in none has no row.
    """
    rows = []
    for col in per_cycle.columns:
        if col in ("cycle", "side"):
            continue
        values = per_cycle[col].to_numpy(dtype=float)
        values = values[np.isfinite(values)]
        if values.size == 0:
            continue
        rows.append({
            "metric": col,
            "mean": float(np.mean(values)),
            "sd": float(np.std(values, ddof=1)) if values.size > 1 else float("nan"),
            "n_cycles": int(values.size),
        })
    return pd.DataFrame(rows, columns=["metric", "mean", "sd", "n_cycles"])


def load_healthy_reference(path: Path | None = None) -> pd.DataFrame:
    """Read a healthy-reference table (``metric, speed_group, mean, sd``; ``#`` comments).

    With no path, the bundled table (Schwartz et al. 2008, children; see the
    comment lines of ``gaitstats/data/healthy_reference.csv``).
    """
    if path is None:
        with resources.files("gaitstats").joinpath("data", "healthy_reference.csv").open("r") as fh:
            table = pd.read_csv(fh, comment="#")
        source = "gaitstats/data/healthy_reference.csv"
    else:
        table = pd.read_csv(path, comment="#")
        source = str(path)
    missing = {"metric", "speed_group", "mean"} - set(table.columns)
    if missing:
        raise GaitDataError(f"{source}: missing column(s) {sorted(missing)}; found {list(table.columns)}.")
    table.attrs["source"] = source   # named in the messages of normalize_to_healthy
    return table


#: Leg length (greater-trochanter height) per body height: Winter (2009), *Biomechanics and
#: Motor Control of Human Movement*, 4th ed., table 4.1 (0.530 H).
LEG_LENGTH_PER_HEIGHT = 0.530


def dimensionless_speed(speed_m_s: float, height_m: float) -> float:
    """Walking speed over ``sqrt(g * leg length)``, the measure Schwartz et al. (2008) group by.

    Leg length is taken as :data:`LEG_LENGTH_PER_HEIGHT` times the body height.

    >>> round(dimensionless_speed(0.67, 1.63), 3)
    0.23
    """
    if not (np.isfinite(speed_m_s) and speed_m_s > 0 and np.isfinite(height_m) and height_m > 0):
        raise GaitDataError(f"dimensionless speed needs a positive speed and height; found speed {speed_m_s!r} m/s "
                            f"and height {height_m!r} m.")
    return float(speed_m_s / np.sqrt(STANDARD_GRAVITY_M_S2 * LEG_LENGTH_PER_HEIGHT * height_m))


def _reference_name(reference: pd.DataFrame) -> str:
    """The healthy-reference file a table came from (:func:`load_healthy_reference`), for messages."""
    return f"healthy reference {reference.attrs['source']}" if "source" in reference.attrs else "healthy reference"


def _healthy_at_speed(reference: pd.DataFrame, speed: float) -> tuple[pd.Series, str]:
    """Reference means interpolated linearly in dimensionless speed (nearest group outside the range)."""
    if "dimensionless_speed" not in reference.columns:
        raise GaitDataError(f"{_reference_name(reference)}: no dimensionless_speed column, so it cannot follow the "
                            "subject's speed; name a healthy_speed_group for the study.")
    groups = reference.groupby("speed_group")["dimensionless_speed"].first().sort_values()
    low = groups[groups <= speed]
    high = groups[groups >= speed]
    if low.empty or high.empty:
        group = groups.index[0] if low.empty else groups.index[-1]
        return (reference[reference["speed_group"] == group].set_index("metric")["mean"],
                f"{group} (nearest; speed {speed:.3f} outside {groups.iloc[0]:.3f}-{groups.iloc[-1]:.3f})")
    g0, g1 = low.index[-1], high.index[0]
    means = reference.pivot_table(index="metric", columns="speed_group", values="mean")
    if g0 == g1:
        return means[g0], f"{g0} (speed {speed:.3f})"
    w = (speed - groups[g0]) / (groups[g1] - groups[g0])
    return ((1 - w) * means[g0] + w * means[g1],
            f"{g0}-{g1} interpolated at speed {speed:.3f} ({groups[g0]:.3f}-{groups[g1]:.3f})")


def normalize_to_healthy(summary: pd.DataFrame, reference: pd.DataFrame, *, speed_group: str | None = None,
                         dimensionless_speed: pd.Series | float | None = None) -> pd.DataFrame:
    """Divide trial means and SDs by the healthy value of each metric (dissertation figure 3.8).

    Parameters
    ----------
    summary : DataFrame
        Rows with ``metric``, ``mean`` and ``sd`` (e.g. :func:`summarize_trial_metrics`,
        or several trials' summaries stacked).
    reference : DataFrame
        Healthy table (``metric, speed_group, mean`` and, to follow the speed,
        ``dimensionless_speed``; :func:`load_healthy_reference`).
    speed_group : str, optional
        Use this reference group for every row.
    dimensionless_speed : float or Series, optional
        Instead, the walking speed of each row (a Series aligned with ``summary``, or one
        value), :func:`dimensionless_speed`: the reference is interpolated linearly between
        the two groups around it, the nearest group outside their range.

    Returns
    -------
    DataFrame
        Same index as ``summary``: ``healthy_mean``, ``mean_norm = mean / healthy_mean``,
        ``sd_norm = sd / |healthy_mean|`` and ``healthy_group`` (which group, or which two
        and where between); NaN for a metric the reference does not hold (such as ``stance_pct``).

    Raises
    ------
    GaitDataError
        Neither or both of ``speed_group`` and ``dimensionless_speed``; no rows for
        ``speed_group``; a reference value used is 0.
    """
    if (speed_group is None) == (dimensionless_speed is None):
        raise GaitDataError(f"{_reference_name(reference)}: give either a speed group or the dimensionless speed.")
    if speed_group is not None:
        ref = reference[reference["speed_group"] == speed_group].set_index("metric")["mean"]
        if ref.empty:
            raise GaitDataError(
                f"{_reference_name(reference)}: no rows for speed group {speed_group!r}; "
                f"found {sorted(reference['speed_group'].unique())}."
            )
        lookups = {None: (ref, speed_group)}
        key = pd.Series(None, index=summary.index, dtype=object)
    else:
        speeds = (dimensionless_speed if isinstance(dimensionless_speed, pd.Series)
                  else pd.Series(float(dimensionless_speed), index=summary.index))
        lookups = {v: _healthy_at_speed(reference, float(v)) for v in speeds.unique()}
        key = speeds
    out = pd.DataFrame(index=summary.index, columns=["mean_norm", "sd_norm", "healthy_mean"], dtype=float)
    out["healthy_group"] = pd.Series(np.nan, index=summary.index, dtype=object)
    for value, (ref, label) in lookups.items():
        rows = summary.index if value is None else summary.index[key == value]
        zero = sorted(set(summary.loc[rows, "metric"]) & set(ref.index[ref == 0]))
        if zero:
            raise GaitDataError(f"{_reference_name(reference)}: {zero} is 0 for {label}; cannot normalise.")
        hit = rows[summary.loc[rows, "metric"].isin(ref.index)]
        healthy = summary.loc[hit, "metric"].map(ref)
        out.loc[hit, "healthy_mean"] = healthy
        out.loc[hit, "mean_norm"] = summary.loc[hit, "mean"] / healthy
        out.loc[hit, "sd_norm"] = summary.loc[hit, "sd"] / healthy.abs()
        out.loc[hit, "healthy_group"] = label
    return out


def analysed_cycles(cycle_table: pd.DataFrame, *, first: int = 0, count: int | None = None,
                    source: str = "trial") -> pd.DataFrame:
    """The cycles a study analyses: ``count`` consecutive usable cycles from index ``first``.

    A cycle is usable when the cycle stage did not flag it as a duration outlier, its
    toe-off (``stance_pct``) is known and ``subject.yaml`` does not exclude it (a non-empty
    ``excluded`` reason); see :func:`select_cycles` for the rest.

    Parameters
    ----------
    cycle_table : DataFrame
        One row per cycle (:func:`gaitstats.signals.cycles.cycle_table`): ``cycle``,
        ``outlier``, ``stance_pct`` ...
    first, count : int
        As in config ``studies.<study>.cycles`` (``count`` None: every usable cycle).
    source : str
        Trial named in error messages.

    Returns
    -------
    DataFrame
        The chosen rows of ``cycle_table``, in cycle order.
    """
    usable = cycle_table[~cycle_table["outlier"].astype(bool) & cycle_table["stance_pct"].notna()]
    if "excluded" in cycle_table.columns:   # cycles subject.yaml excludes (exclude_cycles), with a reason
        usable = usable[usable["excluded"].fillna("").astype(str) == ""]
    excluded = sorted(set(cycle_table["cycle"]) - set(usable["cycle"]))
    return select_cycles(cycle_table, first=first, count=count, exclude=excluded, source=source)


#: Angle and velocity columns of a cycle table and the degree columns of the curves.
_DEGREE_CURVES = {
    "ankle_angle_rad": "ankle_angle_deg",
    "ankle_velocity_rad_s": "ankle_velocity_deg_per_s",
    "knee_angle_rad": "knee_angle_deg",
    "knee_velocity_rad_s": "knee_velocity_deg_per_s",
}


def curve_signals(cycles: pd.DataFrame, *, mass_kg: float) -> dict[str, np.ndarray]:
    """The signals whose mean and SD curves a study reports, in the units of the thesis figures.

    Parameters
    ----------
    cycles : DataFrame
        Long cycle table (SI): ``cycle, cycle_pct`` and signal columns.
    mass_kg : float
        Body mass, kg (``subject.yaml``).

    Returns
    -------
    dict of str to ndarray, each shape (n_rows,)
        Angles and velocities in ``_deg`` / ``_deg_per_s``; every ``_moment_Nm`` and
        ``_power_W`` column as is and per kg (``_Nm_per_kg``, ``_W_per_kg``);
        ``grf_vertical_N`` as is and in body weights (``grf_vertical_BW``).
    """
    signals = {}
    for col in cycles.columns:
        values = cycles[col].to_numpy()
        if col in _DEGREE_CURVES:
            signals[_DEGREE_CURVES[col]] = np.rad2deg(values)
        elif col.endswith(("_moment_Nm", "_power_W")):
            signals[col] = values
            signals[col.replace("_Nm", "_Nm_per_kg").replace("_W", "_W_per_kg")] = values / mass_kg
        elif col == "grf_vertical_N":
            signals[col] = values
            signals["grf_vertical_BW"] = values / body_weight_N(mass_kg)
    return signals
