"""Generate the corpus of malformed raw-data folders (issue 8, "bad input").

Each case is a small raw-data folder ``<out>/<case>/<SUBJECT>/`` holding one
``subject.yaml`` and (at most) one damaged file, made from the bundled demo data
(``tests/data/raw/`` and ``raw/``) by truncating, cutting rows or editing a few
values.  Nothing is committed but this script and the README: the test fixture
(``tests/test_bad_inputs.py``) generates the corpus into a temporary folder once
per session.  The sources are only read.

    python tests/data/bad/make_bad_corpus.py OUT_DIR      # write every case under OUT_DIR
    python tests/data/bad/make_bad_corpus.py --readme     # rewrite README.md from CASES

Every case says what it checks, the file the message must name (relative to the
case folder), the regular expressions the one message line must match, the exit
code of ``gaitstats validate`` (1, or 0 where the policy is "continue with a
logged warning"), and -- for a known gap -- what the message should say instead.
"""

from __future__ import annotations

import argparse
import copy
import gzip
import io
import struct
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[3]
HERE = Path(__file__).resolve().parent

# Sources (read only).
C3D_SOURCE = ROOT / "tests/data/raw/AMP01/c3d/cont_01.c3d"
CONTROLLER_SOURCE = ROOT / "tests/data/raw/AMP01/controller/cont_01.csv.gz"
BRACE_SOURCE = ROOT / "tests/data/raw/BR01/brace/brace_sa.csv.gz"
TREADMILL_SOURCE = ROOT / "raw/AMP01/treadmill/ampro_p00.csv.gz"
AMP_YAML = ROOT / "tests/data/raw/AMP01/subject.yaml"
BRACE_YAML = ROOT / "tests/data/raw/BR01/subject.yaml"

#: Rows kept from each CSV source (the cut files stay small and fast to read).
CONTROLLER_ROWS = 1000  # 5 s at 200 Hz
TREADMILL_ROWS = 5000  # 5 s at 1000 Hz
BRACE_ROWS = 3000  # 33 s at 90 Hz


# --------------------------------------------------------------------------- sources
class Sources:
    """The demo files, read once: C3D bytes, CSV lines (header first), subject.yaml dicts."""

    def __init__(self) -> None:
        self.c3d = C3D_SOURCE.read_bytes()
        self.controller = _csv_lines(CONTROLLER_SOURCE, CONTROLLER_ROWS)
        self.treadmill = _csv_lines(TREADMILL_SOURCE, TREADMILL_ROWS)
        self.brace = _csv_lines(BRACE_SOURCE, BRACE_ROWS)
        self.amp = yaml.safe_load(AMP_YAML.read_text(encoding="utf-8"))
        self.br = yaml.safe_load(BRACE_YAML.read_text(encoding="utf-8"))


def _csv_lines(path: Path, rows: int) -> list[str]:
    with gzip.open(path, "rt", encoding="utf-8") as handle:
        lines = []
        for line in handle:
            lines.append(line.rstrip("\n"))
            if len(lines) > rows:
                break
    return lines


def _text(lines: list[str]) -> bytes:
    return ("\n".join(lines) + "\n").encode("utf-8")


def _table(lines: list[str]) -> tuple[list[str], np.ndarray]:
    header = lines[0].split(",")
    data = np.loadtxt(io.StringIO("\n".join(lines[1:])), delimiter=",", ndmin=2)
    return header, data


def _lines(header: list[str], data: np.ndarray, fmt: str = "%.6g") -> list[str]:
    out = io.StringIO()
    np.savetxt(out, data, delimiter=",", fmt=fmt)
    return [",".join(header)] + out.getvalue().rstrip("\n").split("\n")


def _drop_column(lines: list[str], name: str) -> list[str]:
    index = lines[0].split(",").index(name)
    return [",".join(f for j, f in enumerate(line.split(",")) if j != index) for line in lines]


def _set_field(lines: list[str], line_no: int, column: str, value: str) -> list[str]:
    """Set one field; ``line_no`` is the file line (header = 1)."""
    lines = list(lines)
    index = lines[0].split(",").index(column)
    fields = lines[line_no - 1].split(",")
    fields[index] = value
    lines[line_no - 1] = ",".join(fields)
    return lines


def _map_column(lines: list[str], column: str, fn: Callable[[np.ndarray], np.ndarray]) -> list[str]:
    header, data = _table(lines)
    data[:, header.index(column)] = fn(data[:, header.index(column)])
    return _lines(header, data)


# --------------------------------------------------------------------------- C3D patching
def _c3d_params(raw: bytes) -> dict[tuple[str, str], tuple[int, tuple, int]]:
    """{(GROUP, NAME): (type, dims, data offset)} of a well-formed Intel C3D file."""
    pos = (raw[0] - 1) * 512 + 4
    groups, params = {}, {}
    while True:
        nchar, gid = struct.unpack_from("<bb", raw, pos)
        if nchar == 0:
            break
        n = abs(nchar)
        name = raw[pos + 2 : pos + 2 + n].decode("ascii").upper()
        (next_off,) = struct.unpack_from("<h", raw, pos + 2 + n)
        body = pos + 4 + n
        if gid < 0:
            groups[-gid] = name
        else:
            dtype, ndims = struct.unpack_from("<bB", raw, body)
            params[(gid, name)] = (dtype, tuple(raw[body + 2 : body + 2 + ndims]), body + 2 + ndims)
        if next_off == 0:
            break
        pos = pos + 2 + n + next_off
    return {(groups[g], name): v for (g, name), v in params.items()}


def _c3d_set(raw: bytes, group: str, name: str, values, index: int = 0) -> bytes:
    """Overwrite numeric values of a parameter from element ``index`` on."""
    dtype, _, offset = _c3d_params(raw)[(group, name)]
    fmt = {2: "<h", 4: "<f", 1: "<b"}[dtype]
    size = struct.calcsize(fmt)
    out = bytearray(raw)
    for k, value in enumerate(np.atleast_1d(values)):
        struct.pack_into(fmt, out, offset + size * (index + k), value.item() if hasattr(value, "item") else value)
    return bytes(out)


