"""Impedance fits of a reference family: per-condition curves, continuous fits, PCA map, discrete sets.

A reference is a curves table (:mod:`gaitstats.impedance.curves` format) with one block per
condition and three more columns: ``condition`` (a label), ``condition_value`` (the number the
weights are functions of, e.g. dimensionless speed or slope in deg) and ``stance_end_pct``
(toe off of that condition, % of the cycle).  The package bundles one
(:data:`BUNDLED`, ``schwartz2008_children``): the five speed groups of Schwartz et al. (2008),
typically developing **children**, made by :func:`schwartz_curves_table`.

Each condition is fitted with the continuous scheme of section 3.3 at its own toe off, and the
fits form a family over the condition value (chapter 4 method, :func:`family_map`).  The
discrete sets of table 3.1 are fitted to one condition (:func:`discrete_set_fits`), their
section starts scaled to its toe off.  Table 3.4 bounds are divided by a body mass for per-kg
moments, and the theta_ref bounds widened where the data leave +-12 deg (the children's ankle
at toe off does).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.impedance.continuous import fit_continuous, scaled_bounds
from gaitstats.impedance.curves import check_order, joint_curves, read_curves
from gaitstats.impedance.discrete import DEFAULT_STANCE_END, fit_discrete, sections_of_set
from gaitstats.impedance.family import fit_family

__all__ = ["BUNDLED", "GROUPS", "conditions", "condition_curves", "condition_uncertainty", "continuous_bounds",
           "discrete_set_fits", "family_map",
           "read_reference", "schwartz_curves_table"]

GROUPS = ("VerySlow", "Slow", "Free", "Fast", "VeryFast")
#: Bundled references: name -> (package file, description).
BUNDLED = {"schwartz2008_children": ("data/impedance_reference_schwartz2008.csv",
                                     "Schwartz et al. 2008, five speed groups, typically developing children")}
_VARIABLES = {"ankle": ("Ankle Dorsi/Plantarflexion", "Ankle Dorsi/Plantarflexion"),
              "knee": ("Knee Flex/Extension", "Knee Ext/Flexion")}
_REFERENCE_COLUMNS = ("condition", "condition_value", "stance_end_pct")
G_M_S2 = 9.81


def _group_value(table, parameter, group):
    return float(table.loc[(table["parameter"] == parameter) & (table["speed_group"] == group), "mean"].iloc[0])


def schwartz_curves_table(curves, events, descriptives, *, leg_length_m: float = 0.74) -> pd.DataFrame:
    """The five Schwartz 2008 speed groups as a reference curves table (children's data).

    Velocity needs the stride time, which the data give only as dimensionless cadence (steps
    per sqrt(L/g)): ``T = 2 sqrt(L/g) / cadence`` with an assumed leg length ``L`` (0.74 m: height
    1.40 m x 0.53, a child of about ten).  Velocity is ``d angle / d phase / T`` (central
    differences, one-sided at 0 and 100 %).

    Parameters
    ----------
    curves, events, descriptives : DataFrame
        The shared Schwartz 2008 long tables (curves, cycle events, group descriptives).
    leg_length_m : float
        Assumed leg length, m.

    Returns
    -------
    DataFrame
        Columns ``condition`` (group), ``condition_value`` (dimensionless speed), ``stance_end_pct``
        (ipsilateral foot off), ``cycle_pct`` and per joint ``_angle_deg``, ``_velocity_deg_per_s``,
        ``_moment_Nm_per_kg``; 51 rows per group, groups from slowest to fastest.
    """
    frames = []
    for group in GROUPS:
        sel = curves["speed_group"] == group
        cadence = _group_value(descriptives, "Dimensionless Cadence", group)
        stride_s = 2.0 * np.sqrt(leg_length_m / G_M_S2) / cadence
        frame = None
        for joint, (angle_var, moment_var) in _VARIABLES.items():
            a = curves[sel & (curves["domain"] == "angle") & (curves["variable"] == angle_var)]
            m = curves[sel & (curves["domain"] == "moment") & (curves["variable"] == moment_var)]
            a, m = a.sort_values("pct_gait_cycle"), m.sort_values("pct_gait_cycle")
            pct = a["pct_gait_cycle"].to_numpy(dtype=float)
            if frame is None:
                frame = pd.DataFrame({"condition": group,
                                      "condition_value": _group_value(descriptives, "Dimensionless Speed", group),
                                      "stance_end_pct": _group_value(events, "Ipsilateral Foot Off", group),
                                      "cycle_pct": pct})
            angle = a["mean"].to_numpy(dtype=float)
            frame[f"{joint}_angle_deg"] = angle
            frame[f"{joint}_velocity_deg_per_s"] = np.gradient(angle, pct / 100.0) / stride_s
            frame[f"{joint}_moment_Nm_per_kg"] = m["mean"].to_numpy(dtype=float)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def read_reference(reference: str) -> pd.DataFrame:
    """Read a reference curves table: a :data:`BUNDLED` name or the path of a CSV.

    Raises
    ------
    GaitDataError
        A missing file or column (``condition``, ``condition_value``, ``stance_end_pct``), a
        condition with more than one value or toe off, or fewer than two conditions.
    """
    if reference in BUNDLED:
        resource = resources.files("gaitstats").joinpath(BUNDLED[reference][0])
        with resources.as_file(resource) as path:
            table = read_curves(path)
        table.attrs["source"] = f"gaitstats/{BUNDLED[reference][0]}"
    else:
        path = Path(reference)
        if not path.is_file():
            raise GaitDataError(f"impedance.reference: {path} is not a file. Give a curves table (docs/impedance.md) "
                                f"or one of the bundled references {sorted(BUNDLED)}.")
        table = read_curves(path)
    source = table.attrs["source"]
    missing = [c for c in _REFERENCE_COLUMNS if c not in table.columns]
    if missing:
        raise GaitDataError(f"{source}: no column(s) {missing}; a reference needs {list(_REFERENCE_COLUMNS)} "
                            f"besides the curves columns. Found {list(table.columns)}.")
    per = table.groupby("condition", sort=False)[["condition_value", "stance_end_pct"]].nunique()
    if (per > 1).any().any():
        raise GaitDataError(f"{source}: conditions {per.index[(per > 1).any(axis=1)].tolist()} have more than one "
                            "condition_value or stance_end_pct; each condition needs one of each.")
    if len(per) < 2:
        raise GaitDataError(f"{source}: a family needs two conditions or more; found {per.index.tolist()}.")
    return table


def conditions(table: pd.DataFrame) -> list[str]:
    """Condition labels of a reference, by increasing ``condition_value``."""
    first = table.groupby("condition", sort=False)["condition_value"].first()
    return first.sort_values(kind="stable").index.tolist()


def condition_curves(table: pd.DataFrame, condition: str, joint: str):
    """Return ``phase, angle_rad, velocity_rad_s, moment, stance_end, condition_value`` of one condition.

    Raises
    ------
    GaitDataError
        When ``condition`` is not in the table.
    """
    rows = table[table["condition"] == condition]
    if rows.empty:
        raise GaitDataError(f"{table.attrs.get('source', 'reference')}: no condition {condition!r}; "
                            f"it has {conditions(table)}.")
    rows.attrs = dict(table.attrs)
    check_order(rows, within=f" of condition {condition!r}")
    t, theta, omega, tau, _ = joint_curves(rows, joint)
    return (t, theta, omega, tau, float(rows["stance_end_pct"].iloc[0]) / 100.0,
            float(rows["condition_value"].iloc[0]))


def family_map(table: pd.DataFrame, joint: str, *, mass_kg: float = 70.0, theta_ref_deg=None,
               n_components: int = 2, weight_form: str = "linear", label: str = "reference", bounds_Nm=None,
               fit_options=None):
    """Continuous fits of every condition and their family over the condition value (chapter 4).

    Parameters
    ----------
    table : DataFrame
        A reference (:func:`read_reference`), moments per kg.
    joint : {'ankle', 'knee'}
    mass_kg : float
        Body mass the table 3.4 K, D bounds hold for, kg (they are divided by it).
    theta_ref_deg : (float, float) or None
        theta_ref bounds, deg; None keeps table 3.4.
    n_components : int
        Basis functions per parameter.
    weight_form : str
        Form of every weight function (:data:`gaitstats.impedance.family.WEIGHT_FORMS`).
    label : str
        Name of the reference in the table and in error messages.
    bounds_Nm : dict or None
        ``{'K_Nm_per_rad': (lo, hi), 'D_Nms_per_rad': (lo, hi)}`` for a body of ``mass_kg``
        (divided by it); None: table 3.4.
    fit_options : dict or None
        More keyword arguments of :func:`fit_continuous` (``end_constraints``, ``slope_c_rad``,
        ``smoothness``).

    Returns
    -------
    fits : DataFrame
        One row per condition: value, toe off, iterations, torque RMS error (% of peak), coefficients.
    family : Family
        PCA basis of K and D (per kg) and weight functions of the condition value.
    results : list of FitResult
    """
    rows, results, values = [], [], []
    bounds = continuous_bounds(joint, mass_kg=mass_kg, theta_ref_deg=theta_ref_deg, bounds_Nm=bounds_Nm)
    for condition in conditions(table):
        t, theta, omega, tau, phi, value = condition_curves(table, condition, joint)
        fit = fit_continuous(t, theta, omega, tau, joint=joint, stance_end=phi, slope_step=float(np.min(np.diff(t))),
                             bounds=bounds, what=f"{label} {condition} {joint}", **dict(fit_options or {}))
        results.append(fit)
        values.append(value)
        rows.append({"reference": label, "joint": joint, "condition": condition, "condition_value": value,
                     "stance_end": phi, "iterations": fit.iterations,
                     "torque_rms_error_pct_of_peak": fit.torque_rms_error_pct_of_peak,
                     **{f"k{i}_Nm_per_rad_per_kg": c for i, c in enumerate(fit.stiffness_coeffs)},
                     **{f"d{i}_Nms_per_rad_per_kg": c for i, c in enumerate(fit.damping_coeffs)},
                     **{f"theta_ref{i}_rad": c for i, c in enumerate(fit.ref_angles_rad)},
                     "bounds_mass_kg": mass_kg, "max_violation": max(fit.violations.values())})
    family = fit_family(np.array(values), results, n_components=n_components,
                        weight_forms=(weight_form,) * n_components)
    return pd.DataFrame(rows), family, results


def continuous_bounds(joint: str, *, mass_kg: float, theta_ref_deg=None, bounds_Nm=None) -> dict:
    """Bounds of the continuous fits of a per-kg reference: table 3.4 (or ``bounds_Nm``) K, D over ``mass_kg``."""
    bounds = scaled_bounds(joint, mass_kg=mass_kg, theta_ref_deg=theta_ref_deg)
    for key, value in dict(bounds_Nm or {}).items():
        bounds[key] = tuple(float(v) / mass_kg for v in value)
    return bounds


def condition_uncertainty(table: pd.DataFrame, joint: str, results, *, rng, resamples: int, level: float,
                          fraction: float, mass_kg: float = 70.0, theta_ref_deg=None, bounds_Nm=None,
                          fit_options=None, label: str = "reference"):
    """Bands, sensitivity and active bounds of the continuous fits of every condition (:func:`family_map`).

    A reference holds one mean curve per condition, so the bands come from the residual block
    bootstrap of :func:`gaitstats.impedance.uncertainty.bootstrap_bands`; each refit starts from
    the condition's fit and also stops by
    :data:`~gaitstats.impedance.uncertainty.BOOTSTRAP_COST_TOL`.

    Parameters
    ----------
    table, joint, mass_kg, theta_ref_deg, bounds_Nm, fit_options, label :
        As for :func:`family_map` (the same fits).
    results : list of FitResult
        The fits of :func:`family_map`, one per condition in :func:`conditions` order.
    rng : numpy.random.Generator
    resamples, level, fraction :
        Bootstrap resamples (0: no bands), confidence level, undetermined share of the bound range.

    Returns
    -------
    bands : DataFrame
        Per condition and stance sample: estimate, band, width and undetermined flag of K, D
        (per kg), theta_ref (deg), and the bound each sits on.
    summary : DataFrame
        Per condition: condition number, least-resolved direction, active constraint groups,
        median band widths and undetermined shares.
    """
    from gaitstats.impedance import uncertainty

    bounds = continuous_bounds(joint, mass_kg=mass_kg, theta_ref_deg=theta_ref_deg, bounds_Nm=bounds_Nm)
    options = dict(fit_options or {})
    band_frames, rows = [], []
    for condition, fit in zip(conditions(table), results):
        t, theta, omega, tau, phi, value = condition_curves(table, condition, joint)
        what = f"{label} {condition} {joint}"

        def refit(t_, a, v, m, fit=fit, phi=phi, what=what):
            return fit_continuous(t_, a, v, m, joint=joint, stance_end=phi, slope_step=float(np.min(np.diff(t_))),
                                  bounds=bounds, what=what, initial_ref_rad=fit.ref_angles_rad,
                                  cost_tol=uncertainty.BOOTSTRAP_COST_TOL, **options)
        sel = np.isin(t, fit.phase)
        sens = uncertainty.sensitivity(fit, theta[sel], omega[sel])
        active = uncertainty.active_constraints(fit)
        groups = uncertainty.constraint_summary(fit, active)
        row = {"reference": label, "joint": joint, "condition": condition, "condition_value": value,
               "condition_number": sens["condition_number"]}
        for u in sens["unresolved"][:1]:
            row |= {f"least_resolved_{g}_share": v for g, v in u["share"].items()}
            row["least_resolved_torque_change_pct_of_peak_per_10pct_range"] = u[
                "torque_change_pct_of_peak_per_10pct_range"]
        row["active_constraints"] = "; ".join(k for k, v in groups.items() if v["active"])
        frame = active
        if resamples > 0:
            _, bands = uncertainty.bootstrap_bands(refit, t, theta, omega, tau, rng=rng, resamples=resamples,
                                                   level=level, fraction=fraction, fit=fit, what=what)
            summary = bands.summary()
            row |= {"band_method": summary["method"], "level": level, "resamples": resamples,
                    "failed_resamples": summary["failed"], "block_samples": summary["block_samples"]}
            for name, p in summary["parameters"].items():
                row |= {f"{name}_median_width_pct_of_range": 100 * p["median_width"] / p["bound_range"],
                        f"{name}_undetermined_share_of_stance": p["undetermined_share_of_stance"]}
            frame = bands.table().merge(active, on="cycle_pct")
        rows.append(row)
        frame.insert(0, "condition_value", value)
        frame.insert(0, "condition", condition)
        frame.insert(0, "joint", joint)
        frame.insert(0, "reference", label)
        band_frames.append(frame)
    return pd.concat(band_frames, ignore_index=True), pd.DataFrame(rows)


def discrete_set_fits(table: pd.DataFrame, condition: str, joint: str, *, sets=("A", "B", "C", "D"),
                      label: str = "reference"):
    """Discrete fits (eq. 3.2-3.8) of the table 3.1 sets to one condition of a reference.

    The section starts of table 3.1 end at the thesis's toe off (0.63); they are scaled by
    ``stance_end / 0.63`` so the last section starts at the condition's own toe off.

    Returns
    -------
    fits : DataFrame
        One row per set: iterations, torque RMS error (% of peak), k_i, d_i, theta_ref per
        section (deg) and the scaled section starts.
    results : dict of str to FitResult
    """
    t, theta, omega, tau, phi, value = condition_curves(table, condition, joint)
    rows, results = [], {}
    for name in sets:
        starts = tuple(s * phi / DEFAULT_STANCE_END for s in sections_of_set(name))
        fit = fit_discrete(t, theta, omega, tau, section_starts=starts, stance_end=phi,
                           what=f"{label} {condition} {joint} set {name}")
        results[name] = fit
        rows.append({"reference": label, "joint": joint, "condition": condition, "condition_value": value,
                     "set": name, "stance_end": phi, "iterations": fit.iterations,
                     "torque_rms_error_pct_of_peak": fit.torque_rms_error_pct_of_peak,
                     **{f"k{i}_Nm_per_rad_per_kg": c for i, c in enumerate(fit.stiffness_coeffs)},
                     **{f"d{i}_Nms_per_rad_per_kg": c for i, c in enumerate(fit.damping_coeffs)},
                     "ref_angles_deg": " ".join(f"{a:.6g}" for a in np.rad2deg(fit.ref_angles_rad)),
                     "section_starts": " ".join(f"{s:.6g}" for s in fit.section_starts),
                     "max_violation": max(fit.violations.values())})
    return pd.DataFrame(rows), results
