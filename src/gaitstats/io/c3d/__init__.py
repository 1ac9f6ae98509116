"""Read C3D motion-capture files (Vicon Nexus and other capture systems) into SI units.

:func:`read_c3d` returns a frozen :class:`C3DTrial`: markers in m, model outputs
(angles in rad, forces in N, moments in N·m, powers in W), analog channels in SI
where ANALOG:UNITS names a known unit, one :class:`ForcePlate` per plate (force on
the foot in N, moment in N·m, centre of pressure in m, all in the lab frame) and
the file's events, times in s.  Conversion happens once, here, from the file's
own unit parameters.

The package, by concern (design notes, conventions and what is refused or warned
about: ``docs/c3d-reader.md``):

``precheck``
    :func:`check_c3d_file`: the header and parameter section, read without ezc3d.
``reader``
    :func:`read_c3d`: the ezc3d 1.7.2 read and the assembly of the trial.
``points``, ``events``, ``plates``, ``forceplatform``
    Markers and model outputs; events; force plates in SI (and
    :func:`remove_plate_offset`); plates computed from the analog channels with
    ezc3d's semantics, in the file's units.
``trial``
    :class:`C3DTrial`.
"""

from __future__ import annotations

from gaitstats.io.c3d.forceplatform import _plates_in_file_units
from gaitstats.io.c3d.plates import ForcePlate, PlateOffset, remove_plate_offset
from gaitstats.io.c3d.points import strip_subject_prefix
from gaitstats.io.c3d.precheck import C3DLayout, _parse_parameters, check_c3d_file
from gaitstats.io.c3d.reader import read_c3d
from gaitstats.io.c3d.trial import C3DTrial

__all__ = [
    "C3DLayout",
    "C3DTrial",
    "ForcePlate",
    "PlateOffset",
    "check_c3d_file",
    "read_c3d",
    "remove_plate_offset",
    "strip_subject_prefix",
]
