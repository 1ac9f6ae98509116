"""Tests for gaitstats.io.c3d on the ten real C3D files in shared/data/c3d (see its README)."""

from __future__ import annotations

import subprocess
import sys
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gaitstats.signals.contacts import detect_contacts
from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.c3d import check_c3d_file, read_c3d, remove_plate_offset

C3D_DIR = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "c3d"
pytestmark = pytest.mark.skipif(not C3D_DIR.is_dir(), reason=f"shared C3D files not found at {C3D_DIR}")

# From shared/data/c3d/README.md: point Hz, analog Hz, frames, first frame, plate types,
# peak resultant force per plate (N), events by context:label.
EXPECTED = {
    "treadmill_events.c3d": (100, 1000, 1206, 45, [2, 2], [609, 600],
                             {"Left:Foot Strike": 11, "Left:Foot Off": 11, "Right:Foot Strike": 11, "Right:Foot Off": 10}),
    "test_small.c3d": (100, 1000, 337, 249, [2, 2, 2, 2], [673, 663, 36, 644],
                       {"Left:Foot Strike": 3, "Left:Foot Off": 3, "Right:Foot Strike": 3, "Right:Foot Off": 4}),
    "pyCGM2_lower_limb_CGM24_Walking01.c3d": (100, 1000, 493, 63, [2], [1065],
                                              {"Left:Foot Strike": 4, "Left:Foot Off": 4, "Right:Foot Strike": 5,
                                               "Right:Foot Off": 4, "General:Left-FP": 1}),
    "vicon_zerowire.c3d": (100, 4000, 306, 306, [2], [553],
                           {"Left:Foot Strike": 3, "Left:Foot Off": 2, "Right:Foot Strike": 2, "Right:Foot Off": 3}),
    "gait-pig.c3d": (50, 800, 142, 1, [2, 2], [720, 685],
                     {"Left:Foot Strike": 3, "Left:Foot Off": 2, "Right:Foot Strike": 2, "Right:Foot Off": 2}),
    "Eb015pi.c3d": (50, 200, 450, 1, [2, 2], [840, 837], {"Header:RIC": 1, "Header:RHS": 1, "Header:RTO": 1}),
    "Eb015vr.c3d": (50, 200, 450, 1, [2, 2], [840, 837], {"Header:RIC": 1, "Header:RHS": 1, "Header:RTO": 1}),
    "TYPE-2.C3D": (60, 1200, 199, 1, [2], [407], {}),
    "TYPE-4.C3D": (60, 1200, 199, 1, [4], [401], {}),
}
# Trial time span from the README (s): first and last point frame.
SPAN = {"treadmill_events.c3d": (0.44, 12.49), "test_small.c3d": (2.48, 5.84),
        "pyCGM2_lower_limb_CGM24_Walking01.c3d": (0.62, 5.54), "vicon_zerowire.c3d": (3.05, 6.10),
        "gait-pig.c3d": (0.0, 2.82), "Eb015pi.c3d": (0.0, 8.98), "TYPE-2.C3D": (0.0, 3.30)}


@pytest.fixture(scope="module")
def trials():
    """Every readable file, read once (gait-pig warns about its moment units)."""
    out = {}
    for name in EXPECTED:
        if name == "gait-pig.c3d":
            with pytest.warns(GaitDataWarning, match="says Nm for the moment channels"):
                out[name] = read_c3d(C3D_DIR / name)
        else:
            out[name] = read_c3d(C3D_DIR / name)
    return out


@pytest.mark.parametrize("name", EXPECTED)
def test_rates_frames_and_first_frame_match_readme(trials, name):
    point_hz, analog_hz, frames, first, *_ = EXPECTED[name]
    t = trials[name]
    assert (t.point_rate_hz, t.analog_rate_hz, t.n_frames, t.first_frame) == (point_hz, analog_hz, frames, first)


