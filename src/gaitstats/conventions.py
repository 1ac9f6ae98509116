"""Sign conventions and units, written down once.

Every table gaitstats writes and every function it exposes follows these rules;
``tests/test_conventions.py`` checks them on analytic cases and on the real
normative curves of Schwartz et al. (2008).

Angles (sagittal plane)
    Ankle: dorsiflexion positive, plantarflexion negative.
    Knee: flexion positive, extension towards 0.

Joint moments (internal)
    Ankle: plantarflexor moment positive.  Knee: extensor moment positive.
    This is the sign the impedance law of the dissertation gives
    (eq. 3.1, ``tau = K (theta - theta_ref) + D dtheta/dt``: a joint bent past its
    reference angle in the positive-angle direction meets a positive, restoring
    moment) and the sign of the Schwartz 2008 moments.

Joint power
    Positive when the joint generates energy (ankle push-off), negative when it
    absorbs energy.  Because the moment is positive *against* the positive angle
    direction, ``P = -M * dtheta/dt``; see :func:`joint_power_W`.

Ground reaction force
    Vertical component positive upwards (the force the belt exerts on the foot).

Gait cycle
    Heel strike to the next heel strike of the same foot, 0-100 %, 101 points.

Units
    Inside the package: s, m, N, N*m, rad, rad/s, W.  Degrees and millimetres only
    in ``_deg`` / ``_mm`` columns and in figures.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ANGLE_POSITIVE",
    "MOMENT_POSITIVE",
    "STANDARD_GRAVITY_M_S2",
    "body_weight_N",
    "joint_power_W",
    "moment_aligned_velocity_rad_s",
]

#: Which way a positive angle points, per joint.
ANGLE_POSITIVE = {"ankle": "dorsiflexion", "knee": "flexion"}
#: Which internal moment is positive, per joint.
MOMENT_POSITIVE = {"ankle": "plantarflexor", "knee": "extensor"}
#: Standard gravity (CGPM 1901), m/s^2: turns body mass into body weight.
STANDARD_GRAVITY_M_S2 = 9.80665


def body_weight_N(mass_kg: float) -> float:
    """Return the weight of a body of ``mass_kg`` kilograms at standard gravity, N.

    >>> round(body_weight_N(70.0), 4)
    686.4655
    """
    return mass_kg * STANDARD_GRAVITY_M_S2


def moment_aligned_velocity_rad_s(angular_velocity_rad_s):
    """Return the joint angular velocity expressed in the moment's sign convention.

    Parameters
    ----------
    angular_velocity_rad_s : array_like
        Rate of change of the joint angle in the angle convention (dorsiflexion or
        flexion positive), rad/s.

    Returns
    -------
    ndarray
        Angular velocity positive in the direction of a positive moment
        (plantarflexion / extension), rad/s.
    """
    return -np.asarray(angular_velocity_rad_s, dtype=float)


def joint_power_W(moment_Nm, angular_velocity_rad_s):
    """Return joint power, positive when the joint generates energy.

    Parameters
    ----------
    moment_Nm : array_like
        Internal joint moment, plantarflexor / extensor positive, N*m
        (or N*m/kg, giving W/kg).
    angular_velocity_rad_s : array_like
        Joint angular velocity in the angle convention (dorsiflexion / flexion
        positive), rad/s, same shape as ``moment_Nm``.

    Returns
    -------
    ndarray
        Joint power, W (or W/kg).

    Examples
    --------
    Push-off: plantarflexor moment while the ankle plantarflexes generates energy.

    >>> float(joint_power_W(100.0, -2.0))
    200.0
    """
    moment = np.asarray(moment_Nm, dtype=float)
    return moment * moment_aligned_velocity_rad_s(angular_velocity_rad_s)
