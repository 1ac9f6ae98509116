"""Force plates of gaitstats.io.c3d, computed from the analog channels, equal ezc3d 1.7.2's.

``read_c3d`` no longer asks ezc3d for ``extract_forceplat_data=True`` (its Python wrapper
builds every sample in Python); :func:`gaitstats.io.c3d._plates_in_file_units` computes
force and moment, vectorised, with the semantics of ezc3d's ``ForcePlatform``.  These tests
compare the two on every readable file of ``shared/data/c3d`` with plates, on the demo
files ``raw/*/c3d/*.c3d``, and on copies of the tiny simulated trial rewritten with plate
types 1-4, and check the one-line messages for plates that cannot be computed.

ezc3d's own extraction is run in-process: on these files it raises cleanly or succeeds
(``read_c3d`` ran it in-process on the same files before), and it is never run on the
inconsistent copies (e.g. a 3 x 3 CAL_MATRIX, which ezc3d would read out of bounds).
"""

from __future__ import annotations

import functools
import warnings
from pathlib import Path

import ezc3d
import numpy as np
import pytest
from numpy.testing import assert_allclose

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.c3d import _plates_in_file_units, check_c3d_file, read_c3d

ROOT = Path(__file__).resolve().parents[1]
SHARED_C3D = ROOT / ".." / "shared" / "data" / "c3d"
# shared/data/c3d/README.md: every file but Eb015si.c3d (SGI/MIPS, unreadable by ezc3d 1.7.2) has plates.
SHARED_WITH_PLATES = ["treadmill_events.c3d", "test_small.c3d", "pyCGM2_lower_limb_CGM24_Walking01.c3d",
                      "vicon_zerowire.c3d", "gait-pig.c3d", "Eb015pi.c3d", "Eb015vr.c3d", "TYPE-2.C3D",
                      "TYPE-4.C3D"]
DEMO_C3D = sorted((ROOT / "raw").glob("*/c3d/*.c3d"))
TINY_C3D = ROOT / "tests" / "data" / "raw" / "AMP01" / "c3d" / "cont_01.c3d"
MOMENT_TO_NM = {"Nmm": 1e-3, "Nm": 1.0}  # ForcePlate.moment_unit of these files -> N*m

# Our sums are those of ezc3d, term by term and in the same order, so today the results are
# bit-identical; 1e-12 (relative, and of the largest value) only allows last-bit rounding.
RTOL = 1e-12


def _shared(name):
    path = SHARED_C3D / name
    if not path.is_file():
        pytest.skip(f"{path} not found: the shared C3D files are not part of the repository")
    return path


def _demo_params():
    if not DEMO_C3D:
        return [pytest.param(None, id="no-demo-files")]
    return [pytest.param(p, id=f"{p.parent.parent.name}/{p.name}") for p in DEMO_C3D]


def _demo(path):
    if path is None:
        pytest.skip(f"no demo C3D files under {ROOT / 'raw'}/*/c3d/")
    return path


@functools.lru_cache(maxsize=None)
def _ezc3d_platforms(path):
    """ezc3d 1.7.2's own plates of a pre-checked file (the check read_c3d makes first)."""
    check_c3d_file(path)
    return ezc3d.c3d(str(path), extract_forceplat_data=True)["data"]["platform"]


def _ours(path):
    c3d = ezc3d.c3d(str(path))
    return _plates_in_file_units(path, c3d["parameters"], np.asarray(c3d["data"]["analogs"][0], dtype=float))


def _assert_equal_to_ezc3d(ours, reference):
    assert len(ours) == len(reference)
    for number, (plate, pf) in enumerate(zip(ours, reference), start=1):
        for name, value in (("force", plate.force), ("moment", plate.moment)):
            expected = pf[name].T
            assert_allclose(value, expected, rtol=RTOL, atol=RTOL * np.max(np.abs(expected)),
                            err_msg=f"plate {number} {name}")
        assert_allclose(plate.corners, pf["corners"].T, rtol=0, atol=0, err_msg=f"plate {number} corners")
        assert_allclose(plate.origin, pf["origin"], rtol=0, atol=0, err_msg=f"plate {number} origin")


