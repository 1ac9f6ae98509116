"""Reader for the prosthesis controller log (AMPRO II, docs/raw-data.md §3.3).

The log holds the controller clock ``time_s``, the gait-phase estimate ``phase``, the
finite-state-machine ``state``, the heel sensor ``heel_contact`` and, per joint, the angle,
velocity, commanded torque and the impedance parameters K, D and θ_ref (thesis eq. 3.1).
The ankle columns are required; the knee columns are optional as a group (thesis §3.2
drove the knee with a separate controller, so those logs have ankle columns only).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.io._table import _join, emit_warnings, read_log_table

__all__ = ["ControllerLog", "JOINT_QUANTITIES", "read_controller_log"]

#: Per-joint column suffixes (with their unit), docs §3.3.
JOINT_QUANTITIES = (
    "angle_rad",
    "velocity_rad_s",
    "torque_Nm",
    "stiffness_Nm_per_rad",
    "damping_Nms_per_rad",
    "ref_angle_rad",
)
_BASE_COLUMNS = ("time_s", "phase", "state", "heel_contact")
_KIND = "controller_log"
#: Rounding slack when checking that ``phase`` lies in [0, 1] and ``state`` is an integer.
_SLACK = 1e-9


def _joint_columns(joint: str) -> list[str]:
    return [f"{joint}_{quantity}" for quantity in JOINT_QUANTITIES]


@dataclass(frozen=True)
class ControllerLog:
    """A checked controller log.

    Attributes
    ----------
    path : pathlib.Path
        The file that was read.
    data : pandas.DataFrame
        Columns ``time_s`` (s, controller clock), ``phase`` (float, 0-1), ``state`` (int64),
        ``heel_contact`` (int64, 0 or 1) and ``<joint>_<quantity>`` for each joint in
        ``joints`` (SI units, see :data:`JOINT_QUANTITIES`).
    joints : tuple of str
        The joints logged: ``("ankle",)`` or ``("ankle", "knee")``.
    rate_hz_measured : float
        Sampling rate measured over the time span (sample steps / duration), Hz.
    warnings : tuple of str
        Messages of the warnings issued while reading.
    """

    path: Path
    data: pd.DataFrame
    joints: tuple[str, ...]
    rate_hz_measured: float
    warnings: tuple[str, ...]

    @property
    def time_s(self) -> np.ndarray:
        """Controller clock, s, shape (n,)."""
        return self.data["time_s"].to_numpy()

    @property
    def heel_contact(self) -> np.ndarray:
        """Heel sensor, 1 = loaded, 0 = unloaded, shape (n,)."""
        return self.data["heel_contact"].to_numpy()

    def signals(self) -> pd.DataFrame:
        """The log as a signal table in the names every source shares (SI, controller clock).

        The commanded torque is the joint's internal moment (``<joint>_moment_Nm``,
        :mod:`gaitstats.conventions`: plantarflexor / extensor positive); angles,
        velocities, K, D and the reference angle keep their names; ``phase``, ``state``
        and ``heel_contact`` follow.
        """
        data = self.data
        out = {"time_s": data["time_s"].to_numpy(dtype=float)}
        for joint in self.joints:
            for quantity in JOINT_QUANTITIES:
                name = f"{joint}_{quantity}".replace("_torque_Nm", "_moment_Nm")
                out[name] = data[f"{joint}_{quantity}"].to_numpy(dtype=float)
        for col in ("phase", "state", "heel_contact"):
            out[col] = data[col].to_numpy()
        return pd.DataFrame(out)


def _bad_rows(path: Path, column: str, mask: np.ndarray, values: np.ndarray,
              line_numbers: np.ndarray, expected: str, fix: str) -> None:
    if mask.any():
        rows = np.flatnonzero(mask)
        where = _join(f"line {line_numbers[i]} ({values[i]:g})" for i in rows)
        raise GaitDataError(
            f"{path}: column '{column}' expected {expected}; found {rows.size} other "
            f"value(s) at {where}. {fix}"
        )


def _state_problem(path: Path, state: np.ndarray, line_numbers: np.ndarray, states) -> None:
    """Refuse states outside the declared finite-state machine, naming them and the likely cause."""
    declared = sorted(int(k) for k in states)
    outside = ~np.isin(state, declared)
    if not outside.any():
        return
    found = sorted(int(k) for k in np.unique(state))
    odd = sorted(int(k) for k in np.unique(state[outside]))
    first = int(np.flatnonzero(outside)[0])
    shifts = [k for k in (1, -1) if set(v - k for v in found) <= set(declared)]
    if shifts:
        cause = (f"the states are numbered from {min(declared) + shifts[0]}, not {min(declared)} "
                 f"(every state shifted by {shifts[0]:+d}); subtract {shifts[0]} from the column")
    elif len(found) > 2 * len(declared):
        cause = ("the column holds another quantity (a counter, a sensor or a mode code), not the "
                 "finite-state-machine state; check the column mapping (controller_log.rename)")
    else:
        cause = ("the controller ran another state machine than the one declared; declare its states "
                 "under controller_log.states in config/config.yaml, or check the column mapping")
    raise GaitDataError(
        f"{path}: column 'state' expected the controller's declared finite-state-machine states {declared} "
        f"(config {_KIND}.states); found {int(outside.sum())} sample(s) in state(s) {odd} (all states found: "
        f"{found}), the first at line {line_numbers[first]}. Likely cause: {cause}."
    )


def _phase_reset_problem(path: Path, phase: np.ndarray, contact: np.ndarray, line_numbers: np.ndarray) -> None:
    """Refuse a gait phase that never resets while the heel sensor shows heel strikes.

    The phase variable is initialised at each heel-strike detection (thesis §4.2), so it drops
    from near 1 to near 0 once per stride (:func:`gaitstats.signals.events.phase_reset_times_s`);
    two or more heel strikes of the sensor (rising edges of ``heel_contact``) with no drop mean
    that the column does not hold the controller's phase.
    """
    strikes = int(np.count_nonzero(np.diff(contact) > 0.5))
    resets = int(np.count_nonzero(np.diff(phase) < -0.5))
    if strikes < 2 or resets:
        return
    rising = bool(np.all(np.diff(phase) >= -_SLACK))
    shape = (f"it rises from {phase[0]:.3g} to {phase[-1]:.3g} over the whole log" if rising
             else f"it stays between {np.min(phase):.3g} and {np.max(phase):.3g}")
    raise GaitDataError(
        f"{path}: column 'phase' never resets (no drop by more than half a stride in lines "
        f"{line_numbers[0]}-{line_numbers[-1]}), but column heel_contact shows {strikes} heel strikes; expected the "
        f"gait phase to restart at 0 at each heel strike (thesis §4.2). Found: {shape}. Likely cause: the column "
        "holds a time or a progress that is not reset at heel strike (a normalised time, or a phase estimator that "
        "was not re-initialised); export the controller's phase variable."
    )


def read_controller_log(
    path,
    *,
    rate_hz: float = 200.0,
    rate_tolerance_pct: float = 1.0,
    rename: Mapping[str, str] | None = None,
    scale: Mapping[str, float] | None = None,
    states=None,
) -> ControllerLog:
    """Read and check a controller log (``controller_log`` kind).

    Parameters
    ----------
    path : str or pathlib.Path
        ``.csv`` or ``.csv.gz`` file with the columns of docs/raw-data.md §3.3.
    rate_hz : float, optional
        Declared sampling rate, Hz (config ``controller_log.rate_hz``).
    rate_tolerance_pct : float, optional
        Accepted deviation of the measured rate, % (``controller_log.rate_tolerance_pct``).
    rename, scale : mapping, optional
        Config ``controller_log.rename`` (lab name -> gaitstats name) and
        ``controller_log.scale`` (gaitstats name -> factor to SI), applied in that order.
    states : sequence of int, optional
        The controller's declared finite-state-machine states (config ``controller_log.states``);
        None: not declared, any integer state is accepted.

    Returns
    -------
    ControllerLog
        The log with ``state`` and ``heel_contact`` as integers.

    Raises
    ------
    GaitDataError
        Everything :func:`gaitstats.io._table.read_log_table` refuses; a knee group with
        some columns missing; a non-integer or missing ``state``, or one outside ``states``; a
        ``heel_contact`` other than 0 or 1; a ``phase`` outside [0, 1]; a ``phase`` that never
        resets although the heel sensor shows two or more heel strikes.

    Warns
    -----
    GaitDataWarning
        Dropped damaged lines, time gaps and runs of missing joint values (``nan``), only
        when the log is accepted.
    """
    required = list(_BASE_COLUMNS) + _joint_columns("ankle")
    knee = _joint_columns("knee")
    table = read_log_table(path, kind=_KIND, required=required, optional=knee,
                           rate_hz=rate_hz, rate_tolerance_pct=rate_tolerance_pct,
                           rename=rename, scale=scale, warn=False)
    data = table.data
    path = table.path
    lines = table.line_numbers
    present = [name for name in knee if name in data.columns]
    if present and len(present) < len(knee):
        absent = [name for name in knee if name not in data.columns]
        raise GaitDataError(
            f"{path}: the knee columns are incomplete: found {present}, missing {absent}. "
            f"Expected all of {knee} or none. Map them under {_KIND}.rename in "
            "config/config.yaml, or remove the partial knee columns."
        )
    joints = ("ankle", "knee") if present else ("ankle",)

    state = data["state"].to_numpy()
    _bad_rows(path, "state", ~np.isfinite(state) | (np.abs(state - np.round(state)) > _SLACK),
              state, lines, "an integer finite-state-machine state (1-4 stance, 0 swing)",
              "Check that the column holds the state number.")
    contact = data["heel_contact"].to_numpy()
    _bad_rows(path, "heel_contact", ~np.isin(contact, (0.0, 1.0)), contact, lines,
              "0 (unloaded) or 1 (loaded)",
              f"Threshold an analog heel sensor before logging, or scale it with "
              f"{_KIND}.scale.")
    phase = data["phase"].to_numpy()
    _bad_rows(path, "phase", ~((phase >= -_SLACK) & (phase <= 1.0 + _SLACK)), phase, lines,
              "a gait-phase estimate in [0, 1]",
              f"A phase in % needs {_KIND}.scale: {{phase: 0.01}}.")

    if states is not None:
        _state_problem(path, np.round(state).astype(np.int64), lines, states)
    _phase_reset_problem(path, phase, contact, lines)

    data = data.copy()
    data["state"] = np.round(state).astype(np.int64)
    data["heel_contact"] = contact.astype(np.int64)
    data["phase"] = np.clip(phase, 0.0, 1.0)
    emit_warnings(table.warnings)
    return ControllerLog(path=path, data=data, joints=joints,
                         rate_hz_measured=table.rate_hz_measured, warnings=table.warnings)
