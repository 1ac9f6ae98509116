"""What the simulator is asked to make: a subject (the fields of ``subject.yaml``) and one trial's specification.

:class:`TrialSpec` names the study, the controller scheme and the walking conditions (speed, slope),
how many cycles to analyse and which files the trial has (controller log, treadmill CSV, C3D); the
presets of :mod:`gaitstats.simulate` list them.  :func:`gaitstats.simulate.trial.simulate_trial`
turns one into data.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Subject", "TrialSpec"]


@dataclass(frozen=True)
class Subject:
    """A simulated subject (the fields of ``subject.yaml``)."""

    id: str
    sex: str
    height_m: float
    mass_kg: float
    group: str
    device_side: str | None
    age_years: float | None = None
    notes: str = ""


@dataclass(frozen=True)
class TrialSpec:
    """What to simulate for one trial.

    ``scheme`` is one of ``level_set`` (section 3.2, ``set_name``), ``continuous`` /
    ``discrete`` (section 3.3), ``slope`` (chapter 4, AMPRO II) or ``passive``
    (microprocessor knee with a passive foot, C3D with model outputs only).
    """

    subject: Subject
    trial_id: str
    study: str
    conditions: dict
    scheme: str
    speed_m_s: float
    n_cycles: int
    files: tuple
    joints: tuple = ("ankle", "knee")
    set_name: str | None = None
    slope_deg: float = 0.0
    lyapunov_rate_per_cycle: float = -0.08
    sync_channel: bool = False