def _assert_read_c3d_gives_ezc3d_plates_in_si(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)  # gait-pig.c3d: moment units of ANALOG:UNITS
        plates = read_c3d(path).force_plates
    reference = _ezc3d_platforms(path)
    assert len(plates) == len(reference)
    for plate, pf in zip(plates, reference):
        sign = -1.0 if plate.sign_flipped else 1.0  # force on the foot (module notes)
        force, moment = sign * pf["force"].T, sign * pf["moment"].T * MOMENT_TO_NM[plate.moment_unit]
        assert_allclose(plate.force_N, force, rtol=RTOL, atol=RTOL * np.max(np.abs(force)))  # FORCE_PLATFORM:UNITS N
        assert_allclose(plate.moment_Nm, moment, rtol=RTOL, atol=RTOL * np.max(np.abs(moment)))


# --------------------------------------------------------------------------- real and demo files
@pytest.mark.parametrize("name", SHARED_WITH_PLATES)
def test_plate_force_and_moment_equal_ezc3d_on_shared_file(name):
    path = _shared(name)
    _assert_equal_to_ezc3d(_ours(path), _ezc3d_platforms(path))


@pytest.mark.parametrize("name", SHARED_WITH_PLATES)
def test_read_c3d_plates_are_ezc3d_plates_in_si_on_shared_file(name):
    _assert_read_c3d_gives_ezc3d_plates_in_si(_shared(name))


@pytest.mark.parametrize("path", _demo_params())
def test_plate_force_and_moment_equal_ezc3d_on_demo_file(path):
    path = _demo(path)
    _assert_equal_to_ezc3d(_ours(path), _ezc3d_platforms(path))


@pytest.mark.parametrize("path", _demo_params())
def test_read_c3d_plates_are_ezc3d_plates_in_si_on_demo_file(path):
    _assert_read_c3d_gives_ezc3d_plates_in_si(_demo(path))


def test_read_c3d_does_not_ask_ezc3d_for_its_plate_extraction(monkeypatch):
    calls = []
    original = ezc3d.c3d.__init__

    def spy(self, *args, **kwargs):
        calls.append(kwargs)
        original(self, *args, **kwargs)

    monkeypatch.setattr(ezc3d.c3d, "__init__", spy)
    trial = read_c3d(TINY_C3D)
    assert len(trial.force_plates) == 2
    assert calls and not any(kw.get("extract_forceplat_data") for kw in calls)


# --------------------------------------------------------------------------- plate types 1-4 (rewritten copies)
def _parameter(kind, value):
    return {"type": kind, "value": np.asarray(value), "description": "", "is_locked": False}


def _rewritten(tmp_path, name, *, seed=0, n_frames=200, **force_platform):
    """The tiny simulated trial, cut to ``n_frames`` frames, with random analogs (seeded) and
    FORCE_PLATFORM parameters replaced: ``NAME=(ezc3d type, value)``."""
    rng = np.random.default_rng(seed)
    c3d = ezc3d.c3d(str(TINY_C3D))
    ratio = c3d["data"]["analogs"].shape[2] // c3d["data"]["points"].shape[2]
    c3d["data"]["points"] = c3d["data"]["points"][:, :, :n_frames].copy()
    del c3d["data"]["meta_points"]  # residuals and camera masks are rebuilt for the new length
    # Random loads in N and N*mm scale, so that every channel and CAL_MATRIX entry matters.
    c3d["data"]["analogs"] = rng.normal(0.0, 300.0, (1, c3d["data"]["analogs"].shape[1], n_frames * ratio))
    for key, (kind, value) in force_platform.items():
        c3d["parameters"]["FORCE_PLATFORM"][key] = _parameter(kind, value)
    path = tmp_path / f"{name}.c3d"
    c3d.write(str(path))
    return path


