"""Lyapunov exponents: Kantz's stretching function and the toe-off two-trajectory exponent.

Two layers live here.

1. :func:`kantz_stretching` is the general estimator of Kantz (1994) for a scalar
   series in a delay embedding, with exactly the definition of ``lyap_k`` from
   TISEAN 3.0.1 (Hegger, Kantz & Schreiber 1999).  It agrees with the output of
   ``lyap_k`` to the 7 digits ``lyap_k`` prints, with identical counts
   (``tests/test_nonlinear.py`` checks three reference cases).  :func:`lyap_k_radii`
   gives ``lyap_k``'s default neighbourhood radii and :func:`kantz_slopes` reads the
   exponent off the linear part of ``S(dn)``.
2. :func:`lyapunov_kantz_toe_off` is the design of dissertation §3.3.4: the 30 gait
   cycles of a trial are cut into two halves, taken as two trajectories that started
   from different states, and the distance between their toe-off points (ankle angle,
   ankle angular velocity) is followed from cycle to cycle.  The exponent is the
   least-squares slope of the log distance per gait cycle; the dissertation reports
   -0.0428 (discrete scheme) and -0.1059 (continuous scheme) per cycle.

:func:`nolds_lyap_r` wraps ``nolds.lyap_r`` (Rosenstein's estimator) for cross-checks
only; its value is a different quantity and is kept under its own name.

Units: every exponent here is per time step of its input -- per sample for
:func:`kantz_slopes`, per gait cycle (stride) for :func:`lyapunov_kantz_toe_off`.
Multiply by the sampling rate (Hz), or divide by the mean stride time (s), to get 1/s.

References
----------
H. Kantz, "A robust method to estimate the maximal Lyapunov exponent of a time series",
Phys. Lett. A 185, 77-87 (1994).  H. Kantz and T. Schreiber, *Nonlinear time series
analysis*, 2nd ed., Cambridge University Press (2004).  R. Hegger, H. Kantz and
T. Schreiber, "Practical implementation of nonlinear time series methods: the TISEAN
package", Chaos 9, 413-435 (1999).
"""

from __future__ import annotations

import math
import operator
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = [
    "MIN_TOE_OFF_PAIRS",
    "ToeOffLyapunov",
    "kantz_slopes",
    "kantz_stretching",
    "lyap_k_radii",
    "lyapunov_kantz_toe_off",
    "nolds_cross_check_settings",
    "nolds_lyap_r",
]

#: Fewest pairs of toe-off points (cycles per half) a toe-off exponent is fitted to.
MIN_TOE_OFF_PAIRS = 5

#: Columns of the table :func:`kantz_stretching` returns (those of ``lyap_k``'s output).
_STRETCHING_COLUMNS = ["epsilon", "dim", "dn", "S", "count"]


def _count(value, name: str, *, minimum: int) -> int:
    """Return ``value`` as an int >= ``minimum``; TypeError for a non-integer."""
    try:
        number = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer, got {value!r}") from None
    if number < minimum:
        raise GaitDataError(f"{name} must be >= {minimum}, got {number}.")
    return number


def _finite_series(x, *, what: str) -> np.ndarray:
    series = np.asarray(x, dtype=float)
    if series.ndim != 1:
        raise GaitDataError(f"{what}: expected a 1-D series, got shape {series.shape}.")
    bad = np.flatnonzero(~np.isfinite(series))
    if bad.size:
        raise GaitDataError(
            f"{what}: {bad.size} non-finite value(s) (NaN or inf), first at sample {bad[0]}. "
            "Remove or fill them before estimating a Lyapunov exponent."
        )
    return series


def _interval(series: np.ndarray, *, what: str) -> tuple[float, float]:
    low, high = float(series.min()), float(series.max())
    if high - low == 0.0:
        raise GaitDataError(
            f"{what}: the series is constant ({low!r}); it has no dynamics to measure."
        )
    return low, high - low


