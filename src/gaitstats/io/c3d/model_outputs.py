"""Model outputs per kilogram: the Plug-in Gait / pyCGM2 / Nexus convention, decided once per file.

Vicon's biomechanical models (Plug-in Gait, pyCGM2's CGM 2.x, and Nexus writing either)
store joint moments in N·mm **per kg of body mass** and joint powers in W **per kg**,
while the file's ``POINT:MOMENT_UNITS`` and ``POINT:POWER_UNITS`` say ``Nmm`` and ``W``
(all four model-output files of ``../shared/data/c3d`` do, and ``PROCESSING:Bodymass``
holds the mass they were divided by).  Taken at their word, the units make every moment
and power 50-80 times too small, which no check downstream could tell from a weak
push-off.  So the unit parameter gives the scale (N·mm -> N·m) and this module decides
whether the values are per kg:

* ``per_kg=True`` / ``False``: as the lab says (config ``c3d.model_outputs_per_kg``);
* ``per_kg=None`` ("auto"): per kg unless the values can only be absolute.  A human
  sagittal ankle or knee moment is at most about 3 N·m/kg in walking and running
  (Winter 2009, ch. 5; Schwartz et al. 2008) and a joint power at most about 15 W/kg
  (sprinting, ankle), while an absolute moment of an adult is 50-200 N·m and a power
  100-1000 W.  Values above :data:`MAX_PER_KG` are taken as absolute.
"""

from __future__ import annotations

import numpy as np

from gaitstats.io.c3d._params import _param

__all__ = ["MAX_PER_KG", "model_output_units", "processing_body_mass_kg"]

#: Largest believable per-kg value of each kind, in N·m/kg and W/kg: a file whose largest
#: finite value is above it holds absolute values.  About 3x the largest value in gait.
MAX_PER_KG = {"moments": 10.0, "powers": 40.0}
#: The SI units of each kind, per kg and absolute.
_UNITS = {"moments": ("N*m/kg", "N*m"), "powers": ("W/kg", "W")}


def _largest(values: dict) -> float:
    finite = [np.abs(v[np.isfinite(v)]).max() for v in values.values() if np.isfinite(v).any()]
    return float(max(finite)) if finite else 0.0


def model_output_units(outputs: dict, *, per_kg: bool | None, path) -> tuple[dict, list[str]]:
    """Decide the unit of the moment and power model outputs of one file.

    Parameters
    ----------
    outputs : dict
        ``{"moments": {label: ndarray (n_frames, 3)}, "powers": {...}, ...}`` in N·m and W
        as the unit parameters give them (values per kg still divided by the mass).
    per_kg : bool or None
        True or False: as given.  None: per kg unless a value exceeds :data:`MAX_PER_KG`.
    path : Path
        The file, for the notes.

    Returns
    -------
    units : dict
        ``{"moments": "N*m/kg" or "N*m", "powers": "W/kg" or "W"}`` for the kinds the file has.
    notes : list of str
        What was decided for a file whose values are absolute under ``per_kg=None``.

    Examples
    --------
    >>> moments = {"LAnkleMoment": np.array([[1.5, 0.1, 0.2]])}
    >>> model_output_units({"moments": moments}, per_kg=None, path="a.c3d")[0]
    {'moments': 'N*m/kg'}
    >>> model_output_units({"moments": {"LAnkleMoment": np.array([[95.0, 1, 2]])}}, per_kg=None,
    ...                    path="a.c3d")[0]
    {'moments': 'N*m'}
    """
    units, notes = {}, []
    for kind, (per_kg_unit, absolute_unit) in _UNITS.items():
        values = outputs.get(kind) or {}
        if not values:
            continue
        if per_kg is not None:
            units[kind] = per_kg_unit if per_kg else absolute_unit
            continue
        largest = _largest(values)
        if largest > MAX_PER_KG[kind]:
            units[kind] = absolute_unit
            notes.append(f"{path}: the {kind} model outputs reach {largest:.4g} {absolute_unit}, more than "
                         f"{MAX_PER_KG[kind]:g} {per_kg_unit} can be, so they are read as absolute "
                         f"({absolute_unit}), not per kg as Vicon models write them. Set "
                         "c3d.model_outputs_per_kg in config/config.yaml to say which.")
        else:
            units[kind] = per_kg_unit
    return units, notes


def processing_body_mass_kg(params) -> float | None:
    """``PROCESSING:Bodymass`` (Nexus' subject mass, kg), or None when absent or not positive."""
    value = _param(params, "PROCESSING", "Bodymass")
    if value is None:
        return None
    value = np.ravel(value)
    if value.size == 0 or not np.issubdtype(value.dtype, np.number) or not value[0] > 0:
        return None
    return float(value[0])