INT, FLOAT = ezc3d.ezc3d.INT, ezc3d.ezc3d.FLOAT
_CAL = np.random.default_rng(1).normal(0.0, 1.0, (6, 6, 2)) + 3.0 * np.eye(6)[:, :, None]  # not symmetric
TYPE_CASES = {
    # Type 1 (Fx, Fy, Fz, CoPx, CoPy, Tz): ORIGIN x, y are set to 0 and z > 0 negated.
    "type1": dict(USED=(INT, [2]), TYPE=(INT, [1, 1]), CAL_MATRIX=(FLOAT, _CAL),
                  ORIGIN=(FLOAT, [[30.0, -20.0], [15.0, 10.0], [40.0, -40.0]])),
    # Type 2 with a CAL_MATRIX that must be ignored, interleaved channels (as gait-pig.c3d).
    "type2": dict(USED=(INT, [2]), TYPE=(INT, [2, 2]), CAL_MATRIX=(FLOAT, _CAL),
                  CHANNEL=(INT, [[1, 7], [3, 9], [5, 11], [2, 8], [4, 10], [6, 12]])),
    # Type 3 (Kistler, 8 channels), shuffled; ORIGIN (a, b, az0) with z > 0 is negated.
    "type3": dict(USED=(INT, [1]), TYPE=(INT, [3]), CAL_MATRIX=(FLOAT, _CAL[:, :, :1]),
                  CHANNEL=(INT, [[3], [1], [2], [5], [4], [7], [6], [8]]), ORIGIN=(FLOAT, [[120.0], [200.0], [40.0]])),
    # Type 4, a full non-symmetric CAL_MATRIX per plate (orientation matters), shuffled channels.
    "type4": dict(USED=(INT, [2]), TYPE=(INT, [4, 4]), CAL_MATRIX=(FLOAT, _CAL),
                  CHANNEL=(INT, [[6, 7], [5, 8], [4, 9], [3, 10], [2, 11], [1, 12]])),
    "types2and4": dict(USED=(INT, [2]), TYPE=(INT, [2, 4]), CAL_MATRIX=(FLOAT, _CAL)),
}


@pytest.mark.parametrize("case", TYPE_CASES)
def test_plate_force_and_moment_equal_ezc3d_for_plate_type(tmp_path, case):
    path = _rewritten(tmp_path, case, **TYPE_CASES[case])
    reference = _ezc3d_platforms(path)
    assert [int(p) for p in ezc3d.c3d(str(path))["parameters"]["FORCE_PLATFORM"]["TYPE"]["value"]] == \
        [int(t) for t in TYPE_CASES[case]["TYPE"][1]]
    _assert_equal_to_ezc3d(_ours(path), reference)


# --------------------------------------------------------------------------- known answers (no file)
_TREADMILL_CORNERS_MM = np.array([[0.0, 850.0, 0.0], [500.0, 850.0, 0.0], [500.0, -850.0, 0.0], [0.0, -850.0, 0.0]])


def _params(**force_platform):
    """FORCE_PLATFORM parameters as ezc3d gives them: one type-2 plate of the shared treadmill
    (corners x 0..500 mm, y -850..850 mm: plate x, z are lab -x, -z), ORIGIN (250, 0, 0.001) mm
    on channels 1-6; a keyword set to None removes that parameter."""
    values = {"USED": [1], "TYPE": [2], "CHANNEL": [[1], [2], [3], [4], [5], [6]],
              "CORNERS": _TREADMILL_CORNERS_MM.T[:, :, None], "ORIGIN": [[250.0], [0.0], [0.001]]}
    values.update(force_platform)
    return {"FORCE_PLATFORM": {k: {"value": np.asarray(v)} for k, v in values.items() if v is not None}}


def _constant_channels(values, n_samples=4, n_channels=13):
    analog = np.zeros((n_channels, n_samples))
    analog[: len(values)] = np.asarray(values, dtype=float)[:, None]
    return analog


def test_type2_force_and_moment_known_answer():
    (plate,) = _plates_in_file_units(Path("x.c3d"), _params(), _constant_channels([1, 2, 3, 4, 5, 6]))
    # ORIGIN z > 0 is negated: o = (-250, 0, -0.001); moment = m + f x o = (3.998, -744.999, 506)
    # in the plate frame; lab = diag(-1, 1, -1) @ plate, up to the rounding of ezc3d's unit axes
    # (each scaled by 1 / norm: a few 1e-16).
    assert_allclose(plate.origin, [-250.0, 0.0, -0.001], rtol=0, atol=0)
    assert_allclose(plate.force, np.tile([-1.0, 2.0, -3.0], (4, 1)), rtol=1e-15)
    assert_allclose(plate.moment, np.tile([-3.998, -744.999, -506.0], (4, 1)), rtol=1e-12)


