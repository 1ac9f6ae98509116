"""Generate the corpus of gait-lab mistakes (issue #17: unit, sign and plumbing mistakes).

Each case is a raw-data folder ``<out>/<case>/<SUBJECT>/`` whose files parse (the format
checks of ``tests/data/bad/`` pass) but whose numbers are wrong in a way labs get them
wrong: a log in degrees, a treadmill export in kN, a mass in pounds, a flipped sign, a
stuck sensor, a copied file, swapped event sides.  Every case is made from the demo data
(``raw/`` and ``tests/data/raw/``), which are only read; nothing is committed but this script.

    python tests/data/mistakes/make_mistakes.py OUT_DIR     # write every case under OUT_DIR

Every case names the file its one message must name (relative to the case folder), the
regular expressions the message must match, and the exit code of ``gaitstats validate``
(1: refused; 0: accepted with one warning).  The ``ok_*`` cases are legitimate variants
(UTF-8 BOM, CRLF, upper-case ``.C3D``, swapped belts, a Unix-time clock) that must pass
with the numbers of ``ok_baseline``.
"""

from __future__ import annotations

import argparse
import copy
import gzip
import importlib.util
import struct
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[3]
_spec = importlib.util.spec_from_file_location("_bad_corpus_helpers", ROOT / "tests/data/bad/make_bad_corpus.py")
_bad = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("_bad_corpus_helpers", _bad)
_spec.loader.exec_module(_bad)

AMP = ROOT / "raw/AMP01"
TINY_AMP = ROOT / "tests/data/raw/AMP01"
TINY_BR = ROOT / "tests/data/raw/BR01"
AB = ROOT / "raw/AB01"


#: Seconds kept from each CSV source (the cases stay small and fast to check).
KEEP_S = {"ctl": 18.0, "tm": 15.0, "ab_ctl": 15.0, "disc_ctl": 26.0, "brace": 90.0}


def _head(path: Path, seconds: float) -> pd.DataFrame:
    table = pd.read_csv(path)
    return table[table["time_s"] - table["time_s"].iloc[0] < seconds].reset_index(drop=True)


class Sources:
    """The demo files, read once: tables (their first seconds), C3D bytes and subject.yaml dicts."""

    def __init__(self) -> None:
        self.ctl = _head(AMP / "controller/ampro_p00.csv.gz", KEEP_S["ctl"])
        self.tm = _head(AMP / "treadmill/ampro_p00.csv.gz", KEEP_S["tm"])
        self.ab_ctl = _head(AB / "controller/set_A.csv.gz", KEEP_S["ab_ctl"])
        self.disc_ctl = _head(TINY_AMP / "controller/disc_01.csv.gz", KEEP_S["disc_ctl"])
        self.disc_c3d = (TINY_AMP / "c3d/disc_01.c3d").read_bytes()
        self.mpk_c3d = (AMP / "c3d/mpk_p00.c3d").read_bytes()
        self.brace = _head(TINY_BR / "brace/brace_sa.csv.gz", KEEP_S["brace"])
        self.amp = yaml.safe_load((AMP / "subject.yaml").read_text(encoding="utf-8"))
        self.tiny_amp = yaml.safe_load((TINY_AMP / "subject.yaml").read_text(encoding="utf-8"))
        self.ab = yaml.safe_load((AB / "subject.yaml").read_text(encoding="utf-8"))
        self.br = yaml.safe_load((TINY_BR / "subject.yaml").read_text(encoding="utf-8"))
        self._encoded: dict[int, bytes] = {}

    def encoded(self, table: pd.DataFrame) -> bytes:
        """CSV bytes of an unedited source table, encoded once."""
        if id(table) not in self._encoded:
            self._encoded[id(table)] = _csv_bytes(table)
        return self._encoded[id(table)]


# --------------------------------------------------------------------------- writing
def _csv_bytes(table: pd.DataFrame, *, newline: str = "\n", bom: bool = False) -> bytes:
    text = table.to_csv(index=False, float_format="%.6f", lineterminator=newline)
    return (("\ufeff" if bom else "") + text).encode("utf-8")


def _write(folder: Path, rel: str, content) -> None:
    path = folder / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(content, pd.DataFrame):
        content = _csv_bytes(content)
    if rel.endswith(".gz"):
        content = gzip.compress(content, compresslevel=1, mtime=0)
    path.write_bytes(content)


def _dump(folder: Path, data) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    text = data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    (folder / "subject.yaml").write_text(text, encoding="utf-8")


def _subject(base: dict, trials: list[dict], **changes) -> dict:
    data = {k: copy.deepcopy(v) for k, v in base.items() if k != "trials"}
    data.update(changes)
    data["trials"] = trials
    return data


def _trial(base: dict, trial_id: str, *, files: dict, **measurements) -> dict:
    trial = copy.deepcopy(next(t for t in base["trials"] if t["id"] == trial_id))
    trial["files"] = files
    trial["measurements"] = {**(trial.get("measurements") or {}), **measurements}
    trial["notes"] = "mistakes corpus"
    return trial


# --------------------------------------------------------------------------- C3D edits
def _c3d_frames(raw: bytes):
    """Point and analog blocks of a float C3D: (frames array, 4 * n_points, analog channels, data start)."""
    return _bad._c3d_analog(raw)


def _c3d_labels(raw: bytes, group: str = "POINT", name: str = "LABELS") -> list[str]:
    dtype, dims, offset = _bad._c3d_params(raw)[(group, name)]
    width, count = dims[0], dims[1] if len(dims) > 1 else 1
    return [raw[offset + i * width: offset + (i + 1) * width].decode("ascii").strip() for i in range(count)]


