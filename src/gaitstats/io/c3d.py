"""Read C3D motion-capture files (Vicon Nexus and older systems) into SI units.

:func:`read_c3d` returns a frozen :class:`C3DTrial`: markers in m, model outputs
(angles in rad, forces in N, moments in N·m, powers in W), analog channels in SI
where ANALOG:UNITS names a known unit, one :class:`ForcePlate` per plate (force on
the foot in N, moment in N·m, centre of pressure in m, all in the lab frame) and
the file's events, times in s.  Conversion happens once, here, from the file's
own unit parameters (POINT:UNITS, POINT:ANGLE_UNITS, FORCE_UNITS, MOMENT_UNITS,
POWER_UNITS, ANALOG:UNITS, FORCE_PLATFORM:UNITS).

Reading is done by ezc3d 1.7.2, but only after :func:`check_c3d_file` has read
the header and the whole parameter section itself.  The force plates are computed
here from the analog channels (see *Force plates* below), not by ezc3d's
``extract_forceplat_data=True``, whose Python wrapper builds them sample by sample
(about 90 % of the read time of the demo files).

Why the byte-level pre-check
----------------------------
ezc3d 1.7.2 was tried (each call in its own subprocess) on truncated and
corrupted copies of the ten files in ``shared/data/c3d``:

* a zero-byte file raises ``OSError: File is empty``, a file cut inside the
  header or parameter section raises ``RuntimeError`` or ``OSError`` (ezc3d
  raises both kinds);
* a file cut inside the data section is **read without any error**, with fewer
  frames than the header promises (e.g. 333 of 337 frames of ``test_small.c3d``);
* random bytes written into the parameter section made ezc3d **segfault**
  (signal 11) or **hang** (> 30 s) in 4 of 180 corrupted copies; one of the
  segfaults is simply a missing ANALOG:SCALE (or ANALOG:OFFSET) parameter in an
  otherwise well-formed file.

So :func:`check_c3d_file` refuses, before ezc3d ever sees the file: a missing or
empty file, a header whose parameter-section pointer or key byte (80) is wrong,
a processor type other than 84 (Intel) or 85 (DEC) -- SGI/MIPS (86) is refused
with its own message because ezc3d 1.7.2 cannot read it --, a parameter section
whose records do not chain cleanly (name, group id, data type, dimensions and
next-record offset all checked), missing POINT/ANALOG basics, and a file shorter
than header + parameters + ``n_frames`` frames of data.  ANALOG:USED/SCALE/OFFSET/GEN_SCALE/RATE must
exist (with one SCALE and OFFSET per channel) whenever the header announces
analog samples, the header's analog samples per frame must be a whole number per
channel, and ANALOG:RATE must equal POINT:RATE times that number (ezc3d takes the
analog rate from the header and never compares it with ANALOG:RATE).  Every
FORCE_PLATFORM:CHANNEL entry of a used plate must name a channel 1..ANALOG:USED
(otherwise the plates could not be computed and the trial would be read without
them; ezc3d's own plate extraction fails there with a 0-based channel number).
Every corrupted copy that crashed or hung ezc3d in that experiment is refused by
these checks, and a second run of 160 corrupted copies produced no crash among
those that passed, so files that pass are read
in-process rather than in a child process.  ``tests/test_io_c3d.py`` keeps the
missing-ANALOG:SCALE case as a regression test.  ezc3d is never called with
``ignore_bad_formatting=True``.  Any
``RuntimeError``/``OSError``/``ValueError`` from ezc3d becomes a
:class:`GaitDataError` naming the file with ezc3d's message.  If only the force
plates cannot be computed (a plate type ezc3d 1.7.2 does not support, or a missing,
mistyped or wrongly sized FORCE_PLATFORM parameter), the trial is read without
plates and a :class:`GaitDataWarning` says why: it carries the one-line message of
the :class:`GaitDataError` the plate computation raised (file, plate, parameter,
what was expected and what was found).

After reading, every loaded plate (one whose vertical force changes by 50 N or
more) must show an unloaded level within ±100 N of 0 N, found by
:func:`gaitstats.io.treadmill.unloaded_offset` -- the same routine that removes
the offset of treadmill belts and that :func:`remove_plate_offset` uses -- so
``gaitstats validate`` refuses a plate that is never unloaded (its offset could
not be removed).  A plate that is never stepped on (test_small plate 3 rests at
about +30 N) is not checked.

Conventions
-----------
Time
    Sample ``i`` (0-based) of the stored point data is at
    ``(first_frame - 1 + i) / point_rate_hz``; analog sample ``j`` at
    ``((first_frame - 1) * ratio + j) / analog_rate_hz``.  EVENT:TIMES and the
    header events count from the start of the capture, on the same clock, so an
    event time can be compared with :attr:`C3DTrial.point_time_s` directly.
Vertical axis
    The lab axis most nearly parallel to the plate normal (the cross product of
    two corner edges).  "Up" is the side of the plate surface where the markers
    are (median marker height); without markers, the positive axis.
Force plates
    Computed, vectorised, from the analog channels (as ezc3d reads them) and
    FORCE_PLATFORM:TYPE, CHANNEL, CORNERS, ORIGIN and CAL_MATRIX, with the semantics
    of ezc3d 1.7.2's ``ForcePlatform`` (``src/modules/ForcePlatforms.cpp``), so that
    force and moment equal those of ``extract_forceplat_data=True``: plate axes from
    the corners (x = corner 1 - corner 2, z = x cross (corner 1 - corner 4), y = z
    cross x); ORIGIN negated when its z is positive (x, y set to 0 for type 1); type
    2 takes the six channels as force and moment, type 4 multiplies them by
    CAL_MATRIX (``CAL_MATRIX[i, j, plate]`` weights channel j in output i), type 3
    sums the eight Kistler channels; types 2-4 add ``force x origin`` to the moment;
    type 1 gives ``force x CoP - Tz``.  Types 1-4 are computed, as in ezc3d; the
    same parameters must be present as for ezc3d (CAL_MATRIX for types 1, 3 and 4).
Force on the foot
    The plate's own force, rotated into the lab frame as above.  If, during
    loading, that force points down, force and moment are negated, so
    :attr:`ForcePlate.force_N` is always the force the ground exerts on the foot
    and :attr:`ForcePlate.vertical_force_N` is positive upwards.
Moment units of plate channels
    ezc3d takes the plate moment unit to be FORCE_PLATFORM:UNITS times
    POINT:UNITS (N·mm for every file here).  When ANALOG:UNITS of the moment
    channels says otherwise, the unit under which the centre of pressure lands on
    the plate wins (``gait-pig.c3d`` says ``Nm`` but holds N·mm) and a
    :class:`GaitDataWarning` says so.
Walking direction
    See :func:`_walking_direction`: the horizontal axis along which the marker
    cloud travels more than 1 m (overground, sign of travel); otherwise
    (treadmill, or no markers) the horizontal axis along which the centre of
    pressure travels most during contacts, pointing against that travel when
    markers are present and stationary (the belt carries the loaded foot
    backwards) and along it when there are no markers.
"""

