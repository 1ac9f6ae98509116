"""Reader for the two-belt treadmill GRF export (docs/raw-data.md §3.2).

Each belt has a force (N) and a moment about the belt origin (N·m) in the lab frame:
x along the belt (walking direction +), y lateral, z vertical up (loaded Fz > 0).  The
unloaded offset of each belt is estimated from its quiet periods (swing of the foot on
that belt) and removed, once, on the way in.  Before that, the vertical force of each belt
of a CSV export is checked: a belt reading one constant value (unplugged, not recorded) and
a vertical force of the wrong sign (the force on the belt instead of on the foot) stop with
a message that says how to fix the export or the config.  :func:`belts_from_c3d` puts the
force platforms of a C3D treadmill trial into the same structure.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.io._table import emit_warnings, read_log_table

__all__ = [
    "Belt",
    "TreadmillGRF",
    "OFFSET_SETTINGS",
    "belts_from_c3d",
    "read_treadmill_csv",
    "unloaded_offset",
]

_KIND = "treadmill"
_AXES = ("x", "y", "z")
#: Settings of :func:`unloaded_offset` a config ``treadmill.offset`` mapping may give.
OFFSET_SETTINGS = ("window_s", "band_N", "max_offset_N", "min_quiet_s")


@dataclass(frozen=True)
class Belt:
    """Forces of one belt (or force platform).

    Attributes
    ----------
    name : str
        ``"belt1"``, ``"belt2"``.
    force_N : ndarray, shape (n, 3)
        Force on the foot, lab frame (x along the belt, y lateral, z up), N, offset removed.
    moment_Nm : ndarray, shape (n, 3)
        Moment about the belt origin, N·m, offset removed.
    offset_force_N : ndarray, shape (3,)
        Unloaded offset that was subtracted from ``force_N``, N (zeros if none was removed).
    offset_moment_Nm : ndarray, shape (3,)
        Unloaded offset subtracted from ``moment_Nm``, N·m.
    quiet_s : float
        Duration of the quiet (unloaded) periods the offset was taken from, s.
    """

    name: str
    force_N: np.ndarray
    moment_Nm: np.ndarray
    offset_force_N: np.ndarray
    offset_moment_Nm: np.ndarray
    quiet_s: float

    @property
    def vertical_N(self) -> np.ndarray:
        """Vertical force, positive up (loaded > 0), N, shape (n,)."""
        return self.force_N[:, 2]


@dataclass(frozen=True)
class TreadmillGRF:
    """The belts of one treadmill trial on a common time base.

    Attributes
    ----------
    path : pathlib.Path or None
        The file read (None when built from a C3D object without a path).
    time_s : ndarray, shape (n,)
        Sample times, s (treadmill or C3D clock).
    belts : tuple of Belt
        One per belt, in file order.
    rate_hz_measured : float
        Sampling rate, Hz.
    warnings : tuple of str
        Messages of the warnings issued while reading.
    """

    path: Path | None
    time_s: np.ndarray
    belts: tuple[Belt, ...]
    rate_hz_measured: float
    warnings: tuple[str, ...] = ()

    def belt(self, name: str) -> Belt:
        """Return the belt called ``name`` (``"belt1"``...)."""
        for belt in self.belts:
            if belt.name == name:
                return belt
        raise KeyError(f"no belt {name!r}; have {[b.name for b in self.belts]}")


def unloaded_offset(
    channels,
    *,
    sampling_rate_hz: float,
    window_s: float = 0.05,
    band_N: float = 20.0,
    max_offset_N: float = 100.0,
    min_quiet_s: float = 0.2,
    source: str = "signal",
):
    """Estimate the unloaded offset of a force plate from its quiet periods.

    The vertical force is cut into windows of ``window_s``.  The unloaded level is the
    2nd percentile of the window means; windows whose mean lies within ``band_N`` (or 5 %
    of the loaded range, whichever is larger) of that level are quiet.  The offset of
    every channel is the median of its window means over the quiet windows.

    Parameters
    ----------
    channels : ndarray, shape (n, k)
        Plate channels; column 2 must be the vertical force (N, loaded > 0).  Typically
        ``[Fx, Fy, Fz, Mx, My, Mz]``.
    sampling_rate_hz : float
        Sampling rate, Hz.
    window_s : float, optional
        Window length, s.
    band_N : float, optional
        Half-width of the quiet band above the unloaded level, N.
    max_offset_N : float, optional
        Largest believable unloaded vertical offset, N.  A lowest level above it means
        the plate was never unloaded.
    min_quiet_s : float, optional
        Least total quiet duration, s.
    source : str, optional
        Name of the file and belt, used in messages.

    Returns
    -------
    offset : ndarray, shape (k,)
        Offset of each channel, in the channel's unit.
    quiet_s : float
        Total duration of the quiet windows, s.

    Raises
    ------
    GaitDataError
        When the plate is never unloaded (no quiet level below ``max_offset_N``, or less
        than ``min_quiet_s`` of quiet windows).
    """
    channels = np.asarray(channels, dtype=float)
    width = max(int(round(window_s * sampling_rate_hz)), 1)
    n_windows = channels.shape[0] // width
    if n_windows < 1:
        raise GaitDataError(f"{source}: {channels.shape[0]} samples are too few to find the "
                            f"unloaded offset (one window is {width} samples).")
    windows = channels[: n_windows * width].reshape(n_windows, width, channels.shape[1])
    means = np.nanmean(windows, axis=1)
    vertical = means[:, 2]
    level = float(np.nanpercentile(vertical, 2))
    loaded = float(np.nanpercentile(vertical, 99))
    band = max(band_N, 0.05 * (loaded - level))
    quiet = vertical <= level + band
    quiet_s = float(quiet.sum() * width / sampling_rate_hz)
    if abs(level) > max_offset_N or quiet_s < min_quiet_s:
        raise GaitDataError(
            f"{source}: the plate is never unloaded: its lowest vertical force level is "
            f"{level:.4g} N (expected within ±{max_offset_N:g} N of 0 during swing) with "
            f"{quiet_s:.3g} s of quiet periods (need {min_quiet_s:g} s). The offset cannot be "
            "estimated; record a trial with swing phases on this belt, or zero the plate "
            "before recording."
        )
    return np.nanmedian(means[quiet], axis=0), quiet_s


def _offset_settings(offset: Mapping[str, float] | None) -> dict[str, float]:
    if offset is None:
        return {}
    if not isinstance(offset, Mapping):
        raise TypeError(f"offset must be a mapping (config {_KIND}.offset), not {type(offset).__name__}")
    unknown = sorted(set(offset) - set(OFFSET_SETTINGS))
    if unknown:
        raise TypeError(f"offset: unknown setting(s) {unknown} (config {_KIND}.offset); "
                        f"expected some of {list(OFFSET_SETTINGS)}")
    return {key: float(value) for key, value in offset.items()}


def _make_belt(name, force, moment, *, sampling_rate_hz, remove_offset, source, offset=None, label=None,
               never_loaded=False):
    """A :class:`Belt` with its unloaded offset removed; ``label`` names it in messages (default ``name``).

    A plate ``never_loaded`` (``ForcePlate.loaded`` False: no stance in the recording) is
    unloaded throughout, so when no quiet level near 0 N is found its offset is the median
    of the whole recording.
    """
    force = np.asarray(force, dtype=float)
    moment = np.asarray(moment, dtype=float)
    if remove_offset:
        channels = np.hstack([force, moment])
        try:
            values, quiet_s = unloaded_offset(channels, sampling_rate_hz=sampling_rate_hz,
                                              source=f"{source}: {label or name}", **_offset_settings(offset))
        except GaitDataError:
            if not never_loaded:
                raise
            values, quiet_s = np.nanmedian(channels, axis=0), channels.shape[0] / float(sampling_rate_hz)
    else:
        values, quiet_s = np.zeros(6), 0.0
    return Belt(name=name, force_N=force - values[:3], moment_Nm=moment - values[3:],
                offset_force_N=values[:3], offset_moment_Nm=values[3:], quiet_s=quiet_s)


def _window_levels(fz: np.ndarray, *, sampling_rate_hz: float, window_s: float) -> tuple[float, float]:
    """2nd and 99th percentile of the window means of a vertical force, N."""
    width = max(int(round(window_s * sampling_rate_hz)), 1)
    n_windows = max(fz.size // width, 1)
    means = np.nanmean(fz[: n_windows * width].reshape(n_windows, -1), axis=1)
    return float(np.nanpercentile(means, 2)), float(np.nanpercentile(means, 99))


def _check_vertical(path, data, belts, *, sampling_rate_hz: float, window_s: float,
                    max_offset_N: float) -> None:
    """Stop on a belt whose Fz is constant, or whose Fz has the wrong sign.

    A belt whose lowest level lies below ``-max_offset_N`` while its highest level
    stays within ``max_offset_N`` of 0 is loaded downwards: the export gives the force
    on the belt (or a negated channel), not the force on the foot.
    """
    for belt in belts:
        column = f"{belt}_Fz_N"
        fz = data[column].to_numpy()
        if np.ptp(fz) == 0.0:
            value = float(fz[0])
            raise GaitDataError(
                f"{path}: {belt}: {column} is {value:g} N in all {fz.size} samples; expected a "
                "loaded belt (stance peaks of about body weight). The belt was unplugged or not "
                "recorded; re-export the trial with this belt's channels."
            )
    flipped = []
    for belt in belts:
        column = f"{belt}_Fz_N"
        fz = data[column].to_numpy()
        low, high = _window_levels(fz, sampling_rate_hz=sampling_rate_hz, window_s=window_s)
        if low < -max_offset_N and high <= max_offset_N:
            flipped.append((belt, column, float(np.min(fz))))
    if flipped:
        belt, column, lowest = flipped[0]
        others = [c for _, c, _ in flipped[1:]]
        fix = ", ".join(f"{c}: -1" for _, c, _ in flipped)
        raise GaitDataError(
            f"{path}: {belt}: {column} is negative under load (down to {lowest:.4g} N; no positive "
            f"load above {max_offset_N:g} N); expected loaded Fz > 0 (force on the foot, z up). "
            f"Multiply it by -1 with treadmill.scale in config/config.yaml"
            + (f"; {_and(others)} {'is' if len(others) == 1 else 'are'} negative too" if others else "")
            + f" (scale: {{{fix}}}; if the export gives the force on the belt, every force and "
            "moment channel of the belt needs -1)."
        )


def _and(items) -> str:
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def read_treadmill_csv(
    path,
    *,
    rate_hz: float = 1000.0,
    rate_tolerance_pct: float = 1.0,
    rename: Mapping[str, str] | None = None,
    scale: Mapping[str, float] | None = None,
    belts: Sequence[str] = ("belt1", "belt2"),
    remove_offset: bool = True,
    offset: Mapping[str, float] | None = None,
) -> TreadmillGRF:
    """Read a treadmill GRF export, check each belt and remove its unloaded offset.

    Parameters
    ----------
    path : str or pathlib.Path
        ``.csv`` or ``.csv.gz`` with ``time_s`` and ``<belt>_{F,M}{x,y,z}_{N,Nm}``.
    rate_hz : float, optional
        Declared sampling rate, Hz (config ``treadmill.rate_hz``).
    rate_tolerance_pct : float, optional
        Accepted deviation of the measured rate, % (``treadmill.rate_tolerance_pct``).
    rename, scale : mapping, optional
        Config ``treadmill.rename`` and ``treadmill.scale`` (docs §5).
    belts : sequence of str, optional
        Belt names expected in the file.
    remove_offset : bool, optional
        Subtract the unloaded offset of each belt (see :func:`unloaded_offset`).
    offset : mapping of str to float, optional
        Settings of :func:`unloaded_offset` (config ``treadmill.offset``): any of
        ``window_s``, ``band_N``, ``max_offset_N``, ``min_quiet_s``.  ``window_s`` and
        ``max_offset_N`` are also used by the sign check.

    Returns
    -------
    TreadmillGRF
        Time and, per belt, force (n, 3) N and moment (n, 3) N·m, with the offsets removed
        in ``Belt.offset_force_N`` / ``offset_moment_Nm``.

    Raises
    ------
    GaitDataError
        Everything :func:`~gaitstats.io._table.read_log_table` refuses; a missing value in a
        force or moment channel; a belt whose Fz is constant (unplugged) or negative under
        load (wrong sign); a belt that is never unloaded (when removing offsets).

    Warns
    -----
    GaitDataWarning
        Dropped damaged lines and time gaps (only when the file is accepted).
    """
    settings = _offset_settings(offset)
    columns = {belt: ([f"{belt}_F{axis}_N" for axis in _AXES],
                      [f"{belt}_M{axis}_Nm" for axis in _AXES]) for belt in belts}
    required = ["time_s"] + [name for pair in columns.values() for part in pair for name in part]
    table = read_log_table(path, kind=_KIND, required=required, rate_hz=rate_hz,
                           rate_tolerance_pct=rate_tolerance_pct, rename=rename, scale=scale,
                           complete=required[1:], warn=False)
    data = table.data
    _check_vertical(table.path, data, belts, sampling_rate_hz=table.rate_hz_measured,
                    window_s=settings.get("window_s", 0.05),
                    max_offset_N=settings.get("max_offset_N", 100.0))
    made = tuple(
        _make_belt(belt, data[force].to_numpy(), data[moment].to_numpy(),
                   sampling_rate_hz=table.rate_hz_measured, remove_offset=remove_offset,
                   source=str(table.path), offset=settings)
        for belt, (force, moment) in columns.items()
    )
    emit_warnings(table.warnings)
    return TreadmillGRF(path=table.path, time_s=data["time_s"].to_numpy(), belts=made,
                        rate_hz_measured=table.rate_hz_measured, warnings=table.warnings)


def _belt_frame(plate, walking_direction):
    """Rows: lab-frame unit vectors of the belt axes x (walking), y (lateral), z (up)."""
    up = np.zeros(3)
    up[plate.vertical_axis] = plate.up_sign
    forward = None
    if walking_direction is not None:
        forward = np.asarray(walking_direction, dtype=float)
        forward = forward - forward @ up * up
        forward = forward / np.linalg.norm(forward) if np.linalg.norm(forward) > 1e-6 else None
    if forward is None:  # first horizontal lab axis
        forward = np.zeros(3)
        forward[[axis for axis in range(3) if axis != plate.vertical_axis][0]] = 1.0
    return np.vstack([forward, np.cross(up, forward), up])


def belts_from_c3d(trial, *, remove_offset: bool = True,
                   offset: Mapping[str, float] | None = None) -> TreadmillGRF:
    """Put the force platforms of a C3D treadmill trial into the per-belt structure.

    Platform ``i`` (FORCE_PLATFORM order) becomes ``belt<i>`` (messages call it ``plate<i>``:
    whether it is a treadmill belt or an overground plate is decided later, from which feet
    walk on it; :func:`gaitstats.workflow.ingest.plate_roles`).  A platform that is never
    loaded (``ForcePlate.loaded`` False) and rests far from 0 N is unused, not refused: its
    offset is the median of its recording.  Forces and moments are
    rotated from the C3D lab frame into the belt frame of docs §3.2: x along the walking
    direction (``trial.walking_direction``; without one, the first horizontal lab axis),
    y lateral (z × x, to the left of walking), z up.  Moments stay about the plate's
    surface centre (as :class:`gaitstats.io.c3d.ForcePlate` gives them).

    Parameters
    ----------
    trial : gaitstats.io.c3d.C3DTrial
        A trial from :func:`gaitstats.io.c3d.read_c3d` (duck typing: ``force_plates``
        with ``force_N``, ``moment_Nm``, ``vertical_axis``, ``up_sign``, ``offset``;
        ``analog_time_s``, ``analog_rate_hz``, ``walking_direction``, ``path``).
    remove_offset : bool, optional
        Subtract each platform's unloaded offset (:func:`unloaded_offset`) unless
        :func:`gaitstats.io.c3d.remove_plate_offset` already did.
    offset : mapping of str to float, optional
        Settings of :func:`unloaded_offset` (config ``treadmill.offset``).

    Returns
    -------
    TreadmillGRF
        On the C3D clock (times from the start of the capture, s).

    Raises
    ------
    GaitDataError
        No force platform, or a platform that is never unloaded.
    """
    source = str(getattr(trial, "path", "C3D trial"))
    plates = list(getattr(trial, "force_plates", ()) or ())
    if not plates:
        raise GaitDataError(f"{source}: no force platforms; a treadmill trial needs one per belt.")
    time = np.asarray(trial.analog_time_s, dtype=float)
    rate = float(trial.analog_rate_hz)
    direction = getattr(trial, "walking_direction", None)
    belts = []
    for index, plate in enumerate(plates, start=1):
        rotation = _belt_frame(plate, direction)
        force = np.asarray(plate.force_N, dtype=float) @ rotation.T
        moment = np.asarray(plate.moment_Nm, dtype=float) @ rotation.T
        if force.shape[0] != time.size:
            raise GaitDataError(f"{source}: force platform {index} has {force.shape[0]} samples, "
                                f"the analog clock {time.size}; expected the same.")
        belts.append(_make_belt(f"belt{index}", force, moment, sampling_rate_hz=rate,
                                remove_offset=remove_offset and plate.offset is None,
                                source=source, offset=offset, label=f"plate{index}",
                                never_loaded=not getattr(plate, "loaded", True)))
    return TreadmillGRF(path=getattr(trial, "path", None), time_s=time, belts=tuple(belts),
                        rate_hz_measured=rate)