def _c3d_scale_point(raw: bytes, label: str, component: int, factor: float) -> bytes:
    """Multiply one component of one POINT entry (a model output) by ``factor``."""
    frame, first_analog, _, start = _c3d_frames(raw)
    index = _c3d_labels(raw).index(label)
    frame[:, 4 * index + component] *= factor
    return _bad._c3d_set_bytes(raw, start, frame.astype("<f4").tobytes())


def _c3d_scale_analogs(raw: bytes, factor: float) -> bytes:
    """Multiply every analog channel (the plates) by ``factor``."""
    frame, first_analog, _, start = _c3d_frames(raw)
    frame[:, first_analog:] *= factor
    return _bad._c3d_set_bytes(raw, start, frame.astype("<f4").tobytes())


def _c3d_swap_event_sides(raw: bytes) -> bytes:
    dtype, dims, offset = _bad._c3d_params(raw)[("EVENT", "CONTEXTS")]
    width, count = dims
    out = bytearray(raw)
    for i in range(count):
        cell = raw[offset + i * width: offset + (i + 1) * width].decode("ascii").strip()
        swapped = {"Left": "Right", "Right": "Left"}.get(cell, cell)
        out[offset + i * width: offset + (i + 1) * width] = swapped.ljust(width).encode("ascii")
    return bytes(out)


def _c3d_halve_rates(raw: bytes) -> bytes:
    point_rate = struct.unpack_from("<f", raw, _bad._c3d_param_offset(raw, "POINT", "RATE"))[0]
    analog_rate = struct.unpack_from("<f", raw, _bad._c3d_param_offset(raw, "ANALOG", "RATE"))[0]
    raw = _bad._c3d_set(raw, "POINT", "RATE", [point_rate / 2])
    raw = _bad._c3d_set(raw, "ANALOG", "RATE", [analog_rate / 2])
    out = bytearray(raw)
    struct.pack_into("<f", out, 20, point_rate / 2)  # header word 11: frame rate
    return bytes(out)


def _c3d_no_plates(raw: bytes) -> bytes:
    return _bad._c3d_set(raw, "FORCE_PLATFORM", "USED", [0])


# --------------------------------------------------------------------------- cases
#: One mistake (or legitimate variant, exit_code 0): the bad corpus's case record (see the module docstring).
Case = _bad.Case


CASES: list[Case] = []


def case(name, kind, checks, *, file="", expect=(), exit_code=1):
    def register(build):
        CASES.append(Case(name, kind, checks, build, file, tuple(expect), exit_code))
        return build

    return register


CTL, TM = "controller/walk_01.csv.gz", "treadmill/walk_01.csv.gz"
BAND = r"is outside the plausible band \[-?[\d.]+, -?[\d.]+\]"


def _slopes(ctl=None, tm=None, *, subject=None, measurements=None, extra_trials=(), ctl_bytes=None, tm_bytes=None,
            tm_rel=TM):
    """AMP01 ampro_p00 (controller log + treadmill), with edits."""

    def build(out: Path, src: Sources) -> None:
        folder = out / "AMP01"
        _write(folder, CTL, ctl_bytes(src) if ctl_bytes else (ctl(src.ctl.copy()) if ctl else src.encoded(src.ctl)))
        _write(folder, tm_rel, tm_bytes(src) if tm_bytes else (tm(src.tm.copy()) if tm else src.encoded(src.tm)))
        trial = _trial(src.amp, "ampro_p00", files={"controller_log": CTL, "treadmill": tm_rel},
                       **{"n_cycles_expected": 8, **(measurements or {})})   # 8 cycles in the kept 15 s
        trial["id"] = "walk_01"
        trials = [trial] + [t(folder, src, trial) for t in extra_trials]
        data = _subject(src.amp, trials, **(subject or {}))
        _dump(folder, data)

    return build


def _cols(table, columns, fn):
    for c in columns:
        table[c] = fn(table[c].to_numpy(dtype=float))
    return table


def _run(table, column, start_s, length_s, value=None):
    t = table["time_s"].to_numpy()
    inside = (t >= t[0] + start_s) & (t < t[0] + start_s + length_s)
    table.loc[inside, column] = table.loc[inside, column].iloc[0] if value is None else value
    return table


_DEG = 180 / np.pi
CTL_FILE, TM_FILE, YAML = f"AMP01/{CTL}", f"AMP01/{TM}", "AMP01/subject.yaml"

# ---- controller log -------------------------------------------------------------------
case("ctl_angle_degrees", "controller_log", "ankle_angle_rad logged in degrees", file=CTL_FILE,
     expect=[r"column ankle_angle_rad: max \d+\.?\d* rad", BAND, r"degrees, not radians"])(
    _slopes(lambda t: _cols(t, ["ankle_angle_rad"], lambda x: x * _DEG)))
case("ctl_knee_angle_degrees", "controller_log", "knee_angle_rad logged in degrees", file=CTL_FILE,
     expect=[r"column knee_angle_rad: max", BAND, r"degrees, not radians"])(
    _slopes(lambda t: _cols(t, ["knee_angle_rad"], lambda x: x * _DEG)))
case("ctl_all_degrees", "controller_log", "every angle and velocity in degrees (a log exported in deg)",
     file=CTL_FILE, expect=[r"column ankle_angle_rad", BAND, r"degrees"])(
    _slopes(lambda t: _cols(t, ["ankle_angle_rad", "ankle_velocity_rad_s", "knee_angle_rad", "knee_velocity_rad_s",
                                "ankle_ref_angle_rad", "knee_ref_angle_rad"], lambda x: x * _DEG)))