def lyap_k_radii(x, *, eps_min=None, eps_max=None, n_eps=5) -> np.ndarray:
    """Return the neighbourhood radii ``lyap_k`` uses, in data units.

    Parameters
    ----------
    x : array_like, shape (n_samples,)
        The series (any unit); only its range max - min is used.
    eps_min, eps_max : float, optional
        Smallest and largest radius, same unit as `x`.  Defaults are ``lyap_k``'s:
        range/1000 and range/100.
    n_eps : int, default 5
        Number of radii, spaced logarithmically from `eps_min` to `eps_max`.

    Returns
    -------
    ndarray, shape (n_eps,)
        Increasing radii, same unit as `x`.  Computed as ``lyap_k`` does, in the
        series rescaled to [0, 1] (``eps_min * f**l`` with
        ``f = (eps_max / eps_min) ** (1 / (n_eps - 1))``) and then multiplied by the range.
        ``eps_min == eps_max`` gives that one radius.

    Raises
    ------
    GaitDataError
        If `x` is constant or not finite, a radius is not positive, or `eps_min` exceeds `eps_max`.

    Examples
    --------
    >>> lyap_k_radii([0.0, 2.0], n_eps=3)
    array([0.002     , 0.00632456, 0.02      ])
    """
    series = _finite_series(x, what="lyap_k_radii")
    _, interval = _interval(series, what="lyap_k_radii")
    n_eps = _count(n_eps, "n_eps", minimum=1)
    low = 1e-3 if eps_min is None else float(eps_min) / interval
    high = 1e-2 if eps_max is None else float(eps_max) / interval
    if not (low > 0.0 and high > 0.0 and math.isfinite(low) and math.isfinite(high)):
        raise GaitDataError(f"radii must be positive and finite, got eps_min={eps_min}, eps_max={eps_max}.")
    if low > high:
        raise GaitDataError(
            f"eps_min ({low * interval:g}) is larger than eps_max ({high * interval:g}); "
            "swap them or give only one."
        )
    if low == high or n_eps == 1:
        return np.array([low * interval])
    factor = math.pow(high / low, 1.0 / (n_eps - 1))
    return np.array([low * math.pow(factor, level) * interval for level in range(n_eps)])


