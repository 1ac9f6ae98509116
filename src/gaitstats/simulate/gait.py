"""Simulate one treadmill walking trial with AMPRO II (or a passive prosthesis).

How a trial is made
-------------------
1. **The walking body** (:mod:`gaitstats.simulate.body`): stride timing, joint angles of
   both legs, the toe-off dynamics and the feet's noise-free loads.
2. **The prosthesis** (:mod:`gaitstats.simulate.prosthesis`): AMPRO II's controller (phase,
   state, impedance parameters, heel sensor, sync pulses) or the passive knee and foot.
   **The controller log** (:mod:`gaitstats.simulate.controller_log`, 200 Hz, its own clock)
   records the controller.
3. **Ground reaction forces** (1000 Hz): each belt carries one foot's load; recorded belt
   signals add 0.2 % cross-talk from the other belt, a constant unloaded offset of a few
   newtons per channel and white noise.

Truth times are on the capture clock (C3D / treadmill time) when the trial has a
capture, else on the controller log's clock (its ``time_s``; truth ``clock``).

All randomness comes from the ``numpy.random.Generator`` passed in.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gaitstats.conventions import joint_power_W
from gaitstats.simulate.body import (
    _FOOT_LATERAL_M, _PRE_CYCLES, G_M_S2, _capture_stance_shape, _foot_contacts, _foot_forces, _heel_off_fraction,
    _joint_trajectories, _leg_points, _lyapunov_truth, _stride_times, _timing, _Timing, _toe_off_fraction,
    _trial_template_curves,
)
from gaitstats.simulate.controller_log import _controller_log, _controller_truth, _log_clock
from gaitstats.simulate.prosthesis import _PASSIVE_MODEL_TRUTH, _passive_prosthesis, _sync_pulses
from gaitstats.simulate.spec import TrialSpec

__all__ = ["SimulatedTrial", "simulate_trial"]

ANALOG_RATE_HZ = 1000.0
POINT_RATE_HZ = 100.0

_FIRST_FRAME_RANGE = (20, 90)  # C3D header first frame, drawn from [20, 90), frames
_CAPTURE_MARGIN_RANGE_S = (0.3, 0.6)  # capture start before the first / end after the last analysed strike, s
#: Belt under each foot (belt 1 = left, as in the Nexus treadmill file).
_BELT_OF_SIDE = {"left": 1, "right": 2}

# Capture (treadmill frame: x forward, y left, z up; assumptions of the simulator).
_MM_PER_M = 1000.0
_BELT_CENTER_Y_M = 0.25  # belt 1 (left) centred at +0.25 m, belt 2 at -0.25 m; moments are about the centre
_UNLOADED_COP_X_MM = 250.0  # C3D CoP of an unloaded plate: its centre, lab x (= treadmill y), mm
_BELT_CROSSTALK = 0.002  # fraction of the other belt's force a belt records
_FORCE_OFFSET_MAX_N = 6.0  # constant unloaded offset per channel, uniform in +-this, N
_FORCE_NOISE_SD_N = (0.8, 0.8, 1.0)  # white noise of Fx, Fy, Fz, N
_MOMENT_OFFSET_MAX_NM = 1.0  # constant offset per moment channel, uniform in +-this, N*m
_MOMENT_NOISE_SD_NM = 0.3  # white noise of the moments, N*m
_SYNC_NOISE_SD_V = 0.005  # white noise of the sync channel, V

# Markers on the planar leg model (assumptions).
_KNEE_MARKER_LATERAL_M = 0.05  # knee marker lateral of the foot line
_ANKLE_MARKER_LATERAL_M = 0.035  # ankle marker lateral of the foot line
_MARKER_LIFT_MM = 60.0  # added to every marker height (the sole, 0.06 m below the ankle, on the floor)
# Model outputs of the passive prosthesis (microprocessor-knee trials).
_MIN_CYCLE_FRAMES = 10  # a cycle in the truth has at least this many point frames ...
_MAX_CYCLE_START_GAP_S = 0.02  # ... and its first frame within this of the heel strike, s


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


@dataclass(frozen=True)
class _CaptureWindow:
    """The stored capture on the capture clock: C3D frame ``f`` at ``(f - 1) / POINT_RATE_HZ`` s."""

    first_frame: int  # C3D header first frame (1 without a C3D)
    start_s: float  # capture time of the first stored frame (the treadmill CSV's time_s = 0), s
    end_s: float  # end of the stored capture, s


def _capture_margins(spec: TrialSpec, rng: np.random.Generator) -> tuple[int, float, float]:
    """Draw the C3D first frame and how long the capture runs before and after the analysed strikes.

    Returns
    -------
    first_frame : int
        C3D header first frame (1 without a C3D).
    lead_s, tail_s : float
        Capture start to the first analysed heel strike, and the last analysed heel strike to the
        capture end, s.  Trials without a capture draw them too: they place the gait on the clock.
    """
    first_frame = int(rng.integers(*_FIRST_FRAME_RANGE)) if "c3d" in spec.files else 1
    lead_s = float(rng.uniform(*_CAPTURE_MARGIN_RANGE_S))
    tail_s = float(rng.uniform(*_CAPTURE_MARGIN_RANGE_S))
    return first_frame, lead_s, tail_s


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
        From :func:`_timing`.
    feet : dict
        From :func:`_foot_contacts`.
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


@dataclass(frozen=True)
class _BeltRecording:
    """One belt's force plate: recorded (offset, cross-talk, noise) and true load, treadmill frame."""

    force_N: np.ndarray  # (n, 3) recorded force
    moment_Nm: np.ndarray  # (n, 3) recorded moment about the belt centre
    true_force_N: np.ndarray  # (n, 3) noise-free force of the foot on this belt
    cop_m: np.ndarray  # (n, 2) noise-free centre of pressure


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
        From :func:`_joint_trajectories`.
    feet : dict
        From :func:`_foot_contacts`.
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


