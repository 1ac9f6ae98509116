"""Continuous impedance fit of section 3.3 (eq. 3.11-3.20): K, D and theta_ref as stance polynomials.

In stance ``K(t) = sum k_i t^i``, ``D(t) = sum d_i t^i`` and ``theta_ref(t) = sum theta_i t^i``
(eq. 3.11, order 4).  The product ``K(t) theta_ref(t)`` makes the torque fit non-convex, so the
thesis alternates two convex sub-problems from a zero initial guess:

1. ``min ||tau_data - tau||_2`` over k_i, d_i with ``lb <= K, D <= ub`` (eq. 3.12-3.13);
2. ``min ||tau_data - tau||_2`` over theta_i with ``lb <= theta_ref <= ub`` (eq. 3.14-3.15),
   ``theta_ref(0) = theta_data(1)`` (eq. 3.16), ``theta_ref(phi_TO) = theta_data(phi_TO)``
   (eq. 3.17) and ``|Delta theta_ref / Delta t - Delta theta_data / Delta t| <= c`` at phi_TO
   (eq. 3.18, c = 0.0035);

until the coefficient changes e^(i) of eq. 3.19 summed over five consecutive iterations are at
most 0.01 (eq. 3.20).  Bounds are table 3.4; the cost covers stance only (impedance control runs
in stance).  Each sub-problem is a QP solved by Clarabel (:mod:`gaitstats.impedance._qp`).

Interpretation: the thesis gives ``Delta t = 1`` for eq. 3.18 without a unit; here Delta t is
one sample of a 101-point cycle (1 % of the gait cycle), so the slope of theta_ref may differ
from the data's by 0.0035 rad per 1 % (0.35 rad per unit phase).
"""

from __future__ import annotations

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.impedance._qp import QuadraticProgram, alternate, bounds, equal, gauss_newton_step, joint_program
from gaitstats.impedance.model import FitResult, check_curve, from_monomial, stance_basis, to_monomial

__all__ = ["TABLE_3_4_BOUNDS", "fit_continuous", "roughness_rows", "scaled_bounds"]

#: Table 3.4: bounds of the continuous fit per joint: K [N*m/rad], D [N*m*s/rad], theta_ref [deg].
TABLE_3_4_BOUNDS = {
    "ankle": {"K_Nm_per_rad": (20.0, 250.0), "D_Nms_per_rad": (0.1, 3.0), "theta_ref_deg": (-12.0, 12.0)},
    "knee": {"K_Nm_per_rad": (20.0, 250.0), "D_Nms_per_rad": (0.1, 3.0), "theta_ref_deg": (0.0, 40.0)},
}


def scaled_bounds(joint: str, *, mass_kg: float, theta_ref_deg=None) -> dict:
    """Table 3.4 bounds divided by a body mass, for curves normalised to body mass (N*m/kg).

    Parameters
    ----------
    joint : {'ankle', 'knee'}
    mass_kg : float
        Body mass the table 3.4 bounds are taken to hold for, kg.
    theta_ref_deg : (float, float) or None
        Replacement theta_ref bounds, deg (None keeps table 3.4).

    Returns
    -------
    dict
        Same keys as :data:`TABLE_3_4_BOUNDS`; K and D bounds per kg.
    """
    b = TABLE_3_4_BOUNDS[joint]
    return {"K_Nm_per_rad": tuple(v / mass_kg for v in b["K_Nm_per_rad"]),
            "D_Nms_per_rad": tuple(v / mass_kg for v in b["D_Nms_per_rad"]),
            "theta_ref_deg": tuple(theta_ref_deg) if theta_ref_deg is not None else b["theta_ref_deg"]}


def _checked_bounds(joint, bounds_):
    if bounds_ is None:
        if joint not in TABLE_3_4_BOUNDS:
            raise GaitDataError(f"no table 3.4 bounds for joint {joint!r}; give bounds= or use 'ankle' / 'knee'.")
        bounds_ = TABLE_3_4_BOUNDS[joint]
    out = {}
    for key in ("K_Nm_per_rad", "D_Nms_per_rad", "theta_ref_deg"):
        lo, hi = (float(v) for v in bounds_[key])
        if not lo < hi:
            raise GaitDataError(f"bounds {key}: lower {lo:g} must be below upper {hi:g}.")
        out[key] = (lo, hi)
    return out


def _end_conditions(t_all, theta_all, *, stance_end, slope_step, what):
    """theta_data(1), theta_data(phi_TO) and the data slope at phi_TO (rad per unit phase)."""
    if t_all[-1] != 1.0:
        raise GaitDataError(f"{what}: eq. 3.16 needs the angle at 100 % of the cycle; the last sample is at "
                            f"{100 * t_all[-1]:g} %.")
    h = float(slope_step)
    slope = (np.interp(stance_end + h / 2, t_all, theta_all) - np.interp(stance_end - h / 2, t_all, theta_all)) / h
    return float(theta_all[-1]), float(np.interp(stance_end, t_all, theta_all)), float(slope)


