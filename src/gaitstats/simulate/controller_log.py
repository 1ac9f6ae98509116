"""The controller's log: what AMPRO II writes at 200 Hz, on its own clock.

The log's clock runs ``time_offset_s`` (2-6 s) ahead of the capture's, an offset the manifest
leaves for the pipeline to find; the log ends 0.5-1.5 s after the capture.  A trial without a
capture starts its log 1.5-3 s before the first analysed heel strike and its truth uses the log's
clock.  Each sample holds the controller's phase, state and heel sensor
(:mod:`gaitstats.simulate.prosthesis`) and, per joint, the angle and velocity, K, D and theta_ref at
the logged phase, each rounded to the decimals the CSV keeps, and the torque of the impedance law
(thesis eq. 3.1) of exactly those logged values.  The truth holds the clock offset and, per cycle,
the peak ankle power and dorsiflexion of the logged samples.
"""

from __future__ import annotations

import numpy as np

from gaitstats.conventions import joint_power_W
from gaitstats.impedance import published
from gaitstats.simulate.body import _PRE_CYCLES, _Joints, _Timing
from gaitstats.simulate.prosthesis import (
    CONTROLLER_RATE_HZ, HEEL_STRIKE_LATENCY_S, _controller_parameters, _controller_phase, _controller_state,
)
from gaitstats.simulate.spec import TrialSpec

__all__ = []

# Controller-log clock (assumptions): log start before the capture and end after it, s.
_LOG_OFFSET_RANGE_S = (2.0, 6.0)  # controller-log time minus capture time, when there is a capture
_LOG_LEAD_RANGE_S = (1.5, 3.0)  # log-only trials: log starts this long before the first analysed strike
_LOG_TAIL_RANGE_S = (0.5, 1.5)  # the log ends this long after the capture (or the last analysed strike)
# Decimals of the logged columns (as gaitstats.simulate._LOG_FORMATS writes them).
_PHASE_DECIMALS = 6
_ANGLE_DECIMALS, _VELOCITY_DECIMALS = 6, 5
_STIFFNESS_DECIMALS, _DAMPING_DECIMALS, _REF_ANGLE_DECIMALS = 4, 5, 6


def _log_clock(
    rng: np.random.Generator, spec: TrialSpec, timing: _Timing, *, capture_end_s: float, has_log: bool,
    has_capture: bool
) -> tuple[float, tuple | None]:
    """Draw where the controller log starts and ends on the capture clock (it ends after the capture's end).

    Returns
    -------
    offset_s : float
        Controller-log time minus capture time, s (0 without both a log and a capture).
    log_span : tuple of float or None
        (start, end) of the log on the capture clock, s; None without a log.
    """
    offset = float(rng.uniform(*_LOG_OFFSET_RANGE_S)) if (has_log and has_capture) else 0.0
    if not has_log:
        return offset, None
    strikes = timing.heel_strike_s
    log_start = -offset if has_capture else strikes[_PRE_CYCLES] - float(rng.uniform(*_LOG_LEAD_RANGE_S))
    log_end = (capture_end_s if has_capture else strikes[_PRE_CYCLES + spec.n_cycles]) + float(
        rng.uniform(*_LOG_TAIL_RANGE_S))
    return offset, (log_start, log_end)