def _belt_recordings(spec, rng, feet, time_analog, *, side_p, body_weight, stance_shape, heel_ahead_m) -> dict:
    """Load each belt with its foot and record it with cross-talk, a constant offset and white noise.

    Parameters
    ----------
    spec : TrialSpec
        The trial (walking speed moves the CoP back along the belt).
    rng : numpy.random.Generator
        The trial's random stream; per belt: force offset, force noise, moment offset, moment noise.
    feet : dict
        From :func:`_foot_contacts`.
    time_analog : ndarray, shape (n,)
        Analog sample times, s.
    side_p : {'left', 'right'}
        Prosthetic side.
    body_weight : float
        N.
    stance_shape : tuple of ndarray
        (u, vertical BW, anterior BW) of :func:`_stance_force_shape`.
    heel_ahead_m : dict of str to (ndarray, ndarray)
        Per side, point times and the heel marker's position along the belt, m: the CoP
        starts under the heel at each heel strike.

    Returns
    -------
    dict of int to _BeltRecording
        Belt 1 and 2.
    """
    u, vert, ant = stance_shape
    side_o = "left" if side_p == "right" else "right"
    true_load = {}
    for foot, side in (("prosthetic", side_p), ("other", side_o)):
        force, cop = _foot_forces(feet[foot], time_analog, body_weight, u, vert, ant, spec.speed_m_s,
                                  _FOOT_LATERAL_M[side], heel_ahead_m[side])
        true_load[_BELT_OF_SIDE[side]] = (force, cop)
    n_analog = len(time_analog)
    recorded = {}
    for belt in (1, 2):
        force, cop = true_load[belt]
        other_force = true_load[3 - belt][0]
        belt_center_y = _BELT_CENTER_Y_M if belt == 1 else -_BELT_CENTER_Y_M
        lever = np.column_stack([cop[:, 0], cop[:, 1] - belt_center_y, np.zeros(n_analog)])
        moment = np.cross(lever, force)
        force_rec = (force + _BELT_CROSSTALK * other_force
                     + rng.uniform(-_FORCE_OFFSET_MAX_N, _FORCE_OFFSET_MAX_N, 3)
                     + rng.normal(0.0, list(_FORCE_NOISE_SD_N), (n_analog, 3)))
        moment_rec = (moment + rng.uniform(-_MOMENT_OFFSET_MAX_NM, _MOMENT_OFFSET_MAX_NM, 3)
                      + rng.normal(0.0, _MOMENT_NOISE_SD_NM, (n_analog, 3)))
        recorded[belt] = _BeltRecording(force_N=force_rec, moment_Nm=moment_rec, true_force_N=force, cop_m=cop)
    return recorded


