"""Gait events: heel strikes and toe-offs from the heel sensor and from belt loads.

Definitions
-----------
Toe-off
    The first sample at which the belt's vertical GRF falls below
    ``toe_off_fraction_of_body_weight`` of body weight (thesis §2.1: 10 %, config
    ``events.toe_off_fraction_of_body_weight``).
Heel strike (belt)
    The start of a contact: the first sample of the rise that crosses the contact
    threshold at which the vertical GRF exceeds ``heel_strike_threshold_N`` (a low
    load-onset level, 20 N by default), so heel strike is not delayed by the 10 % BW
    threshold.
Heel strike (controller)
    A rising edge of the controller's heel sensor (``heel_contact``), debounced.
Contacts
    Loaded intervals shorter than ``min_contact_s`` and unloaded gaps shorter than
    ``min_swing_s`` (config ``events.min_contact_s`` / ``min_swing_s``) are chatter and are
    removed (gaps are bridged first, then short contacts dropped), except that a contact
    cut by the end of the recording is kept when it lasts 0.05 s.  A contact already in
    progress at the first sample has no heel strike, one still in progress at the last
    sample has no toe-off.

Which belt carries the prosthetic foot is found by :func:`identify_prosthetic_belt`: the
belt whose load onsets line up with the controller's heel strikes at a single clock
offset with the smallest residual.  The events stored in a capture file itself (placed or
checked in Nexus) are read by :mod:`gaitstats.signals.file_events`.

Event tables are tidy: one row per event, columns ``belt`` (``"belt1"``, ``"belt2"`` or
``"controller"``), ``kind`` (``"heel_strike"`` or ``"toe_off"``), ``time_s`` and
``sample`` (0-based index into the signal the event came from), sorted by time.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from gaitstats.conventions import STANDARD_GRAVITY_M_S2
from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.signals.alignment import ClockAlignment, estimate_clock_offset
from gaitstats.signals.contacts import detect_contacts

__all__ = [
    "EVENT_COLUMNS",
    "BeltIdentification",
    "belt_events",
    "contact_intervals",
    "controller_events",
    "controller_toe_offs",
    "estimate_body_weight_N",
    "identify_prosthetic_belt",
    "phase_reset_times_s",
    "belt_contacts_s",
    "belt_event_tables",
    "belt_heel_strikes_s",
    "stance_intervals",
    "STANDARD_GRAVITY_M_S2",
]

#: Columns of every event table, in order.
EVENT_COLUMNS = ("belt", "kind", "time_s", "sample")
#: A contact cut by the end of the recording is kept (for its heel strike) when it lasts
#: at least this long, s, even if shorter than ``min_contact_s``.
_MIN_EDGE_CONTACT_S = 0.05


def _empty_events() -> pd.DataFrame:
    return pd.DataFrame({"belt": pd.Series(dtype=object), "kind": pd.Series(dtype=object),
                         "time_s": pd.Series(dtype=float), "sample": pd.Series(dtype=np.int64)})


def contact_intervals(fz_N, *, sampling_rate_hz: float, threshold_N: float,
                      hysteresis_N: float = 0.0, min_contact_s: float = 0.20,
                      min_swing_s: float = 0.10) -> np.ndarray:
    """Return the loaded intervals of a vertical force (via :mod:`gaitstats.signals.contacts`).

    Parameters
    ----------
    fz_N : array_like, shape (n,)
        Vertical force, positive up (loaded > 0), offset removed, N.
    sampling_rate_hz : float
        Sampling rate, Hz.
    threshold_N : float
        A contact ends at the first sample below this force, N.
    hysteresis_N : float, optional
        A contact starts only at or above ``threshold_N + hysteresis_N``, N.
    min_contact_s, min_swing_s : float, optional
        Shortest accepted contact and swing, s (see the module docstring).

    Returns
    -------
    ndarray of int, shape (k, 2)
        ``[start, stop)`` sample indices: ``start`` is the first loaded sample, ``stop``
        the first sample below ``threshold_N`` after it (== n if still loaded at the end).
    """
    contacts = detect_contacts(fz_N, sampling_rate_hz=sampling_rate_hz,
                               threshold_N=threshold_N + hysteresis_N, hysteresis_N=hysteresis_N,
                               min_contact_s=0.0, min_swing_s=min_swing_s)
    keep = [(c.on_index, c.off_index) for c in contacts
            if c.duration_s(sampling_rate_hz=sampling_rate_hz) >= min_contact_s
            or (c.ends_at_edge and not c.starts_at_edge
                and c.duration_s(sampling_rate_hz=sampling_rate_hz) >= _MIN_EDGE_CONTACT_S)]
    return np.array(keep, dtype=np.int64).reshape(-1, 2)


def _table(belt: str, kinds, samples, time_s) -> pd.DataFrame:
    samples = np.asarray(samples, dtype=np.int64)
    if samples.size == 0:
        return _empty_events()
    table = pd.DataFrame({"belt": belt, "kind": list(kinds),
                          "time_s": np.asarray(time_s, dtype=float)[samples], "sample": samples})
    return table.sort_values(["time_s", "kind"], kind="stable").reset_index(drop=True)


def _sampling_rate(time_s: np.ndarray, what: str) -> float:
    if time_s.size < 2:
        raise GaitDataError(f"{what}: {time_s.size} samples; at least 2 are needed.")
    step = np.diff(time_s)
    if not (step > 0).all():
        raise GaitDataError(f"{what}: time_s must increase strictly.")
    return 1.0 / float(np.median(step))


def controller_events(time_s, heel_contact, *, debounce_s: float = 0.05,
                      source: str = "controller log") -> pd.DataFrame:
    """Return heel strikes from the controller's heel sensor.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Controller clock, s.
    heel_contact : array_like, shape (n,)
        Heel sensor, 1 = loaded, 0 = unloaded.
    debounce_s : float, optional
        Loaded blips and unloaded gaps shorter than this are ignored, s.
    source : str, optional
        Name for messages.

    Returns
    -------
    pandas.DataFrame
        Event table (``belt == "controller"``, ``kind == "heel_strike"``): the first
        loaded sample of each debounced contact that starts after the first sample.
    """
    time_s = np.asarray(time_s, dtype=float)
    rate = _sampling_rate(time_s, source)
    intervals = contact_intervals(np.asarray(heel_contact, dtype=float), sampling_rate_hz=rate,
                                  threshold_N=0.5, min_contact_s=debounce_s,
                                  min_swing_s=debounce_s)
    starts = intervals[intervals[:, 0] > 0, 0]
    return _table("controller", ["heel_strike"] * starts.size, starts, time_s)


def belt_events(
    time_s,
    fz_N,
    *,
    body_weight_N: float,
    toe_off_fraction_of_body_weight: float = 0.10,
    heel_strike_threshold_N: float = 20.0,
    hysteresis_N: float = 0.0,
    min_contact_s: float = 0.20,
    min_swing_s: float = 0.10,
    belt: str = "belt1",
) -> pd.DataFrame:
    """Return the heel strikes and toe-offs on one belt from its vertical force.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Sample times, s (uniform step).
    fz_N : array_like, shape (n,)
        Vertical GRF of the belt, positive up, offset removed (and usually low-pass
        filtered, config ``filter.grf``), N.
    body_weight_N : float
        Body weight, N (``mass_kg`` × g, or :func:`estimate_body_weight_N`).
    toe_off_fraction_of_body_weight : float, optional
        Toe-off threshold as a fraction of body weight (thesis §2.1: 0.10).
    heel_strike_threshold_N : float, optional
        Load-onset level that dates the heel strike, N.  Must not exceed the toe-off
        threshold.
    hysteresis_N : float, optional
        A contact starts only above the toe-off threshold plus this, N.
    min_contact_s, min_swing_s : float, optional
        Shortest accepted contact and swing, s.
    belt : str, optional
        Belt name stored in the table.

    Returns
    -------
    pandas.DataFrame
        Event table (see the module docstring).

    Raises
    ------
    GaitDataError
        Non-positive body weight, a heel-strike threshold above the toe-off threshold, or
        NaN in the force.
    """
    time_s = np.asarray(time_s, dtype=float)
    fz = np.asarray(fz_N, dtype=float)
    if fz.shape != time_s.shape:
        raise GaitDataError(f"{belt}: force has shape {fz.shape}, time {time_s.shape}; "
                            "expected the same length.")
    if not np.isfinite(fz).all():
        raise GaitDataError(f"{belt}: the vertical force has NaN values; fill or trim first.")
    if not body_weight_N > 0:
        raise GaitDataError(f"{belt}: body weight must be positive; got {body_weight_N} N.")
    threshold = toe_off_fraction_of_body_weight * body_weight_N
    if heel_strike_threshold_N > threshold:
        raise GaitDataError(
            f"{belt}: heel_strike_threshold_N = {heel_strike_threshold_N:g} N is above the "
            f"toe-off threshold {threshold:.4g} N ({toe_off_fraction_of_body_weight:g} of "
            f"{body_weight_N:.4g} N); expected a low load-onset level."
        )
    rate = _sampling_rate(time_s, belt)
    intervals = contact_intervals(fz, sampling_rate_hz=rate, threshold_N=threshold,
                                  hysteresis_N=hysteresis_N, min_contact_s=min_contact_s,
                                  min_swing_s=min_swing_s)
    strikes, offs = [], []
    previous_stop = 0
    for start, stop in intervals:
        if start > 0:
            # walk back over the rise to the first sample above the onset level
            rise = fz[previous_stop:start][::-1]
            below = np.flatnonzero(rise <= heel_strike_threshold_N)
            if below.size:
                strikes.append(int(start - below[0]))
            elif previous_stop > 0:  # never below the onset level in swing: use the crossing
                strikes.append(int(start))
            # else: loaded since the first sample, the onset was not recorded
        if stop < fz.size:
            offs.append(int(stop))
        previous_stop = stop
    samples = np.array(strikes + offs, dtype=np.int64)
    kinds = ["heel_strike"] * len(strikes) + ["toe_off"] * len(offs)
    return _table(belt, kinds, samples, time_s)


def estimate_body_weight_N(time_s, vertical_forces_N) -> float:
    """Estimate body weight as the mean total vertical force.

    Over whole strides the mean vertical GRF equals body weight (no net vertical
    acceleration); over a trial of many strides the partial strides at the ends add an
    error of about one stride / trial duration of the force variation.  Prefer
    ``mass_kg`` × g from ``subject.yaml`` when it is known.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Sample times, s.
    vertical_forces_N : sequence of array_like, each shape (n,)
        Vertical force of every belt / plate under the subject, offset removed, N.

    Returns
    -------
    float
        Estimated body weight, N.
    """
    total = np.sum([np.asarray(f, dtype=float) for f in vertical_forces_N], axis=0)
    if total.shape != np.shape(time_s):
        raise GaitDataError("estimate_body_weight_N: forces and time differ in length.")
    return float(np.mean(total))


def belt_event_tables(grf, *, body_weight_N: float, cutoff_hz: float, order: int, **options) -> dict:
    """Heel strikes and toe-offs detected on every belt (or plate) of a GRF recording.

    Each belt's vertical force is low-pass filtered with a zero-lag Butterworth
    (config ``filter.grf``) and passed to :func:`belt_events`.

    Parameters
    ----------
    grf : TreadmillGRF
        Belts with ``vertical_N`` on a common ``time_s``, sampled at ``rate_hz_measured``.
    body_weight_N : float
        Body weight, N.
    cutoff_hz, order : float, int
        Low-pass cut-off, Hz, and filter order.
    **options
        Passed to :func:`belt_events` (thresholds, minimum durations).

    Returns
    -------
    dict of str to DataFrame
        Each belt's event table (:func:`belt_events`), on the GRF clock.
    """
    from gaitstats.signals.filtering import butterworth_lowpass

    tables = {}
    for belt in grf.belts:
        fz_N = butterworth_lowpass(belt.vertical_N, sampling_rate_hz=grf.rate_hz_measured,
                                   cutoff_hz=cutoff_hz, order=order)
        tables[belt.name] = belt_events(grf.time_s, fz_N, body_weight_N=body_weight_N, belt=belt.name, **options)
    return tables


def belt_heel_strikes_s(grf, **settings) -> dict:
    """Heel-strike times of every belt, s (:func:`belt_event_tables`, same settings)."""
    return {belt: table.loc[table["kind"] == "heel_strike", "time_s"].to_numpy()
            for belt, table in belt_event_tables(grf, **settings).items()}


def stance_intervals(heel_strikes_s, toe_offs_s) -> list[tuple[float, float]]:
    """One foot's stances: each heel strike to the next toe-off before the next heel strike, s.

    A toe-off before the first heel strike closes a stance that began before the recording
    (start NaN); a heel strike without a later toe-off opens none.

    Examples
    --------
    >>> stance_intervals([1.0, 2.0, 3.0], [0.6, 1.6, 2.6])
    [(nan, 0.6), (1.0, 1.6), (2.0, 2.6)]
    """
    strikes = np.sort(np.asarray(heel_strikes_s, dtype=float))
    offs = np.sort(np.asarray(toe_offs_s, dtype=float))
    out = [(float("nan"), float(offs[0]))] if offs.size and (not strikes.size or offs[0] < strikes[0]) else []
    for k, hs in enumerate(strikes):
        nxt = strikes[k + 1] if k + 1 < strikes.size else np.inf
        after = offs[(offs > hs) & (offs < nxt)]
        if after.size:
            out.append((float(hs), float(after[0])))
    return out


def belt_contacts_s(table: pd.DataFrame, *, start_s: float) -> list[tuple[float, float]]:
    """The loaded intervals of one belt from its event table (:func:`stance_intervals`); one that
    began before the recording starts at ``start_s``."""
    intervals = stance_intervals(table.loc[table["kind"] == "heel_strike", "time_s"],
                                 table.loc[table["kind"] == "toe_off", "time_s"])
    return [(float(start_s) if np.isnan(a) else a, b) for a, b in intervals]


@dataclass(frozen=True)
class BeltIdentification:
    """Which belt carries the prosthetic foot, and the clock alignment that showed it.

    Attributes
    ----------
    belt : str
        Name of the prosthetic belt.
    alignment : ClockAlignment
        Controller-to-C3D alignment against that belt's heel strikes.
    candidates : dict of str to (ClockAlignment or str)
        Every belt's alignment, or the reason it failed.
    """

    belt: str
    alignment: ClockAlignment
    candidates: dict


def identify_prosthetic_belt(controller_heel_strikes_s, belt_heel_strikes_s: Mapping,
                             *, time_offset_s: float | None = None,
                             source: str = "trial", **alignment_options) -> BeltIdentification:
    """Find the belt under the prosthetic foot from the controller's heel strikes.

    Each belt's heel strikes are aligned with the controller's heel-sensor heel strikes
    (:func:`~gaitstats.signals.alignment.estimate_clock_offset`); the belt whose strikes line up
    with the smallest residual RMS wins.  With a known ``time_offset_s`` the search is
    restricted to within the match tolerance of it.

    Parameters
    ----------
    controller_heel_strikes_s : array_like, shape (n,)
        Heel-sensor heel strikes, controller clock, s.
    belt_heel_strikes_s : mapping of str to array_like
        Belt name -> heel strikes on that belt, C3D / treadmill clock, s.
    time_offset_s : float, optional
        Known controller - C3D offset (``measurements.time_offset_s``), s.
    source : str, optional
        Trial name for messages.
    **alignment_options
        Passed to :func:`~gaitstats.signals.alignment.estimate_clock_offset`.

    Returns
    -------
    BeltIdentification

    Raises
    ------
    GaitDataError
        When no belt's heel strikes line up with the controller's.

    Warns
    -----
    GaitDataWarning
        When two belts fit almost equally well (residual RMS within a factor 1.5).
    """
    controller = np.asarray(controller_heel_strikes_s, dtype=float)
    results: dict = {}
    for belt, strikes in belt_heel_strikes_s.items():
        options = dict(alignment_options)
        strikes = np.asarray(strikes, dtype=float)
        if time_offset_s is not None:
            tolerance = options.get("match_tolerance_s", 0.06)
            # shift so that the known offset is 0 and search only around it
            strikes = strikes + time_offset_s
            options["max_offset_s"] = tolerance
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", GaitDataWarning)  # judged across belts below
                fit = estimate_clock_offset(controller, strikes, source=f"{source} {belt}",
                                            **options)
            if time_offset_s is not None:
                fit = _shift_alignment(fit, time_offset_s)
            results[belt] = fit
        except GaitDataError as exc:
            results[belt] = str(exc)
    fits = sorted(((fit.residual_rms_s, belt) for belt, fit in results.items()
                   if isinstance(fit, ClockAlignment)))
    if not fits:
        reasons = " | ".join(f"{belt}: {reason}" for belt, reason in results.items())
        raise GaitDataError(
            f"{source}: no belt's heel strikes line up with the controller's heel sensor, so "
            f"the prosthetic belt is unknown. {reasons}"
        )
    best = fits[0][1]
    if len(fits) > 1 and fits[1][0] < 1.5 * fits[0][0] + 1e-3:
        warnings.warn(
            f"{source}: prosthetic belt uncertain: {best} (residual RMS "
            f"{fits[0][0] * 1e3:.3g} ms) vs {fits[1][1]} ({fits[1][0] * 1e3:.3g} ms). Kept "
            f"{best}; a known measurements.time_offset_s or sync_channel would settle it.",
            GaitDataWarning, stacklevel=2,
        )
    return BeltIdentification(belt=best, alignment=results[best], candidates=results)


def _shift_alignment(fit: ClockAlignment, time_offset_s: float) -> ClockAlignment:
    matched = fit.matched.assign(c3d_s=fit.matched["c3d_s"] - time_offset_s)
    return ClockAlignment(
        offset_s=fit.offset_s + time_offset_s, residual_rms_s=fit.residual_rms_s,
        residual_max_s=fit.residual_max_s, n_matched=fit.n_matched,
        n_controller=fit.n_controller, n_c3d=fit.n_c3d, method=fit.method, matched=matched,
        runner_up_offset_s=fit.runner_up_offset_s + time_offset_s,
        runner_up_rms_s=fit.runner_up_rms_s,
    )


def phase_reset_times_s(time_s, phase) -> np.ndarray:
    """Return the instants the controller's gait phase resets: its heel-strike detections.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Controller clock, s.
    phase : array_like, shape (n,)
        Gait phase of the controller log, 0-1 over a stride.

    Returns
    -------
    ndarray, shape (n_resets,)
        Controller-clock time of the first sample after each drop of the phase by more
        than half a stride, s.

    Examples
    --------
    >>> phase_reset_times_s([0.0, 0.1, 0.2, 0.3, 0.4], [0.8, 0.9, 0.0, 0.1, 0.2]).tolist()
    [0.2]
    """
    phase = np.asarray(phase, dtype=float)
    resets = np.flatnonzero(np.diff(phase) < -0.5) + 1
    return np.asarray(time_s, dtype=float)[resets]


def controller_toe_offs(time_s, state) -> pd.DataFrame:
    """Return toe-offs from the controller state: the first sample of each swing (state 0).

    Used when a trial has no force data (thesis §3.2: the finite-state machine enters
    swing at toe-off).

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Controller clock, s.
    state : array_like, shape (n,)
        Controller state per sample; 0 is swing.

    Returns
    -------
    pandas.DataFrame
        Event table (``belt == "controller"``, ``kind == "toe_off"``); a log that starts
        in swing has no toe-off at its first sample.
    """
    time_s = np.asarray(time_s, dtype=float)
    state = np.asarray(state)
    swing_starts = np.flatnonzero((state[1:] == 0) & (state[:-1] != 0)) + 1
    return pd.DataFrame({"belt": "controller", "kind": "toe_off", "time_s": time_s[swing_starts],
                         "sample": swing_starts})
