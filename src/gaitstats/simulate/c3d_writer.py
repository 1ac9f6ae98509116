"""Write Vicon-Nexus-like C3D files of a dual-belt treadmill trial with ezc3d.

What a written file holds
-------------------------
* POINT at ``point_rate_hz`` (100 Hz): markers in mm, plus optional Plug-in Gait style
  model outputs listed in POINT:ANGLES / MOMENTS / POWERS, with POINT:ANGLE_UNITS
  ``deg``, MOMENT_UNITS ``Nmm``, POWER_UNITS ``W``.  Model outputs are sagittal only:
  component x holds the sagittal value (angles: ankle dorsiflexion +, knee flexion +;
  moments: internal, plantarflexor / knee extensor +, N*mm; powers: + generated, W),
  y is 0, and powers repeat the value in z (Plug-in Gait stores the total joint power
  in z), so a reader taking either x or z gets the same number.
* ANALOG at ``analog_rate_hz`` (1000 Hz): per belt ``Force.Fx<n>``, ``Force.Fy<n>``,
  ``Force.Fz<n>`` (N) and ``Moment.Mx<n>``... (N*mm) in the plate frame, as Vicon Nexus
  writes them (loaded plates read negative ``Force.Fz``), then extra channels such as
  ``Voltage.Sync`` (V).
* FORCE_PLATFORM: one type-2 plate per belt, laid out like the AMTI tandem treadmill of
  the shared ``treadmill_events.c3d`` (Nexus 2.14): plate 1 corners x 0..500 mm, plate 2
  x -500..0 mm, both y -850..850 mm, ORIGIN (+-250, 0, 0.001) mm, so the lab frame has
  z up, the belts side by side along x (plate 1 at +x, the left side when walking
  towards -y).  USED, TYPE, ZERO and CHANNEL are stored as INT parameters.
* EVENT: Nexus style ``Foot Strike`` / ``Foot Off`` entries with context ``Left`` /
  ``Right``; EVENT:TIMES is 2 x N (minutes, seconds) counted from the start of the
  capture; the header's first frame (and TRIAL:ACTUAL_START_FIELD) says where the
  stored data start, so data index ``i`` is at ``(first_frame - 1 + i) / point_rate_hz``.

ezc3d's ``c3d.add_parameter`` turns integer lists into floats, which ezc3d itself then
refuses for FORCE_PLATFORM:USED on reading; integer parameters are therefore built as
``ezc3d.ezc3d.Parameter`` objects set from ``VecInt`` and added to the parameter store
directly (:func:`_int_parameter`).
"""

from __future__ import annotations

from pathlib import Path

import ezc3d
import numpy as np

__all__ = ["PLATE_CORNERS_MM", "PLATE_ORIGINS_MM", "plate_analog_channels", "write_c3d"]

#: Corners of the two belts in the lab frame, mm, shape (n_plates, 4, 3) (treadmill_events.c3d).
PLATE_CORNERS_MM = np.array(
    [
        [[0.0, 850.0, 0.0], [500.0, 850.0, 0.0], [500.0, -850.0, 0.0], [0.0, -850.0, 0.0]],
        [[-500.0, 850.0, 0.0], [0.0, 850.0, 0.0], [0.0, -850.0, 0.0], [-500.0, -850.0, 0.0]],
    ]
)
#: FORCE_PLATFORM:ORIGIN per plate, mm (plate frame), as Vicon Nexus writes it for this treadmill.
PLATE_ORIGINS_MM = np.array([[250.0, 0.0, 0.001], [-250.0, 0.0, 0.001]])
# Plate frame -> lab frame for these corners: x and z flipped (checked against ezc3d).
_PLATE_TO_LAB = np.diag([-1.0, 1.0, -1.0])
#: Model-output kinds of POINT (Plug-in Gait groups), in the order they are stored.
_MODEL_KINDS = ("ANGLES", "MOMENTS", "POWERS")
#: Analog channels of one type-2 plate, in FORCE_PLATFORM:CHANNEL order: (label prefix, unit).
_PLATE_CHANNELS = (("Force.Fx", "N"), ("Force.Fy", "N"), ("Force.Fz", "N"),
                   ("Moment.Mx", "Nmm"), ("Moment.My", "Nmm"), ("Moment.Mz", "Nmm"))
