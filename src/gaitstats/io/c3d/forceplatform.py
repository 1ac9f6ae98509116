"""Force platforms computed from the analog channels with the semantics of ezc3d 1.7.2, in file units.

ezc3d's ``extract_forceplat_data=True`` builds the plates sample by sample in Python (about
90 % of the read time of the demo files); this module computes the same numbers, vectorised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.io.c3d._params import _param

__all__ = []

# Reference for the semantics: ezc3d 1.7.2, ezc3d::Modules::ForcePlatform in
# src/modules/ForcePlatforms.cpp (the wheel installs it under .venv/src/modules/), and
# the ezc3d Python wrapper (ezc3d/__init__.py, class PlatForm), which only copies the
# C++ results frame by frame.  ezc3d converts no units: forces are in the units of the
# force channels, moments in those of the moment channels, corners and origin in
# POINT:UNITS.  Products are summed in the order ezc3d's Matrix33/Matrix66/Vector3d
# operators sum them, so the results equal ezc3d's bit for bit on the files tested.

#: Analog channels per plate of each FORCE_PLATFORM:TYPE (rows of FORCE_PLATFORM:CHANNEL used).
_PLATE_CHANNELS = {1: 6, 2: 6, 3: 8, 4: 6}


#: FORCE_PLATFORM:TYPE values whose force and moment ezc3d 1.7.2 computes.
_EZC3D_PLATE_TYPES = (1, 2, 3, 4)


@dataclass(frozen=True)
class _PlateInFileUnits:
    """One plate as ezc3d 1.7.2 (``extract_forceplat_data=True``) computes it, in the file's units.

    Attributes
    ----------
    type : int
        FORCE_PLATFORM:TYPE (1, 2, 3 or 4).
    corners : ndarray, shape (4, 3)
        FORCE_PLATFORM:CORNERS, lab frame, POINT:UNITS.
    origin : ndarray, shape (3,)
        FORCE_PLATFORM:ORIGIN after ezc3d's rules (x and y set to 0 for type 1, the vector
        negated when its z is positive), plate frame, POINT:UNITS.
    force : ndarray, shape (n_samples, 3)
        Plate force rotated into the lab frame, units of the force channels.
    moment : ndarray, shape (n_samples, 3)
        Plate moment rotated into the lab frame, units of the moment channels (ezc3d:
        FORCE_PLATFORM:UNITS x POINT:UNITS); types 2-4: about the point the sensor
        moment is moved to by ``force x origin``.
    channels : tuple of int
        The plate's analog channels from FORCE_PLATFORM:CHANNEL, 1-based, checked against
        the file's analog channels (6, or 8 for type 3).
    """

    type: int
    channels: tuple
    corners: np.ndarray
    origin: np.ndarray
    force: np.ndarray
    moment: np.ndarray


def _cross(a, b):
    """Cross product of (..., 3) arrays, with ezc3d's ``Vector3d::cross`` component formulas."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def _matrix_times_rows(matrix, rows):
    """``matrix @ row`` for every row, summed left to right as ezc3d's fixed-size products.

    Parameters
    ----------
    matrix : ndarray, shape (m, k)
    rows : ndarray, shape (n_samples, k)

    Returns
    -------
    ndarray, shape (n_samples, m)
    """
    out = np.empty((rows.shape[0], matrix.shape[0]))
    for i in range(matrix.shape[0]):
        total = matrix[i, 0] * rows[:, 0]
        for j in range(1, matrix.shape[1]):
            total = total + matrix[i, j] * rows[:, j]
        out[:, i] = total
    return out


def _plate_rotation(corners, *, source):
    """Plate-to-lab rotation that ezc3d builds from the corners (``computePfReferenceFrame``).

    Parameters
    ----------
    corners : ndarray, shape (4, 3)
        FORCE_PLATFORM:CORNERS of one plate, lab frame, any length unit.
    source : str
        Prefix naming the file and plate in the error message.

    Returns
    -------
    ndarray, shape (3, 3)
        Columns: the plate's x axis (corner 1 - corner 2), y axis (made orthogonal to x
        in the plane of corners 1, 2 and 4) and z axis (x cross (corner 1 - corner 4)),
        unit vectors in the lab frame.

    Raises
    ------
    GaitDataError
        When the corners span no plane (ezc3d would return NaN).
    """
    x = corners[0] - corners[1]
    z = _cross(x, corners[0] - corners[3])
    y = _cross(z, x)
    axes = []
    for axis in (x, y, z):
        norm = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
        if not (math.isfinite(norm) and norm > 0.0):
            raise GaitDataError(
                f"{source}: FORCE_PLATFORM:CORNERS span no plane (corners 1-2 and 1-4 are parallel, "
                f"of zero length or not finite: {corners.tolist()}); expected the four corners of the "
                "plate surface. Correct the plate corners in the capture software and re-export the file.")
        axes.append(axis * (1.0 / norm))
    return np.column_stack(axes)


