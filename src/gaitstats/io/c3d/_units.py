"""Unit strings of C3D files and their factors to SI (STYLE.md section 6: convert once, on the way in)."""

from __future__ import annotations

import math
import warnings

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = []

# Factors to SI, keyed by the unit strings found in real files (lower case, no spaces).
_LENGTH_TO_M = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
_FORCE_TO_N = {"n": 1.0, "nt": 1.0, "newton": 1.0, "newtons": 1.0, "kn": 1e3}
_MOMENT_TO_NM = {
    "nmm": 1e-3, "n.mm": 1e-3, "n*mm": 1e-3, "ntmm": 1e-3, "n·mm": 1e-3,
    "nm": 1.0, "n.m": 1.0, "n*m": 1.0, "ntm": 1.0, "n·m": 1.0,
}
_ANGLE_TO_RAD = {"deg": math.pi / 180.0, "degree": math.pi / 180.0, "degrees": math.pi / 180.0, "rad": 1.0}
_POWER_TO_W = {"w": 1.0, "mw": 1e-3, "kw": 1e3}
_VOLTAGE_TO_V = {"v": 1.0, "mv": 1e-3, "uv": 1e-6}
_SI_NAME = {"length": "m", "force": "N", "moment": "N*m", "angle": "rad", "power": "W", "voltage": "V"}
_TABLES = {
    "length": _LENGTH_TO_M, "force": _FORCE_TO_N, "moment": _MOMENT_TO_NM,
    "angle": _ANGLE_TO_RAD, "power": _POWER_TO_W, "voltage": _VOLTAGE_TO_V,
}


def _unit_key(unit):
    return str(unit).strip().lower().replace(" ", "")


def _to_si(unit):
    """Return (factor, si_unit, quantity) for a unit string, or None when unknown."""
    key = _unit_key(unit)
    for quantity, table in _TABLES.items():
        if key in table:
            return table[key], _SI_NAME[quantity], quantity
    return None



#: Spelled-out unit names; a unit string that is the start of one of them (a cut-off
#: CHAR parameter such as ``'mete'``) is taken as that unit when not reading strictly.
_SPELLED_OUT = {"millimeters": "mm", "millimetres": "mm", "centimeters": "cm", "centimetres": "cm",
                "meters": "m", "metres": "m", "newtons": "n", "degrees": "deg", "radians": "rad", "watts": "w"}


def _assumed_unit(key, table, default):
    """Key of ``table`` a lenient read assumes for the unknown unit ``key``, and why."""
    for name, unit in _SPELLED_OUT.items():
        if len(key) >= 3 and name.startswith(key) and unit in table:
            return unit, f"'{unit}' (the start of '{name}')"
    return default, f"'{default}' (the C3D default)"


def _factor(path, unit, table, what, default, *, strict=True):
    """SI factor for a unit parameter of the file.

    Unknown units raise GaitDataError with ``strict``; otherwise a GaitDataWarning says
    which unit was assumed.
    """
    if unit is None:
        return table[default]
    key = _unit_key(unit)
    if key in table:
        return table[key]
    message = (f"{path}: unknown {what} {unit!r}; expected one of {sorted(table)}.")
    if strict:
        raise GaitDataError(f"{message} Fix the unit parameter in the file or add the unit to gaitstats.io.c3d.")
    assumed, why = _assumed_unit(key, table, default)
    warnings.warn(f"{message} Assumed {why}; values in that unit are doubtful for analysis.", GaitDataWarning,
                  stacklevel=4)
    return table[assumed]