def kantz_stretching(
    x, *, dim_min, dim_max, delay, steps, theiler_window, radii
) -> pd.DataFrame:
    """Return Kantz's stretching function ``S(dn)`` of a scalar series, as TISEAN ``lyap_k``.

    Parameters
    ----------
    x : array_like, shape (n_samples,)
        Scalar time series, equally spaced (any unit).
    dim_min, dim_max : int
        Smallest and largest embedding dimension m, 1 <= dim_min <= dim_max.
        (``lyap_k`` raises dimensions below 2 to 2; here m = 1 compares samples alone.)
    delay : int
        Embedding delay d, samples (>= 1).
    steps : int
        Largest look-ahead dn, samples (>= 0).
    theiler_window : int
        Theiler window w, samples: j is a neighbour of i only if |i - j| > w (>= 0;
        w = 0 excludes only the point itself).
    radii : sequence of float
        Neighbourhood radii epsilon, same unit as `x`, strictly increasing
        (:func:`lyap_k_radii` gives ``lyap_k``'s default).

    Returns
    -------
    pandas.DataFrame
        One row per (epsilon, dim, dn) with at least one reference point, ordered by
        epsilon, dim, dn -- the rows ``lyap_k`` writes.  Columns ``epsilon`` (float,
        unit of `x`), ``dim`` (int), ``dn`` (int, samples), ``S`` (float, natural log of
        a distance in the series rescaled to [0, 1]) and ``count`` (int, reference
        points averaged).

    Raises
    ------
    GaitDataError
        If `x` holds NaN or inf, is constant, is too short for `steps` and the
        embedding, if the Theiler window excludes every pair, or a radius is not
        positive or the radii do not increase.
    TypeError
        If a dimension, delay, step count or window is not an integer.

    Notes
    -----
    The definition is that of ``lyap_k`` in TISEAN 3.0.1, checked line by line:

    * the series is rescaled to [0, 1] by its minimum and range (radii are divided by
      the range, ``S`` is a log distance in rescaled units);
    * delay vectors look forward, ``v_i = (x_i, x_{i+d}, ..., x_{i+(m-1)d})``;
    * reference points and candidate neighbours are i = 0 .. N - steps - (M-1)d - 1 for
      every m, the range set by the largest dimension M;
    * j is a neighbour of i if |i - j| > w and the **Euclidean** distance
      ``|v_i - v_j| <= epsilon`` (``lyap_k`` compares squared distances);
    * for each reference point and dn, the distances ``|v_{i+dn} - v_{j+dn}|`` of the
      whole m-dimensional vector are averaged over its neighbours as a root mean
      square, skipping zero distances, and the log is taken;
    * ``S(dn)`` is the mean of these logs over the reference points with at least one
      non-zero distance at that dn; ``count`` is their number.

    The slope of ``S`` against dn in its linear range (:func:`kantz_slopes`) estimates
    the largest Lyapunov exponent per sample.  Neighbours are found with ``lyap_k``'s
    box-assisted search, compiled with numba (:mod:`gaitstats._kantz_kernel`), and each
    pair is evaluated once for both of its points: faster than ``lyap_k`` itself
    (``benchmarks/bench_kantz.py``).  Memory is three sums per reference point, radius,
    dimension and dn (20 bytes each; 0.2 GB at N = 1e5 with the benchmark's settings).
    ``table.attrs["neighbour_pairs"]`` holds the number of ordered neighbour pairs summed
    over radii and dimensions.

    References: Kantz (1994), Phys. Lett. A 185, 77; Hegger, Kantz & Schreiber (1999),
    Chaos 9, 413.
    """
    series = _finite_series(x, what="kantz_stretching")
    dim_min = _count(dim_min, "dim_min", minimum=1)
    dim_max = _count(dim_max, "dim_max", minimum=1)
    delay = _count(delay, "delay", minimum=1)
    steps = _count(steps, "steps", minimum=0)
    window = _count(theiler_window, "theiler_window", minimum=0)
    if dim_max < dim_min:
        raise GaitDataError(f"dim_max ({dim_max}) is smaller than dim_min ({dim_min}).")
    radii = np.asarray(radii, dtype=float).reshape(-1)
    if radii.size == 0 or not np.all(np.isfinite(radii) & (radii > 0)):
        raise GaitDataError(f"radii must be positive and finite, got {radii.tolist()}.")
    if np.any(np.diff(radii) <= 0):
        raise GaitDataError(f"radii must increase strictly, got {radii.tolist()}.")
    n_samples = series.size
    n_ref = n_samples - steps - (dim_max - 1) * delay
    if n_ref < 2:
        raise GaitDataError(
            f"kantz_stretching: too few samples ({n_samples}) for steps={steps}, "
            f"dim_max={dim_max} and delay={delay}: need at least "
            f"{steps + (dim_max - 1) * delay + 2}."
        )
    if window >= n_ref - 1:
        raise GaitDataError(
            f"theiler_window={window} excludes every pair: the {n_ref} reference points "
            f"allow at most {n_ref - 2}."
        )
    low, interval = _interval(series, what="kantz_stretching")
    rescaled = (series - low) / interval
    log_sums, counts, n_pairs = _stretching_sums(
        rescaled, dims=range(dim_min, dim_max + 1), delay=delay, steps=steps,
        window=window, radii=radii / interval,
    )
    parts = {name: [] for name in _STRETCHING_COLUMNS}   # one block per (epsilon, dim), in lyap_k's order
    for level, radius in enumerate(radii):
        for dim in range(dim_min, dim_max + 1):
            n = counts[dim][level]
            dn = np.flatnonzero(n)
            parts["epsilon"].append(np.full(dn.size, radius))
            parts["dim"].append(np.full(dn.size, dim, dtype=np.int64))
            parts["dn"].append(dn.astype(np.int64))
            parts["S"].append(log_sums[dim][level][dn] / n[dn])
            parts["count"].append(n[dn].astype(np.int64))
    # one table from whole columns: a frame per block and a concat cost more than the kernel at N = 1e3
    table = pd.DataFrame({name: np.concatenate(blocks) for name, blocks in parts.items()})
    table.attrs["neighbour_pairs"] = n_pairs
    return table