def _fp_values(params, name, *, integer, source, expected):
    """Values of FORCE_PLATFORM:<name> in file order (first dimension fastest) and its dimensions.

    ezc3d 1.7.2 reads TYPE and CHANNEL only as integers and CORNERS, ORIGIN and
    CAL_MATRIX only as floats (an empty parameter is accepted either way).

    Raises
    ------
    GaitDataError
        When the parameter is missing or holds the wrong data type.
    """
    if name not in params.get("FORCE_PLATFORM", {}):
        raise GaitDataError(f"{source}: FORCE_PLATFORM:{name} is missing; expected {expected}.")
    value = np.asarray(params["FORCE_PLATFORM"][name]["value"])
    kind = "i" if integer else "f"
    if value.size and value.dtype.kind != kind:
        found = {"i": "integers", "f": "floats"}.get(value.dtype.kind, "text")
        raise GaitDataError(f"{source}: FORCE_PLATFORM:{name} holds {found}; expected {expected}, "
                            f"stored as {'integers' if integer else 'floats'} (ezc3d 1.7.2 reads no other "
                            "type). Re-export the file.")
    return value.ravel(order="F"), value.shape


def _plate_type(params, k, *, source):
    """FORCE_PLATFORM:TYPE of plate ``k`` (0-based); GaitDataError unless ezc3d 1.7.2 supports it."""
    types, _ = _fp_values(params, "TYPE", integer=True, source=source,
                          expected="one plate type per used plate")
    if types.size < k + 1:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:TYPE has {types.size} values; expected one per "
                            f"used plate (at least {k + 1}).")
    plate_type = int(types[k])
    if plate_type not in _EZC3D_PLATE_TYPES:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:TYPE is {plate_type}; expected 1, 2, 3 or 4 (the "
                            "plate types ezc3d 1.7.2 computes).")
    return plate_type


def _plate_corners(params, k, *, source):
    """FORCE_PLATFORM:CORNERS of plate ``k``, shape (4, 3), lab frame, POINT:UNITS."""
    values, _ = _fp_values(params, "CORNERS", integer=False, source=source,
                           expected="12 values per plate (x, y, z of its 4 corners)")
    if values.size < 12 * (k + 1):
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CORNERS has {values.size} values; expected 12 per "
                            f"plate (x, y, z of its 4 corners), at least {12 * (k + 1)}.")
    return values[12 * k : 12 * (k + 1)].reshape(4, 3).astype(float)


def _plate_origin(params, k, plate_type, *, source):
    """FORCE_PLATFORM:ORIGIN of plate ``k`` after ezc3d's rules, shape (3,), plate frame, POINT:UNITS.

    ezc3d 1.7.2 sets x and y to 0 for type 1 and negates the vector of types 1-4 when its
    z is positive (see docs/c3d-reader.md).
    """
    values, _ = _fp_values(params, "ORIGIN", integer=False, source=source,
                           expected="3 values per plate (x, y, z)")
    if values.size < 3 * (k + 1):
        raise GaitDataError(f"{source}: FORCE_PLATFORM:ORIGIN has {values.size} values; expected 3 per "
                            f"plate (x, y, z), at least {3 * (k + 1)}.")
    origin = values[3 * k : 3 * (k + 1)].astype(float)
    if plate_type == 1:
        origin[:2] = 0.0
    return -origin if origin[2] > 0.0 else origin


