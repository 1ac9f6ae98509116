"""The capture file's own gait events (issue #15): every convention read, and chosen by events.source."""

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.signals.file_events import (belt_matching_file_events, classify_file_events, file_events_cover,
                                          file_gait_events)

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT / ".." / "shared" / "data"
needs_shared = pytest.mark.skipif(not (SHARED / "c3d").is_dir(), reason=f"shared C3D files not found at {SHARED}")


def _read(events, **kwargs):
    """file_gait_events as (side, kind, time_s) tuples, sorted; warnings must not occur."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", GaitDataWarning)
        table = file_gait_events(events, **kwargs)
    return sorted(map(tuple, table[["side", "kind", "time_s"]].values.tolist()))


def test_nexus_events_context_side_label_kind_are_read_as_before():
    events = [("Left", "Foot Strike", 1.0), ("Right", "Foot Off", 1.4), ("Right", "Foot Strike", 2.0),
              ("Left", "Foot Off", 2.6), ("Left", "Foot Strike", 1.0)]                    # a repeat
    assert _read(events) == [("left", "heel_strike", 1.0), ("left", "toe_off", 2.6),
                             ("right", "heel_strike", 2.0), ("right", "toe_off", 1.4)]


def test_kind_in_the_context_and_side_in_the_label_is_read():
    assert _read([("Foot Strike", "Right", 1.5), ("Foot Off", "left", 1.9)]) == [
        ("left", "toe_off", 1.9), ("right", "heel_strike", 1.5)]


def test_cortex_events_with_side_and_kind_in_the_context_and_empty_labels_are_read():
    """Motion Analysis Cortex / EVaRT: EVENT:LABELS empty, CONTEXTS LHS, RTO ..."""
    events = [("LHS", "", 0.5), ("RTO", "", 0.6), ("RHS", "", 1.0), ("LTO", "", 1.1), ("lfs", "", 1.5)]
    assert _read(events) == [("left", "heel_strike", 0.5), ("left", "heel_strike", 1.5), ("left", "toe_off", 1.1),
                             ("right", "heel_strike", 1.0), ("right", "toe_off", 0.6)]


@pytest.mark.parametrize(("label", "side", "kind"), [
    ("LHS", "left", "heel_strike"), ("RTO", "right", "toe_off"), ("RHS", "right", "heel_strike"),
    ("LFS", "left", "heel_strike"), ("RFO", "right", "toe_off"), ("RIC", "right", "heel_strike"),
    ("lto", "left", "toe_off"), ("L_HS", "left", "heel_strike"), ("R-TO", "right", "toe_off")])
@pytest.mark.parametrize("context", ["", "General", "Left", "Right"])
def test_side_and_kind_coded_in_the_label_are_read_whatever_the_context(label, side, kind, context):
    assert _read([(context, label, 2.0)]) == [(side, kind, 2.0)]


@pytest.mark.parametrize(("label", "side", "kind"), [
    ("Left Foot Strike", "left", "heel_strike"), ("Right Foot Off", "right", "toe_off"),
    ("left foot strike", "left", "heel_strike"), ("RIGHT FOOT STRIKE", "right", "heel_strike"),
    ("Left Heel Strike", "left", "heel_strike"), ("Right Toe Off", "right", "toe_off"),
    ("Left_Foot_Off", "left", "toe_off"), ("Right Initial Contact", "right", "heel_strike")])
def test_spelled_out_events_with_context_general_are_read(label, side, kind):
    assert _read([("General", label, 3.0)]) == [(side, kind, 3.0)]


def test_header_events_are_read_when_the_event_group_is_empty():
    """Eb015*.c3d style: no EVENT group, RIC / RHS / RTO in the header's event block."""
    events = [("Header", "RIC", 2.72), ("Header", "RHS", 5.40), ("Header", "RTO", 7.32)]
    assert _read(events) == [("right", "heel_strike", 2.72), ("right", "heel_strike", 5.40),
                             ("right", "toe_off", 7.32)]