@pytest.mark.parametrize("name", EXPECTED)
def test_plate_types_match_readme(trials, name):
    assert [p.type for p in trials[name].force_plates] == EXPECTED[name][4]


@pytest.mark.parametrize("name", EXPECTED)
def test_peak_resultant_force_per_plate_matches_readme(trials, name):
    peaks = [np.nanmax(np.linalg.norm(p.force_N, axis=1)) for p in trials[name].force_plates]
    assert_allclose(peaks, EXPECTED[name][5], atol=1.0)  # README rounds to whole newtons


@pytest.mark.parametrize("name", EXPECTED)
def test_event_counts_by_context_and_label_match_readme(trials, name):
    counts = Counter(f"{c}:{lab}" for c, lab, _ in trials[name].events)
    assert counts == EXPECTED[name][6]


@pytest.mark.parametrize("name", EXPECTED)
def test_events_are_sorted_by_time(trials, name):
    times = [t for *_, t in trials[name].events]
    assert times == sorted(times)


@pytest.mark.parametrize("name", SPAN)
def test_point_time_span_counts_from_capture_start(trials, name):
    t = trials[name].point_time_s
    assert_allclose([t[0], t[-1]], SPAN[name], atol=1e-9)  # (first_frame - 1 + i) / rate, exact


@pytest.mark.parametrize("name", EXPECTED)
def test_cop_lies_inside_plate_corners_under_load(trials, name):
    for plate in trials[name].force_plates:
        loaded = np.linalg.norm(plate.force_N, axis=1) > 200.0
        if not loaded.any():
            continue
        lo, hi = plate.corners_m.min(axis=0), plate.corners_m.max(axis=0)
        cop = plate.cop_m[loaded]
        horizontal = [a for a in range(3) if a != plate.vertical_axis]
        assert np.all(cop[:, horizontal] >= lo[horizontal] - 0.005), f"plate {plate.number}"  # README: ±5 mm
        assert np.all(cop[:, horizontal] <= hi[horizontal] + 0.005), f"plate {plate.number}"


def test_cop_matches_ezc3d_center_of_pressure(trials):
    import ezc3d

    c3d = ezc3d.c3d(str(C3D_DIR / "treadmill_events.c3d"), extract_forceplat_data=True)
    for plate, pf in zip(trials["treadmill_events.c3d"].force_plates, c3d["data"]["platform"]):
        ok = np.isfinite(plate.cop_m[:, 0])
        # Same formula in m instead of mm; float rounding only.
        assert_allclose(plate.cop_m[ok], pf["center_of_pressure"].T[ok] / 1000.0, atol=1e-9)


@pytest.mark.parametrize("name", EXPECTED)
def test_vertical_axis_is_lab_z_pointing_up(trials, name):
    for plate in trials[name].force_plates:
        assert (plate.vertical_axis, plate.up_sign) == (2, 1)


def test_vertical_force_is_positive_upwards_under_load(trials):
    for plate in trials["test_small.c3d"].force_plates:
        if plate.loaded:
            v = plate.vertical_force_N
            assert np.nanmax(v) > 600 and np.nanmin(v) > -30


def test_never_stepped_plate_is_flagged_unloaded(trials):
    assert [p.loaded for p in trials["test_small.c3d"].force_plates] == [True, True, False, True]


def test_events_share_the_point_clock(trials):
    t = trials["test_small.c3d"]
    index = int(np.argmin(np.abs(t.point_time_s - 2.50)))
    assert index == round(2.50 * t.point_rate_hz) - (t.first_frame - 1) == 2