#: Points of normalised stance on which the smoothness penalty's second derivatives are taken.
_ROUGHNESS_POINTS = 51


def roughness_rows(*, stance_end: float, order: int, b: dict):
    """Rows whose squared sum is the roughness of K, D (first) and theta_ref (second), per bound range.

    For a stance polynomial ``p`` with Legendre coefficients ``a`` (:func:`stance_basis`), the
    rows give ``sqrt(mean_u (p''(u) / range_p)^2)`` over ``u = t / phi_TO`` on
    :data:`_ROUGHNESS_POINTS` points, ``range_p`` the parameter's bound range (theta_ref in rad):
    a dimensionless roughness, so one weight fits all three functions and any unit.

    Returns
    -------
    R_kd : ndarray, shape (2 m, 2 (order + 1))
    R_ref : ndarray, shape (m, order + 1)
    """
    u = np.linspace(-1.0, 1.0, _ROUGHNESS_POINTS)
    # d^2/du^2 with u = t / phi in [0, 1]: the Legendre variable x = 2u - 1 gives a factor 4
    second = np.column_stack([4.0 * np.polynomial.Legendre.basis(j).deriv(2)(u) for j in range(int(order) + 1)])
    second /= np.sqrt(_ROUGHNESS_POINTS)
    ranges = [float(np.diff(b[key])[0]) for key in ("K_Nm_per_rad", "D_Nms_per_rad")]
    ranges.append(float(np.deg2rad(np.diff(b["theta_ref_deg"])[0])))
    zero = np.zeros_like(second)
    R_kd = np.block([[second / ranges[0], zero], [zero, second / ranges[1]]])
    return R_kd, second / ranges[2]


def _sub_problems(*, grid, stance_end, order, b, ends, slope_c_rad, slope_step, end_constraints=True):
    """The two QPs of eq. 3.12-3.13 and eq. 3.14-3.18 with their named constraints.

    ``end_constraints=False`` leaves out eq. 3.16-3.18 (theta_ref then meets only its bounds).
    """
    p, phi = order, stance_end
    G = stance_basis(grid, stance_end=phi, order=p, swing_constant=False)
    zero = np.zeros((G.shape[0], p + 1))
    at = stance_basis(np.array([0.0, phi]), stance_end=phi, order=p, swing_constant=False)
    slope_row = np.array([np.polynomial.Legendre.basis(j, domain=[0.0, phi]).deriv()(phi) for j in range(p + 1)])
    theta_end, theta_to, slope_data = ends
    (k_lo, k_hi), (d_lo, d_hi), (r_lo, r_hi) = b["K_Nm_per_rad"], b["D_Nms_per_rad"], b["theta_ref_deg"]
    c = float(slope_c_rad) / float(slope_step)
    sp1 = QuadraticProgram("sub-problem 1 (K, D given theta_ref, eq. 3.12)", [
        bounds(f"{k_lo:g} <= K <= {k_hi:g} (eq. 3.13, table 3.4)", np.hstack([G, zero]), k_lo, k_hi),
        bounds(f"{d_lo:g} <= D <= {d_hi:g} (eq. 3.13, table 3.4)", np.hstack([zero, G]), d_lo, d_hi),
    ])
    groups = [bounds(f"{r_lo:g} <= theta_ref <= {r_hi:g} deg (eq. 3.15, table 3.4)", G, np.deg2rad(r_lo),
                     np.deg2rad(r_hi))]
    if end_constraints:
        groups += [
            equal("theta_ref(0) = theta_data(1) (eq. 3.16)", at[0], theta_end),
            equal("theta_ref(phi_TO) = theta_data(phi_TO) (eq. 3.17)", at[1], theta_to),
            bounds(f"|slope of theta_ref - slope of theta_data| <= {slope_c_rad:g} rad per {100 * slope_step:g} % "
                   "at phi_TO (eq. 3.18)", slope_row[None, :], slope_data - c, slope_data + c),
        ]
    sp2 = QuadraticProgram("sub-problem 2 (theta_ref given K, D, eq. 3.14)", groups)
    return sp1, sp2


