"""Simulate one treadmill walking trial: the walking body, the prosthesis and what records them.

:func:`simulate_trial` makes a trial in stages, each from its own module:

1. **The walking body** (:mod:`gaitstats.simulate.body`): stride timing, the joint angles of both
   legs, the toe-off dynamics and the feet's noise-free loads.
2. **The prosthesis** (:mod:`gaitstats.simulate.prosthesis`): AMPRO II's controller (phase, state,
   impedance parameters, heel sensor, sync pulses), or the passive knee and foot.
3. **What records them**: the controller's log (:mod:`gaitstats.simulate.controller_log`, 200 Hz,
   its own clock), the treadmill's belts (:mod:`gaitstats.simulate.treadmill`, 1000 Hz) and the
   Vicon capture (:mod:`gaitstats.simulate.vicon`: markers, plates, events, sync channel and
   model outputs of the C3D, 100 Hz).

It places the gait on the capture clock and writes the truth: truth times are on the capture
clock (C3D / treadmill time) when the trial has a capture, else on the controller log's clock
(its ``time_s``; truth ``clock``).

All randomness comes from the ``numpy.random.Generator`` passed in, drawn in the order that
:func:`simulate_trial` lists; the same generator gives the same files, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gaitstats.simulate.body import (
    _PRE_CYCLES, G_M_S2, _capture_stance_shape, _foot_contacts, _heel_off_fraction, _joint_trajectories,
    _lyapunov_truth, _stride_times, _timing, _Timing, _toe_off_fraction, _trial_template_curves,
)
from gaitstats.simulate.controller_log import _controller_log, _controller_truth, _log_clock
from gaitstats.simulate.prosthesis import _PASSIVE_MODEL_TRUTH, _passive_prosthesis, _sync_pulses
from gaitstats.simulate.spec import TrialSpec
from gaitstats.simulate.treadmill import _BELT_OF_SIDE, ANALOG_RATE_HZ, _belt_recordings, _treadmill_table
from gaitstats.simulate.vicon import (
    _MM_PER_M, POINT_RATE_HZ, _c3d_events, _capture_margins, _CaptureWindow, _markers, _model_outputs,
    _plate_channels, _sync_channel,
)

__all__ = ["SimulatedTrial", "simulate_trial"]


@dataclass
class SimulatedTrial:
    """Arrays of one simulated trial; times in the capture clock unless named ``ctrl``."""

    spec: TrialSpec
    controller_log: dict | None = None
    treadmill: dict | None = None
    c3d: dict | None = None
    truth: dict = field(default_factory=dict)


def simulate_trial(spec: TrialSpec, *, rng: np.random.Generator) -> SimulatedTrial:
    """Simulate one trial.

    Parameters
    ----------
    spec : TrialSpec
        What to simulate.
    rng : numpy.random.Generator
        Source of all randomness of the trial.

    Returns
    -------
    SimulatedTrial
        Controller log, treadmill and/or C3D arrays (as ``spec.files`` asks) and the truth.

    Notes
    -----
    The stages draw from ``rng`` in this order: stride times, capture margins, toe-offs and the
    other foot's strikes, toe-off dynamics, joint noise, foot contacts, controller-log clock,
    capture noise.
    """
    subject = spec.subject
    mass, body_weight = subject.mass_kg, subject.mass_kg * G_M_S2
    tmpl = _trial_template_curves(spec)
    toe_off_p, toe_off_o = _toe_off_fraction(tmpl["foot_off"], spec)
    heel_off = _heel_off_fraction(spec)
    has_capture = ("c3d" in spec.files) or ("treadmill" in spec.files)
    has_log = "controller_log" in spec.files

    timing, capture = _timing_and_capture(spec, rng, toe_off_p=toe_off_p, toe_off_o=toe_off_o)
    joints, dynamics = _joint_trajectories(spec, rng, tmpl, timing, toe_off_p=toe_off_p, toe_off_o=toe_off_o)
    feet = _foot_contacts(spec, rng, tmpl, timing)
    side_p = subject.device_side or "right"
    side_o = "left" if side_p == "right" else "right"
    truth = _trial_header_truth(spec, timing, has_capture=has_capture, side_p=side_p)

    offset, log_span = _log_clock(rng, spec, timing, capture_end_s=capture.end_s, has_log=has_log,
                                  has_capture=has_capture)
    result_log = None
    if has_log:
        result_log, ankle_columns = _controller_log(spec, timing, joints, log_span=log_span, heel_off=heel_off)
        truth["controller"] = _controller_truth(
            timing, ankle_columns, mass=mass, offset=offset, log_span=log_span, has_capture=has_capture
        )
    window = (capture.start_s, capture.end_s) if has_capture else (
        log_span if log_span else (timing.heel_strike_s[0], timing.heel_strike_s[-1]))
    zero = window[0] if (has_log and not has_capture) else 0.0  # internal time of the log's time_s = 0
    truth.update(_event_truth(timing, feet, {"prosthetic": side_p, "other": side_o}, window=window, zero=zero))
    truth["lyapunov"] = _lyapunov_truth(spec, timing, dynamics)

    out = SimulatedTrial(spec=spec, controller_log=result_log, truth=truth)
    if has_capture:
        out.treadmill, out.c3d = _capture(spec, rng, capture, joints, feet, side_p=side_p, body_weight=body_weight,
                                          mass=mass, log=result_log, log_span=log_span)
        model_truth = out.c3d.pop("truth") if out.c3d is not None else None
        if model_truth is not None:
            truth["model_outputs"] = model_truth
    return out


def _timing_and_capture(
    spec: TrialSpec, rng: np.random.Generator, *, toe_off_p: float, toe_off_o: float
) -> tuple[_Timing, _CaptureWindow]:
    """Draw the gait's timing and the capture window around it, in the trial's draw order.

    The stride times are drawn first, then the capture's first frame and margins, then the
    toe-offs and the other foot's strikes; the capture places the first analysed heel strike.
    """
    stride_mean_s, stride_s = _stride_times(spec, rng)
    first_frame, lead_s, tail_s = _capture_margins(spec, rng)
    start_s = (first_frame - 1) / POINT_RATE_HZ
    timing = _timing(spec, rng, stride_mean_s=stride_mean_s, stride_s=stride_s, first_strike_s=start_s + lead_s,
                     toe_off_p=toe_off_p, toe_off_o=toe_off_o)
    end_s = timing.heel_strike_s[_PRE_CYCLES + spec.n_cycles] + tail_s
    return timing, _CaptureWindow(first_frame=first_frame, start_s=start_s, end_s=end_s)


def _trial_header_truth(spec: TrialSpec, timing: _Timing, *, has_capture: bool, side_p: str) -> dict:
    """Return the descriptive first keys of a trial's truth (subject, trial, clock, side, stride time)."""
    return {
        "subject": spec.subject.id,
        "trial": spec.trial_id,
        "study": spec.study,
        "scheme": spec.scheme,
        "conditions": dict(spec.conditions),
        "clock": "capture" if has_capture else "controller",
        "n_cycles": spec.n_cycles,
        "prosthetic_side": side_p,
        "prosthetic_belt": _BELT_OF_SIDE[side_p] if has_capture else None,
        "stride_time_mean_s": timing.stride_mean_s,
        "toe_off_rule": "vertical GRF of the foot below 10 % body weight (noise-free force)",
    }


