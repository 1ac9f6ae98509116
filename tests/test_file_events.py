"""The capture file's own gait events (issue #15): every convention read, and chosen by events.source."""

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.signals.file_events import belt_matching_file_events, file_events_cover, file_gait_events

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT / ".." / "shared" / "data"
needs_shared = pytest.mark.skipif(not (SHARED / "c3d").is_dir(), reason=f"shared C3D files not found at {SHARED}")


def test_every_event_convention_is_read_and_other_events_are_left_out():
    events = [("Left", "Foot Strike", 1.0), ("Right", "Foot Off", 1.4),          # Nexus
              ("Foot Strike", "Right", 1.5),                                      # type in CONTEXTS, side in LABELS
              ("Header", "LTO", 1.6), ("", "RHS", 2.0), ("", "lfs", 2.1),        # side in the label
              ("", "Left Foot Off", 2.6), ("Header", "RIC", 3.0),
              ("General", "Left-FP", 1.1), ("Header", "LSC", 1.2), ("Left", "Event", 1.3),   # not gait events
              ("Left", "Foot Strike", 1.0)]                                       # a repeat
    table = file_gait_events(events)
    got = sorted(map(tuple, table[["side", "kind", "time_s"]].values.tolist()))
    assert got == sorted([("left", "heel_strike", 1.0), ("right", "toe_off", 1.4), ("right", "heel_strike", 1.5),
                          ("left", "toe_off", 1.6), ("right", "heel_strike", 2.0), ("left", "heel_strike", 2.1),
                          ("left", "toe_off", 2.6), ("right", "heel_strike", 3.0)])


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
    table = file_gait_events(trial.events)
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
