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

__all__ = ["deflection", "meet_discrete_constraints", "noisy_cycles", "trajectory"]

_SHAPES = {  # joint -> (late, early and third-harmonic stance deflections [rad], swing bump [rad])
    "ankle": (0.85, -0.9, 0.0, 0.20),
    "knee": (-0.6, 1.6, 0.0, 0.45),
}


def deflection(u, *, joint: str) -> np.ndarray:
    """Return the stance deflection ``delta(u)`` [rad] of :func:`trajectory`, ``u = t / phi_TO``.

    ``delta = sin(pi u)^2 (a exp(3 (u - 1)) + b exp(-4 u) + c sin(3 pi u))``: ``delta(0) = 0``,
    ``delta(1) = 0`` and ``delta'(1) = 0``.  Not a polynomial, on purpose: on a polynomial
    trajectory the torque is a polynomial too, and K(t) theta(t) could not be told from
    K(t) theta_ref(t).  Even so the continuous fit is badly conditioned (docs/impedance.md):
    the smallest singular value of its column-normalised Jacobian is 7e-8 of the largest
    (ankle; 2e-5 with ``c = 0.1``).  ``c`` is 0 by default.
    """
    late, early, third, _ = _SHAPES[joint]
    u = np.asarray(u, dtype=float)
    return np.sin(np.pi * u) ** 2 * (late * np.exp(3.0 * (u - 1.0)) + early * np.exp(-4.0 * u)
                                     + third * np.sin(3.0 * np.pi * u))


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
    bump = _SHAPES[joint][3]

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


def meet_discrete_constraints(coeffs, *, stance_end: float = 0.63) -> np.ndarray:
    """Return stance-polynomial coefficients changed as little as needed to meet eq. 3.5-3.7.

    The published table A.1 polynomials end stance far from their swing value (set A:
    ``K(0.63^-) = -50.5`` vs ``k_0 = 2.21`` N*m/rad), so they violate the continuity of eq. 3.7
    and ``K >= 0`` of eq. 3.5 that the discrete fit imposes.  A recovery test needs a truth
    inside the constraint set: this adds the multiple of ``t^4`` that makes ``p(stance_end) =
    p(0)``, then the constant that lifts the minimum over stance (exact, from the critical points) to 0 when it
    is negative.

    Parameters
    ----------
    coeffs : array_like
        c_0..c_m of ``sum c_i t^i`` (m >= 1).
    stance_end : float
        Toe-off phase.

    Returns
    -------
    ndarray
        Adjusted coefficients, same length.
    """
    c = np.array(coeffs, dtype=float)
    poly = np.polynomial.polynomial
    c[-1] += (c[0] - poly.polyval(stance_end, c)) / stance_end ** (c.size - 1)
    # the minimum over the whole of stance (end points and real critical points), not over a grid:
    # between grid points a quartic can dip below its grid minimum (set A damping: by 6e-5 on 201 points)
    roots = poly.polyroots(poly.polyder(c)) if c.size > 2 else np.array([])
    real = roots.real[(np.abs(roots.imag) < 1e-12) & (roots.real > 0.0) & (roots.real < stance_end)]
    low = float(np.min(poly.polyval(np.concatenate([[0.0, stance_end], real]), c)))
    c[0] -= min(low, 0.0)
    return c


def noisy_cycles(joint: str, *, n_cycles: int, rng: np.random.Generator, torque_noise_pct: float = 1.0,
                 angle_noise_deg: float = 0.5, stance_end: float = 0.63, stride_s: float = 1.2,
                 n_points: int = 101, harmonics: int = 4):
    """Cycles of the table A.2 impedance law on :func:`trajectory` with measurement noise, and the truth.

    Each cycle's torque is eq. 3.1 with the table A.2 K, D, theta_ref of ``joint`` on the noise-free
    trajectory, plus independent Gaussian noise of ``torque_noise_pct`` % of the peak torque per
    sample.  Each cycle's angle is measured with a smooth error (the sum of sines and cosines of
    1..``harmonics`` per cycle with random Gaussian amplitudes, RMS ``angle_noise_deg``: marker and
    soft-tissue error is slow), and its velocity carries that error's derivative.

    Parameters
    ----------
    joint : {'ankle', 'knee'}
    n_cycles : int
    rng : numpy.random.Generator
    torque_noise_pct, angle_noise_deg : float
        Noise levels: SD of the torque noise, % of peak torque; RMS of the angle error, deg.
    stance_end, stride_s, n_points :
        As :func:`trajectory`.
    harmonics : int
        Highest harmonic of the angle error, per cycle.

    Returns
    -------
    phase : ndarray, shape (n_points,)
    angle_rad, velocity_rad_s, torque_Nm : ndarray, shape (n_cycles, n_points)
    truth : dict
        ``K`` [N*m/rad], ``D`` [N*m*s/rad], ``theta_ref`` [rad] of table A.2 at ``phase``.
    """
    from gaitstats.impedance import published

    c = published.coefficients()["continuous"][joint]
    t, theta, omega = trajectory(lambda x: np.polynomial.polynomial.polyval(x, c["theta_ref_coeffs_rad"]),
                                 joint=joint, stance_end=stance_end, stride_s=stride_s, n_points=n_points)
    K, D, ref = published.continuous_parameters(joint, t)
    tau = published.impedance_torque_Nm(theta, omega, stiffness_Nm_per_rad=K, damping_Nms_per_rad=D,
                                        ref_angle_rad=ref)
    n = int(n_cycles)
    h = np.arange(1, int(harmonics) + 1)
    # E[mean square] of sum_h a_h sin + b_h cos with var(a) = var(b) = s^2 is harmonics * s^2
    s = np.deg2rad(angle_noise_deg) / np.sqrt(h.size)
    a, b = rng.normal(0.0, s, size=(n, h.size)), rng.normal(0.0, s, size=(n, h.size))
    arg = 2.0 * np.pi * h[None, :] * t[:, None]                      # (n_points, harmonics)
    error = a @ np.sin(arg).T + b @ np.cos(arg).T
    d_error = (a * 2.0 * np.pi * h) @ np.cos(arg).T - (b * 2.0 * np.pi * h) @ np.sin(arg).T
    noise = rng.normal(0.0, torque_noise_pct / 100.0 * np.max(np.abs(tau)), size=(n, t.size))
    return (t, theta[None, :] + error, omega[None, :] + d_error / float(stride_s), tau[None, :] + noise,
            {"K": K, "D": D, "theta_ref": ref})
