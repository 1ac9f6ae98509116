"""Healthy-like joint trajectories for recovery tests and benchmarks of the impedance fits.

A recovery test generates torques from known impedance functions on a trajectory, fits them
back and compares.  The continuous scheme (section 3.3) constrains theta_ref to the data at
heel strike and toe off (eq. 3.16-3.18), so a trajectory that the published table A.2
functions can reproduce must pass through their theta_ref there: :func:`trajectory` builds
``theta(t) = theta_ref(t) + delta(t)`` in stance with a deflection ``delta`` that is zero at
heel strike and zero with zero slope at toe off, and a smooth periodic swing (cubic Hermite
plus a swing bump).  Shapes follow healthy walking (ankle: early plantarflexion, mid-stance
dorsiflexion, push-off; knee: loading flexion, extension, pre-swing and swing flexion); the
numbers are generating choices, not data.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["deflection", "trajectory"]

_SHAPES = {  # joint -> (amplitudes of u^5 (1-u)^2 and u (1-u)^4 deflections [rad], swing bump [rad])
    "ankle": (0.23, -0.12, 0.20),
    "knee": (-0.25, 0.40, 0.45),
}


def deflection(u, *, joint: str) -> np.ndarray:
    """Return the stance deflection ``delta(u)`` [rad] of :func:`trajectory`, ``u = t / phi_TO``.

    ``delta(0) = 0``, ``delta(1) = 0`` and ``delta'(1) = 0``.
    """
    late, early, _ = _SHAPES[joint]
    u = np.asarray(u, dtype=float)
    return late * u**5 * (1 - u) ** 2 / 0.0185 + early * u * (1 - u) ** 4 / 0.08192


def trajectory(ref: Callable, *, joint: str, stance_end: float = 0.63, stride_s: float = 1.2,
               n_points: int = 101):
    """Return ``phase, angle_rad, velocity_rad_s`` of a periodic healthy-like trajectory.

    Parameters
    ----------
    ref : callable
        ``ref(t) -> rad``: the stance reference angle the trajectory deflects from (e.g. the
        table A.2 polynomial); for a piecewise-constant reference pass any smooth curve.
    joint : {'ankle', 'knee'}
        Selects the deflection and swing shapes.
    stance_end : float
        Toe-off phase phi_TO.
    stride_s : float
        Stride duration, s: velocity = d theta / d t / stride_s.
    n_points : int
        Samples over the cycle, 0-100 % inclusive.

    Returns
    -------
    phase, angle_rad, velocity_rad_s : ndarray, shape (n_points,)
        ``angle(0) = angle(1) = ref(0)``, ``angle(stance_end) = ref(stance_end)``.
    """
    phi = float(stance_end)

    def stance(t):
        return np.asarray(ref(t), dtype=float) + deflection(t / phi, joint=joint)

    h = 1e-6
    start, start_slope = float(stance(0.0)), float((stance(h) - stance(0.0)) / h)
    end, end_slope = float(stance(phi)), float((stance(phi) - stance(phi - h)) / h)
    span = 1.0 - phi
    bump = _SHAPES[joint][2]

    def swing(t):
        v = (np.asarray(t, dtype=float) - phi) / span
        h00, h10 = 2 * v**3 - 3 * v**2 + 1, v**3 - 2 * v**2 + v
        h01, h11 = -2 * v**3 + 3 * v**2, v**3 - v**2
        return (h00 * end + h10 * span * end_slope + h01 * start + h11 * span * start_slope
                + bump * np.sin(np.pi * v) ** 2)

    def angle(t):
        t = np.asarray(t, dtype=float)
        return np.where(t < phi, stance(np.minimum(t, phi)), swing(np.maximum(t, phi)))

    t = np.linspace(0.0, 1.0, int(n_points))
    step = 1e-6
    lo, hi = np.clip(t - step, 0.0, 1.0), np.clip(t + step, 0.0, 1.0)
    # one-sided at the cycle ends and at toe off, where the two pieces meet with equal slope
    velocity = (angle(hi) - angle(lo)) / (hi - lo) / float(stride_s)
    return t, angle(t), velocity