def _treadmill_table(belts: dict, time_s: np.ndarray) -> dict:
    """Columns of the treadmill CSV: ``time_s`` then per belt Fx, Fy, Fz (N) and Mx, My, Mz (N*m)."""
    treadmill = {"time_s": time_s}
    for belt in (1, 2):
        recording = belts[belt]
        for axis_index, axis in enumerate("xyz"):
            treadmill[f"belt{belt}_F{axis}_N"] = recording.force_N[:, axis_index]
        for axis_index, axis in enumerate("xyz"):
            treadmill[f"belt{belt}_M{axis}_Nm"] = recording.moment_Nm[:, axis_index]
    return treadmill


def _plate_channels(recording: _BeltRecording, belt: int) -> np.ndarray:
    """The six C3D analog channels of one belt (:func:`~gaitstats.simulate.c3d_writer.plate_analog_channels`).

    The lab frame of the C3D walks towards -y with left = +x and z up; while the belt is unloaded the CoP
    is put at the belt's centre.
    """
    from gaitstats.simulate.c3d_writer import plate_analog_channels

    n_analog = len(recording.force_N)
    cop = recording.cop_m
    recorded = recording.force_N
    force_lab = np.column_stack([recorded[:, 1], -recorded[:, 0], recorded[:, 2]])
    cop_lab = np.column_stack([cop[:, 1] * _MM_PER_M, -cop[:, 0] * _MM_PER_M, np.zeros(n_analog)])
    cop_lab[recording.true_force_N[:, 2] <= 0, 0] = _UNLOADED_COP_X_MM if belt == 1 else -_UNLOADED_COP_X_MM
    return plate_analog_channels(force_lab, cop_lab, np.zeros(n_analog), plate_index=belt - 1)


def _sync_channel(rng: np.random.Generator, pulses_V: np.ndarray) -> np.ndarray:
    """The sync analog channel as the capture records it: the pulses plus white noise, V."""
    return pulses_V + rng.normal(0.0, _SYNC_NOISE_SD_V, len(pulses_V))


def _c3d_events(feet: dict, side_p: str, *, data_start: float, n_frames: int) -> list:
    """Nexus-style (context, label, time s) events inside the stored frames, rounded to a point frame."""
    side_o = "left" if side_p == "right" else "right"
    data_end = data_start + n_frames / POINT_RATE_HZ
    events = []
    for foot, side in (("prosthetic", side_p), ("other", side_o)):
        context = side.capitalize()
        for strike, off, _, _ in feet[foot]:
            for label, time in (("Foot Strike", strike), ("Foot Off", off)):
                if data_start <= time < data_end:
                    events.append((context, label, round(time * POINT_RATE_HZ) / POINT_RATE_HZ))
    return events


