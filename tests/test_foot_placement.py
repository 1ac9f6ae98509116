"""Which foot is on which plate (gaitstats.signals.foot_placement), gaps, sides: analytic cases."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.errors import GaitDataError
from gaitstats.signals import foot_placement as fp

# two belts side by side, as treadmill_events.c3d's: belt1 x in [0, 0.5] (left foot), belt2 x in [-0.5, 0]
BELT1 = np.array([[0.0, 0.85, 0.0], [0.5, 0.85, 0.0], [0.5, -0.85, 0.0], [0.0, -0.85, 0.0]])
BELT2 = np.array([[-0.5, 0.85, 0.0], [0.0, 0.85, 0.0], [0.0, -0.85, 0.0], [-0.5, -0.85, 0.0]])
TIME = np.arange(0.0, 4.0, 0.01)


def _feet(right_heel_x=-0.08):
    """Left foot well on belt1, right foot on belt2 with its heel at ``right_heel_x`` (array or float)."""
    n = TIME.size
    right_heel = np.broadcast_to(np.asarray(right_heel_x, dtype=float), (n,))
    return {"LHEE": np.column_stack([np.full(n, 0.08), np.zeros(n), np.full(n, 0.05)]),
            "LTOE": np.column_stack([np.full(n, 0.12), np.full(n, 0.2), np.full(n, 0.04)]),
            "RHEE": np.column_stack([right_heel, np.zeros(n), np.full(n, 0.05)]),
            "RTOE": np.column_stack([np.full(n, -0.12), np.full(n, 0.2), np.full(n, 0.04)]),
            "LASI": np.zeros((n, 3)), "LMM": np.column_stack([np.full(n, -0.2), np.zeros(n), np.full(n, 0.1)])}


STANCES = pd.DataFrame({"side": ["left", "right", "left", "right"],
                        "start_s": [0.0, 0.5, 1.0, 1.5], "end_s": [0.6, 1.1, 1.6, 2.1]})
CONTACTS = [[(0.0, 0.6), (1.0, 1.6)], [(0.5, 1.1), (1.5, 2.1)]]


def test_signed_distance_is_negative_inside_and_the_edge_distance_outside_a_rotated_plate():
    c, s = np.cos(0.3), np.sin(0.3)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    corners = np.array([[0, 0, 0], [0.4, 0, 0], [0.4, 0.6, 0], [0, 0.6, 0]]) @ rot.T
    points = np.array([[0.2, 0.3, 0.9], [0.5, 0.3, 0.0]]) @ rot.T
    np.testing.assert_allclose(fp.plate_signed_distance_m(points, corners, 2), [-0.2, 0.1], atol=1e-12)


def test_feet_on_their_own_belts_are_clean_strikes_and_malleolus_markers_do_not_count():
    strikes = fp.clean_plate_strikes(CONTACTS, plate_corners_m=[BELT1, BELT2], vertical_axis=2, point_time_s=TIME,
                                     markers=_feet(), stances=STANCES)
    assert strikes["clean"].all()
    assert list(strikes["side"]) == ["left", "left", "right", "right"]
    assert fp.belt_sides_from_strikes(strikes, min_contacts=2) == {"belt1": "left", "belt2": "right"}


def test_a_heel_over_the_other_belt_makes_a_cross_over_step_on_both_belts():
    heel = np.where((TIME >= 1.5) & (TIME <= 2.1), 0.005, -0.08)   # second right stance: heel over belt1
    strikes = fp.clean_plate_strikes([[(0.0, 0.6), (1.0, 2.1)], CONTACTS[1]], plate_corners_m=[BELT1, BELT2],
                                     vertical_axis=2, point_time_s=TIME, markers=_feet(heel), stances=STANCES)
    by = {(r.plate, r.start_s): r for r in strikes.itertuples()}
    assert by[("belt1", 0.0)].clean and by[("belt2", 0.5)].clean
    assert not by[("belt1", 1.0)].clean and "both feet" in by[("belt1", 1.0)].reason
    assert not by[("belt2", 1.5)].clean and "straddles plate 2 and plate 1" in by[("belt2", 1.5)].reason
    reasons = fp.cycle_plate_reasons([0.0, 0.5, 1.0, 1.5], side="left", strikes=strikes, tolerance_s=0.05)
    assert reasons[0] == "" and "both feet" in reasons[2]
    assert fp.cycle_plate_reasons([1.5], side="right", strikes=strikes, tolerance_s=0.05)[0].startswith("the right")
    assert fp.cycle_plate_reasons([3.0], side="right", strikes=strikes, tolerance_s=0.05)[0].startswith("no force")


def test_the_margin_decides_when_a_heel_near_the_boundary_touches_the_other_belt():
    near = fp.clean_plate_strikes(CONTACTS, plate_corners_m=[BELT1, BELT2], vertical_axis=2, point_time_s=TIME,
                                  markers=_feet(-0.005), stances=STANCES, margin_m=0.01)
    far = fp.clean_plate_strikes(CONTACTS, plate_corners_m=[BELT1, BELT2], vertical_axis=2, point_time_s=TIME,
                                 markers=_feet(-0.015), stances=STANCES, margin_m=0.01)
    assert not near["clean"].all() and far["clean"].all()


def test_a_plate_holding_only_part_of_a_stance_is_not_clean():
    strikes = fp.clean_plate_strikes([[(0.0, 0.3)], []], plate_corners_m=[BELT1, BELT2], vertical_axis=2,
                                     point_time_s=TIME, markers=_feet(), stances=STANCES, match_tolerance_s=0.1)
    assert not strikes["clean"].item() and "only part of the left stance" in strikes["reason"].item()


def test_without_foot_markers_the_assignment_is_refused():
    with pytest.raises(GaitDataError, match="no foot markers"):
        fp.clean_plate_strikes(CONTACTS, plate_corners_m=[BELT1, BELT2], vertical_axis=2, point_time_s=TIME,
                               markers={"LASI": np.zeros((TIME.size, 3))}, stances=STANCES)


def test_forces_follow_the_belts_whole_and_overground_contacts_one_by_one():
    time = np.arange(0.0, 2.0, 0.001)
    f1, f2 = np.ones(time.size), 2 * np.ones(time.size)
    belts = fp.side_vertical_forces(time, {"belt1": f1, "belt2": f2}, belt_sides={"belt1": "left", "belt2": "right"},
                                    strikes=None)
    np.testing.assert_array_equal(belts["left"], f1)
    np.testing.assert_array_equal(belts["right"], f2)
    strikes = pd.DataFrame({"plate": ["belt1", "belt2"], "start_s": [0.2, 1.0], "end_s": [0.8, 1.5],
                            "side": ["right", None], "clean": [True, False], "reason": ["", "both"]})
    ground = fp.side_vertical_forces(time, {"belt1": f1, "belt2": f2}, belt_sides={}, strikes=strikes, pad_s=0.05)
    assert ground["left"].sum() == 0                       # the shared contact goes to nobody
    inside, outside = (time > 0.151) & (time < 0.849), (time < 0.149) | (time > 0.851)   # contact +- 0.05 s
    assert (ground["right"][inside] == 1.0).all() and (ground["right"][outside] == 0.0).all()


def test_zeni_events_are_the_extremes_of_heel_and_toe_ahead_of_the_pelvis():
    """Heel 0.25 m ahead of the pelvis at t = 0.1 + k s, toe furthest behind at t = 0.7 + k s (left; right half a stride later).

    An extreme too near the start (0.1 s) has no prominence on one side and is not an event."""
    time = np.arange(0.0, 5.0, 0.01)
    pelvis_y = 1.2 * time            # walking +y at 1.2 m/s
    n = time.size
    z = np.zeros(n)
    markers = {"LASI": np.column_stack([z + 0.1, pelvis_y + 0.1, z + 1]),
               "RASI": np.column_stack([z - 0.1, pelvis_y + 0.1, z + 1]),
               "LPSI": np.column_stack([z + 0.05, pelvis_y - 0.1, z + 1]),
               "RPSI": np.column_stack([z - 0.05, pelvis_y - 0.1, z + 1])}
    for side, shift in (("L", 0.0), ("R", 0.5)):
        heel = pelvis_y + 0.25 * np.cos(2 * np.pi * (time - 0.1 - shift))
        toe = pelvis_y + 0.3 * np.cos(2 * np.pi * (time - 0.2 - shift))   # minimum at 0.7 + shift
        markers[f"{side}HEE"] = np.column_stack([z, heel, z])
        markers[f"{side}TOE"] = np.column_stack([z, toe, z])
    events = fp.marker_gait_events(time, markers, vertical_axis=2)
    left_hs = events[(events["side"] == "left") & (events["kind"] == "heel_strike")]["time_s"].to_numpy()
    right_to = events[(events["side"] == "right") & (events["kind"] == "toe_off")]["time_s"].to_numpy()
    np.testing.assert_allclose(left_hs, 1.1 + np.arange(4), atol=0.006)
    np.testing.assert_allclose(right_to, 0.2 + np.arange(5), atol=0.006)
    stances = fp.stances_from_events(events)
    assert set(stances["side"]) == {"left", "right"}
    assert np.isnan(stances["start_s"]).sum() == 2       # the first toe-off of each foot opens a stance


# --------------------------------------------------------------------------- gaps
def test_short_gaps_are_filled_and_filtered_long_gaps_and_ends_stay_missing():
    from gaitstats.signals.filtering import butterworth_lowpass, butterworth_lowpass_with_gaps

    t = np.arange(0.0, 4.0, 0.01)
    x = np.sin(2 * np.pi * 0.9 * t)
    gappy = x.copy()
    gappy[[0, 1]] = np.nan
    gappy[100:105] = np.nan            # 0.05 s: filled
    gappy[200:230] = np.nan            # 0.30 s: left missing
    y, notes = butterworth_lowpass_with_gaps(gappy, sampling_rate_hz=100, cutoff_hz=20, order=2, max_gap_s=0.1,
                                             name="S1/t1 left ankle_angle_rad")
    assert np.isnan(y[[0, 1]]).all() and np.isnan(y[200:230]).all()
    assert np.isfinite(y[2:200]).all() and np.isfinite(y[230:]).all()
    np.testing.assert_allclose(y[100:105], x[100:105], atol=1e-2)   # the interpolated sine, filtered
    assert len(notes) == 3 and "at the start of the signal" in notes[0] and "filled by linear" in notes[1]
    assert "longer than filter.max_gap_s 0.1 s" in notes[2]
    whole, no_notes = butterworth_lowpass_with_gaps(x, sampling_rate_hz=100, cutoff_hz=20, max_gap_s=0.1)
    np.testing.assert_array_equal(whole, butterworth_lowpass(x, sampling_rate_hz=100, cutoff_hz=20))
    assert no_notes == []


def test_a_cycle_touching_a_missing_sample_is_marked_and_an_event_on_a_sample_is_on_it():
    from gaitstats.signals.cycles import missing_in_cycles

    t = (248 + np.arange(300)) / 100.0
    x = np.ones(300)
    x[201:260] = np.nan                                 # from 4.49 s
    end = np.float32(4.48).item()                       # a C3D event time (float32), a hair after frame 200
    m = missing_in_cycles(t, {"x": x}, [3.42, end], [end, 5.5])["x"]
    assert m.tolist() == [False, True]


# --------------------------------------------------------------------------- sides through the steps
def _two_sided_trial(stance_left=0.6):
    """Both legs from 'model outputs' at 100 Hz; each foot on its own belt (1-s strides)."""
    time = np.arange(0.0, 8.0, 0.01)
    blocks = []
    for side, shift in (("left", 0.0), ("right", 0.5)):
        phase = (time - shift) % 1.0
        blocks.append(pd.DataFrame({"time_s": time, "ankle_angle_rad": 0.2 * np.sin(2 * np.pi * phase),
                                    "ankle_velocity_rad_s": 0.4 * np.pi * np.cos(2 * np.pi * phase),
                                    "ankle_moment_Nm": 80 * np.sin(np.pi * phase) * (phase < 0.6),
                                    "side": side}))
    signals = pd.concat(blocks, ignore_index=True)
    grf_t = np.arange(0.0, 8.0, 0.001)
    grf = {"time_s": grf_t}
    events = []
    for side, shift, stance in (("left", 0.0, stance_left), ("right", 0.5, 0.6)):
        phase = (grf_t - shift) % 1.0
        grf[f"{side}_vertical_N"] = np.where(phase < stance, 700 * np.sin(np.pi * phase / stance), 0.0)
        grf[f"{side}_ap_N"] = np.zeros(grf_t.size)
        for k in range(8):
            if shift + k < 8:
                events += [(side, "heel_strike", shift + k), (side, "toe_off", shift + k + stance)]
    ev = pd.DataFrame(events, columns=["side", "kind", "time_s"]).assign(sample=0, source="file", limb="")
    report = {"subject": "S1", "trial": "t1", "study": "walk", "conditions": {}, "sides": ["left", "right"],
              "warnings": [], "model_outputs": {}, "belt_sides": {"belt1": "left", "belt2": "right"},
              "plate_strikes": None, "excluded_cycles": [], "device_side": None}
    return signals, pd.DataFrame(grf), ev[ev["time_s"] < 8.0], report


def _config():
    from pathlib import Path

    from gaitstats.config import check_config, load_config

    config = load_config(Path(__file__).resolve().parents[1] / "config" / "config.yaml")
    config["studies"] = {"walk": {"title": "walking", "within": "mode", "cycles": {"first": 0, "count": None},
                                  "lyapunov": False, "stats_metrics": [], "conditions": {"mode": {"type": "string"}}}}
    return check_config(config)


def test_both_legs_have_their_own_cycles_and_a_stance_outside_the_band_is_excluded():
    from gaitstats.workflow.steps import normalize_trial_cycles

    signals, grf, events, report = _two_sided_trial(stance_left=0.8)
    long, table = normalize_trial_cycles(signals, grf, events, report, _config())
    assert set(table["side"]) == {"left", "right"} and set(long["side"]) == {"left", "right"}
    left = table[table["side"] == "left"]
    assert (left["stance_pct"].round(1) == 80.0).all()
    assert left["excluded"].str.startswith("stance 80.0 % outside cycles.stance_pct_band [45, 75] %").all()
    assert (table.loc[table["side"] == "right", "excluded"] == "").all()


def test_naming_a_cycle_without_its_side_is_refused_when_both_legs_are_analysed():
    from gaitstats.workflow.steps import normalize_trial_cycles

    signals, grf, events, report = _two_sided_trial()
    report["excluded_cycles"] = [[2, "marker swap", None]]
    with pytest.raises(GaitDataError, match="exclude_cycles names cycle 2 without a side"):
        normalize_trial_cycles(signals, grf, events, report, _config())
    report["excluded_cycles"] = [[2, "marker swap", "right"]]
    _, table = normalize_trial_cycles(signals, grf, events, report, _config())
    hit = table[(table["side"] == "right") & (table["cycle"] == 2)]
    assert hit["excluded"].item() == "marker swap"
    assert (table.loc[table["side"] == "left", "excluded"] == "").all()


def test_a_cycle_without_a_clean_strike_keeps_its_kinematics_and_loses_its_kinetics_in_metrics_and_curves():
    from gaitstats.manifest import Subject, Trial
    from gaitstats.workflow.steps import collect_curves, compute_trial_metrics, normalize_trial_cycles

    signals, grf, events, report = _two_sided_trial()
    report["belt_sides"] = {}   # overground: only the listed contacts; one clean strike per foot
    report["plate_strikes"] = [["belt1", 1.0, 1.6, "left", True, ""], ["belt2", 2.5, 3.1, "right", True, ""],
                               ["belt1", 3.0, 3.6, None, False, "plate 1 carries both feet"]]
    long, table = normalize_trial_cycles(signals, grf, events, report, _config())
    clean = table[table["kinetics_excluded"] == ""]
    assert sorted(zip(clean["side"], clean["start_s"])) == [("left", 1.0), ("right", 2.5)]
    assert "both feet" in table.loc[(table["side"] == "left") & (table["start_s"] == 3.0), "kinetics_excluded"].item()
    assert long.loc[long["cycle"].isin([0]) & (long["side"] == "left"), "ankle_moment_Nm"].isna().all()
    trial = Trial(subject="S1", id="t1", study="walk", conditions={"mode": "overground"}, files={"c3d": "x.c3d"})
    subject = Subject(id="S1", folder=None, sex="X", height_m=1.7, mass_kg=70.0, group="able-bodied",
                      device_side=None, age_years=None, knee_width_m=None, simulated=False, notes="", trials=(trial,))
    metrics = compute_trial_metrics(subject, trial, _config(), cycles=long, cycle_table=table).set_index(
        ["side", "metric"])
    assert metrics.loc[("left", "peak_ankle_moment_Nm_per_kg"), "n_cycles"] == 1
    assert metrics.loc[("left", "peak_dorsiflexion_deg"), "n_cycles"] == (table["side"] == "left").sum()
    assert metrics.loc[("left", "grf_peak1_N"), "mean"] == pytest.approx(700.0, rel=1e-3)
    curves = collect_curves([(subject, trial, long, table)], "walk", _config())
    n = curves.groupby(["side", "signal"])["n_cycles"].max()
    assert n[("left", "ankle_moment_Nm")] == 1 and n[("left", "ankle_angle_deg")] == (table["side"] == "left").sum()


def test_the_statistics_count_a_subject_once_averaging_its_legs():
    from gaitstats.workflow.steps import subject_level_values

    table = pd.DataFrame({"subject": ["A", "A", "A", "A"], "trial": ["t1", "t1", "t2", "t2"],
                          "mode": ["slow", "slow", "fast", "fast"], "side": ["left", "right", "left", "right"],
                          "metric": "peak_dorsiflexion_deg", "mean": [10.0, 14.0, 8.0, 9.0]})
    out = subject_level_values(table, within="mode", metric="peak_dorsiflexion_deg", source="t")
    assert out.to_dict("list") == {"subject": ["A", "A"], "mode": ["slow", "fast"],
                                   "peak_dorsiflexion_deg": [12.0, 8.5]}
    with pytest.raises(GaitDataError, match="no 'grf_peak1_N' rows"):
        subject_level_values(table, within="mode", metric="grf_peak1_N", source="t")


# --------------------------------------------------------------------------- a treadmill-only trial, validate = job
def _treadmill_only(tmp_path, belt_sides):
    import shutil

    import yaml

    from gaitstats.config import load_config

    root = Path(__file__).resolve().parents[1]
    folder = tmp_path / "raw" / "TM01"
    (folder / "treadmill").mkdir(parents=True)
    shutil.copy2(root / "raw" / "AMP01" / "treadmill" / "ampro_p00.csv.gz", folder / "treadmill" / "walk.csv.gz")
    trial = {"id": "walk", "study": "walk", "conditions": {"mode": "treadmill"},
             "files": {"treadmill": "treadmill/walk.csv.gz"}}
    if belt_sides:
        trial["belt_sides"] = belt_sides
    manifest = {"format": "gaitstats-raw/1", "id": "TM01", "sex": "F", "height_m": 1.64, "mass_kg": 66.0,
                "group": "able-bodied", "device_side": None, "trials": [trial]}
    (folder / "subject.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False))
    config = load_config(root / "config" / "config.yaml")
    config["raw_dir"] = str(tmp_path / "raw")
    config["studies"] = _config()["studies"]
    return folder, config


def _job_error(folder, config):
    from gaitstats.manifest import load_subject
    from gaitstats.workflow.jobs import process_subject

    subject = load_subject(folder.parent, folder.name, studies=config["studies"])
    try:
        products = list(process_subject(subject, config))
    except GaitDataError as err:
        return str(err), None
    return None, products


@pytest.mark.skipif(not (Path(__file__).resolve().parents[1] / "raw" / "AMP01").is_dir(), reason="demo raw/ absent")
def test_a_treadmill_only_trial_needs_its_belts_declared_and_validate_says_what_the_job_says(tmp_path):
    from gaitstats.commands.validate import validate_subject

    folder, config = _treadmill_only(tmp_path, None)
    problems, _ = validate_subject(folder, config=config)
    error, _ = _job_error(folder, config)
    assert error is not None and "cannot tell which foot walks on which belt" in error
    assert "belt_sides: {belt1: left, belt2: right}" in error
    assert problems == error.splitlines()


@pytest.mark.skipif(not (Path(__file__).resolve().parents[1] / "raw" / "AMP01").is_dir(), reason="demo raw/ absent")
def test_a_treadmill_only_trial_with_declared_belts_gives_both_feet_cycles_and_grf_metrics(tmp_path):
    from gaitstats.commands.validate import validate_subject

    folder, config = _treadmill_only(tmp_path, {"belt1": "right", "belt2": "left"})
    problems, _ = validate_subject(folder, config=config)
    error, products = _job_error(folder, config)
    assert problems == [] and error is None
    ((_, out),) = products
    assert out["ingest_report"]["belt_sides_from"] == "subject.yaml"
    assert set(out["cycle_table"]["side"]) == {"left", "right"}
    metrics = out["metrics"]
    assert {"grf_peak1_N", "grf_peak2_N", "stance_pct"} <= set(metrics["metric"])
    assert not metrics["metric"].str.contains("ankle").any()    # no joint signals in a force export
    assert set(out["events"]["source"]) == {"grf"}


def test_a_centre_of_pressure_away_from_the_foot_makes_the_strike_unclean():
    analog = np.arange(0.0, 4.0, 0.001)
    under_left = np.column_stack([np.full(analog.size, 0.1), np.full(analog.size, 0.1), np.zeros(analog.size)])
    args = dict(plate_corners_m=[BELT1, BELT2], vertical_axis=2, point_time_s=TIME, markers=_feet(), stances=STANCES,
                analog_time_s=analog)
    good = fp.clean_plate_strikes(CONTACTS, plate_cop_m=[under_left, under_left - [0.2, 0, 0]], **args)
    assert good["clean"].all()
    far = fp.clean_plate_strikes(CONTACTS, plate_cop_m=[under_left + [0.0, 0.5, 0.0], under_left - [0.2, 0, 0]],
                                 **args)
    assert list(far["clean"]) == [False, False, True, True]
    assert "centre of pressure is 0.40 m from the left foot's heel-toe line" in far["reason"].iloc[0]


def test_a_device_trial_whose_belt_cannot_be_found_is_refused_naming_the_file_and_the_fixes():
    from gaitstats.manifest import Subject, Trial
    from gaitstats.workflow.steps import _check_device_belt

    trial = Trial(subject="S1", id="walk", study="walk", conditions={}, files={"c3d": Path("raw/S1/c3d/walk.c3d")})
    subject = Subject(id="S1", folder=Path("raw/S1"), sex="X", height_m=1.7, mass_kg=70.0, group="other",
                      device_side="right", age_years=None, knee_width_m=None, simulated=False, notes="",
                      trials=(trial,))
    strikes = {"belt1": np.array([1.0, 2.0]), "belt2": np.array([1.5, 2.5])}
    with pytest.raises(GaitDataError, match=r"raw/S1/c3d/walk.c3d: cannot tell which force plate carries the right "
                                            r"\(device\) foot: .* or declare belt_sides"):
        _check_device_belt(subject, trial, None, {}, strikes)
    _check_device_belt(subject, trial, None, {}, {"belt1": np.array([1.0])})   # one overground plate: no belt needed