case("ctl_velocity_deg_s", "controller_log", "ankle_velocity_rad_s logged in deg/s", file=CTL_FILE,
     expect=[r"column ankle_velocity_rad_s: (max|min) -?\d+", BAND, r"deg/s, not rad/s"])(
    _slopes(lambda t: _cols(t, ["ankle_velocity_rad_s"], lambda x: x * _DEG)))
case("ctl_torque_sign", "controller_log", "ankle_torque_Nm with its sign flipped", file=CTL_FILE,
     expect=[r"column ankle_torque_Nm", r"largest dorsiflexor value \(-\d", r"sign is flipped"])(
    _slopes(lambda t: _cols(t, ["ankle_torque_Nm"], lambda x: -x)))
case("ctl_torque_Nmm", "controller_log", "ankle_torque_Nm logged in N*mm", file=CTL_FILE,
     expect=[r"column ankle_torque_Nm / mass_kg: max \d+", BAND, r"N\*mm"])(
    _slopes(lambda t: _cols(t, ["ankle_torque_Nm"], lambda x: x * 1000)))
case("ctl_knee_torque_Nmm", "controller_log", "knee_torque_Nm logged in N*mm", file=CTL_FILE,
     expect=[r"column knee_torque_Nm / mass_kg", BAND, r"N\*mm"])(
    _slopes(lambda t: _cols(t, ["knee_torque_Nm"], lambda x: x * 1000)))
case("ctl_velocity_sign", "controller_log", "ankle_velocity_rad_s with its sign flipped", file=CTL_FILE,
     expect=[r"ankle_velocity_rad_s / d\(ankle_angle_rad\)/dt", r": -\d", r"sign of ankle_velocity_rad_s"])(
    _slopes(lambda t: _cols(t, ["ankle_velocity_rad_s"], lambda x: -x)))
case("ctl_knee_velocity_sign", "controller_log", "knee_velocity_rad_s with its sign flipped", file=CTL_FILE,
     expect=[r"knee_velocity_rad_s / d\(knee_angle_rad\)/dt", r"sign of knee_velocity_rad_s"])(
    _slopes(lambda t: _cols(t, ["knee_velocity_rad_s"], lambda x: -x)))
case("ctl_angle_stuck", "controller_log", "ankle encoder stuck for 7 s", file=CTL_FILE,
     expect=[r"column ankle_angle_rad: -?\d.* for \d+ consecutive samples \(7\.\d+ s\) from t = ",
             r"at most 5 s of one value", r"stuck"])(
    _slopes(lambda t: _run(t, "ankle_angle_rad", 5.0, 7.0)))
case("ctl_torque_zero_run", "controller_log", "ankle_torque_Nm 0 for 8 s (motor driver off)", file=CTL_FILE,
     expect=[r"column ankle_torque_Nm: 0  for \d+ consecutive samples \(8\.\d+ s\)", r"zero: the sensor"])(
    _slopes(lambda t: _run(t, "ankle_torque_Nm", 3.0, 8.0, 0.0)))
case("ctl_angle_adc_max", "controller_log", "knee encoder clipped at the ADC maximum 1023 for 3 s", file=CTL_FILE,
     expect=[r"column knee_angle_rad: max 1023 rad", BAND, r"maximum of an ADC"])(
    _slopes(lambda t: _run(t, "knee_angle_rad", 2.0, 3.0, 1023.0)))


def _ab(edit):
    def build(out: Path, src: Sources) -> None:
        folder = out / "AB01"
        _write(folder, CTL, edit(src.ab_ctl.copy()))
        trial = _trial(src.ab, "set_A", files={"controller_log": CTL})
        trial["id"] = "walk_01"
        _dump(folder, _subject(src.ab, [trial]))

    return build


case("ctl_heel_sensor_dead", "controller_log", "controller-only trial whose heel sensor never changes (0)",
     file=f"AB01/{CTL}", expect=[r"column heel_contact is 0 in all \d+ samples", r"heel sensor never changes"])(
    _ab(lambda t: t.assign(heel_contact=0)))
case("ctl_only_angle_degrees", "controller_log", "controller-only trial, ankle angle in degrees", file=f"AB01/{CTL}",
     expect=[r"column ankle_angle_rad", BAND, r"degrees"])(
    _ab(lambda t: _cols(t, ["ankle_angle_rad"], lambda x: x * _DEG)))
case("ctl_only_torque_sign", "controller_log", "controller-only trial, ankle torque sign flipped", file=f"AB01/{CTL}",
     expect=[r"column ankle_torque_Nm", r"sign is flipped"])(
    _ab(lambda t: _cols(t, ["ankle_torque_Nm"], lambda x: -x)))


# ---- controller log + C3D -------------------------------------------------------------
C3D = "c3d/walk_01.c3d"


def _disc(ctl=None, c3d=None, *, rel=C3D):
    def build(out: Path, src: Sources) -> None:
        folder = out / "AMP01"
        _write(folder, CTL, ctl(src.disc_ctl.copy()) if ctl else src.encoded(src.disc_ctl))
        _write(folder, rel, c3d(src.disc_c3d) if c3d else src.disc_c3d)
        trial = _trial(src.tiny_amp, "disc_01", files={"controller_log": CTL, "c3d": rel})
        trial["id"] = "walk_01"
        _dump(folder, _subject(src.tiny_amp, [trial]))

    return build


