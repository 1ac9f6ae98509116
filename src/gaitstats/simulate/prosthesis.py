"""What the prostheses do: AMPRO II's controller, and the passive microprocessor knee with its foot.

* **AMPRO II's controller** runs at 200 Hz.  It detects each heel strike at its first sample at
  least ``HEEL_STRIKE_LATENCY_S`` after the true one; its phase grows linearly from 0 with the
  previous detected stride time as the duration (thesis section 3.2.2.2) and saturates at 1; its
  state machine and its impedance parameters K, D and theta_ref are those of
  :mod:`gaitstats.impedance.published` at that phase, never clipped (the published K and D go
  slightly negative in places).  Its heel sensor reads 1 from the detected heel strike until
  shortly after heel off, and it sends a 5 V, 50 ms sync pulse at each detection.
* **The passive prosthesis** (microprocessor-knee trials): a foot spring about -3 deg loaded in
  proportion to the vertical force, and a hydraulic knee that damps flexion, harder in stance and
  harder still downslope.

What the controller's log records of this is :mod:`gaitstats.simulate.controller_log`; the passive
device's moments reach the data only as the C3D's model outputs.  Nothing here draws random numbers.
"""

from __future__ import annotations

import numpy as np

from gaitstats.impedance import published
from gaitstats.simulate.body import _Timing

__all__ = ["CONTROLLER_RATE_HZ", "HEEL_STRIKE_LATENCY_S"]

# AMPRO II's controller.
CONTROLLER_RATE_HZ = 200.0  # control (and log) rate, Hz
HEEL_STRIKE_LATENCY_S = 0.010  # the controller detects a heel strike at its first sample this long after it, s
_HEEL_SENSOR_RELEASE_DELAY = 0.02  # the prosthesis's heel sensor releases this much after heel off, stride fraction
_TIME_EPS_S = 1e-9  # tolerance of sample-time comparisons, s
_PHASE_RESET_DROP = 0.5  # a phase drop larger than this between log samples is a heel-strike detection
_SYNC_PULSE_V, _SYNC_PULSE_S = 5.0, 0.05  # sync pulse height, V, and length, s

# Passive prosthesis (microprocessor-knee trials; the truth JSON repeats the model in words).
_PASSIVE_ANKLE_STIFFNESS_NM_PER_RAD_PER_KG = 5.5  # foot spring, per kg body mass and per BW of load
_PASSIVE_ANKLE_NEUTRAL_DEG = -3.0  # angle at which the foot spring is relaxed
_PASSIVE_ANKLE_MAX_LOAD_BW = 1.2  # load of the spring clipped at this vertical force
_KNEE_STANCE_LOAD_BW = 0.05  # vertical force above which the knee damps as in stance
_KNEE_STANCE_DAMPING_NMS_PER_RAD = 4.0
_KNEE_DAMPING_PER_DOWNSLOPE_DEG_NMS_PER_RAD = 0.3  # extra stance damping per degree downslope
_KNEE_SWING_DAMPING_NMS_PER_RAD = 0.4
# stance knee moment per degree of slope and body weight of load, N*m/kg: extension upslope (pushing the
# body up), flexion downslope (the yielding knee, section 4.5.1), so the 40-60 % extension moment rises
# from downslope to upslope as the thesis finds with both devices
_KNEE_MOMENT_PER_SLOPE_DEG_NM_PER_KG = 0.08
#: The passive prosthesis's moment models in words (the truth's ``model_outputs`` repeats them).
_PASSIVE_MODEL_TRUTH = {
    "ankle_moment_model": "5.5 N*m/rad/kg x (theta + 3 deg) x vertical GRF / BW",
    "knee_moment_model": "damping 4 N*m*s/rad in stance (+0.3 per deg downslope), 0.4 in swing, "
                         "plus 0.08 N*m/kg per deg slope x vertical GRF / BW",
}


def _controller_phase(
    timing: _Timing, time_cap: np.ndarray, *, log_start: float, heel_off: float
) -> tuple[np.ndarray, np.ndarray]:
    """Return the controller's phase and heel sensor at its sample times ``time_cap`` (capture clock, s).

    The controller detects each heel strike at its first sample ``HEEL_STRIKE_LATENCY_S`` after it;
    the phase grows from 0 with the previous detected stride as duration and saturates at 1
    (section 3.2.2.2); the heel sensor reads 1 from the detection until
    ``_HEEL_SENSOR_RELEASE_DELAY`` after heel off (``heel_off``, stride fraction).
    """
    strikes, stride = timing.heel_strike_s, timing.stride_s
    first_sample = np.ceil((strikes + HEEL_STRIKE_LATENCY_S - log_start) * CONTROLLER_RATE_HZ)
    detect = first_sample / CONTROLLER_RATE_HZ + log_start
    detected = np.clip(np.searchsorted(detect, time_cap + _TIME_EPS_S, side="right") - 1, 0, len(detect) - 2)
    estimate = np.where(detected > 0, detect[detected] - detect[np.maximum(detected - 1, 0)], timing.stride_mean_s)
    phase = np.clip((time_cap - detect[detected]) / estimate, 0.0, 1.0)
    phase = np.where(time_cap < detect[0], 1.0, phase)
    release = heel_off + _HEEL_SENSOR_RELEASE_DELAY
    heel_end = strikes[detected] + release * stride[np.minimum(detected, timing.n_all - 1)]
    heel = ((time_cap >= detect[detected]) & (time_cap < heel_end)).astype(int)
    return phase, heel