def test_type4_cal_matrix_entry_i_j_weights_channel_j_in_output_i():
    cal = np.zeros((6, 6, 1))
    cal[0, 1, 0] = 2.0  # plate Fx = 2 x channel 2; everything else 0
    params = _params(TYPE=[4], CAL_MATRIX=cal, ORIGIN=[[0.0], [0.0], [0.0]])
    (plate,) = _plates_in_file_units(Path("x.c3d"), params, _constant_channels([1, 2, 3, 4, 5, 6]))
    assert_allclose(plate.force[0], [-4.0, 0.0, 0.0], rtol=1e-15, atol=0)  # lab x = -plate x
    assert_allclose(plate.moment[0], [0.0, 0.0, 0.0], rtol=0, atol=0)


def test_type4_with_empty_cal_matrix_is_type2_as_in_ezc3d():
    analog = np.random.default_rng(3).normal(0.0, 300.0, (13, 50))
    (type2,) = _plates_in_file_units(Path("x.c3d"), _params(), analog)
    (type4,) = _plates_in_file_units(Path("x.c3d"), _params(TYPE=[4], CAL_MATRIX=np.zeros((0, 0, 1))), analog)
    assert_allclose(type4.force, type2.force, rtol=0, atol=0)  # ezc3d: identity (Motion Analysis files)
    assert_allclose(type4.moment, type2.moment, rtol=0, atol=0)


@pytest.mark.parametrize("used", [[0], [], None], ids=["0", "empty", "missing"])
def test_no_used_plate_gives_no_plate(used):
    assert _plates_in_file_units(Path("x.c3d"), _params(USED=used), _constant_channels([])) == ()


# --------------------------------------------------------------------------- plates that cannot be computed
BAD_PLATES = {
    "type 5": (dict(TYPE=[5]),
               r"x\.c3d: plate 1: FORCE_PLATFORM:TYPE is 5; expected 1, 2, 3 or 4 \(the plate types ezc3d 1\.7\.2 "
               r"computes\)\."),
    "type stored as float": (dict(TYPE=[2.0]),
                             r"x\.c3d: plate 1: FORCE_PLATFORM:TYPE holds floats; expected one plate type per used "
                             r"plate, stored as integers"),
    "TYPE shorter than USED": (dict(USED=[2], CORNERS=np.repeat(_TREADMILL_CORNERS_MM.T[:, :, None], 2, axis=2)),
                               r"x\.c3d: plate 2: FORCE_PLATFORM:TYPE has 1 values; expected one per used plate "
                               r"\(at least 2\)\."),
    "CORNERS missing": (dict(CORNERS=None),
                        r"x\.c3d: plate 1: FORCE_PLATFORM:CORNERS is missing; expected 12 values per plate "
                        r"\(x, y, z of its 4 corners\)\."),
    "CORNERS for one plate of two": (dict(USED=[2], TYPE=[2, 2]),
                                     r"x\.c3d: plate 2: FORCE_PLATFORM:CORNERS has 12 values; expected 12 per plate "
                                     r"\(x, y, z of its 4 corners\), at least 24\."),
    "CORNERS on a line": (dict(CORNERS=np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]]).T[:, :, None]),
                          r"x\.c3d: plate 1: FORCE_PLATFORM:CORNERS span no plane .*expected the four corners of "
                          r"the plate surface"),
    "ORIGIN missing": (dict(ORIGIN=None),
                       r"x\.c3d: plate 1: FORCE_PLATFORM:ORIGIN is missing; expected 3 values per plate"),
    "CAL_MATRIX missing for type 4": (dict(TYPE=[4]),
                                      r"x\.c3d: plate 1: FORCE_PLATFORM:CAL_MATRIX is missing; expected a 6 x 6 "
                                      r"matrix per plate \(dimensions \[6, 6, n\] with n >= 1\) for a type-4 plate"),
    "CAL_MATRIX missing for type 3 (ezc3d requires it)": (
        dict(TYPE=[3], CHANNEL=[[1], [2], [3], [4], [5], [6], [7], [8]]),
        r"x\.c3d: plate 1: FORCE_PLATFORM:CAL_MATRIX is missing; expected .* for a type-3 plate"),
    "CAL_MATRIX 3 x 3": (dict(TYPE=[4], CAL_MATRIX=np.eye(3)[:, :, None]),
                         r"x\.c3d: plate 1: FORCE_PLATFORM:CAL_MATRIX has dimensions \[3, 3, 1\]; expected a 6 x 6 "
                         r"matrix per plate \(dimensions \[6, 6, n\] with n >= 1\) for a type-4 plate\."),
    "CAL_MATRIX for one plate of two": (
        dict(USED=[2], TYPE=[4, 4], CAL_MATRIX=np.eye(6)[:, :, None],
             CORNERS=np.repeat(_TREADMILL_CORNERS_MM.T[:, :, None], 2, axis=2),
             ORIGIN=[[250.0, 250.0], [0.0, 0.0], [0.0, 0.0]],
             CHANNEL=[[1, 7], [2, 8], [3, 9], [4, 10], [5, 11], [6, 12]]),
        r"x\.c3d: plate 2: FORCE_PLATFORM:CAL_MATRIX has dimensions \[6, 6, 1\]; expected a 6 x 6 matrix per "
        r"plate \(dimensions \[6, 6, n\] with n >= 2\)"),
    "CHANNEL past the analog channels": (dict(CHANNEL=[[1], [2], [14], [4], [5], [6]]),
                                         r"x\.c3d: plate 1: FORCE_PLATFORM:CHANNEL names analog channel 14 \(its "
                                         r"channel 3 of 6\), but the file has 13 analog channels; expected channel "
                                         r"numbers 1-13\."),
    "CHANNEL 0": (dict(CHANNEL=[[0], [2], [3], [4], [5], [6]]),
                  r"FORCE_PLATFORM:CHANNEL names analog channel 0 \(its channel 1 of 6\)"),
    "CHANNEL with 6 rows for type 3": (dict(TYPE=[3], CAL_MATRIX=np.eye(6)[:, :, None]),
                                       r"x\.c3d: plate 1: FORCE_PLATFORM:CHANNEL has dimensions \[6, 1\]; expected "
                                       r"dimensions \[8, n\] with n >= 1 \(the 8 analog channels of each type-3 "
                                       r"plate\)\."),
    "CHANNEL as a vector": (dict(CHANNEL=[1, 2, 3, 4, 5, 6]),
                            r"FORCE_PLATFORM:CHANNEL has dimensions \[6\]; expected dimensions \[6, n\]"),
}