from __future__ import annotations

import math
import struct
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError, GaitDataWarning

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

_BLOCK = 512
_PARAMETER_KEY = 80
_PROCESSORS = {84: "Intel", 85: "DEC", 86: "SGI/MIPS"}
_DATA_TYPES = {-1: 1, 1: 1, 2: 2, 4: 4}  # C3D parameter type -> bytes per element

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


# --------------------------------------------------------------------------------------
# Byte-level pre-check
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class C3DLayout:
    """What the header and parameter section of a C3D file say, read without ezc3d.

    Attributes
    ----------
    processor : str
        ``"Intel"`` or ``"DEC"`` (``"SGI/MIPS"`` files are refused).
    n_points : int
        Number of POINT entries per frame (header word 2).
    n_analog_per_frame : int
        Analog samples per point frame, all channels (header word 3).
    first_frame, last_frame : int
        1-based frame numbers of the first and last stored frame (header words 4-5).
    data_start_block : int
        1-based 512-byte block where the data section starts.
    float_storage : bool
        True when POINT:SCALE < 0 (4-byte floats), False for 2-byte integers.
    point_rate_hz : float
        Header frame rate, Hz.
    expected_size_bytes : int
        Smallest file size that holds every frame the header promises, bytes.
    header_events : tuple of (str, float)
        Header event-block labels and times (s from the start of the capture).
    """

    processor: str
    n_points: int
    n_analog_per_frame: int
    first_frame: int
    last_frame: int
    data_start_block: int
    float_storage: bool
    point_rate_hz: float
    expected_size_bytes: int
    header_events: tuple = ()

    @property
    def n_frames(self):
        """Number of stored point frames."""
        return self.last_frame - self.first_frame + 1


def _floats(raw, offset, count, processor):
    chunk = raw[offset : offset + 4 * count]
    if processor == "DEC":
        # DEC F-float: swap the two 16-bit words, read as IEEE little-endian, divide by 4.
        words = np.frombuffer(chunk, dtype="<u2").reshape(-1, 2)[:, ::-1].copy()
        return np.frombuffer(words.tobytes(), dtype="<f4").astype(float) / 4.0
    return np.frombuffer(chunk, dtype="<f4").astype(float)


def _refuse(path, what):
    raise GaitDataError(f"{path}: {what}")


def _parse_parameters(raw, path, start, stop, processor):
    """Walk the parameter records; return {(GROUP, PARAM): (type, dims, offset)}."""
    groups, params, pending = {}, {}, []
    pos = start + 4
    while True:
        if pos + 2 > stop:
            _refuse(path, f"parameter section runs past byte {stop} without an end record "
                          "(expected a record with name length 0 or next-offset 0); the file is "
                          "truncated or corrupt. Re-export it from the capture software.")
        nchar, gid = struct.unpack_from("<bb", raw, pos)
        if nchar == 0:
            break
        n = abs(nchar)
        name_bytes = raw[pos + 2 : pos + 2 + n]
        if len(name_bytes) < n or not all(32 < b < 127 for b in name_bytes) or gid == 0:
            _refuse(path, f"corrupt parameter record at byte {pos}: expected a printable name and a "
                          f"non-zero group id, found name bytes {bytes(name_bytes)!r} and group id {gid}. "
                          "The parameter section is damaged; re-export the file.")
        name = name_bytes.decode("ascii").upper()
        off_pos = pos + 2 + n
        if off_pos + 2 > stop:
            _refuse(path, f"parameter record {name!r} at byte {pos} is cut off by the end of the "
                          f"parameter section (byte {stop}); the file is truncated or corrupt.")
        (next_off,) = struct.unpack_from("<h", raw, off_pos)
        next_pos = off_pos + next_off if next_off != 0 else None
        if next_pos is not None and not (off_pos + 2 < next_pos <= stop):
            _refuse(path, f"parameter record {name!r} at byte {pos} points to the next record at byte "
                          f"{next_pos}, outside the parameter section (bytes {start}-{stop}); "
                          "the parameter section is damaged.")
        body = off_pos + 2
        limit = next_pos if next_pos is not None else stop
        if gid < 0:
            if body + 1 > limit or body + 1 + raw[body] > limit:
                _refuse(path, f"group record {name!r} at byte {pos} is longer than its slot; "
                              "the parameter section is damaged.")
            if -gid in groups:
                _refuse(path, f"group id {-gid} is defined twice ({groups[-gid]!r} and {name!r}); "
                              "the parameter section is damaged.")
            groups[-gid] = name
        else:
            if body + 2 > limit:
                _refuse(path, f"parameter record {name!r} at byte {pos} is cut off; the parameter "
                              "section is damaged.")
            dtype, ndims = struct.unpack_from("<bB", raw, body)
            if dtype not in _DATA_TYPES or ndims > 7:
                _refuse(path, f"parameter {name!r} at byte {pos}: expected data type -1, 1, 2 or 4 and "
                              f"at most 7 dimensions, found type {dtype} with {ndims} dimensions; "
                              "the parameter section is damaged.")
            dims = tuple(raw[body + 2 : body + 2 + ndims])
            data_pos = body + 2 + ndims
            size = _DATA_TYPES[dtype] * int(np.prod(dims, dtype=np.int64)) if ndims else _DATA_TYPES[dtype]
            if data_pos + size + 1 > limit or data_pos + size + 1 + raw[data_pos + size] > limit:
                _refuse(path, f"parameter {name!r} at byte {pos}: its {size} data bytes (dimensions "
                              f"{list(dims)}) do not fit before the next record at byte {limit}; "
                              "the parameter section is damaged.")
            pending.append((gid, name, dtype, dims, data_pos))
        if next_pos is None:
            break
        pos = next_pos
    for gid, name, dtype, dims, data_pos in pending:
        # A parameter whose group record is missing (TYPE-2.C3D has some) lands in a
        # group without a name, as ezc3d does.
        params[(groups.get(gid, ""), name)] = (dtype, dims, data_pos)
    return params


def _first_number(raw, params, key, processor):
    """First numeric value of a parameter, or None when absent or empty."""
    if key not in params:
        return None
    dtype, dims, pos = params[key]
    if dims and int(np.prod(dims)) == 0:
        return None
    if dtype == 4:
        return float(_floats(raw, pos, 1, processor)[0])
    if dtype == 2:
        return struct.unpack_from("<h", raw, pos)[0]
    if dtype == 1:
        return struct.unpack_from("<b", raw, pos)[0]
    return None


def _numbers(raw, params, key, processor):
    """Every numeric value of a parameter (first dimension fastest), or None when absent."""
    if key not in params:
        return None
    dtype, dims, pos = params[key]
    count = int(np.prod(dims)) if dims else 1
    if dtype == 4:
        return _floats(raw, pos, count, processor)
    if dtype == 2:
        return np.frombuffer(raw, dtype="<i2", count=count, offset=pos).astype(int)
    if dtype == 1:
        return np.frombuffer(raw, dtype="<i1", count=count, offset=pos).astype(int)
    return None