def _stretching_sums(y, *, dims, delay, steps, window, radii):
    """Sum of per-reference log RMS distances and their counts, per dim, radius and dn.

    Returns two dicts keyed by dim, each value of shape (n_radii, steps + 1), and the
    number of (ordered) neighbour pairs summed over radii and dimensions.  The pair
    loop is compiled (:mod:`gaitstats._kantz_kernel`); this function prepares its arrays
    and reduces its sums.
    """
    from numpy.lib.stride_tricks import sliding_window_view

    from gaitstats import _kantz_kernel

    dims = list(dims)
    dim_low, dim_high = dims[0], dims[-1]
    n_ref = y.size - steps - (dim_high - 1) * delay
    n_lev = radii.size
    width = steps + 1
    span = steps + (dim_high - 1) * delay + 1
    # Every neighbour in dimension m is one in dimension dim_low (distances only grow with
    # m), so boxes on (at most two of) the dim_low coordinates find all candidate pairs.
    box_coordinates = np.column_stack([y[k * delay:k * delay + n_ref] for k in range(min(dim_low, 2))])
    order, box_start, n_per_axis = _kantz_kernel.box_order(box_coordinates, float(radii[-1]))
    windows = np.ascontiguousarray(sliding_window_view(y, span)[:n_ref][order])
    factor = np.zeros((n_ref, len(dims), n_lev, width))
    counts = np.zeros((n_ref, len(dims), n_lev), dtype=np.int64)
    zeros = np.zeros((n_ref, len(dims), n_lev, width), dtype=np.int32)
    _kantz_kernel.pair_sums(windows, order.astype(np.int64), box_start, n_per_axis, dim_low >= 2, radii * radii,
                            dim_low, len(dims), delay, width, window, factor, counts, zeros)
    log_sums = np.zeros((len(dims), n_lev, width))
    n_used = np.zeros((len(dims), n_lev, width), dtype=np.int64)
    _kantz_kernel.reduce_sums(factor, counts, zeros, log_sums, n_used)
    log_sums = {m: log_sums[k] for k, m in enumerate(dims)}
    n_used = {m: n_used[k] for k, m in enumerate(dims)}
    return log_sums, n_used, int(counts.cumsum(axis=2).sum())


def kantz_slopes(stretching: pd.DataFrame, *, dn_first: int, dn_last: int) -> pd.DataFrame:
    """Return the least-squares slope of ``S`` against dn for each (epsilon, dim) block.

    Parameters
    ----------
    stretching : pandas.DataFrame
        Rows as returned by :func:`kantz_stretching` (columns epsilon, dim, dn, S, count).
    dn_first, dn_last : int
        The fit range of dn, samples, both inclusive; choose the linear part of ``S``.

    Returns
    -------
    pandas.DataFrame
        One row per block, in input order: ``epsilon``, ``dim``, ``slope_per_sample``
        (the exponent estimate, 1/sample), ``n_dn`` (rows fitted) and ``count``
        (reference points at dn = 0, 0 if that row is absent).  ``slope_per_sample`` is
        NaN when fewer than two rows fall in the range.  Multiply the slope by the
        sampling rate in Hz for 1/s, or by the samples per stride for 1/stride.

    Raises
    ------
    GaitDataError
        If the columns are missing or ``dn_last <= dn_first``.
    """
    missing = [c for c in _STRETCHING_COLUMNS if c not in stretching.columns]
    if missing:
        raise GaitDataError(f"kantz_slopes: missing column(s) {missing}; expected {_STRETCHING_COLUMNS}.")
    dn_first = _count(dn_first, "dn_first", minimum=0)
    dn_last = _count(dn_last, "dn_last", minimum=0)
    if dn_last <= dn_first:
        raise GaitDataError(f"fit range {dn_first}:{dn_last} must have dn_last > dn_first.")
    out = []
    for (epsilon, dim), block in stretching.groupby(["epsilon", "dim"], sort=False):
        count0 = block.loc[block["dn"] == 0, "count"]
        fit = block[(block["dn"] >= dn_first) & (block["dn"] <= dn_last)]
        slope = math.nan
        if len(fit) >= 2:
            dn = fit["dn"].to_numpy(dtype=float)
            s = fit["S"].to_numpy(dtype=float)
            dn_c = dn - dn.mean()
            slope = float(np.dot(dn_c, s - s.mean()) / np.dot(dn_c, dn_c))
        out.append({"epsilon": float(epsilon), "dim": int(dim), "slope_per_sample": slope,
                    "n_dn": len(fit), "count": int(count0.iloc[0]) if len(count0) else 0})
    return pd.DataFrame(out, columns=["epsilon", "dim", "slope_per_sample", "n_dn", "count"])