def _controller_parameters(spec, joint, phase, ankle_curve, knee_curve):
    def swing_knee(p):
        return np.deg2rad(knee_curve.value(np.atleast_1d(np.asarray(p, dtype=float))))

    def swing_ankle(p):
        return np.deg2rad(ankle_curve.value(np.atleast_1d(np.asarray(p, dtype=float))))

    traj = swing_knee if joint == "knee" else swing_ankle
    scalar = {"swing_trajectory": lambda p: traj(p)[0] if np.ndim(p) == 0 else traj(p)}
    if spec.scheme == "level_set":
        return published.level_set_parameters(spec.set_name, phase, tuned=True)
    if spec.scheme == "continuous":
        return published.continuous_parameters(joint, phase, **scalar)
    if spec.scheme == "discrete":
        return published.discrete_parameters(joint, phase, mass_kg=spec.subject.mass_kg, **scalar)
    if spec.scheme == "slope":
        extra = scalar if joint == "knee" else {}
        return published.slope_parameters(joint, phase, slope_deg=spec.slope_deg, mass_kg=spec.subject.mass_kg,
                                           **extra)
    raise ValueError(f"scheme {spec.scheme!r} has no controller log")


def _controller_state(spec, phase):
    if spec.scheme == "level_set":
        return published.level_set_state(spec.set_name, phase)
    if spec.scheme == "slope":
        return published.slope_state(phase, slope_deg=spec.slope_deg)
    return published.level_set_state("A", phase)   # continuous / discrete: set-A state bounds (3.3.3)


def _sync_pulses(log: dict, time_analog: np.ndarray, *, log_start: float) -> np.ndarray:
    """The controller's sync output, V per analog sample: a pulse at each phase reset of its log.

    Parameters
    ----------
    log : dict
        The controller log (``time_s``, ``phase``).
    time_analog : ndarray, shape (n,)
        Analog sample times on the capture clock, s.
    log_start : float
        Capture time of the log's first sample, s.

    Returns
    -------
    ndarray, shape (n,)
    """
    resets = np.nonzero(np.diff(log["phase"]) < -_PHASE_RESET_DROP)[0] + 1
    detect_cap = log["time_s"][resets] + log_start
    sync = np.zeros(len(time_analog))
    for detection in detect_cap:
        pulse = (time_analog >= detection - _TIME_EPS_S) & (time_analog < detection + _SYNC_PULSE_S - _TIME_EPS_S)
        sync[pulse] = _SYNC_PULSE_V
    return sync


def _passive_prosthesis(spec, t, ankle, knee, contacts, *, mass, u, vert):
    """Sagittal angles, velocities and moments of the passive prosthesis (microprocessor knee, foot spring).

    Parameters
    ----------
    spec : TrialSpec
        The trial (downslope walking stiffens the knee damping).
    t : ndarray, shape (n,)
        Times on the capture clock, s.
    ankle, knee : _Trajectory
        Prosthetic ankle and knee.
    contacts : list of tuple
        The prosthetic foot's contacts of :func:`~gaitstats.simulate.body._foot_contacts`.
    mass : float
        Body mass, kg.
    u, vert : ndarray
        Stance shape of :func:`~gaitstats.simulate.body._stance_force_shape` (contact fraction, vertical force BW).

    Returns
    -------
    dict of str to tuple of ndarray, shape (n,)
        ``'ankle'``, ``'knee'``: (angle rad, angular velocity rad/s, moment N*m).
    """
    ankle_angle, ankle_velocity = ankle.angle_velocity_rad(t)
    knee_angle, knee_velocity = knee.angle_velocity_rad(t)
    load = np.zeros(len(t))
    for strike, _, contact, scale in contacts:
        in_contact = (t >= strike) & (t < strike + contact)
        load[in_contact] = scale * np.interp((t[in_contact] - strike) / contact, u, vert)
    # passive foot: a spring about -3 deg, loaded in proportion to the vertical force
    ankle_moment = (_PASSIVE_ANKLE_STIFFNESS_NM_PER_RAD_PER_KG * mass
                    * (ankle_angle - np.deg2rad(_PASSIVE_ANKLE_NEUTRAL_DEG))
                    * np.clip(load, 0.0, _PASSIVE_ANKLE_MAX_LOAD_BW))
    # hydraulic microprocessor knee: damping resists flexion velocity, stiffer in stance
    knee_damping = np.where(
        load > _KNEE_STANCE_LOAD_BW,
        _KNEE_STANCE_DAMPING_NMS_PER_RAD + _KNEE_DAMPING_PER_DOWNSLOPE_DEG_NMS_PER_RAD * max(-spec.slope_deg, 0.0),
        _KNEE_SWING_DAMPING_NMS_PER_RAD,
    )
    knee_moment = (knee_damping * knee_velocity
                   + _KNEE_MOMENT_PER_SLOPE_DEG_NM_PER_KG * spec.slope_deg * mass * np.clip(load, 0.0, None))
    return {"ankle": (ankle_angle, ankle_velocity, ankle_moment), "knee": (knee_angle, knee_velocity, knee_moment)}
