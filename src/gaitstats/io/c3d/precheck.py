"""Byte-level pre-check of a C3D file: the header and the parameter section, read without ezc3d.

See ``docs/c3d-reader.md`` for why the pre-check exists and what it refuses.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.io.c3d.forceplatform import _PLATE_CHANNELS

__all__ = ["C3DLayout", "check_c3d_file"]

_BLOCK = 512
_PARAMETER_KEY = 80
_PROCESSORS = {84: "Intel", 85: "DEC", 86: "SGI/MIPS"}
_DATA_TYPES = {-1: 1, 1: 1, 2: 2, 4: 4}  # C3D parameter type -> bytes per element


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


def _record_name(raw, path, pos, stop):
    """(name, group id, offset of the next-record word) of the record at ``pos``."""
    nchar, gid = struct.unpack_from("<bb", raw, pos)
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
    return name, gid, off_pos


def _group_record(raw, path, pos, name, gid, body, limit, groups):
    """Check a group record's description slot and register the group name."""
    if body + 1 > limit or body + 1 + raw[body] > limit:
        _refuse(path, f"group record {name!r} at byte {pos} is longer than its slot; "
                      "the parameter section is damaged.")
    if -gid in groups:
        _refuse(path, f"group id {-gid} is defined twice ({groups[-gid]!r} and {name!r}); "
                      "the parameter section is damaged.")
    groups[-gid] = name


def _parameter_record(raw, path, pos, name, body, limit):
    """(data type, dimensions, offset of the data) of a parameter record, checked to fit its slot."""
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
    return dtype, dims, data_pos


def _parse_parameters(raw, path, start, stop, processor):
    """Walk the parameter records; return {(GROUP, PARAM): (type, dims, offset)}."""
    groups, pending = {}, []
    pos = start + 4
    while True:
        if pos + 2 > stop:
            _refuse(path, f"parameter section runs past byte {stop} without an end record "
                          "(expected a record with name length 0 or next-offset 0); the file is "
                          "truncated or corrupt. Re-export it from the capture software.")
        if raw[pos] == 0:
            break
        name, gid, off_pos = _record_name(raw, path, pos, stop)
        (next_off,) = struct.unpack_from("<h", raw, off_pos)
        next_pos = off_pos + next_off if next_off != 0 else None
        if next_pos is not None and not (off_pos + 2 < next_pos <= stop):
            _refuse(path, f"parameter record {name!r} at byte {pos} points to the next record at byte "
                          f"{next_pos}, outside the parameter section (bytes {start}-{stop}); "
                          "the parameter section is damaged.")
        limit = next_pos if next_pos is not None else stop
        if gid < 0:
            _group_record(raw, path, pos, name, gid, off_pos + 2, limit, groups)
        else:
            pending.append((gid, name, *_parameter_record(raw, path, pos, name, off_pos + 2, limit)))
        if next_pos is None:
            break
        pos = next_pos
    # A parameter whose group record is missing (TYPE-2.C3D has some) lands in a
    # group without a name, as ezc3d does.
    return {(groups.get(gid, ""), name): (dtype, dims, data_pos) for gid, name, dtype, dims, data_pos in pending}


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


def _read_file(path):
    """The bytes of a C3D file at least 1024 bytes long with the C3D key; GaitDataError otherwise."""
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
    return raw


def _processor(path, raw):
    """Byte order named by the parameter section's processor byte; GaitDataError unless Intel or DEC."""
    start = (raw[0] - 1) * _BLOCK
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
    return _PROCESSORS[processor_byte]


def _header(raw, processor):
    """The header words gaitstats uses, as a dict (frame numbers 1-based as stored)."""
    words = struct.unpack_from("<12H", raw, 0)
    return {"pblock": raw[0], "n_points": words[1], "n_analog_per_frame": words[2],
            "first_frame": words[3], "last_frame": words[4], "scale": _floats(raw, 12, 1, processor)[0],
            "data_start": words[8], "rate": _floats(raw, 20, 1, processor)[0]}