@dataclass(frozen=True)
class ToeOffLyapunov:
    """Exponent of the separation of two halves of a trial at toe-off.

    Attributes
    ----------
    exponent_per_cycle : float
        lambda, least-squares slope of ln d_k against k, 1/gait cycle.  Negative:
        the two trajectories converge (a stable limit cycle).  Divide by the mean
        stride time (s) for 1/s.
    standard_error : float
        Standard error of the slope, 1/gait cycle.
    ci95_per_cycle : tuple of float
        Two-sided 95 % confidence interval of the slope (t distribution, n_pairs - 2
        degrees of freedom), 1/gait cycle.
    intercept : float
        Fitted ln d at k = 0 (ln of the unit of the distances).
    r_squared : float
        Coefficient of determination of the fit; 1.0 when the fit is exact.
    multiplier_per_cycle : float
        exp(lambda): factor by which the separation changes per gait cycle.
    separations : tuple of float
        d_k for every pair k = 0 .. n_half - 1, in the unit the points were scaled to
        (dimensionless when scaled by standard deviations).
    n_pairs : int
        Pairs used in the fit.
    fit_window : tuple of int
        First and last pair index k of the fit, both inclusive.
    scaled : bool
        True if each axis was divided by its standard deviation, False for raw units.
    """

    exponent_per_cycle: float
    standard_error: float
    ci95_per_cycle: tuple[float, float]
    intercept: float
    r_squared: float
    multiplier_per_cycle: float
    separations: tuple[float, ...]
    n_pairs: int
    fit_window: tuple[int, int]
    scaled: bool