def test_nexus_events_sit_where_plate_crosses_20_N(trials):
    t = trials["pyCGM2_lower_limb_CGM24_Walking01.c3d"]
    v = t.force_plates[0].vertical_force_N
    strike = [e[2] for e in t.events if e[:2] == ("Left", "Foot Strike") and abs(e[2] - 2.732) < 1e-3]
    off = [e[2] for e in t.events if e[:2] == ("Left", "Foot Off") and abs(e[2] - 3.380) < 1e-3]
    assert strike and off
    i_on = round(strike[0] * t.analog_rate_hz) - (t.first_frame - 1) * t.analog_ratio
    i_off = round(off[0] * t.analog_rate_hz) - (t.first_frame - 1) * t.analog_ratio
    assert v[i_on - 1] < 20.0 <= v[i_on + 1] and v[i_off - 1] >= 20.0 > v[i_off + 1]


def test_gait_pig_plate_channels_follow_force_platform_channel(trials):
    plates = trials["gait-pig.c3d"].force_plates
    assert plates[0].channels == (17, 19, 21, 18, 20, 22)
    assert plates[0].channel_labels == ("FX1", "FY1", "FZ1", "MX1", "MY1", "MZ1")
    assert plates[1].channel_labels == ("FX2", "FY2", "FZ2", "MX2", "MY2", "MZ2")


def test_gait_pig_moment_channels_are_read_as_newton_millimetres(trials):
    t = trials["gait-pig.c3d"]
    assert t.force_plates[0].moment_unit == "Nmm" and t.analog_units["MX1"] == "N*m"


def test_type4_uses_cal_matrix_and_differs_from_type2_by_about_2_percent(trials):
    p2 = np.nanmax(np.linalg.norm(trials["TYPE-2.C3D"].force_plates[0].force_N, axis=1))
    p4 = np.nanmax(np.linalg.norm(trials["TYPE-4.C3D"].force_plates[0].force_N, axis=1))
    assert_allclose(p4 / p2, 401.0 / 407.0, atol=0.003)  # README peaks rounded to 1 N


def test_dec_float_and_intel_integer_copies_agree(trials):
    a, b = trials["Eb015pi.c3d"], trials["Eb015vr.c3d"]
    assert (a.processor, b.processor) == ("Intel", "DEC")
    # Integer vs float storage of the same data: within one POINT:SCALE step (0.083 mm).
    assert list(a.markers) == list(b.markers)
    for label in a.markers:
        assert_allclose(a.markers[label], b.markers[label], atol=1e-4, equal_nan=True)
    assert_allclose(a.force_plates[0].force_N, b.force_plates[0].force_N, atol=0.5)


def test_header_events_of_old_file_are_read(trials):
    events = [(lab, round(t, 2)) for _, lab, t in trials["Eb015pi.c3d"].events]
    assert events == [("RIC", 2.72), ("RHS", 5.40), ("RTO", 7.32)]


def test_markers_are_in_metres_with_nan_for_gaps(trials):
    import ezc3d

    t = trials["test_small.c3d"]
    raw = ezc3d.c3d(str(C3D_DIR / "test_small.c3d"))["data"]["points"]
    i = [lab.strip() for lab in ezc3d.c3d(str(C3D_DIR / "test_small.c3d"))["parameters"]["POINT"]["LABELS"]["value"]].index("LASI")
    assert_allclose(t.markers["LASI"], raw[:3, i, :].T / 1000.0, equal_nan=True)  # mm -> m, exact
    # README: 33 POINT entries with gaps inside the trial (all of them model outputs here).
    entries = dict(t.markers)
    for kind in t.model_outputs.values():
        entries.update(kind)
    assert sum(_has_internal_gap(m[:, 0]) for m in entries.values()) == 33


def _has_internal_gap(x):
    ok = np.flatnonzero(np.isfinite(x))
    return ok.size > 0 and not np.isfinite(x[ok[0] : ok[-1] + 1]).all()