case("cc_angle_sign", "cross-check", "controller ankle angle and velocity negated (plantarflexion +)",
     file=CTL_FILE, expect=[r"column ankle_angle_rad against the right marker ankle angle", r": -\d",
                            r"sign of ankle_angle_rad is flipped"])(
    _disc(lambda t: _cols(t, ["ankle_angle_rad", "ankle_velocity_rad_s", "ankle_ref_angle_rad"], lambda x: -x)))
case("cc_angle_offset", "cross-check", "controller ankle encoder zeroed 0.5 rad (29 deg) off", file=CTL_FILE,
     expect=[r"differs from the right marker ankle angle", r"constant -?0\.5\d* rad", r"encoder's zero"])(
    _disc(lambda t: _cols(t, ["ankle_angle_rad", "ankle_ref_angle_rad"], lambda x: x + 0.5)))
case("cc_angle_half", "cross-check", "controller ankle angle at half scale (gear ratio entered twice)",
     file=CTL_FILE, expect=[r"column ankle_angle_rad against the right marker ankle angle", r": [12]\.\d+ is outside",
                            r"angle_scale"])(
    _disc(lambda t: _cols(t, ["ankle_angle_rad", "ankle_velocity_rad_s", "ankle_ref_angle_rad"], lambda x: x * 0.4)))

# ---- treadmill --------------------------------------------------------------------------
_FORCES = [f"belt{b}_{q}" for b in (1, 2) for q in ("Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm")]
case("tm_kN", "treadmill", "treadmill export in kN (and kN*m)", file=TM_FILE,
     expect=[r"belt1 peak vertical force 0\.\d+ N / \(mass_kg x g = 647 N\): 0\.00\d+ BW", BAND,
             r"in kN, not N"])(
    _slopes(tm=lambda t: _cols(t, _FORCES, lambda x: x / 1000)))
case("tm_kgf", "treadmill", "treadmill export in kgf", file=TM_FILE,
     expect=[r"belt1 peak vertical force", r"0\.1\d+ BW", BAND, r"kgf"])(
    _slopes(tm=lambda t: _cols(t, _FORCES, lambda x: x / 9.80665)))


def _dead_belt(t):
    rng = np.random.default_rng(17)
    for q in ("Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"):
        t[f"belt2_{q}"] = rng.normal(0.0, 2.0, len(t))
    return t


case("tm_dead_belt_noise", "treadmill", "belt 2 unplugged: only amplifier noise (2 N SD)", file=TM_FILE,
     expect=[r"belt2 peak vertical force", r"0\.0\d+ BW", BAND])(_slopes(tm=_dead_belt))
case("tm_belt_stuck", "treadmill", "belt 1 vertical force frozen for 8 s (amplifier hold)", file=TM_FILE,
     expect=[r"belt1 vertical force: \d+.* N for \d+ consecutive samples \(8\.\d+ s\)", r"stuck"])(
    _slopes(tm=lambda t: _run(t, "belt1_Fz_N", 4.0, 8.0)))

# ---- subject.yaml -----------------------------------------------------------------------
case("md_mass_pounds", "metadata", "mass_kg in pounds (145.5 for 66 kg)", file=YAML,
     expect=[r"field mass_kg / height_m\^2 \(BMI\): 54\.\d+ kg/m\^2", BAND, r"pounds"])(
    _slopes(subject={"mass_kg": 145.5}))
case("md_mass_grams", "metadata", "mass_kg in grams", file=YAML,
     expect=[r"field mass_kg: expected a number > 10 and <= 300", r"found 66000", r"in grams, not kg"])(_slopes(subject={"mass_kg": 66000.0}))
case("md_height_cm", "metadata", "height_m in cm", file=YAML,
     expect=[r"field height_m: expected a number > 0\.5 and <= 2\.5", r"found 164", r"in cm, not m"])(_slopes(subject={"height_m": 164.0}))
case("md_mass_wrong", "cross-check", "mass_kg of another subject (90 kg; the plates weigh 66 kg)", file=TM_FILE,
     expect=[r"body weight from the plates \(mean total vertical force 6\d\d N\) / mass_kg x g \(90 kg: 883 N\): 0\.7",
             BAND])(_slopes(subject={"mass_kg": 90.0}))
case("md_mass_pounds_plates", "cross-check", "mass_kg in pounds for a heavy-set subject (BMI in band)",
     file=TM_FILE, expect=[r"body weight from the plates", r": 0\.45\d* is outside", r"mass_kg is in pounds"])(
    _slopes(subject={"mass_kg": 145.5, "height_m": 1.95}))


def _text_edit(edit):
    def build(out: Path, src: Sources) -> None:
        _slopes()(out, src)
        path = out / "AMP01/subject.yaml"
        path.write_text(edit(path.read_text(encoding="utf-8")), encoding="utf-8")

    return build


case("md_duplicate_mass_key", "metadata", "mass_kg written twice in subject.yaml (YAML keeps the last)", file=YAML,
     expect=[r"line \d+: field mass_kg appears twice \(also line \d+\)", r"keep the last value silently"])(
    _text_edit(lambda s: s.replace("mass_kg: 66.0\n", "mass_kg: 66.0\nmass_kg: 60.0\n")))
case("md_duplicate_trial_key", "metadata", "a trial's study written twice", file=YAML,
     expect=[r"field trials\[0\]\.study appears twice"])(
    _text_edit(lambda s: s.replace("  study: slopes\n", "  study: slopes\n  study: slopes\n", 1)))