def fit_continuous(phase, angle_rad, velocity_rad_s, torque_Nm, *, joint: str = "ankle", stance_end: float = 0.63,
                   bounds: dict | None = None, slope_c_rad: float = 0.0035, slope_step: float = 0.01,
                   order: int = 4, grid_points: int = 201, tol: float = 0.01, window: int = 5,
                   max_iter: int = 5000, accelerate: bool = True, end_constraints: bool = True,
                   smoothness: float = 0.0, initial_ref_rad=None, cost_tol: float | None = None,
                   what: str = "continuous fit") -> FitResult:
    """Fit stance polynomials K(t), D(t), theta_ref(t) by the alternating scheme of section 3.3.

    Parameters
    ----------
    phase : array_like, shape (n,)
        Gait phase of the samples over the whole cycle, 0-1, ending at 1 (the cost uses
        ``phase < stance_end``; the last sample gives theta_data(1) for eq. 3.16).
    angle_rad, velocity_rad_s : array_like, shape (n,)
        Joint angle, rad, and angular velocity, rad/s (dorsiflexion / flexion +).
    torque_Nm : array_like, shape (n,)
        Joint torque, N*m (plantarflexor / extensor +).  The table 3.4 bounds are N*m/rad; for
        torques per kg pass ``bounds=scaled_bounds(joint, mass_kg=...)``.
    joint : {'ankle', 'knee'}
        Selects the table 3.4 bounds when ``bounds`` is None.
    stance_end : float
        Toe-off phase phi_TO (0.63).
    bounds : dict or None
        ``{'K_Nm_per_rad': (lb, ub), 'D_Nms_per_rad': (lb, ub), 'theta_ref_deg': (lb, ub)}``.
    slope_c_rad, slope_step : float
        c of eq. 3.18 (0.0035 rad) and its Delta t as a phase step (0.01 = 1 % of the cycle).
    order : int
        Order of the three polynomials (4).
    grid_points : int
        Points of the stance grid on which the bounds are imposed.
    tol, window, max_iter :
        Convergence of eq. 3.20 (0.01 over 5 iterations) and the iteration limit.
    accelerate : bool
        After each iteration, also restart the sub-problems from a damped Gauss-Newton step
        and keep it if the cost drops (:func:`gaitstats.impedance._qp.alternate`); False:
        the plain alternation of the thesis.
    end_constraints : bool
        True (the thesis): theta_ref meets eq. 3.16-3.18 at heel strike and toe off; False: only
        its bounds (for curves that break them, e.g. a lab's pathological gait).
    smoothness : float
        Weight lambda >= 0 of the smoothness penalty (:func:`roughness_rows`), dimensionless; 0
        (default, the thesis) adds none.  The cost becomes
        ``||tau_data - tau||^2 + lambda n tau_rms^2 R`` with ``R`` the mean squared second derivative
        over normalised stance of K, D and theta_ref, each divided by its bound range; choose lambda
        with :func:`gaitstats.impedance.uncertainty.choose_smoothness`.
    initial_ref_rad : array_like or None
        theta_0..theta_4 [rad] to start the alternation from; None: zero (the thesis).
    cost_tol : float or None
        Also converged when the cost fell by at most this share over the last ``window``
        iterations (:func:`gaitstats.impedance._qp.alternate`); None: eq. 3.20 only (the thesis).

    Returns
    -------
    FitResult
        ``scheme='continuous'``; ``ref_angles_rad`` holds theta_0..theta_4.

    Raises
    ------
    GaitDataError
        Bad curves, an infeasible sub-problem (naming the constraint), a solver iteration
        limit, or no convergence within ``max_iter`` iterations.
    """
    t_all, theta_all, omega_all, tau_all = check_curve(phase, angle_rad, velocity_rad_s, torque_Nm, what=what)
    phi, p = float(stance_end), int(order)
    if not 0.0 < phi < 1.0:
        raise GaitDataError(f"{what}: stance_end must be within (0, 1); got {phi:g}.")
    b = _checked_bounds(joint, bounds)
    stance = t_all < phi
    if stance.sum() < 3 * (p + 1):
        raise GaitDataError(f"{what}: {int(stance.sum())} stance samples for {3 * (p + 1)} coefficients.")
    t, theta, omega, tau = t_all[stance], theta_all[stance], omega_all[stance], tau_all[stance]
    if end_constraints:
        ends = _end_conditions(t_all, theta_all, stance_end=phi, slope_step=slope_step, what=what)
    else:
        ends = (0.0, 0.0, 0.0)
    sp1, sp2 = _sub_problems(grid=np.linspace(0.0, phi, int(grid_points)), stance_end=phi, order=p, b=b, ends=ends,
                             slope_c_rad=slope_c_rad, slope_step=slope_step, end_constraints=end_constraints)
    B = stance_basis(t, stance_end=phi, order=p, swing_constant=False)
    lam = float(smoothness)
    if not lam >= 0.0:
        raise GaitDataError(f"{what}: the smoothness weight must be >= 0; got {smoothness!r}.")
    # penalty rows on kd (K then D) and on ref, scaled so that lambda is dimensionless (see smoothness above)
    R_kd, R_ref = (np.sqrt(lam * t.size) * float(np.sqrt(np.mean(tau**2))) * r
                   for r in roughness_rows(stance_end=phi, order=p, b=b))
    n_pen_kd, n_pen_ref = (R_kd.shape[0], R_ref.shape[0]) if lam > 0 else (0, 0)
    zeros = np.zeros(t.size + n_pen_kd)

    def aug(A, rows):  # data rows, then the sub-problem's penalty rows (target 0)
        return np.vstack([A, rows]) if rows.shape[0] else A

    tau_kd, tau_ref = np.concatenate([tau, np.zeros(n_pen_kd)]), np.concatenate([tau, np.zeros(n_pen_ref)])

    def torque(kd, ref):
        return (B @ kd[: p + 1]) * (theta - B @ ref) + (B @ kd[p + 1:]) * omega

    def penalty(kd, ref):
        return float(np.sum((R_kd @ kd) ** 2) + np.sum((R_ref @ ref) ** 2)) if lam > 0 else 0.0

    def step_kd(ref):
        A = np.hstack([B * (theta - B @ ref)[:, None], B * omega[:, None]])
        return sp1.solve(aug(A, R_kd[:n_pen_kd]), zeros, tau_kd)

    def step_ref(kd):
        K, D = B @ kd[: p + 1], B @ kd[p + 1:]
        return sp2.solve(aug(-K[:, None] * B, R_ref[:n_pen_ref]), np.concatenate([K * theta + D * omega,
                                                                                np.zeros(n_pen_ref)]), tau_ref)

    linearised = joint_program(sp1, sp2, 2 * (p + 1))

    def propose(kd, ref, mu):  # linearised torque: J_kd kd' - K B ref' + K B ref
        K = B @ kd[: p + 1]
        J_kd = np.hstack([B * (theta - B @ ref)[:, None], B * omega[:, None]])
        J_ref = -K[:, None] * B
        if lam > 0:
            J_kd = np.vstack([J_kd, R_kd, np.zeros((n_pen_ref, 2 * (p + 1)))])
            J_ref = np.vstack([J_ref, np.zeros((n_pen_kd, p + 1)), R_ref])
        f = np.concatenate([K * (B @ ref), np.zeros(n_pen_kd + n_pen_ref)])
        return gauss_newton_step(linearised, J_kd, J_ref, f, np.concatenate([tau, np.zeros(n_pen_kd + n_pen_ref)]),
                                 kd, ref, mu)

    def mono(a):
        return to_monomial(a, stance_end=phi)

    def change(kd0, r0, kd1, r1):  # eq. 3.19, on the coefficients of t that table A.2 lists
        return sum(np.linalg.norm(mono(a) - mono(b_)) for a, b_ in
                   ((kd0[: p + 1], kd1[: p + 1]), (kd0[p + 1:], kd1[p + 1:]), (r0, r1)))

    ref0 = np.zeros(p + 1) if initial_ref_rad is None else from_monomial(initial_ref_rad, stance_end=phi)
    try:
        kd, ref, changes = alternate(step_kd, step_ref, ref0, change=change,
                                     cost=lambda kd, ref: float(np.sum((torque(kd, ref) - tau) ** 2)) + penalty(kd, ref),
                                     tol=tol, window=window, max_iter=max_iter, what=what,
                                     propose=propose if accelerate else None, cost_tol=cost_tol)
    except GaitDataError as exc:  # a sub-problem's message names the constraint; say which data it was
        raise GaitDataError(str(exc) if str(exc).startswith(what) else f"{what}: {exc}") from None
    return FitResult(
        scheme="continuous", stance_end=phi, stiffness_coeffs=mono(kd[: p + 1]), damping_coeffs=mono(kd[p + 1:]),
        ref_angles_rad=mono(ref), section_starts=np.array([0.0]), iterations=len(changes),
        step_changes=np.asarray(changes), phase=t, torque_data_Nm=tau, torque_fit_Nm=torque(kd, ref),
        violations=sp1.violations() | sp2.violations(), active=sp1.active() | sp2.active(),
        settings={"joint": joint, "order": p, "bounds": {k: list(v) for k, v in b.items()},
                  "slope_c_rad": float(slope_c_rad), "slope_step": float(slope_step), "grid_points": int(grid_points),
                  "tol": tol, "window": window, "solver": "Clarabel",
                  "initial_guess": "zero" if initial_ref_rad is None else "given",
                  "accelerate": accelerate, "end_constraints": bool(end_constraints),
                  "smoothness": lam, "cost_tol": cost_tol},
    )
