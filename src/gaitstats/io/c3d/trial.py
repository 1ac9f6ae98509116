"""The trial :func:`gaitstats.io.c3d.read_c3d` returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["C3DTrial"]


@dataclass(frozen=True)
class C3DTrial:
    """Everything gaitstats uses from one C3D file, in SI units.

    Attributes
    ----------
    path : Path
        The file read.
    point_rate_hz, analog_rate_hz : float
        Sampling rates, Hz.
    n_frames : int
        Number of stored point frames.
    first_frame : int
        1-based number of the first stored frame within the capture.
    markers : dict of str to ndarray, shape (n_frames, 3)
        Marker trajectories (every POINT entry that is not a model output), m;
        NaN where the residual is negative (gap).  Keys are labels with the
        subject prefix removed (see ``point_labels``).
    residuals : dict of str to ndarray, shape (n_frames,)
        POINT residuals of the same entries, in the file's length unit converted to m
        (-1 marks a gap).
    model_outputs : dict of str to dict of str to ndarray, shape (n_frames, 3)
        ``{"angles": ..., "forces": ..., "moments": ..., "powers": ...}`` from
        POINT:ANGLES/FORCES/MOMENTS/POWERS, in rad, N, N·m (or N·m/kg) and W (or W/kg):
        ``model_output_units`` says which.
    model_output_units : dict of str to str
        Unit of the moments and powers: ``"N*m/kg"`` and ``"W/kg"`` when they are per kg
        of body mass, as Plug-in Gait, pyCGM2 and Nexus write them although the unit
        parameters say N·mm and W (:mod:`gaitstats.io.c3d.model_outputs`), else ``"N*m"``, ``"W"``.
    body_mass_kg : float or None
        PROCESSING:Bodymass, kg: the mass the per-kg model outputs were divided by.
    point_labels : dict of str to str
        Prefix-stripped label -> the file's original POINT label.
    analogs : dict of str to ndarray, shape (n_analog_samples,)
        Analog channels after ezc3d's OFFSET/SCALE/GEN_SCALE, converted to SI when
        the unit is known.
    analog_units : dict of str to str
        Unit of each entry of ``analogs`` after conversion (``"N"``, ``"N*m"``, ``"V"``,
        or the file's spelling when unknown).
    force_plates : tuple of ForcePlate
    events : tuple of (str, str, float)
        ``(context, label, time_s)`` sorted by time; header-block events have context
        ``"Header"``.  Times count from the start of the capture (docs/c3d-reader.md).
    manufacturer : dict of str to str
        MANUFACTURER:COMPANY/SOFTWARE/VERSION_LABEL when present.
    subjects : tuple of str
        SUBJECTS:NAMES.
    processor : str
        ``"Intel"`` or ``"DEC"``.
    walking_direction : ndarray, shape (3,) or None
        Unit vector of walking in the lab frame, None when it cannot be told.
    walking_direction_rule : str
        How ``walking_direction`` was found (docs/c3d-reader.md).
    declared_plate_types : tuple of int
        FORCE_PLATFORM:TYPE of the FORCE_PLATFORM:USED plates, as the file declares them
        (also those that could not be computed and are missing from ``force_plates``).
    warnings : tuple of str
        Every warning given while reading (odd parameters, and what was assumed).
    """

    path: Path
    point_rate_hz: float
    analog_rate_hz: float
    n_frames: int
    first_frame: int
    markers: dict = field(repr=False)
    residuals: dict = field(repr=False)
    model_outputs: dict = field(repr=False)
    point_labels: dict = field(repr=False)
    analogs: dict = field(repr=False)
    analog_units: dict = field(repr=False)
    force_plates: tuple = field(repr=False)
    events: tuple
    manufacturer: dict
    subjects: tuple
    processor: str
    walking_direction: np.ndarray | None
    walking_direction_rule: str
    declared_plate_types: tuple = ()
    warnings: tuple = field(default=(), repr=False)
    model_output_units: dict = field(default_factory=dict, repr=False)
    body_mass_kg: float | None = None

    @property
    def analog_ratio(self):
        """Analog samples per point frame (0 when the file gives no point rate)."""
        if not self.point_rate_hz > 0:
            return 0
        return int(round(self.analog_rate_hz / self.point_rate_hz))

    @property
    def point_time_s(self):
        """Capture time of each point frame, s; shape (n_frames,); NaN when the file gives no rate."""
        if not self.point_rate_hz > 0:
            return np.full(self.n_frames, np.nan)
        return (self.first_frame - 1 + np.arange(self.n_frames)) / self.point_rate_hz

    @property
    def analog_time_s(self):
        """Capture time of each analog sample, s; shape (n_frames * analog_ratio,)."""
        n = self.n_frames * self.analog_ratio
        if not self.analog_rate_hz > 0:
            return np.full(n, np.nan)
        return ((self.first_frame - 1) * self.analog_ratio + np.arange(n)) / self.analog_rate_hz

    @property
    def vertical_axis(self):
        """Lab vertical axis (0, 1 or 2) from the first plate, or None without plates."""
        return self.force_plates[0].vertical_axis if self.force_plates else None