def test_model_outputs_are_converted_to_si(trials):
    import ezc3d

    c3d = ezc3d.c3d(str(C3D_DIR / "pyCGM2_lower_limb_CGM24_Walking01.c3d"))
    labels = [lab.strip() for lab in c3d["parameters"]["POINT"]["LABELS"]["value"]]
    t = trials["pyCGM2_lower_limb_CGM24_Walking01.c3d"]
    out = t.model_outputs
    knee = c3d["data"]["points"][:3, labels.index("LKneeAngles"), :].T
    moment = c3d["data"]["points"][:3, labels.index("LKneeMoment"), :].T
    assert_allclose(out["angles"]["LKneeAngles"], np.deg2rad(knee), equal_nan=True)  # deg -> rad
    assert_allclose(out["moments"]["LKneeMoment"], moment / 1000.0, equal_nan=True)  # Nmm -> N*m
    assert "LKneeAngles" not in t.markers and len(out["angles"]) + len(out["forces"]) + len(out["moments"]) + len(out["powers"]) == 63


def test_subject_prefix_is_stripped_and_kept(trials):
    t = trials["gait-pig.c3d"]
    assert "LKneeAngles" in t.model_outputs["angles"]
    assert t.point_labels["LKneeAngles"] == "A22:LKneeAngles"


def test_manufacturer_and_subjects(trials):
    t = trials["treadmill_events.c3d"]
    assert t.manufacturer["software"] == "Vicon Nexus" and t.subjects == ("SI02",)


def test_walking_direction_is_along_lab_y(trials):
    for name in ("treadmill_events.c3d", "pyCGM2_lower_limb_CGM24_Walking01.c3d"):
        assert abs(trials[name].walking_direction[1]) == 1.0, name  # README: walking along y


def test_quiet_offset_of_unloaded_plate_is_its_resting_force(trials):
    plate = remove_plate_offset(trials["test_small.c3d"].force_plates[2])
    assert plate.offset.method == "quiet"
    assert -33.5 < plate.offset.vertical_N < -29.0  # README: Fz3 rests at +29 to +33 N (plate frame)
    assert abs(np.mean(plate.vertical_force_N)) < 1.0


def test_zero_range_offset_uses_force_platform_zero_frames(trials):
    plate = remove_plate_offset(trials["Eb015pi.c3d"].force_plates[0])
    # FORCE_PLATFORM:ZERO = 1, 10 at 4 analog samples per frame.
    assert (plate.offset.method, plate.offset.start_index, plate.offset.stop_index) == ("zero", 0, 40)
    assert_allclose(plate.vertical_force_N[:40].mean(), 0.0, atol=1e-9)  # mean removed exactly


def test_treadmill_left_plate_onsets_match_nexus_left_foot_strikes(trials):
    t = trials["treadmill_events.c3d"]
    frame_s = 1.0 / t.point_rate_hz
    for number, side in ((1, "Left"), (2, "Right")):
        plate = remove_plate_offset(t.force_plates[number - 1])
        onsets = np.array([t.analog_time_s[c.on_index] for c in
                           detect_contacts(plate.vertical_force_N, sampling_rate_hz=plate.sampling_rate_hz)
                           if not c.starts_at_edge])
        strikes = np.array([e[2] for e in t.events if e[:2] == (side, "Foot Strike")])
        error = np.array([np.min(np.abs(onsets - s)) for s in strikes])
        matched = error < 0.1  # within 100 ms; crossover steps merge some contacts on belt 1
        assert matched.sum() >= (9 if side == "Left" else 11), side
        # Left: all 9 matched within 1.2 frames; right: 10 of 11 within 2 frames, one at 3.2.
        assert np.sum(error[matched] <= 2 * frame_s) >= matched.sum() - (0 if side == "Left" else 1), side


def test_mips_file_is_refused_with_clear_message():
    with pytest.raises(GaitDataError, match=r"Eb015si\.c3d: SGI/MIPS byte order \(processor type 86\)"):
        read_c3d(C3D_DIR / "Eb015si.c3d")


