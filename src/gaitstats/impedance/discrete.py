"""Discrete-section impedance fit of section 3.2 (eq. 3.2-3.8) and chapter 4 (eq. 4.1-4.7).

K(t) and D(t) are stance polynomials of order m and n (4 and 4 by default) that hold their
constant terms k_0, d_0 in swing (eq. 3.2-3.3), and theta_ref is one constant angle per
section of the gait cycle (a set of table 3.1, or any list of breakpoints).  The fit
minimises ``||tau_data - tau||_2`` (eq. 3.4) over all samples of the cycle subject to

* ``K >= 0``, ``D >= 0`` on a dense grid of stance and in swing (eq. 3.5, 4.4);
* ``K(0) = K(1)``, ``D(0) = D(1)`` (eq. 3.6): holds by construction, k_swing = k_0;
* continuity of K and D at phi_TO (eq. 3.7, 4.5): ``K(phi_TO^-) = k_0``, ``D(phi_TO^-) = d_0``;
* ``|Delta tau / Delta t| <= c`` between consecutive samples (eq. 3.8, 4.7), Delta t in % of
  the gait cycle;
* optionally ``|theta_ref| <= c_1`` (eq. 4.6).

The thesis solved this non-convex problem with fmincon.  Here it is split like the
continuous problem of section 3.3: for fixed theta_ref the problem is a convex QP in the
polynomial coefficients, for fixed K and D a convex QP in the section angles; the two are
alternated from a zero initial guess until the coefficient changes of eq. 3.19 summed over
five iterations are at most ``tol`` (eq. 3.20).  See ``docs/impedance.md``.
"""

from __future__ import annotations

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.impedance._qp import (Constraint, QuadraticProgram, alternate, bounds, equal, gauss_newton_step,
                                      joint_program)
from gaitstats.impedance.model import FitResult, check_curve, stance_basis, to_monomial

__all__ = ["DEFAULT_STANCE_END", "fit_discrete", "section_index", "sections_of_set"]

#: Toe-off phase of the thesis (section 3.2, "swing phase occurs at 63 % of the gait cycle").
DEFAULT_STANCE_END = 0.63

_TABLE_3_1 = {  # section starts of the reference-angle sets of table 3.1
    "A": (0.0, 0.13, 0.40, 0.63),
    "B": (0.0, 0.40, 0.63),
    "C": (0.0, 0.63),
    "D": (0.0,),
}


def sections_of_set(name: str) -> tuple[float, ...]:
    """Return the section start phases of a reference-angle set of table 3.1.

    Examples
    --------
    >>> sections_of_set("B")
    (0.0, 0.4, 0.63)
    """
    if name not in _TABLE_3_1:
        raise GaitDataError(f"unknown section set {name!r}; table 3.1 has {sorted(_TABLE_3_1)} "
                            "(or give the section start phases, e.g. 0,0.13,0.40,0.63).")
    return _TABLE_3_1[name]


def section_index(phase, section_starts) -> np.ndarray:
    """Return the section number (0, 1, ...) of each phase."""
    starts = np.asarray(section_starts, dtype=float)
    return np.searchsorted(starts, np.asarray(phase, dtype=float), side="right") - 1


def _check_sections(section_starts) -> np.ndarray:
    starts = np.asarray(section_starts, dtype=float).ravel()
    if starts.size == 0 or starts[0] != 0.0 or np.any(np.diff(starts) <= 0) or starts[-1] >= 1.0:
        raise GaitDataError(f"section starts must begin at 0, increase strictly and stay below 1; "
                            f"got {starts.tolist()}.")
    return starts