def _second_trial(files_of):
    def make(folder: Path, src: Sources, first: dict) -> dict:
        trial = copy.deepcopy(first)
        trial["id"] = "walk_02"
        trial["conditions"]["slope_deg"] = 5.0
        trial["files"] = files_of(folder)
        return trial

    return make


case("md_same_file_two_conditions", "metadata", "the same files listed for two conditions", file=YAML,
     expect=[r"field trials\[1\]\.files\.controller_log: 'controller/walk_01\.csv\.gz' is also listed as "
             r"trials\[0\]\.files\.controller_log"])(
    _slopes(extra_trials=[_second_trial(lambda f: {"controller_log": CTL, "treadmill": TM})]))


def _copied(folder: Path) -> dict:
    for rel, new in ((CTL, "controller/walk_02.csv.gz"), (TM, "treadmill/walk_02.csv.gz")):
        (folder / new).write_bytes((folder / rel).read_bytes())
    return {"controller_log": "controller/walk_02.csv.gz", "treadmill": "treadmill/walk_02.csv.gz"}


case("md_copied_file", "cross-check", "a recording copied under a second trial's name",
     file="AMP01/controller/walk_02.csv.gz",
     expect=[r"the same bytes \(SHA-256 [0-9a-f]{12}\) as .*controller/walk_01\.csv\.gz of trial walk_01"])(
    _slopes(extra_trials=[_second_trial(_copied)]))
case("md_n_cycles_expected", "cross-check", "n_cycles_expected 30 where the trial has 9 cycles", file="",
     exit_code=0, expect=[r"AMP01/walk_01: \d+ gait cycles found, but measurements\.n_cycles_expected is 30",
                          r"accepted: 28 to 32"])(_slopes(measurements={"n_cycles_expected": 30}))

# ---- C3D only (model outputs and plates) ------------------------------------------------
C3D_FILE = f"AMP01/{C3D}"


def _mpk(content=None, rel=C3D, **subject):
    def build(out: Path, src: Sources) -> None:
        folder = out / "AMP01"
        _write(folder, rel, content(src.mpk_c3d) if content else src.mpk_c3d)
        trial = _trial(src.amp, "mpk_p00", files={"c3d": rel})
        trial["id"] = "walk_01"
        _dump(folder, _subject(src.amp, [trial], **subject))

    return build


case("c3d_no_plates", "c3d", "C3D-only trial without force plates (FORCE_PLATFORM:USED 0)", file=C3D_FILE,
     expect=[r"has no force plates", r"no treadmill file and no controller log", r"nothing tells when the feet"])(
    _mpk(_c3d_no_plates))
case("c3d_events_swapped", "c3d", "C3D events with Left and Right swapped", file=C3D_FILE,
     expect=[r"the file's Foot Strike events chose belt1 for the right \(device\) foot",
             r"under the left heel marker LHEE", r"contexts of the C3D events are swapped"])(
    _mpk(_c3d_swap_event_sides))
case("c3d_device_side_wrong", "metadata", "device_side left in subject.yaml for a right-side device", file=YAML,
     expect=[r"field device_side: left, but .*c3d/walk_01\.c3d has the ankle model output of the right leg only "
             r"\(RAnkleAngles, no LAnkleAngles\)", r"Likely cause: device_side is wrong"])(
    _mpk(device_side="left"))
case("c3d_rates_halved", "c3d", "POINT:RATE and ANALOG:RATE half the capture's rates", file=C3D_FILE,
     expect=[r"Foot Strike events match a plate's load onsets only when their times are multiplied by 0\.5|"
             r"multiplied by 2", r"POINT:RATE and ANALOG:RATE are"])(_mpk(_c3d_halve_rates))
case("c3d_plates_kN", "c3d", "plate analog channels scaled to kN", file=C3D_FILE,
     expect=[r"peak vertical force", BAND, r"kN"])(_mpk(lambda raw: _c3d_scale_analogs(raw, 1e-3)))
case("c3d_moment_sign", "c3d", "RAnkleMoment sagittal component negated", file=C3D_FILE,
     expect=[r"column ankle_moment_Nm", r"sign is flipped"])(
    _mpk(lambda raw: _c3d_scale_point(raw, "RAnkleMoment", 0, -1.0)))
case("c3d_angles_x57", "c3d", "RAnkleAngles in degrees twice (x57.3)", file=C3D_FILE,
     expect=[r"column ankle_angle_rad", BAND, r"degrees"])(
    _mpk(lambda raw: _c3d_scale_point(raw, "RAnkleAngles", 0, _DEG)))
case("c3d_mass_pounds", "metadata", "C3D trial, mass_kg in pounds", file=YAML,
     expect=[r"BMI", r"pounds"])(_mpk(mass_kg=145.5))

# ---- brace --------------------------------------------------------------------------------
BRACE = "brace/walk_01.csv.gz"
BR_FILE = f"BR01/{BRACE}"


def _brace(edit=None, *, trials=1, **measurements):
    def build(out: Path, src: Sources) -> None:
        folder = out / "BR01"
        _write(folder, BRACE, edit(src.brace.copy()) if edit else src.encoded(src.brace))
        trial = _trial(src.br, "brace_sa", files={"brace_force": BRACE}, **measurements)
        trial["id"] = "walk_01"
        out_trials = [trial]
        if trials == 2:
            second = copy.deepcopy(trial)
            second.update(id="walk_02", conditions={**trial["conditions"], "brace": "PPC"},
                          files={"brace_force": "brace/walk_02.csv.gz"})
            (folder / "brace/walk_02.csv.gz").write_bytes((folder / BRACE).read_bytes())
            out_trials.append(second)
        _dump(folder, _subject(src.br, out_trials))

    return build