def _plate_cal_matrix(params, k, plate_type, *, source):
    """6 x 6 FORCE_PLATFORM:CAL_MATRIX of a type-4 plate ``k``; None for the other types.

    As ezc3d 1.7.2: the parameter must exist for types 1, 3 and 4 (only type 4 uses it);
    ``CAL_MATRIX[i, j, k]`` multiplies channel ``j`` into output ``i``; an empty matrix
    of a type-4 plate is the identity (Motion Analysis files).
    """
    expected = f"a 6 x 6 matrix per plate (dimensions [6, 6, n] with n >= {k + 1})"
    fp = params.get("FORCE_PLATFORM", {})
    if "CAL_MATRIX" not in fp and plate_type == 2:
        return None
    if "CAL_MATRIX" not in fp:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CAL_MATRIX is missing; expected {expected} for a "
                            f"type-{plate_type} plate (ezc3d 1.7.2 requires it).")
    dims = np.shape(fp["CAL_MATRIX"]["value"])
    if len(dims) < 3 or dims[2] <= k:
        if plate_type != 4:
            return None
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CAL_MATRIX has dimensions {list(dims)}; expected "
                            f"{expected} for a type-4 plate.")
    values, dims = _fp_values(params, "CAL_MATRIX", integer=False, source=source, expected=expected)
    if plate_type != 4:
        return None
    if values.size == 0:
        return np.eye(6)
    if dims[0] != 6 or dims[1] != 6:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CAL_MATRIX has dimensions {list(dims)}; expected "
                            f"{expected} for a type-4 plate.")
    return values[36 * k : 36 * (k + 1)].reshape(6, 6, order="F").astype(float)


def _plate_channels(params, k, plate_type, n_channels, *, source):
    """0-based analog channel indices of plate ``k`` from FORCE_PLATFORM:CHANNEL (6, or 8 for type 3)."""
    n_needed = _PLATE_CHANNELS[plate_type]
    expected = (f"dimensions [{n_needed}, n] with n >= {k + 1} (the {n_needed} analog channels of each "
                f"type-{plate_type} plate)")
    values, dims = _fp_values(params, "CHANNEL", integer=True, source=source, expected=expected)
    if len(dims) < 2 or dims[0] < n_needed or dims[1] < k + 1:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CHANNEL has dimensions {list(dims)}; expected "
                            f"{expected}.")
    channels = [int(c) for c in values[k * dims[0] : k * dims[0] + n_needed]]
    if n_channels == 0:
        raise GaitDataError(f"{source}: a type-{plate_type} plate needs {n_needed} analog channels, but ezc3d "
                            "1.7.2 reads no analog channels from the file.")
    for row, channel in enumerate(channels, start=1):
        if not 1 <= channel <= n_channels:
            raise GaitDataError(f"{source}: FORCE_PLATFORM:CHANNEL names analog channel {channel} (its "
                                f"channel {row} of {n_needed}), but the file has {n_channels} analog "
                                f"channels; expected channel numbers 1-{n_channels}.")
    return tuple(c - 1 for c in channels)


def _six_channel_force_moment(data, origin, cal_matrix):
    """Plate-frame force and moment of a type-2 (calibrated) or type-4 (raw) plate.

    Parameters
    ----------
    data : ndarray, shape (n_samples, 6)
        Analog channels Fx, Fy, Fz, Mx, My, Mz (type 4: raw channels in that order).
    origin : ndarray, shape (3,)
        ezc3d's origin (see :class:`_PlateInFileUnits`), POINT:UNITS.
    cal_matrix : ndarray, shape (6, 6), or None
        Type 4: calibration matrix applied to ``data``; None for type 2.

    Returns
    -------
    force, moment : ndarray, shape (n_samples, 3)
        Plate frame; the moment is the channel moment plus ``force x origin``.
    """
    if cal_matrix is not None:
        data = _matrix_times_rows(cal_matrix, data)
    force = data[:, :3]
    return force, data[:, 3:] + _cross(force, origin)


def _kistler_force_moment(ch, origin):
    """Plate-frame force and moment of a type-3 (Kistler, 8-channel) plate, as ezc3d 1.7.2.

    Parameters
    ----------
    ch : ndarray, shape (n_samples, 8)
        Channels fx12, fx34, fy14, fy23, fz1, fz2, fz3, fz4.
    origin : ndarray, shape (3,)
        ezc3d's origin: sensor offsets a (x), b (y) and az0 (z), POINT:UNITS.

    Returns
    -------
    force, moment : ndarray, shape (n_samples, 3)
        Plate frame.
    """
    c = [ch[:, j] for j in range(8)]
    force = np.column_stack([c[0] + c[1], c[2] + c[3], c[4] + c[5] + c[6] + c[7]])
    moment = np.column_stack([origin[1] * (c[4] + c[5] - c[6] - c[7]),
                              origin[0] * (c[5] + c[6] - c[4] - c[7]),
                              origin[1] * (c[1] - c[0]) + origin[0] * (c[2] - c[3])])
    return force, moment + _cross(force, [0.0, 0.0, origin[2]])