#: FORCE_PLATFORM:TYPE of every plate (type 2: six channels Fx..Mz, as Vicon Nexus writes treadmills).
_PLATE_TYPE = 2
#: FORCE_PLATFORM:ZERO, first and last frame of the baseline, as Nexus writes it (frames).
_PLATE_ZERO_FRAMES = (1, 0)
#: EVENT:ICON_IDS of Nexus: 1 for a foot strike, 2 for a foot off.
_ICON_FOOT_STRIKE, _ICON_FOOT_OFF = 1, 2


def plate_analog_channels(force_lab_N, cop_lab_mm, free_moment_Nmm, *, plate_index):
    """Return the six plate-frame analog channels of a type-2 plate for a given load.

    Parameters
    ----------
    force_lab_N : ndarray, shape (n, 3)
        Ground reaction force on the foot in the lab frame (z up), N.
    cop_lab_mm : ndarray, shape (n, 3)
        Centre of pressure in the lab frame, mm (z = 0 on the belt surface).
    free_moment_Nmm : ndarray, shape (n,)
        Free moment about the vertical axis, N*mm.
    plate_index : int
        0 or 1 (plate 1 or 2 of :data:`PLATE_CORNERS_MM`).

    Returns
    -------
    ndarray, shape (6, n)
        Fx, Fy, Fz (N) and Mx, My, Mz (N*mm) in the plate frame, i.e. the force the foot
        exerts on the plate about the plate's sensor origin.
    """
    center = PLATE_CORNERS_MM[plate_index].mean(axis=0)
    sensor_lab = center + _PLATE_TO_LAB @ PLATE_ORIGINS_MM[plate_index]
    # ezc3d (and Vicon) give the lab-frame force as R @ channels, R = diag(-1, 1, -1)
    force_plate = (_PLATE_TO_LAB.T @ np.asarray(force_lab_N, dtype=float).T).T
    r_plate = (_PLATE_TO_LAB.T @ (np.asarray(cop_lab_mm, dtype=float) - sensor_lab).T).T
    moment_plate = np.cross(r_plate, force_plate)
    moment_plate[:, 2] += (_PLATE_TO_LAB.T @ np.array([0.0, 0.0, 1.0]))[2] * np.asarray(free_moment_Nmm, dtype=float)
    return np.vstack([force_plate.T, moment_plate.T])


def _int_parameter(c3d, group: str, name: str, values, dims=None) -> None:
    values = np.asarray(values, dtype=int)
    dims = list(values.shape) if dims is None else list(dims)
    param = ezc3d.ezc3d.Parameter(name, "")
    param.set(ezc3d.ezc3d.VecInt([int(v) for v in values.ravel(order="F")]), ezc3d.ezc3d.VecUInt(dims))
    c3d["parameters"].add_parameter(group, param)


def write_c3d(
    path: Path,
    *,
    point_rate_hz: float,
    analog_rate_hz: float,
    first_frame: int,
    n_frames: int,
    markers_mm: dict,
    model_outputs: dict | None,
    plate_channels: list,
    extra_analogs: dict,
    events: list,
    subject: str,
    body_mass_kg: float | None = None,
) -> None:
    """Write one trial to ``path`` as C3D (Intel byte order, floating point).

    Parameters
    ----------
    path : Path
        Output ``.c3d`` file; parent folders are created.
    point_rate_hz, analog_rate_hz : float
        Rates, Hz; ``analog_rate_hz`` is an integer multiple of ``point_rate_hz``.
    first_frame : int
        1-based number of the first stored frame in the capture (header first frame).
    n_frames : int
        Number of stored point frames.
    markers_mm : dict of str to ndarray, shape (n_frames, 3)
        Marker trajectories, mm.
    model_outputs : dict or None
        ``{'ANGLES': {label: ndarray (n_frames, 3)}, 'MOMENTS': {...}, 'POWERS': {...}}``,
        deg, N*mm/kg, W/kg (per kg of body mass, as Plug-in Gait writes them; the unit
        parameters say Nmm and W, as Nexus's do).
    plate_channels : list of ndarray, each shape (6, n_frames * ratio)
        Per plate, the channels of :func:`plate_analog_channels` plus any offset or noise.
    extra_analogs : dict of str to (ndarray (n_frames * ratio,), str)
        Further analog channels: label to (values, unit).
    events : list of tuple (str, str, float)
        (context, label, time in s from the capture start).
    subject : str
        Subject name for EVENT:SUBJECTS and SUBJECTS:NAMES.
    body_mass_kg : float, optional
        Written as PROCESSING:Bodymass (the mass the model outputs are divided by), kg.
    """
    ratio = int(round(analog_rate_hz / point_rate_hz))
    c3d = ezc3d.c3d()
    c3d["header"]["points"]["first_frame"] = int(first_frame - 1)
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([float(point_rate_hz)])
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = np.array([float(analog_rate_hz)])
    _set_points(c3d, markers_mm, model_outputs, n_frames=n_frames)
    _set_analogs(c3d, plate_channels, extra_analogs)
    _set_force_platforms(c3d, n_plates=len(plate_channels))
    _set_events(c3d, events, subject=subject)
    _set_trial(c3d, point_rate_hz=point_rate_hz, first_frame=first_frame, n_frames=n_frames, subject=subject)
    if body_mass_kg is not None:
        c3d.add_parameter("PROCESSING", "Bodymass", np.array([float(body_mass_kg)]), description="Body mass (kg)")

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    c3d.write(str(path))
    if ratio * n_frames != c3d["data"]["analogs"].shape[2]:  # pragma: no cover
        raise RuntimeError(f"{path}: analog frames are not {ratio} x point frames")