def _adc_stuck(t):
    values = np.full(len(t), 1023.0)
    values[::40] = 1022.0   # dips shorter than the reader's saturation time
    t["strap_top_N"] = values
    return t


case("br_kgf", "brace_force", "strap forces logged in kgf", file=BR_FILE,
     expect=[r"column strap_top_N: median of the first 2 s \(3\.\d+ N\) / measurements\.brace_f0_top_N", BAND,
             r"in kgf, not N"])(_brace(lambda t: _cols(t, ["strap_top_N", "strap_bottom_N"], lambda x: x / 9.80665)))
case("br_kN", "brace_force", "strap forces logged in kN", file=BR_FILE,
     expect=[r"column strap_top_N: median", r"in kN"])(
    _brace(lambda t: _cols(t, ["strap_top_N", "strap_bottom_N"], lambda x: x / 1000)))
case("br_negative", "brace_force", "strap_top_N with its sign flipped", file=BR_FILE,
     expect=[r"column strap_top_N: min -\d+", BAND, r"sign is flipped"])(
    _brace(lambda t: _cols(t, ["strap_top_N"], lambda x: -x)))
case("br_adc_max", "brace_force", "strap_top_N stuck at the ADC maximum 1023 (with 1-count dips)", file=BR_FILE,
     expect=[r"column strap_top_N: max 1023 N", BAND, r"maximum of an ADC"])(_brace(_adc_stuck))
case("br_zero_run", "brace_force", "strap_bottom_N 0 N for 20 s (connector loose)", file=BR_FILE,
     expect=[r"column strap_bottom_N: 0 N for \d+ consecutive samples \(20\.\d+ s\)", r"unplugged"])(
    _brace(lambda t: _run(t, "strap_bottom_N", 30.0, 20.0, 0.0)))
case("br_stuck", "brace_force", "strap_top_N frozen at one value for 10 s", file=BR_FILE,
     expect=[r"column strap_top_N: \d+.* N for \d+ consecutive samples \(10\.\d+ s\)", r"stuck"])(
    _brace(lambda t: _run(t, "strap_top_N", 40.0, 10.0)))
case("br_migration_cm", "metadata", "migration_mm entered in cm (0.83 for 8.3 mm)", file="BR01/subject.yaml",
     expect=[r"measurements\.migration_mm: 0\.83 mm", BAND, r"in cm, not mm"])(_brace(migration_mm=0.83))
case("br_migration_m", "metadata", "migration_mm entered in m", file="BR01/subject.yaml",
     expect=[r"migration_mm: 0\.0083 mm", BAND, r"in m, not mm"])(_brace(migration_mm=0.0083))
case("br_migration_huge", "metadata", "migration_mm 83 (tenths of a mm)", file="BR01/subject.yaml",
     expect=[r"migration_mm: 83 mm", BAND, r"tenths of a mm"])(_brace(migration_mm=83.0))
case("br_fit_force_kgf", "cross-check", "brace_f0_top_N entered in kgf", file=BR_FILE,
     expect=[r"measurements\.brace_f0_top_N \(3\.8 N\)", r"brace_f0_top_N is in kgf"])(_brace(brace_f0_top_N=3.8))
case("br_copied_file", "cross-check", "one strap log listed under two braces (a copy)",
     file="BR01/brace/walk_02.csv.gz",
     expect=[r"the same bytes \(SHA-256", r"walk_01\.csv\.gz of trial walk_01"])(_brace(trials=2))


# ---- issue #34: device sign and state, brace sensor faults and units, one line per cause ---
_ANKLE_ENCODER = ["ankle_angle_rad", "ankle_velocity_rad_s", "ankle_ref_angle_rad"]
STANCE_SIGN = [r"columns ankle_angle_rad and ankle_velocity_rad_s: through mid-stance", r"changes by -\d+\.\d deg",
               r"averages -\d\.\d+ W/kg", r"sign of ankle_angle_rad and ankle_velocity_rad_s is flipped"]
case("ctl_encoder_flipped", "controller_log", "ankle encoder mounted the other way (angle, velocity and reference "
     "negated) on a treadmill trial: the controller's angle is the only ankle angle", file=CTL_FILE,
     expect=STANCE_SIGN)(_slopes(lambda t: _cols(t, _ANKLE_ENCODER, lambda x: -x)))
case("ctl_only_encoder_flipped", "controller_log", "controller-only trial (AB01, set A), ankle angle and velocity "
     "negated, reference kept", file=f"AB01/{CTL}", expect=STANCE_SIGN)(
    _ab(lambda t: _cols(t, ["ankle_angle_rad", "ankle_velocity_rad_s"], lambda x: -x)))


def _states_from_one(t):
    return t.assign(state=t["state"] + 1)   # 1-3 stance -> 2-4, swing 0 -> 1


def _mode_code(t):
    t = t.copy()
    t.loc[t["state"] == 3, "state"] = 7   # push-off logged as the controller's mode code
    return t


case("ctl_states_from_one", "controller_log", "finite-state-machine states numbered from 1 (swing 1, stance 2-4)",
     file=CTL_FILE, expect=[r"column 'state' expected the controller's declared finite-state-machine states "
                            r"\[0, 1, 2, 3\]", r"state\(s\) \[4\]", r"numbered from 1, not 0"])(
    _slopes(_states_from_one))
