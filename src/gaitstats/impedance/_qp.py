"""Convex sub-problems of the impedance fits, solved with Clarabel, and the alternation of section 3.3.

Every sub-problem of chapters 3-4 is a linearly constrained least-squares problem (a convex
QP) once the bilinear term K(t) theta_ref(t) is split (section 3.3):

    minimise ||A x + f - tau||^2   subject to named groups  G x <= h  or  E x = e.

:class:`QuadraticProgram` keeps the constraint groups with their labels (the equation they
come from), passes the QP to Clarabel and turns a solver failure into a
:class:`~gaitstats.errors.GaitDataError` that names the constraint.

Solver: Clarabel (interior point) called directly with ``max_iter`` 500 and
``tol_gap_abs = tol_gap_rel = tol_feas = 1e-8`` (its defaults, larger iteration limit).  The
same QP written in cvxpy gives the same minimiser (tests/test_impedance_fit.py), but costs
about 7 ms of cvxpy overhead per solve, and the alternation needs hundreds of solves.  After a
solve every constraint group is re-checked on the returned point; a violation above
:data:`CONSTRAINT_TOL` is an error, not a silent best effort.

Speed (docs/impedance.md): Clarabel sees a working set of the inequality rows, not all of them
(most of a 201-point grid and of the 200 Lipschitz rows cannot bind); a row enters when a
solution violates it and stays for the later solves of the same sub-problem.  The point Clarabel
returns is then polished to the exact vertex (KKT system of the active rows, a few primal
active-set steps), so that successive alternations see exact minimisers, not solver noise.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from gaitstats.errors import GaitDataError

__all__ = ["CONSTRAINT_TOL", "SOLVER_SETTINGS", "Constraint", "QuadraticProgram", "alternate", "bounds", "equal",
           "gauss_newton_step", "joint_program"]

#: Largest constraint violation accepted on a returned solution (in the constraint's own unit).
CONSTRAINT_TOL = 1e-6

#: Clarabel settings used for every sub-problem.
SOLVER_SETTINGS = {"max_iter": 500, "tol_gap_abs": 1e-8, "tol_gap_rel": 1e-8, "tol_feas": 1e-8}


@dataclass(frozen=True)
class Constraint:
    """One named group of linear constraints ``M x <= v`` (``kind='<='``) or ``M x = v`` (``'=='``).

    ``build(A, f) -> (M, v)`` receives the design matrix and the fixed torque part of the
    sub-problem, so a constraint on the model torque ``A x + f`` (eq. 3.8) can be written too.
    """

    label: str
    kind: str
    build: Callable


def bounds(label: str, rows: np.ndarray, lower: float, upper: float) -> Constraint:
    """``lower <= rows @ x <= upper`` as one named group."""
    M = np.vstack([rows, -rows])
    v = np.concatenate([np.full(len(rows), float(upper)), np.full(len(rows), -float(lower))])
    return Constraint(label, "<=", lambda A, f: (M, v))


def equal(label: str, rows: np.ndarray, values) -> Constraint:
    """``rows @ x = values`` as one named group."""
    M, v = np.atleast_2d(rows), np.atleast_1d(np.asarray(values, dtype=float))
    return Constraint(label, "==", lambda A, f: (M, v))


#: An inequality row within this (relative) distance of its limit counts as active.
_ACTIVE_TOL = 1e-8

#: A row outside the working set is added when the solution violates it by more than this (relative).
_ADD_TOL = 1e-10



def _peaks(r: np.ndarray) -> np.ndarray:
    """Rows whose value is at least that of both neighbours (a grid constraint's local maxima)."""
    return (r >= np.concatenate([[-np.inf], r[:-1]])) & (r >= np.concatenate([r[1:], [-np.inf]]))


def _polish(R, y, E, e, G, h, start):
    """The exact minimiser of ``||R y||^2`` s.t. ``E y = e``, ``G y <= h``, by a primal active set from ``start``.

    Clarabel stops within its tolerances (1e-8); the alternation compares consecutive iterates to
    1e-3 of coefficients that reach 1e4, so that noise can keep it from converging (a 2-cycle).
    Starting from the rows Clarabel leaves active (``start``, boolean over the rows of ``G``), the
    equality-constrained problem is solved exactly from its KKT system; a row whose multiplier is
    negative is released, the most violated row is added, until the point meets every row (to
    :data:`_ADD_TOL`) with non-negative multipliers: the minimiser of the QP, to rounding error.
    Returns None when that does not happen within a few steps (Clarabel's point is then kept).
    """
    n = R.shape[1]
    P2 = 2.0 * R.T @ R
    active = start.copy()
    tol = _ADD_TOL * (1.0 + np.abs(h))
    for _ in range(2 * n + 4):
        C = np.vstack([E, G[active]])
        k = C.shape[0]
        if k > n:
            return None
        H = np.block([[P2, C.T], [C, np.zeros((k, k))]])
        try:
            sol = np.linalg.solve(H, np.concatenate([np.zeros(n), e, h[active]]))
        except np.linalg.LinAlgError:
            return None
        y_new, lam = sol[:n], sol[n + E.shape[0]:]
        if not np.all(np.isfinite(sol)):
            return None
        index = np.flatnonzero(active)
        if lam.size and lam.min() < -1e-12 * max(1.0, float(np.max(np.abs(lam)))):
            active[index[np.argmin(lam)]] = False
            continue
        r = G @ y_new - h
        if np.all(r <= tol):
            return y_new
        active[np.argmax(r - tol)] = True
    return None


class _Unconstrained:
    """Stands in for a Clarabel result when no constraint row is in the working set."""

    status = "Solved"
    iterations = 0


def _clarabel(P, q, M, v, n_eq, settings=SOLVER_SETTINGS):
    import clarabel
    import scipy.sparse as sp   # here, not at import: the Snakefile reads this package's constants

    s = clarabel.DefaultSettings()
    s.verbose = False
    for key, value in settings.items():
        setattr(s, key, value)
    cones = []
    if n_eq:
        cones.append(clarabel.ZeroConeT(n_eq))
    if M.shape[0] - n_eq:
        cones.append(clarabel.NonnegativeConeT(M.shape[0] - n_eq))
    solver = clarabel.DefaultSolver(sp.triu(sp.csc_matrix(P), format="csc"), q, sp.csc_matrix(M), v, cones, s)
    return solver.solve()


class QuadraticProgram:
    """``min ||A x + f - tau||^2`` under named linear constraint groups, solved by Clarabel.

    Parameters
    ----------
    name : str
        What the sub-problem is, for error messages (``'sub-problem 1 (K, D), eq. 3.12-3.13'``).
    constraints : sequence of Constraint
        Each group's label names the constraint and its equation in error messages.
    """

    def __init__(self, name: str, constraints):
        self.name = name
        self.constraints = list(constraints)
        self._last: dict = {}
        self._working: np.ndarray | None = None  # inequality rows kept from the last solve (warm start)

    def _stack(self, A, f, groups):
        eq = [g.build(A, f) for g in groups if g.kind == "=="]
        ineq = [g.build(A, f) for g in groups if g.kind == "<="]
        n = A.shape[1]
        M = np.vstack([m for m, _ in eq + ineq]) if eq or ineq else np.zeros((0, n))
        v = np.concatenate([b for _, b in eq + ineq]) if eq or ineq else np.zeros(0)
        return M, v, sum(len(b) for _, b in eq)

    def _run(self, A, f, tau, groups, prox=None, *, keep: bool = False):
        """Solve in deviation form from the unconstrained minimiser ``x_ls``, on a working set of rows.

        With ``x = x_ls + y`` the cost is ``||A y||^2`` plus a constant, so Clarabel's
        tolerances apply to the part of the cost the constraints add, not to ``||tau||^2``
        (which would hide the small cost differences along the K - theta_ref valley).

        Most inequality rows (a 201-point grid of K >= 0, 200 Lipschitz rows) cannot bind at
        the solution, so Clarabel sees only a working set: the equalities, the rows needed at
        earlier solves (``keep``: every row once needed stays, so the sub-problem seen by Clarabel
        changes little from one alternation to the next), and every row the current solution
        violates, added (the worst of each run of neighbouring rows) until the solution meets all
        of them.  The minimiser of a convex QP over a subset of
        its constraints that meets the others is the minimiser over all of them, so the result
        is that of the full QP; the full set is checked again by :meth:`solve`.
        """
        rows, rhs = A, tau - f
        if prox is not None:  # + sum (w_j (x_j - c_j))^2
            rows = np.vstack([A, np.diag(np.asarray(prox[0], dtype=float))])
            rhs = np.concatenate([rhs, np.asarray(prox[0]) * np.asarray(prox[1])])
        scale = max(float(np.max(np.abs(rows))), 1e-12)  # keeps the QP's numbers near 1
        rows = rows / scale
        x_ls = np.linalg.lstsq(rows, rhs / scale, rcond=None)[0]
        M, v, n_eq = self._stack(A, f, groups)
        b = v - M @ x_ls
        G, h = M[n_eq:], b[n_eq:]
        previous = self._working if keep else None
        work = previous.copy() if previous is not None and previous.size == G.shape[0] else np.zeros(len(G), bool)
        P = rows.T @ rows
        while True:
            Msub = np.vstack([M[:n_eq], G[work]])
            if Msub.shape[0]:
                result = _clarabel(P, np.zeros(A.shape[1]), Msub, np.concatenate([b[:n_eq], h[work]]), n_eq)
                y = np.asarray(result.x, dtype=float)
                if str(result.status) not in ("Solved", "AlmostSolved"):
                    return result, x_ls + y
                z = np.asarray(result.z, dtype=float)[n_eq:]
                start = np.zeros(len(G), bool)
                start[np.flatnonzero(work)[z > 1e-6 * max(1e-12, float(np.max(z, initial=0.0)))]] = True
                polished = _polish(rows, y, M[:n_eq], b[:n_eq], G, h, start)
                y = y if polished is None else polished
            else:  # nothing can bind: the unconstrained minimiser
                result, y = _Unconstrained(), np.zeros(A.shape[1])
            r = G @ y - h
            tol = _ADD_TOL * (1.0 + np.abs(h))
            new = (r > tol) & ~work
            if not new.any():
                break
            peaks = new & _peaks(r)
            work |= peaks if peaks.any() else new
        if keep:  # rows once needed stay: the same QP from call to call, so the alternation's path is smooth
            self._working = work
        return result, x_ls + y

    def solve(self, A: np.ndarray, f: np.ndarray, tau: np.ndarray, *, prox=None) -> np.ndarray:
        """Return the minimiser for design matrix ``A``, fixed torque part ``f`` and data ``tau``.

        ``prox = (w, c)`` adds ``sum_j (w_j (x_j - c_j))^2`` to the cost (damping of a
        Gauss-Newton step).

        Raises
        ------
        GaitDataError
            If the problem is infeasible (naming the constraints whose removal makes it
            feasible), Clarabel stops without a solution (iteration limit, numerical
            trouble), or the returned point violates a constraint by more than
            :data:`CONSTRAINT_TOL`.
        """
        A, f, tau = (np.asarray(a, dtype=float) for a in (A, f, tau))
        result, x = self._run(A, f, tau, self.constraints, prox, keep=True)
        status = str(result.status)
        if "Infeasible" in status:
            raise GaitDataError(f"{self.name} is infeasible: {self._culprit(A, f, tau)}. Relax that constraint "
                                "(bounds, Lipschitz constant) or check the curves.")
        if status not in ("Solved", "AlmostSolved"):
            raise GaitDataError(f"{self.name}: Clarabel stopped with status {status} after {result.iterations} "
                                f"iterations (limit {SOLVER_SETTINGS['max_iter']}); the constraints "
                                f"{[g.label for g in self.constraints]} could not be met to the solver tolerance.")
        self._last = self._violations(x, A, f)
        self._last_active = self._activity(x, A, f)
        for label, worst in self._last.items():
            if worst > CONSTRAINT_TOL:
                raise GaitDataError(f"{self.name}: the solution violates {label} by {worst:.3g} "
                                    f"(more than {CONSTRAINT_TOL:g}; Clarabel status {status}).")
        return x

    def _violations(self, x, A, f) -> dict:
        out = {}
        for g in self.constraints:
            M, v = g.build(A, f)
            r = M @ x - v
            out[g.label] = float(np.max(np.abs(r) if g.kind == "==" else np.maximum(r, 0.0), initial=0.0))
        return out

    def _activity(self, x, A, f) -> dict:
        out = {}
        for g in self.constraints:
            M, v = g.build(A, f)
            if g.kind == "==":
                out[g.label] = True
                continue
            r = M @ x - v
            out[g.label] = bool(np.any(r >= -_ACTIVE_TOL * (1.0 + np.abs(v))))
        return out

    def active(self) -> dict:
        """Per constraint group: does any row hold with equality at the last solution (equalities: always)."""
        return dict(getattr(self, "_last_active", {}))

    def violations(self) -> dict:
        """Largest violation of each constraint group at the last solution (0 when met)."""
        return dict(self._last)

    def _culprit(self, A, f, tau) -> str:
        culprits = []
        for g in self.constraints:
            rest = [o for o in self.constraints if o is not g]
            if str(self._run(A, f, tau, rest)[0].status) in ("Solved", "AlmostSolved"):
                culprits.append(g.label)
        if culprits:
            return "it becomes feasible when any one of these is dropped: " + "; ".join(culprits)
        return f"the constraints {[g.label for g in self.constraints]} cannot all be met"


def alternate(step_kd: Callable, step_ref: Callable, ref0: np.ndarray, *, change: Callable, cost: Callable,
              tol: float, window: int, max_iter: int, what: str, propose: Callable | None = None,
              cost_tol: float | None = None):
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
    cost : callable
        ``(kd, ref) -> ||tau_data - tau||^2``.
    tol, window : float, int
        Converged when the last ``window`` changes sum to ``tol`` or less (eq. 3.20: 0.01, 5).
    max_iter : int
        Iteration limit; reaching it is a :class:`GaitDataError`.
    propose : callable or None
        ``(kd, ref, mu) -> ref``: a theta_ref to restart the alternation from (a damped,
        constrained Gauss-Newton step of the joint problem, :func:`gauss_newton_step`).  After each plain
        iteration the sub-problems are solved once more from the proposal and the result is
        kept only if its cost is lower (``mu`` then shrinks tenfold, else grows tenfold); a
        proposal from which a sub-problem is infeasible is rejected.
        Every iterate stays a solution of sub-problem 1 given its theta_ref and of
        sub-problem 2 given some K, D, so all constraints hold; only the path is shorter.
        None: the plain alternation of the thesis (slow along the shallow valley of the
        K - theta_ref trade-off, docs/impedance.md).
    cost_tol : float or None
        Also stop when the cost fell by at most ``cost_tol`` times its value over the last
        ``window`` iterations: the iterates then crawl along a valley in which the torque no
        longer changes (noisy data), and eq. 3.20 may take thousands of iterations to hold
        there.  None (the thesis): eq. 3.20 only.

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
    costs = [cost(kd, ref)] if cost_tol is not None else []
    mu = 1e-6
    for _ in range(max_iter):
        ref_new = step_ref(kd)
        kd_new = step_kd(ref_new)
        if propose is not None:
            try:
                ref_try = step_ref(step_kd(propose(kd_new, ref_new, mu)))
                kd_try = step_kd(ref_try)
            except GaitDataError:  # a proposal is optional: one the constraints refuse is rejected
                ref_try = kd_try = None
            if ref_try is not None and cost(kd_try, ref_try) < cost(kd_new, ref_new):
                ref_new, kd_new, mu = ref_try, kd_try, max(mu / 10.0, 1e-12)
            else:
                mu = min(mu * 10.0, 1e6)
        changes.append(float(change(kd, ref, kd_new, ref_new)))
        kd, ref = kd_new, ref_new
        if len(changes) >= window and sum(changes[-window:]) <= tol:
            return kd, ref, changes
        if cost_tol is not None:
            costs.append(cost(kd, ref))
            if len(changes) >= window and costs[-window - 1] - costs[-1] <= cost_tol * costs[-1]:
                return kd, ref, changes
    raise GaitDataError(
        f"{what}: the alternating sub-problems did not converge in {max_iter} iterations (eq. 3.20: the last "
        f"{window} changes e sum to {sum(changes[-window:]):.3g} > {tol:g}). Raise max_iter or the tolerance."
    )


def joint_program(sp1: QuadraticProgram, sp2: QuadraticProgram, n_kd: int) -> QuadraticProgram:
    """The linearised joint problem in ``x = [kd, ref]`` under the constraints of both sub-problems.

    A group written on the model torque (eq. 3.8) is built from the joint design matrix; a
    group on one block's variables is embedded in its columns.
    """

    def embed(g, offset):
        def build(A, f):
            M, v = g.build(A, f)
            if M.shape[1] == A.shape[1]:
                return M, v
            out = np.zeros((M.shape[0], A.shape[1]))
            out[:, offset:offset + M.shape[1]] = M
            return out, v
        return Constraint(g.label, g.kind, build)

    groups = {g.label: embed(g, 0) for g in sp1.constraints} | {g.label: embed(g, n_kd) for g in sp2.constraints}
    return QuadraticProgram("linearised joint step (K, D and theta_ref)", groups.values())


def gauss_newton_step(program: QuadraticProgram, J_kd, J_ref, f, tau, kd, ref, mu):
    """theta_ref after one damped, constrained Gauss-Newton step of the joint (bilinear) problem.

    Parameters
    ----------
    program : QuadraticProgram
        :func:`joint_program` of the two sub-problems.
    J_kd, J_ref : ndarray, shape (n, p_kd), (n, p_ref)
        Derivatives of the model torque by the K, D and by the theta_ref coefficients at
        ``(kd, ref)``; the linearised torque is ``J_kd kd' + J_ref ref' + f``.
    f : ndarray, shape (n,)
        Fixed part of the linearised torque.
    tau : ndarray, shape (n,)
        Data torque.
    kd, ref : ndarray
        Current point.
    mu : float
        Levenberg-Marquardt damping relative to the column norms of the Jacobian.

    Returns
    -------
    ndarray
        The theta_ref coefficients of the step; the step meets every constraint.
    """
    J = np.hstack([J_kd, J_ref])
    x0 = np.concatenate([kd, ref])
    weights = np.sqrt(mu) * np.maximum(np.linalg.norm(J, axis=0), 1e-12)
    x = program.solve(J, f, tau, prox=(weights, x0))
    return x[J_kd.shape[1]:]