def _set_points(c3d, markers_mm: dict, model_outputs: dict | None, *, n_frames: int) -> None:
    """Store markers and model outputs as POINT data, with their labels and units.

    Parameters
    ----------
    c3d : ezc3d.c3d
        File being built; changed in place.
    markers_mm : dict of str to ndarray, shape (n_frames, 3)
        Marker trajectories, mm.
    model_outputs : dict or None
        ``{kind: {label: ndarray (n_frames, 3)}}`` for the kinds of :data:`_MODEL_KINDS`.
    n_frames : int
        Number of stored point frames.
    """
    point_labels = list(markers_mm)
    point_data = [markers_mm[label] for label in point_labels]
    groups = {}
    for kind in _MODEL_KINDS:
        labels = list((model_outputs or {}).get(kind, {}))
        groups[kind] = labels
        point_labels += labels
        point_data += [model_outputs[kind][label] for label in labels]
    points = np.ones((4, len(point_labels), n_frames))
    for index, values in enumerate(point_data):
        points[:3, index, :] = np.asarray(values, dtype=float).T
    c3d["parameters"]["POINT"]["LABELS"]["value"] = point_labels
    c3d["parameters"]["POINT"]["DESCRIPTIONS"]["value"] = [""] * len(point_labels)
    c3d["data"]["points"] = points
    c3d.add_parameter("POINT", "UNITS", ["mm"])
    if model_outputs:
        for kind in _MODEL_KINDS:
            c3d.add_parameter("POINT", kind, groups[kind])
        c3d.add_parameter("POINT", "ANGLE_UNITS", ["deg"])
        c3d.add_parameter("POINT", "MOMENT_UNITS", ["Nmm"])
        c3d.add_parameter("POINT", "POWER_UNITS", ["W"])
        c3d.add_parameter("POINT", "FORCE_UNITS", ["N"])


def _set_analogs(c3d, plate_channels: list, extra_analogs: dict) -> None:
    """Store the plate channels, then the extra channels, as ANALOG data with labels and units.

    Parameters
    ----------
    c3d : ezc3d.c3d
        File being built; changed in place.
    plate_channels : list of ndarray, each shape (6, n_analog)
        Per plate, Fx, Fy, Fz (N) and Mx, My, Mz (N*mm).
    extra_analogs : dict of str to (ndarray (n_analog,), str)
        Further channels: label to (values, unit).
    """
    analog_labels, analog_units, analog_rows = [], [], []
    for plate_number, channels in enumerate(plate_channels, start=1):
        for row, (name, unit) in enumerate(_PLATE_CHANNELS):
            analog_labels.append(f"{name}{plate_number}")
            analog_units.append(unit)
            analog_rows.append(channels[row])
    for label, (values, unit) in extra_analogs.items():
        analog_labels.append(label)
        analog_units.append(unit)
        analog_rows.append(values)
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = analog_labels
    c3d["parameters"]["ANALOG"]["DESCRIPTIONS"]["value"] = [""] * len(analog_labels)
    c3d.add_parameter("ANALOG", "UNITS", analog_units)
    c3d.add_parameter("ANALOG", "SCALE", np.ones(len(analog_labels)))
    c3d.add_parameter("ANALOG", "GEN_SCALE", np.array([1.0]))
    c3d["data"]["analogs"] = np.asarray(analog_rows, dtype=float)[np.newaxis, :, :]


