"""Joint angles from marker trajectories (sagittal plane).

Used to align the controller clock to the capture clock (:func:`gaitstats.signals.alignment.
refine_offset_by_signal`): the ankle angle the prosthesis encoder logs and the ankle angle
of the C3D markers are the same motion, up to a constant (marker placement) and a scale
near 1.

Markers (Plug-in Gait lower-body names, device side prefix ``R`` / ``L``):

``KNE``
    lateral femoral epicondyle;
``ANK``
    lateral malleolus;
``HEE``
    calcaneus, at the height of ``TOE``;
``TOE``
    second metatarsal head.

The shank is ``KNE -> ANK``, the foot ``HEE -> TOE``; both are projected onto the
sagittal plane spanned by the walking direction and the vertical.  The angle follows
:mod:`gaitstats.conventions`: dorsiflexion positive, 0 when the foot is perpendicular
to the shank.  This is the raw segment angle, not Plug-in Gait's ``AnkleAngles`` (which
uses the ankle joint centre and a static-trial foot offset): it differs from the encoder
angle by a constant, which the clock refinement fits away.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError

__all__ = [
    "ANKLE_MARKERS",
    "ankle_angle_from_c3d",
    "sagittal_ankle_angle_rad",
    "sagittal_basis",
    "BODY_MASS_TOLERANCE_PCT",
    "model_output_body_mass_kg",
    "sagittal_model_outputs",
]

#: Marker names (without the side prefix) of the sagittal ankle angle.
ANKLE_MARKERS = ("KNE", "ANK", "HEE", "TOE")


def _direction(value, what, source):
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        if value not in (0, 1, 2):
            raise GaitDataError(f"{source}: {what} axis must be 0, 1 or 2; got {value}.")
        out = np.zeros(3)
        out[int(value)] = 1.0
        return out
    if value is None:
        raise GaitDataError(f"{source}: the {what} direction is unknown; the sagittal plane cannot be set up.")
    out = np.asarray(value, dtype=float).ravel()
    if out.shape != (3,) or not np.isfinite(out).all() or not np.linalg.norm(out) > 0:
        raise GaitDataError(f"{source}: {what} direction must be a non-zero 3-vector or an axis index; "
                            f"got {value!r}.")
    return out / np.linalg.norm(out)


def sagittal_basis(walking_axis, vertical_axis, *, source: str = "trial") -> tuple[np.ndarray, np.ndarray]:
    """Return the unit forward and up vectors of the sagittal plane.

    Parameters
    ----------
    walking_axis : int or array_like, shape (3,)
        Walking direction in the lab frame: an axis index (the positive direction of that
        axis) or a vector (``C3DTrial.walking_direction``).
    vertical_axis : int or array_like, shape (3,)
        Up: an axis index (positive = up) or a vector.
    source : str, optional
        File or trial name for messages.

    Returns
    -------
    forward, up : ndarray, shape (3,)
        Orthonormal; ``forward`` is the walking direction with its vertical part removed.
    """
    up = _direction(vertical_axis, "vertical", source)
    forward = _direction(walking_axis, "walking", source)
    forward = forward - (forward @ up) * up
    norm = np.linalg.norm(forward)
    if norm < 1e-6:
        raise GaitDataError(f"{source}: the walking direction {walking_axis!r} is vertical; "
                            "expected a horizontal direction.")
    return forward / norm, up


def sagittal_ankle_angle_rad(markers: Mapping[str, np.ndarray], *, side: str, walking_axis, vertical_axis,
                             source: str = "trial") -> np.ndarray:
    """Return the sagittal ankle angle of one leg from its markers, rad.

    Parameters
    ----------
    markers : mapping of str to array_like, shape (n, 3)
        Marker trajectories in the lab frame (any length unit; m in gaitstats), keyed by
        label: ``RKNE``, ``RANK``, ``RHEE``, ``RTOE`` (right) or the ``L`` ones (left).
        NaN marks a gap.
    side : {"left", "right"}
        Which leg.
    walking_axis, vertical_axis : int or array_like, shape (3,)
        See :func:`sagittal_basis`.
    source : str, optional
        File name for messages.

    Returns
    -------
    ndarray, shape (n,)
        Ankle angle, dorsiflexion positive, 0 with the heel-toe line perpendicular to
        the shank, in (-pi, pi]; NaN in frames where a marker is missing.

    Raises
    ------
    GaitDataError
        A marker is absent, the side is not left/right, or the directions are unusable.
    """
    if side not in ("left", "right"):
        raise GaitDataError(f"{source}: side must be 'left' or 'right' for the ankle angle; got {side!r}.")
    prefix = "R" if side == "right" else "L"
    wanted = [prefix + name for name in ANKLE_MARKERS]
    missing = [m for m in wanted if m not in markers]
    if missing:
        raise GaitDataError(
            f"{source}: cannot compute the {side} ankle angle: markers {missing} missing; expected "
            f"{wanted} (Plug-in Gait names); found {sorted(markers)}."
        )
    knee, ankle, heel, toe = (np.asarray(markers[m], dtype=float) for m in wanted)
    shapes = {m.shape for m in (knee, ankle, heel, toe)}
    if len(shapes) != 1 or knee.ndim != 2 or knee.shape[1] != 3:
        raise GaitDataError(f"{source}: markers {wanted} must be arrays of the same shape (n, 3); "
                            f"got {[np.shape(markers[m]) for m in wanted]}.")
    forward, up = sagittal_basis(walking_axis, vertical_axis, source=source)
    shank = ankle - knee                 # points down the shank
    foot = toe - heel                    # points forward along the foot
    # shank: forward rotation from the downward vertical; foot: toe-down rotation from horizontal
    shank_angle = np.arctan2(shank @ forward, -(shank @ up))
    foot_angle = np.arctan2(-(foot @ up), foot @ forward)
    angle = shank_angle - foot_angle     # dorsiflexion (toe towards the shank) positive
    return np.angle(np.exp(1j * angle))  # wrap to (-pi, pi]


def ankle_angle_from_c3d(c3d, side: str) -> tuple[np.ndarray, np.ndarray]:
    """Return the capture time and sagittal ankle angle of one leg of a C3D trial.

    Parameters
    ----------
    c3d : gaitstats.io.c3d.C3DTrial
        Uses ``markers``, ``point_time_s``, ``walking_direction`` and the vertical axis
        and up sign of the first force plate (``+z`` up without plates).
    side : {"left", "right"}

    Returns
    -------
    time_s, angle_rad : ndarray, shape (n_frames,)
        Capture time, s, and the angle of :func:`sagittal_ankle_angle_rad`, rad (NaN in gaps).
    """
    source = str(c3d.path)
    if c3d.walking_direction is None:
        raise GaitDataError(f"{source}: walking direction unknown ({c3d.walking_direction_rule}); "
                            "cannot compute the sagittal ankle angle from the markers.")
    if c3d.force_plates:
        up = np.zeros(3)
        up[c3d.force_plates[0].vertical_axis] = c3d.force_plates[0].up_sign
    else:
        up = 2
    angle = sagittal_ankle_angle_rad(c3d.markers, side=side, walking_axis=c3d.walking_direction,
                                     vertical_axis=up, source=source)
    return np.asarray(c3d.point_time_s, dtype=float), angle


#: Plug-in Gait output label (after the side letter) of each joint.
_MODEL_JOINTS = (("ankle", "Ankle"), ("knee", "Knee"))


#: Largest accepted difference between PROCESSING:Bodymass and the subject's mass_kg, %.
BODY_MASS_TOLERANCE_PCT = 2.0


def model_output_body_mass_kg(c3d, subject_mass_kg: float | None) -> float | None:
    """The mass the per-kg model outputs of a file were divided by, kg.

    ``PROCESSING:Bodymass`` when the file has it (Nexus divided by that), else the
    subject's ``mass_kg``.  A :class:`~gaitstats.errors.GaitDataWarning` names both when
    they differ by more than :data:`BODY_MASS_TOLERANCE_PCT`.
    """
    import warnings

    from gaitstats.errors import GaitDataWarning

    file_mass = getattr(c3d, "body_mass_kg", None)
    if file_mass is None:
        return subject_mass_kg
    if subject_mass_kg and abs(file_mass - subject_mass_kg) > BODY_MASS_TOLERANCE_PCT / 100 * subject_mass_kg:
        warnings.warn(f"{c3d.path}: PROCESSING:Bodymass is {file_mass:.2f} kg but subject.yaml says mass_kg "
                      f"{subject_mass_kg:g} kg ({100 * (file_mass / subject_mass_kg - 1):+.1f} %); the model "
                      "outputs are per kg of the file's mass, so it is used to undo that; per-kg results use "
                      "mass_kg.", GaitDataWarning, stacklevel=2)
    return file_mass


def sagittal_model_outputs(c3d, side: str, *, body_mass_kg: float | None = None,
                           label_suffix: str = "") -> pd.DataFrame:
    """Sagittal angles, velocities, moments and powers of one leg from a C3D file's model outputs.

    Parameters
    ----------
    c3d : gaitstats.io.c3d.C3DTrial
        Uses ``model_outputs`` (``<S>AnkleAngles``, ``<S>KneeAngles``, ``<S>AnkleMoment``,
        ``<S>KneeMoment``: first component = sagittal; ``<S>AnklePower``, ``<S>KneePower``:
        the total joint power is the third component, as Plug-in Gait writes it),
        ``model_output_units`` and ``point_time_s``.
    side : {"left", "right"}
        Which leg (``S`` = ``L`` or ``R``).
    body_mass_kg : float, optional
        The mass that per-kg moments and powers were divided by
        (:func:`model_output_body_mass_kg`); needed when the file's are per kg.
    label_suffix : str, optional
        Suffix of the model's labels, e.g. ``"_CGM_2.4"`` for pyCGM2's ``LAnkleAngles_CGM_2.4``
        (config ``model_outputs.label_suffix``; Plug-in Gait's labels have none).

    Returns
    -------
    DataFrame
        ``time_s`` and, per joint whose angles are present, ``<joint>_angle_rad``,
        ``<joint>_velocity_rad_s`` (central differences of the angle) and, when present,
        ``<joint>_moment_Nm`` and ``<joint>_power_W``, absolute (per-kg values times
        ``body_mass_kg``).

    Raises
    ------
    GaitDataError
        If ``side`` is not left or right, the file has no ankle angles for that side, or
        its moments or powers are per kg and no body mass is given.
    """
    if side not in ("left", "right"):
        raise GaitDataError(f"{c3d.path}: the side of the model outputs must be 'left' or 'right'; found {side!r}.")
    prefix = "R" if side == "right" else "L"
    outputs = c3d.model_outputs
    time = c3d.point_time_s
    columns = {"time_s": time}
    scale = {kind: _absolute_scale(c3d, kind, body_mass_kg) for kind in ("moments", "powers")}
    for joint, label in _MODEL_JOINTS:
        angle = outputs.get("angles", {}).get(f"{prefix}{label}Angles{label_suffix}")
        moment = outputs.get("moments", {}).get(f"{prefix}{label}Moment{label_suffix}")
        power = outputs.get("powers", {}).get(f"{prefix}{label}Power{label_suffix}")
        if angle is None:
            continue
        theta = np.asarray(angle, dtype=float)[:, 0]
        columns[f"{joint}_angle_rad"] = theta
        columns[f"{joint}_velocity_rad_s"] = np.gradient(theta, time)
        if moment is not None:
            columns[f"{joint}_moment_Nm"] = np.asarray(moment, dtype=float)[:, 0] * scale["moments"]
        if power is not None:
            columns[f"{joint}_power_W"] = np.asarray(power, dtype=float)[:, 2] * scale["powers"]
    if "ankle_angle_rad" not in columns:
        raise GaitDataError(
            f"{c3d.path}: no {prefix}AnkleAngles{label_suffix} model output (POINT:ANGLES) for the {side} side; "
            f"found angles {sorted(outputs.get('angles', {}))}."
        )
    return pd.DataFrame(columns)


def _absolute_scale(c3d, kind: str, body_mass_kg: float | None) -> float:
    """Factor from the file's moments or powers to N·m or W: the body mass when they are per kg."""
    unit = getattr(c3d, "model_output_units", {}).get(kind, "")
    if not unit.endswith("/kg"):
        return 1.0
    if not body_mass_kg or not body_mass_kg > 0:
        raise GaitDataError(
            f"{c3d.path}: the {kind} model outputs are per kg ({unit}) but the file has no PROCESSING:Bodymass "
            "and no body mass was given; set mass_kg in subject.yaml."
        )
    return float(body_mass_kg)