def _event_truth(timing: _Timing, feet: dict, sides: dict, *, window: tuple, zero: float) -> dict:
    """Return the truth's ``window_s``, ``events`` per side and ``analysed_cycles``.

    Parameters
    ----------
    timing : _Timing
        From :func:`~gaitstats.simulate.body._timing`.
    feet : dict
        From :func:`~gaitstats.simulate.body._foot_contacts`.
    sides : dict
        ``{'prosthetic': side, 'other': side}``.
    window : tuple of float
        (start, end) of the stored capture or log on the capture clock, s; events outside are left out.
    zero : float
        Capture time written as 0 (the log's first sample for controller-only trials), s.

    Returns
    -------
    dict
    """
    low, high = window
    half = timing.n_cycles // 2  # first cycle of half B
    events = {}
    for foot in ("prosthetic", "other"):
        contacts = [(float(strike), float(off)) for strike, off, _, _ in feet[foot]]
        events[sides[foot]] = {
            "heel_strike_s": [strike - zero for strike, _ in contacts if low <= strike <= high],
            "toe_off_s": [off - zero for _, off in contacts if low <= off <= high],
        }
    strikes = timing.heel_strike_s
    analysed = [
        {"cycle": int(timing.cycle[i]), "heel_strike_s": float(strikes[i] - zero),
         "toe_off_s": float(feet["prosthetic"][i][1] - zero),
         "next_heel_strike_s": float(strikes[i + 1] - zero), "half": "A" if timing.cycle[i] < half else "B"}
        for i in timing.analysed
    ]
    return {"window_s": [low - zero, high - zero], "events": events, "analysed_cycles": analysed}


