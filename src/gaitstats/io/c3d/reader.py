"""Read a C3D file into SI units: :func:`read_c3d`."""

from __future__ import annotations

import subprocess
import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.c3d._params import _param, _strings
from gaitstats.io.c3d._units import _to_si
from gaitstats.io.c3d.events import _events
from gaitstats.io.c3d.forceplatform import _plates_in_file_units
from gaitstats.io.c3d.model_outputs import model_output_units, processing_body_mass_kg
from gaitstats.io.c3d.plates import _analog_units, _plates, _unloaded_offset
from gaitstats.io.c3d.points import _points, _walking_direction
from gaitstats.io.c3d.precheck import check_c3d_file
from gaitstats.io.c3d.trial import C3DTrial

__all__ = ["read_c3d"]

#: Seconds the child process may take to read a risky file before it is taken to hang.
_PROBE_TIMEOUT_S = 60.0
#: Address space the child process may use: this much plus 64 bytes per byte of the file.
#: A damaged parameter section can make ezc3d 1.7.2 allocate tens of GB before it
#: gives up; with the cap it gives up at once (std::bad_alloc).
_PROBE_MEMORY_BYTES = 2 * 2**30
_PROBE_CODE = """
import sys
try:
    import resource
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    limit = int(sys.argv[2]) if hard == resource.RLIM_INFINITY else min(int(sys.argv[2]), hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
except (ImportError, ValueError, OSError):
    pass
import ezc3d
ezc3d.c3d(sys.argv[1])
"""


def _read_with_ezc3d(path):
    """ezc3d's reading of a pre-checked file, without its (slow) force-plate extraction.

    The plates are computed by :func:`_plates_in_file_units` from the analog channels.
    """
    import ezc3d  # imported here: importing gaitstats stays light

    try:
        return ezc3d.c3d(str(path))
    except (RuntimeError, OSError, ValueError, IndexError) as exc:
        raise GaitDataError(f"{path}: ezc3d 1.7.2 could not read the file: {exc}") from exc


def _probe_with_ezc3d(path, risks):
    """Read a risky file with ezc3d in a child process; GaitDataError unless ezc3d reads it there.

    ezc3d is deterministic, so a file the child reads is then read in this process.  The
    child gets :data:`_PROBE_TIMEOUT_S` seconds and an address space of
    :data:`_PROBE_MEMORY_BYTES` plus 64 bytes per byte of the file.
    """
    why = risks[0].split(": ", 1)[-1]
    if "re-export" not in why.lower():
        why += " Re-export the file."
    memory = _PROBE_MEMORY_BYTES + 64 * path.stat().st_size
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE_CODE, str(path), str(memory)], capture_output=True,
                              text=True, timeout=_PROBE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise GaitDataError(f"{path}: ezc3d 1.7.2 did not finish reading the file within {_PROBE_TIMEOUT_S:g} s "
                            f"(it hangs): {why}") from None
    if done.returncode == 0:
        return
    if done.returncode < 0:
        raise GaitDataError(f"{path}: ezc3d 1.7.2 crashes reading the file (signal {-done.returncode}): {why}")
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    last = lines[-1] if lines else "no message"
    if "bad_alloc" in last or "MemoryError" in last:
        last = f"it asked for more than {memory / 2**30:.1f} GiB of memory, {last}"
    raise GaitDataError(f"{path}: ezc3d 1.7.2 cannot read the file ({last}): {why}")


def _analog_array(c3d, params):
    """Analog channels as ezc3d reads them, shape (n_channels, n_samples); NaN where it read past SCALE/OFFSET."""
    data = np.asarray(c3d["data"]["analogs"], dtype=float)
    analog = data[0] if data.shape[0] else np.empty((0, 0))
    if not analog.shape[0] or any(group == "SHADOW" for group in params):
        return analog
    for name in ("SCALE", "OFFSET"):
        n_values = len(np.ravel(_param(params, "ANALOG", name, [])))
        k = 2
        while _param(params, "ANALOG", f"{name}{k}") is not None:
            n_values += len(np.ravel(_param(params, "ANALOG", f"{name}{k}")))
            k += 1
        if n_values < analog.shape[0]:
            analog = analog.copy()
            analog[n_values:] = np.nan  # the pre-check's problems say so
    return analog


def _n_frames(path, c3d, layout, strict, note):
    """Stored point frames: ezc3d's, or the header's when no frame holds data (no points, no analogs)."""
    n_frames = int(c3d["data"]["points"].shape[2])
    if n_frames == 0 and c3d["data"]["points"].shape[1] == 0 and not np.size(c3d["data"]["analogs"]):
        return max(layout.n_frames, 0)
    if n_frames != layout.n_frames:
        message = f"{path}: the header promises {layout.n_frames} frames but ezc3d read {n_frames}; the file is damaged."
        if strict:
            raise GaitDataError(message)
        note(message + " The frames ezc3d read are used.")
    return n_frames


def _check_unloaded(plates, *, path, strict, note):
    """Every loaded plate must have an unloaded level near 0 N (see ``require_unloaded``)."""
    for plate in plates:
        if not plate.loaded:
            continue
        try:
            _unloaded_offset(plate, source=f"{path}: plate {plate.number}")
        except GaitDataError as exc:
            if strict:
                raise
            note(str(exc))


def _analog_dict(analog, labels, raw_units, moment_units):
    """{label: channel in SI} and {label: unit}; a repeated label gets ``#<channel number>``."""
    analogs, analog_units = {}, {}
    for i, (label, unit) in enumerate(zip(labels, raw_units)):
        unit = moment_units.get(i, unit)
        si = _to_si(unit)
        key = label if label not in analogs else f"{label}#{i + 1}"
        analogs[key] = analog[i] * si[0] if si else analog[i].copy()
        analog_units[key] = si[1] if si else unit
    return analogs, analog_units


