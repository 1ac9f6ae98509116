"""Reader and converter for the Fukuchi et al. (2018) treadmill force files.

The public data set of Fukuchi, Fukuchi & Duarte (2018; PeerJ 6:e4640; data
doi:10.6084/m9.figshare.5722711, CC BY 4.0) gives the forces of its dual-belt treadmill
as tab-separated text, one file per trial (``WBDS04walkT05grf.txt``): ``Time`` counts
samples (1, 2, ...; 300 Hz), and per belt ``i`` the force ``Fxi, Fyi, Fzi`` (N), the centre
of pressure ``COPxi, COPyi, COPzi`` (mm) and the free moment ``Tyi`` (N·mm) in the data
set's frame: X along the belt, Y up, Z medio-lateral.  The files do not say which belt
is under which foot.

:func:`read_fukuchi_grf` parses one file, refusing anything else with one line that names
the file, line, column, what was expected and what was found.  :func:`to_treadmill_table`
converts it to the treadmill export of docs/raw-data.md §3.2: time in s, forces in N and
moments in N·m in the belt frame (x walking +, y lateral to the left, z up), about the
origin of the data set's CoP coordinates (on the belt surface, ``COPy`` = 0), which serves
as the origin of both belts.  :func:`walking_direction` checks, from the forces, which way
along X the subject walks (braking early in stance, propulsion late).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError

__all__ = [
    "BELTS",
    "COLUMNS",
    "FILE_NAME",
    "FukuchiGRF",
    "body_mass_kg",
    "check_walking_direction",
    "read_fukuchi_grf",
    "side_check",
    "to_treadmill_table",
    "treadmill_columns",
    "walking_direction",
]

#: The columns of a Fukuchi force file, in file order.
COLUMNS = ("Time",) + tuple(f"{name}{belt}" for belt in (1, 2)
                            for name in ("Fx", "Fy", "Fz", "COPx", "COPy", "COPz", "Ty"))
BELTS = ("belt1", "belt2")
#: The data set's file names: subject, trial (``WBDS04walkT05grf.txt`` -> WBDS04, T05).
FILE_NAME = re.compile(r"^(?P<subject>WBDS\d+)walk(?P<trial>[OT]\d+)grf\.txt$")
_UNITS = {"Time": "samples", "Fx": "N", "Fy": "N", "Fz": "N", "COPx": "mm", "COPy": "mm", "COPz": "mm",
          "Ty": "N*mm"}
_MM_TO_M = 1e-3
_NMM_TO_NM = 1e-3
#: Stance detection for the direction check: a vertical force above 100 N for at least 0.2 s.  100 N
#: clears the unloaded readings of these files (down to -33 N) and their noise; 0.2 s drops the
#: 0.03-s "stride" of belt 2 in WBDS04walkT05 (signals.contacts).
_STANCE_THRESHOLD_N = 100.0
_MIN_STANCE_S = 0.2
#: Share of the decided stances that must agree on the direction, and the fewest stances to decide on.
_DIRECTION_AGREEMENT = 0.8
_MIN_STANCES = 3


@dataclass(frozen=True)
class FukuchiGRF:
    """The contents of one Fukuchi force file, in the file's own units and frame.

    Attributes
    ----------
    path : pathlib.Path
        The file read.
    sample : ndarray of int, shape (n,)
        The ``Time`` column: consecutive sample numbers (1, 2, ...).
    channels : dict of str to ndarray, shape (n,)
        Every other column by its file name (``Fx1`` N, ``COPx1`` mm, ``Ty1`` N·mm, ...).
    """

    path: Path
    sample: np.ndarray
    channels: dict

    def belt(self, index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Force (n, 3) N, CoP (n, 3) mm and free moment (n,) N·mm of belt ``index`` (1 or 2), file frame."""
        c = self.channels
        force = np.column_stack([c[f"F{a}{index}"] for a in "xyz"])
        cop = np.column_stack([c[f"COP{a}{index}"] for a in "xyz"])
        return force, cop, c[f"Ty{index}"]