@pytest.mark.parametrize("case", BAD_PLATES)
def test_plate_that_cannot_be_computed_gives_one_line_error(case):
    edit, message = BAD_PLATES[case]
    with pytest.raises(GaitDataError, match=message) as info:
        _plates_in_file_units(Path("x.c3d"), _params(**edit), _constant_channels([1, 2, 3, 4, 5, 6, 7, 8]))
    assert "\n" not in str(info.value)


def test_unsupported_plate_type_is_read_without_plates_and_a_warning_as_before(tmp_path):
    path = _rewritten(tmp_path, "walk", TYPE=(INT, [5, 5]))
    with pytest.raises(RuntimeError, match="Type 5 is not supported"):  # ezc3d 1.7.2's own extraction
        _ezc3d_platforms(path)
    with pytest.warns(GaitDataWarning, match=r"walk\.c3d: plate 1: FORCE_PLATFORM:TYPE is 5; expected 1, 2, 3 or 4 "
                                             r".* the trial is read without them\.") as record:
        trial = read_c3d(path)
    assert trial.force_plates == () and trial.markers and trial.analogs
    assert all("\n" not in str(w.message) for w in record)


def test_wrong_size_cal_matrix_is_read_without_plates_and_a_warning(tmp_path):
    # ezc3d 1.7.2 would read this CAL_MATRIX out of bounds: never give it this file to extract.
    path = _rewritten(tmp_path, "cal", TYPE=(INT, [4, 4]), CAL_MATRIX=(FLOAT, np.ones((3, 3, 2))))
    with pytest.warns(GaitDataWarning, match=r"cal\.c3d: plate 1: FORCE_PLATFORM:CAL_MATRIX has dimensions "
                                             r"\[3, 3, 2\]; expected a 6 x 6 matrix per plate"):
        trial = read_c3d(path)
    assert trial.force_plates == ()
