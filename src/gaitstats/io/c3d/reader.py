"""Read a C3D file into SI units: :func:`read_c3d`."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.c3d._params import _strings
from gaitstats.io.c3d._units import _to_si
from gaitstats.io.c3d.events import _events
from gaitstats.io.c3d.forceplatform import _plates_in_file_units
from gaitstats.io.c3d.plates import _analog_units, _plates, _unloaded_offset
from gaitstats.io.c3d.points import _points, _walking_direction
from gaitstats.io.c3d.precheck import check_c3d_file
from gaitstats.io.c3d.trial import C3DTrial

__all__ = ["read_c3d"]


def _read_with_ezc3d(path):
    """ezc3d's reading of a pre-checked file, without its (slow) force-plate extraction.

    The plates are computed by :func:`_plates_in_file_units` from the analog channels.
    """
    import ezc3d  # imported here: importing gaitstats stays light

    try:
        return ezc3d.c3d(str(path))
    except (RuntimeError, OSError, ValueError, IndexError) as exc:
        raise GaitDataError(f"{path}: ezc3d 1.7.2 could not read the file: {exc}") from exc



def read_c3d(path, *, min_cop_force_N=20.0, require_unloaded=True):
    """Read a C3D file into SI units.

    Parameters
    ----------
    path : str or Path
        The C3D file (``.c3d`` or ``.C3D``), Intel or DEC byte order.
    min_cop_force_N : float, optional
        Vertical force below which the centre of pressure is set to NaN, N.
    require_unloaded : bool, optional
        Refuse the file when a loaded plate (:attr:`ForcePlate.loaded`) is never
        unloaded, i.e. :func:`gaitstats.io.treadmill.unloaded_offset` finds no quiet
        level within ±100 N of 0 N: its offset could not be removed and every
        contact threshold would be wrong.  False skips that check.

    Returns
    -------
    C3DTrial
        Markers, model outputs, analogs, force plates and events (see the class).

    Raises
    ------
    GaitDataError
        When :func:`check_c3d_file` refuses the file, when ezc3d cannot read it,
        when a unit parameter holds an unknown unit, or when a loaded plate is never
        unloaded (``require_unloaded``).  The message names the file (and the plate).

    Warns
    -----
    GaitDataWarning
        When the moment unit of a plate had to be decided against ANALOG:UNITS, or
        when the force plates cannot be computed: a plate type ezc3d 1.7.2 does not
        support or inconsistent FORCE_PLATFORM parameters (the trial then has none).
    """
    path = Path(path)
    layout = check_c3d_file(path)
    c3d = _read_with_ezc3d(path)
    params = c3d["parameters"]
    n_frames = int(c3d["data"]["points"].shape[2])
    if n_frames != layout.n_frames:
        raise GaitDataError(f"{path}: the header promises {layout.n_frames} frames but ezc3d read "
                            f"{n_frames}; the file is damaged.")
    analog = np.asarray(c3d["data"]["analogs"][0], dtype=float)
    try:
        platforms = _plates_in_file_units(path, params, analog)
    except GaitDataError as exc:
        warnings.warn(f"{exc} The force plates could not be computed; the trial is read without them.",
                      GaitDataWarning, stacklevel=2)
        platforms = ()
    markers, residuals, outputs, point_labels, length_m = _points(path, c3d, params, layout)

    n_channels = analog.shape[0]
    labels = (_strings(params, "ANALOG", "LABELS") + [f"CH{i + 1}" for i in range(n_channels)])[:n_channels]
    raw_units = _analog_units(params, n_channels)
    plates, moment_units = _plates(path, c3d, params, platforms, labels, raw_units, length_m, markers,
                                   min_cop_force_N)
    if require_unloaded:
        for plate in plates:
            if plate.loaded:
                _unloaded_offset(plate, source=f"{path}: plate {plate.number}")
    analogs, analog_units = {}, {}
    for i, (label, unit) in enumerate(zip(labels, raw_units)):
        unit = moment_units.get(i, unit)
        si = _to_si(unit)
        key = label if label not in analogs else f"{label}#{i + 1}"
        analogs[key] = analog[i] * si[0] if si else analog[i].copy()
        analog_units[key] = si[1] if si else unit

    manufacturer = {name.lower(): " ".join(_strings(params, "MANUFACTURER", name))
                    for name in ("COMPANY", "SOFTWARE", "VERSION_LABEL")
                    if _strings(params, "MANUFACTURER", name)}
    vertical = plates[0].vertical_axis if plates else 2
    direction, rule = _walking_direction(markers, plates, vertical)
    return C3DTrial(
        path=path,
        point_rate_hz=float(c3d["header"]["points"]["frame_rate"]),
        analog_rate_hz=float(c3d["header"]["analogs"]["frame_rate"]),
        n_frames=n_frames,
        first_frame=int(c3d["header"]["points"]["first_frame"]) + 1,
        markers=markers, residuals=residuals, model_outputs=outputs, point_labels=point_labels,
        analogs=analogs, analog_units=analog_units, force_plates=plates,
        events=_events(params, layout), manufacturer=manufacturer,
        subjects=tuple(n for n in _strings(params, "SUBJECTS", "NAMES") if n),
        processor=layout.processor, walking_direction=direction, walking_direction_rule=rule,
    )