def _number(text: str, *, path: Path, line: int, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise GaitDataError(
            f"{path}: line {line}, column {column}: expected a finite number ({_UNITS[column.rstrip('12')]}); "
            f"found {text!r}. The file is damaged or not a Fukuchi 2018 force file; take it again from the "
            "data set (doi:10.6084/m9.figshare.5722711)."
        )
    return value


def read_fukuchi_grf(path) -> FukuchiGRF:
    """Parse one Fukuchi et al. (2018) treadmill force file.

    Parameters
    ----------
    path : str or pathlib.Path
        Tab-separated text: the header ``Time, Fx1, Fy1, Fz1, COPx1, COPy1, COPz1, Ty1, Fx2, ...,
        Ty2`` and one line per sample.

    Returns
    -------
    FukuchiGRF
        Sample numbers and channels as in the file (N, mm, N·mm; X along the belt, Y up).

    Raises
    ------
    GaitDataError
        A missing or empty file; a header other than :data:`COLUMNS`; a line with another
        number of fields; a cell that is not a finite number; ``Time`` values that are not
        consecutive whole sample numbers; fewer than 2 samples.  The message names the file,
        the line and the column, and says what was expected and what was found.

    Notes
    -----
    Fukuchi CA, Fukuchi RK, Duarte M (2018). A public data set of overground and treadmill
    walking kinematics and kinetics in healthy individuals. PeerJ 6:e4640.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise GaitDataError(f"{path}: file not found.") from None
    except UnicodeDecodeError as exc:
        raise GaitDataError(f"{path}: not text ({exc.reason} at byte {exc.start}); expected a tab-separated "
                            "Fukuchi 2018 force file.") from None
    lines = text.splitlines()
    if not lines:
        raise GaitDataError(f"{path}: empty file; expected the tab-separated header {', '.join(COLUMNS)} and one "
                            "line per sample.")
    header = lines[0].rstrip("\r").split("\t")
    if tuple(h.strip() for h in header) != COLUMNS:
        found = [h.strip() for h in header] + [""] * len(COLUMNS)
        k, want, got = next(((k, w, g) for k, (w, g) in enumerate(zip(COLUMNS, found), start=1) if w != g),
                            (len(COLUMNS) + 1, "(the end of the line)", found[len(COLUMNS)]))
        raise GaitDataError(
            f"{path}: line 1, column {k}: expected the header field {want!r} (tab-separated header "
            f"{', '.join(COLUMNS)}); found {got!r} (header {header!r}). Expected a Fukuchi 2018 treadmill force "
            "file (WBDS..walkT..grf.txt)."
        )
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.rstrip("\r").split("\t")
        if len(fields) != len(COLUMNS):
            raise GaitDataError(f"{path}: line {number}: expected {len(COLUMNS)} tab-separated fields; "
                                f"found {len(fields)}. The line is damaged or truncated.")
        rows.append([_number(f, path=path, line=number, column=c) for f, c in zip(fields, COLUMNS)])
        if len(rows) > 1:
            previous, current = rows[-2][0], rows[-1][0]
            if current != previous + 1:
                raise GaitDataError(
                    f"{path}: line {number}, column Time: expected sample {previous + 1:g} (Time counts "
                    f"consecutive samples, one per line); found {fields[0]!r}. Samples are missing or repeated."
                )
        elif rows[0][0] != int(rows[0][0]) or rows[0][0] < 1:
            raise GaitDataError(f"{path}: line {number}, column Time: expected a whole sample number >= 1 "
                                f"(Time counts samples, not seconds); found {fields[0]!r}.")
    if len(rows) < 2:
        raise GaitDataError(f"{path}: {len(rows)} sample line(s); expected a recording (9000 samples in the data set).")
    table = np.asarray(rows, dtype=float)
    return FukuchiGRF(path=path, sample=table[:, 0].astype(np.int64),
                      channels={name: table[:, k] for k, name in enumerate(COLUMNS[1:], start=1)})


def _rotation(walking_sign: int) -> np.ndarray:
    """Rows: the belt axes (x walking, y left, z up) in the file frame (X along, Y up, Z = X x Y)."""
    if walking_sign not in (1, -1):
        raise TypeError(f"walking_sign must be +1 or -1, not {walking_sign!r}")
    s = float(walking_sign)
    return np.array([[s, 0.0, 0.0], [0.0, 0.0, -s], [0.0, 1.0, 0.0]])


def treadmill_columns() -> list[str]:
    """The columns of the treadmill export (docs/raw-data.md §3.2) :func:`to_treadmill_table` writes."""
    return ["time_s"] + [f"{belt}_{q}{a}_{u}" for belt in BELTS for q, u in (("F", "N"), ("M", "Nm")) for a in "xyz"]


def to_treadmill_table(grf: FukuchiGRF, *, rate_hz: float = 300.0, walking_sign: int = 1):
    """Convert a Fukuchi force file to the treadmill export of docs/raw-data.md §3.2.

    Parameters
    ----------
    grf : FukuchiGRF
        From :func:`read_fukuchi_grf`.
    rate_hz : float, optional
        Sampling rate, Hz: sample ``k`` is at ``(k - 1) / rate_hz`` s (300 Hz in the data set).
    walking_sign : {1, -1}, optional
        +1 when the subject walks towards the file's +X (see :func:`walking_direction`).

    Returns
    -------
    pandas.DataFrame
        Columns :func:`treadmill_columns`: ``time_s`` (s); per belt the force on the foot (N) and
        the moment (N·m) in the belt frame: x = ``walking_sign`` · X, y = z × x (to the left of
        walking), z = Y (up).  The moment is about the origin of the file's CoP coordinates,
        M = r_CoP × F + (0, 0, Ty), with r_CoP = (COPx, COPy, COPz) in m and Ty in N·m.

    Notes
    -----
    The file frame is taken to be right-handed (Z = X × Y, to the right of a subject walking
    towards +X), as in the ISB recommendation; the vertical free moment keeps its sign (Y and
    z are the same axis).  Forces are not filtered and offsets are left for the treadmill
    reader to remove.
    """
    import pandas as pd

    if not rate_hz > 0:
        raise ValueError(f"rate_hz must be positive, got {rate_hz}")
    rotation = _rotation(walking_sign)
    out = {"time_s": (grf.sample - 1) / float(rate_hz)}
    for index, belt in enumerate(BELTS, start=1):
        force_f, cop_mm, free_nmm = grf.belt(index)
        force = force_f @ rotation.T
        r = (cop_mm * _MM_TO_M) @ rotation.T
        moment = np.cross(r, force)
        moment[:, 2] += free_nmm * _NMM_TO_NM
        for k, axis in enumerate("xyz"):
            out[f"{belt}_F{axis}_N"] = force[:, k]
        for k, axis in enumerate("xyz"):
            out[f"{belt}_M{axis}_Nm"] = moment[:, k]
    return pd.DataFrame(out, columns=treadmill_columns())


def walking_direction(grf: FukuchiGRF, *, rate_hz: float = 300.0) -> dict:
    """Which way along the file's X the subject walks, from the fore-aft force of each stance.

    In walking the ground brakes the foot early in stance and propels it late (the fore-aft
    GRF is negative, then positive, along the walking direction).  Each stance (vertical force
    ``Fy`` above 100 N for at least 0.2 s, not cut by the ends of the file) is split at half its
    duration; a stance whose ``Fx`` impulse is negative in the first half and positive in the
    second votes for +X, the opposite for -X.

    Parameters
    ----------
    grf : FukuchiGRF
        From :func:`read_fukuchi_grf`.
    rate_hz : float, optional
        Sampling rate, Hz.

    Returns
    -------
    dict
        ``sign`` (+1: towards +X, -1: towards -X, 0: undecided), ``towards_plus_x``,
        ``towards_minus_x`` and ``stances`` (counts over both belts), and per belt the same
        counts under ``belt1`` / ``belt2``.  Decided when at least 3 stances vote and 80 % of
        them agree.

    Notes
    -----
    Winter DA (2009). Biomechanics and Motor Control of Human Movement, 4th ed., ch. 4 (the
    anterior-posterior ground reaction force in walking).
    """
    from gaitstats.signals.contacts import detect_contacts

    result = {}
    plus = minus = total = 0
    for index, belt in enumerate(BELTS, start=1):
        fx, fy = grf.channels[f"Fx{index}"], grf.channels[f"Fy{index}"]
        contacts = detect_contacts(fy, sampling_rate_hz=rate_hz, threshold_N=_STANCE_THRESHOLD_N,
                                   min_contact_s=_MIN_STANCE_S, min_swing_s=0.1)
        p = m = n = 0
        for c in contacts:
            if c.starts_at_edge or c.ends_at_edge:
                continue
            n += 1
            middle = (c.on_index + c.off_index) // 2
            early, late = float(np.sum(fx[c.on_index:middle])), float(np.sum(fx[middle:c.off_index]))
            p += early < 0 < late
            m += late < 0 < early
        result[belt] = {"towards_plus_x": p, "towards_minus_x": m, "stances": n}
        plus, minus, total = plus + p, minus + m, total + n
    votes = plus + minus
    sign = 0
    if votes >= _MIN_STANCES and max(plus, minus) >= _DIRECTION_AGREEMENT * votes:
        sign = 1 if plus > minus else -1
    result.update(sign=sign, towards_plus_x=plus, towards_minus_x=minus, stances=total)
    return result


def check_walking_direction(grf: FukuchiGRF, *, rate_hz: float = 300.0, walking_sign: int = 1) -> dict:
    """Refuse a file whose fore-aft forces contradict the declared walking direction.

    Returns
    -------
    dict
        :func:`walking_direction`'s result.

    Raises
    ------
    GaitDataError
        When the stances say the subject walks the other way along X, or cannot tell.
    """
    found = walking_direction(grf, rate_hz=rate_hz)
    declared = "+X" if walking_sign == 1 else "-X"
    counts = (f"{found['towards_plus_x']} of {found['stances']} stances brake then propel towards +X, "
              f"{found['towards_minus_x']} towards -X")
    if found["sign"] == 0:
        raise GaitDataError(
            f"{grf.path}: columns Fx1, Fx2: cannot tell the walking direction ({counts}); expected at least "
            f"{_MIN_STANCES} stances, {_DIRECTION_AGREEMENT:.0%} of them braking early and propelling late along "
            "one direction. Is this a walking trial?"
        )
    if found["sign"] != walking_sign:
        other = "-x" if walking_sign == 1 else "+x"
        raise GaitDataError(
            f"{grf.path}: columns Fx1, Fx2: the subject walks towards {'-X' if walking_sign == 1 else '+X'}, "
            f"not {declared} as declared ({counts}). Pass --walking-axis={other} if the file's X points "
            "backwards."
        )
    return found


def side_check(grf: FukuchiGRF, *, left_belt: int, walking_sign: int = 1) -> str | None:
    """A warning when the declared left belt lies on the right in the file's (right-handed) frame.

    With Z = X × Y, the belt with the smaller median loaded ``COPz`` lies to the left of a subject
    walking towards +X (to the right when walking towards -X).  The files do not say that their
    frame is right-handed, so a disagreement is a warning, not an error.

    Returns
    -------
    str or None
        The message, or None when the declaration agrees (or the belts cannot be told apart).
    """
    medians = []
    for index in (1, 2):
        loaded = grf.channels[f"Fy{index}"] > _STANCE_THRESHOLD_N
        medians.append(float(np.median(grf.channels[f"COPz{index}"][loaded])) if loaded.any() else math.nan)
    if not all(math.isfinite(m) for m in medians) or medians[0] == medians[1]:
        return None
    lower = 1 if medians[0] < medians[1] else 2
    left = lower if walking_sign == 1 else 3 - lower
    if left == left_belt:
        return None
    return (f"{grf.path}: belt {left_belt} is declared left, but its loaded COPz (median {medians[left_belt - 1]:.0f} "
            f"mm, belt {3 - left_belt}: {medians[2 - left_belt]:.0f} mm) puts it on the right if the file's frame is "
            "right-handed (Z = X x Y); check --left-belt. The moments' lateral components assume a right-handed frame.")


def body_mass_kg(treadmill_grfs) -> float:
    """Body mass from treadmill trials: the mean total vertical force over each whole trial / g, averaged.

    Parameters
    ----------
    treadmill_grfs : sequence of gaitstats.io.treadmill.TreadmillGRF
        The trials, read with their offsets removed (:func:`gaitstats.io.treadmill.read_treadmill_csv`).

    Returns
    -------
    float
        Body mass, kg.

    Notes
    -----
    Over whole strides the mean vertical GRF equals body weight
    (:func:`gaitstats.signals.events.estimate_body_weight_N`); g is
    :data:`gaitstats.conventions.STANDARD_GRAVITY_M_S2`.
    """
    from gaitstats.conventions import STANDARD_GRAVITY_M_S2
    from gaitstats.signals.events import estimate_body_weight_N

    grfs = list(treadmill_grfs)
    if not grfs:
        raise GaitDataError("body_mass_kg: no treadmill trials to estimate the body mass from.")
    weights = [estimate_body_weight_N(g.time_s, [b.vertical_N for b in g.belts]) for g in grfs]
    return float(np.mean(weights)) / STANDARD_GRAVITY_M_S2