def _c3d_set_bytes(raw: bytes, offset: int, data: bytes) -> bytes:
    out = bytearray(raw)
    out[offset : offset + len(data)] = data
    return bytes(out)


def _c3d_param_offset(raw: bytes, group: str, name: str) -> int:
    return _c3d_params(raw)[(group, name)][2]


def _c3d_name_offset(raw: bytes, group: str, name: str) -> int:
    """Byte offset of a parameter record's name (record: nchar, gid, name, next, type, ndims, dims, data)."""
    _, dims, offset = _c3d_params(raw)[(group, name)]
    return offset - len(dims) - 4 - len(name)


def _c3d_header_word(raw: bytes, word: int, value: int) -> bytes:
    out = bytearray(raw)
    struct.pack_into("<H", out, 2 * word, value)
    return bytes(out)


def _c3d_analog(raw: bytes) -> tuple[np.ndarray, int, int, int]:
    """The analog block of a float C3D as a writable view (n_frames, ratio, n_channels) and data start."""
    words = struct.unpack_from("<12H", raw, 0)
    n_points, n_analog, first, last, start_block = words[1], words[2], words[3], words[4], words[8]
    n_channels = struct.unpack_from("<h", raw, _c3d_param_offset(raw, "ANALOG", "USED"))[0]
    n_frames = last - first + 1
    start = (start_block - 1) * 512
    frame = np.frombuffer(raw, dtype="<f4", count=n_frames * (4 * n_points + n_analog), offset=start)
    frame = frame.reshape(n_frames, 4 * n_points + n_analog).copy()
    return frame, 4 * n_points, n_channels, start


def _c3d_plate_always_loaded(raw: bytes) -> bytes:
    """Add 700 N of load to plate 1's Fz channel, so it never reads unloaded."""
    frame, first_analog, n_channels, start = _c3d_analog(raw)
    params = _c3d_params(raw)
    fz = struct.unpack_from("<h", raw, params[("FORCE_PLATFORM", "CHANNEL")][2] + 2 * 2)[0] - 1
    scale = struct.unpack_from("<f", raw, params[("ANALOG", "SCALE")][2] + 4 * fz)[0]
    gen = struct.unpack_from("<f", raw, params[("ANALOG", "GEN_SCALE")][2])[0]
    analog = frame[:, first_analog:].reshape(frame.shape[0], -1, n_channels)
    values = analog[:, :, fz]
    peak_sign = np.sign(values.ravel()[np.argmax(np.abs(values))])
    analog[:, :, fz] = values + peak_sign * 700.0 / (scale * gen)
    frame[:, first_analog:] = analog.reshape(frame.shape[0], -1)
    return _c3d_set_bytes(raw, start, frame.astype("<f4").tobytes())


# --------------------------------------------------------------------------- subject folders
def _write(folder: Path, rel: str, content: bytes | list[str]) -> None:
    """Write bytes as they are; CSV lines as text, gzip-compressed when ``rel`` ends in .gz."""
    path = folder / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    if not isinstance(content, bytes):
        content = _text(content)
        if rel.endswith(".gz"):
            content = gzip.compress(content, mtime=0)
    path.write_bytes(content)


def _amp_subject(src: Sources, *, trial: dict) -> dict:
    data = {k: v for k, v in src.amp.items() if k != "trials"}
    data["trials"] = [trial]
    return data


def _amp_trial(kind: str, rel: str) -> dict:
    if kind == "treadmill":
        return {"id": "walk_01", "study": "slopes",
                "conditions": {"device": "AMPRO II", "slope_deg": 0.0, "speed_m_s": 0.54},
                "files": {kind: rel}, "measurements": {}, "notes": "bad-input corpus"}
    return {"id": "walk_01", "study": "continuous_vs_discrete",
            "conditions": {"controller": "continuous", "speed_m_s": 0.67, "slope_deg": 0, "device": "AMPRO II"},
            "files": {kind: rel}, "measurements": {}, "notes": "bad-input corpus"}


def _brace_subject(src: Sources, rel: str = "brace/walk_01.csv") -> dict:
    data = copy.deepcopy({k: v for k, v in src.br.items() if k != "trials"})
    trial = copy.deepcopy(src.br["trials"][1])  # brace_sa
    trial["id"] = "walk_01"
    trial["files"] = {"brace_force": rel}
    data["trials"] = [trial]
    return data


def _dump(folder: Path, data) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    text = data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    (folder / "subject.yaml").write_text(text, encoding="utf-8")


# --------------------------------------------------------------------------- cases
@dataclass(frozen=True)
class Case:
    """One malformed input.

    Attributes
    ----------
    name : str
        Folder name of the case (``<out>/<name>/``), also the test id.
    kind : str
        ``c3d``, ``controller_log``, ``treadmill``, ``brace_force``, ``metadata`` or ``function``.
    checks : str
        What is wrong with the input, in words.
    build : callable
        ``build(case_dir, sources)`` writes the raw-data folder.
    file : str
        Path (relative to the case folder) the message must name; "" for none.
    expect : tuple of str
        Regular expressions the message line must match (what was expected / found).
    exit_code : int
        Exit code of ``gaitstats validate``: 1, or 0 with one warning line.
    gap : str
        Empty when the current message is right; else what the message should say (the
        test is a strict xfail until the reader says it).
    subprocess : bool
        Run ``.venv/bin/gaitstats`` in a child process (proves no traceback reaches the user,
        and protects the test session where ezc3d might crash).
    """

    name: str
    kind: str
    checks: str
    build: Callable[[Path, Sources], None]
    file: str = ""
    expect: tuple[str, ...] = ()
    exit_code: int = 1
    gap: str = ""
    subprocess: bool = False


CASES: list[Case] = []


