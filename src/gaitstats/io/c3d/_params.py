"""Access to ezc3d's parameter dictionary (``c3d["parameters"]``)."""

from __future__ import annotations

__all__ = []


def _param(params, group, name, default=None):
    try:
        return params[group][name]["value"]
    except KeyError:
        return default


def _strings(params, group, name):
    """A CHAR parameter with its continuation (LABELS, LABELS2, ...), stripped."""
    values = list(_param(params, group, name, []) or [])
    k = 2
    while _param(params, group, f"{name}{k}") is not None:
        values += list(_param(params, group, f"{name}{k}"))
        k += 1
    return [str(v).strip() for v in values]