def test_header_events_beside_an_event_group_are_left_out_with_a_warning():
    events = [("Left", "Foot Strike", 0.288), ("Header", "LSC", 0.305), ("Header", "LTO", 0.748)]
    with pytest.warns(GaitDataWarning, match=r"x\.c3d: 2 file event\(s\) left out: 'Header:LSC' \(1\): neither a "
                                             r"heel strike nor a toe-off; 'Header:LTO' \(1\): a header event; the "
                                             r"file's EVENT group holds the events"):
        table = file_gait_events(events, source="x.c3d")
    assert table[["side", "kind", "time_s"]].values.tolist() == [["left", "heel_strike", 0.288]]


def test_unclassifiable_events_give_one_warning_naming_each_distinct_label():
    events = [("Left", "Foot Strike", 1.0), ("General", "Left-FP", 1.1), ("General", "Left-FP", 2.1),
              ("Left", "Event", 1.3), ("", "LSC", 1.2)]
    with pytest.warns(GaitDataWarning) as caught:
        table = file_gait_events(events, source="trial.c3d")
    assert len(caught) == 1
    message = str(caught[0].message)
    assert message.startswith("trial.c3d: 4 file event(s) left out: ")
    for name in ("'General:Left-FP' (2)", "'Left:Event' (1)", "'LSC' (1)"):
        assert name in message
    assert "rename them" in message
    assert len(table) == 1


def test_classified_events_say_how_each_was_read_and_whether_it_is_used():
    table = classify_file_events([("Left", "Foot Strike", 1.0), ("LHS", "", 2.0), ("General", "Left-FP", 1.5)])
    assert table["convention"].tolist() == ["side in the context, kind in the label (Nexus)",
                                            "side and kind in the context, label empty (Cortex)", ""]
    assert table["used"].tolist() == ["", "", "neither a heel strike nor a toe-off"]
    assert table.loc[2, "side"] is None and table.loc[2, "kind"] is None


def test_file_events_cover_a_trial_only_with_enough_strikes_over_enough_of_it():
    strikes = [("Left", "Foot Strike", t) for t in (1.0, 2.0, 3.0)] + [("Left", "Foot Off", 1.6)]
    table = file_gait_events(strikes)
    assert file_events_cover(table, side="left", start_s=0.0, end_s=4.0)
    assert not file_events_cover(table, side="left", start_s=0.0, end_s=10.0)    # 2 s of a 10 s trial
    assert not file_events_cover(table, side="left", start_s=0.0, end_s=4.0, min_strikes=4)
    no_offs = file_gait_events(strikes[:3])
    assert not file_events_cover(no_offs, side="left", start_s=0.0, end_s=4.0)


def test_the_belt_matching_the_files_strikes_wins_and_too_few_matches_give_none():
    nexus = [1.0, 2.1, 3.2, 4.3]
    belts = {"belt1": [0.45, 1.55, 2.65], "belt2": [1.02, 2.08, 3.5, 4.33]}
    assert belt_matching_file_events(nexus, belts) == "belt2"          # 3 of 4 within 50 ms
    assert belt_matching_file_events(nexus, belts, match_tolerance_s=0.01) is None
    assert belt_matching_file_events([1.0], belts) is None              # fewer events than min_matched


@needs_shared
@pytest.mark.parametrize(("name", "n_events"), [("treadmill_events.c3d", 43), ("gait-pig.c3d", 9),
                                                ("test_small.c3d", 13), ("pyCGM2_lower_limb_CGM24_Walking01.c3d", 17),
                                                ("vicon_zerowire.c3d", 10)])