def _capture(spec, rng, capture, joints, feet, *, side_p, body_weight, mass, log, log_span):
    """Simulate the capture: belt forces (treadmill CSV and/or C3D plates), markers, events, model outputs.

    Parameters
    ----------
    spec : TrialSpec
        The trial (``files`` says which of treadmill and C3D to make).
    rng : numpy.random.Generator
        The trial's random stream (belt offsets and noise, then the sync channel's noise).
    capture : _CaptureWindow
        From :func:`_timing_and_capture`.
    joints : _Joints
        From :func:`~gaitstats.simulate.body._joint_trajectories`.
    feet : dict
        From :func:`~gaitstats.simulate.body._foot_contacts`.
    side_p : {'left', 'right'}
        Prosthetic side.
    body_weight : float
        N.
    mass : float
        kg.
    log : dict or None
        The controller log (its phase resets drive the sync pulses).
    log_span : tuple of float or None
        (start, end) of the log on the capture clock, s.

    Returns
    -------
    treadmill : dict or None
        Columns of the treadmill CSV.
    c3d : dict or None
        Keyword arguments of :func:`gaitstats.simulate.c3d_writer.write_c3d` plus ``truth``.
    """
    data_start = capture.start_s
    n_frames = int(np.floor((capture.end_s - data_start) * POINT_RATE_HZ))
    ratio = int(ANALOG_RATE_HZ / POINT_RATE_HZ)
    time_analog = data_start + np.arange(n_frames * ratio) / ANALOG_RATE_HZ
    time_point = data_start + np.arange(n_frames) / POINT_RATE_HZ
    stance_shape = _capture_stance_shape(spec)
    markers = _markers(spec, time_point, joints, side_p)
    heel_ahead_m = {side: (time_point, -markers[f"{side[0].upper()}HEE"][:, 1] / _MM_PER_M)
                    for side in ("left", "right")}   # the lab walks towards -y
    belts = _belt_recordings(spec, rng, feet, time_analog, side_p=side_p, body_weight=body_weight,
                             stance_shape=stance_shape, heel_ahead_m=heel_ahead_m)
    treadmill = _treadmill_table(belts, time_analog - data_start) if "treadmill" in spec.files else None
    c3d = None
    if "c3d" in spec.files:
        extra = {}
        if spec.sync_channel and log is not None:
            pulses = _sync_pulses(log, time_analog, log_start=log_span[0])
            extra["Voltage.Sync"] = (_sync_channel(rng, pulses), "V")
        model, model_truth = None, None
        if spec.scheme == "passive":
            u, vert, _ = stance_shape
            prosthesis = _passive_prosthesis(spec, time_point, joints.ankle, joints.knee, feet["prosthetic"],
                                             mass=mass, u=u, vert=vert)
            model, model_truth = _model_outputs(time_point, prosthesis, feet["prosthetic"], side_p=side_p, mass=mass)
            model_truth.update(_PASSIVE_MODEL_TRUTH)
        c3d = {
            "first_frame": capture.first_frame, "n_frames": n_frames,
            "markers_mm": markers,
            "model_outputs": model, "plate_channels": [_plate_channels(belts[belt], belt) for belt in (1, 2)],
            "extra_analogs": extra, "events": _c3d_events(feet, side_p, data_start=data_start, n_frames=n_frames),
            "body_mass_kg": mass if model is not None else None, "truth": model_truth,
        }
    return treadmill, c3d


