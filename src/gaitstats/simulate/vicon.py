"""The Vicon capture and what its C3D file holds.

Vicon Nexus records markers at 100 Hz and analog channels at 1000 Hz on one clock, the capture
clock: frame ``f`` at ``(f - 1) / 100`` s, the C3D starting at a ``first_frame`` drawn from
20-89 and running 0.3-0.6 s beyond the first and the last analysed heel strike (the treadmill
CSV covers the same window, its ``time_s`` 0 at the first frame).  The C3D holds

* markers (heel, toe, ankle and knee of both legs) on the planar leg model of
  :mod:`gaitstats.simulate.body`, rounded to 0.001 mm;
* each belt of :mod:`gaitstats.simulate.treadmill` as a force plate: its recorded force and the
  centre of pressure, at the plate's centre while it is unloaded;
* Nexus-style Foot Strike / Foot Off events, rounded to the nearest frame;
* in some trials a sync channel: the controller's pulses
  (:mod:`gaitstats.simulate.prosthesis`) plus white noise;
* for the passive prosthesis, Plug-in Gait style model outputs: angles (deg), moments
  (N*mm/kg) and powers (W/kg) of the prosthetic ankle and knee.

The lab frame walks towards -y, with left = +x and z up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitstats.conventions import joint_power_W
from gaitstats.simulate.body import _FOOT_LATERAL_M, _leg_points
from gaitstats.simulate.spec import TrialSpec
from gaitstats.simulate.treadmill import _BeltRecording

__all__ = ["POINT_RATE_HZ"]

# Capture (assumptions of the simulator).
POINT_RATE_HZ = 100.0  # marker frames per second, Hz
_FIRST_FRAME_RANGE = (20, 90)  # C3D header first frame, drawn from [20, 90), frames
_CAPTURE_MARGIN_RANGE_S = (0.3, 0.6)  # capture start before the first / end after the last analysed strike, s
_MM_PER_M = 1000.0
_UNLOADED_COP_X_MM = 250.0  # C3D CoP of an unloaded plate: its centre, lab x (= treadmill y), mm
_SYNC_NOISE_SD_V = 0.005  # white noise of the sync channel, V

# Markers on the planar leg model (assumptions).
_KNEE_MARKER_LATERAL_M = 0.05  # knee marker lateral of the foot line
_ANKLE_MARKER_LATERAL_M = 0.035  # ankle marker lateral of the foot line
_MARKER_LIFT_MM = 60.0  # added to every marker height (the sole, 0.06 m below the ankle, on the floor)
# Model outputs of the passive prosthesis (microprocessor-knee trials).
_MIN_CYCLE_FRAMES = 10  # a cycle in the truth has at least this many point frames ...
_MAX_CYCLE_START_GAP_S = 0.02  # ... and its first frame within this of the heel strike, s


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


def _markers(spec, t, joints, side_p):
    """Heel, toe, ankle and knee markers (mm) of both legs, placed on :func:`~gaitstats.simulate.body._leg_points`.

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


def _sync_channel(rng: np.random.Generator, pulses_V: np.ndarray) -> np.ndarray:
    """The sync analog channel as the capture records it: the pulses plus white noise, V."""
    return pulses_V + rng.normal(0.0, _SYNC_NOISE_SD_V, len(pulses_V))


def _model_outputs(t, joints, contacts, *, side_p, mass):
    """Plug-in Gait style angles, moments and powers of the prosthetic ankle and knee (sagittal).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Point-frame times on the capture clock, s.
    joints : dict of str to tuple of ndarray
        ``'ankle'``, ``'knee'``: (angle rad, angular velocity rad/s, moment N*m) at ``t``.
    contacts : list of tuple
        The prosthetic foot's contacts of :func:`~gaitstats.simulate.body._foot_contacts` (the truth's cycles).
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
