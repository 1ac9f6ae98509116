"""Clock offset between the prosthesis controller log and the C3D / treadmill recording.

The two systems run on their own clocks.  The offset follows the raw-data format
(``measurements.time_offset_s``, docs/raw-data.md §2): **controller time minus C3D time for
the same instant**, so ``t_c3d = t_controller - offset_s``.

Two ways to estimate it:

* :func:`offset_from_sync` -- a sync pulse in the C3D marking controller instants: its rising
  edges are matched with those instants on the controller clock (one pulse is enough);
* :func:`estimate_clock_offset` -- matched gait events, typically the controller's
  heel-sensor rising edges against the load onsets of the belt under the prosthetic foot.

Both search all offsets (a vote over every pairwise difference of the two event trains,
i.e. a cross-correlation of the trains with a box kernel of width twice the match
tolerance), refine the best candidates by matching events one to one and taking the
median of the matched differences, and report the residuals.  A constant delay between
the two event definitions (the heel sensor triggers a little after the belt reads 20 N)
becomes part of the offset; clock drift is not modelled, it shows up in the residuals.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = ["ClockAlignment", "estimate_clock_offset", "offset_from_sync", "sync_rising_edges"]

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
    differences = np.sort(np.subtract.outer(controller, c3d).ravel())
    if max_offset_s is not None:
        differences = differences[np.abs(differences) <= max_offset_s]
    if differences.size == 0:
        raise GaitDataError(f"{source}: no pair of events lies within max_offset_s = "
                            f"{max_offset_s:g} s; widen it or check the clocks.")
    width = 2.0 * match_tolerance_s
    votes = np.searchsorted(differences, differences + width, side="right") - np.arange(
        differences.size)
    # every distinct peak of the vote with at least half the best count is a candidate
    # (a controller log longer than the C3D matches equally many events at offsets
    # shifted by whole strides; the residuals decide between them)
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
        low, high = np.searchsorted(differences, [centre - width, centre + width])
        suppressed[low:high] = True
    results = []
    for start in candidates:
        offset, i, j = _refine(controller, c3d, start, match_tolerance_s)
        if i.size == 0:
            continue
        residual = controller[i] - c3d[j] - offset
        results.append((offset, i, j, float(np.sqrt(np.mean(residual ** 2)))))
    most = max((r[1].size for r in results), default=0)
    if most < min_matched:
        raise GaitDataError(
            f"{source}: cannot align the clocks: at best {most} of {controller.size} controller "
            f"events match one of {c3d.size} C3D events within ±{match_tolerance_s:g} s "
            f"(need {min_matched}). Check that both hold the same events (heel strikes of the "
            "prosthetic foot), or give measurements.time_offset_s or a sync_channel."
        )
    eligible = sorted((r for r in results if r[1].size >= 0.9 * most), key=lambda r: r[3])
    # distinct competitors only (refinement can bring two candidates to the same offset)
    best = eligible[0]
    rivals = [r for r in eligible[1:] if abs(r[0] - best[0]) > width]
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
        (:func:`gaitstats.events.controller_events`).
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
