"""Byte-level pre-check of a C3D file: the header and the parameter section, read without ezc3d.

See ``docs/c3d-reader.md`` for why the pre-check exists and what it refuses.
"""

from __future__ import annotations

import math
import re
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
    problems : tuple of str
        Inconsistencies that make a value of the file doubtful for analysis (one
        message each, naming the file, what was found and what ezc3d 1.7.2 does).
        ``check_c3d_file(strict=True)`` refuses the first; :func:`read_c3d` with
        ``strict=False`` reads the file as ezc3d does and warns.
    risks : tuple of str
        Why ezc3d 1.7.2 might crash or hang on the file (a parameter section that
        does not chain to an end record, ANALOG:SCALE or OFFSET missing or shorter than
        ANALOG:USED, an empty frame range, data shorter than the header says);
        :func:`read_c3d` then tries ezc3d in a child process first and refuses the
        file only if ezc3d fails there.
    notes : tuple of str
        Odd but harmless findings (a parameter absent whose value the header holds),
        each with what was assumed; given as warnings.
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
    problems: tuple = ()
    risks: tuple = ()
    notes: tuple = ()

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


class _NoEndRecord(GaitDataError):
    """The parameter records chain cleanly up to the data section but no end record closes them."""


def _record_name(raw, path, pos, stop):
    """(name, group id, offset of the next-record word) of the record at ``pos``.

    The name is kept as stored (ezc3d 1.7.2 looks names up exactly as stored).  Bytes
    that are not text at all (control characters) mean the record is damaged; other
    characters other than letters, digits and _ are only noted (:func:`_name_notes`).
    """
    nchar, gid = struct.unpack_from("<bb", raw, pos)
    n = abs(nchar)
    name_bytes = raw[pos + 2 : pos + 2 + n]
    if len(name_bytes) < n or any(b < 32 or b == 127 for b in name_bytes) or gid == 0:
        _refuse(path, f"corrupt parameter record at byte {pos}: expected a printable name and a "
                      f"non-zero group id, found name bytes {bytes(name_bytes)!r} and group id {gid}. "
                      "The parameter section is damaged; re-export the file.")
    name = name_bytes.decode("latin-1")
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


def _parse_parameters(raw, path, start, stop, processor, partial=None):
    """Walk the parameter records; return {(GROUP, PARAM): (type, dims, offset)}.

    When a record is damaged, GaitDataError is raised; ``partial`` (a dict), if given,
    then holds the parameters read before it.
    """
    groups, pending = {}, []
    try:
        _walk_records(raw, path, start, stop, groups, pending)
    finally:
        # A parameter whose group record is missing (TYPE-2.C3D has some) lands in a
        # group without a name, as ezc3d does.
        found = {(groups.get(gid, ""), name): (dtype, dims, data_pos)
                 for gid, name, dtype, dims, data_pos in pending}
        if partial is not None:
            partial.update(found)
    return found


def _walk_records(raw, path, start, stop, groups, pending):
    """Fill ``groups`` {id: name} and ``pending`` [(group id, name, type, dims, offset)]."""
    pos = start + 4
    while True:
        if pos + 2 > stop:
            raise _NoEndRecord(f"{path}: parameter section runs past byte {stop} without an end record "
                               "(expected a record with name length 0 or next-offset 0)")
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
    _refuse(path, _analog_rate_message(a_rate, p_rate, n_analog_per_frame, a_used, ratio))


