"""Families of impedance fits (chapter 4): PCA basis functions of K and D and weights vs condition.

Each condition of a family (slopes in the thesis, speeds for the Schwartz 2008 data) has its
own fitted K(t) and D(t).  Sampled on a common grid of normalised stance ``u = t / phi_TO``,
they are stacked and decomposed by PCA without centring (an SVD), because eq. 4.10-4.11
write K and D as weighted sums of basis functions with no mean term:
``K_c(u) = w_K1(c) K_Comp1(u) + w_K2(c) K_Comp2(u)``.  The weights are then fitted as
functions of the condition with the forms of table 4.2 (:data:`WEIGHT_FORMS`), which gives a
controller for any condition and body mass (eq. 4.8-4.11).  With every condition at the
same toe-off phase, ``u`` is just a rescaled ``t`` and the basis is the table A.3 form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitstats.errors import GaitDataError

__all__ = ["WEIGHT_FORMS", "Family", "fit_family", "fit_weight", "pca_basis", "weight_value"]

#: Forms of the weight functions of table 4.2: polynomial degree, and whether the weight is
#: zero for conditions >= 0 (the ankle's downslope-only weights).
WEIGHT_FORMS = {
    "constant": (0, False), "linear": (1, False), "quadratic": (2, False), "cubic": (3, False),
    "linear_below_zero": (1, True),
}


def pca_basis(samples, *, n_components: int = 2):
    """Return the leading basis functions, their weights and the variance they explain.

    Parameters
    ----------
    samples : array_like, shape (n_conditions, n_grid)
        One function (K or D on the stance grid) per condition.
    n_components : int
        Number of basis functions (2, as chapter 4).

    Returns
    -------
    basis : ndarray, shape (n_components, n_grid)
        Orthonormal basis functions (sign: largest absolute entry positive).
    weights : ndarray, shape (n_conditions, n_components)
        ``samples ~= weights @ basis``.
    explained : ndarray, shape (n_components,)
        Fraction of the sum of squares each function explains (uncentred PCA).
    """
    X = np.asarray(samples, dtype=float)
    if X.ndim != 2 or X.shape[0] < n_components:
        raise GaitDataError(f"PCA of {n_components} components needs at least {n_components} conditions; "
                            f"got an array of shape {X.shape}.")
    U, s, Vt = np.linalg.svd(X, full_matrices=False)
    basis, weights = Vt[:n_components], U[:, :n_components] * s[:n_components]
    sign = np.sign(basis[np.arange(n_components), np.argmax(np.abs(basis), axis=1)])
    return basis * sign[:, None], weights * sign[None, :], (s[:n_components] ** 2) / np.sum(s**2)


def fit_weight(condition, weight, *, form: str) -> np.ndarray:
    """Least-squares coefficients ``c_0..c_p`` of a weight as a function of the condition (table 4.2).

    Parameters
    ----------
    condition, weight : array_like, shape (n,)
        Condition values (slope, deg; or dimensionless speed) and the weight at each.
    form : str
        A key of :data:`WEIGHT_FORMS`.

    Returns
    -------
    ndarray
        Polynomial coefficients, constant term first.
    """
    if form not in WEIGHT_FORMS:
        raise GaitDataError(f"unknown weight form {form!r}; choose one of {sorted(WEIGHT_FORMS)}.")
    degree, below_zero = WEIGHT_FORMS[form]
    x, w = np.asarray(condition, dtype=float), np.asarray(weight, dtype=float)
    keep = x < 0 if below_zero else np.ones(x.size, bool)
    if keep.sum() < degree + 1:
        raise GaitDataError(f"weight form {form!r} needs {degree + 1} conditions to fit; got {int(keep.sum())}.")
    return np.polynomial.polynomial.polyfit(x[keep], w[keep], degree)


def weight_value(coeffs, condition, *, form: str):
    """Evaluate a weight function of :func:`fit_weight` at ``condition``."""
    value = np.polynomial.polynomial.polyval(np.asarray(condition, dtype=float), np.asarray(coeffs))
    return np.where(np.asarray(condition) < 0, value, 0.0) if WEIGHT_FORMS[form][1] else value


@dataclass
class Family:
    """Basis functions and weight functions of K and D of one joint over a family of conditions.

    ``basis_*`` are sampled on ``u_grid`` (normalised stance, 0-1); ``weights_*`` hold the PCA
    weight of every condition, ``weight_coeffs_*`` the fitted weight functions (one row per
    component, form ``weight_forms``).  ``stance_end`` is the toe-off phase of every condition.
    """

    conditions: np.ndarray
    stance_end: np.ndarray
    u_grid: np.ndarray
    basis_K: np.ndarray
    basis_D: np.ndarray
    weights_K: np.ndarray
    weights_D: np.ndarray
    explained_K: np.ndarray
    explained_D: np.ndarray
    weight_forms: tuple
    weight_coeffs_K: list
    weight_coeffs_D: list

    def parameters(self, phase, *, condition: float, mass_kg: float = 1.0):
        """K [N*m/rad] and D [N*m*s/rad] at ``phase`` for any condition and body mass (eq. 4.10-4.11).

        The basis is per kg when the fitted torques were; swing holds the value at heel strike
        (eq. 4.1-4.2).  Toe off is interpolated linearly between the conditions.
        """
        t = np.asarray(phase, dtype=float)
        order = np.argsort(self.conditions)
        phi = float(np.interp(condition, self.conditions[order], self.stance_end[order]))
        u = np.where(t < phi, t / phi, 0.0)
        out = []
        for basis, coeffs in ((self.basis_K, self.weight_coeffs_K), (self.basis_D, self.weight_coeffs_D)):
            w = [float(weight_value(c, condition, form=f)) for c, f in zip(coeffs, self.weight_forms)]
            out.append(mass_kg * sum(wj * np.interp(u, self.u_grid, b) for wj, b in zip(w, basis)))
        return out[0], out[1]


def fit_family(conditions, fits, *, n_components: int = 2, weight_forms=("linear", "linear"),
               grid_points: int = 101) -> Family:
    """PCA basis and weight functions of the K and D of per-condition fits (chapter 4).

    Parameters
    ----------
    conditions : array_like, shape (n,)
        Condition of each fit (slope, deg; or dimensionless speed).
    fits : sequence of FitResult
        One fit per condition (discrete or continuous), same joint and units.
    n_components : int
        Basis functions per parameter (2).
    weight_forms : sequence of str
        Form of each component's weight function (:data:`WEIGHT_FORMS`).
    grid_points : int
        Points of the normalised stance grid.

    Returns
    -------
    Family
    """
    x = np.asarray(conditions, dtype=float)
    if len(fits) != x.size or len(weight_forms) != n_components:
        raise GaitDataError(f"fit_family: {x.size} conditions, {len(fits)} fits and {len(weight_forms)} "
                            f"weight forms for {n_components} components; they must match.")
    u = np.linspace(0.0, 1.0, grid_points)
    phi = np.array([f.stance_end for f in fits])
    K = np.array([f.parameters(u * p * (1 - 1e-12))[0] for f, p in zip(fits, phi)])
    D = np.array([f.parameters(u * p * (1 - 1e-12))[1] for f, p in zip(fits, phi)])
    bK, wK, eK = pca_basis(K, n_components=n_components)
    bD, wD, eD = pca_basis(D, n_components=n_components)
    return Family(
        conditions=x, stance_end=phi, u_grid=u, basis_K=bK, basis_D=bD, weights_K=wK, weights_D=wD,
        explained_K=eK, explained_D=eD, weight_forms=tuple(weight_forms),
        weight_coeffs_K=[fit_weight(x, wK[:, j], form=f) for j, f in enumerate(weight_forms)],
        weight_coeffs_D=[fit_weight(x, wD[:, j], form=f) for j, f in enumerate(weight_forms)],
    )