def fit_discrete(phase, angle_rad, velocity_rad_s, torque_Nm, *, section_starts=_TABLE_3_1["A"],
                 stance_end: float = DEFAULT_STANCE_END, order_stiffness: int = 4, order_damping: int = 4,
                 lipschitz_Nm_per_pct: float | None = None, ref_bound_rad: float = np.pi / 4,
                 grid_points: int = 201, tol: float = 0.01, window: int = 5, max_iter: int = 2000,
                 accelerate: bool = True, cost_tol: float | None = None, what: str = "discrete fit") -> FitResult:
    """Fit K(t), D(t) and one theta_ref per section to one joint's torque (eq. 3.2-3.8).

    Parameters
    ----------
    phase : array_like, shape (n,)
        Gait phase of the samples, 0-1, strictly increasing (e.g. 101 points 0-100 %).
    angle_rad : array_like, shape (n,)
        Joint angle, rad (dorsiflexion / flexion +).
    velocity_rad_s : array_like, shape (n,)
        Joint angular velocity, rad/s.
    torque_Nm : array_like, shape (n,)
        Joint torque, N*m (or N*m/kg, giving K, D per kg); plantarflexor / extensor +.
    section_starts : sequence of float
        Phase where each theta_ref section starts, the first 0 (table 3.1 set A by default).
    stance_end : float
        Toe-off phase phi_TO (0.63).
    order_stiffness, order_damping : int
        Polynomial orders m and n (4 and 4, section 3.2.1).
    lipschitz_Nm_per_pct : float or None
        c of eq. 3.8, largest torque step between consecutive samples per 1 % of the cycle,
        N*m per %.  None: 1.5 times the largest step of the data (the thesis gives no value).
    ref_bound_rad : float
        c_1 of eq. 4.6, ``|theta_ref| <= c_1``, rad (chapter 4: 16 deg ankle, 36 deg knee).  The
        default, pi/4 (45 deg), is the "additional bound as needed" of section 3.2: a section
        where K is close to 0 (swing, where K = k_0) leaves its angle undetermined without it.
    grid_points : int
        Points of the stance grid on which K >= 0 and D >= 0 are imposed.
    tol, window, max_iter :
        Convergence of eq. 3.20 (0.01 over 5 iterations) and the iteration limit.
    accelerate : bool
        Restart the sub-problems from a damped Gauss-Newton step when that lowers the cost
        (:func:`gaitstats.impedance._qp.alternate`); False: the plain alternation.
    cost_tol : float or None
        Also converged when the cost fell by at most this share over the last ``window``
        iterations (:func:`gaitstats.impedance._qp.alternate`); None: eq. 3.20 only (the thesis).
    what : str
        Name of the data in error messages.

    Returns
    -------
    FitResult
        ``scheme='discrete'``; ``ref_angles_rad`` has one angle per section.

    Raises
    ------
    GaitDataError
        Bad curves, an infeasible sub-problem (naming the constraint), a solver iteration
        limit, or no convergence within ``max_iter``.
    """
    t, theta, omega, tau = check_curve(phase, angle_rad, velocity_rad_s, torque_Nm, what=what)
    starts = _check_sections(section_starts)
    phi, m, n = float(stance_end), int(order_stiffness), int(order_damping)
    if not 0.0 < phi < 1.0:
        raise GaitDataError(f"{what}: stance_end must be within (0, 1); got {phi:g}.")
    dpct = 100.0 * np.diff(t)
    if lipschitz_Nm_per_pct is None:
        lipschitz_Nm_per_pct = 1.5 * float(np.max(np.abs(np.diff(tau)) / dpct))
    c = float(lipschitz_Nm_per_pct)
    section = section_index(t, starts)
    if np.any(np.bincount(section, minlength=starts.size) == 0):
        raise GaitDataError(f"{what}: a section of {starts.tolist()} holds no sample.")
    S = np.zeros((t.size, starts.size))
    S[np.arange(t.size), section] = 1.0
    Bk, Bd = stance_basis(t, stance_end=phi, order=m), stance_basis(t, stance_end=phi, order=n)
    sp1, sp2 = _sub_problems(stance_end=phi, m=m, n=n, n_sec=starts.size, lipschitz=c, dpct=dpct,
                             ref_bound_rad=float(ref_bound_rad), grid_points=int(grid_points))
    linearised = joint_program(sp1, sp2, m + n + 2)
    zeros = np.zeros(t.size)

    def torque(kd, ref):
        return (Bk @ kd[: m + 1]) * (theta - S @ ref) + (Bd @ kd[m + 1:]) * omega

    def design_kd(ref):
        return np.hstack([Bk * (theta - S @ ref)[:, None], Bd * omega[:, None]])

    def step_ref(kd):
        K, D = Bk @ kd[: m + 1], Bd @ kd[m + 1:]
        return sp2.solve(-K[:, None] * S, K * theta + D * omega, tau)

    def propose(kd, ref, mu):  # linearised torque: J_kd kd' - K S ref' + K S ref
        K = Bk @ kd[: m + 1]
        return gauss_newton_step(linearised, design_kd(ref), -K[:, None] * S, K * (S @ ref), tau, kd, ref, mu)

    def change(kd0, r0, kd1, r1):  # eq. 3.19 on the coefficients of t that table A.1 lists
        mono = [to_monomial(a, stance_end=phi) for a in (kd0[: m + 1], kd1[: m + 1], kd0[m + 1:], kd1[m + 1:])]
        return np.linalg.norm(mono[0] - mono[1]) + np.linalg.norm(mono[2] - mono[3]) + np.linalg.norm(r0 - r1)

    try:
        kd, ref, changes = alternate(lambda ref: sp1.solve(design_kd(ref), zeros, tau), step_ref,
                                     np.zeros(starts.size), change=change,
                                     cost=lambda kd, ref: float(np.sum((torque(kd, ref) - tau) ** 2)),
                                     tol=tol, window=window, max_iter=max_iter, what=what,
                                     propose=propose if accelerate else None, cost_tol=cost_tol)
    except GaitDataError as exc:  # a sub-problem's message names the constraint; say which data it was
        raise GaitDataError(str(exc) if str(exc).startswith(what) else f"{what}: {exc}") from None
    return FitResult(
        scheme="discrete", stance_end=phi, stiffness_coeffs=to_monomial(kd[: m + 1], stance_end=phi),
        damping_coeffs=to_monomial(kd[m + 1:], stance_end=phi), ref_angles_rad=np.asarray(ref, dtype=float),
        section_starts=starts, iterations=len(changes), step_changes=np.asarray(changes), phase=t,
        torque_data_Nm=tau, torque_fit_Nm=torque(kd, ref), violations=sp1.violations() | sp2.violations(),
        active=sp1.active() | sp2.active(),
        settings={"order_stiffness": m, "order_damping": n, "lipschitz_Nm_per_pct": c,
                  "ref_bound_rad": float(ref_bound_rad), "grid_points": int(grid_points), "tol": tol,
                  "window": window, "solver": "Clarabel", "initial_guess": "zero", "accelerate": accelerate,
                  "cost_tol": cost_tol},
    )