case("ctl_state_outside", "controller_log", "controller-only trial whose push-off state is logged as 7",
     file=f"AB01/{CTL}", expect=[r"column 'state'", r"state\(s\) \[7\]", r"first at line \d+",
                                 r"another state machine"])(_ab(_mode_code))


def _phase_normalised_time(t):
    time = t["time_s"].to_numpy()
    return t.assign(phase=(time - time[0]) / (time[-1] - time[0]))


case("ctl_phase_never_resets", "controller_log", "phase column holds the normalised time (never resets)",
     file=CTL_FILE, expect=[r"column 'phase' never resets", r"heel_contact shows \d+ heel strikes",
                            r"rises from 0 to 1 over the whole log", r"not reset at heel strike"])(
    _slopes(_phase_normalised_time))
case("ctl_only_phase_held", "controller_log", "controller-only trial, phase estimator not re-initialised (held "
     "at its first maximum)", file=f"AB01/{CTL}",
     expect=[r"column 'phase' never resets", r"heel_contact shows \d+ heel strikes"])(
    _ab(lambda t: t.assign(phase=np.maximum.accumulate(t["phase"].to_numpy()))))
case("md_offset_ms", "metadata", "measurements.time_offset_s written in ms (4165 for 4.165 s)", file=YAML,
     expect=[r"field trials\[walk_01\]\.measurements\.time_offset_s: 4165 s", r"they do at 4\.1\d* s",
             r"in ms, not s"])(_slopes(measurements={"time_offset_s": 4165.0}))
case("md_offset_negated", "metadata", "measurements.time_offset_s with the opposite sign (capture minus controller)",
     file=YAML, expect=[r"measurements\.time_offset_s: -4\.165 s", r"opposite sign"])(
    _slopes(measurements={"time_offset_s": -4.165}))


def _whole_subject(**changes):
    """Every trial of the tiny AMP01 (controller + C3D) and the demo's C3D-only mpk_p00, with edits."""

    def build(out: Path, src: Sources) -> None:
        folder = out / "AMP01"
        trials = []
        for tid in ("disc_01", "cont_01"):
            _write(folder, f"controller/{tid}.csv.gz", gzip.decompress((TINY_AMP / f"controller/{tid}.csv.gz").read_bytes()))
            _write(folder, f"c3d/{tid}.c3d", (TINY_AMP / f"c3d/{tid}.c3d").read_bytes())
            trials.append(_trial(src.tiny_amp, tid, files={"controller_log": f"controller/{tid}.csv.gz",
                                                           "c3d": f"c3d/{tid}.c3d"}))
        _write(folder, "c3d/mpk_p00.c3d", src.mpk_c3d)
        trials.append(_trial(src.amp, "mpk_p00", files={"c3d": "c3d/mpk_p00.c3d"}))
        _dump(folder, _subject(src.tiny_amp, trials, **changes))

    return build


case("md_mass_pounds_three_trials", "metadata", "mass_kg in pounds (145.5) on a subject of three trials: one line",
     file=YAML, expect=[r"field mass_kg / height_m\^2 \(BMI\)", r"pounds"])(_whole_subject(mass_kg=145.5))
case("md_device_side_three_trials", "metadata", "device_side left for a right-side device, three trials (two "
     "controller + C3D, one C3D-only): one line", file=YAML,
     expect=[r"field device_side: left, but the ankle angle of .*controller/disc_01\.csv\.gz matches the right "
             r"marker ankle angle", r"Likely cause: device_side is wrong \(the device is on the right\)"])(
    _whole_subject(device_side="left"))
case("md_id_cyrillic_a", "metadata", "subject id typed with a Cyrillic A (U+0410) for the Latin A", file=YAML,
     expect=[r"field id: expected text matching", r"U\+0410 CYRILLIC CAPITAL LETTER A at position 1",
             r"look-alike"])(_slopes(subject={"id": "\u0410MP01"}))


def _brace_subject(subject: str, trial_id: str, edit=None, *, source=ROOT / "raw", extra=(), subject_changes=None,
                   **changes):
    """One trial (``walk_01``) of another brace subject of the demo, with edits; ``extra``: more trials unchanged."""

    def build(out: Path, src: Sources) -> None:
        base = yaml.safe_load((source / subject / "subject.yaml").read_text(encoding="utf-8"))
        folder = out / subject
        trials = []
        for tid, new_id, fn, meas in [(trial_id, "walk_01", edit, changes)] + [(t, t, None, {}) for t in extra]:
            rel = f"brace/{new_id}.csv.gz"
            table = _head(source / subject / f"brace/{tid}.csv.gz", KEEP_S["brace"])
            _write(folder, rel, fn(table.copy()) if fn else table)
            trial = _trial(base, tid, files={"brace_force": rel}, **meas)
            trial["id"] = new_id
            trials.append(trial)
        _dump(folder, _subject(base, trials, **(subject_changes or {})))

    return build


case("md_id_greek_omicron", "metadata", "brace subject id with a Greek capital omicron (U+039F) for the digit 0",
     file="BR02/subject.yaml", expect=[r"U\+039F GREEK CAPITAL LETTER OMICRON at position 3", r"look-alike"])(
    _brace_subject("BR02", "brace_sa", subject_changes={"id": "BR\u039f2"}))


def _clip(column, quantile):
    def edit(t):
        level = float(np.quantile(t[column], quantile))
        t[column] = np.minimum(t[column].to_numpy(), level)
        return t

    return edit