def _declared_plate_types(params):
    used = np.ravel(_param(params, "FORCE_PLATFORM", "USED", []))
    n_used = int(used[0]) if used.size else 0
    types = [int(t) for t in np.ravel(_param(params, "FORCE_PLATFORM", "TYPE", []))
             if np.issubdtype(np.asarray(t).dtype, np.number)]
    return tuple(types[: max(n_used, 0)])


def _ezc3d_read(path, *, strict, note):
    """Pre-check, probe when risky, read with ezc3d; returns (layout, ezc3d c3d)."""
    layout = check_c3d_file(path, strict=strict)
    for message in layout.problems + layout.notes:
        note(message)
    if layout.risks:
        _probe_with_ezc3d(path, layout.risks)
    return layout, _read_with_ezc3d(path)


def read_c3d(path, *, min_cop_force_N=20.0, require_unloaded=True, strict=True, model_outputs_per_kg="auto"):
    """Read a C3D file into SI units.

    Parameters
    ----------
    path : str or Path
        The C3D file (``.c3d`` or ``.C3D``), Intel or DEC byte order.
    min_cop_force_N : float, optional
        Vertical force below which the centre of pressure is set to NaN, N.
    require_unloaded : bool, optional
        Check that every loaded plate (:attr:`ForcePlate.loaded`) is unloaded at some
        point, i.e. :func:`gaitstats.io.treadmill.unloaded_offset` finds a quiet level
        within ±100 N of 0 N: otherwise its offset could not be removed and every
        contact threshold would be wrong.  False skips that check.
    strict : bool, optional
        True (for analysis): refuse the file for any value that is doubtful for
        analysis (:attr:`C3DLayout.problems`, an unknown unit, a plate never
        unloaded).  False (``gaitstats inspect``): read what ezc3d 1.7.2 reads and
        give each of those as a :class:`GaitDataWarning`, with what was assumed.
    model_outputs_per_kg : {"auto", True, False}, optional
        Whether the moment and power model outputs are per kg of body mass (config
        ``c3d.model_outputs_per_kg``).  ``"auto"``: per kg, as Vicon's models write them,
        unless a value is too large to be (:mod:`gaitstats.io.c3d.model_outputs`).

    Returns
    -------
    C3DTrial
        Markers, model outputs, analogs, force plates and events (see the class);
        :attr:`C3DTrial.warnings` lists every warning given.

    Raises
    ------
    GaitDataError
        When ezc3d 1.7.2 cannot read the file (or would crash or hang on it, which is
        tried in a child process), and, with ``strict``, for the first doubtful value.
        The message names the file (and the plate or parameter).

    Warns
    -----
    GaitDataWarning
        For odd parameters (which one, what was found, what was assumed), when the
        moment unit of a plate had to be decided against ANALOG:UNITS, or when the
        force plates cannot be computed (the trial then has none).
    """
    path = Path(path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        trial = _read(path, min_cop_force_N=min_cop_force_N, require_unloaded=require_unloaded, strict=strict,
                      per_kg=_per_kg_setting(model_outputs_per_kg, path))
    for w in caught:
        warnings.warn(w.message, w.category, stacklevel=2)
    return replace(trial, warnings=tuple(str(w.message) for w in caught if issubclass(w.category, GaitDataWarning)))


def _per_kg_setting(value, path):
    if value == "auto":
        return None
    if isinstance(value, bool):
        return value
    raise GaitDataError(f"{path}: model_outputs_per_kg must be 'auto', true or false (config "
                        f"c3d.model_outputs_per_kg); found {value!r}.")


def _note(message):
    warnings.warn(message, GaitDataWarning, stacklevel=2)


def _read(path, *, min_cop_force_N, require_unloaded, strict, per_kg):
    """:func:`read_c3d` without the collection of its warnings."""
    note = _note
    layout, c3d = _ezc3d_read(path, strict=strict, note=note)
    params = c3d["parameters"]
    n_frames = _n_frames(path, c3d, layout, strict, note)
    analog = _analog_array(c3d, params)
    try:
        platforms = _plates_in_file_units(path, params, analog)
    except GaitDataError as exc:
        note(f"{exc} The force plates could not be computed; the trial is read without them.")
        platforms = ()
    markers, residuals, outputs, point_labels, length_m = _points(path, c3d, params, layout, strict=strict)
    output_units, notes = model_output_units(outputs, per_kg=per_kg, path=path)
    for message in notes:
        note(message)
    n_channels = analog.shape[0]
    labels = (_strings(params, "ANALOG", "LABELS") + [f"CH{i + 1}" for i in range(n_channels)])[:n_channels]
    raw_units = _analog_units(params, n_channels)
    plates, moment_units = _plates(path, c3d, params, platforms, labels, raw_units, length_m, markers,
                                   min_cop_force_N, strict=strict)
    if require_unloaded:
        _check_unloaded(plates, path=path, strict=strict, note=note)
    analogs, analog_units = _analog_dict(analog, labels, raw_units, moment_units)
    manufacturer = {name.lower(): " ".join(_strings(params, "MANUFACTURER", name))
                    for name in ("COMPANY", "SOFTWARE", "VERSION_LABEL")
                    if _strings(params, "MANUFACTURER", name)}
    direction, rule = _walking_direction(markers, plates, plates[0].vertical_axis if plates else 2)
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
        declared_plate_types=_declared_plate_types(params),
        model_output_units=output_units, body_mass_kg=processing_body_mass_kg(params),
    )