def _sub_problems(*, stance_end, m, n, n_sec, lipschitz, dpct, ref_bound_rad, grid_points):
    """The QPs for K, D given theta_ref and for theta_ref given K, D, with eq. 3.5-3.8 named."""
    grid = np.linspace(0.0, stance_end, grid_points)
    Gk = stance_basis(grid, stance_end=stance_end, order=m, swing_constant=False)
    Gd = stance_basis(grid, stance_end=stance_end, order=n, swing_constant=False)
    ends = np.array([0.0, stance_end])
    jump_k = np.diff(stance_basis(ends, stance_end=stance_end, order=m, swing_constant=False), axis=0)[0]
    jump_d = np.diff(stance_basis(ends, stance_end=stance_end, order=n, swing_constant=False), axis=0)[0]

    def lipschitz_rows(A, f):  # |tau_{j+1} - tau_j| <= c * (100 Delta t)
        step_A, step_f = A[1:] - A[:-1], f[1:] - f[:-1]
        M = np.vstack([step_A, -step_A])
        return M, np.concatenate([lipschitz * dpct - step_f, lipschitz * dpct + step_f])

    lip = Constraint(f"|dtau/dt| <= {lipschitz:.4g} per 1 % of the cycle (eq. 3.8)", "<=", lipschitz_rows)
    sp1 = QuadraticProgram("sub-problem 1 (K, D given theta_ref)", [
        Constraint("K >= 0 (eq. 3.5)", "<=", lambda A, f: (-np.hstack([Gk, np.zeros((grid_points, n + 1))]),
                                                           np.zeros(grid_points))),
        Constraint("D >= 0 (eq. 3.5)", "<=", lambda A, f: (-np.hstack([np.zeros((grid_points, m + 1)), Gd]),
                                                           np.zeros(grid_points))),
        equal("continuity of K and D at toe off (eq. 3.7)",
              np.vstack([np.concatenate([jump_k, np.zeros(n + 1)]), np.concatenate([np.zeros(m + 1), jump_d])]),
              [0.0, 0.0]),
        lip,
    ])
    sp2 = QuadraticProgram("sub-problem 2 (theta_ref given K, D)", [
        lip, bounds("|theta_ref| <= c_1 (eq. 4.6)", np.eye(n_sec), -ref_bound_rad, ref_bound_rad)])
    return sp1, sp2
