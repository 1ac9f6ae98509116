"""How well an impedance fit determines K(t), D(t) and theta_ref(t): bands, sensitivity, active constraints.

The fits of sections 3.2-3.3 return one set of functions, but the torque of eq. 3.1 hardly
changes along some combinations of them (``K (theta - theta_ref)`` against ``D dtheta/dt``,
docs/impedance.md "Identifiability").  This module says how far the data pin each function:

* :func:`bootstrap_bands` -- per phase point confidence bands (percentile bootstrap).  With
  several cycles the cycles are resampled with replacement and the fit is repeated on the mean
  of each resample: the band is the cycle-to-cycle variation of what the method returns.  With
  one mean curve the torque residuals are resampled in blocks (a circular moving-block
  bootstrap, Kuensch 1989) and added to the fitted torque: the band is the spread of the
  parameters under a torque error of the size *and smoothness* of the misfit.  Blocks, not
  single samples, because the residuals of a mean-curve fit are smooth (systematic misfit):
  independent noise of the same RMS averages out over the ~60 stance samples and would give
  bands too narrow.  A mean curve carries no angle error, so its bands leave angle error out.
* :func:`sensitivity` -- the local conditioning: SVD of the column-normalised Jacobian of the
  model torque by the fit's coefficients (shifted-Legendre basis of the fit), its condition
  number and the least-resolved coefficient combinations, with the torque change they cause.
* :func:`active_constraints` -- which bound or constraint holds with equality, per phase point.
* :func:`choose_smoothness` -- the weight of the optional smoothness penalty of
  :func:`gaitstats.impedance.continuous.fit_continuous` by generalised cross-validation
  (Craven & Wahba 1979) on the fit linearised at its solution.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.impedance.model import FitResult, stance_basis

__all__ = ["BOOTSTRAP_COST_TOL", "PARAMETERS", "Bands", "active_constraints", "block_length", "bootstrap_bands",
           "choose_smoothness", "constraint_summary", "jacobian", "sensitivity"]

#: The three parameter functions, with their unit in the tables.
PARAMETERS = {"K": "Nm_per_rad", "D": "Nms_per_rad", "theta_ref": "deg"}

#: Stopping rule of the bootstrap refits of a continuous fit, besides eq. 3.20: the cost fell by at most
#: this share over the last five iterations (``cost_tol`` of
#: :func:`gaitstats.impedance.continuous.fit_continuous`).  On noisy data the alternation crawls along
#: the K - D - theta_ref valley and eq. 3.20 can take thousands of iterations (20-40 s a fit) while the
#: torque no longer changes; every point the crawl passes fits the data as well, so stopping there
#: is part of what the band shows (docs/impedance.md, "Bands").
BOOTSTRAP_COST_TOL = 1e-4

#: A value within this share of its bound range from a bound counts as on it.
ACTIVE_TOL = 1e-6


def _functions(fit: FitResult, phase) -> dict:
    K, D, ref = fit.parameters(phase)
    return {"K": K, "D": D, "theta_ref": np.rad2deg(ref)}


def bound_ranges(fit: FitResult) -> dict:
    """Bound range of K, D [fit's unit] and theta_ref [deg] against which a band's width is judged.

    Continuous fits: the table 3.4 (or given) bounds.  Discrete fits have only K, D >= 0 and
    ``|theta_ref| <= c_1`` (eq. 3.5, 4.6): K and D are judged against their largest fitted
    value over stance, theta_ref against ``2 c_1``.
    """
    if fit.scheme == "continuous":
        b = fit.settings["bounds"]
        return {"K": float(np.diff(b["K_Nm_per_rad"])[0]), "D": float(np.diff(b["D_Nms_per_rad"])[0]),
                "theta_ref": float(np.diff(b["theta_ref_deg"])[0])}
    stance = fit.phase[fit.phase < fit.stance_end]
    f = _functions(fit, stance)
    return {"K": float(np.max(np.abs(f["K"]))), "D": float(np.max(np.abs(f["D"]))),
            "theta_ref": float(2.0 * np.rad2deg(fit.settings["ref_bound_rad"]))}


def _bound_values(fit: FitResult) -> dict:
    """(lower, upper) of each parameter, theta_ref in deg; None where the fit has no such bound."""
    if fit.scheme == "continuous":
        b = fit.settings["bounds"]
        return {"K": tuple(b["K_Nm_per_rad"]), "D": tuple(b["D_Nms_per_rad"]), "theta_ref": tuple(b["theta_ref_deg"])}
    c1 = float(np.rad2deg(fit.settings["ref_bound_rad"]))
    return {"K": (0.0, None), "D": (0.0, None), "theta_ref": (-c1, c1)}


def active_constraints(fit: FitResult, phase=None) -> pd.DataFrame:
    """Which bound each parameter sits on, per phase point of stance.

    Parameters
    ----------
    fit : FitResult
    phase : array_like or None
        Phases, 0-1 (None: the fit's stance samples).

    Returns
    -------
    DataFrame
        ``cycle_pct`` and per parameter ``<p>_at_bound``: ``'lower'``, ``'upper'`` or ``''``
        (within :data:`ACTIVE_TOL` of the bound range of the bound).
    """
    t = fit.phase[fit.phase < fit.stance_end] if phase is None else np.asarray(phase, dtype=float)
    f, lims, ranges = _functions(fit, t), _bound_values(fit), bound_ranges(fit)
    out = {"cycle_pct": 100.0 * t}
    for name, values in f.items():
        lo, hi = lims[name]
        tol = ACTIVE_TOL * max(ranges[name], 1e-12)
        at = np.full(t.size, "", dtype=object)
        if lo is not None:
            at[values <= lo + tol] = "lower"
        if hi is not None:
            at[values >= hi - tol] = "upper"
        out[f"{name}_at_bound"] = at
    return pd.DataFrame(out)


def constraint_summary(fit: FitResult, active: pd.DataFrame) -> dict:
    """Per constraint group: active or slack at the solution, and where a bound is active."""
    out = {}
    for name in PARAMETERS:
        for side in ("lower", "upper"):
            on = active[f"{name}_at_bound"].to_numpy() == side
            if on.any():
                pct = active["cycle_pct"].to_numpy()[on]
                out[f"{name} {side} bound"] = {"active": True, "share_of_stance": float(on.mean()),
                                               "cycle_pct": [float(pct.min()), float(pct.max())]}
            else:
                out[f"{name} {side} bound"] = {"active": False, "share_of_stance": 0.0}
    for label, value in fit.active.items():
        out[label] = {"active": bool(value)}
    return out


# --------------------------------------------------------------------------- sensitivity
def jacobian(fit: FitResult, angle_rad, velocity_rad_s) -> tuple[np.ndarray, list[str]]:
    """Derivative of the model torque at the fit's samples by its coefficients.

    The coefficients are those the fit solves for: shifted-Legendre coefficients of K, D
    (:func:`gaitstats.impedance.model.stance_basis`) and, continuous, of theta_ref; discrete,
    the section angles.  ``tau = K (theta - theta_ref) + D omega`` (eq. 3.1) gives the columns
    ``B_j (theta - theta_ref)``, ``B_j omega`` and ``-K B_j``.

    Parameters
    ----------
    fit : FitResult
    angle_rad, velocity_rad_s : array_like, shape (n,)
        The angle [rad] and velocity [rad/s] at ``fit.phase``.

    Returns
    -------
    J : ndarray, shape (n, n_coefficients)
        N*m (or N*m/kg) per unit coefficient.
    names : list of str
        ``K_P0``, ..., ``D_P0``, ..., ``theta_ref_P0`` ... (discrete: ``theta_ref_s0`` ...).
    """
    t, phi = fit.phase, fit.stance_end
    theta, omega = np.asarray(angle_rad, dtype=float), np.asarray(velocity_rad_s, dtype=float)
    discrete = fit.scheme == "discrete"
    Bk = stance_basis(t, stance_end=phi, order=fit.stiffness_coeffs.size - 1, swing_constant=discrete)
    Bd = stance_basis(t, stance_end=phi, order=fit.damping_coeffs.size - 1, swing_constant=discrete)
    K, _, ref = fit.parameters(t)
    if discrete:
        index = np.searchsorted(fit.section_starts, t, side="right") - 1
        Br = np.zeros((t.size, fit.section_starts.size))
        Br[np.arange(t.size), index] = 1.0
        ref_names = [f"theta_ref_s{j}" for j in range(Br.shape[1])]
    else:
        Br = stance_basis(t, stance_end=phi, order=fit.ref_angles_rad.size - 1, swing_constant=False)
        ref_names = [f"theta_ref_P{j}" for j in range(Br.shape[1])]
    J = np.hstack([Bk * (theta - ref)[:, None], Bd * omega[:, None], -K[:, None] * Br])
    names = ([f"K_P{j}" for j in range(Bk.shape[1])] + [f"D_P{j}" for j in range(Bd.shape[1])] + ref_names)
    return J, names


def sensitivity(fit: FitResult, angle_rad, velocity_rad_s, *, n_directions: int = 3) -> dict:
    """Conditioning of the fit and its least-resolved coefficient combinations.

    Parameters
    ----------
    fit : FitResult
    angle_rad, velocity_rad_s : array_like, shape (n,)
        At ``fit.phase`` [rad, rad/s].
    n_directions : int
        Least-resolved directions to describe.

    Returns
    -------
    dict
        ``condition_number`` (largest over smallest singular value of the column-normalised
        Jacobian, :func:`jacobian`), ``singular_values`` (normalised to the largest), and
        ``unresolved``: per direction its singular value, the share of K, D and theta_ref in it
        (sums of squared entries) and ``torque_change_pct_of_peak_per_10pct_range``: the RMS
        torque change, % of peak, when the coefficients move along it by 10 % of their bound
        ranges (unit-norm move in coefficients scaled by the range; each basis function has
        magnitude at most 1, so a coefficient move of 10 % of the range moves its function by at most that).
    """
    J, names = jacobian(fit, angle_rad, velocity_rad_s)
    norms = np.linalg.norm(J, axis=0)
    if np.any(norms == 0):
        zero = [n for n, v in zip(names, norms) if v == 0]
        return {"condition_number": float("inf"), "singular_values": [], "unresolved": [],
                "note": f"the torque does not depend on {zero} at these samples"}
    s = np.linalg.svd(J / norms, compute_uv=False)
    ranges = bound_ranges(fit)
    scale = np.array([ranges["K"] if n.startswith("K") else ranges["D"] if n.startswith("D")
                      else np.deg2rad(ranges["theta_ref"]) for n in names])
    Js = J * scale / (fit.peak_torque_Nm * np.sqrt(J.shape[0]))
    _, s_range, Vt = np.linalg.svd(Js, full_matrices=False)
    groups = {"K": [n.startswith("K") for n in names], "D": [n.startswith("D") for n in names],
              "theta_ref": [n.startswith("theta") for n in names]}
    unresolved = []
    for i in range(1, min(int(n_directions), len(s_range)) + 1):
        v = Vt[-i]
        unresolved.append({"singular_value": float(s_range[-i]),
                           "share": {g: float(np.sum(v[np.array(m)] ** 2)) for g, m in groups.items()},
                           "torque_change_pct_of_peak_per_10pct_range": float(10.0 * s_range[-i])})
    return {"condition_number": float(s[0] / s[-1]) if s[-1] > 0 else float("inf"),
            "singular_values": (s / s[0]).tolist(), "unresolved": unresolved}


# --------------------------------------------------------------------------- bootstrap
def block_length(residuals) -> int:
    """Block length of the residual bootstrap: the first lag where the residuals' autocorrelation is <= 0.

    >>> block_length(np.tile([1.0, -1.0], 20))
    1
    """
    r = np.asarray(residuals, dtype=float)
    r = r - r.mean()
    denom = float(r @ r)
    if denom == 0.0:
        return 1
    for lag in range(1, r.size // 2):
        if float(r[:-lag] @ r[lag:]) / denom <= 0.0:
            return lag
    return max(1, r.size // 2)


def _block_resample(r: np.ndarray, length: int, rng: np.random.Generator) -> np.ndarray:
    n = r.size
    starts = rng.integers(0, n, size=-(-n // length))
    index = (starts[:, None] + np.arange(length)[None, :]).ravel()[:n] % n
    return r[index]


@dataclass
class Bands:
    """Percentile bootstrap bands of K, D and theta_ref at the fit's stance samples.

    Attributes
    ----------
    phase : ndarray, shape (n,)
        Stance phases, 0-1.
    estimate, lower, upper : dict of str to ndarray
        The fit's functions and the band, per parameter (K, D in the fit's unit, theta_ref deg).
    ranges : dict of str to float
        Bound ranges the widths are judged against (:func:`bound_ranges`).
    level, fraction : float
        Confidence level; a band wider than ``fraction`` x range is "not determined".
    method : str
        ``'cycle bootstrap'`` or ``'residual block bootstrap'``.
    resamples, failed : int
        Resamples drawn; of them, fits that failed (infeasible or not converged) and were left out.
    block : int or None
        Block length of the residual bootstrap, samples.
    """

    phase: np.ndarray
    estimate: dict
    lower: dict
    upper: dict
    ranges: dict
    level: float
    fraction: float
    method: str
    resamples: int
    failed: int
    block: int | None = None
    samples: dict = field(default_factory=dict, repr=False)

    def width(self, name: str) -> np.ndarray:
        """Band width of ``name`` at each phase point (unit of the parameter)."""
        return self.upper[name] - self.lower[name]

    def undetermined(self, name: str) -> np.ndarray:
        """True where the band spans more than ``fraction`` of the bound range."""
        return self.width(name) > self.fraction * self.ranges[name]

    def table(self) -> pd.DataFrame:
        """One row per phase point: estimate, lower, upper, width, undetermined per parameter."""
        out = {"cycle_pct": 100.0 * self.phase}
        for name, unit in PARAMETERS.items():
            out |= {f"{name}_{unit}": self.estimate[name], f"{name}_lower_{unit}": self.lower[name],
                    f"{name}_upper_{unit}": self.upper[name], f"{name}_width_{unit}": self.width(name),
                    f"{name}_undetermined": self.undetermined(name)}
        return pd.DataFrame(out)

    def summary(self) -> dict:
        """Method, level, resample counts and per parameter the median / largest width and the undetermined share."""
        out = {"method": self.method, "level": self.level, "resamples": self.resamples, "failed": self.failed,
               "block_samples": self.block, "undetermined_fraction_of_range": self.fraction, "parameters": {}}
        for name, unit in PARAMETERS.items():
            w = self.width(name)
            out["parameters"][name] = {"unit": unit,
                                       "bound_range": self.ranges[name], "median_width": float(np.median(w)),
                                       "max_width": float(np.max(w)),
                                       "undetermined_share_of_stance": float(np.mean(self.undetermined(name)))}
        return out


def bootstrap_bands(fit_fn: Callable, phase, angle_rad, velocity_rad_s, torque_Nm, *, rng: np.random.Generator,
                    resamples: int = 100, level: float = 0.95, fraction: float = 0.5,
                    fit: FitResult | None = None, what: str = "impedance fit"):
    """Percentile bootstrap bands of K, D, theta_ref, from cycles or from one mean curve.

    Parameters
    ----------
    fit_fn : callable
        ``fit_fn(phase, angle_rad, velocity_rad_s, torque) -> FitResult``, the fit and its
        settings (bounds, end constraints, smoothness) as for the estimate.
    phase : array_like, shape (n,)
        Gait phase, 0-1.
    angle_rad, velocity_rad_s, torque_Nm : array_like, shape (n,) or (n_cycles, n)
        One curve (residual block bootstrap) or one row per cycle (cycle bootstrap; the estimate
        is the fit to the mean of all cycles).
    rng : numpy.random.Generator
    resamples : int
        Bootstrap resamples (each one fit).
    level : float
        Confidence level of the band (0.95).
    fraction : float
        A band wider than this share of the parameter's bound range is flagged undetermined.
    fit : FitResult or None
        The estimate, when already computed (of the mean curve).
    what : str
        Name of the data in warnings and errors.

    Returns
    -------
    fit : FitResult
        The estimate.
    bands : Bands

    Raises
    ------
    GaitDataError
        Fewer than two cycles in a cycle array, or more than half the resample fits failing.
    """
    angle, velocity, torque = (np.asarray(a, dtype=float) for a in (angle_rad, velocity_rad_s, torque_Nm))
    t = np.asarray(phase, dtype=float)
    cycles = angle.ndim == 2
    if cycles and angle.shape[0] < 2:
        raise GaitDataError(f"{what}: a cycle bootstrap needs two cycles or more; got {angle.shape[0]}.")
    mean = [a.mean(axis=0) for a in (angle, velocity, torque)] if cycles else [angle, velocity, torque]
    if fit is None:
        fit = fit_fn(t, *mean)
    stance = fit.phase
    if cycles:
        n_cycles = angle.shape[0]

        def draw():
            pick = rng.integers(0, n_cycles, size=n_cycles)
            return [a[pick].mean(axis=0) for a in (angle, velocity, torque)]
        method, block = "cycle bootstrap", None
    else:
        on = np.isin(t, fit.phase)
        residual = fit.torque_data_Nm - fit.torque_fit_Nm
        block = block_length(residual)

        def draw():
            tau = torque.copy()
            tau[on] = fit.torque_fit_Nm + _block_resample(residual, block, rng)
            return [angle, velocity, tau]
        method = "residual block bootstrap"
    samples = {name: [] for name in PARAMETERS}
    failed = 0
    for _ in range(int(resamples)):
        curves = draw()
        try:
            refit = fit_fn(t, *curves)
        except GaitDataError:
            failed += 1
            continue
        for name, values in _functions(refit, stance).items():
            samples[name].append(values)
    if failed > resamples / 2:
        raise GaitDataError(f"{what}: {failed} of {resamples} bootstrap fits failed (infeasible or not converged); "
                            "the bands would describe the few that succeeded. Relax the bounds or the end "
                            "constraints (--bounds, --no-end-constraints).")
    if failed:
        warnings.warn(f"{what}: {failed} of {resamples} bootstrap fits failed and are left out of the bands.",
                      GaitDataWarning, stacklevel=2)
    alpha = 1.0 - float(level)
    lower, upper = {}, {}
    for name in PARAMETERS:
        s = np.array(samples[name])
        lower[name], upper[name] = np.quantile(s, [alpha / 2, 1 - alpha / 2], axis=0)
    bands = Bands(phase=stance, estimate=_functions(fit, stance), lower=lower, upper=upper, ranges=bound_ranges(fit),
                  level=float(level), fraction=float(fraction), method=method, resamples=int(resamples),
                  failed=failed, block=block, samples={k: np.array(v) for k, v in samples.items()})
    return fit, bands


# --------------------------------------------------------------------------- smoothness weight
def _effective_dof(fit: FitResult, J: np.ndarray, penalty: np.ndarray, constraints: np.ndarray) -> float:
    """trace of the hat matrix of the fit linearised at its solution, on the null space of the active constraints."""
    n = J.shape[1]
    if constraints.shape[0]:
        _, s, Vt = np.linalg.svd(constraints)
        rank = int(np.sum(s > 1e-10 * s[0]))
        N = Vt[rank:].T
    else:
        N = np.eye(n)
    if N.shape[1] == 0:
        return 0.0
    JN = J @ N
    H = JN.T @ JN + (penalty @ N).T @ (penalty @ N)
    return float(np.trace(JN @ np.linalg.pinv(H, rcond=1e-12, hermitian=True) @ JN.T))


def _active_rows(fit: FitResult) -> np.ndarray:
    """Rows (in the coefficients of :func:`jacobian`) of the equality constraints and active bounds."""
    t, phi, p = fit.phase, fit.stance_end, fit.stiffness_coeffs.size - 1
    B = stance_basis(t, stance_end=phi, order=p, swing_constant=False)
    zero = np.zeros_like(B)
    active = active_constraints(fit)
    rows = []
    for name, cols in (("K", np.hstack([B, zero, zero])), ("D", np.hstack([zero, B, zero])),
                       ("theta_ref", np.hstack([zero, zero, B]))):
        on = active[f"{name}_at_bound"].to_numpy() != ""
        rows.append(cols[on])
    if fit.settings.get("end_constraints", True):
        at = stance_basis(np.array([0.0, phi]), stance_end=phi, order=p, swing_constant=False)
        rows.append(np.hstack([np.zeros((2, 2 * (p + 1))), at]))
    return np.vstack(rows)


def choose_smoothness(fit_fn: Callable, angle_rad, velocity_rad_s, *, weights=None):
    """Smoothness weight of the continuous fit with the smallest generalised cross-validation score.

    ``GCV(lambda) = n RSS / (n - df)^2`` (Craven & Wahba 1979), RSS the torque residual sum of squares
    and df the trace of the hat matrix of the fit linearised at its solution (Jacobian of
    :func:`jacobian`, the penalty rows of
    :func:`gaitstats.impedance.continuous.roughness_rows`), on the null space of the equality
    constraints and the bounds active there.

    Parameters
    ----------
    fit_fn : callable
        ``fit_fn(smoothness) -> FitResult`` (continuous).
    angle_rad, velocity_rad_s : array_like, shape (n,)
        At the fit's stance samples [rad, rad/s].
    weights : sequence of float or None
        Candidate weights (default 0 and 1e-10 ... 1e-4, one per decade).

    Returns
    -------
    best : float
        The chosen weight.
    table : DataFrame
        ``smoothness, rss, dof, gcv`` per candidate (failed fits: NaN).
    """
    from gaitstats.impedance.continuous import roughness_rows

    weights = [0.0, *np.logspace(-10, -4, 7)] if weights is None else list(weights)
    rows, fits = [], {}
    for lam in weights:
        try:
            fit = fit_fn(float(lam))
        except GaitDataError:
            rows.append({"smoothness": float(lam), "rss": np.nan, "dof": np.nan, "gcv": np.nan})
            continue
        fits[float(lam)] = fit
        J, _ = jacobian(fit, angle_rad, velocity_rad_s)
        n = J.shape[0]
        R_kd, R_ref = roughness_rows(stance_end=fit.stance_end, order=fit.stiffness_coeffs.size - 1,
                                     b=fit.settings["bounds"])
        scale = np.sqrt(lam * n) * float(np.sqrt(np.mean(fit.torque_data_Nm ** 2)))
        P = scale * np.block([[R_kd, np.zeros((R_kd.shape[0], R_ref.shape[1]))],
                              [np.zeros((R_ref.shape[0], R_kd.shape[1])), R_ref]])
        dof = _effective_dof(fit, J, P, _active_rows(fit))
        rss = float(np.sum((fit.torque_data_Nm - fit.torque_fit_Nm) ** 2))
        rows.append({"smoothness": float(lam), "rss": rss, "dof": dof,
                     "gcv": n * rss / (n - dof) ** 2 if dof < n else np.inf})
    table = pd.DataFrame(rows)
    if table["gcv"].notna().sum() == 0:
        raise GaitDataError("choose_smoothness: every candidate fit failed.")
    best = float(table.loc[table["gcv"].idxmin(), "smoothness"])
    return best, table
