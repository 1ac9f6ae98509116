"""Force plates of a C3D trial in SI units and in the lab frame, and their unloaded offset."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.c3d._params import _param, _strings
from gaitstats.io.c3d._units import _FORCE_TO_N, _factor, _to_si

__all__ = ["ForcePlate", "PlateOffset", "remove_plate_offset"]


@dataclass(frozen=True)
class PlateOffset:
    """The unloaded offset that :func:`remove_plate_offset` subtracted from one plate.

    Attributes
    ----------
    method : str
        ``"zero"`` (FORCE_PLATFORM:ZERO frame range) or ``"quiet"`` (the quiet periods
        found by :func:`gaitstats.io.treadmill.unloaded_offset`).
    start_index, stop_index : int or None
        ``"zero"``: analog samples ``[start_index, stop_index)`` the offset was averaged
        over.  ``"quiet"``: None (the quiet windows are spread over the recording).
    force_N : ndarray, shape (3,)
        Offset of the force (lab frame, force-on-foot sign), N.
    moment_Nm : ndarray, shape (3,)
        Offset of the moment about the plate centre, N·m.
    vertical_N : float
        Offset of the vertical force (positive upwards), N.
    quiet_s : float
        Duration the offset was taken from, s.
    """

    method: str
    start_index: int | None
    stop_index: int | None
    force_N: np.ndarray
    moment_Nm: np.ndarray
    vertical_N: float
    quiet_s: float = 0.0


@dataclass(frozen=True)
class ForcePlate:
    """One force platform of a C3D trial, in SI units and in the lab frame.

    Attributes
    ----------
    number : int
        1-based plate number (column of FORCE_PLATFORM:CHANNEL).
    type : int
        FORCE_PLATFORM:TYPE (2: six calibrated channels; 4: six raw channels and CAL_MATRIX).
    corners_m : ndarray, shape (4, 3)
        FORCE_PLATFORM:CORNERS in the lab frame, m.
    origin_m : ndarray, shape (3,)
        Plate-centre-to-sensor vector as ezc3d uses it (plate frame, z <= 0 after the
        sign rule of docs/c3d-reader.md), m.
    channels : tuple of int
        The six 1-based analog channel numbers from FORCE_PLATFORM:CHANNEL.
    channel_labels : tuple of str
        ANALOG:LABELS of those channels.
    sampling_rate_hz : float
        Analog rate, Hz.
    vertical_axis : int
        Lab axis (0 x, 1 y, 2 z) most nearly normal to the plate.
    up_sign : int
        +1 if up is the positive ``vertical_axis``, -1 otherwise.
    force_N : ndarray, shape (n_samples, 3)
        Force the ground exerts on the foot, lab frame, N.
    moment_Nm : ndarray, shape (n_samples, 3)
        Moment about the plate's surface centre, lab frame, N·m (same sign flip as the force).
    cop_m : ndarray, shape (n_samples, 3)
        Centre of pressure on the plate surface, lab frame, m; NaN where the
        vertical force is below ``min_cop_force_N``.
    free_moment_Nm : ndarray, shape (n_samples,)
        Moment about the upward plate normal through the CoP, N·m; NaN with the CoP.
    sign_flipped : bool
        True when ezc3d's force pointed down under load and was negated.
    loaded : bool
        False when the vertical force never changes by more than 50 N (plate never
        stepped on: vertical sign, unit and unloaded-level checks could not be made).
    moment_unit : str
        The unit the moment channels were taken to be in (file's own spelling).
    zero_samples : tuple of int or None
        FORCE_PLATFORM:ZERO (a 1-based inclusive point-frame range) as analog samples
        ``[start, stop)``, or None when the file sets no range (e.g. ``[1, 0]``).
    min_cop_force_N : float
        Vertical force below which the CoP is NaN, N.
    offset : PlateOffset or None
        The offset removed by :func:`remove_plate_offset`, if any.
    """

    number: int
    type: int
    corners_m: np.ndarray = field(repr=False)
    origin_m: np.ndarray = field(repr=False)
    channels: tuple
    channel_labels: tuple
    sampling_rate_hz: float
    vertical_axis: int
    up_sign: int
    force_N: np.ndarray = field(repr=False)
    moment_Nm: np.ndarray = field(repr=False)
    cop_m: np.ndarray = field(repr=False)
    free_moment_Nm: np.ndarray = field(repr=False)
    sign_flipped: bool
    loaded: bool
    moment_unit: str
    zero_samples: tuple | None
    min_cop_force_N: float
    offset: PlateOffset | None = None

    @property
    def center_m(self):
        """Centre of the plate surface (mean of the corners), lab frame, m."""
        return self.corners_m.mean(axis=0)

    @property
    def normal(self):
        """Unit normal of the plate surface pointing up, lab frame."""
        return _plate_normal(self.corners_m, self.vertical_axis, self.up_sign)

    @property
    def vertical_force_N(self):
        """Vertical ground reaction force on the foot, positive upwards, N; shape (n_samples,)."""
        return self.force_N[:, self.vertical_axis] * self.up_sign




def _plate_normal(corners, vertical_axis, up_sign):
    n = np.cross(corners[0] - corners[1], corners[0] - corners[3])
    n = n / np.linalg.norm(n)
    return n if n[vertical_axis] * up_sign > 0 else -n


def _cop_and_free_moment(center, normal, force, moment, min_force):
    """CoP on the plate surface and free moment, from force and moment about the centre."""
    fn = force @ normal
    ok = fn >= min_force
    cop = np.full(force.shape, np.nan)
    free = np.full(len(force), np.nan)
    r = np.cross(normal, moment[ok]) / fn[ok, None]
    cop[ok] = center + r
    free[ok] = (moment[ok] - np.cross(r, force[ok])) @ normal
    return cop, free


def _loads(values):
    """Loaded sign of a vertical force trace: +1, -1, or 0 when it never changes by 50 N."""
    lo, hi = np.nanpercentile(values, [1, 99])
    if not np.isfinite(hi - lo) or hi - lo < 50.0:
        return 0
    return 1 if abs(hi) >= abs(lo) else -1



def _analog_units(params, n_channels):
    units = _strings(params, "ANALOG", "UNITS")
    return (units + [""] * n_channels)[:n_channels]


def _up_sign(corners, axis, markers):
    """+1 when the markers are (median height) above the plate centre along ``axis``, else -1; +1 without markers."""
    valid = [m for m in markers.values() if np.isfinite(m).any()]
    if not valid:
        return 1
    height = np.nanmedian(np.concatenate([m[:, axis] for m in valid]))
    return 1 if height >= corners.mean(axis=0)[axis] else -1


def _moment_factor(path, k, *, force, moment, corners, axis, up, sign, declared, ezc3d_factor, moment_unit,
                   labels):
    """Factor to N·m of a plate's moment channels: ezc3d's unit unless ANALOG:UNITS is proven right.

    ``declared`` is the ANALOG:UNITS entry of the first moment channel; the unit under which
    the centre of pressure lands on the plate wins (docs/c3d-reader.md).
    """
    declared_si = _to_si(declared)
    if not (declared_si and declared_si[2] == "moment" and not math.isclose(declared_si[0], ezc3d_factor)):
        return ezc3d_factor
    normal_up = _plate_normal(corners, axis, up)
    fn = force @ normal_up * (sign or 1)
    loaded = fn > max(50.0, 0.2 * np.nanmax(fn)) if np.isfinite(fn).any() else np.zeros(len(fn), bool)
    half_diagonal = 0.5 * np.linalg.norm(corners[0] - corners[2])
    fits = {}
    for name, factor in (("ezc3d", ezc3d_factor), ("declared", declared_si[0])):
        r = np.cross(normal_up, moment[loaded] * factor) / (force[loaded] @ normal_up)[:, None]
        fits[name] = loaded.any() and np.nanpercentile(np.linalg.norm(r, axis=1), 95) <= 1.1 * half_diagonal
    if fits["declared"] and not fits["ezc3d"]:
        raise GaitDataError(
            f"{path}: plate {k + 1}: ANALOG:UNITS says the moment channels are in {declared}, "
            f"which puts the centre of pressure on the plate, but ezc3d 1.7.2 assumes "
            f"FORCE_PLATFORM:UNITS x POINT:UNITS ({moment_unit}). Re-export the file with "
            "matching units."
        )
    reason = ("the centre of pressure lands on the plate only with that unit" if fits["ezc3d"]
              else "the plate is not loaded enough to check, so ezc3d's rule is kept")
    warnings.warn(
        f"{path}: plate {k + 1}: ANALOG:UNITS says {declared} for the moment channels "
        f"{labels}, but they are read as {moment_unit}: "
        f"{reason}.", GaitDataWarning, stacklevel=4)
    return ezc3d_factor


def _zero_samples(params, ratio):
    """FORCE_PLATFORM:ZERO as analog samples ``[start, stop)``, or None when the file sets no range."""
    zero = _param(params, "FORCE_PLATFORM", "ZERO")
    if zero is not None and len(zero) >= 2 and int(zero[1]) >= max(int(zero[0]), 1):
        return ((max(int(zero[0]), 1) - 1) * ratio, int(zero[1]) * ratio)
    return None


def _plates(path, c3d, params, platforms, analog_labels, raw_units, length_m, markers, min_cop_force_N, *,
            strict=True):
    """Force plates in SI; also returns {channel index: unit} for the plate moment channels.

    ``platforms`` are the plates in the file's units from :func:`_plates_in_file_units`.
    """
    if not platforms:
        return (), {}
    rate = float(c3d["header"]["analogs"]["frame_rate"])
    zero_samples = _zero_samples(params, int(round(rate / c3d["header"]["points"]["frame_rate"])))
    force_unit = (_param(params, "FORCE_PLATFORM", "UNITS") or ["N"])[0]
    force_factor = _factor(path, force_unit, _FORCE_TO_N, "FORCE_PLATFORM:UNITS", "n", strict=strict)
    ezc3d_moment_factor = force_factor * length_m
    moment_unit = f"{force_unit}{(_param(params, 'POINT', 'UNITS') or ['mm'])[0]}"
    plates, moment_units = [], {}
    for k, pf in enumerate(platforms):
        channels = pf.channels[:6]
        corners = pf.corners * length_m
        normal = np.cross(corners[0] - corners[1], corners[0] - corners[3])
        axis = int(np.argmax(np.abs(normal)))
        up = _up_sign(corners, axis, markers)
        force = pf.force * force_factor
        sign = _loads(force[:, axis] * up)
        # Moment unit: ezc3d's (force unit x POINT:UNITS) unless ANALOG:UNITS disagrees.
        declared = raw_units[channels[3] - 1] if channels[3] - 1 < len(raw_units) else ""
        moment_factor = _moment_factor(path, k, force=force, moment=pf.moment, corners=corners, axis=axis,
                                       up=up, sign=sign, declared=declared, ezc3d_factor=ezc3d_moment_factor,
                                       moment_unit=moment_unit,
                                       labels=[analog_labels[c - 1] for c in channels[3:]])
        for c in channels[3:]:
            moment_units[c - 1] = moment_unit
        moment = pf.moment * moment_factor
        flipped = sign < 0
        if flipped:
            force, moment = -force, -moment
        normal_up = _plate_normal(corners, axis, up)
        cop, free = _cop_and_free_moment(corners.mean(axis=0), normal_up, force, moment, min_cop_force_N)
        plates.append(ForcePlate(
            number=k + 1, type=pf.type,
            corners_m=corners, origin_m=pf.origin * length_m, channels=channels,
            channel_labels=tuple(analog_labels[c - 1] for c in channels),
            sampling_rate_hz=rate,
            vertical_axis=axis, up_sign=up, force_N=force, moment_Nm=moment, cop_m=cop,
            free_moment_Nm=free, sign_flipped=bool(flipped), loaded=sign != 0,
            moment_unit=moment_unit, zero_samples=zero_samples, min_cop_force_N=float(min_cop_force_N),
        ))
    return tuple(plates), moment_units


def _unloaded_offset(plate, *, source):
    """:func:`gaitstats.io.treadmill.unloaded_offset` of a plate: (force, moment, vertical, quiet_s)."""
    from gaitstats.io.treadmill import unloaded_offset

    # unloaded_offset wants the vertical force (positive up) in column 2; the lab-frame
    # force and moment follow, so that any vertical axis and sign work.
    vertical = plate.vertical_force_N
    channels = np.column_stack([plate.force_N[:, :2], vertical, plate.force_N, plate.moment_Nm])
    offset, quiet_s = unloaded_offset(channels, sampling_rate_hz=plate.sampling_rate_hz, source=source)
    return offset[3:6], offset[6:9], float(offset[2]), quiet_s


def remove_plate_offset(plate, *, method="auto"):
    """Return the plate with its unloaded offset subtracted, and the offset recorded.

    Parameters
    ----------
    plate : ForcePlate
        A plate from :func:`read_c3d` (not already offset-corrected).
    method : {"auto", "zero", "quiet"}
        ``"zero"``: mean over the FORCE_PLATFORM:ZERO frame range; ``"quiet"``: median
        over the quiet (unloaded) periods, found as for treadmill belts by
        :func:`gaitstats.io.treadmill.unloaded_offset`; ``"auto"``: ``"zero"`` when
        the file sets a range, else ``"quiet"``.

    Returns
    -------
    ForcePlate
        Force and moment minus the offset, CoP and free moment recomputed, and
        :attr:`ForcePlate.offset` describing what was subtracted.

    Raises
    ------
    GaitDataError
        When ``"zero"`` is asked for but the file sets no range, when the range lies
        outside the recording, or (``"quiet"``) when the plate is never unloaded.
    """
    if plate.offset is not None:
        raise GaitDataError(f"plate {plate.number}: offset already removed ({plate.offset.method}).")
    n = len(plate.force_N)
    if method == "auto":
        method = "zero" if plate.zero_samples is not None else "quiet"
    if method == "zero":
        if plate.zero_samples is None:
            raise GaitDataError(f"plate {plate.number}: FORCE_PLATFORM:ZERO sets no frame range; "
                                "use method='quiet'.")
        start, stop = plate.zero_samples
        if stop > n:
            raise GaitDataError(f"plate {plate.number}: FORCE_PLATFORM:ZERO covers analog samples "
                                f"{start}-{stop}, beyond the {n} recorded.")
        offset = PlateOffset(method=method, start_index=start, stop_index=stop,
                             force_N=plate.force_N[start:stop].mean(axis=0),
                             moment_Nm=plate.moment_Nm[start:stop].mean(axis=0),
                             vertical_N=float(plate.vertical_force_N[start:stop].mean()),
                             quiet_s=(stop - start) / plate.sampling_rate_hz)
    elif method == "quiet":
        force, moment, vertical, quiet_s = _unloaded_offset(plate, source=f"plate {plate.number}")
        offset = PlateOffset(method=method, start_index=None, stop_index=None, force_N=force,
                             moment_Nm=moment, vertical_N=vertical, quiet_s=quiet_s)
    else:
        raise ValueError(f"method must be 'auto', 'zero' or 'quiet', not {method!r}")
    force = plate.force_N - offset.force_N
    moment = plate.moment_Nm - offset.moment_Nm
    cop, free = _cop_and_free_moment(plate.center_m, plate.normal, force, moment, plate.min_cop_force_N)
    return replace(plate, force_N=force, moment_Nm=moment, cop_m=cop, free_moment_Nm=free, offset=offset)