def test_zero_byte_file_is_refused(tmp_path):
    path = tmp_path / "empty.c3d"
    path.write_bytes(b"")
    with pytest.raises(GaitDataError, match=r"empty\.c3d: the file is empty"):
        read_c3d(path)


def test_truncated_data_section_is_refused(tmp_path):
    path = tmp_path / "cut.c3d"
    path.write_bytes((C3D_DIR / "test_small.c3d").read_bytes()[:-20000])
    with pytest.raises(GaitDataError, match=r"cut\.c3d: the file is truncated: 337 frames .* need 1640064 bytes"):
        read_c3d(path)


def test_truncated_parameter_section_is_refused(tmp_path):
    path = tmp_path / "cut.c3d"
    path.write_bytes((C3D_DIR / "gait-pig.c3d").read_bytes()[:3000])
    with pytest.raises(GaitDataError, match=r"cut\.c3d: "):
        read_c3d(path)


def test_garbage_file_is_refused(tmp_path):
    path = tmp_path / "noise.c3d"
    path.write_bytes(np.random.default_rng(1).integers(0, 256, 4096, dtype=np.uint8).tobytes())
    with pytest.raises(GaitDataError, match=r"noise\.c3d: not a C3D file"):
        read_c3d(path)


def test_missing_file_is_refused(tmp_path):
    with pytest.raises(GaitDataError, match=r"nothere\.c3d: no such file"):
        read_c3d(tmp_path / "nothere.c3d")


def _copy_without_analog_scale(tmp_path):
    raw = bytearray((C3D_DIR / "Eb015pi.c3d").read_bytes())
    at = raw.index(b"\x05\x02SCALE")  # the ANALOG:SCALE record (name length 5, group 2)
    raw[at + 2] = ord("Q")
    path = tmp_path / "noscale.c3d"
    path.write_bytes(bytes(raw))
    return path


def test_missing_analog_scale_is_refused_before_ezc3d(tmp_path):
    # ezc3d 1.7.2 segfaults on this file; the pre-check must catch it.
    with pytest.raises(GaitDataError, match=r"noscale\.c3d: parameter ANALOG:SCALE is missing"):
        check_c3d_file(_copy_without_analog_scale(tmp_path))


def test_missing_analog_scale_crashes_plain_ezc3d(tmp_path):
    path = _copy_without_analog_scale(tmp_path)
    code = f"import ezc3d; ezc3d.c3d({str(path)!r})"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60)
    assert result.returncode < 0  # killed by a signal (SIGSEGV): why the pre-check exists


def test_check_reports_layout_of_real_file():
    layout = check_c3d_file(C3D_DIR / "test_small.c3d")
    assert (layout.processor, layout.n_frames, layout.first_frame, layout.float_storage) == ("Intel", 337, 249, True)


# --------------------------------------------------------------------------- consistency checks (issue 8 gaps)
def _parameters(raw):
    from gaitstats.io.c3d import _parse_parameters

    start = (raw[0] - 1) * 512
    return _parse_parameters(bytes(raw), "copy", start, len(raw), "Intel")


def _zerowire_copy(tmp_path, edit):
    """A patched copy of vicon_zerowire.c3d (Intel floats, 13 channels at 4000 Hz, one plate on 1-6)."""
    raw = bytearray((C3D_DIR / "vicon_zerowire.c3d").read_bytes())
    edit(raw, _parameters(raw))
    path = tmp_path / "patched.c3d"
    path.write_bytes(bytes(raw))
    return path


def test_analog_rate_that_is_not_a_multiple_of_point_rate_is_refused(tmp_path):
    def edit(raw, params):
        np.frombuffer(raw, dtype="<f4", count=1, offset=params[("ANALOG", "RATE")][2])[0] = 4050.0

    path = _zerowire_copy(tmp_path, edit)
    with pytest.raises(GaitDataError, match=r"patched\.c3d: ANALOG:RATE 4050 Hz is not an integer multiple of "
                                            r"POINT:RATE 100 Hz \(header: 520 analog samples per frame = 13 "
                                            r"channels x 40\); expected ANALOG:RATE = 4000 Hz\."):
        check_c3d_file(path)


