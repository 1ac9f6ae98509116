"""Convex sub-problems of the impedance fits: one cvxpy problem built once, solved many times.

Every sub-problem of chapter 3-4 is a linearly constrained least-squares problem (a convex
QP) once the bilinear term K(t) theta_ref(t) is split (section 3.3).  :class:`SubProblem`
keeps the problem compiled (design matrices are cvxpy Parameters, so re-solving with a new
theta_ref or new K, D skips the canonicalisation), solves it with Clarabel and turns a
solver failure into a :class:`~gaitstats.errors.GaitDataError` that names the constraint.

Solver: Clarabel (interior point), ``max_iter`` 500, ``tol_gap_abs = tol_gap_rel =
tol_feas = 1e-8`` (Clarabel's defaults, with a larger iteration limit).  After a solve every constraint group is re-checked on the returned
point; a violation above :data:`CONSTRAINT_TOL` is an error, not a silent best effort.
"""

from __future__ import annotations

import warnings
from typing import Callable, Mapping

import numpy as np

from gaitstats.errors import GaitDataError

__all__ = ["CONSTRAINT_TOL", "SOLVER_SETTINGS", "SubProblem"]

#: Largest constraint violation accepted on a returned solution (in the constraint's own unit).
CONSTRAINT_TOL = 1e-6

#: Clarabel settings used for every sub-problem.
SOLVER_SETTINGS = {"max_iter": 500, "tol_gap_abs": 1e-8, "tol_gap_rel": 1e-8, "tol_feas": 1e-8}


class SubProblem:
    """One least-squares sub-problem ``min ||A x + f - tau||^2`` under named linear constraint groups.

    ``A x + f`` is the model torque of the samples (``f`` the part that does not depend on
    the variables ``x``) and ``tau`` the data torque.

    Parameters
    ----------
    name : str
        What the sub-problem is, for error messages (e.g. ``'sub-problem 1 (K, D), eq. 3.12-3.13'``).
    n_rows, n_vars : int
        Shape of the design matrix ``A``.
    constraints : mapping of str to callable
        ``label -> g(x, model) -> list of cvxpy constraints``; ``model`` is the cvxpy
        expression of the model torque ``A x + f`` (for constraints on it such as eq. 3.8).
        Each label names the constraint and its equation in error messages.
    """

    def __init__(self, name: str, n_rows: int, n_vars: int, constraints: Mapping[str, Callable]):
        import cvxpy as cp

        self.name = name
        self._cp = cp
        self.x = cp.Variable(n_vars)
        self.A = cp.Parameter((n_rows, n_vars))
        self.f = cp.Parameter(n_rows)
        self.tau = cp.Parameter(n_rows)
        model = self.A @ self.x + self.f
        self._groups = {label: list(build(self.x, model)) for label, build in constraints.items()}
        objective = cp.Minimize(cp.sum_squares(model - self.tau))
        self._objective = objective
        self.problem = cp.Problem(objective, [c for group in self._groups.values() for c in group])

    def solve(self, A: np.ndarray, f: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Return the minimiser for design matrix ``A``, fixed torque part ``f`` and data ``tau``.

        Raises
        ------
        GaitDataError
            If the problem is infeasible (naming the constraint whose removal makes it
            feasible), the solver stops at its iteration limit, or the returned point
            violates a constraint by more than :data:`CONSTRAINT_TOL`.
        """
        cp = self._cp
        self.A.value = np.asarray(A, dtype=float)
        self.f.value = np.asarray(f, dtype=float)
        self.tau.value = np.asarray(tau, dtype=float)
        try:
            with warnings.catch_warnings():  # an inaccurate solution is reported below, as an error
                warnings.simplefilter("ignore", UserWarning)
                self.problem.solve(solver=cp.CLARABEL, **SOLVER_SETTINGS)
        except cp.error.SolverError as exc:
            raise GaitDataError(f"{self.name}: the solver failed ({exc}).") from exc
        status = self.problem.status
        if status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
            raise GaitDataError(f"{self.name} is infeasible: {self._culprit()}. Relax that constraint "
                                "(bounds, Lipschitz constant) or check the curves.")
        if status == cp.USER_LIMIT or status.endswith("inaccurate"):
            raise GaitDataError(f"{self.name}: Clarabel stopped at its iteration limit "
                                f"({SOLVER_SETTINGS['max_iter']}) with status {status!r}; the constraints "
                                f"{list(self._groups)} could not be met to the solver tolerance.")
        if status != cp.OPTIMAL or self.x.value is None:
            raise GaitDataError(f"{self.name}: the solver returned status {status!r}.")
        x = np.array(self.x.value, dtype=float)
        for label, group in self._groups.items():
            worst = max((float(np.max(c.violation(), initial=0.0)) for c in group), default=0.0)
            if worst > CONSTRAINT_TOL:
                raise GaitDataError(f"{self.name}: the solution violates {label} by {worst:.3g} "
                                    f"(more than {CONSTRAINT_TOL:g}).")
        return x

    def violations(self) -> dict:
        """Largest violation of each constraint group at the last solution (0 when met)."""
        return {label: max((float(np.max(c.violation(), initial=0.0)) for c in group), default=0.0)
                for label, group in self._groups.items()}

    def _culprit(self) -> str:
        cp = self._cp
        for label in self._groups:
            rest = [c for other, group in self._groups.items() if other != label for c in group]
            trial = cp.Problem(self._objective, rest)
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", UserWarning)
                    trial.solve(solver=cp.CLARABEL, **SOLVER_SETTINGS)
            except cp.error.SolverError:
                continue
            if trial.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
                return f"the constraint {label} cannot be met together with the others"
        return f"the constraints {list(self._groups)} cannot all be met"


def alternate(step_kd: Callable, step_ref: Callable, ref0: np.ndarray, *, change: Callable, tol: float,
              window: int, max_iter: int, what: str):
    """Alternate the two sub-problems of section 3.3 until eq. 3.20 holds.

    Parameters
    ----------
    step_kd : callable
        ``ref -> kd``: sub-problem 1 (K, D given theta_ref).
    step_ref : callable
        ``kd -> ref``: sub-problem 2 (theta_ref given K, D).
    ref0 : ndarray
        Initial theta_ref coefficients (zero in the thesis).
    change : callable
        ``(kd_old, ref_old, kd_new, ref_new) -> e`` (eq. 3.19).
    tol, window : float, int
        Converged when the last ``window`` changes sum to ``tol`` or less (eq. 3.20: 5, 0.01).
    max_iter : int
        Iteration limit; reaching it is a :class:`GaitDataError`.

    Returns
    -------
    kd, ref : ndarray
        The last iterate.
    changes : list of float
        e^(i) of every iteration; its length is the iteration count.
    """
    ref = np.asarray(ref0, dtype=float)
    kd = step_kd(ref)
    changes: list[float] = []
    for _ in range(max_iter):
        ref_new = step_ref(kd)
        kd_new = step_kd(ref_new)
        changes.append(float(change(kd, ref, kd_new, ref_new)))
        kd, ref = kd_new, ref_new
        if len(changes) >= window and sum(changes[-window:]) <= tol:
            return kd, ref, changes
    raise GaitDataError(
        f"{what}: the alternating sub-problems did not converge in {max_iter} iterations (eq. 3.20: the last "
        f"{window} changes e sum to {sum(changes[-window:]):.3g} > {tol:g}). Raise max_iter or the tolerance."
    )