def case(name, kind, checks, *, file="", expect=(), exit_code=1, gap="", subprocess=False):
    """Register the decorated builder as a case."""

    def register(build):
        CASES.append(Case(name, kind, checks, build, file, tuple(expect), exit_code, gap, subprocess))
        return build

    return register


# ---- C3D -------------------------------------------------------------------------------
C3D_REL = "c3d/walk_01.c3d"
C3D_FILE = "AMP01/c3d/walk_01.c3d"


def _c3d_case(content: Callable[[bytes], bytes]):
    def build(out: Path, src: Sources) -> None:
        folder = out / "AMP01"
        _dump(folder, _amp_subject(src, trial=_amp_trial("c3d", C3D_REL)))
        _write(folder, C3D_REL, content(src.c3d))

    return build


def _c3d(name, checks, content, **kw):
    kw.setdefault("file", C3D_FILE)
    case(name, "c3d", checks, **kw)(_c3d_case(content))


_c3d("c3d_zero_byte", "zero-byte C3D file", lambda raw: b"",
     expect=[r"empty \(0 bytes\)", r"expected a C3D file of at least 1024 bytes"])
_c3d("c3d_cut_in_header", "C3D cut to 300 bytes (inside the header)", lambda raw: raw[:300],
     expect=[r"has 300 bytes", r"needs at least 1024"])
_c3d("c3d_cut_in_parameters", "C3D cut inside the parameter section (byte 2000)", lambda raw: raw[:2000],
     expect=[r"outside the parameter section \(bytes 512-2000\)", r"damaged"])