#: Analog channels per plate of each FORCE_PLATFORM:TYPE (rows of FORCE_PLATFORM:CHANNEL used).
_PLATE_CHANNELS = {1: 6, 2: 6, 3: 8, 4: 6}


def _check_analog_rate(path, raw, params, processor, n_analog_per_frame, a_used, p_rate):
    """ANALOG:USED and ANALOG:RATE must agree with the header's analog samples per frame."""
    if not a_used or a_used <= 0 or n_analog_per_frame % a_used:
        _refuse(path, f"the header has {n_analog_per_frame} analog samples per frame, which is not a "
                      f"whole number of samples for ANALOG:USED = {a_used} channels; expected a multiple "
                      "of ANALOG:USED. The file is inconsistent; re-export it.")
    ratio = n_analog_per_frame // a_used
    a_rate = _first_number(raw, params, ("ANALOG", "RATE"), processor)
    expected = p_rate * ratio
    if a_rate is not None and math.isclose(a_rate, expected, rel_tol=1e-6, abs_tol=1e-6):
        return
    header = (f"header: {n_analog_per_frame} analog samples per frame = {a_used} channels x {ratio}")
    multiple = a_rate is not None and a_rate > 0 and math.isclose(a_rate / p_rate, round(a_rate / p_rate),
                                                                  rel_tol=0, abs_tol=1e-6)
    what = ("disagrees with the header at" if multiple else "is not an integer multiple of")
    _refuse(path, f"ANALOG:RATE {a_rate:g} Hz {what} POINT:RATE {p_rate:g} Hz ({header}); expected "
                  f"ANALOG:RATE = {expected:g} Hz. Correct ANALOG:RATE (or the analog ratio) in the capture "
                  "software and re-export the file.")


def _check_plate_channels(path, raw, params, processor, a_used):
    """Every FORCE_PLATFORM:CHANNEL entry of a used plate must name an existing analog channel.

    ezc3d 1.7.2 otherwise fails in its plate extraction with a 0-based channel number.
    """
    n_plates = _first_number(raw, params, ("FORCE_PLATFORM", "USED"), processor)
    if not n_plates or n_plates <= 0 or ("FORCE_PLATFORM", "CHANNEL") not in params:
        return
    dims = params[("FORCE_PLATFORM", "CHANNEL")][1]
    table = _numbers(raw, params, ("FORCE_PLATFORM", "CHANNEL"), processor)
    if table is None or len(dims) != 2:
        return
    rows = dims[0]
    types = _numbers(raw, params, ("FORCE_PLATFORM", "TYPE"), processor)
    n_channels = a_used or 0
    for k in range(min(n_plates, dims[1])):
        plate_type = int(types[k]) if types is not None and k < len(types) else None
        column = table[k * rows : k * rows + min(rows, _PLATE_CHANNELS.get(plate_type, rows))]
        for row, channel in enumerate(column, start=1):
            if not 1 <= channel <= n_channels:
                _refuse(path, f"plate {k + 1}: FORCE_PLATFORM:CHANNEL names analog channel {int(channel)} "
                              f"(its channel {row} of {len(column)}), but ANALOG:USED is {n_channels}; "
                              f"expected channel numbers 1-{n_channels}. Correct FORCE_PLATFORM:CHANNEL in "
                              "the capture software and re-export the file.")