def _analog_rate_message(a_rate, p_rate, n_analog_per_frame, a_used, ratio):
    """What is wrong with ANALOG:RATE, what was expected and which rate ezc3d 1.7.2 uses instead."""
    header = f"header: {n_analog_per_frame} analog samples per frame = {a_used} channels x {ratio}"
    multiple = a_rate is not None and a_rate > 0 and math.isclose(a_rate / p_rate, round(a_rate / p_rate),
                                                                  rel_tol=0, abs_tol=1e-6)
    what = "disagrees with the header at" if multiple else "is not an integer multiple of"
    used = ""
    if a_rate is not None and a_rate > 0 and p_rate > 0:
        per_frame = int(a_rate / p_rate)  # ezc3d 1.7.2 truncates, as static_cast<size_t> does
        used = (f" ezc3d 1.7.2 follows ANALOG:RATE, rounded down to whole samples per frame: {per_frame} per "
                f"frame, {per_frame * p_rate:g} Hz.")
    return (f"ANALOG:RATE {a_rate:g} Hz {what} POINT:RATE {p_rate:g} Hz ({header}); expected ANALOG:RATE = "
            f"{p_rate * ratio:g} Hz.{used} Correct ANALOG:RATE (or the analog ratio) in the capture software and "
            "re-export the file.")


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
    return {"processor": processor, "pblock": raw[0], "n_points": words[1], "n_analog_per_frame": words[2],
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


def _collect(problems, check, *args, risks=None):
    """Run a check; a GaitDataError it raises becomes a problem (and a risk, given ``risks``); None is returned."""
    try:
        return check(*args)
    except GaitDataError as exc:
        problems.append(str(exc))
        if risks is not None:
            risks.append(str(exc))
        return None


#: Names made of these characters are taken as they are; the C3D format itself names
#: parameters with upper-case A-Z, 0-9 and _, but Vicon Nexus, for one, writes mixed case.
_PLAIN_NAME = re.compile(r"[A-Za-z0-9_]+")


def _name_notes(path, params):
    """One note listing the group and parameter names with characters other than letters, digits and _."""
    odd = sorted({group for group, _ in params if group and not _PLAIN_NAME.fullmatch(group)}
                 | {f"{group}:{name}" for group, name in params if not _PLAIN_NAME.fullmatch(name)})
    if not odd:
        return []
    return [f"{path}: parameter names with characters other than letters, digits and _ (the C3D format "
            f"names parameters with A-Z, 0-9 and _): {', '.join(repr(name) for name in odd)}; kept as "
            "stored, as ezc3d 1.7.2 does."]


def _point_notes(path, params, header):
    """POINT parameters that are absent: what ezc3d 1.7.2 assumes instead (notes, not problems)."""
    notes = []
    if ("POINT", "RATE") not in params and ("POINT", "USED") not in params:
        notes.append(f"{path}: POINT:RATE and POINT:USED are missing; ezc3d 1.7.2 then takes the frame rate to "
                     f"be 0 Hz (the header says {header['rate']:g} Hz), so times are unknown.")
    elif ("POINT", "RATE") not in params:
        notes.append(f"{path}: POINT:RATE is missing; the header's frame rate {header['rate']:g} Hz is used "
                     "(as ezc3d 1.7.2 does).")
    if ("POINT", "SCALE") not in params:
        notes.append(f"{path}: POINT:SCALE is missing; the header's scale {header['scale']:g} is used "
                     f"({'floating-point' if header['scale'] < 0 else 'integer'} data).")
    if ("POINT", "USED") not in params and header["n_points"] == 0:
        notes.append(f"{path}: POINT:USED is missing; 0 points, as the header says.")
    return notes


def _check_points(path, raw, params, processor, header):
    """POINT:USED, RATE and DATA_START against the header; GaitDataError for the first disagreement."""
    p_used = _first_number(raw, params, ("POINT", "USED"), processor)
    p_rate = _first_number(raw, params, ("POINT", "RATE"), processor)
    p_start = _first_number(raw, params, ("POINT", "DATA_START"), processor)
    if ("POINT", "USED") not in params and header["n_points"]:
        _refuse(path, f"parameter POINT:USED is missing but the header says {header['n_points']} points per "
                      "frame; ezc3d 1.7.2 then reads no points.")
    if p_used is not None and (p_used & 0xFFFF) != header["n_points"]:
        _refuse(path, f"header says {header['n_points']} points per frame but POINT:USED is {p_used}; "
                      "the file is inconsistent (ezc3d 1.7.2 follows POINT:USED).")
    if p_start is not None and (p_start & 0xFFFF) != header["data_start"]:
        _refuse(path, f"header says the data start at block {header['data_start']} but POINT:DATA_START is "
                      f"{p_start}; the file is inconsistent (ezc3d 1.7.2 follows the header).")
    if ("POINT", "RATE") in params and not (p_rate and math.isfinite(p_rate) and p_rate > 0):
        _refuse(path, f"POINT:RATE is {p_rate}; expected a positive frame rate in Hz (the header says "
                      f"{header['rate']:g} Hz).")
    if p_rate and not math.isclose(p_rate, header["rate"], rel_tol=1e-4):
        _refuse(path, f"POINT:RATE {p_rate:g} Hz disagrees with the header's frame rate {header['rate']:g} Hz "
                      "(ezc3d 1.7.2 follows POINT:RATE); correct the rate and re-export the file.")


def _check_frame_range(path, header):
    if header["last_frame"] < header["first_frame"]:
        _refuse(path, f"header frame range {header['first_frame']} to {header['last_frame']} is empty; expected "
                      "last frame >= first frame.")


def _shadow_defaults(params):
    """True when ezc3d 1.7.2 supplies SCALE 1 and OFFSET 0 itself (files with a SHADOW group)."""
    return any(group == "SHADOW" for group, _ in params)


def _analog_scale_findings(path, raw, params, processor, n_analog_per_frame):
    """(problems, risks, notes) for ANALOG:SCALE/OFFSET without values although there are analog channels.

    ezc3d 1.7.2 then indexes an empty vector (it segfaults, the child-process read finds
    out), except in files with a SHADOW group, for which it assumes SCALE 1 and OFFSET 0.
    """
    a_used = _first_number(raw, params, ("ANALOG", "USED"), processor)
    if not a_used or a_used <= 0:
        return [], [], []
    problems, risks, notes = [], [], []
    for name in ("SCALE", "OFFSET"):
        dims = params.get(("ANALOG", name), (None, (0,), None))[1]
        if ("ANALOG", name) in params and not (dims and int(np.prod(dims)) == 0):
            continue
        message = (f"{path}: parameter ANALOG:{name} is missing, but the header says there are "
                   f"{n_analog_per_frame} analog samples per frame")
        if _shadow_defaults(params):
            notes.append(f"{message}; ezc3d 1.7.2 assumes {'1' if name == 'SCALE' else '0'} for every channel "
                         "(files with a SHADOW group), and so does gaitstats.")
            continue
        problems.append(f"{message}; the analog channels cannot be scaled. The parameter section is damaged "
                        "(ezc3d 1.7.2 may crash on such a file); re-export the file.")
        risks.append(problems[-1])
    return problems, risks, notes


def _check_analog_values(path, raw, params, processor):
    """ANALOG:SCALE and OFFSET must hold one value per channel (ezc3d reads past their end otherwise)."""
    a_used = _first_number(raw, params, ("ANALOG", "USED"), processor)
    for name in ("SCALE", "OFFSET"):
        if ("ANALOG", name) not in params:
            continue
        dims = params[("ANALOG", name)][1]
        n_values = int(np.prod(dims)) if dims else 1
        if a_used is not None and n_values < a_used:
            _refuse(path, f"ANALOG:{name} has {n_values} values for ANALOG:USED = {a_used} channels; "
                          f"expected one per channel. Channels {n_values + 1}-{a_used} are read as NaN "
                          "(ezc3d 1.7.2 reads past the end of the parameter for them).")


def _check_analogs(path, raw, params, processor, n_analog_per_frame, p_rate, findings):
    """ANALOG:SCALE/OFFSET/RATE and FORCE_PLATFORM:CHANNEL against the header's analog samples per frame."""
    problems, risks, notes = findings
    scale_problems, scale_risks, scale_notes = _analog_scale_findings(path, raw, params, processor,
                                                                      n_analog_per_frame)
    problems += scale_problems
    risks += scale_risks
    notes += scale_notes
    a_used = _first_number(raw, params, ("ANALOG", "USED"), processor)
    _collect(problems, _check_analog_values, path, raw, params, processor, risks=risks)
    if ("ANALOG", "USED") not in params or ("ANALOG", "RATE") not in params:
        missing = [name for name in ("USED", "RATE") if ("ANALOG", name) not in params]
        problems.append(f"{path}: ANALOG:{' and ANALOG:'.join(missing)} missing, but the header says there are "
                        f"{n_analog_per_frame} analog samples per frame; ezc3d 1.7.2 then takes the analog rate "
                        "to be 0 Hz and reads no analog channels, and neither does gaitstats.")
        return
    _collect(problems, _check_analog_rate, path, raw, params, processor, n_analog_per_frame, a_used, p_rate)
    _collect(problems, _check_plate_channels, path, raw, params, processor, a_used)


def _check_size(path, raw, header, float_storage):
    """Bytes needed by every frame the header promises; GaitDataError when the file is shorter."""
    n_points, n_analog = header["n_points"], header["n_analog_per_frame"]
    n_frames = header["last_frame"] - header["first_frame"] + 1
    bytes_per_frame = (4 * n_points + n_analog) * (4 if float_storage else 2)
    data_at = (header["data_start"] - 1) * _BLOCK
    expected = data_at + max(n_frames, 0) * bytes_per_frame
    if len(raw) < expected:
        _refuse(path, f"the file is truncated: {n_frames} frames of {n_points} points and "
                      f"{n_analog} analog samples ({'float' if float_storage else 'integer'}) "
                      f"need {expected} bytes, found {len(raw)} bytes "
                      f"({max(0, len(raw) - data_at) // bytes_per_frame} complete frames). "
                      "Copy or export the file again.")
    return expected


def _parameters(path, raw, header, findings):
    """The parameter records (those before a damaged one) and whether the section was walked to its end."""
    problems, risks, notes = findings
    if header["data_start"] <= header["pblock"]:
        _collect(problems, _refuse, path, f"the header puts the data section at block {header['data_start']}, "
                 f"at or before the parameter section (block {header['pblock']}); the header is damaged.",
                 risks=risks)
    start = (header["pblock"] - 1) * _BLOCK
    stop = min(len(raw), max(header["data_start"] - 1, header["pblock"]) * _BLOCK)
    params = {}
    try:
        _parse_parameters(raw, path, start, stop, header["processor"], partial=params)
    except _NoEndRecord as exc:
        notes.append(f"{exc}; the records up to the data section are used.")
        risks.append(str(exc))
    except GaitDataError as exc:
        problems.append(str(exc))
        risks.append(str(exc))
        return params, False
    return params, True


def _check_parameters(path, raw, params, header, findings):
    """The checks of a parameter section walked to its end: POINT and ANALOG against the header."""
    problems, _, notes = findings
    processor = header["processor"]
    notes += _point_notes(path, params, header) + _name_notes(path, params)
    _collect(problems, _check_points, path, raw, params, processor, header)
    if header["n_analog_per_frame"] > 0:
        p_rate = _first_number(raw, params, ("POINT", "RATE"), processor) or header["rate"]
        _check_analogs(path, raw, params, processor, header["n_analog_per_frame"], p_rate, findings)


def check_c3d_file(path, *, strict=True):
    """Check the header and parameter section of a C3D file without ezc3d.

    Parameters
    ----------
    path : str or Path
        The C3D file.
    strict : bool, optional
        Refuse the first of :attr:`C3DLayout.problems` (inconsistent parameters, a
        damaged parameter section, a truncated file).  False returns them instead.

    Returns
    -------
    C3DLayout
        What the header and parameters say about the data section, with the problems,
        risks and notes found.

    Raises
    ------
    GaitDataError
        Always when the file is missing, empty, not a C3D file (no C3D key in the
        header), or its processor type is not Intel or DEC (SGI/MIPS: ezc3d 1.7.2 cannot
        read it); with ``strict``, also for the first problem.  The message names the
        file, what was expected and what was found.
    """
    path = Path(path)
    raw = _read_file(path)
    header = _header(raw, _processor(path, raw))
    findings = problems, risks, notes = [], [], []
    params, complete = _parameters(path, raw, header, findings)
    if complete:
        _check_parameters(path, raw, params, header, findings)
    _collect(problems, _check_frame_range, path, header, risks=risks)
    p_scale = _first_number(raw, params, ("POINT", "SCALE"), header["processor"])
    float_storage = (p_scale if p_scale is not None else header["scale"]) < 0
    expected = _collect(problems, _check_size, path, raw, header, float_storage, risks=risks)
    if strict and problems:
        raise GaitDataError(problems[0])
    return C3DLayout(
        processor=header["processor"], n_points=header["n_points"], n_analog_per_frame=header["n_analog_per_frame"],
        first_frame=header["first_frame"], last_frame=header["last_frame"], data_start_block=header["data_start"],
        float_storage=bool(float_storage),
        point_rate_hz=float(_first_number(raw, params, ("POINT", "RATE"), header["processor"]) or header["rate"]),
        expected_size_bytes=expected if expected is not None else len(raw),
        header_events=_header_events(raw, header["processor"]),
        problems=tuple(problems), risks=tuple(risks), notes=tuple(notes),
    )