def lyapunov_kantz_toe_off(points, *, axis_sd=None, raw_units=False, fit_window=None) -> ToeOffLyapunov:
    """Return the toe-off Lyapunov exponent of a trial split into two trajectories.

    Parameters
    ----------
    points : array_like, shape (n_cycles, 2)
        Toe-off points in cycle order, one per gait cycle: ankle angle (rad) and
        ankle angular velocity (rad/s).  Any units work if `axis_sd` uses the same.
    axis_sd : (float, float), optional
        Standard deviation of the continuous angle signal (rad) and of the continuous
        angular-velocity signal (rad/s) over the analysed cycles.  Each axis is divided
        by its value, so that both count alike in the distance.
    raw_units : bool, default False
        Use the points as they are, without scaling.  Exactly one of `axis_sd` and
        ``raw_units=True`` must be given.
    fit_window : (int, int), optional
        First and last pair index k to fit, both inclusive (0-based).  Default: all pairs.

    Returns
    -------
    ToeOffLyapunov
        The exponent per gait cycle with its standard error, 95 % confidence interval,
        intercept, R^2, multiplier exp(lambda), all d_k and the fit window.

    Raises
    ------
    GaitDataError
        If a point is NaN or inf, fewer than ``MIN_TOE_OFF_PAIRS`` (5) pairs are fitted,
        a fitted d_k is 0, a standard deviation is not positive, or the window is
        outside the pairs.
    TypeError
        If neither or both of `axis_sd` and `raw_units` are given.

    Warns
    -----
    GaitDataWarning
        For an odd number of points: the last one is dropped so both halves match.

    Notes
    -----
    Dissertation §3.3.4 cuts the cycles of a trial into a first half A and a second half
    B, treats them as two trajectories from different initial conditions and follows the
    distance of their toe-off instants, one step per gait cycle, with Kantz's method
    (Kantz & Schreiber 2004, ch. 5).  With one pair of trajectories there is no
    neighbourhood average: ``d_k = |A_k - B_k|`` (Euclidean, after scaling) and lambda
    is the ordinary least-squares slope of ``ln d_k`` on k (``scipy.stats.linregress``).
    The standard error is that of an OLS slope.  Each cycle enters one pair only, so
    with noise that is independent from cycle to cycle the ``ln d_k`` residuals are
    independent and the interval holds its level (in the simulator, state = limit +
    exp(lambda k) p + noise, 92-94 % coverage, no bias).  The interval doesn't cover
    noise that carries over from one cycle to the next, where it is too narrow.  It
    doesn't cover systematic errors in the points either, such as a wrong offset between
    the controller-log and force clocks, which samples every toe-off at the wrong
    instant.

    Examples
    --------
    >>> k = np.arange(8.0)
    >>> a = np.column_stack([np.zeros(8), np.zeros(8)])
    >>> b = np.column_stack([np.exp(-0.1 * k), np.zeros(8)])
    >>> result = lyapunov_kantz_toe_off(np.vstack([a, b]), raw_units=True)
    >>> round(result.exponent_per_cycle, 12)
    -0.1
    """
    if (axis_sd is None) == (not raw_units):
        raise TypeError("give exactly one of axis_sd=(sd_angle, sd_velocity) and raw_units=True")
    data = _paired_toe_off_points(points)
    half = data.shape[0] // 2
    if axis_sd is not None:
        sd = np.asarray(axis_sd, dtype=float)
        if sd.shape != (2,) or not np.all(np.isfinite(sd) & (sd > 0)):
            raise GaitDataError(
                f"axis_sd must be two positive standard deviations (angle, velocity), got {axis_sd!r}."
            )
        data = data / sd
    separation = np.linalg.norm(data[:half] - data[half:], axis=1)
    first, last = _toe_off_fit_window(fit_window, half)
    fitted = separation[first:last + 1]
    zero = np.flatnonzero(fitted == 0.0)
    if zero.size:
        raise GaitDataError(
            f"toe-off pair {first + zero[0]} has zero separation (d = 0), so ln d is undefined; "
            "the two halves repeat the same point (duplicated cycles?)."
        )
    from scipy import stats

    fit = stats.linregress(np.arange(first, last + 1, dtype=float), np.log(fitted))
    flat = math.isnan(fit.rvalue)  # ln d_k constant: r undefined, the fit exact with slope 0
    slope, se = float(fit.slope), 0.0 if flat else float(fit.stderr)
    t_crit = float(stats.t.ppf(0.975, fitted.size - 2))
    return ToeOffLyapunov(
        exponent_per_cycle=slope,
        standard_error=se,
        ci95_per_cycle=(slope - t_crit * se, slope + t_crit * se),
        intercept=float(fit.intercept),
        r_squared=1.0 if flat else float(fit.rvalue) ** 2,
        multiplier_per_cycle=math.exp(slope),
        separations=tuple(float(v) for v in separation),
        n_pairs=last - first + 1,
        fit_window=(first, last),
        scaled=axis_sd is not None,
    )


def _paired_toe_off_points(points) -> np.ndarray:
    """The toe-off points as an even number of finite (angle, velocity) rows; an odd last one is dropped."""
    data = np.asarray(points, dtype=float)
    if data.ndim != 2 or data.shape[1] != 2:
        raise GaitDataError(
            f"toe-off points: expected shape (n_cycles, 2) (angle, angular velocity), got {data.shape}."
        )
    bad = np.flatnonzero(~np.isfinite(data).all(axis=1))
    if bad.size:
        raise GaitDataError(
            f"toe-off points: point {bad[0]} (0-based cycle) is NaN or inf; "
            f"{bad.size} such point(s). Remove the cycle or fix the event detection."
        )
    n_points = data.shape[0]
    if n_points % 2:
        warnings.warn(
            f"toe-off points: odd count ({n_points}); dropped the last point (cycle {n_points - 1}, "
            f"0-based) so both halves hold {n_points // 2} cycles.",
            GaitDataWarning, stacklevel=3,
        )
        data = data[:-1]
    if data.shape[0] // 2 < MIN_TOE_OFF_PAIRS:
        raise GaitDataError(
            f"toe-off points: {n_points} point(s) give {data.shape[0] // 2} pair(s); need at least "
            f"{MIN_TOE_OFF_PAIRS} (at least {2 * MIN_TOE_OFF_PAIRS} cycles)."
        )
    return data