def check_c3d_file(path):
    """Check the header and parameter section of a C3D file without ezc3d.

    Parameters
    ----------
    path : str or Path
        The C3D file.

    Returns
    -------
    C3DLayout
        What the header and parameters say about the data section.

    Raises
    ------
    GaitDataError
        When the file is missing, empty, not a C3D file, uses SGI/MIPS byte order,
        has a damaged parameter section, or is shorter than its header promises.
        The message names the file, what was expected and what was found.
    """
    path = Path(path)
    if not path.is_file():
        _refuse(path, "no such file (expected a C3D file).")
    raw = path.read_bytes()
    if len(raw) == 0:
        _refuse(path, "the file is empty (0 bytes); expected a C3D file of at least 1024 bytes "
                      "(header and parameter blocks). Copy or export it again.")
    if len(raw) < 2 * _BLOCK:
        _refuse(path, f"the file has {len(raw)} bytes; a C3D file needs at least 1024 "
                      "(a 512-byte header and one parameter block). It is truncated; copy it again.")
    pblock, key = raw[0], raw[1]
    if key != _PARAMETER_KEY or pblock < 2:
        _refuse(path, f"not a C3D file: expected byte 2 = 80 (C3D key) and byte 1 >= 2 (parameter "
                      f"block), found {key} and {pblock}.")
    start = (pblock - 1) * _BLOCK
    if start + 4 > len(raw):
        _refuse(path, f"the header points to a parameter section at byte {start}, but the file has "
                      f"only {len(raw)} bytes; it is truncated.")
    processor_byte = raw[start + 3]
    if processor_byte == 86:
        _refuse(path, "SGI/MIPS byte order (processor type 86) is not supported by ezc3d 1.7.2; "
                      "re-export the file with Intel byte order (processor type 84), e.g. in Vicon "
                      "Nexus, Mokka or the C3D software it came from.")
    if processor_byte not in _PROCESSORS:
        _refuse(path, f"unknown processor type {processor_byte} in the parameter section (expected 84 "
                      "Intel, 85 DEC or 86 SGI/MIPS); the file is not a C3D file or is corrupt.")
    processor = _PROCESSORS[processor_byte]
    words = struct.unpack_from("<12H", raw, 0)
    n_points, n_analog_per_frame, first_frame, last_frame = words[1], words[2], words[3], words[4]
    header_scale = _floats(raw, 12, 1, processor)[0]
    data_start = words[8]
    header_rate = _floats(raw, 20, 1, processor)[0]
    if data_start <= pblock:
        _refuse(path, f"the header puts the data section at block {data_start}, at or before the "
                      f"parameter section (block {pblock}); the header is damaged.")
    stop = min(len(raw), (data_start - 1) * _BLOCK)
    params = _parse_parameters(raw, path, start, stop, processor)

    for key in [("POINT", "USED"), ("POINT", "RATE"), ("POINT", "SCALE")]:
        if key not in params:
            _refuse(path, f"parameter {':'.join(key)} is missing (expected in every C3D file); "
                          "the parameter section is damaged or incomplete.")
    p_used = _first_number(raw, params, ("POINT", "USED"), processor)
    p_scale = _first_number(raw, params, ("POINT", "SCALE"), processor)
    p_rate = _first_number(raw, params, ("POINT", "RATE"), processor)
    p_start = _first_number(raw, params, ("POINT", "DATA_START"), processor)
    if p_used is not None and (p_used & 0xFFFF) != n_points:
        _refuse(path, f"header says {n_points} points per frame but POINT:USED is {p_used}; "
                      "the file is inconsistent.")
    if p_start is not None and (p_start & 0xFFFF) != data_start:
        _refuse(path, f"header says the data start at block {data_start} but POINT:DATA_START is "
                      f"{p_start}; the file is inconsistent.")
    if not (p_rate and math.isfinite(p_rate) and p_rate > 0):
        _refuse(path, f"POINT:RATE is {p_rate}; expected a positive frame rate in Hz.")
    if not (math.isfinite(header_rate) and header_rate > 0):
        header_rate = p_rate
    if last_frame < first_frame:
        _refuse(path, f"header frame range {first_frame} to {last_frame} is empty; expected "
                      "last frame >= first frame.")
    if n_analog_per_frame > 0:
        # ezc3d 1.7.2 segfaults when ANALOG:SCALE or ANALOG:OFFSET is missing.
        a_used = _first_number(raw, params, ("ANALOG", "USED"), processor)
        for name in ("USED", "SCALE", "OFFSET", "GEN_SCALE", "RATE"):
            if ("ANALOG", name) not in params:
                _refuse(path, f"parameter ANALOG:{name} is missing, but the header says there are "
                              f"{n_analog_per_frame} analog samples per frame; the parameter section is "
                              "damaged (ezc3d 1.7.2 cannot read such a file safely).")
        for name in ("SCALE", "OFFSET"):
            dims = params[("ANALOG", name)][1]
            n_values = int(np.prod(dims)) if dims else 1
            if a_used is not None and n_values < a_used:
                _refuse(path, f"ANALOG:{name} has {n_values} values for ANALOG:USED = {a_used} channels; "
                              "expected one per channel. The parameter section is damaged.")
        _check_analog_rate(path, raw, params, processor, n_analog_per_frame, a_used, p_rate)
        _check_plate_channels(path, raw, params, processor, a_used)
    float_storage = (p_scale if p_scale is not None else header_scale) < 0
    n_frames = last_frame - first_frame + 1
    bytes_per_frame = (4 * n_points + n_analog_per_frame) * (4 if float_storage else 2)
    expected = (data_start - 1) * _BLOCK + n_frames * bytes_per_frame
    if len(raw) < expected:
        _refuse(path, f"the file is truncated: {n_frames} frames of {n_points} points and "
                      f"{n_analog_per_frame} analog samples ({'float' if float_storage else 'integer'}) "
                      f"need {expected} bytes, found {len(raw)} bytes "
                      f"({max(0, len(raw) - (data_start - 1) * _BLOCK) // bytes_per_frame} complete frames). "
                      "Copy or export the file again.")

    events = ()
    (n_events,) = struct.unpack_from("<H", raw, 300)
    if 0 < n_events <= 18:
        times = _floats(raw, 304, n_events, processor)
        labels = [raw[396 + 4 * i : 400 + 4 * i].decode("ascii", "replace").strip() for i in range(n_events)]
        events = tuple((lab, float(t)) for lab, t in zip(labels, times))
    return C3DLayout(
        processor=processor,
        n_points=n_points,
        n_analog_per_frame=n_analog_per_frame,
        first_frame=first_frame,
        last_frame=last_frame,
        data_start_block=data_start,
        float_storage=bool(float_storage),
        point_rate_hz=float(p_rate),
        expected_size_bytes=expected,
        header_events=events,
    )


# --------------------------------------------------------------------------------------
# Trial data
# --------------------------------------------------------------------------------------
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
        sign rule of the module notes), m.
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


@dataclass(frozen=True)
class C3DTrial:
    """Everything gaitstats uses from one C3D file, in SI units.

    Attributes
    ----------
    path : Path
        The file read.
    point_rate_hz, analog_rate_hz : float
        Sampling rates, Hz.
    n_frames : int
        Number of stored point frames.
    first_frame : int
        1-based number of the first stored frame within the capture.
    markers : dict of str to ndarray, shape (n_frames, 3)
        Marker trajectories (every POINT entry that is not a model output), m;
        NaN where the residual is negative (gap).  Keys are labels with the
        subject prefix removed (see ``point_labels``).
    residuals : dict of str to ndarray, shape (n_frames,)
        POINT residuals of the same entries, in the file's length unit converted to m
        (-1 marks a gap).
    model_outputs : dict of str to dict of str to ndarray, shape (n_frames, 3)
        ``{"angles": ..., "forces": ..., "moments": ..., "powers": ...}`` from
        POINT:ANGLES/FORCES/MOMENTS/POWERS, in rad, N, N·m and W.
    point_labels : dict of str to str
        Prefix-stripped label -> the file's original POINT label.
    analogs : dict of str to ndarray, shape (n_analog_samples,)
        Analog channels after ezc3d's OFFSET/SCALE/GEN_SCALE, converted to SI when
        the unit is known.
    analog_units : dict of str to str
        Unit of each entry of ``analogs`` after conversion (``"N"``, ``"N*m"``, ``"V"``,
        or the file's spelling when unknown).
    force_plates : tuple of ForcePlate
    events : tuple of (str, str, float)
        ``(context, label, time_s)`` sorted by time; header-block events have context
        ``"Header"``.  Times count from the start of the capture (module notes).
    manufacturer : dict of str to str
        MANUFACTURER:COMPANY/SOFTWARE/VERSION_LABEL when present.
    subjects : tuple of str
        SUBJECTS:NAMES.
    processor : str
        ``"Intel"`` or ``"DEC"``.
    walking_direction : ndarray, shape (3,) or None
        Unit vector of walking in the lab frame, None when it cannot be told.
    walking_direction_rule : str
        How ``walking_direction`` was found (module notes).
    """

    path: Path
    point_rate_hz: float
    analog_rate_hz: float
    n_frames: int
    first_frame: int
    markers: dict = field(repr=False)
    residuals: dict = field(repr=False)
    model_outputs: dict = field(repr=False)
    point_labels: dict = field(repr=False)
    analogs: dict = field(repr=False)
    analog_units: dict = field(repr=False)
    force_plates: tuple = field(repr=False)
    events: tuple
    manufacturer: dict
    subjects: tuple
    processor: str
    walking_direction: np.ndarray | None
    walking_direction_rule: str

    @property
    def analog_ratio(self):
        """Analog samples per point frame."""
        return int(round(self.analog_rate_hz / self.point_rate_hz))

    @property
    def point_time_s(self):
        """Capture time of each point frame, s; shape (n_frames,)."""
        return (self.first_frame - 1 + np.arange(self.n_frames)) / self.point_rate_hz

    @property
    def analog_time_s(self):
        """Capture time of each analog sample, s; shape (n_frames * analog_ratio,)."""
        n = self.n_frames * self.analog_ratio
        return ((self.first_frame - 1) * self.analog_ratio + np.arange(n)) / self.analog_rate_hz

    @property
    def vertical_axis(self):
        """Lab vertical axis (0, 1 or 2) from the first plate, or None without plates."""
        return self.force_plates[0].vertical_axis if self.force_plates else None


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


