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
from gaitstats.impedance._qp import SubProblem, alternate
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
                 lipschitz_Nm_per_pct: float | None = None, ref_bound_rad: float | None = None,
                 grid_points: int = 201, tol: float = 0.01, window: int = 5, max_iter: int = 2000,
                 what: str = "discrete fit") -> FitResult:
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
    ref_bound_rad : float or None
        c_1 of eq. 4.6, ``|theta_ref| <= c_1`` (16 deg ankle, 36 deg knee in ch. 4); None: unbounded.
    grid_points : int
        Points of the stance grid on which K >= 0 and D >= 0 are imposed.
    tol, window, max_iter :
        Convergence of eq. 3.20 (0.01 over 5 iterations) and the iteration limit.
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
    phi = float(stance_end)
    if not 0.0 < phi < 1.0:
        raise GaitDataError(f"{what}: stance_end must be within (0, 1); got {phi:g}.")
    m, n = int(order_stiffness), int(order_damping)
    dpct = 100.0 * np.diff(t)
    if lipschitz_Nm_per_pct is None:
        lipschitz_Nm_per_pct = 1.5 * float(np.max(np.abs(np.diff(tau)) / dpct))
    c = float(lipschitz_Nm_per_pct)
    section = section_index(t, starts)
    n_sec = starts.size
    if np.any(np.bincount(section, minlength=n_sec) == 0):
        raise GaitDataError(f"{what}: a section of {starts.tolist()} holds no sample.")

    Bk = stance_basis(t, stance_end=phi, order=m)
    Bd = stance_basis(t, stance_end=phi, order=n)
    grid = np.linspace(0.0, phi, int(grid_points))
    Gk = stance_basis(grid, stance_end=phi, order=m, swing_constant=False)
    Gd = stance_basis(grid, stance_end=phi, order=n, swing_constant=False)
    ends = np.array([0.0, phi])
    jump_k = np.diff(stance_basis(ends, stance_end=phi, order=m, swing_constant=False), axis=0)[0]
    jump_d = np.diff(stance_basis(ends, stance_end=phi, order=n, swing_constant=False), axis=0)[0]
    S = np.zeros((t.size, n_sec))
    S[np.arange(t.size), section] = 1.0

    def lipschitz(model):
        step = model[1:] - model[:-1]
        return [step <= c * dpct, -step <= c * dpct]

    sp1 = SubProblem(
        "sub-problem 1 (K, D given theta_ref)", t.size, m + n + 2,
        {
            "K >= 0 (eq. 3.5)": lambda x, model: [Gk @ x[: m + 1] >= 0],
            "D >= 0 (eq. 3.5)": lambda x, model: [Gd @ x[m + 1:] >= 0],
            "continuity of K and D at toe off (eq. 3.7)": lambda x, model: [
                jump_k @ x[: m + 1] == 0, jump_d @ x[m + 1:] == 0],
            "|dtau/dt| <= c (eq. 3.8)": lambda x, model: lipschitz(model),
        },
    )
    ref_constraints = {"|dtau/dt| <= c (eq. 3.8)": lambda x, model: lipschitz(model)}
    if ref_bound_rad is not None:
        bound = float(ref_bound_rad)
        ref_constraints["|theta_ref| <= c_1 (eq. 4.6)"] = lambda x, model: [x <= bound, -x <= bound]
    sp2 = SubProblem("sub-problem 2 (theta_ref given K, D)", t.size, n_sec, ref_constraints)
    zeros = np.zeros(t.size)

    def step_kd(ref):
        r = S @ ref
        A = np.hstack([Bk * (theta - r)[:, None], Bd * omega[:, None]])
        return sp1.solve(A, zeros, tau)

    def step_ref(kd):
        K, D = Bk @ kd[: m + 1], Bd @ kd[m + 1:]
        return sp2.solve(-K[:, None] * S, K * theta + D * omega, tau)

    def change(kd0, r0, kd1, r1):
        k0, k1 = to_monomial(kd0[: m + 1], stance_end=phi), to_monomial(kd1[: m + 1], stance_end=phi)
        d0, d1 = to_monomial(kd0[m + 1:], stance_end=phi), to_monomial(kd1[m + 1:], stance_end=phi)
        return np.linalg.norm(k0 - k1) + np.linalg.norm(d0 - d1) + np.linalg.norm(r0 - r1)

    kd, ref, changes = alternate(step_kd, step_ref, np.zeros(n_sec), change=change, tol=tol, window=window,
                                 max_iter=max_iter, what=what)
    K, D = Bk @ kd[: m + 1], Bd @ kd[m + 1:]
    fitted = K * (theta - S @ ref) + D * omega
    violations = sp1.violations() | sp2.violations()
    return FitResult(
        scheme="discrete", stance_end=phi, stiffness_coeffs=to_monomial(kd[: m + 1], stance_end=phi),
        damping_coeffs=to_monomial(kd[m + 1:], stance_end=phi), ref_angles_rad=np.asarray(ref, dtype=float),
        section_starts=starts, iterations=len(changes), step_changes=np.asarray(changes), phase=t,
        torque_data_Nm=tau, torque_fit_Nm=fitted, violations=violations,
        settings={"order_stiffness": m, "order_damping": n, "lipschitz_Nm_per_pct": c,
                  "ref_bound_rad": ref_bound_rad, "grid_points": int(grid_points), "tol": tol, "window": window,
                  "solver": "Clarabel"},
    )