CLIPPED = [r"is clipped: its maximum \d+\.?\d* N is held flat in \d+ separate peaks", r"clip_min_flat_tops",
           r"sensor's range"]
case("br_clipped_top", "brace_force", "strap_top_N cut at its 99th percentile (sensor range too small)",
     file=BR_FILE, expect=[r"column strap_top_N"] + CLIPPED)(_brace(_clip("strap_top_N", 0.99)))
case("br_clipped_bottom_br03", "brace_force", "BR03 PPC: strap_bottom_N cut at its 95th percentile",
     file="BR03/brace/walk_01.csv.gz", expect=[r"column strap_bottom_N"] + CLIPPED)(
    _brace_subject("BR03", "brace_ppc", _clip("strap_bottom_N", 0.95)))


def _swap_straps(t):
    return t.rename(columns={"strap_top_N": "strap_bottom_N", "strap_bottom_N": "strap_top_N"})[list(t.columns)]


SWAPPED = [r"columns strap_top_N and strap_bottom_N are swapped", r"the bottom strap's fit force", r"cables or columns"]
case("br_straps_swapped", "brace_force", "strap_top_N and strap_bottom_N swapped (BR01 SA)", file=BR_FILE,
     expect=[r"strap_top_N reads 26\.\d+ N"] + SWAPPED)(_brace(_swap_straps))
case("br_straps_swapped_br06", "brace_force", "BR06 Control: straps swapped, the bottom strap fitted tighter",
     file="BR06/brace/walk_01.csv.gz", expect=SWAPPED)(_brace_subject("BR06", "brace_control", _swap_straps))
case("br_migration_tenfold", "metadata", "BR01 SA migration_mm 95 (9.5 mm written in tenths of a mm)",
     file="BR01/subject.yaml", expect=[r"migration_mm: 95 mm", BAND, r"tenths of a mm"])(_brace(migration_mm=95.0))
case("br_migration_cm_vs_control", "metadata", "BR03 SA migration_mm 1.0 (10.0 mm in cm; inside the band), beside "
     "its Control trial", file="BR03/subject.yaml",
     expect=[r"field trials\[walk_01\]\.measurements\.migration_mm: 1 mm is 0\.12\d* times the Control brace's",
             r"in cm, not mm"])(_brace_subject("BR03", "brace_sa", extra=("brace_control",), migration_mm=1.0))
case("br_migration_x10_br07", "metadata", "BR07 Control migration_mm 50 (5.0 mm x10)", file="BR07/subject.yaml",
     expect=[r"migration_mm: 50 mm", BAND])(_brace_subject("BR07", "brace_control", migration_mm=50.0))


# ---- legitimate variants: accepted, numbers unchanged -------------------------------------
def _swap_belts(t):
    names = {c: c.replace("belt1", "beltX").replace("belt2", "belt1").replace("beltX", "belt2") for c in t.columns}
    return t.rename(columns=names)[list(t.columns)]


case("ok_baseline", "variant", "the demo trial unchanged (reference numbers)", exit_code=0)(_slopes())
case("ok_bom", "variant", "controller log with a UTF-8 byte-order mark", exit_code=0)(
    _slopes(ctl_bytes=lambda src: _csv_bytes(src.ctl, bom=True)))
case("ok_crlf", "variant", "treadmill export with CRLF line ends", exit_code=0)(
    _slopes(tm_bytes=lambda src: _csv_bytes(src.tm, newline="\r\n")))
case("ok_swapped_belts", "variant", "belt 1 and belt 2 swapped (the foot on the other belt)", exit_code=0)(
    _slopes(tm=_swap_belts))
case("ok_unix_clock", "variant", "controller clock in Unix time (s since 1970)", exit_code=0)(
    _slopes(lambda t: t.assign(time_s=t["time_s"] + 1_700_000_000.0)))
case("ok_upper_case_c3d", "variant", "C3D-only trial stored as .C3D", exit_code=0)(_mpk(rel="c3d/walk_01.C3D"))
case("ok_c3d_lower", "variant", "the same C3D-only trial as .c3d (reference numbers)", exit_code=0)(_mpk())
case("ok_offset_in_manifest", "variant", "the clock offset written in subject.yaml, in s (4.165)", exit_code=0)(
    _slopes(measurements={"time_offset_s": 4.165}))


def _coarse(step_N):
    return lambda t: _cols(t, ["strap_top_N", "strap_bottom_N"], lambda x: np.round(x / step_N) * step_N)


case("ok_brace_coarse_adc", "variant", "strap forces from a coarse ADC (0.5 N steps): peaks repeat values, not clipped",
     exit_code=0)(_brace(_coarse(0.5)))
case("ok_brace_coarse_adc_br03", "variant", "BR03 PPC strap forces in 2 N steps (its top level repeated in "
     "several peaks)", exit_code=0)(_brace_subject("BR03", "brace_ppc", _coarse(2.0)))
case("ok_brace_with_control", "variant", "BR03 SA beside its Control trial, migrations in mm (10.0 and 8.3)",
     exit_code=0)(_brace_subject("BR03", "brace_sa", extra=("brace_control",)))


# --------------------------------------------------------------------------- driver
def make_cases(out_dir: Path, names=None) -> dict[str, Path]:
    """Write every case (or those in ``names``) under ``out_dir``; return {name: case folder}."""
    return _bad.build_cases(CASES, Sources(), out_dir, names)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", type=Path, help="folder to write the cases into (must not exist)")
    args = parser.parse_args(argv)
    made = make_cases(args.out_dir)
    print(f"{len(made)} cases in {args.out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