def _factor(path, unit, table, what, default):
    """SI factor for a unit parameter of the file; GaitDataError when unknown."""
    if unit is None:
        return table[default]
    key = _unit_key(unit)
    if key not in table:
        raise GaitDataError(
            f"{path}: unknown {what} {unit!r}; expected one of {sorted(table)}. "
            "Fix the unit parameter in the file or add the unit to gaitstats.io.c3d."
        )
    return table[key]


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


def _read_with_ezc3d(path):
    """ezc3d's reading of a pre-checked file, without its (slow) force-plate extraction.

    The plates are computed by :func:`_plates_in_file_units` from the analog channels.
    """
    import ezc3d  # imported here: importing gaitstats stays light

    try:
        return ezc3d.c3d(str(path))
    except (RuntimeError, OSError, ValueError, IndexError) as exc:
        raise GaitDataError(f"{path}: ezc3d 1.7.2 could not read the file: {exc}") from exc


# --------------------------------------------------------------------------------------
# Force platforms from the analog channels
# --------------------------------------------------------------------------------------
# Reference for the semantics: ezc3d 1.7.2, ezc3d::Modules::ForcePlatform in
# src/modules/ForcePlatforms.cpp (the wheel installs it under .venv/src/modules/), and
# the ezc3d Python wrapper (ezc3d/__init__.py, class PlatForm), which only copies the
# C++ results frame by frame.  ezc3d converts no units: forces are in the units of the
# force channels, moments in those of the moment channels, corners and origin in
# POINT:UNITS.  Products are summed in the order ezc3d's Matrix33/Matrix66/Vector3d
# operators sum them, so the results equal ezc3d's bit for bit on the files tested.

#: FORCE_PLATFORM:TYPE values whose force and moment ezc3d 1.7.2 computes.
_EZC3D_PLATE_TYPES = (1, 2, 3, 4)


@dataclass(frozen=True)
class _PlateInFileUnits:
    """One plate as ezc3d 1.7.2 (``extract_forceplat_data=True``) computes it, in the file's units.

    Attributes
    ----------
    type : int
        FORCE_PLATFORM:TYPE (1, 2, 3 or 4).
    corners : ndarray, shape (4, 3)
        FORCE_PLATFORM:CORNERS, lab frame, POINT:UNITS.
    origin : ndarray, shape (3,)
        FORCE_PLATFORM:ORIGIN after ezc3d's rules (x and y set to 0 for type 1, the vector
        negated when its z is positive), plate frame, POINT:UNITS.
    force : ndarray, shape (n_samples, 3)
        Plate force rotated into the lab frame, units of the force channels.
    moment : ndarray, shape (n_samples, 3)
        Plate moment rotated into the lab frame, units of the moment channels (ezc3d:
        FORCE_PLATFORM:UNITS x POINT:UNITS); types 2-4: about the point the sensor
        moment is moved to by ``force x origin``.
    channels : tuple of int
        The plate's analog channels from FORCE_PLATFORM:CHANNEL, 1-based, checked against
        the file's analog channels (6, or 8 for type 3).
    """

    type: int
    channels: tuple
    corners: np.ndarray
    origin: np.ndarray
    force: np.ndarray
    moment: np.ndarray