_c3d("c3d_cut_in_data", "C3D cut in the middle of the data section", lambda raw: raw[: len(raw) // 2],
     expect=[r"truncated", r"1819 frames", r"need 1182808 bytes, found 591616 bytes"])
_c3d("c3d_header_more_frames", "header last frame 200 frames beyond the stored data (header lies)",
     lambda raw: _c3d_header_word(raw, 4, 1847 + 200),
     expect=[r"truncated", r"2019 frames", r"need \d+ bytes, found 1183232 bytes"])
_c3d("c3d_header_fewer_frames", "header last frame 300 frames before the end of the stored data "
     "(POINT:FRAMES still says 1819)", lambda raw: _c3d_header_word(raw, 4, 1847 - 300),
     expect=[r"the header promises 1519 frames but ezc3d read 1819", r"damaged"])
_c3d("c3d_empty_frame_range", "header first frame after the last frame",
     lambda raw: _c3d_header_word(raw, 3, 2000),
     expect=[r"frame range 2000 to 1847 is empty", r"expected last frame >= first frame"])
_c3d("c3d_mips", "SGI/MIPS byte order (processor byte set to 86)",
     lambda raw: _c3d_set_bytes(raw, (raw[0] - 1) * 512 + 3, bytes([86])),
     expect=[r"SGI/MIPS byte order \(processor type 86\) is not supported", r"Intel byte order \(processor type 84\)"],
     subprocess=True)
_c3d("c3d_unknown_processor", "processor byte 87 (no such byte order)",
     lambda raw: _c3d_set_bytes(raw, (raw[0] - 1) * 512 + 3, bytes([87])),
     expect=[r"unknown processor type 87", r"expected 84 Intel, 85 DEC or 86 SGI/MIPS"])
_c3d("c3d_not_c3d", "a text file saved with the .c3d extension",
     lambda raw: b"time_s,value\n" + b"0.0,1.0\n" * 200,
     expect=[r"not a C3D file", r"expected byte 2 = 80", r"found \d+ and \d+"])
_c3d("c3d_point_used_mismatch", "POINT:USED (9) disagrees with the header's 8 points",
     lambda raw: _c3d_set(raw, "POINT", "USED", [9]),
     expect=[r"header says 8 points per frame but POINT:USED is 9"])
_c3d("c3d_data_start_mismatch", "POINT:DATA_START (12) disagrees with the header (block 9)",
     lambda raw: _c3d_set(raw, "POINT", "DATA_START", [12]),
     expect=[r"data start at block 9 but POINT:DATA_START is 12"])
_c3d("c3d_point_rate_zero", "POINT:RATE is 0 Hz",
     lambda raw: _c3d_set(raw, "POINT", "RATE", [0.0]),
     expect=[r"POINT:RATE is 0(\.0)?; expected a positive frame rate in Hz"])
_c3d("c3d_corrupt_parameter_record", "garbage bytes over a parameter name (POINT:SCALE)",
     lambda raw: _c3d_set_bytes(raw, _c3d_name_offset(raw, "POINT", "SCALE"), b"\x01\x02\x03\x04\x05"),
     expect=[r"corrupt parameter record at byte \d+", r"expected a printable name", r"found name bytes"])
_c3d("c3d_missing_analog_scale", "ANALOG:SCALE renamed (missing); ezc3d 1.7.2 segfaults on it",
     lambda raw: _c3d_set_bytes(raw, _c3d_name_offset(raw, "ANALOG", "SCALE"), b"SCALX"),
     expect=[r"parameter ANALOG:SCALE is missing", r"130 analog samples per frame"], subprocess=True)
_c3d("c3d_unknown_point_units", "POINT:UNITS is 'qq' (no such length unit)",
     lambda raw: _c3d_set_bytes(raw, _c3d_param_offset(raw, "POINT", "UNITS"), b"qq"),
     expect=[r"unknown POINT:UNITS 'qq'", r"expected one of \['cm', 'm', 'mm'\]"])
_c3d("c3d_analog_ratio_not_integer", "ANALOG:RATE 1050 Hz with POINT:RATE 100 Hz (10.5 samples per frame)",
     lambda raw: _c3d_set(raw, "ANALOG", "RATE", [1050.0]),
     expect=[r"ANALOG:RATE", r"1050", r"POINT:RATE", r"100", r"integer"])
_c3d("c3d_plate_channel_past_used", "FORCE_PLATFORM:CHANNEL names channel 20 with ANALOG:USED = 13",
     lambda raw: _c3d_set(raw, "FORCE_PLATFORM", "CHANNEL", [20], index=2),
     expect=[r"FORCE_PLATFORM:CHANNEL", r"20", r"ANALOG:USED", r"13"])
_c3d("c3d_plate_never_unloaded", "plate 1 carries 700 N more throughout (never unloaded)",
     _c3d_plate_always_loaded,
     expect=[r"plate 1|belt1", r"never unloaded", r"expected within"])


# ---- controller log --------------------------------------------------------------------
CTL_REL = "controller/walk_01.csv"
CTL_FILE = "AMP01/controller/walk_01.csv"


def _ctl_case(content: Callable[[list[str]], bytes | list[str]], rel: str = CTL_REL):
    def build(out: Path, src: Sources) -> None:
        folder = out / "AMP01"
        _dump(folder, _amp_subject(src, trial=_amp_trial("controller_log", rel)))
        data = content(list(src.controller))
        _write(folder, rel, data)

    return build


def _ctl(name, checks, content, rel=CTL_REL, **kw):
    kw.setdefault("file", "AMP01/" + rel)
    case(name, "controller_log", checks, **kw)(_ctl_case(content, rel))


def _swap_rows(lines, a, b):
    lines = list(lines)
    lines[a - 1], lines[b - 1] = lines[b - 1], lines[a - 1]
    return lines


def _repeat_time(lines, line_no):
    prev = lines[line_no - 2].split(",")[0]
    return _set_field(lines, line_no, "time_s", prev)


def _garbage(lines, line_no, garbage="\x02\x7f@@#"):
    lines = list(lines)
    lines.insert(line_no - 1, garbage + lines[line_no - 1][:17])
    return lines


_ctl("ctl_missing_column", "controller log without ankle_torque_Nm",
     lambda lines: _drop_column(lines, "ankle_torque_Nm"),
     expect=[r"missing column\(s\) \['ankle_torque_Nm'\]", r"Expected columns \[", r"found \['time_s'"])
_ctl("ctl_unknown_column", "controller log with an extra column 'battery_V'",
     lambda lines: [lines[0] + ",battery_V"] + [line + ",24.1" for line in lines[1:]],
     expect=[r"unknown column\(s\) \['battery_V'\]", r"Expected \[", r"rename"])
_ctl("ctl_duplicate_column", "two columns called ankle_angle_rad",
     lambda lines: [lines[0].replace("ankle_velocity_rad_s", "ankle_angle_rad")] + lines[1:],
     expect=[r"\['ankle_angle_rad'\] appear more than once", r"Found \['time_s'"])
_ctl("ctl_partial_knee", "knee columns present except knee_torque_Nm",
     lambda lines: _drop_column(lines, "knee_torque_Nm"),
     expect=[r"knee columns are incomplete", r"missing \['knee_torque_Nm'\]", r"Expected all of"])
_ctl("ctl_text_in_numeric", "the word 'ERR' in ankle_angle_rad at line 101",
     lambda lines: _set_field(lines, 101, "ankle_angle_rad", "ERR"),
     expect=[r"text in a numeric column at line 101 column 'ankle_angle_rad': 'ERR'", r"Expected numbers"],
     subprocess=True)
_ctl("ctl_time_backwards", "rows at lines 300 and 301 swapped (time goes backwards)",
     lambda lines: _swap_rows(lines, 300, 301),
     expect=[r"time_s goes backwards at line 301", r"Expected strictly increasing"])
_ctl("ctl_time_repeated", "line 400 repeats the time stamp of line 399",
     lambda lines: _repeat_time(lines, 400),
     expect=[r"duplicated time stamps at lines 399 and 400", r"Expected strictly increasing"])
_ctl("ctl_time_missing", "empty time_s at line 50",
     lambda lines: _set_field(lines, 50, "time_s", ""),
     expect=[r"time_s is missing at line\(s\) 50", r"Every row needs a time stamp"])
_ctl("ctl_rate_half", "every other row dropped: 100 Hz where 200 Hz is declared",
     lambda lines: [lines[0]] + lines[1::2],
     expect=[r"sampling rate 100 Hz", r"declared 200 Hz", r"controller_log.rate_hz"])
_ctl("ctl_time_in_ms", "time_s written in milliseconds",
     lambda lines: _map_column(lines, "time_s", lambda t: t * 1000.0),
     expect=[r"sampling rate 0\.2 Hz", r"declared 200 Hz", r"Check the time unit \(s\)"])
_ctl("ctl_state_not_integer", "state 1.5 at line 200",
     lambda lines: _set_field(lines, 200, "state", "1.5"),
     expect=[r"column 'state' expected an integer", r"line 200 \(1\.5\)"])
_ctl("ctl_heel_contact_not_binary", "heel_contact 2 at line 250",
     lambda lines: _set_field(lines, 250, "heel_contact", "2"),
     expect=[r"column 'heel_contact' expected 0 \(unloaded\) or 1 \(loaded\)", r"line 250 \(2\)"])
_ctl("ctl_phase_in_percent", "phase logged in % (0-100)",
     lambda lines: _map_column(lines, "phase", lambda p: p * 100.0),
     expect=[r"column 'phase' expected a gait-phase estimate in \[0, 1\]", r"found \d+ other value",
             r"scale: \{phase: 0\.01\}"])
_ctl("ctl_nan_run", "ankle_angle_rad empty on lines 500-519 (a 20-sample run of NaN)",
     lambda lines: [(_set_field(lines, n, "ankle_angle_rad", "nan")[n - 1] if 500 <= n <= 519 else line)
                    for n, line in enumerate(lines, start=1)],
     # the reader accepts it with a warning, but the subject's job stops at the filter, and validate says so
     file="", expect=[r"AMP01/controller/walk_01.csv \(trial walk_01\) right ankle_angle_rad: 20 sample\(s\) are NaN or infinite",
                      r"The filter needs a complete signal"])
_ctl("ctl_time_gap", "lines 600-619 missing (a 105 ms gap in the clock)",
     lambda lines: lines[:599] + lines[619:],
     exit_code=0, expect=[r"1 time gap\(s\) longer than 1\.5 samples of 200 Hz", r"line 600 \(105 ms"])
_ctl("ctl_trailing_half_line", "the last line cut in half, no final newline",
     lambda lines: _text(lines[:-1])[:-1] + b"\n" + lines[-1][: len(lines[-1]) // 2].encode(),
     exit_code=0, expect=[rf"line {CONTROLLER_ROWS + 1} \(the last\) is truncated", r"of 16 fields\); dropped it"])
_ctl("ctl_garbage_line", "a line of serial-logger noise with control characters after line 700",
     lambda lines: _garbage(lines, 701),
     exit_code=0, expect=[r"line 701 is damaged", r"control characters", r"dropped it"])
_ctl("ctl_many_damaged_lines", "every 20th line has a field missing (50 damaged lines)",
     lambda lines: [line.rsplit(",", 1)[0] if n % 20 == 0 and n > 1 else line
                    for n, line in enumerate(lines, start=1)],
     expect=[r"50 lines do not have the 16 fields of the header", r"first at line 20, 40"])
_ctl("ctl_zero_byte", "zero-byte controller log", lambda lines: b"",
     expect=[r"the file is empty", r"Expected a header line and data rows"])
_ctl("ctl_header_only", "header line, no data rows", lambda lines: lines[:1],
     expect=[r"no data rows after the header"])
_ctl("ctl_gzip_cut", "gzip stream cut in the middle (.csv.gz)",
     lambda lines: gzip.compress(_text(lines), mtime=0)[:20000], rel="controller/walk_01.csv.gz",
     expect=[r"cannot be read", r"Re-export the file"])

_ctl("ctl_gz_not_compressed", "plain text saved as .csv.gz",
     lambda lines: _text(lines) + b"", rel="controller/walk_01.csv.gz",
     expect=[r"cannot be read \(Not a gzipped file", r"Re-export the file"])
_ctl("ctl_binary_file", "a C3D file saved as the controller log .csv (binary, not text)",
     lambda lines: C3D_SOURCE.read_bytes()[:4096],
     expect=[r"missing column\(s\) \['time_s'", r"found \['\\x02P\\x08"])


# ---- treadmill -------------------------------------------------------------------------
TM_REL = "treadmill/walk_01.csv"
TM_FILE = "AMP01/treadmill/walk_01.csv"


def _tm_case(content):
    def build(out: Path, src: Sources) -> None:
        folder = out / "AMP01"
        _dump(folder, _amp_subject(src, trial=_amp_trial("treadmill", TM_REL)))
        data = content(list(src.treadmill))
        _write(folder, TM_REL, data)

    return build


def _tm(name, checks, content, **kw):
    kw.setdefault("file", TM_FILE)
    case(name, "treadmill", checks, **kw)(_tm_case(content))


def _tm_map(columns, fn):
    def content(lines):
        header, data = _table(lines)
        for column in columns:
            data[:, header.index(column)] = fn(data[:, header.index(column)])
        return _lines(header, data, fmt="%.5g")

    return content


_BELT2 = [f"belt2_{q}{a}_{u}" for q, u in (("F", "N"), ("M", "Nm")) for a in "xyz"]
_tm("tm_missing_belt_column", "treadmill export without belt2_Fz_N",
    lambda lines: _drop_column(lines, "belt2_Fz_N"),
    expect=[r"missing column\(s\) \['belt2_Fz_N'\]", r"found \['time_s'", r"treadmill.rename"])
_tm("tm_belt_never_unloaded", "belt 1 carries 600 N more throughout (never unloaded)",
    _tm_map(["belt1_Fz_N"], lambda f: f + 600.0),
    expect=[r"belt1: the plate is never unloaded", r"lowest vertical force level is \d+", r"expected within ±100 N"])
_tm("tm_belt_constant_zero", "every belt-2 channel is exactly 0 (a dead or unplugged belt)",
    _tm_map(_BELT2, lambda f: f * 0.0),
    expect=[r"belt2", r"0 N|zero", r"expected"])
_tm("tm_force_sign_flipped", "vertical forces negated (force on the belt, not on the foot)",
    _tm_map(["belt1_Fz_N", "belt2_Fz_N"], lambda f: -f),
    expect=[r"belt1", r"\bnegative\b.*\bload|\bsign\b", r"Fz > 0|loaded Fz"])
_tm("tm_force_missing_value", "empty belt1_Fx_N at line 1000",
    lambda lines: _set_field(lines, 1000, "belt1_Fx_N", ""),
    expect=[r"empty field\(s\) at line 1000 column 'belt1_Fx_N'", r"Expected a number in every field"])
_tm("tm_time_in_ms", "time_s written in milliseconds",
    _tm_map(["time_s"], lambda t: t * 1000.0),
    expect=[r"sampling rate 1 Hz", r"declared 1000 Hz", r"treadmill.rate_hz"])
_tm("tm_text_in_numeric", "'#VALUE!' (a spreadsheet error) in belt2_My_Nm at line 2500",
    lambda lines: _set_field(lines, 2500, "belt2_My_Nm", "#VALUE!"),
    expect=[r"line 2500 column 'belt2_My_Nm': '#VALUE!'"])
_tm("tm_semicolon_delimiter", "exported with ';' as delimiter and ',' as decimal mark",
    lambda lines: [line.replace(",", ";").replace(".", ",") for line in lines],
    expect=[r"missing column\(s\)", r"found \['time_s;belt1_Fx_N"])


# ---- brace strap-force log -------------------------------------------------------------
BR_REL = "brace/walk_01.csv"
BR_FILE = "BR01/brace/walk_01.csv"


def _br_case(content):
    def build(out: Path, src: Sources) -> None:
        folder = out / "BR01"
        _dump(folder, _brace_subject(src, BR_REL))
        data = content(list(src.brace))
        _write(folder, BR_REL, data)

    return build


def _br(name, checks, content, **kw):
    kw.setdefault("file", BR_FILE)
    case(name, "brace_force", checks, **kw)(_br_case(content))


def _br_map(column, fn):
    def content(lines):
        header, data = _table(lines)
        data[:, header.index(column)] = fn(data[:, header.index(column)])
        return _lines(header, data, fmt="%.4f")

    return content


def _saturate(x):
    x = x.copy()
    x[1000:1100] = 1023.0  # a 10-bit ADC at full scale for 1.1 s
    return x


def _swap_strap_data(lines):
    header, data = _table(lines)
    data[:, [1, 2]] = data[:, [2, 1]]
    return _lines(header, data, fmt="%.4f")


_br("br_missing_column", "brace log without strap_bottom_N",
    lambda lines: _drop_column(lines, "strap_bottom_N"),
    expect=[r"missing column\(s\) \['strap_bottom_N'\]", r"Expected columns \['time_s', 'strap_top_N', "
            r"'strap_bottom_N'\] \(s, N, N\)", r"found \['time_s', 'strap_top_N'\]"])
_br("br_all_zeros", "strap_top_N is 0 N throughout (sensor unplugged)",
    _br_map("strap_top_N", lambda x: x * 0.0),
    expect=[r"column strap_top_N is 0 N in all 3000 samples \(lines 2-3001\)", r"expected a strap force"])
_br("br_constant", "strap_bottom_N stuck at 25 N",
    _br_map("strap_bottom_N", lambda x: x * 0.0 + 25.0),
    expect=[r"column strap_bottom_N is constant at 25\.0 N", r"expected a varying strap force"])
_br("br_saturated_adc", "strap_top_N at the ADC maximum 1023 for 100 samples (1.1 s)",
    _br_map("strap_top_N", _saturate),
    expect=[r"column strap_top_N is saturated", r"maximum 1023\.0 N for 100 consecutive samples",
            r"lines 1002-1101"])
# the file alone cannot tell swapped straps; each column's first 2 s against the other strap's fit force in
# subject.yaml does (gaitstats.workflow.checks.strap_order_problem, #34)
_SWAPPED = [r"columns strap_top_N and strap_bottom_N are swapped", r"the bottom strap's fit force"]
_br("br_swapped_strap_columns", "top and bottom sensor data swapped under an unchanged header",
    _swap_strap_data, expect=_SWAPPED)
_br("br_swapped_header", "header names swapped (time_s,strap_bottom_N,strap_top_N) over unchanged data",
    lambda lines: ["time_s,strap_bottom_N,strap_top_N"] + lines[1:], expect=_SWAPPED)
_br("br_text_in_numeric", "'ovf' in strap_top_N at line 1500",
    lambda lines: _set_field(lines, 1500, "strap_top_N", "ovf"),
    expect=[r"text in a numeric column at line 1500 column 'strap_top_N' \(N\): 'ovf'"])
_br("br_time_backwards", "rows at lines 800 and 801 swapped",
    lambda lines: _swap_rows(lines, 800, 801),
    expect=[r"time_s goes backwards at line 801", r"at line 800\)", r"Expected strictly increasing"])
_br("br_time_repeated", "line 900 repeats the time stamp of line 899",
    lambda lines: _repeat_time(lines, 900),
    expect=[r"duplicated time stamps at lines 899 and 900", r"Expected strictly increasing"])
_br("br_rate_half", "every other row dropped: 45 Hz where 90 Hz is declared",
    lambda lines: [lines[0]] + lines[1::2],
    expect=[r"sampling rate 45(\.\d+)? Hz", r"declared 90 Hz", r"brace_force\.rate_hz"])
_br("br_nan_run", "strap_bottom_N 'nan' on lines 2000-2029",
    lambda lines: [(_set_field(lines, n, "strap_bottom_N", "nan")[n - 1] if 2000 <= n <= 2029 else line)
                   for n, line in enumerate(lines, start=1)],
    expect=[r"column 'strap_bottom_N': 30 missing values \('nan'\) at lines 2000-2029",
            r"expected a number \(N\) in every sample"])
_br("br_trailing_half_line", "last line cut after the time stamp, no final newline",
    lambda lines: _text(lines[:-1]) + lines[-1].split(",")[0].encode(),
    exit_code=0, expect=[rf"line {BRACE_ROWS + 1} \(the last\) is truncated", r"dropped it"])
_br("br_garbage_line", "serial noise with control characters after line 1200",
    lambda lines: _garbage(lines, 1201, "\x00\x13\xff~"),
    exit_code=0, expect=[r"line 1201 is damaged", r"control characters", r"dropped it"])
_br("br_zero_byte", "zero-byte brace log", lambda lines: b"",
    expect=[r"the file is empty\. Expected a header line and data rows, with the columns "
            r"\['time_s', 'strap_top_N', 'strap_bottom_N'\] \(s, N, N\)"])


# ---- metadata (subject.yaml and the manifest) ------------------------------------------
SUBJECT_FILE = "BR01/subject.yaml"


def _md_case(edit, *, folder_name="BR01"):
    def build(out: Path, src: Sources) -> None:
        folder = out / folder_name
        data = _brace_subject(src, BR_REL)
        _write(folder, BR_REL, src.brace)
        edited = edit(data)
        _dump(folder, data if edited is None else edited)

    return build


def _md(name, checks, edit, **kw):
    kw.setdefault("file", SUBJECT_FILE)
    case(name, "metadata", checks, **kw)(_md_case(edit))


def _setter(**changes):
    def edit(data):
        data.update(changes)

    return edit


def _trial_setter(path, value):
    def edit(data):
        target = data["trials"][0]
        for key in path[:-1]:
            target = target[key]
        if value is _DELETE:
            del target[path[-1]]
        else:
            target[path[-1]] = value

    return edit


_DELETE = object()

_md("md_missing_mass", "subject.yaml without mass_kg", lambda d: d.pop("mass_kg") and None,
    expect=[r"field \(top level\): missing required field 'mass_kg'"], subprocess=True)
_md("md_mass_zero", "mass_kg: 0", _setter(mass_kg=0),
    expect=[r"field mass_kg: expected a number > 10 and <= 300 \(Body mass, kg", r"found 0\.$"])
_md("md_height_negative", "height_m: -1.70", _setter(height_m=-1.70),
    expect=[r"field height_m: expected a number", r"found -1\.7"])
_md("md_unknown_sex", "sex: female (codes are F, M, X)", _setter(sex="female"),
    expect=[r"field sex: expected one of \['F', 'M', 'X'\]; found 'female'"])
_md("md_mass_text", "mass_kg: 'sixty' (wrong type)", _setter(mass_kg="sixty"),
    expect=[r"field mass_kg: expected type number; found 'sixty'"])
_md("md_age_text", "age_years: 'unknown' (wrong type; null is the missing value)", _setter(age_years="unknown"),
    expect=[r"field age_years: expected type", r"found 'unknown'"])
_md("md_id_not_folder", "id BR99 in folder BR01", _setter(id="BR99"),
    expect=[r"field id: expected the folder name 'BR01'; found 'BR99'"])
_md("md_wrong_format", "format: gaitstats-raw/2", _setter(format="gaitstats-raw/2"),
    expect=[r"field format: expected 'gaitstats-raw/1'; found 'gaitstats-raw/2'"])
_md("md_unknown_field", "a misspelt top-level field 'mass_kgs'", lambda d: d.update(mass_kgs=60.0),
    expect=[r"field \(top level\): Additional properties are not allowed \('mass_kgs' was unexpected\)"])
_md("md_amputee_without_side", "group transfemoral amputee with device_side null",
    _setter(group="transfemoral amputee", device_side=None),
    expect=[r"field device_side: expected left or right for group 'transfemoral amputee'; found none"])
_md("md_no_trials", "trials: [] (empty manifest)", _setter(trials=[]),
    expect=[r"field trials: expected at least 1 item\(s\); found"])
_md("md_missing_file", "manifest names brace/missing.csv, which does not exist",
    _trial_setter(["files", "brace_force"], "brace/missing.csv"),
    expect=[r"field trials\[0\]\.files\.brace_force: file 'brace/missing.csv' does not exist"])
_md("md_file_outside_folder", "manifest names ../../escape.csv, outside the subject folder",
    _trial_setter(["files", "brace_force"], "../../escape.csv"),
    expect=[r"field trials\[0\]\.files\.brace_force: '\.\./\.\./escape\.csv' points outside the subject folder"])
_md("md_unknown_file_kind", "manifest file kind 'emg' (not one of the four kinds)",
    _trial_setter(["files", "emg"], BR_REL),
    expect=[r"field trials\[0\]\.files", r"emg"])
_md("md_duplicate_trial_id", "two trials with the id walk_01",
    lambda d: d["trials"].append(copy.deepcopy(d["trials"][0])),
    expect=[r"field trials\[1\]\.id: duplicate trial id 'walk_01' \(also trials\[0\]\)"])
_md("md_bad_trial_id", "trial id 'walk 01' (a space)", _trial_setter(["id"], "walk 01"),
    expect=[r"field trials\[0\]\.id: expected text matching"])
_md("md_unknown_study", "study 'bracing' (not declared in config)", _trial_setter(["study"], "bracing"),
    expect=[r"field trials\[0\]\.study: unknown study 'bracing'; expected one of \['brace'"])
_md("md_unknown_condition_level", "conditions.brace: 'XYZ' (not a declared level)",
    _trial_setter(["conditions", "brace"], "XYZ"),
    expect=[r"field trials\[0\]\.conditions\.brace: expected one of \['Control', 'SA', 'PPC', 'PSC'\]; found 'XYZ'"])
_md("md_unknown_condition_label", "conditions.strap: 'tight' (a label the study does not declare)",
    _trial_setter(["conditions", "strap"], "tight"),
    expect=[r"field trials\[0\]\.conditions\.strap: unknown condition label for study 'brace'",
            r"expected one of \['brace'\]"])
_md("md_missing_within_factor", "brace trial without its within-subject factor 'brace'",
    _trial_setter(["conditions", "brace"], _DELETE),
    expect=[r"field trials\[0\]\.conditions: missing 'brace', the within-subject factor"])
_md("md_brace_without_fit_force", "brace trial without measurements.brace_f0_top_N",
    _trial_setter(["measurements", "brace_f0_top_N"], _DELETE),
    expect=[r"field trials\[0\]\.measurements\.brace_f0_top_N: required for a brace trial; missing"])
_md("md_invalid_yaml", "a YAML syntax error (unclosed bracket) in subject.yaml",
    lambda d: yaml.safe_dump(d, sort_keys=False).replace("sex: M", "sex: [M"),
    expect=[r"line \d+, column \d+: not valid YAML"])
_md("md_not_a_mapping", "subject.yaml holds a list, not a mapping", lambda d: "- BR01\n- 60 kg\n",
    expect=[r"expected a mapping of fields \(id, sex, mass_kg, \.\.\., trials\); found list"])


def _empty_raw(out: Path, src: Sources) -> None:
    (out / "notes").mkdir(parents=True)
    (out / "notes" / "readme.txt").write_text("no subject here\n")


case("md_no_subject_folders", "metadata", "a raw folder with no subject.yaml anywhere", file="",
     expect=[r"no subject folders \(expected .*/<SUBJECT>/subject\.yaml\)"])(_empty_raw)


def _continuous_speed_text(out: Path, src: Sources) -> None:
    folder = out / "AMP01"
    trial = _amp_trial("controller_log", CTL_REL)
    trial["conditions"]["speed_m_s"] = "slow"
    _dump(folder, _amp_subject(src, trial=trial))
    _write(folder, CTL_REL, src.controller)


case("md_condition_wrong_type", "metadata", "conditions.speed_m_s: 'slow' where the study declares a number",
     file="AMP01/subject.yaml",
     expect=[r"field trials\[0\]\.conditions\.speed_m_s: expected a number; found 'slow'"])(_continuous_speed_text)


# --------------------------------------------------------------------------- driver
def make_corpus(out_dir: Path, names=None) -> dict[str, Path]:
    """Write every case (or those in ``names``) under ``out_dir``; return {name: case folder}."""
    return build_cases(CASES, Sources(), out_dir, names)


def build_cases(cases, src, out_dir: Path, names=None) -> dict[str, Path]:
    """Write each case of ``cases`` (or those in ``names``) from the sources ``src``; {name: case folder}."""
    out_dir = Path(out_dir)
    made = {}
    for c in cases:
        if names is not None and c.name not in names:
            continue
        folder = out_dir / c.name
        folder.mkdir(parents=True, exist_ok=False)
        c.build(folder, src)
        made[c.name] = folder
    return made


FUNCTION_CASES = [
    ("fn_too_few_cycles", "20 consecutive cycles requested from a trial with 12 "
     "(`gaitstats.metrics.gait.select_cycles`)", "GaitDataError",
     "20 consecutive usable cycles requested from cycle index 0; only 12 available"),
    ("fn_lyapunov_few_pairs", "9 toe-off points (4 pairs after dropping the odd one) "
     "(`gaitstats.nonlinear.lyapunov_kantz_toe_off`)", "GaitDataError (and a GaitDataWarning for the odd point)",
     "9 point(s) give 4 pair(s); need at least 5"),
    ("fn_lyapunov_nan_point", "a NaN toe-off point (a missed event)", "GaitDataError",
     "point 3 (0-based cycle) is NaN or inf"),
    ("fn_unbalanced_brace_design", "a subject missing the PSC brace (`gaitstats.stats.analyze_repeated_measures`)",
     "GaitDataWarning; the subject is dropped listwise and recorded in `data.dropped`",
     "dropped 1 subject(s) listwise for missing cells: BR03"),
    ("fn_plate_never_unloaded_c3d", "the `c3d_plate_never_unloaded` file through `belts_from_c3d`",
     "GaitDataError", "plate1: the plate is never unloaded"),
]


def readme() -> str:
    """The README listing every case (generated, so it cannot drift from CASES)."""
    out = [
        "# Bad-input corpus (issue 8)",
        "",
        "Generated, not committed: `tests/test_bad_inputs.py` runs `make_bad_corpus.make_corpus` into a",
        "temporary folder once per session. By hand:",
        "",
        "    .venv/bin/python tests/data/bad/make_bad_corpus.py /tmp/bad   # one raw-data folder per case",
        "    .venv/bin/gaitstats validate /tmp/bad/c3d_mips",
        "    .venv/bin/python tests/data/bad/make_bad_corpus.py --readme   # rewrite this file",
        "",
        "Each case is a raw-data folder `<case>/<SUBJECT>/` with a `subject.yaml` naming one trial and",
        "one damaged file, made from the demo data (`tests/data/raw/AMP01/c3d/cont_01.c3d`, the first",
        f"{CONTROLLER_ROWS} rows of `tests/data/raw/AMP01/controller/cont_01.csv.gz`, the first "
        f"{TREADMILL_ROWS} rows of",
        f"`raw/AMP01/treadmill/ampro_p00.csv.gz`, the first {BRACE_ROWS} rows of "
        "`tests/data/raw/BR01/brace/brace_sa.csv.gz`).",
        "",
        "For each case the test asserts: `gaitstats validate <case>` exits with the code given (1; 0 where",
        "the policy is \"continue with a logged warning\"), prints exactly one `error:` line (or, for exit 0,",
        "one `warning:` line), that line names the file and matches every fragment below (regular",
        "expressions), and no traceback reaches the user (cases marked *sub* run `.venv/bin/gaitstats` in a",
        "child process). *gap* cases are strict xfails: the fragments are what the message should say.",
        "",
        "| case | kind | what is wrong | exit | expected message fragments | status |",
        "|---|---|---|---|---|---|",
    ]
    for c in CASES:
        frags = "<br>".join(f"`{e}`" for e in c.expect) or "(accepted: see known gaps)"
        status = "**gap**" if c.gap else ("known gap" if not c.expect else "pass")
        sub = " *sub*" if c.subprocess else ""
        out.append(f"| `{c.name}`{sub} | {c.kind} | {c.checks} | {c.exit_code} | {frags.replace('|', chr(92) + '|')} "
                   f"| {status} |")
    out += [
        "",
        "## Function-level cases",
        "",
        "| case | what | raises / warns | message fragment |",
        "|---|---|---|---|",
    ]
    out += [f"| `{n}` | {w} | {r} | `{m}` |" for n, w, r, m in FUNCTION_CASES]
    out += [
        "",
        "## Known gaps (strict xfail until the reader says it)",
        "",
    ]
    out += [f"* `{c.name}`: {c.gap}" for c in CASES if c.gap]
    out += [
        "* `br_swapped_strap_columns`, `br_swapped_header`: not detectable from the file alone (column",
        "  order is free, so a swapped header and swapped data are the same file); refused since #34 by",
        "  comparing each column's first 2 s with the fit forces in `subject.yaml` (`brace_f0_top_N` /",
        "  `brace_f0_bottom_N`), which needs the two fit forces to differ by more than 10 %",
        "  (`gaitstats.workflow.checks.strap_order_problem`).",
        "",
    ]
    return "\n".join(out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", nargs="?", type=Path, help="folder to write the cases into (must not exist)")
    parser.add_argument("--readme", action="store_true", help="rewrite README.md next to this script")
    args = parser.parse_args(argv)
    if args.readme:
        (HERE / "README.md").write_text(readme(), encoding="utf-8")
    if args.out_dir:
        made = make_corpus(args.out_dir)
        print(f"{len(made)} cases in {args.out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
