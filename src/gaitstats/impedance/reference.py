"""Impedance fits of the Schwartz et al. (2008) speed groups: typically developing *children*.

The shared reference data (five speed groups, 51 points per cycle, moments in N*m/kg) are
turned into curves (:func:`schwartz_group_curves`), each group is fitted with the continuous
scheme of section 3.3 at its own toe-off phase, and the fits form a family over dimensionless
speed (chapter 4 method, :func:`speed_map`).  Velocity needs the stride time, which the data
give only as dimensionless cadence (steps per sqrt(L/g)): ``T = 2 sqrt(L/g) / cadence`` with an
assumed leg length ``L`` (0.74 m: height 1.40 m x 0.53, a child of about ten; an assumption,
reported with the results).  Table 3.4 bounds are divided by a body mass (70 kg) for the
per-kg moments, and the theta_ref bounds widened (the children's ankle leaves +-12 deg).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.impedance.continuous import fit_continuous, scaled_bounds
from gaitstats.impedance.family import fit_family

__all__ = ["GROUPS", "schwartz_group_curves", "speed_map"]

GROUPS = ("VerySlow", "Slow", "Free", "Fast", "VeryFast")
_VARIABLES = {"ankle": ("Ankle Dorsi/Plantarflexion", "Ankle Dorsi/Plantarflexion"),
              "knee": ("Knee Flex/Extension", "Knee Ext/Flexion")}
_REF_BOUNDS_DEG = {"ankle": (-30.0, 30.0), "knee": (0.0, 60.0)}
G_M_S2 = 9.81


def _group_value(table, parameter, group):
    return float(table.loc[(table["parameter"] == parameter) & (table["speed_group"] == group), "mean"].iloc[0])


def schwartz_group_curves(curves, events, descriptives, group, joint, *, leg_length_m=0.74):
    """Return ``phase, angle_rad, velocity_rad_s, moment_Nm_per_kg, stance_end, speed`` of one group.

    Parameters
    ----------
    curves, events, descriptives : DataFrame
        The three shared Schwartz 2008 tables (curves, cycle events, group descriptives).
    group : str
        One of :data:`GROUPS`.
    joint : {'ankle', 'knee'}
    leg_length_m : float
        Assumed leg length, m, for the stride time.
    """
    angle_var, moment_var = _VARIABLES[joint]
    sel = curves["speed_group"] == group
    a = curves[sel & (curves["domain"] == "angle") & (curves["variable"] == angle_var)].sort_values("pct_gait_cycle")
    m = curves[sel & (curves["domain"] == "moment") & (curves["variable"] == moment_var)].sort_values("pct_gait_cycle")
    t = a["pct_gait_cycle"].to_numpy(dtype=float) / 100.0
    theta = np.deg2rad(a["mean"].to_numpy(dtype=float))
    stride_s = 2.0 * np.sqrt(leg_length_m / G_M_S2) / _group_value(descriptives, "Dimensionless Cadence", group)
    omega = np.gradient(theta, t) / stride_s
    stance_end = _group_value(events, "Ipsilateral Foot Off", group) / 100.0
    return t, theta, omega, m["mean"].to_numpy(dtype=float), stance_end, _group_value(
        descriptives, "Dimensionless Speed", group)


def speed_map(curves, events, descriptives, joint, *, leg_length_m=0.74, mass_kg=70.0):
    """Continuous fits of the five groups and their family over dimensionless speed.

    Returns
    -------
    fits : DataFrame
        One row per group: speed, toe off, iterations, torque RMS error (% of peak), coefficients.
    family : Family
        PCA basis of K and D (per kg) and linear weight functions of dimensionless speed.
    results : list of FitResult
    """
    rows, results, speeds = [], [], []
    for group in GROUPS:
        t, theta, omega, tau, phi, speed = schwartz_group_curves(curves, events, descriptives, group, joint,
                                                                  leg_length_m=leg_length_m)
        fit = fit_continuous(t, theta, omega, tau, joint=joint, stance_end=phi, slope_step=0.02,
                             bounds=scaled_bounds(joint, mass_kg=mass_kg, theta_ref_deg=_REF_BOUNDS_DEG[joint]),
                             what=f"Schwartz 2008 {group} {joint}")
        results.append(fit)
        speeds.append(speed)
        rows.append({"joint": joint, "speed_group": group, "dimensionless_speed": speed, "stance_end": phi,
                     "iterations": fit.iterations, "torque_rms_error_pct_of_peak": fit.torque_rms_error_pct_of_peak,
                     **{f"k{i}_Nm_per_rad_per_kg": c for i, c in enumerate(fit.stiffness_coeffs)},
                     **{f"d{i}_Nms_per_rad_per_kg": c for i, c in enumerate(fit.damping_coeffs)},
                     **{f"theta_ref{i}_rad": c for i, c in enumerate(fit.ref_angles_rad)},
                     "leg_length_m_assumed": leg_length_m, "bounds_mass_kg": mass_kg})
    family = fit_family(np.array(speeds), results, weight_forms=("linear", "linear"))
    return pd.DataFrame(rows), family, results
