"""The instrumented split-belt treadmill: two force-plate belts sampled at 1000 Hz.

Each belt carries one foot (belt 1 the left, belt 2 the right, as in the Nexus treadmill file):
the foot's noise-free load of :mod:`gaitstats.simulate.body`, with the moments about the belt's
centre.  A belt records it with 0.2 % cross-talk from the other belt, a constant unloaded offset
per channel (up to 6 N and 1 N*m) and white noise.  The treadmill CSV holds ``time_s`` (0 at the
capture's first frame) and per belt Fx, Fy, Fz (N) and Mx, My, Mz (N*m) in the treadmill frame
(x forward, y left, z up); the C3D holds the same belts as force plates
(:mod:`gaitstats.simulate.vicon`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitstats.simulate.body import _FOOT_LATERAL_M, _foot_forces

__all__ = ["ANALOG_RATE_HZ"]

ANALOG_RATE_HZ = 1000.0  # belt samples per second, Hz (the C3D's analog rate too)
#: Belt under each foot (belt 1 = left, as in the Nexus treadmill file).
_BELT_OF_SIDE = {"left": 1, "right": 2}
_BELT_CENTER_Y_M = 0.25  # belt 1 (left) centred at +0.25 m, belt 2 at -0.25 m; moments are about the centre
_BELT_CROSSTALK = 0.002  # fraction of the other belt's force a belt records
_FORCE_OFFSET_MAX_N = 6.0  # constant unloaded offset per channel, uniform in +-this, N
_FORCE_NOISE_SD_N = (0.8, 0.8, 1.0)  # white noise of Fx, Fy, Fz, N
_MOMENT_OFFSET_MAX_NM = 1.0  # constant offset per moment channel, uniform in +-this, N*m
_MOMENT_NOISE_SD_NM = 0.3  # white noise of the moments, N*m


@dataclass(frozen=True)
class _BeltRecording:
    """One belt's force plate: recorded (offset, cross-talk, noise) and true load, treadmill frame."""

    force_N: np.ndarray  # (n, 3) recorded force
    moment_Nm: np.ndarray  # (n, 3) recorded moment about the belt centre
    true_force_N: np.ndarray  # (n, 3) noise-free force of the foot on this belt
    cop_m: np.ndarray  # (n, 2) noise-free centre of pressure


def _belt_recordings(spec, rng, feet, time_analog, *, side_p, body_weight, stance_shape, heel_ahead_m) -> dict:
    """Load each belt with its foot and record it with cross-talk, a constant offset and white noise.

    Parameters
    ----------
    spec : TrialSpec
        The trial (walking speed moves the CoP back along the belt).
    rng : numpy.random.Generator
        The trial's random stream; per belt: force offset, force noise, moment offset, moment noise.
    feet : dict
        From :func:`~gaitstats.simulate.body._foot_contacts`.
    time_analog : ndarray, shape (n,)
        Analog sample times, s.
    side_p : {'left', 'right'}
        Prosthetic side.
    body_weight : float
        N.
    stance_shape : tuple of ndarray
        (u, vertical BW, anterior BW) of :func:`~gaitstats.simulate.body._stance_force_shape`.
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
