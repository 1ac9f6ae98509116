"""Impedance model shared by the fits: stance polynomials, the torque of eq. 3.1, fit results.

The impedance law of the dissertation is ``tau = K(t) (theta - theta_ref(t)) + D(t) dtheta/dt``
(eq. 3.1), with the gait phase ``t`` from 0 (heel strike) to 1 (next heel strike).  K and D
are polynomials of ``t`` in stance and their constant terms in swing (eq. 3.2-3.3, 4.1-4.2).
Coefficients are listed from the constant term up, as in tables A.1-A.3.

Internally the fits use shifted Legendre polynomials of stance (:func:`stance_basis`), which
keep the design matrices well conditioned; :func:`to_monomial` turns their coefficients into
the coefficients of ``t`` that the tables list.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.impedance.published import polynomial, stance_polynomial

__all__ = [
    "FitResult",
    "check_curve",
    "polynomial",
    "from_monomial",
    "stance_basis",
    "to_monomial",
]


def stance_basis(phase, *, stance_end: float, order: int, swing_constant: bool = True) -> np.ndarray:
    """Return the design matrix of the stance polynomials in a Legendre basis of ``[0, stance_end]``.

    Column j is ``P_j(2 t / stance_end - 1)`` (shifted Legendre polynomial), which keeps the
    least-squares problems well conditioned; :func:`to_monomial` turns the coefficients of
    this basis into the thesis's ``sum_i c_i t**i`` form.

    Parameters
    ----------
    phase : array_like, shape (n,)
        Gait phase, 0-1.
    stance_end : float
        Toe-off phase phi_TO.
    order : int
        Polynomial order (4 in the thesis).
    swing_constant : bool
        True: rows with ``t >= stance_end`` hold the basis at ``t = 0`` (the swing value is
        the constant term k_0 = K(0), eq. 3.2-3.3).

    Returns
    -------
    ndarray, shape (n, order + 1)
    """
    t = np.asarray(phase, dtype=float)
    x = 2.0 * t / float(stance_end) - 1.0
    basis = np.polynomial.legendre.legvander(x, int(order))
    if swing_constant:
        swing = t >= stance_end
        basis[swing] = np.polynomial.legendre.legvander(np.array([-1.0]), int(order))[0]
    return basis


@functools.lru_cache(maxsize=64)
def _monomial_matrix(size: int, stance_end: float) -> np.ndarray:
    """Column j: the coefficients of ``t`` of the j-th :func:`stance_basis` column (the map is linear)."""
    columns = []
    for j in range(size):
        leg = np.polynomial.Legendre(np.eye(size)[j], domain=[0.0, stance_end])
        c = leg.convert(kind=np.polynomial.Polynomial, domain=[-1.0, 1.0], window=[-1.0, 1.0]).coef
        columns.append(np.pad(c, (0, size - c.size)))
    matrix = np.column_stack(columns)
    matrix.flags.writeable = False
    return matrix


def to_monomial(coeffs_legendre, *, stance_end: float) -> np.ndarray:
    """Coefficients ``c_0..c_m`` of ``t`` from the coefficients of the :func:`stance_basis` columns."""
    a = np.asarray(coeffs_legendre, dtype=float)
    return _monomial_matrix(a.size, float(stance_end)) @ a


def from_monomial(coeffs, *, stance_end: float) -> np.ndarray:
    """Coefficients of the :func:`stance_basis` columns from ``c_0..c_m`` of ``t``."""
    c = np.asarray(coeffs, dtype=float)
    poly = np.polynomial.Polynomial(c)
    a = poly.convert(kind=np.polynomial.Legendre, domain=[0.0, float(stance_end)]).coef
    return np.pad(a, (0, c.size - a.size))


def check_curve(phase, angle_rad, velocity_rad_s, torque_Nm, *, what: str = "curves"):
    """Return the four curves as float arrays after checking shape, finiteness and phase order.

    Raises
    ------
    GaitDataError
        Unequal lengths, fewer than 11 samples, non-finite values, or phases not strictly
        increasing within [0, 1].
    """
    arrays = [np.asarray(a, dtype=float).ravel() for a in (phase, angle_rad, velocity_rad_s, torque_Nm)]
    n = arrays[0].size
    if any(a.size != n for a in arrays):
        raise GaitDataError(f"{what}: phase, angle, velocity and torque must have the same length; "
                            f"got {[a.size for a in arrays]}.")
    if n < 11:
        raise GaitDataError(f"{what}: need at least 11 samples over the gait cycle; got {n}.")
    for name, a in zip(("phase", "angle", "velocity", "torque"), arrays):
        if not np.all(np.isfinite(a)):
            raise GaitDataError(f"{what}: {name} has {int(np.sum(~np.isfinite(a)))} non-finite value(s).")
    t = arrays[0]
    if t[0] < 0.0 or t[-1] > 1.0 or np.any(np.diff(t) <= 0):
        raise GaitDataError(f"{what}: phase must increase strictly within [0, 1]; got {t[0]:g} to {t[-1]:g}.")
    return arrays


@dataclass
class FitResult:
    """The fitted impedance functions of one joint and one condition, and how well they fit.

    Attributes
    ----------
    scheme : str
        ``'discrete'`` (section 3.2, eq. 3.2-3.8) or ``'continuous'`` (section 3.3, eq. 3.11-3.20).
    stance_end : float
        Toe-off phase phi_TO used by the fit.
    stiffness_coeffs, damping_coeffs : ndarray
        k_0..k_m [N*m/rad] and d_0..d_n [N*m*s/rad] of the stance polynomials of ``t``.
    ref_angles_rad : ndarray
        Discrete: one reference angle per section [rad]; continuous: the stance polynomial
        coefficients theta_0..theta_4 [rad].
    section_starts : ndarray
        Discrete: phase where each section starts (first 0); continuous: ``[0.0]``.
    iterations : int
        Alternations of the two sub-problems until eq. 3.20 held.
    step_changes : ndarray
        e^(i) of eq. 3.19 for every iteration.
    phase, torque_data_Nm, torque_fit_Nm : ndarray
        The samples the cost was evaluated on, the data and the fitted torque.
    violations : dict
        Largest violation of each constraint group at the solution (same unit as the constraint).
    settings : dict
        The fit's options (bounds, end constraints, smoothness, ...), echoed in the output.
    active : dict
        Per constraint group: True when it holds with equality somewhere at the solution
        (equalities always); which phases, :func:`gaitstats.impedance.uncertainty.active_constraints`.
    """

    scheme: str
    stance_end: float
    stiffness_coeffs: np.ndarray
    damping_coeffs: np.ndarray
    ref_angles_rad: np.ndarray
    section_starts: np.ndarray
    iterations: int
    step_changes: np.ndarray
    phase: np.ndarray
    torque_data_Nm: np.ndarray
    torque_fit_Nm: np.ndarray
    violations: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)
    active: dict = field(default_factory=dict)

    @property
    def torque_rms_error_Nm(self) -> float:
        """Root-mean-square of ``torque_fit - torque_data`` over the fitted samples, N*m."""
        return float(np.sqrt(np.mean((self.torque_fit_Nm - self.torque_data_Nm) ** 2)))

    @property
    def peak_torque_Nm(self) -> float:
        """Largest absolute data torque over the fitted samples, N*m."""
        return float(np.max(np.abs(self.torque_data_Nm)))

    @property
    def torque_rms_error_pct_of_peak(self) -> float:
        """:attr:`torque_rms_error_Nm` as a percentage of :attr:`peak_torque_Nm`."""
        return 100.0 * self.torque_rms_error_Nm / self.peak_torque_Nm

    def parameters(self, phase):
        """Return ``K [N*m/rad], D [N*m*s/rad], theta_ref [rad]`` at ``phase`` (0-1).

        Swing (``t >= stance_end``) has ``K = k_0``, ``D = d_0``.  The discrete reference is
        piecewise constant on the sections; the continuous reference is the stance
        polynomial, NaN in swing (the thesis tracks a trajectory there, section 3.3).
        """
        t = np.asarray(phase, dtype=float)
        stance = t < self.stance_end
        K = stance_polynomial(self.stiffness_coeffs, t, stance_end=self.stance_end)
        D = stance_polynomial(self.damping_coeffs, t, stance_end=self.stance_end)
        if self.scheme == "discrete":
            index = np.searchsorted(self.section_starts, t, side="right") - 1
            ref = np.asarray(self.ref_angles_rad)[np.clip(index, 0, len(self.ref_angles_rad) - 1)]
        else:
            ref = np.where(stance, polynomial(self.ref_angles_rad, t), np.nan)
        return K, D, ref

    def to_dict(self) -> dict:
        """A JSON-ready summary: coefficients, iterations, error, constraint violations."""
        return {
            "scheme": self.scheme,
            "stance_end": self.stance_end,
            "stiffness_coeffs_Nm_per_rad": self.stiffness_coeffs.tolist(),
            "damping_coeffs_Nms_per_rad": self.damping_coeffs.tolist(),
            ("ref_angles_rad" if self.scheme == "discrete" else "theta_ref_coeffs_rad"): self.ref_angles_rad.tolist(),
            "section_starts": self.section_starts.tolist(),
            "iterations": self.iterations,
            "torque_rms_error_Nm": self.torque_rms_error_Nm,
            "peak_torque_Nm": self.peak_torque_Nm,
            "torque_rms_error_pct_of_peak": self.torque_rms_error_pct_of_peak,
            "constraint_violations": self.violations,
            "constraint_active": self.active,
            "settings": self.settings,
        }
