"""Plates are plates (issue #31): overground plates are named plate<k>, an unused plate is a note, not a dead
sensor, and the flat-run check applies to belts and to the plates that carry a foot."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from gaitstats.config import load_config
from gaitstats.errors import GaitDataError
from gaitstats.io.treadmill import TreadmillGRF, _make_belt, belts_from_c3d
from gaitstats.signals.foot_placement import STRIKE_COLUMNS
from gaitstats.workflow import ingest
from gaitstats.workflow.checks import force_flat_run_problems

ROOT = Path(__file__).resolve().parents[1]
RATE_HZ = 1000.0
TIME_S = np.arange(0.0, 10.0, 1.0 / RATE_HZ)


@pytest.fixture(scope="module")
def config():
    return load_config(ROOT / "config" / "config.yaml")


def _stance(start_s: float, end_s: float, peak_N: float = 700.0) -> np.ndarray:
    """A half-sine stance load between start_s and end_s, exactly 0 N elsewhere (as BTS writes a plate)."""
    inside = (TIME_S >= start_s) & (TIME_S <= end_s)
    return np.where(inside, peak_N * np.sin(np.pi * (TIME_S - start_s) / (end_s - start_s)), 0.0)


def _grf(*verticals) -> TreadmillGRF:
    belts = []
    for k, fz in enumerate(verticals, start=1):
        force = np.column_stack([np.zeros_like(fz), np.zeros_like(fz), fz])
        belts.append(_make_belt(f"belt{k}", force, np.zeros_like(force), sampling_rate_hz=RATE_HZ,
                                remove_offset=False, source="trial.c3d"))
    return TreadmillGRF(path=Path("trial.c3d"), time_s=TIME_S, belts=tuple(belts), rate_hz_measured=RATE_HZ)


def _c3d(*loaded):
    return SimpleNamespace(force_plates=[SimpleNamespace(loaded=flag) for flag in loaded])


def _strikes(rows):
    return pd.DataFrame(rows, columns=list(STRIKE_COLUMNS))


def test_overground_plates_are_named_plate_k_and_a_never_loaded_plate_is_unused():
    grf = _grf(_stance(2.0, 2.7), np.zeros_like(TIME_S), _stance(3.1, 3.8))
    strikes = _strikes([("belt1", 2.0, 2.7, "right", True, ""), ("belt3", 3.1, 3.8, "left", True, "")])
    roles = ingest.plate_roles(_c3d(True, False, True), grf, {}, strikes, "none (overground plates)")
    assert {k: name for k, (name, _) in roles.items()} == {"belt1": "plate1", "belt2": "plate2", "belt3": "plate3"}
    assert roles["belt1"][1] == "overground: 1 contact(s), 1 clean; feet ['right']"
    assert roles["belt2"][1].startswith("unused: never loaded")


def test_plates_that_carry_one_foot_throughout_keep_their_belt_names():
    grf = _grf(_stance(1.0, 1.6), _stance(1.5, 2.1))
    roles = ingest.plate_roles(_c3d(True, True), grf, {"belt1": "left", "belt2": "right"}, None, "foot markers")
    assert roles == {"belt1": ("belt1", "treadmill belt of the left foot (from foot markers)"),
                     "belt2": ("belt2", "treadmill belt of the right foot (from foot markers)")}


def test_an_overground_plate_at_exactly_0_n_between_steps_and_an_unused_plate_are_not_refused(config):
    """10 s of BTS plates: plate 1 carries one right stance and reads exactly 0 N otherwise (9 s), plate 2 is
    never loaded (exactly 0 N for 10 s); neither is a dead sensor."""
    grf = _grf(_stance(4.0, 4.7), np.zeros_like(TIME_S))
    strikes = _strikes([("belt1", 4.0, 4.7, "right", True, "")])
    roles = ingest.plate_roles(_c3d(True, False), grf, {}, strikes, "none (overground plates)")
    spans = ingest.foot_carrying_spans(grf, {}, strikes, {}, roles)
    assert spans == {"belt1": [(4.0, 4.7)]}
    assert force_flat_run_problems(grf, spans=spans, config=config) == []


def test_a_belt_stuck_at_one_value_is_refused_naming_it(config):
    stuck = _stance(1.0, 1.6)
    stuck[(TIME_S > 2.0) & (TIME_S < 8.0)] = 512.0                 # 6 s at one value > flat_run_max_s (5 s)
    walking = sum(_stance(t, t + 0.6) for t in np.arange(0.5, 9.0, 1.0))   # the other belt: a stance a second
    grf = _grf(stuck, walking)
    spans = ingest.foot_carrying_spans(grf, {"belt1": "left", "belt2": "right"}, None, {},
                                       {"belt1": ("belt1", "belt"), "belt2": ("belt2", "belt")})
    problems = force_flat_run_problems(grf, spans=spans, config=config)
    assert len(problems) == 1
    assert problems[0].startswith("trial.c3d: column belt1 vertical force: 512 N for 5999 consecutive samples")


def test_a_plate_stuck_while_it_carries_a_foot_is_refused_by_its_plate_name(config):
    stuck = np.zeros_like(TIME_S)
    stuck[(TIME_S >= 1.0) & (TIME_S <= 7.5)] = 300.0                # a foot on it, the amplifier stuck
    grf = _grf(stuck)
    strikes = _strikes([("belt1", 1.0, 7.5, "left", False, "")])
    roles = ingest.plate_roles(_c3d(True), grf, {}, strikes, "none (overground plates)")
    spans = ingest.foot_carrying_spans(grf, {}, strikes, {}, roles)
    problems = force_flat_run_problems(grf, spans=spans, config=config, names={"belt1": "plate1"})
    assert len(problems) == 1 and "column plate1 vertical force: 300 N" in problems[0]


def test_an_unused_plate_resting_far_from_0_n_gets_its_median_as_offset():
    """A never-loaded plate whose unzeroed level is -212 N: unused, its offset its median, not 'never unloaded'."""
    level = -212.0 + np.zeros_like(TIME_S)
    plates = []
    for fz, loaded in ((_stance(2.0, 2.7), True), (level, False)):
        force = np.column_stack([np.zeros_like(fz), np.zeros_like(fz), fz])
        plates.append(SimpleNamespace(force_N=force, moment_Nm=np.zeros_like(force), vertical_axis=2, up_sign=1,
                                      offset=None, loaded=loaded))
    trial = SimpleNamespace(path=Path("trial.c3d"), force_plates=plates, analog_time_s=TIME_S,
                            analog_rate_hz=RATE_HZ, walking_direction=None)
    grf = belts_from_c3d(trial)
    np.testing.assert_allclose(grf.belts[1].vertical_N, 0.0, atol=1e-9)
    assert grf.belts[1].offset_force_N[2] == pytest.approx(-212.0)
    plates[1].loaded = True                                          # a loaded plate there is still refused
    with pytest.raises(GaitDataError, match=r"trial\.c3d: plate2: the plate is never unloaded"):
        belts_from_c3d(trial)
