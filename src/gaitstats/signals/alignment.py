"""Clock offset between the prosthesis controller log and the C3D / treadmill recording.

The two systems run on their own clocks.  The offset follows the raw-data format
(``measurements.time_offset_s``, docs/raw-data.md §2): **controller time minus C3D time for
the same instant**, so ``t_c3d = t_controller - offset_s``.

Three ways to estimate it:

* :func:`offset_from_sync` -- a sync pulse in the C3D marking controller instants: its rising
  edges are matched with those instants on the controller clock (one pulse is enough);
* :func:`estimate_clock_offset` -- matched gait events, typically the controller's
  heel-sensor rising edges against the load onsets of the belt under the prosthetic foot;
* :func:`refine_offset_by_signal` -- refines an offset (typically the heel-strike one)
  within a few tens of ms by least-squares matching of one signal recorded on both clocks,
  the controller's ankle angle against the ankle angle of the C3D markers
  (:mod:`gaitstats.signals.kinematics`).  Heel strikes carry the controller's detection latency
  (about 10 ms plus up to one sample) minus the lag of the belt's load onset, so their
  offset is typically 5-10 ms off; the angle match has no such bias.

The first two search all offsets (a vote over every pairwise difference of the two event trains,
i.e. a cross-correlation of the trains with a box kernel of width twice the match
tolerance), refine the best candidates by matching events one to one and taking the
median of the matched differences, and report the residuals.  A constant delay between
the two event definitions (the heel sensor triggers a little after the belt reads 20 N)
becomes part of the offset; clock drift is not modelled, it shows up in the residuals.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = ["ClockAlignment", "SignalAlignment", "estimate_clock_offset", "offset_from_sync",
           "refine_offset_by_signal", "sync_rising_edges"]

#: Refinement passes (match, take the median difference, match again).
_REFINE_PASSES = 4
#: At most this many candidate offsets are refined after the vote.
_MAX_CANDIDATES = 500


@dataclass(frozen=True)
class ClockAlignment:
    """An estimated clock offset and how well the events agree with it.

    Attributes
    ----------
    offset_s : float
        Controller time minus C3D time for the same instant, s.
    residual_rms_s : float
        Root mean square of the matched differences minus ``offset_s``, s.
    residual_max_s : float
        Largest absolute matched residual, s.
    n_matched : int
        Number of events matched one to one.
    n_controller, n_c3d : int
        Number of events offered on each clock.
    method : str
        ``"events"`` or ``"sync"``.
    matched : pandas.DataFrame
        Columns ``controller_s``, ``c3d_s``, ``residual_s`` of the matched pairs.
    runner_up_offset_s : float
        The best competing offset (NaN if none), s.
    runner_up_rms_s : float
        Its residual RMS, s (NaN if none).
    """

    offset_s: float
    residual_rms_s: float
    residual_max_s: float
    n_matched: int
    n_controller: int
    n_c3d: int
    method: str
    matched: pd.DataFrame
    runner_up_offset_s: float = float("nan")
    runner_up_rms_s: float = float("nan")

    def to_c3d_time(self, controller_time_s):
        """Convert controller times to the C3D clock, s."""
        return np.asarray(controller_time_s, dtype=float) - self.offset_s

    def to_controller_time(self, c3d_time_s):
        """Convert C3D times to the controller clock, s."""
        return np.asarray(c3d_time_s, dtype=float) + self.offset_s


def _match(controller, c3d, offset, tolerance):
    """Match events one to one (mutual nearest neighbours within tolerance)."""
    shifted = controller - offset
    right = np.clip(np.searchsorted(c3d, shifted), 1, c3d.size - 1) if c3d.size > 1 else None
    if c3d.size == 1:
        nearest = np.zeros(shifted.size, dtype=int)
    else:
        left = right - 1
        nearest = np.where(np.abs(c3d[left] - shifted) <= np.abs(c3d[right] - shifted),
                           left, right)
    distance = np.abs(c3d[nearest] - shifted)
    keep = distance <= tolerance
    # one to one: for each c3d event keep only the closest controller event
    order = np.lexsort((distance, nearest))
    first = np.ones(order.size, dtype=bool)
    first[1:] = nearest[order][1:] != nearest[order][:-1]
    unique = np.zeros(shifted.size, dtype=bool)
    unique[order[first]] = True
    keep &= unique
    return np.flatnonzero(keep), nearest[keep]


def _refine(controller, c3d, offset, tolerance):
    for _ in range(_REFINE_PASSES):
        i, j = _match(controller, c3d, offset, tolerance)
        if i.size == 0:
            return offset, i, j
        new = float(np.median(controller[i] - c3d[j]))
        if new == offset:
            break
        offset = new
    i, j = _match(controller, c3d, offset, tolerance)
    return offset, i, j


def _as_events(values, what):
    values = np.sort(np.asarray(values, dtype=float).ravel())
    if not np.isfinite(values).all():
        raise GaitDataError(f"{what}: event times contain NaN or infinite values.")
    return values


def estimate_clock_offset(
    controller_events_s,
    c3d_events_s,
    *,
    max_offset_s: float | None = None,
    match_tolerance_s: float = 0.06,
    min_matched: int = 3,
    max_residual_rms_s: float = 0.03,
    method: str = "events",
    source: str = "trial",
) -> ClockAlignment:
    """Estimate the controller - C3D clock offset from two trains of the same events.

    Parameters
    ----------
    controller_events_s : array_like, shape (n,)
        Event times on the controller clock, s (e.g. heel-sensor rising edges).
    c3d_events_s : array_like, shape (m,)
        The same kind of event on the C3D / treadmill clock, s (e.g. load onsets of the
        belt under the prosthetic foot).  Either train may hold events the other lacks.
    max_offset_s : float, optional
        Search only offsets with ``|offset| <= max_offset_s``, s.  Default: all.
    match_tolerance_s : float, optional
        Two events match when they are at most this far apart after shifting, s.
    min_matched : int, optional
        Fewest matched events accepted.
    max_residual_rms_s : float, optional
        Largest accepted RMS of the matched residuals, s.
    method : str, optional
        Label stored in the result.
    source : str, optional
        Trial name for messages.

    Returns
    -------
    ClockAlignment
        ``offset_s`` = controller time - C3D time, with the residual RMS and maximum and
        the matched pairs.

    Raises
    ------
    GaitDataError
        Fewer than ``min_matched`` events match at every offset, or the residual RMS
        exceeds ``max_residual_rms_s``; the message says which and suggests a sync channel
        or ``measurements.time_offset_s``.

    Warns
    -----
    GaitDataWarning
        Another offset explains the events almost as well (periodic events with little
        stride-to-stride variation): the chosen offset may be off by whole steps.

    Notes
    -----
    The vote counts, for every candidate offset, the pairs of events whose difference lies
    within ``match_tolerance_s`` of it.  The best candidates are refined; the one with
    the smallest residual RMS among those matching at least 90 % as many events as the
    best is kept.  Stride-to-stride variability of walking is what tells the true offset
    from one shifted by whole strides.
    """
    controller = _as_events(controller_events_s, f"{source} (controller)")
    c3d = _as_events(c3d_events_s, f"{source} (C3D)")
    if controller.size < min_matched or c3d.size < min_matched:
        raise GaitDataError(
            f"{source}: cannot align the clocks: {controller.size} controller and {c3d.size} "
            f"C3D events, need at least {min_matched} of each. Give "
            "measurements.time_offset_s or a sync_channel in subject.yaml."
        )
    width = 2.0 * match_tolerance_s
    candidates = _candidate_offsets(controller, c3d, max_offset_s=max_offset_s, width_s=width,
                                    min_matched=min_matched, source=source)
    results = []
    for start in candidates:
        offset, i, j = _refine(controller, c3d, start, match_tolerance_s)
        if i.size == 0:
            continue
        residual = controller[i] - c3d[j] - offset
        results.append((offset, i, j, float(np.sqrt(np.mean(residual ** 2)))))
    best, rivals = _best_offset(results, width_s=width, min_matched=min_matched, n_controller=controller.size,
                                n_c3d=c3d.size, match_tolerance_s=match_tolerance_s, source=source)
    offset, i, j, rms = best
    residual = controller[i] - c3d[j] - offset
    if rms > max_residual_rms_s:
        raise GaitDataError(
            f"{source}: the clock offset {offset:.4f} s leaves matched events {rms * 1e3:.3g} ms "
            f"apart (RMS over {i.size} events; accepted up to {max_residual_rms_s * 1e3:g} ms). "
            "The events do not line up; check the event detection or give "
            "measurements.time_offset_s or a sync_channel."
        )
    runner_offset = rivals[0][0] if rivals else float("nan")
    runner_rms = rivals[0][3] if rivals else float("nan")
    if rivals and runner_rms < 1.5 * rms + 1e-3:
        warnings.warn(
            f"{source}: the clock offset is ambiguous: {offset:.4f} s (residual RMS "
            f"{rms * 1e3:.3g} ms) and {runner_offset:.4f} s ({runner_rms * 1e3:.3g} ms) fit "
            "almost equally well. Kept the first; a sync channel or "
            "measurements.time_offset_s would settle it.",
            GaitDataWarning, stacklevel=2,
        )
    matched = pd.DataFrame({"controller_s": controller[i], "c3d_s": c3d[j],
                            "residual_s": residual})
    return ClockAlignment(
        offset_s=float(offset), residual_rms_s=rms,
        residual_max_s=float(np.max(np.abs(residual))), n_matched=int(i.size),
        n_controller=int(controller.size), n_c3d=int(c3d.size), method=method,
        matched=matched, runner_up_offset_s=float(runner_offset),
        runner_up_rms_s=float(runner_rms),
    )


def _candidate_offsets(controller, c3d, *, max_offset_s, width_s, min_matched, source) -> list[float]:
    """Offsets at the distinct peaks of the vote over all pairwise event differences, s.

    Every peak with at least half the best count is a candidate: a controller log longer
    than the C3D matches equally many events at offsets shifted by whole strides, and the
    residuals decide between them.
    """
    differences = np.sort(np.subtract.outer(controller, c3d).ravel())
    if max_offset_s is not None:
        differences = differences[np.abs(differences) <= max_offset_s]
    if differences.size == 0:
        raise GaitDataError(f"{source}: no pair of events lies within max_offset_s = "
                            f"{max_offset_s:g} s; widen it or check the clocks.")
    votes = np.searchsorted(differences, differences + width_s, side="right") - np.arange(differences.size)
    enough = max(min_matched, 0.5 * votes.max())
    suppressed = np.zeros(differences.size, dtype=bool)
    candidates = []
    for k in np.argsort(-votes, kind="stable"):
        if votes[k] < enough or len(candidates) == _MAX_CANDIDATES:
            break
        if suppressed[k]:
            continue
        centre = float(np.median(differences[k: k + votes[k]]))
        candidates.append(centre)
        low, high = np.searchsorted(differences, [centre - width_s, centre + width_s])
        suppressed[low:high] = True
    return candidates


def _best_offset(results, *, width_s, min_matched, n_controller, n_c3d, match_tolerance_s, source):
    """The refined candidate with the smallest residual RMS among those matching ≥ 90 % of the most events.

    Returns the best ``(offset, i, j, rms)`` and its distinct rivals (refinement can bring two
    candidates to the same offset), best first.
    """
    most = max((r[1].size for r in results), default=0)
    if most < min_matched:
        raise GaitDataError(
            f"{source}: cannot align the clocks: at best {most} of {n_controller} controller "
            f"events match one of {n_c3d} C3D events within ±{match_tolerance_s:g} s "
            f"(need {min_matched}). Check that both hold the same events (heel strikes of the "
            "prosthetic foot), or give measurements.time_offset_s or a sync_channel."
        )
    eligible = sorted((r for r in results if r[1].size >= 0.9 * most), key=lambda r: r[3])
    best = eligible[0]
    return best, [r for r in eligible[1:] if abs(r[0] - best[0]) > width_s]


def sync_rising_edges(time_s, sync, *, threshold=None, interpolate: bool = True):
    """Return the rising-edge times of a pulse channel.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Sample times, s.
    sync : array_like, shape (n,)
        Pulse channel, any unit (V, 0/1).
    threshold : float, optional
        Level of the edge, in the unit of ``sync``.  Default: halfway between the 1st and
        99th percentiles.
    interpolate : bool, optional
        True: the crossing time, linearly interpolated between the samples either side
        (for analog pulses).  False: the time of the first sample above ``threshold``
        (for logged 0/1 flags, whose edge is the sample that sets them).

    Returns
    -------
    ndarray, shape (k,)
        Times where ``sync`` crosses ``threshold`` upwards, s.
    """
    time_s = np.asarray(time_s, dtype=float)
    sync = np.asarray(sync, dtype=float)
    if threshold is None:
        low, high = np.nanpercentile(sync, [1, 99])
        threshold = 0.5 * (low + high)
    above = sync > threshold
    k = np.flatnonzero(~above[:-1] & above[1:])
    if not interpolate:
        return time_s[k + 1]
    fraction = (threshold - sync[k]) / (sync[k + 1] - sync[k])
    return time_s[k] + fraction * (time_s[k + 1] - time_s[k])


def offset_from_sync(controller_edges_s, c3d_time_s, c3d_sync, *,
                     match_tolerance_s: float = 0.02, max_residual_rms_s: float = 0.005,
                     source: str = "trial") -> ClockAlignment:
    """Estimate the clock offset from a sync pulse recorded in the C3D.

    Parameters
    ----------
    controller_edges_s : array_like, shape (n,)
        Controller-clock times of the instants the pulse marks, s: the rising edges of a
        logged sync column (:func:`sync_rising_edges` with ``interpolate=False``), or the
        controller's heel-strike detections when the controller emits a pulse at each
        (:func:`gaitstats.signals.events.controller_events`).
    c3d_time_s, c3d_sync : array_like, shape (m,)
        C3D analog clock, s, and the pulse channel (``measurements.sync_channel``), V.
    match_tolerance_s : float, optional
        Edges match when this close after shifting, s.
    max_residual_rms_s : float, optional
        Largest accepted RMS of the matched edge residuals, s.
    source : str, optional
        Trial name for messages.

    Returns
    -------
    ClockAlignment
        ``method == "sync"``; one matched edge is enough.

    Raises
    ------
    GaitDataError
        No rising edge on one of the clocks, or edges that do not line up.
    """
    controller = np.asarray(controller_edges_s, dtype=float)
    c3d = sync_rising_edges(c3d_time_s, c3d_sync)
    for name, edges in (("controller", controller), ("C3D", c3d)):
        if edges.size == 0:
            raise GaitDataError(f"{source}: the {name} sync pulse has no rising edge; "
                                "expected at least one pulse. Check the sync_channel name.")
    return estimate_clock_offset(controller, c3d, match_tolerance_s=match_tolerance_s,
                                 min_matched=1, max_residual_rms_s=max_residual_rms_s,
                                 method="sync", source=source)


@dataclass(frozen=True)
class SignalAlignment:
    """A clock offset refined by matching one signal recorded on both clocks.

    Attributes
    ----------
    offset_s : float
        Controller time minus capture (C3D) time for the same instant, s.
    initial_offset_s : float
        The offset the search started from (e.g. the heel-strike fit), s.
    residual_rms : float
        RMS of ``capture - (bias + scale * controller)`` at ``offset_s``, in the unit of
        the signals (rad for joint angles).
    r_squared : float
        Fraction of the capture signal's variance the fit explains.
    scale, bias : float
        The fitted ``capture ~ bias + scale * controller`` (``scale`` is 1 when the scale
        is not fitted).  ``bias`` absorbs marker placement.
    n_samples : int
        Capture samples used (finite in both signals and overlapping at every offset tried).
    method : str
        Label, ``"joint angle"`` by default.
    search_s, step_s : float
        Half-width of the searched window and the grid step, s.
    cost : pandas.DataFrame
        ``offset_s`` and ``residual_rms`` on the search grid.
    """

    offset_s: float
    initial_offset_s: float
    residual_rms: float
    r_squared: float
    scale: float
    bias: float
    n_samples: int
    method: str
    search_s: float
    step_s: float
    cost: pd.DataFrame = field(repr=False)

    @property
    def shift_s(self) -> float:
        """``offset_s - initial_offset_s``, s."""
        return self.offset_s - self.initial_offset_s

    def to_c3d_time(self, controller_time_s):
        """Convert controller times to the capture clock, s."""
        return np.asarray(controller_time_s, dtype=float) - self.offset_s

    def to_controller_time(self, c3d_time_s):
        """Convert capture times to the controller clock, s."""
        return np.asarray(c3d_time_s, dtype=float) + self.offset_s


def _series(time_s, signal, what, source):
    time_s = np.asarray(time_s, dtype=float).ravel()
    signal = np.asarray(signal, dtype=float).ravel()
    if time_s.shape != signal.shape:
        raise GaitDataError(f"{source}: {what} time ({time_s.size}) and signal ({signal.size}) differ in length.")
    if time_s.size < 2 or not np.isfinite(time_s).all() or not np.all(np.diff(time_s) > 0):
        raise GaitDataError(f"{source}: {what} time must be finite and strictly increasing, with at least "
                            "2 samples.")
    return time_s, signal


def _affine_fit(x, y, fit_scale):
    """Least-squares ``y ~ bias + scale * x``; returns bias, scale, residual."""
    if fit_scale:
        xc = x - x.mean()
        sxx = float(xc @ xc)
        scale = float(xc @ (y - y.mean())) / sxx if sxx > 0 else 0.0
    else:
        scale = 1.0
    bias = float(np.mean(y - scale * x))
    return bias, scale, y - bias - scale * x


def _offset_grid(tc, tp, *, initial_offset_s, search_s, step_s, source):
    """The candidate offsets (±search_s around the initial one) and their step, s."""
    if not search_s > 0:
        raise GaitDataError(f"{source}: search_s must be positive; got {search_s}.")
    if step_s is None:
        step_s = 0.25 * min(float(np.median(np.diff(tc))), float(np.median(np.diff(tp))))
    if not step_s > 0 or search_s / step_s < 2:
        raise GaitDataError(f"{source}: step_s = {step_s} s leaves fewer than 5 offsets in the "
                            f"±{search_s} s window; use a smaller step.")
    half = int(np.ceil(search_s / step_s - 1e-9))
    return float(initial_offset_s) + step_s * np.arange(-half, half + 1), step_s


def _shifted_samples(tc, xc, tp, yp, grid, *, min_samples, method, window, source):
    """The controller signal at every capture sample for every offset, shape (n_offsets, n), and the capture samples.

    Only capture samples that are finite in both signals and inside the log at every offset are kept.
    """
    inside = np.isfinite(yp) & (tp + grid[0] >= tc[0]) & (tp + grid[-1] <= tc[-1])
    t_used = tp[inside]
    X = np.interp(t_used[None, :] + grid[:, None], tc, xc)   # NaN in the controller signal spreads
    finite = np.isfinite(X).all(axis=0)
    X, y, t_used = X[:, finite], yp[inside][finite], t_used[finite]
    if y.size < min_samples:
        raise GaitDataError(
            f"{source}: cannot refine the clock offset by the {method}: only {int(y.size)} capture samples are "
            f"finite in both signals and inside the controller log at every offset of {window} "
            f"(need {min_samples}; {int(np.isfinite(yp).sum())} of {yp.size} capture samples are finite). "
            "Check the markers and that the log covers the capture."
        )
    return X, y, t_used


def _mean_square_misfit(X, y0, *, fit_scale):
    """Mean-square residual at each offset: of the best affine fit (``fit_scale``) or of the mean-removed difference."""
    n = y0.size
    var_y = float(y0 @ y0) / n
    Xc = X - X.mean(axis=1, keepdims=True)
    if fit_scale:
        sxx = np.einsum("ij,ij->i", Xc, Xc) / n
        sxy = Xc @ y0 / n
        cost = np.where(sxx > 0, var_y - sxy ** 2 / np.where(sxx > 0, sxx, 1.0), var_y)
    else:
        diff = y0[None, :] - Xc
        cost = np.einsum("ij,ij->i", diff, diff) / n
    return np.maximum(cost, 0.0)


def _cost_minimum_s(cost, grid, step_s, *, initial_offset_s, search_s, min_contrast, method, window, source):
    """The offset of the cost minimum, refined by a parabola through it and its neighbours, s.

    Refused when the minimum lies at the window edge or the cost does not rise ``min_contrast``-fold towards it.
    """
    k = int(np.argmin(cost))
    if k in (0, grid.size - 1):
        raise GaitDataError(
            f"{source}: no clear minimum of the {method} fit inside {window} (±{search_s * 1e3:g} ms around "
            f"the initial offset {initial_offset_s:.4f} s): the best fit is at the edge, {grid[k]:.4f} s. "
            "The initial offset is more than search_s off, or the signals are not the same motion."
        )
    edge = min(cost[0], cost[-1])
    if edge < min_contrast * cost[k]:
        raise GaitDataError(
            f"{source}: no clear minimum of the {method} fit inside {window}: the residual RMS is "
            f"{np.sqrt(cost[k]):.3g} at best and {np.sqrt(edge):.3g} at the window edge (the mean square must "
            f"rise {min_contrast:g}-fold). The signals are too noisy or do not match."
        )
    below, centre, above = cost[k - 1], cost[k], cost[k + 1]
    curvature = below - 2.0 * centre + above
    delta = 0.5 * (below - above) / curvature if curvature > 0 else 0.0
    return float(grid[k] + np.clip(delta, -0.5, 0.5) * step_s)


def refine_offset_by_signal(
    controller_time_s,
    controller_signal,
    capture_time_s,
    capture_signal,
    *,
    initial_offset_s: float,
    search_s: float = 0.02,
    step_s: float | None = None,
    fit_scale: bool = True,
    scale_range: tuple[float, float] = (0.5, 2.0),
    min_samples: int = 100,
    min_r_squared: float = 0.5,
    min_contrast: float = 1.05,
    method: str = "joint angle",
    source: str = "trial",
) -> SignalAlignment:
    """Refine a clock offset by least-squares matching of one signal seen by both clocks.

    For each candidate offset ``o`` within ``initial_offset_s +- search_s`` the controller
    signal is linearly interpolated at ``capture_time_s + o`` (its own clock) and the
    capture signal is fitted as ``bias + scale * controller`` by least squares; the cost is
    the residual mean square.  The constant ``bias`` (marker placement) and the ``scale``
    (near 1: marker-based versus encoder angle) do not move the minimum.  The grid minimum
    is refined to a fraction of a step by a parabola through it and its two neighbours.

    Parameters
    ----------
    controller_time_s, controller_signal : array_like, shape (n,)
        Controller clock, s (strictly increasing), and the signal (e.g. the logged ankle
        angle, rad).  NaN samples are skipped.
    capture_time_s, capture_signal : array_like, shape (m,)
        Capture clock, s, and the same signal measured there (e.g.
        :func:`gaitstats.signals.kinematics.ankle_angle_from_c3d`), same unit.  NaN (marker gaps)
        are skipped.
    initial_offset_s : float
        Starting offset, controller time minus capture time, s.
    search_s : float, optional
        Half-width of the searched window, s.
    step_s : float, optional
        Grid step, s.  Default: a quarter of the shorter median sample interval.
    fit_scale : bool, optional
        Fit ``scale`` (True) or fix it at 1 (False, only a constant difference).
    scale_range : (float, float), optional
        Accepted fitted scale; outside it (e.g. negative: opposite sign conventions) the
        signals are taken not to match.
    min_samples : int, optional
        Fewest capture samples that must overlap the controller signal at every offset.
    min_r_squared : float, optional
        Smallest accepted fraction of explained variance at the best offset.
    min_contrast : float, optional
        The cost at both ends of the window must be at least this multiple of the minimum.
    method : str, optional
        Label stored in the result.
    source : str, optional
        Trial name for messages.

    Returns
    -------
    SignalAlignment
        ``offset_s`` (controller time - capture time), the residual RMS in the unit of the
        signals, the fitted scale and bias, the samples used and the cost on the grid.

    Raises
    ------
    GaitDataError
        Too few overlapping samples; the minimum lies at an edge of the window or barely
        stands out (no clear minimum); the fit explains less than ``min_r_squared`` of the
        capture signal or needs a scale outside ``scale_range``.  Each message says what
        was found.
    """
    tc, xc = _series(controller_time_s, controller_signal, "controller", source)
    tp, yp = _series(capture_time_s, capture_signal, "capture", source)
    grid, step_s = _offset_grid(tc, tp, initial_offset_s=initial_offset_s, search_s=search_s, step_s=step_s,
                                source=source)
    window = f"{grid[0]:.4f} .. {grid[-1]:.4f} s"
    X, y, t_used = _shifted_samples(tc, xc, tp, yp, grid, min_samples=min_samples, method=method, window=window,
                                    source=source)
    n = int(y.size)
    y0 = y - y.mean()
    var_y = float(y0 @ y0) / n
    if not var_y > 0:
        raise GaitDataError(f"{source}: the capture {method} is constant; nothing to match.")
    cost = _mean_square_misfit(X, y0, fit_scale=fit_scale)
    table = pd.DataFrame({"offset_s": grid, "residual_rms": np.sqrt(cost)})
    offset = _cost_minimum_s(cost, grid, step_s, initial_offset_s=initial_offset_s, search_s=search_s,
                             min_contrast=min_contrast, method=method, window=window, source=source)
    x = np.interp(t_used + offset, tc, xc)
    bias, scale, residual = _affine_fit(x, y, fit_scale)
    rms = float(np.sqrt(np.mean(residual ** 2)))
    r_squared = float(1.0 - np.mean(residual ** 2) / var_y)
    if fit_scale and not scale_range[0] <= scale <= scale_range[1]:
        raise GaitDataError(
            f"{source}: the {method} on the two clocks do not match: the best fit needs capture = "
            f"{bias:.3g} + {scale:.3g} x controller (accepted scale {scale_range[0]:g} .. {scale_range[1]:g}). "
            "Opposite sign conventions, wrong side or wrong unit?"
        )
    if r_squared < min_r_squared:
        raise GaitDataError(
            f"{source}: the {method} on the two clocks do not match: at the best offset {offset:.4f} s the "
            f"fit explains {r_squared:.1%} of the capture signal's variance (need {min_r_squared:.0%}); "
            f"residual RMS {rms:.3g}."
        )
    return SignalAlignment(
        offset_s=offset, initial_offset_s=float(initial_offset_s), residual_rms=rms, r_squared=r_squared,
        scale=float(scale), bias=float(bias), n_samples=n, method=method, search_s=float(search_s),
        step_s=float(step_s), cost=table,
    )