def test_real_files_give_their_foot_strikes_and_offs(name, n_events):
    """shared/data/c3d: every Foot Strike / Foot Off event (pyCGM2's General 'Left-FP' is not one)."""
    from gaitstats.io.c3d import read_c3d

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        trial = read_c3d(SHARED / "c3d" / name, strict=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", GaitDataWarning)
        table = file_gait_events(trial.events, source=name)
    left_out = [str(w.message) for w in caught]
    assert left_out == ([f"{name}: 1 file event(s) left out: 'General:Left-FP' (1): neither a heel strike nor a "
                         "toe-off. Expected gait events as context Left/Right with label Foot Strike/Foot Off, or a "
                         "label such as LHS, RTO, Left Foot Strike; rename them in the capture software if they are "
                         "gait events."] if name.startswith("pyCGM2") else [])
    assert len(table) == n_events
    assert set(table["side"]) == {"left", "right"} and set(table["kind"]) == {"heel_strike", "toe_off"}


def _trial(source, *, file_events=True, grf=True, controller=True):
    from gaitstats.config import load_config

    config = load_config(ROOT / "config" / "config.yaml")
    config["events"]["source"] = source
    time = np.arange(0.0, 6.0, 0.01)
    phase = (time % 1.0)
    signals = pd.DataFrame({"time_s": time, "heel_contact": (phase < 0.6).astype(int),
                            "state": np.where(phase < 0.6, 1, 3)}) if controller else pd.DataFrame({"time_s": time})
    fz = np.where(phase < 0.62, 600.0 * np.sin(np.pi * phase / 0.62), 0.0)
    grf_table = pd.DataFrame({"time_s": time, "right_vertical_N": fz, "left_vertical_N": fz[::-1].copy()}) \
        if grf else pd.DataFrame()
    events = [("Right", "Foot Strike", t + 0.003) for t in range(6)] + [("Right", "Foot Off", t + 0.62) for t in range(6)]
    report = {"subject": "S1", "trial": "t1", "device_side": "right", "body_weight_N": 650.0, "sides": ["right"],
              "belt_sides": {"belt1": "right", "belt2": "left"},
              "file_events": file_gait_events(events)[["side", "kind", "time_s"]].values.tolist() if file_events else []}
    return signals, grf_table, report, config


@pytest.mark.parametrize(("source", "kwargs", "expected"), [
    ("auto", {}, "file"), ("auto", {"file_events": False}, "grf"),
    ("auto", {"file_events": False, "grf": False}, "controller"),
    ("file", {}, "file"), ("force", {}, "grf"), ("force", {"grf": False}, "controller"),
    ("controller", {}, "controller")])
def test_events_come_from_the_configured_source_and_say_so(source, kwargs, expected):
    from gaitstats.workflow.steps import detect_trial_events

    signals, grf, report, config = _trial(source, **kwargs)
    events = detect_trial_events(signals, grf, report, config)
    assert set(events["source"]) == {expected}
    assert set(events["limb"]) <= {"prosthetic", "intact"}
    assert (events.loc[events["side"] == "right", "limb"] == "prosthetic").all()
    if expected == "file":   # the file's own times, the device side as the prosthetic foot
        strikes = events[(events["limb"] == "prosthetic") & (events["kind"] == "heel_strike")]["time_s"]
        np.testing.assert_allclose(strikes, np.arange(6) + 0.003)


def test_a_source_the_trial_lacks_is_refused_naming_the_trial():
    from gaitstats.workflow.steps import detect_trial_events

    signals, grf, report, config = _trial("file", file_events=False)
    with pytest.raises(GaitDataError, match=r"S1/t1: events.source is 'file' but the trial has no C3D events"):
        detect_trial_events(signals, grf, report, config)


@needs_shared
def test_eb015_header_events_are_right_strikes_and_off_within_two_frames_of_the_plates():
    """Eb015pi.c3d (no EVENT group): the header's RIC 2.72, RHS 5.40, RTO 7.32 s are the right foot's strikes on
    plates 2 and 1 and its toe-off from plate 1, within 2 frames (50 Hz) of ezc3d's plate force crossing 20 N."""
    import ezc3d

    from gaitstats.io.c3d import read_c3d

    path = SHARED / "c3d" / "Eb015pi.c3d"
    trial = read_c3d(path, strict=False)
    raw = ezc3d.c3d(str(path), extract_forceplat_data=True)
    header = [(label.strip(), t) for label, t in zip(raw["header"]["events"]["events_label"],
                                                     raw["header"]["events"]["events_time"]) if label.strip()]
    assert [(c, lab) for c, lab, _ in trial.events] == [("Header", lab) for lab, _ in header]   # what ezc3d exposes
    np.testing.assert_allclose([t for _, _, t in trial.events], [t for _, t in header], atol=1e-6)
    table = file_gait_events(trial.events, source=path.name)
    assert table[["side", "kind"]].values.tolist() == [["right", "heel_strike"]] * 2 + [["right", "toe_off"]]
    rate, frame_s = float(raw["header"]["analogs"]["frame_rate"]), 1.0 / float(raw["header"]["points"]["frame_rate"])
    onsets, offs = [], []
    for plate in raw["data"]["platform"]:
        fz = np.abs(np.asarray(plate["force"][2], dtype=float))
        fz = fz - np.median(fz[:10])                          # FORCE_PLATFORM:ZERO is frames 1-10
        loaded = np.flatnonzero(fz > 20.0)
        onsets.append(loaded[0] / rate)
        offs.append(loaded[-1] / rate)
    strikes = table.loc[table["kind"] == "heel_strike", "time_s"].to_numpy()
    assert np.abs(strikes - sorted(onsets)).max() <= 2 * frame_s
    assert np.abs(table.loc[table["kind"] == "toe_off", "time_s"].to_numpy() - max(offs)).max() <= 2 * frame_s


@needs_shared
def test_header_events_of_a_file_with_an_event_group_are_left_out_naming_them():
    """sample_11_2198928.c3d: 8 Nexus events, and LSC/LTO/LEC/RSC/RTO/REC in the header (the same steps again)."""
    from gaitstats.io.c3d import read_c3d

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        trial = read_c3d(SHARED / "c3d-corpus" / "sample_11_2198928.c3d", strict=False)
    with pytest.warns(GaitDataWarning, match=r"6 file event\(s\) left out: 'Header:LSC' \(1\), 'Header:RSC' \(1\), "
                                             r"'Header:LEC' \(1\), 'Header:REC' \(1\): neither .*; 'Header:LTO' "
                                             r"\(1\), 'Header:RTO' \(1\): a header event"):
        table = file_gait_events(trial.events, source="sample_11")
    assert len(table) == 8 and (table["label"].isin(["Foot Strike", "Foot Off"])).all()


@pytest.mark.parametrize(("events", "expected"), [
    ([("LHS", "", 0.5), ("RTO", "", 0.7), ("RHS", "", 1.0), ("LTO", "", 1.2)], "cortex"),
    ([("General", "Left Foot Strike", 0.5), ("General", "Right Foot Off", 0.7), ("General", "Right Foot Strike", 1.0),
      ("General", "Left Foot Off", 1.2)], "spelled"),
    ([("Left", "Foot Strike", 0.5), ("Right", "Foot Off", 0.7), ("Right", "Foot Strike", 1.0),
      ("Left", "Foot Off", 1.2)], "nexus")])
def test_events_written_to_a_c3d_in_each_convention_are_read_back_alike(tmp_path, events, expected):
    """A C3D file written with ezc3d (EVENT group, empty LABELS for Cortex) read by read_c3d: the same four events."""
    from gaitstats.io.c3d import read_c3d
    from gaitstats.simulate.c3d_writer import write_c3d

    markers = {"LHEE": np.zeros((100, 3)) + [0.0, 0.0, 50.0]}
    path = tmp_path / f"{expected}.c3d"
    write_c3d(path, point_rate_hz=100.0, analog_rate_hz=1000.0, first_frame=1, n_frames=100, markers_mm=markers,
              model_outputs=None, plate_channels=[], extra_analogs={"EMG1": (np.zeros(1000), "V")}, events=events,
              subject="S1")
    trial = read_c3d(path)
    got = _read(trial.events)
    assert [(side, kind) for side, kind, _ in got] == [("left", "heel_strike"), ("left", "toe_off"),
                                                       ("right", "heel_strike"), ("right", "toe_off")]
    np.testing.assert_allclose([t for *_, t in got], [0.5, 1.2, 1.0, 0.7], atol=1e-6)   # EVENT:TIMES is float32