def test_analog_rate_that_disagrees_with_the_header_ratio_is_refused(tmp_path):
    def edit(raw, params):
        np.frombuffer(raw, dtype="<f4", count=1, offset=params[("ANALOG", "RATE")][2])[0] = 2000.0

    with pytest.raises(GaitDataError, match=r"ANALOG:RATE 2000 Hz disagrees with the header at POINT:RATE "
                                            r"100 Hz .*expected ANALOG:RATE = 4000 Hz"):
        read_c3d(_zerowire_copy(tmp_path, edit))


def test_plate_channel_past_analog_used_is_refused_before_ezc3d(tmp_path):
    def edit(raw, params):
        np.frombuffer(raw, dtype="<i2", count=6, offset=params[("FORCE_PLATFORM", "CHANNEL")][2])[2] = 14

    path = _zerowire_copy(tmp_path, edit)
    with pytest.raises(GaitDataError, match=r"patched\.c3d: plate 1: FORCE_PLATFORM:CHANNEL names analog channel "
                                            r"14 \(its channel 3 of 6\), but ANALOG:USED is 13; expected channel "
                                            r"numbers 1-13\."):
        check_c3d_file(path)


def _zerowire_plate_loaded_throughout(tmp_path):
    layout = check_c3d_file(C3D_DIR / "vicon_zerowire.c3d")

    def edit(raw, params):
        fz = int(np.frombuffer(raw, dtype="<i2", count=6, offset=params[("FORCE_PLATFORM", "CHANNEL")][2])[2]) - 1
        scale = np.frombuffer(raw, dtype="<f4", count=13, offset=params[("ANALOG", "SCALE")][2])[fz]
        gen = np.frombuffer(raw, dtype="<f4", count=1, offset=params[("ANALOG", "GEN_SCALE")][2])[0]
        per_frame = 4 * layout.n_points + layout.n_analog_per_frame
        data = np.frombuffer(raw, dtype="<f4", count=layout.n_frames * per_frame,
                             offset=(layout.data_start_block - 1) * 512).reshape(layout.n_frames, per_frame)
        analog = data[:, 4 * layout.n_points:].reshape(layout.n_frames, -1, 13)
        values = analog[:, :, fz].ravel()
        analog[:, :, fz] += np.sign(values[np.argmax(np.abs(values))]) * 700.0 / (scale * gen)

    return _zerowire_copy(tmp_path, edit)


def test_loaded_plate_that_is_never_unloaded_is_refused(tmp_path):
    path = _zerowire_plate_loaded_throughout(tmp_path)
    with pytest.raises(GaitDataError, match=r"patched\.c3d: plate 1: the plate is never unloaded: its lowest "
                                            r"vertical force level is 7\d\d(\.\d+)? N \(expected within ±100 N"):
        read_c3d(path)


def test_never_unloaded_check_can_be_skipped_and_then_offset_removal_refuses(tmp_path):
    plate = read_c3d(_zerowire_plate_loaded_throughout(tmp_path), require_unloaded=False).force_plates[0]
    assert plate.loaded and np.nanmin(plate.vertical_force_N) > 650
    with pytest.raises(GaitDataError, match=r"plate 1: the plate is never unloaded"):
        remove_plate_offset(plate)


def test_quiet_offset_is_the_treadmill_unloaded_offset(trials):
    from gaitstats.io.treadmill import unloaded_offset

    plate = trials["treadmill_events.c3d"].force_plates[0]
    corrected = remove_plate_offset(plate)
    assert (corrected.offset.method, corrected.offset.start_index) == ("quiet", None)
    fz = plate.vertical_force_N
    offset, quiet_s = unloaded_offset(np.column_stack([fz, fz, fz]), sampling_rate_hz=plate.sampling_rate_hz)
    assert corrected.offset.vertical_N == pytest.approx(offset[2]) and corrected.offset.quiet_s == quiet_s
    assert_allclose(corrected.vertical_force_N, fz - offset[2])