def _header_events(raw, processor):
    """Labels and times (s) of the header's event block."""
    (n_events,) = struct.unpack_from("<H", raw, 300)
    if not 0 < n_events <= 18:
        return ()
    times = _floats(raw, 304, n_events, processor)
    labels = [raw[396 + 4 * i : 400 + 4 * i].decode("ascii", "replace").strip() for i in range(n_events)]
    return tuple((lab, float(t)) for lab, t in zip(labels, times))


def _check_points(path, raw, params, processor, header):
    """POINT:USED, SCALE, RATE and DATA_START against the header; returns (POINT:SCALE, point rate Hz)."""
    for key in [("POINT", "USED"), ("POINT", "RATE"), ("POINT", "SCALE")]:
        if key not in params:
            _refuse(path, f"parameter {':'.join(key)} is missing (expected in every C3D file); "
                          "the parameter section is damaged or incomplete.")
    p_used = _first_number(raw, params, ("POINT", "USED"), processor)
    p_scale = _first_number(raw, params, ("POINT", "SCALE"), processor)
    p_rate = _first_number(raw, params, ("POINT", "RATE"), processor)
    p_start = _first_number(raw, params, ("POINT", "DATA_START"), processor)
    if p_used is not None and (p_used & 0xFFFF) != header["n_points"]:
        _refuse(path, f"header says {header['n_points']} points per frame but POINT:USED is {p_used}; "
                      "the file is inconsistent.")
    if p_start is not None and (p_start & 0xFFFF) != header["data_start"]:
        _refuse(path, f"header says the data start at block {header['data_start']} but POINT:DATA_START is "
                      f"{p_start}; the file is inconsistent.")
    if not (p_rate and math.isfinite(p_rate) and p_rate > 0):
        _refuse(path, f"POINT:RATE is {p_rate}; expected a positive frame rate in Hz.")
    if header["last_frame"] < header["first_frame"]:
        _refuse(path, f"header frame range {header['first_frame']} to {header['last_frame']} is empty; expected "
                      "last frame >= first frame.")
    return p_scale, p_rate


def _check_analogs(path, raw, params, processor, n_analog_per_frame, p_rate):
    """ANALOG parameters that ezc3d needs whenever the header announces analog samples."""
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


def _expected_size(path, raw, header, float_storage):
    """Bytes needed by every frame the header promises; GaitDataError when the file is shorter."""
    n_points, n_analog = header["n_points"], header["n_analog_per_frame"]
    n_frames = header["last_frame"] - header["first_frame"] + 1
    bytes_per_frame = (4 * n_points + n_analog) * (4 if float_storage else 2)
    data_at = (header["data_start"] - 1) * _BLOCK
    expected = data_at + n_frames * bytes_per_frame
    if len(raw) < expected:
        _refuse(path, f"the file is truncated: {n_frames} frames of {n_points} points and "
                      f"{n_analog} analog samples ({'float' if float_storage else 'integer'}) "
                      f"need {expected} bytes, found {len(raw)} bytes "
                      f"({max(0, len(raw) - data_at) // bytes_per_frame} complete frames). "
                      "Copy or export the file again.")
    return expected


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
    raw = _read_file(path)
    processor = _processor(path, raw)
    header = _header(raw, processor)
    if header["data_start"] <= header["pblock"]:
        _refuse(path, f"the header puts the data section at block {header['data_start']}, at or before the "
                      f"parameter section (block {header['pblock']}); the header is damaged.")
    start = (header["pblock"] - 1) * _BLOCK
    stop = min(len(raw), (header["data_start"] - 1) * _BLOCK)
    params = _parse_parameters(raw, path, start, stop, processor)
    p_scale, p_rate = _check_points(path, raw, params, processor, header)
    if header["n_analog_per_frame"] > 0:
        _check_analogs(path, raw, params, processor, header["n_analog_per_frame"], p_rate)
    float_storage = (p_scale if p_scale is not None else header["scale"]) < 0
    expected = _expected_size(path, raw, header, float_storage)
    return C3DLayout(
        processor=processor,
        n_points=header["n_points"],
        n_analog_per_frame=header["n_analog_per_frame"],
        first_frame=header["first_frame"],
        last_frame=header["last_frame"],
        data_start_block=header["data_start"],
        float_storage=bool(float_storage),
        point_rate_hz=float(p_rate),
        expected_size_bytes=expected,
        header_events=_header_events(raw, processor),
    )
