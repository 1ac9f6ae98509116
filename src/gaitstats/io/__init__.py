"""Readers for the raw file formats of the lab.

Each submodule parses one format and converts its values to SI units once, on
the way in (see ``STYLE.md`` section 6): :mod:`gaitstats.io.c3d` for Vicon
C3D files (markers, model outputs, analog channels, force platforms, events).
Submodules are imported explicitly (``from gaitstats.io.c3d import read_c3d``);
importing this package loads none of them.
"""

__all__ = []