# --------------------------------------------------------------------------- issue 16: read what ezc3d 1.7.2 reads
def _renamed_subject_height(tmp_path, new_name):
    """Eb015pi.c3d with SUBJECT:HEIGHT renamed (a parameter gaitstats does not use; ezc3d 1.7.2 reads all these)."""
    raw = bytearray((C3D_DIR / "Eb015pi.c3d").read_bytes())
    at = raw.index(b"HEIGHT")
    raw[at : at + 6] = new_name
    path = tmp_path / "renamed.c3d"
    path.write_bytes(bytes(raw))
    return path


@pytest.mark.parametrize("new_name", [b"H IGHT", b"HeIGHT", b"H\xe9IGHT"])
def test_parameter_name_outside_the_format_characters_is_read_with_a_warning(tmp_path, new_name):
    path = _renamed_subject_height(tmp_path, new_name)
    layout = check_c3d_file(path)
    assert not layout.problems and not layout.risks
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        trial = read_c3d(path, strict=True)
    assert trial.n_frames == 450
    odd = [w for w in trial.warnings if "characters other than letters, digits and _" in w]
    assert len(odd) == (0 if new_name == b"HeIGHT" else 1)  # Vicon Nexus writes mixed case: no warning
    assert all(f"'SUBJECT:{new_name.decode('latin-1')}'" in w for w in odd)


def test_control_bytes_in_a_name_are_refused_for_analysis_but_read_by_inspect(tmp_path):
    path = _renamed_subject_height(tmp_path, b"H\x01IGHT")
    with pytest.raises(GaitDataError, match=r"renamed\.c3d: corrupt parameter record at byte \d+: expected a "
                                            r"printable name"):
        read_c3d(path)
    with pytest.warns(GaitDataWarning, match=r"corrupt parameter record"):
        trial = read_c3d(path, strict=False)  # ezc3d 1.7.2 reads it (tried in a child process first)
    assert trial.n_frames == 450 and len(trial.force_plates) == 2


def test_missing_analog_scale_is_refused_by_inspect_after_ezc3d_crashes_in_a_child(tmp_path):
    with pytest.raises(GaitDataError, match=r"noscale\.c3d: ezc3d 1\.7\.2 crashes reading the file \(signal "
                                            r"\d+\): parameter ANALOG:SCALE is missing, but the header says"):
        read_c3d(_copy_without_analog_scale(tmp_path), strict=False)


def test_truncated_data_section_is_read_by_inspect_as_ezc3d_reads_it(tmp_path):
    path = tmp_path / "cut.c3d"
    path.write_bytes((C3D_DIR / "test_small.c3d").read_bytes()[:-20000])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        trial = read_c3d(path, strict=False)
    assert trial.n_frames == 332  # the complete frames left, as ezc3d 1.7.2 reads them
    assert trial.warnings[0].startswith(f"{path}: the file is truncated: 337 frames")
    assert any("the header promises 337 frames but ezc3d read 332" in w for w in trial.warnings)


def test_risky_file_is_read_in_a_child_process_first(tmp_path, monkeypatch):
    from gaitstats.io.c3d import reader

    probed = []
    monkeypatch.setattr(reader, "_probe_with_ezc3d", lambda path, risks: probed.append(risks))
    read_c3d(C3D_DIR / "Eb015pi.c3d")
    assert probed == []  # a file without risks is read in-process directly
    with pytest.warns(GaitDataWarning, match=r"corrupt parameter record"):
        read_c3d(_renamed_subject_height(tmp_path, b"H\x01IGHT"), strict=False)
    assert len(probed) == 1 and "corrupt parameter record" in probed[0][0]
