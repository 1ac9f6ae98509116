"""POINT entries of a C3D trial: markers and model outputs in SI, subject prefixes, walking direction."""

from __future__ import annotations

import warnings

import numpy as np

from gaitstats.errors import GaitDataWarning
from gaitstats.io.c3d._params import _param, _strings
from gaitstats.io.c3d._units import _ANGLE_TO_RAD, _FORCE_TO_N, _LENGTH_TO_M, _MOMENT_TO_NM, _POWER_TO_W, _factor

__all__ = ["strip_subject_prefix"]


def strip_subject_prefix(label, prefixes):
    """Return ``label`` without the longest matching subject prefix.

    Parameters
    ----------
    label : str
        A POINT label such as ``"A22:LKneeAngles"``.
    prefixes : iterable of str
        Candidate prefixes such as ``["A22:"]``.

    Returns
    -------
    str
        ``"LKneeAngles"``; the label unchanged when no prefix matches.

    Examples
    --------
    >>> strip_subject_prefix("A22:LKneeAngles", ["A22:"])
    'LKneeAngles'
    """
    best = ""
    for prefix in prefixes:
        if prefix and label.startswith(prefix) and len(prefix) > len(best):
            best = prefix
    return label[len(best):] if len(label) > len(best) else label



def _points(path, c3d, params, layout, *, strict=True):
    """Markers and model outputs in SI: (markers, residuals, outputs, point labels, POINT:UNITS in m)."""
    labels = _strings(params, "POINT", "LABELS")
    n_used = int(c3d["data"]["points"].shape[1])  # ezc3d's count (POINT:USED), as the data arrays hold them
    if len(labels) < n_used:
        labels += [f"POINT{i + 1}" for i in range(len(labels), n_used)]
    labels = labels[:n_used]
    prefixes = set(_strings(params, "SUBJECTS", "LABEL_PREFIXES"))
    prefixes |= {f"{name}:" for name in _strings(params, "SUBJECTS", "NAMES") if name}
    stripped = [strip_subject_prefix(lab, prefixes) for lab in labels]
    if len(set(stripped)) < len(stripped):  # several subjects: keep the original labels
        stripped = list(labels)
    if len(set(stripped)) < len(stripped):  # a label used twice: the later ones get #<entry number>
        seen = set()
        for i, lab in enumerate(stripped):
            stripped[i] = lab if lab not in seen else f"{lab}#{i + 1}"
            seen.add(lab)
        labels = [lab if lab == short else short for lab, short in zip(labels, stripped)]
    point_labels = dict(zip(stripped, labels))

    xyz = np.asarray(c3d["data"]["points"][:3], dtype=float)  # (3, n_points, n_frames)
    residual = np.asarray(c3d["data"]["meta_points"]["residuals"][0], dtype=float)
    length = _factor(path, (_param(params, "POINT", "UNITS") or [None])[0], _LENGTH_TO_M, "POINT:UNITS", "mm",
                     strict=strict)
    kinds = {
        "angles": ("ANGLES", "ANGLE_UNITS", _ANGLE_TO_RAD, "deg"),
        "forces": ("FORCES", "FORCE_UNITS", _FORCE_TO_N, "n"),
        "moments": ("MOMENTS", "MOMENT_UNITS", _MOMENT_TO_NM, "nmm"),
        "powers": ("POWERS", "POWER_UNITS", _POWER_TO_W, "w"),
    }
    kind_of = {}
    for kind, (list_name, unit_name, table, default) in kinds.items():
        members = set(_strings(params, "POINT", list_name))
        if not members:
            continue
        unit = (_param(params, "POINT", unit_name) or [None])[0]
        if unit is None:
            warnings.warn(f"{path}: POINT:{list_name} is set but POINT:{unit_name} is missing; "
                          f"assuming {default}.", GaitDataWarning, stacklevel=3)
        factor = _factor(path, unit, table, f"POINT:{unit_name}", default, strict=strict)
        for lab in members:
            kind_of[lab] = (kind, factor)
    markers, residuals = {}, {}
    outputs = {kind: {} for kind in kinds}
    for i, (short, original) in enumerate(zip(stripped, labels)):
        values = xyz[:, i, :].T.copy()
        gap = residual[i] < 0
        values[gap] = np.nan
        if original in kind_of:
            kind, factor = kind_of[original]
            outputs[kind][short] = values * factor
        else:
            markers[short] = values * length
            residuals[short] = np.where(gap, -1.0, residual[i] * length)
    return markers, residuals, outputs, point_labels, length




def _walking_direction(markers, plates, vertical_axis):
    """Walking direction and the rule used (see docs/c3d-reader.md)."""
    horizontal = [a for a in range(3) if a != vertical_axis]
    clouds = [m for m in markers.values() if np.isfinite(m).any()]
    if clouds:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # frames where every marker is missing
            centroid = np.nanmean(np.stack(clouds), axis=0)
        ok = np.isfinite(centroid).all(axis=1)
        if ok.any():
            travel = centroid[ok][-1] - centroid[ok][0]
            axis = horizontal[int(np.argmax(np.abs(travel[horizontal])))]
            if abs(travel[axis]) > 1.0:
                direction = np.zeros(3)
                direction[axis] = np.sign(travel[axis])
                return direction, "marker progression (overground)"
    from gaitstats.signals.contacts import detect_contacts

    cop_travel = np.zeros(3)
    for plate in plates:
        for c in detect_contacts(plate.vertical_force_N, sampling_rate_hz=plate.sampling_rate_hz,
                                 threshold_N=50.0):
            n = c.off_index - c.on_index
            a, b = c.on_index + n // 5, c.on_index + (4 * n) // 5
            step = plate.cop_m[b] - plate.cop_m[a]
            if np.isfinite(step).all():
                cop_travel += step
    if not np.any(cop_travel[horizontal]):
        return None, "unknown (no marker progression and no plate contacts)"
    axis = horizontal[int(np.argmax(np.abs(cop_travel[horizontal])))]
    direction = np.zeros(3)
    if clouds:
        direction[axis] = -np.sign(cop_travel[axis])
        return direction, "against centre-of-pressure travel (treadmill: markers stationary)"
    direction[axis] = np.sign(cop_travel[axis])
    return direction, "along centre-of-pressure travel (no markers)"