def _markers(spec, t, joints, side_p):
    """Heel, toe, ankle and knee markers (mm) of both legs, placed on :func:`_leg_points`.

    Parameters
    ----------
    spec : TrialSpec
        The trial (the subject's height scales the segments).
    t : ndarray, shape (n,)
        Point-frame times on the capture clock, s.
    joints : _Joints
        Both legs' joint trajectories.
    side_p : {'left', 'right'}
        Prosthetic side.

    Returns
    -------
    dict of str to ndarray, shape (n, 3)
        ``LKNE``, ``LANK``, ... in the C3D lab frame, mm, sorted by label.
    """
    out = {}
    side_o = "left" if side_p == "right" else "right"
    other = joints.other
    for side, leg in ((side_p, (joints.ankle, joints.knee, joints.hip)),
                      (side_o, (other["ankle"], other["knee"], other["hip"]))):
        points = _leg_points(spec, t, *leg)
        x_lat = _FOOT_LATERAL_M[side]
        prefix = "L" if side == "left" else "R"
        for name, pos, dx in (("KNE", points["knee"], _KNEE_MARKER_LATERAL_M),
                              ("ANK", points["ankle"], _ANKLE_MARKER_LATERAL_M),
                              ("HEE", points["heel"], 0.0), ("TOE", points["toe"], 0.0)):
            lab = np.column_stack([np.full(len(t), (x_lat + np.sign(x_lat) * dx) * _MM_PER_M),
                                   -pos[:, 0] * _MM_PER_M, pos[:, 1] * _MM_PER_M + _MARKER_LIFT_MM])
            out[f"{prefix}{name}"] = np.round(lab, 3)
    return dict(sorted(out.items()))


def _model_outputs(t, joints, contacts, *, side_p, mass):
    """Plug-in Gait style angles, moments and powers of the prosthetic ankle and knee (sagittal).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Point-frame times on the capture clock, s.
    joints : dict of str to tuple of ndarray
        ``'ankle'``, ``'knee'``: (angle rad, angular velocity rad/s, moment N*m) at ``t``.
    contacts : list of tuple
        The prosthetic foot's contacts of :func:`_foot_contacts` (the truth's cycles).
    side_p : {'left', 'right'}
        Prosthetic side (label prefix).
    mass : float
        Body mass, kg.

    Returns
    -------
    model : dict
        ``{'ANGLES' | 'MOMENTS' | 'POWERS': {label: ndarray (n, 3)}}``, deg, N*mm/kg, W/kg
        (the Vicon convention: per kg of body mass, total power in the third component).
    truth : dict
        Per complete cycle the heel strike (s), peak ankle power (W/kg) and peak dorsiflexion (deg).
    """
    ankle_angle, ankle_velocity, ankle_moment = joints["ankle"]
    knee_angle, knee_velocity, knee_moment = joints["knee"]
    ankle_power = joint_power_W(ankle_moment, ankle_velocity)
    knee_power = joint_power_W(knee_moment, knee_velocity)
    prefix = "R" if side_p == "right" else "L"
    zeros = np.zeros(len(t))

    def vec(x, total=False):
        return np.round(np.column_stack([x, zeros, x if total else zeros]), 4)

    # as Plug-in Gait / Nexus write them: moments in N*mm per kg and powers in W per kg
    # (while POINT:MOMENT_UNITS / POWER_UNITS say Nmm / W), total power in the third component
    model = {
        "ANGLES": {f"{prefix}AnkleAngles": vec(np.rad2deg(ankle_angle)),
                   f"{prefix}KneeAngles": vec(np.rad2deg(knee_angle))},
        "MOMENTS": {f"{prefix}AnkleMoment": vec(ankle_moment * _MM_PER_M / mass),
                    f"{prefix}KneeMoment": vec(knee_moment * _MM_PER_M / mass)},
        "POWERS": {f"{prefix}AnklePower": vec(ankle_power / mass, True),
                   f"{prefix}KneePower": vec(knee_power / mass, True)},
    }
    cycles = []
    for strike, off, _contact, _ in contacts:
        later = [event[0] for event in contacts if event[0] > strike]
        if not later:
            continue
        in_cycle = (t >= strike) & (t < later[0])
        in_stance = in_cycle & (t < off)
        if in_cycle.sum() < _MIN_CYCLE_FRAMES or t[in_cycle][0] - strike > _MAX_CYCLE_START_GAP_S or later[0] > t[-1]:
            continue
        cycles.append({"heel_strike_s": float(strike),
                       "peak_ankle_power_W_per_kg": float(ankle_power[in_cycle].max() / mass),
                       "peak_dorsiflexion_deg": float(np.rad2deg(ankle_angle[in_stance].max()))})
    return model, {"per_cycle_from": "C3D model outputs (100 Hz)", "cycles": cycles}