def _set_force_platforms(c3d, *, n_plates: int) -> None:
    """Write the FORCE_PLATFORM group: type-2 plates on the first analog channels, corners, origins.

    Parameters
    ----------
    c3d : ezc3d.c3d
        File being built; changed in place.
    n_plates : int
        Number of plates (at most 2, the rows of :data:`PLATE_CORNERS_MM`).
    """
    n_channels = len(_PLATE_CHANNELS)
    _int_parameter(c3d, "FORCE_PLATFORM", "USED", [n_plates])
    _int_parameter(c3d, "FORCE_PLATFORM", "TYPE", [_PLATE_TYPE] * n_plates)
    _int_parameter(c3d, "FORCE_PLATFORM", "ZERO", list(_PLATE_ZERO_FRAMES))
    channel_numbers = np.arange(1, n_channels * n_plates + 1).reshape(n_plates, n_channels).T
    _int_parameter(c3d, "FORCE_PLATFORM", "CHANNEL", channel_numbers)
    c3d.add_parameter("FORCE_PLATFORM", "CORNERS", PLATE_CORNERS_MM[:n_plates].transpose(2, 1, 0).copy())
    c3d.add_parameter("FORCE_PLATFORM", "ORIGIN", PLATE_ORIGINS_MM[:n_plates].T.copy())


def _set_events(c3d, events: list, *, subject: str) -> None:
    """Write the EVENT group, events sorted by time (then context, label).

    Parameters
    ----------
    c3d : ezc3d.c3d
        File being built; changed in place.
    events : list of tuple (str, str, float)
        (context, label, time in s from the capture start).
    subject : str
        Subject name of every event.
    """
    events = sorted(events, key=lambda event: (event[2], event[0], event[1]))
    times = np.array([[0.0] * len(events), [float(event[2]) for event in events]])
    _int_parameter(c3d, "EVENT", "USED", [len(events)])
    c3d.add_parameter("EVENT", "TIMES", times)
    c3d.add_parameter("EVENT", "CONTEXTS", [event[0] for event in events])
    c3d.add_parameter("EVENT", "LABELS", [event[1] for event in events])
    c3d.add_parameter("EVENT", "DESCRIPTIONS", [""] * len(events))
    c3d.add_parameter("EVENT", "SUBJECTS", [subject] * len(events))
    icons = [_ICON_FOOT_STRIKE if event[1] == "Foot Strike" else _ICON_FOOT_OFF for event in events]
    _int_parameter(c3d, "EVENT", "ICON_IDS", icons)
    _int_parameter(c3d, "EVENT", "GENERIC_FLAGS", [0] * len(events))


def _set_trial(c3d, *, point_rate_hz: float, first_frame: int, n_frames: int, subject: str) -> None:
    """Write the TRIAL, SUBJECTS and MANUFACTURER groups.

    Parameters
    ----------
    c3d : ezc3d.c3d
        File being built; changed in place.
    point_rate_hz : float
        Camera rate, Hz.
    first_frame, n_frames : int
        1-based first stored frame of the capture and number of stored frames.
    subject : str
        Subject name for SUBJECTS:NAMES.
    """
    _int_parameter(c3d, "TRIAL", "ACTUAL_START_FIELD", [first_frame, 0])
    _int_parameter(c3d, "TRIAL", "ACTUAL_END_FIELD", [first_frame + n_frames - 1, 0])
    c3d.add_parameter("TRIAL", "CAMERA_RATE", np.array([float(point_rate_hz)]))
    c3d.add_parameter("SUBJECTS", "NAMES", [subject])
    c3d.add_parameter("SUBJECTS", "USES_PREFIXES", np.array([0.0]))
    c3d.add_parameter("MANUFACTURER", "COMPANY", ["gaitstats"])
    c3d.add_parameter("MANUFACTURER", "SOFTWARE", ["gaitstats simulate (simulated data)"])
