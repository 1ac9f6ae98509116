"""Impedance-controller parameter functions of the AMPRO II prosthesis (thesis ch. 3-4).

Every controller of the dissertation commands the joint torque

    tau = K(t) (theta - theta_ref(t)) + D(t) dtheta/dt                       (eq. 3.1)

with the gait phase ``t`` running from 0 at heel strike to 1 at the next heel strike.
The functions here return ``K`` [N*m/rad], ``D`` [N*m*s/rad] and ``theta_ref`` [rad]
for an array of phases, from the published coefficients in
``gaitstats/data/controller_coefficients.yaml`` (tables 3.1-3.4, 4.1, 4.2, A.1-A.3).
They are pure: the coefficient file is read once, on the first call.

Schemes
-------
``level_set_parameters``
    Section 3.2 (ankle only): K and D are the table A.1 quartics for ``t < 0.63`` and
    their constant terms ``k_0`` / ``d_0`` from 0.63 on (eq. 3.2-3.3); ``theta_ref`` is
    piecewise constant on the sections of table 3.1 (values table 3.2, or table 3.3
    when tuned); tuning ``K = alpha K + gamma``, ``D = beta D`` (eq. 3.9-3.10).  The
    tuning is applied in swing too (``alpha k_0 + gamma``), which is what makes the
    swing stiffness large enough to reach the swing reference (section 3.2.2.3).
``continuous_parameters``
    Section 3.3 (ankle and knee): K, D and ``theta_ref`` are the table A.2 quartics in
    stance (eq. 3.11).  The table covers stance only.
``discrete_parameters``
    Section 3.3.3, the *discrete* comparison scheme: K and D are Comp1 / Comp2 of table
    A.3 combined with the scalars (-0.0601, 0.7977) for the ankle and (-0.6, 1.315) for
    the knee, per kg times body mass; ``theta_ref`` is constant in three stance states
    bounded like set A (0.13, 0.40, 0.63).
``slope_parameters``
    Chapter 4: ``K = alpha m (w_K1(psi) K_Comp1 + w_K2(psi) K_Comp2) + gamma`` and
    ``D = beta m (w_D1 D_Comp1 + w_D2 D_Comp2)`` (eq. 4.10-4.11, table A.3, weights table
    4.2, body mass ``m`` applied before tuning, section 4.3.1), with ``alpha = 1``
    (0.67 downslope), ``beta = 1``, ``gamma = 50`` (section 4.5) for both joints; state
    reference angles from table 4.1, linearly interpolated in slope.

Interpretations (not stated in the thesis, chosen here)
------------------------------------------------------
* Swing (``t >= stance end``) of every scheme uses ``K = k_0`` and ``D = d_0`` of the
  stance polynomial, as eq. 3.2-3.3 and 4.1-4.2 state (tuned where tuning applies).
* Where the thesis tracks a healthy trajectory in swing (section 3.3 for both joints,
  chapter 4 for the knee) the swing reference is :func:`swing_bridge`: the given
  trajectory (or, without one, a cubic Hermite/Bezier curve) joined smoothly to the
  stance reference at toe-off and to the heel-strike reference at ``t = 1``.  The
  chapter 4 ankle holds the constant state-4 reference of table 4.1 in swing.
* The discrete scheme of section 3.3 uses the post-tuning level-walking reference angles
  of table 4.1 (0 deg) and no tuning (``alpha = beta = 1``, ``gamma = 0``).
* Chapter 4 state bounds are fixed at the set A / section 3.3.3 values 0.13, 0.40, 0.63
  at every slope (:func:`slope_state_bounds`).  Section 4.7 says the phase-variable
  scheme does not account for toe-off timing changing with slope (a toe sensor that
  updates toe-off in the state machine is future work), and section 4.3 says the
  implementation is that of section 3.3.  The *gait* still changes with slope (section
  2.2.1, figure 2.2); only the controller's switches do not follow it.  The stance
  polynomials therefore hold on [0, 0.63), the phase range the published fits cover.
* Slopes: the weights of table 4.2 and the angles of table 4.1 are given for -10 to
  +10 deg.  :func:`slope_weights` and :func:`slope_parameters` refuse a slope outside
  that range (:class:`~gaitstats.errors.GaitDataError`) unless ``extrapolate=True``.
* State numbers logged by the controller: 1, 2, ... for the stance sections or states,
  0 in swing (``t >= stance end``), for every scheme (set D: 1 in stance).

Published coefficients that go negative
---------------------------------------
The functions return the published polynomials as printed, without clipping, although
eq. 4.4 asks for ``K >= 0`` and ``D >= 0`` (the thesis does not say why; rounding of the
printed coefficients, or a constraint checked only at the fit's samples, would explain
it).  In stance (``0 <= t < 0.63``) and, through ``k_0`` / ``d_0``, in swing:

* Table A.1 stiffness is negative in the last 1-2 % of stance: from t = 0.617 (sets A,
  B, C; down to -55 N*m/rad) or 0.626 (set D, -10 N*m/rad); after the tuning of eq. 3.9
  still from t = 0.629 (set D 0.626), down to -1.6 to -5.1 N*m/rad.  Sets C and D also
  dip to -0.04 and -0.01 N*m/rad near t = 0.12.  Table A.1 damping is slightly negative
  on about t = 0.50-0.57 (down to -0.013 N*m*s/rad, set A).
* Table A.3 basis functions: ankle stiffness Comp2 from t = 0.627, ankle damping
  Comp2 on t = 0.45-0.52, knee damping Comp2 from t = 0.620.  Combined with the table
  4.2 weights or the section 3.3.3 scalars they give negative damping: the ankle on
  about t = 0.44-0.52 at every slope (discrete scheme down to -0.04 N*m*s/rad at 66 kg);
  the knee from t = 0.61-0.62 to toe off and, through a negative ``d_0``, at heel strike
  and in swing from -10 to +5 deg (-0.041 N*m*s/rad at 0 deg and 66 kg; discrete
  -0.040).  The discrete ankle stiffness is negative from t = 0.626 (down to -11 N*m/rad
  at 66 kg), the untuned chapter 4 ankle stiffness from t = 0.627 at psi >= 0; the
  tuning offset ``gamma = 50`` N*m/rad keeps the tuned chapter 4 stiffness positive
  (for body masses below 250 kg).
* Table A.2 (continuous scheme) stays positive.

The simulator logs exactly these values (rounded to the log's decimals), so a torque
recomputed from the logged K, D, theta_ref equals the logged torque.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.schema import load_resource

__all__ = [
    "JOINTS",
    "LEVEL_SETS",
    "coefficients",
    "continuous_parameters",
    "discrete_parameters",
    "impedance_torque_Nm",
    "level_set_parameters",
    "level_set_state",
    "polynomial",
    "reference_angles_deg",
    "stance_polynomial",
    "slope_parameters",
    "slope_state",
    "slope_state_bounds",
    "slope_weights",
    "swing_bridge",
    "tabulated_slope_range_deg",
]

JOINTS = ("ankle", "knee")
LEVEL_SETS = ("A", "B", "C", "D")


@lru_cache(maxsize=1)
def coefficients() -> dict:
    """Return the published controller coefficients (``controller_coefficients.yaml``).

    Returns
    -------
    dict
        The parsed YAML file; see its comments for the table of each entry.
    """
    return load_resource("data", "controller_coefficients.yaml")


def _phase_array(phase) -> np.ndarray:
    t = np.asarray(phase, dtype=float)
    if np.any(~np.isfinite(t)) or np.any(t < 0.0) or np.any(t > 1.0):
        raise GaitDataError("phase must be finite and within [0, 1] (0 = heel strike, 1 = next heel strike).")
    return t


def _check_joint(joint: str) -> None:
    if joint not in JOINTS:
        raise ValueError(f"joint must be one of {list(JOINTS)}; got {joint!r}.")


def polynomial(coeffs, t):
    """Evaluate ``sum_i coeffs[i] * t**i`` (coefficients from the constant term up).

    Parameters
    ----------
    coeffs : sequence of float, length n
        Polynomial coefficients c_0 ... c_{n-1}, as the thesis tables list them.
    t : array_like
        Gait phase, 0-1.

    Returns
    -------
    ndarray
        The polynomial at ``t``, same shape as ``t``.

    Examples
    --------
    >>> float(polynomial([1.0, 2.0, 3.0], 2.0))
    17.0
    """
    return np.polynomial.polynomial.polyval(np.asarray(t, dtype=float), np.asarray(coeffs, dtype=float))


def stance_polynomial(coeffs, t, *, stance_end: float):
    """The polynomial in stance (``t < stance_end``) and its constant term in swing (eq. 3.2-3.3, 4.1-4.2).

    >>> stance_polynomial([1.0, 2.0], [0.25, 0.75], stance_end=0.5).tolist()
    [1.5, 1.0]
    """
    t = np.asarray(t, dtype=float)
    return np.where(t < stance_end, polynomial(coeffs, t), coeffs[0])


def _polynomial_derivative(coeffs, t):
    return np.polynomial.polynomial.polyval(
        np.asarray(t, dtype=float), np.polynomial.polynomial.polyder(np.asarray(coeffs, dtype=float))
    )


def impedance_torque_Nm(angle_rad, velocity_rad_s, *, stiffness_Nm_per_rad, damping_Nms_per_rad, ref_angle_rad):
    """Return the impedance-law torque ``K (theta - theta_ref) + D dtheta/dt`` (eq. 3.1).

    Parameters
    ----------
    angle_rad, velocity_rad_s : array_like
        Joint angle, rad, and angular velocity, rad/s (dorsiflexion / flexion +).
    stiffness_Nm_per_rad, damping_Nms_per_rad, ref_angle_rad : array_like
        K, D and theta_ref, broadcastable against the angle.

    Returns
    -------
    ndarray
        Commanded torque, N*m; positive = plantarflexor / extensor (restoring a joint
        bent past its reference in the positive direction).

    Examples
    --------
    >>> float(impedance_torque_Nm(0.2, -1.0, stiffness_Nm_per_rad=100.0,
    ...                           damping_Nms_per_rad=2.0, ref_angle_rad=0.1))
    8.0
    """
    theta = np.asarray(angle_rad, dtype=float)
    return np.asarray(stiffness_Nm_per_rad) * (theta - np.asarray(ref_angle_rad)) + np.asarray(
        damping_Nms_per_rad
    ) * np.asarray(velocity_rad_s, dtype=float)


def swing_bridge(phase, *, stance_end, start_rad, start_slope_rad=0.0, end_rad, end_slope_rad=0.0,
                 swing_trajectory=None, blend=0.25):
    """Return the swing reference angle from toe-off to the next heel strike.

    Parameters
    ----------
    phase : array_like
        Gait phase, 0-1; values below ``stance_end`` give NaN.
    stance_end : float
        Phase of toe-off (start of swing).
    start_rad, start_slope_rad : float
        Stance reference at ``stance_end``, rad, and its slope d theta_ref / dt, rad per unit phase.
    end_rad, end_slope_rad : float
        Reference at heel strike (``t = 1``, equal to ``theta_ref(0)``) and its slope.
    swing_trajectory : callable or None
        ``f(phase) -> rad``, the desired swing trajectory (e.g. a healthy knee angle).
        None gives a cubic Hermite (Bezier) curve between the two ends.
    blend : float
        Fraction of swing over which a trajectory is blended in at each end.

    Returns
    -------
    ndarray
        Reference angle, rad, same shape as ``phase``; continuous at toe-off and at heel strike.
    """
    t = np.asarray(phase, dtype=float)
    span = 1.0 - stance_end
    u = np.clip((t - stance_end) / span, 0.0, 1.0)
    if swing_trajectory is None:
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        ref = h00 * start_rad + h10 * span * start_slope_rad + h01 * end_rad + h11 * span * end_slope_rad
    else:
        traj = np.asarray(swing_trajectory(t), dtype=float)
        # offsets that make the trajectory meet both ends, faded in and out with a smoothstep
        start_gap = start_rad - float(swing_trajectory(stance_end))
        end_gap = end_rad - float(swing_trajectory(1.0))
        a = np.clip(u / blend, 0.0, 1.0)
        b = np.clip((u - (1.0 - blend)) / blend, 0.0, 1.0)
        fade_in = 1.0 - (3 * a**2 - 2 * a**3)
        fade_out = 3 * b**2 - 2 * b**3
        ref = traj + start_gap * fade_in + end_gap * fade_out
    return np.where(t >= stance_end, ref, np.nan)


# --------------------------------------------------------------------------- section 3.2
def level_set_state(set_name: str, phase):
    """Return the finite-state-machine state of a level set (table 3.1) at each phase.

    Parameters
    ----------
    set_name : {'A', 'B', 'C', 'D'}
    phase : array_like
        Gait phase, 0-1.

    Returns
    -------
    ndarray of int
        1, 2, ... for the stance sections of table 3.1, 0 for ``phase >= 0.63`` (swing).
    """
    t = _phase_array(phase)
    if set_name not in LEVEL_SETS:
        raise ValueError(f"set_name must be one of {list(LEVEL_SETS)}; got {set_name!r}.")
    c = coefficients()
    stance_end = c["stance_end"]
    starts = [lo for lo, _ in c["level_sets"]["sections"][set_name] if lo < stance_end]
    state = np.searchsorted(np.asarray(starts), t, side="right").astype(int)
    return np.where(t >= stance_end, 0, state)


def level_set_parameters(set_name: str, phase, *, tuned: bool = True):
    """Return K, D and theta_ref of an ankle reference-angle set of section 3.2.

    Parameters
    ----------
    set_name : {'A', 'B', 'C', 'D'}
        Reference-angle set (table 3.1).
    phase : array_like
        Gait phase, 0-1.
    tuned : bool
        True: tuned reference angles (table 3.3) and ``alpha K + gamma``, ``beta D``
        (eq. 3.9-3.10, section 3.2.2.3).  False: optimised angles (table 3.2), untuned K, D.

    Returns
    -------
    K : ndarray
        Stiffness, N*m/rad, same shape as ``phase``.
    D : ndarray
        Damping, N*m*s/rad.
    theta_ref : ndarray
        Reference angle, rad (dorsiflexion +).
    """
    t = _phase_array(phase)
    if set_name not in LEVEL_SETS:
        raise ValueError(f"set_name must be one of {list(LEVEL_SETS)}; got {set_name!r}.")
    c = coefficients()
    ls = c["level_sets"]
    stance_end = c["stance_end"]
    kc, dc = ls["stiffness_coeffs_Nm_per_rad"][set_name], ls["damping_coeffs_Nms_per_rad"][set_name]
    K = stance_polynomial(kc, t, stance_end=stance_end)
    D = stance_polynomial(dc, t, stance_end=stance_end)
    refs = ls["theta_ref_tuned_rad" if tuned else "theta_ref_optimized_rad"][set_name]
    starts = np.asarray([lo for lo, _ in ls["sections"][set_name]])
    theta_ref = np.asarray(refs)[np.searchsorted(starts, t, side="right") - 1]
    if tuned:
        tune = ls["tuning"][set_name]
        K = tune["alpha"] * K + tune["gamma"]
        D = tune["beta"] * D
    return K, D, theta_ref


# --------------------------------------------------------------------------- section 3.3
def continuous_parameters(joint: str, phase, *, swing_trajectory=None):
    """Return K, D and theta_ref of the *continuous* scheme of section 3.3 (table A.2).

    Parameters
    ----------
    joint : {'ankle', 'knee'}
    phase : array_like
        Gait phase, 0-1.
    swing_trajectory : callable or None
        Desired swing trajectory ``f(phase) -> rad``; see :func:`swing_bridge`.

    Returns
    -------
    K, D, theta_ref : ndarray
        N*m/rad, N*m*s/rad, rad; the table A.2 quartics for ``phase < 0.63``, then
        ``k_0``, ``d_0`` and the swing reference.
    """
    _check_joint(joint)
    t = _phase_array(phase)
    c = coefficients()
    stance_end = c["stance_end"]
    p = c["continuous"][joint]
    kc, dc, rc = p["stiffness_coeffs_Nm_per_rad"], p["damping_coeffs_Nms_per_rad"], p["theta_ref_coeffs_rad"]
    stance = t < stance_end
    K = stance_polynomial(kc, t, stance_end=stance_end)
    D = stance_polynomial(dc, t, stance_end=stance_end)
    swing = swing_bridge(
        t, stance_end=stance_end,
        start_rad=float(polynomial(rc, stance_end)), start_slope_rad=float(_polynomial_derivative(rc, stance_end)),
        end_rad=float(rc[0]), end_slope_rad=float(rc[1]), swing_trajectory=swing_trajectory,
    )
    theta_ref = np.where(stance, polynomial(rc, t), swing)
    return K, D, theta_ref


def _component_sum(comp1, comp2, w1, w2, t, stance_end):
    value = w1 * polynomial(comp1, t) + w2 * polynomial(comp2, t)
    return np.where(t < stance_end, value, w1 * comp1[0] + w2 * comp2[0])


def discrete_parameters(joint: str, phase, *, mass_kg: float, swing_trajectory=None):
    """Return K, D and theta_ref of the *discrete* scheme of section 3.3.3.

    Parameters
    ----------
    joint : {'ankle', 'knee'}
    phase : array_like
        Gait phase, 0-1.
    mass_kg : float
        Body mass, kg (table A.3 is per kg).
    swing_trajectory : callable or None
        Desired swing trajectory ``f(phase) -> rad``; see :func:`swing_bridge`.

    Returns
    -------
    K, D, theta_ref : ndarray
        N*m/rad, N*m*s/rad, rad.  ``theta_ref`` is constant in the stance states
        [0, 0.13), [0.13, 0.40), [0.40, 0.63) (table 4.1 post tuning at 0 deg).
    """
    _check_joint(joint)
    t = _phase_array(phase)
    c = coefficients()
    stance_end = c["stance_end"]
    w1, w2 = c["discrete"]["component_weights"][joint]
    basis = c["slopes"]["basis_coeffs_per_kg"][joint]
    K = mass_kg * _component_sum(basis["stiffness"]["comp1"], basis["stiffness"]["comp2"], w1, w2, t, stance_end)
    D = mass_kg * _component_sum(basis["damping"]["comp1"], basis["damping"]["comp2"], w1, w2, t, stance_end)
    refs = np.deg2rad(reference_angles_deg(c["discrete"]["reference_slope_deg"], joint, tuned=True))
    starts = np.asarray(c["level_sets"]["sections"]["A"])[:3, 0]
    stance_ref = refs[np.clip(np.searchsorted(starts, t, side="right") - 1, 0, 2)]
    swing = swing_bridge(t, stance_end=stance_end, start_rad=float(refs[2]), end_rad=float(refs[0]),
                         swing_trajectory=swing_trajectory)
    theta_ref = np.where(t < stance_end, stance_ref, swing)
    return K, D, theta_ref


# --------------------------------------------------------------------------- chapter 4
def _weight(spec: dict, slope_deg: float) -> float:
    if spec["downslope_only"] and slope_deg >= 0:
        return 0.0
    return float(polynomial(spec["coeffs"], slope_deg))


def tabulated_slope_range_deg() -> tuple[float, float]:
    """Return the slope range of tables 4.1 and 4.2, deg (-10, +10).

    Returns
    -------
    tuple of float
        Lowest and highest tabulated slope angle, deg (upslope +).
    """
    slopes = coefficients()["slopes"]["reference_angles_deg"]["slopes_deg"]
    return float(min(slopes)), float(max(slopes))


def _check_slope(slope_deg, *, extrapolate: bool) -> float:
    psi = float(slope_deg)
    low, high = tabulated_slope_range_deg()
    if not np.isfinite(psi):
        raise GaitDataError(f"slope_deg must be a finite slope angle in deg; got {psi}.")
    if not extrapolate and not low <= psi <= high:
        raise GaitDataError(
            f"slope_deg = {psi:g} deg is outside the tabulated {low:g} to {high:g} deg of tables 4.1-4.2. "
            "Use a slope within that range, or pass extrapolate=True to evaluate the table 4.2 weight "
            "polynomials beyond it (table 4.1 reference angles are then held at the end values)."
        )
    return psi


def slope_weights(joint: str, *, slope_deg: float, extrapolate: bool = False) -> dict:
    """Return the basis-function weights of table 4.2 at a slope.

    Parameters
    ----------
    joint : {'ankle', 'knee'}
    slope_deg : float
        Slope angle psi, deg (upslope +), within :func:`tabulated_slope_range_deg`.
    extrapolate : bool
        Evaluate the table 4.2 polynomials outside the tabulated -10 to +10 deg too.

    Returns
    -------
    dict
        ``{'w_K1': ..., 'w_K2': ..., 'w_D1': ..., 'w_D2': ...}`` (dimensionless).

    Raises
    ------
    GaitDataError
        If ``slope_deg`` is not finite, or outside -10 to +10 deg without ``extrapolate``.

    Examples
    --------
    >>> slope_weights("ankle", slope_deg=-5.0)["w_K1"]
    0.625
    """
    _check_joint(joint)
    slope_deg = _check_slope(slope_deg, extrapolate=extrapolate)
    specs = coefficients()["slopes"]["weights"][joint]
    return {name: round(_weight(spec, float(slope_deg)), 12) for name, spec in specs.items()}


def slope_state_bounds(*, slope_deg: float | None = None) -> tuple[float, float, float]:
    """Return the chapter 4 state bounds (flat foot, heel off, toe off) as gait phases.

    Parameters
    ----------
    slope_deg : float, optional
        Slope angle, deg.  Accepted for symmetry with the other chapter 4 functions; the
        bounds do not depend on it.

    Returns
    -------
    tuple of float
        0.13, 0.40, 0.63: the set A sections of table 3.1 (the section 3.3.3 states),
        the same at every slope.

    Notes
    -----
    Section 4.7: the phase-variable scheme does not account for toe-off timing changing
    with slope, so the controller switches at the level-ground phases whatever the slope.
    """
    c = coefficients()
    starts = [lo for lo, _ in c["level_sets"]["sections"]["A"]]
    return float(starts[1]), float(starts[2]), float(c["stance_end"])


def slope_state(phase, *, slope_deg: float | None = None):
    """Return the chapter 4 state (1-3 in stance, 0 in swing) at each phase.

    Parameters
    ----------
    phase : array_like
        Gait phase, 0-1.
    slope_deg : float, optional
        Slope angle, deg; the states do not depend on it (:func:`slope_state_bounds`).

    Returns
    -------
    ndarray of int
        Same shape as ``phase``.
    """
    t = _phase_array(phase)
    ff, ho, to = slope_state_bounds(slope_deg=slope_deg)
    state = 1 + (t >= ff).astype(int) + (t >= ho).astype(int)
    return np.where(t >= to, 0, state)


def reference_angles_deg(slope_deg: float, joint: str, *, tuned: bool = True):
    """Return the state reference angles of table 4.1 at a slope, deg.

    Parameters
    ----------
    slope_deg : float
        Slope angle, deg; linear interpolation between the tabulated -10, -5, 0, 5,
        10 deg (table 4.1 caption), held constant beyond them.
    joint : {'ankle', 'knee'}
    tuned : bool
        Post-tuning columns (True) or the optimisation columns (False).

    Returns
    -------
    ndarray
        Ankle: states 1-4 (4 = swing); knee: states 1-3.  Degrees, dorsiflexion / flexion +.

    Examples
    --------
    >>> reference_angles_deg(2.5, "ankle").tolist()
    [2.0, -2.0, -10.0, 3.0]
    """
    _check_joint(joint)
    table = coefficients()["slopes"]["reference_angles_deg"]
    values = np.asarray(table[f"{joint}_{'tuned' if tuned else 'optimized'}"], dtype=float)
    slopes = np.asarray(table["slopes_deg"], dtype=float)
    return np.array([np.interp(float(slope_deg), slopes, values[:, j]) for j in range(values.shape[1])])


def slope_parameters(joint: str, phase, *, slope_deg: float, mass_kg: float, tuned: bool = True,
                     swing_trajectory=None, extrapolate: bool = False):
    """Return K, D and theta_ref of the chapter 4 sloped-walking controller.

    Parameters
    ----------
    joint : {'ankle', 'knee'}
    phase : array_like
        Gait phase, 0-1.
    slope_deg : float
        Slope angle psi, deg (upslope +), within :func:`tabulated_slope_range_deg`.
    mass_kg : float
        Body mass, kg; multiplies the per-kg basis functions before tuning (section 4.3.1).
    tuned : bool
        True: ``alpha = 1`` (0.67 downslope), ``beta = 1``, ``gamma = 50`` and the
        post-tuning reference angles (section 4.5, table 4.1).  False: no tuning,
        optimisation reference angles.
    swing_trajectory : callable or None
        Knee only: desired swing trajectory ``f(phase) -> rad``; see :func:`swing_bridge`.
    extrapolate : bool
        Allow a slope outside -10 to +10 deg: the table 4.2 weights are extrapolated,
        the table 4.1 reference angles held at the end values.

    Returns
    -------
    K, D, theta_ref : ndarray
        N*m/rad, N*m*s/rad, rad.  K and D follow eq. 4.10-4.11 until toe off (0.63, the
        same at every slope; :func:`slope_state_bounds`) and their constant terms after
        (eq. 4.1-4.2).  Not clipped: see "Published coefficients that go negative".

    Raises
    ------
    GaitDataError
        If ``slope_deg`` is not finite, or outside -10 to +10 deg without ``extrapolate``.
    """
    _check_joint(joint)
    t = _phase_array(phase)
    c = coefficients()
    slope_deg = _check_slope(slope_deg, extrapolate=extrapolate)
    ff, ho, to = slope_state_bounds(slope_deg=slope_deg)
    w = slope_weights(joint, slope_deg=slope_deg, extrapolate=extrapolate)
    basis = c["slopes"]["basis_coeffs_per_kg"][joint]
    K = mass_kg * _component_sum(basis["stiffness"]["comp1"], basis["stiffness"]["comp2"], w["w_K1"], w["w_K2"], t, to)
    D = mass_kg * _component_sum(basis["damping"]["comp1"], basis["damping"]["comp2"], w["w_D1"], w["w_D2"], t, to)
    if tuned:
        tune = c["slopes"]["tuning"]
        alpha = tune["alpha_downslope"] if slope_deg < 0 else tune["alpha"]
        K = alpha * K + tune["gamma"]
        D = tune["beta"] * D
    refs = np.deg2rad(reference_angles_deg(slope_deg, joint, tuned=tuned))
    state_index = np.clip((t >= ff).astype(int) + (t >= ho).astype(int), 0, 2)
    stance_ref = refs[state_index]
    if joint == "ankle":
        swing = np.full_like(t, refs[3])
    else:
        swing = swing_bridge(t, stance_end=to, start_rad=float(refs[2]), end_rad=float(refs[0]),
                             swing_trajectory=swing_trajectory)
    theta_ref = np.where(t < to, stance_ref, swing)
    return K, D, theta_ref