def _controller_log(
    spec: TrialSpec, timing: _Timing, joints: _Joints, *, log_span: tuple, heel_off: float
) -> tuple[dict, tuple]:
    """Sample the controller log (200 Hz): phase, state, heel sensor and the impedance law per joint.

    Parameters
    ----------
    spec : TrialSpec
        The trial (``joints``, ``scheme``).
    timing : _Timing
        From :func:`~gaitstats.simulate.body._timing`.
    joints : _Joints
        From :func:`~gaitstats.simulate.body._joint_trajectories`.
    log_span : tuple of float
        (start, end) of the log on the capture clock, s.
    heel_off : float
        Heel off of the prosthetic foot, stride fraction (the heel sensor reads 1 until shortly after).

    Returns
    -------
    log : dict of str to ndarray
        The log's columns in file order.
    ankle : tuple of ndarray
        (capture time s, angle rad, velocity rad/s, torque N*m) of the ankle, for the truth.
    """
    log_start, log_end = log_span
    n_log = int(np.floor((log_end - log_start) * CONTROLLER_RATE_HZ))
    time_ctrl = np.arange(n_log) / CONTROLLER_RATE_HZ
    time_cap = time_ctrl + log_start
    phase, heel = _controller_phase(timing, time_cap, log_start=log_start, heel_off=heel_off)
    phase = np.round(phase, _PHASE_DECIMALS)
    log = {"time_s": time_ctrl, "phase": phase}
    columns = {}
    angles = {"ankle": joints.ankle.angle_velocity_rad(time_cap), "knee": joints.knee.angle_velocity_rad(time_cap)}
    for joint in spec.joints:
        stiffness, damping, ref = _controller_parameters(spec, joint, phase, joints.ankle_curve, joints.knee_curve)
        theta = np.round(angles[joint][0], _ANGLE_DECIMALS)
        omega = np.round(angles[joint][1], _VELOCITY_DECIMALS)
        stiffness = np.round(stiffness, _STIFFNESS_DECIMALS)
        damping = np.round(damping, _DAMPING_DECIMALS)
        ref = np.round(ref, _REF_ANGLE_DECIMALS)
        torque = published.impedance_torque_Nm(theta, omega, stiffness_Nm_per_rad=stiffness,
                                               damping_Nms_per_rad=damping, ref_angle_rad=ref)
        columns[joint] = (theta, omega, torque, stiffness, damping, ref)
    log["state"] = _controller_state(spec, phase)
    log["heel_contact"] = heel
    for joint, (theta, omega, torque, stiffness, damping, ref) in columns.items():
        log[f"{joint}_angle_rad"] = theta
        log[f"{joint}_velocity_rad_s"] = omega
        log[f"{joint}_torque_Nm"] = torque
        log[f"{joint}_stiffness_Nm_per_rad"] = stiffness
        log[f"{joint}_damping_Nms_per_rad"] = damping
        log[f"{joint}_ref_angle_rad"] = ref
    return log, (time_cap, *columns["ankle"][:3])


def _controller_truth(
    timing: _Timing, ankle: tuple, *, mass: float, offset: float, log_span: tuple, has_capture: bool
) -> dict:
    """Return the truth of the controller log: clock offset and per-cycle peaks from the generating law.

    Parameters
    ----------
    timing : _Timing
        From :func:`~gaitstats.simulate.body._timing`.
    ankle : tuple of ndarray
        (capture time s, angle rad, velocity rad/s, torque N*m) of :func:`_controller_log`.
    mass : float
        Body mass, kg.
    offset : float
        Controller-log time minus capture time, s.
    log_span : tuple of float
        (start, end) of the log on the capture clock, s.
    has_capture : bool
        Whether the trial has a capture (else offset and log start are null).

    Returns
    -------
    dict
    """
    time_cap, theta, omega, torque = ankle
    strikes, stride, toe_off = timing.heel_strike_s, timing.stride_s, timing.toe_off_fraction
    power_W_per_kg = joint_power_W(torque, omega) / mass
    per_cycle = []
    for i in timing.analysed:
        in_cycle = (time_cap >= strikes[i]) & (time_cap < strikes[i + 1])
        in_stance = in_cycle & (time_cap < strikes[i] + toe_off[i] * stride[i])
        per_cycle.append({
            "cycle": int(timing.cycle[i]),
            "peak_ankle_power_W_per_kg": float(power_W_per_kg[in_cycle].max()) if in_cycle.any() else None,
            "peak_dorsiflexion_deg": float(np.rad2deg(theta[in_stance].max())) if in_stance.any() else None,
        })
    return {
        "time_offset_s": offset if has_capture else None,
        "time_offset_definition": "controller-log time minus capture (C3D / treadmill) time",
        "log_start_capture_s": log_span[0] if has_capture else None,
        "heel_strike_latency_s": HEEL_STRIKE_LATENCY_S,
        "heel_contact": "1 from the detected heel strike until heel off",
        "per_cycle_from": "controller-log samples (200 Hz), power = torque x (-velocity) / mass",
        "cycles": per_cycle,
    }