def _cross(a, b):
    """Cross product of (..., 3) arrays, with ezc3d's ``Vector3d::cross`` component formulas."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def _matrix_times_rows(matrix, rows):
    """``matrix @ row`` for every row, summed left to right as ezc3d's fixed-size products.

    Parameters
    ----------
    matrix : ndarray, shape (m, k)
    rows : ndarray, shape (n_samples, k)

    Returns
    -------
    ndarray, shape (n_samples, m)
    """
    out = np.empty((rows.shape[0], matrix.shape[0]))
    for i in range(matrix.shape[0]):
        total = matrix[i, 0] * rows[:, 0]
        for j in range(1, matrix.shape[1]):
            total = total + matrix[i, j] * rows[:, j]
        out[:, i] = total
    return out


def _plate_rotation(corners, *, source):
    """Plate-to-lab rotation that ezc3d builds from the corners (``computePfReferenceFrame``).

    Parameters
    ----------
    corners : ndarray, shape (4, 3)
        FORCE_PLATFORM:CORNERS of one plate, lab frame, any length unit.
    source : str
        Prefix naming the file and plate in the error message.

    Returns
    -------
    ndarray, shape (3, 3)
        Columns: the plate's x axis (corner 1 - corner 2), y axis (made orthogonal to x
        in the plane of corners 1, 2 and 4) and z axis (x cross (corner 1 - corner 4)),
        unit vectors in the lab frame.

    Raises
    ------
    GaitDataError
        When the corners span no plane (ezc3d would return NaN).
    """
    x = corners[0] - corners[1]
    z = _cross(x, corners[0] - corners[3])
    y = _cross(z, x)
    axes = []
    for axis in (x, y, z):
        norm = math.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
        if not (math.isfinite(norm) and norm > 0.0):
            raise GaitDataError(
                f"{source}: FORCE_PLATFORM:CORNERS span no plane (corners 1-2 and 1-4 are parallel, "
                f"of zero length or not finite: {corners.tolist()}); expected the four corners of the "
                "plate surface. Correct the plate corners in the capture software and re-export the file.")
        axes.append(axis * (1.0 / norm))
    return np.column_stack(axes)


def _fp_values(params, name, *, integer, source, expected):
    """Values of FORCE_PLATFORM:<name> in file order (first dimension fastest) and its dimensions.

    ezc3d 1.7.2 reads TYPE and CHANNEL only as integers and CORNERS, ORIGIN and
    CAL_MATRIX only as floats (an empty parameter is accepted either way).

    Raises
    ------
    GaitDataError
        When the parameter is missing or holds the wrong data type.
    """
    if name not in params.get("FORCE_PLATFORM", {}):
        raise GaitDataError(f"{source}: FORCE_PLATFORM:{name} is missing; expected {expected}.")
    value = np.asarray(params["FORCE_PLATFORM"][name]["value"])
    kind = "i" if integer else "f"
    if value.size and value.dtype.kind != kind:
        found = {"i": "integers", "f": "floats"}.get(value.dtype.kind, "text")
        raise GaitDataError(f"{source}: FORCE_PLATFORM:{name} holds {found}; expected {expected}, "
                            f"stored as {'integers' if integer else 'floats'} (ezc3d 1.7.2 reads no other "
                            "type). Re-export the file.")
    return value.ravel(order="F"), value.shape


def _plate_type(params, k, *, source):
    """FORCE_PLATFORM:TYPE of plate ``k`` (0-based); GaitDataError unless ezc3d 1.7.2 supports it."""
    types, _ = _fp_values(params, "TYPE", integer=True, source=source,
                          expected="one plate type per used plate")
    if types.size < k + 1:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:TYPE has {types.size} values; expected one per "
                            f"used plate (at least {k + 1}).")
    plate_type = int(types[k])
    if plate_type not in _EZC3D_PLATE_TYPES:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:TYPE is {plate_type}; expected 1, 2, 3 or 4 (the "
                            "plate types ezc3d 1.7.2 computes).")
    return plate_type


def _plate_corners(params, k, *, source):
    """FORCE_PLATFORM:CORNERS of plate ``k``, shape (4, 3), lab frame, POINT:UNITS."""
    values, _ = _fp_values(params, "CORNERS", integer=False, source=source,
                           expected="12 values per plate (x, y, z of its 4 corners)")
    if values.size < 12 * (k + 1):
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CORNERS has {values.size} values; expected 12 per "
                            f"plate (x, y, z of its 4 corners), at least {12 * (k + 1)}.")
    return values[12 * k : 12 * (k + 1)].reshape(4, 3).astype(float)


def _plate_origin(params, k, plate_type, *, source):
    """FORCE_PLATFORM:ORIGIN of plate ``k`` after ezc3d's rules, shape (3,), plate frame, POINT:UNITS.

    ezc3d 1.7.2 sets x and y to 0 for type 1 and negates the vector of types 1-4 when its
    z is positive (see the module notes).
    """
    values, _ = _fp_values(params, "ORIGIN", integer=False, source=source,
                           expected="3 values per plate (x, y, z)")
    if values.size < 3 * (k + 1):
        raise GaitDataError(f"{source}: FORCE_PLATFORM:ORIGIN has {values.size} values; expected 3 per "
                            f"plate (x, y, z), at least {3 * (k + 1)}.")
    origin = values[3 * k : 3 * (k + 1)].astype(float)
    if plate_type == 1:
        origin[:2] = 0.0
    return -origin if origin[2] > 0.0 else origin


def _plate_cal_matrix(params, k, plate_type, *, source):
    """6 x 6 FORCE_PLATFORM:CAL_MATRIX of a type-4 plate ``k``; None for the other types.

    As ezc3d 1.7.2: the parameter must exist for types 1, 3 and 4 (only type 4 uses it);
    ``CAL_MATRIX[i, j, k]`` multiplies channel ``j`` into output ``i``; an empty matrix
    of a type-4 plate is the identity (Motion Analysis files).
    """
    expected = f"a 6 x 6 matrix per plate (dimensions [6, 6, n] with n >= {k + 1})"
    fp = params.get("FORCE_PLATFORM", {})
    if "CAL_MATRIX" not in fp and plate_type == 2:
        return None
    if "CAL_MATRIX" not in fp:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CAL_MATRIX is missing; expected {expected} for a "
                            f"type-{plate_type} plate (ezc3d 1.7.2 requires it).")
    dims = np.shape(fp["CAL_MATRIX"]["value"])
    if len(dims) < 3 or dims[2] <= k:
        if plate_type != 4:
            return None
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CAL_MATRIX has dimensions {list(dims)}; expected "
                            f"{expected} for a type-4 plate.")
    values, dims = _fp_values(params, "CAL_MATRIX", integer=False, source=source, expected=expected)
    if plate_type != 4:
        return None
    if values.size == 0:
        return np.eye(6)
    if dims[0] != 6 or dims[1] != 6:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CAL_MATRIX has dimensions {list(dims)}; expected "
                            f"{expected} for a type-4 plate.")
    return values[36 * k : 36 * (k + 1)].reshape(6, 6, order="F").astype(float)


def _plate_channels(params, k, plate_type, n_channels, *, source):
    """0-based analog channel indices of plate ``k`` from FORCE_PLATFORM:CHANNEL (6, or 8 for type 3)."""
    n_needed = _PLATE_CHANNELS[plate_type]
    expected = (f"dimensions [{n_needed}, n] with n >= {k + 1} (the {n_needed} analog channels of each "
                f"type-{plate_type} plate)")
    values, dims = _fp_values(params, "CHANNEL", integer=True, source=source, expected=expected)
    if len(dims) < 2 or dims[0] < n_needed or dims[1] < k + 1:
        raise GaitDataError(f"{source}: FORCE_PLATFORM:CHANNEL has dimensions {list(dims)}; expected "
                            f"{expected}.")
    channels = [int(c) for c in values[k * dims[0] : k * dims[0] + n_needed]]
    for row, channel in enumerate(channels, start=1):
        if not 1 <= channel <= n_channels:
            raise GaitDataError(f"{source}: FORCE_PLATFORM:CHANNEL names analog channel {channel} (its "
                                f"channel {row} of {n_needed}), but the file has {n_channels} analog "
                                f"channels; expected channel numbers 1-{n_channels}.")
    return tuple(c - 1 for c in channels)


def _six_channel_force_moment(data, origin, cal_matrix):
    """Plate-frame force and moment of a type-2 (calibrated) or type-4 (raw) plate.

    Parameters
    ----------
    data : ndarray, shape (n_samples, 6)
        Analog channels Fx, Fy, Fz, Mx, My, Mz (type 4: raw channels in that order).
    origin : ndarray, shape (3,)
        ezc3d's origin (see :class:`_PlateInFileUnits`), POINT:UNITS.
    cal_matrix : ndarray, shape (6, 6), or None
        Type 4: calibration matrix applied to ``data``; None for type 2.

    Returns
    -------
    force, moment : ndarray, shape (n_samples, 3)
        Plate frame; the moment is the channel moment plus ``force x origin``.
    """
    if cal_matrix is not None:
        data = _matrix_times_rows(cal_matrix, data)
    force = data[:, :3]
    return force, data[:, 3:] + _cross(force, origin)


def _kistler_force_moment(ch, origin):
    """Plate-frame force and moment of a type-3 (Kistler, 8-channel) plate, as ezc3d 1.7.2.

    Parameters
    ----------
    ch : ndarray, shape (n_samples, 8)
        Channels fx12, fx34, fy14, fy23, fz1, fz2, fz3, fz4.
    origin : ndarray, shape (3,)
        ezc3d's origin: sensor offsets a (x), b (y) and az0 (z), POINT:UNITS.

    Returns
    -------
    force, moment : ndarray, shape (n_samples, 3)
        Plate frame.
    """
    c = [ch[:, j] for j in range(8)]
    force = np.column_stack([c[0] + c[1], c[2] + c[3], c[4] + c[5] + c[6] + c[7]])
    moment = np.column_stack([origin[1] * (c[4] + c[5] - c[6] - c[7]),
                              origin[0] * (c[5] + c[6] - c[4] - c[7]),
                              origin[1] * (c[1] - c[0]) + origin[0] * (c[2] - c[3])])
    return force, moment + _cross(force, [0.0, 0.0, origin[2]])


def _cop_channel_force_moment(ch, rotation):
    """Lab-frame force and moment of a type-1 plate (Fx, Fy, Fz, CoPx, CoPy, Tz), as ezc3d 1.7.2.

    Parameters
    ----------
    ch : ndarray, shape (n_samples, 6)
        Channels Fx, Fy, Fz, CoP x, CoP y (plate frame, from the plate centre) and Tz.
    rotation : ndarray, shape (3, 3)
        Plate-to-lab rotation (:func:`_plate_rotation`).

    Returns
    -------
    force, moment : ndarray, shape (n_samples, 3)
        Lab frame; moment = force x CoP - Tz, with the CoP relative to the plate centre.
    """
    zeros = np.zeros(len(ch))
    force = _matrix_times_rows(rotation, ch[:, :3])
    cop = _matrix_times_rows(rotation, np.column_stack([ch[:, 3], ch[:, 4], zeros]))
    tz = _matrix_times_rows(rotation, np.column_stack([zeros, zeros, ch[:, 5]]))
    return force, _cross(force, cop) - tz


def _plate_in_file_units(path, params, analog, k):
    """Plate ``k`` (0-based) computed from the analog channels as ezc3d 1.7.2 would.

    Parameters
    ----------
    path : Path
        The file, for messages.
    params : dict
        ezc3d's parameters of the file.
    analog : ndarray, shape (n_channels, n_samples)
        Analog channels as ezc3d reads them (offset, SCALE and GEN_SCALE applied).
    k : int
        0-based plate number.

    Returns
    -------
    _PlateInFileUnits

    Raises
    ------
    GaitDataError
        When the plate type is not one ezc3d 1.7.2 computes, or a FORCE_PLATFORM
        parameter is missing, of the wrong type or size, or names a missing channel.
    """
    source = f"{path}: plate {k + 1}"
    plate_type = _plate_type(params, k, source=source)
    corners = _plate_corners(params, k, source=source)
    origin = _plate_origin(params, k, plate_type, source=source)
    cal_matrix = _plate_cal_matrix(params, k, plate_type, source=source)
    rotation = _plate_rotation(corners, source=source)
    channels = _plate_channels(params, k, plate_type, analog.shape[0], source=source)
    data = analog[list(channels)].T
    if plate_type == 1:
        force, moment = _cop_channel_force_moment(data, rotation)
    else:
        if plate_type == 3:
            force, moment = _kistler_force_moment(data, origin)
        else:
            force, moment = _six_channel_force_moment(data, origin, cal_matrix)
        force, moment = _matrix_times_rows(rotation, force), _matrix_times_rows(rotation, moment)
    # Column-major, as the transposed (3, n) arrays of ezc3d's wrapper were: NumPy's matrix
    # products downstream (centre of pressure) then round exactly as they did with them.
    return _PlateInFileUnits(type=plate_type, channels=tuple(c + 1 for c in channels),
                             corners=np.asfortranarray(corners), origin=origin,
                             force=np.asfortranarray(force), moment=np.asfortranarray(moment))


def _plates_in_file_units(path, params, analog):
    """Every used plate (FORCE_PLATFORM:USED) as ezc3d 1.7.2 would compute it.

    Parameters
    ----------
    path : Path
        The file, for messages.
    params : dict
        ezc3d's parameters of the file.
    analog : ndarray, shape (n_channels, n_samples)
        Analog channels as ezc3d reads them.

    Returns
    -------
    tuple of _PlateInFileUnits
        Empty when FORCE_PLATFORM:USED is missing or not positive.

    Raises
    ------
    GaitDataError
        For the first plate that cannot be computed (see :func:`_plate_in_file_units`).
    """
    used = np.ravel(_param(params, "FORCE_PLATFORM", "USED", []))
    n_used = int(used[0]) if used.size else 0
    return tuple(_plate_in_file_units(path, params, analog, k) for k in range(max(n_used, 0)))


def _points(path, c3d, params, layout):
    labels = _strings(params, "POINT", "LABELS")
    n_used = layout.n_points
    if len(labels) < n_used:
        labels += [f"POINT{i + 1}" for i in range(len(labels), n_used)]
    labels = labels[:n_used]
    prefixes = set(_strings(params, "SUBJECTS", "LABEL_PREFIXES"))
    prefixes |= {f"{name}:" for name in _strings(params, "SUBJECTS", "NAMES") if name}
    stripped = [strip_subject_prefix(lab, prefixes) for lab in labels]
    if len(set(stripped)) < len(stripped):  # several subjects: keep the original labels
        stripped = list(labels)
    point_labels = dict(zip(stripped, labels))

    xyz = np.asarray(c3d["data"]["points"][:3], dtype=float)  # (3, n_points, n_frames)
    residual = np.asarray(c3d["data"]["meta_points"]["residuals"][0], dtype=float)
    length = _factor(path, (_param(params, "POINT", "UNITS") or [None])[0], _LENGTH_TO_M, "POINT:UNITS", "mm")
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
        factor = _factor(path, unit, table, f"POINT:{unit_name}", default)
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


def _analog_units(params, n_channels):
    units = _strings(params, "ANALOG", "UNITS")
    return (units + [""] * n_channels)[:n_channels]


def _plates(path, c3d, params, platforms, analog_labels, raw_units, length_m, markers, min_cop_force_N):
    """Force plates in SI; also returns {channel index: unit} for the plate moment channels.

    ``platforms`` are the plates in the file's units from :func:`_plates_in_file_units`.
    """
    if not platforms:
        return (), {}
    zero = _param(params, "FORCE_PLATFORM", "ZERO")
    ratio = int(round(c3d["header"]["analogs"]["frame_rate"] / c3d["header"]["points"]["frame_rate"]))
    zero_samples = None
    if zero is not None and len(zero) >= 2 and int(zero[1]) >= max(int(zero[0]), 1):
        zero_samples = ((max(int(zero[0]), 1) - 1) * ratio, int(zero[1]) * ratio)
    force_unit = (_param(params, "FORCE_PLATFORM", "UNITS") or ["N"])[0]
    force_factor = _factor(path, force_unit, _FORCE_TO_N, "FORCE_PLATFORM:UNITS", "n")
    ezc3d_moment_factor = force_factor * length_m
    valid = [m for m in markers.values() if np.isfinite(m).any()]
    plates, moment_units = [], {}
    for k, pf in enumerate(platforms):
        channels = pf.channels[:6]
        corners = pf.corners * length_m
        normal = np.cross(corners[0] - corners[1], corners[0] - corners[3])
        axis = int(np.argmax(np.abs(normal)))
        center = corners.mean(axis=0)
        up = 1
        if valid:
            height = np.nanmedian(np.concatenate([m[:, axis] for m in valid]))
            up = 1 if height >= center[axis] else -1
        force = pf.force * force_factor
        moment = pf.moment
        # Moment unit: ezc3d's (force unit x POINT:UNITS) unless ANALOG:UNITS disagrees.
        declared = raw_units[channels[3] - 1] if channels[3] - 1 < len(raw_units) else ""
        declared_si = _to_si(declared)
        moment_factor, moment_unit = ezc3d_moment_factor, f"{force_unit}{(_param(params, 'POINT', 'UNITS') or ['mm'])[0]}"
        sign = _loads(force[:, axis] * up)
        if declared_si and declared_si[2] == "moment" and not math.isclose(declared_si[0], ezc3d_moment_factor):
            normal_up = _plate_normal(corners, axis, up)
            fn = force @ normal_up * (sign or 1)
            loaded = fn > max(50.0, 0.2 * np.nanmax(fn)) if np.isfinite(fn).any() else np.zeros(len(fn), bool)
            half_diagonal = 0.5 * np.linalg.norm(corners[0] - corners[2])
            fits = {}
            for name, factor in (("ezc3d", ezc3d_moment_factor), ("declared", declared_si[0])):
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
                f"{[analog_labels[c - 1] for c in channels[3:]]}, but they are read as {moment_unit}: "
                f"{reason}.", GaitDataWarning, stacklevel=3)
        for c in channels[3:]:
            moment_units[c - 1] = moment_unit
        moment = moment * moment_factor
        flipped = sign < 0
        if flipped:
            force, moment = -force, -moment
        normal_up = _plate_normal(corners, axis, up)
        cop, free = _cop_and_free_moment(center, normal_up, force, moment, min_cop_force_N)
        origin = pf.origin * length_m
        plates.append(ForcePlate(
            number=k + 1, type=pf.type,
            corners_m=corners, origin_m=origin, channels=channels,
            channel_labels=tuple(analog_labels[c - 1] for c in channels),
            sampling_rate_hz=float(c3d["header"]["analogs"]["frame_rate"]),
            vertical_axis=axis, up_sign=up, force_N=force, moment_Nm=moment, cop_m=cop,
            free_moment_Nm=free, sign_flipped=bool(flipped), loaded=sign != 0,
            moment_unit=moment_unit, zero_samples=zero_samples, min_cop_force_N=float(min_cop_force_N),
        ))
    return tuple(plates), moment_units


def _events(params, layout):
    events = []
    used = int((_param(params, "EVENT", "USED") or [0])[0])
    if used:
        times = np.asarray(_param(params, "EVENT", "TIMES"), dtype=float).reshape(2, -1, order="A")
        contexts = _strings(params, "EVENT", "CONTEXTS") + [""] * used
        labels = _strings(params, "EVENT", "LABELS") + [""] * used
        for i in range(min(used, times.shape[1])):
            events.append((contexts[i], labels[i], float(times[0, i] * 60.0 + times[1, i])))
    events += [("Header", label, time) for label, time in layout.header_events]
    return tuple(sorted(events, key=lambda e: e[2]))


def _walking_direction(markers, plates, vertical_axis):
    """Walking direction and the rule used (see the module notes)."""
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


def read_c3d(path, *, min_cop_force_N=20.0, require_unloaded=True):
    """Read a C3D file into SI units.

    Parameters
    ----------
    path : str or Path
        The C3D file (``.c3d`` or ``.C3D``), Intel or DEC byte order.
    min_cop_force_N : float, optional
        Vertical force below which the centre of pressure is set to NaN, N.
    require_unloaded : bool, optional
        Refuse the file when a loaded plate (:attr:`ForcePlate.loaded`) is never
        unloaded, i.e. :func:`gaitstats.io.treadmill.unloaded_offset` finds no quiet
        level within ±100 N of 0 N: its offset could not be removed and every
        contact threshold would be wrong.  False skips that check.

    Returns
    -------
    C3DTrial
        Markers, model outputs, analogs, force plates and events (see the class).

    Raises
    ------
    GaitDataError
        When :func:`check_c3d_file` refuses the file, when ezc3d cannot read it,
        when a unit parameter holds an unknown unit, or when a loaded plate is never
        unloaded (``require_unloaded``).  The message names the file (and the plate).

    Warns
    -----
    GaitDataWarning
        When the moment unit of a plate had to be decided against ANALOG:UNITS, or
        when the force plates cannot be computed: a plate type ezc3d 1.7.2 does not
        support or inconsistent FORCE_PLATFORM parameters (the trial then has none).
    """
    path = Path(path)
    layout = check_c3d_file(path)
    c3d = _read_with_ezc3d(path)
    params = c3d["parameters"]
    n_frames = int(c3d["data"]["points"].shape[2])
    if n_frames != layout.n_frames:
        raise GaitDataError(f"{path}: the header promises {layout.n_frames} frames but ezc3d read "
                            f"{n_frames}; the file is damaged.")
    analog = np.asarray(c3d["data"]["analogs"][0], dtype=float)
    try:
        platforms = _plates_in_file_units(path, params, analog)
    except GaitDataError as exc:
        warnings.warn(f"{exc} The force plates could not be computed; the trial is read without them.",
                      GaitDataWarning, stacklevel=2)
        platforms = ()
    markers, residuals, outputs, point_labels, length_m = _points(path, c3d, params, layout)

    n_channels = analog.shape[0]
    labels = (_strings(params, "ANALOG", "LABELS") + [f"CH{i + 1}" for i in range(n_channels)])[:n_channels]
    raw_units = _analog_units(params, n_channels)
    plates, moment_units = _plates(path, c3d, params, platforms, labels, raw_units, length_m, markers,
                                   min_cop_force_N)
    if require_unloaded:
        for plate in plates:
            if plate.loaded:
                _unloaded_offset(plate, source=f"{path}: plate {plate.number}")
    analogs, analog_units = {}, {}
    for i, (label, unit) in enumerate(zip(labels, raw_units)):
        unit = moment_units.get(i, unit)
        si = _to_si(unit)
        key = label if label not in analogs else f"{label}#{i + 1}"
        analogs[key] = analog[i] * si[0] if si else analog[i].copy()
        analog_units[key] = si[1] if si else unit

    manufacturer = {name.lower(): " ".join(_strings(params, "MANUFACTURER", name))
                    for name in ("COMPANY", "SOFTWARE", "VERSION_LABEL")
                    if _strings(params, "MANUFACTURER", name)}
    vertical = plates[0].vertical_axis if plates else 2
    direction, rule = _walking_direction(markers, plates, vertical)
    return C3DTrial(
        path=path,
        point_rate_hz=float(c3d["header"]["points"]["frame_rate"]),
        analog_rate_hz=float(c3d["header"]["analogs"]["frame_rate"]),
        n_frames=n_frames,
        first_frame=int(c3d["header"]["points"]["first_frame"]) + 1,
        markers=markers, residuals=residuals, model_outputs=outputs, point_labels=point_labels,
        analogs=analogs, analog_units=analog_units, force_plates=plates,
        events=_events(params, layout), manufacturer=manufacturer,
        subjects=tuple(n for n in _strings(params, "SUBJECTS", "NAMES") if n),
        processor=layout.processor, walking_direction=direction, walking_direction_rule=rule,
    )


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