def _toe_off_fit_window(fit_window, n_pairs: int) -> tuple[int, int]:
    """First and last pair of the fit (default: all), checked against the ``n_pairs`` pairs."""
    first, last = (0, n_pairs - 1) if fit_window is None else fit_window
    first = _count(first, "fit window start", minimum=0)
    last = _count(last, "fit window end", minimum=0)
    if last >= n_pairs or first > last:
        raise GaitDataError(f"fit window {first}:{last} is outside the pairs 0:{n_pairs - 1}.")
    n_fit = last - first + 1
    if n_fit < MIN_TOE_OFF_PAIRS:
        raise GaitDataError(
            f"fit window {first}:{last} holds {n_fit} pair(s); need at least {MIN_TOE_OFF_PAIRS}."
        )
    return first, last


def nolds_lyap_r(x, *, emb_dim, lag, min_tsep, trajectory_len) -> float:
    """Return ``nolds.lyap_r`` (Rosenstein's estimator) with every choice explicit.

    For cross-checks only: Rosenstein's method follows one nearest neighbour, and
    ``nolds`` fits its divergence curve over all `trajectory_len` steps, saturation
    included, so its value is not a Kantz exponent (for the Hénon reference it
    returns 0.343 per iteration where the linear range gives 0.414).

    Parameters
    ----------
    x : array_like, shape (n_samples,)
        Scalar time series (any unit).
    emb_dim : int
        Embedding dimension.
    lag : int
        Embedding delay, samples.
    min_tsep : int
        Smallest time separation of neighbours, samples (a Theiler window).
    trajectory_len : int
        Number of steps of the divergence curve, all of them fitted.

    Returns
    -------
    float
        The slope ``nolds`` returns, 1/sample (``fit="poly"``, ``tau=1``,
        ``fit_offset=0``).  Multiply by the sampling rate in Hz for 1/s.
    """
    with warnings.catch_warnings():
        # nolds 0.6.2 imports pkg_resources, deprecated in setuptools; not ours to fix.
        warnings.filterwarnings("ignore", message="pkg_resources is deprecated", category=UserWarning)
        import nolds

    series = _finite_series(x, what="nolds_lyap_r")
    return float(nolds.lyap_r(
        series, emb_dim=_count(emb_dim, "emb_dim", minimum=1), lag=_count(lag, "lag", minimum=1),
        min_tsep=_count(min_tsep, "min_tsep", minimum=0), tau=1,
        trajectory_len=_count(trajectory_len, "trajectory_len", minimum=2), fit="poly", fit_offset=0,
    ))


#: The rate the continuous angle is decimated to for :func:`nolds_lyap_r` (O(N^2) in samples), Hz.
NOLDS_RATE_HZ = 50.0
#: Embedding delay of the cross-check, s (about a tenth of the stance phase).
NOLDS_LAG_S = 0.04


def nolds_cross_check_settings(*, sampling_rate_hz: float, stride_s: float) -> dict:
    """The settings of the ``nolds.lyap_r`` cross-check of a trial's continuous ankle angle.

    The angle (already low-passed) is decimated to about :data:`NOLDS_RATE_HZ`; it is
    embedded in 4 dimensions with a delay of :data:`NOLDS_LAG_S`; neighbours closer in
    time than one mean stride are excluded (Theiler window) and the divergence is
    followed for 20 steps.

    Parameters
    ----------
    sampling_rate_hz : float
        Rate of the angle signal, Hz.
    stride_s : float
        Mean duration of the analysed strides, s.

    Returns
    -------
    dict
        ``step`` (decimation factor), ``emb_dim``, ``lag_samples``, ``min_tsep_samples``,
        ``trajectory_len`` and ``sampling_rate_hz`` (after decimation).

    Examples
    --------
    >>> nolds_cross_check_settings(sampling_rate_hz=200.0, stride_s=1.1)["min_tsep_samples"]
    55
    """
    step = max(1, int(round(sampling_rate_hz / NOLDS_RATE_HZ)))
    rate = sampling_rate_hz / step
    return {"step": step, "emb_dim": 4, "lag_samples": int(round(NOLDS_LAG_S * rate)),
            "min_tsep_samples": int(round(stride_s * rate)), "trajectory_len": 20, "sampling_rate_hz": rate}