def _cop_channel_force_moment(ch, rotation):
    """Lab-frame force and moment of a type-1 plate (Fx, Fy, Fz, CoPx, CoPy, Tz), as ezc3d 1.7.2.

    Parameters
    ----------
    ch : ndarray, shape (n_samples, 6)
        Channels Fx, Fy, Fz, CoP x, CoP y (plate frame, from the plate centre) and Tz.
    rotation : ndarray, shape (3, 3)
        Plate-to-lab rotation (:func:`_plate_rotation`).

    Returns
    -------
    force, moment : ndarray, shape (n_samples, 3)
        Lab frame; moment = force x CoP - Tz, with the CoP relative to the plate centre.
    """
    zeros = np.zeros(len(ch))
    force = _matrix_times_rows(rotation, ch[:, :3])
    cop = _matrix_times_rows(rotation, np.column_stack([ch[:, 3], ch[:, 4], zeros]))
    tz = _matrix_times_rows(rotation, np.column_stack([zeros, zeros, ch[:, 5]]))
    return force, _cross(force, cop) - tz


def _plate_in_file_units(path, params, analog, k):
    """Plate ``k`` (0-based) computed from the analog channels as ezc3d 1.7.2 would.

    Parameters
    ----------
    path : Path
        The file, for messages.
    params : dict
        ezc3d's parameters of the file.
    analog : ndarray, shape (n_channels, n_samples)
        Analog channels as ezc3d reads them (offset, SCALE and GEN_SCALE applied).
    k : int
        0-based plate number.

    Returns
    -------
    _PlateInFileUnits

    Raises
    ------
    GaitDataError
        When the plate type is not one ezc3d 1.7.2 computes, or a FORCE_PLATFORM
        parameter is missing, of the wrong type or size, or names a missing channel.
    """
    source = f"{path}: plate {k + 1}"
    plate_type = _plate_type(params, k, source=source)
    corners = _plate_corners(params, k, source=source)
    origin = _plate_origin(params, k, plate_type, source=source)
    cal_matrix = _plate_cal_matrix(params, k, plate_type, source=source)
    rotation = _plate_rotation(corners, source=source)
    channels = _plate_channels(params, k, plate_type, analog.shape[0], source=source)
    data = analog[list(channels)].T
    if plate_type == 1:
        force, moment = _cop_channel_force_moment(data, rotation)
    else:
        if plate_type == 3:
            force, moment = _kistler_force_moment(data, origin)
        else:
            force, moment = _six_channel_force_moment(data, origin, cal_matrix)
        force, moment = _matrix_times_rows(rotation, force), _matrix_times_rows(rotation, moment)
    # Column-major, as the transposed (3, n) arrays of ezc3d's wrapper were: NumPy's matrix
    # products downstream (centre of pressure) then round exactly as they did with them.
    return _PlateInFileUnits(type=plate_type, channels=tuple(c + 1 for c in channels),
                             corners=np.asfortranarray(corners), origin=origin,
                             force=np.asfortranarray(force), moment=np.asfortranarray(moment))


def _plates_in_file_units(path, params, analog):
    """Every used plate (FORCE_PLATFORM:USED) as ezc3d 1.7.2 would compute it.

    Parameters
    ----------
    path : Path
        The file, for messages.
    params : dict
        ezc3d's parameters of the file.
    analog : ndarray, shape (n_channels, n_samples)
        Analog channels as ezc3d reads them.

    Returns
    -------
    tuple of _PlateInFileUnits
        Empty when FORCE_PLATFORM:USED is missing or not positive.

    Raises
    ------
    GaitDataError
        For the first plate that cannot be computed (see :func:`_plate_in_file_units`).
    """
    used = np.ravel(_param(params, "FORCE_PLATFORM", "USED", []))
    n_used = int(used[0]) if used.size else 0
    return tuple(_plate_in_file_units(path, params, analog, k) for k in range(max(n_used, 0)))

