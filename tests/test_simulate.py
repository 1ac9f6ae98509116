"""Tests for gaitstats simulate: deterministic files, the impedance law, GRF events, C3D round trip."""

import hashlib
import json
from pathlib import Path

import ezc3d
import numpy as np
import pandas as pd
import pytest
import yaml

from gaitstats.simulate import demo_trials, simulate_dataset

REPO = Path(__file__).parent.parent


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    root = tmp_path_factory.mktemp("tiny")
    simulate_dataset(root / "raw", root / "truth", seed=7, preset="tiny")
    return root


def _hashes(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_regeneration_is_byte_identical(tiny, tmp_path):
    simulate_dataset(tmp_path / "raw", tmp_path / "truth", seed=7, preset="tiny")
    assert _hashes(tmp_path / "raw") == _hashes(tiny / "raw")
    assert _hashes(tmp_path / "truth") == _hashes(tiny / "truth")


def test_another_seed_gives_other_data(tiny, tmp_path):
    simulate_dataset(tmp_path / "raw", tmp_path / "truth", seed=8, preset="tiny")
    a, b = _hashes(tmp_path / "raw"), _hashes(tiny / "raw")
    assert a["AMP01/controller/cont_01.csv.gz"] != b["AMP01/controller/cont_01.csv.gz"]


def test_tiny_manifest_lists_existing_files_and_marks_simulated(tiny):
    manifest = yaml.safe_load((tiny / "raw" / "AMP01" / "subject.yaml").read_text())
    assert manifest["simulated"] is True and manifest["format"] == "gaitstats-raw/1"
    assert {t["conditions"]["controller"] for t in manifest["trials"]} == {"continuous", "discrete"}
    for trial in manifest["trials"]:
        assert trial["measurements"]["time_offset_s"] is None
        for rel in trial["files"].values():
            assert (tiny / "raw" / "AMP01" / rel).is_file()
    assert "simulated" in (tiny / "raw" / "README.md").read_text().lower()


def test_demo_covers_every_study_subject_condition_and_file_kind():
    specs = demo_trials()
    studies = {s.study for s in specs}
    assert studies == {"reference_angle_sets", "continuous_vs_discrete", "slopes"}
    assert {s.conditions["set"] for s in specs if s.study == "reference_angle_sets"} == set("ABCD")
    assert {s.conditions["controller"] for s in specs if s.study == "continuous_vs_discrete"} == {"continuous", "discrete"}
    slopes = {(s.subject.id, s.conditions["device"], s.conditions["slope_deg"], s.speed_m_s)
              for s in specs if s.study == "slopes"}
    for psi in (-5.0, 0.0, 5.0):
        assert ("AMP01", "AMPRO II", psi, 0.54) in slopes and ("AMP01", "microprocessor knee", psi, 0.54) in slopes
    assert ("AMP01", "AMPRO II", 0.0, 0.72) in slopes
    assert {p for sid, _, p, _ in slopes if sid == "AB02"} == {-10.0, -5.0, 0.0, 5.0, 10.0}
    assert {k for s in specs for k in s.files} == {"controller_log", "c3d", "treadmill"}
    assert all(s.n_cycles >= 20 for s in specs if s.study == "reference_angle_sets")
    assert all(s.n_cycles == 30 for s in specs if s.study == "continuous_vs_discrete")
    assert all(s.n_cycles >= 10 for s in specs if s.study == "slopes")


def test_committed_demo_raw_matches_the_demo_trials():
    raw = REPO / "raw"
    if not (raw / "AMP01" / "subject.yaml").exists():
        pytest.skip("raw/ not generated in this checkout")
    listed = set()
    for sub in raw.glob("*/subject.yaml"):
        m = yaml.safe_load(sub.read_text())
        for t in m["trials"]:
            if t["study"] != "brace":
                listed.add((m["id"], t["id"]))
                assert all((sub.parent / rel).is_file() for rel in t["files"].values())
    assert listed == {(s.subject.id, s.trial_id) for s in demo_trials()}


@pytest.mark.parametrize("trial", ["cont_01", "disc_01"])
def test_logged_torque_is_the_impedance_law(tiny, trial):
    log = pd.read_csv(tiny / "raw" / "AMP01" / "controller" / f"{trial}.csv.gz")
    for joint in ("ankle", "knee"):
        tau = log[f"{joint}_stiffness_Nm_per_rad"] * (log[f"{joint}_angle_rad"] - log[f"{joint}_ref_angle_rad"]) + (
            log[f"{joint}_damping_Nms_per_rad"] * log[f"{joint}_velocity_rad_s"])
        np.testing.assert_allclose(log[f"{joint}_torque_Nm"], tau, atol=1e-6)  # torque written to 6 decimals


def test_controller_log_has_constant_200_hz_and_states_match_phase(tiny):
    log = pd.read_csv(tiny / "raw" / "AMP01" / "controller" / "cont_01.csv.gz")
    np.testing.assert_allclose(np.diff(log["time_s"]), 0.005, atol=1e-9)
    swing = log["phase"] >= 0.63
    assert (log.loc[swing, "state"] == 0).all() and (log.loc[~swing, "state"] > 0).all()
    assert set(log["heel_contact"].unique()) == {0, 1}


def _toe_offs_from_force(fz, t, bw):
    """First sample below 10 % BW after each contact (offset removed with the unloaded median)."""
    f = fz - np.median(fz[fz < 0.05 * bw])
    loaded = f >= 0.10 * bw
    return t[np.nonzero(loaded[:-1] & ~loaded[1:])[0] + 1]


@pytest.mark.parametrize("trial", ["cont_01", "disc_01"])
def test_c3d_plate_toe_offs_match_truth_within_one_sample(tiny, trial):
    truth = json.loads((tiny / "truth" / "AMP01" / f"{trial}.json").read_text())
    c = ezc3d.c3d(str(tiny / "raw" / "AMP01" / "c3d" / f"{trial}.c3d"), extract_forceplat_data=True)
    first = c["header"]["points"]["first_frame"]           # 0-based in ezc3d
    bw = 66.0 * 9.81
    for plate, side in ((0, "left"), (1, "right")):
        fz = c["data"]["platform"][plate]["force"][2]
        t = first / 100.0 + np.arange(fz.size) / 1000.0
        found = _toe_offs_from_force(fz, t, bw)
        expected = np.ceil(np.array(truth["events"][side]["toe_off_s"]) * 1000.0 - 1e-6) / 1000.0
        assert len(found) == len(expected)
        np.testing.assert_allclose(found, expected, atol=1.0e-3 + 1e-9)    # one 1000 Hz sample
    assert truth["prosthetic_belt"] == 2 and truth["prosthetic_side"] == "right"


def test_c3d_round_trip_gives_rates_events_plates_and_sync(tiny):
    c = ezc3d.c3d(str(tiny / "raw" / "AMP01" / "c3d" / "cont_01.c3d"), extract_forceplat_data=True)
    p = c["parameters"]
    assert p["POINT"]["RATE"]["value"][0] == 100.0 and p["ANALOG"]["RATE"]["value"][0] == 1000.0
    assert p["FORCE_PLATFORM"]["USED"]["value"][0] == 2
    assert list(p["FORCE_PLATFORM"]["TYPE"]["value"]) == [2, 2]
    labels = p["ANALOG"]["LABELS"]["value"]
    assert "Voltage.Sync" in labels and "Force.Fz1" in labels
    # the plate force ezc3d computes is the vertical GRF we wrote (Force.Fz channels negative when loaded)
    fz_channel = c["data"]["analogs"][0, labels.index("Force.Fz2")]
    np.testing.assert_allclose(c["data"]["platform"][1]["force"][2], -fz_channel, rtol=1e-6, atol=1e-3)
    assert c["data"]["platform"][1]["force"][2].max() > 0.9 * 66.0 * 9.81
    truth = json.loads((tiny / "truth" / "AMP01" / "cont_01.json").read_text())
    times = p["EVENT"]["TIMES"]["value"][1]
    contexts, ev_labels = p["EVENT"]["CONTEXTS"]["value"], p["EVENT"]["LABELS"]["value"]
    strikes = sorted(t for t, cx, lb in zip(times, contexts, ev_labels) if cx == "Right" and lb == "Foot Strike")
    np.testing.assert_allclose(strikes, np.round(truth["events"]["right"]["heel_strike_s"], 2), atol=1e-6)
    offs = sorted(t for t, cx, lb in zip(times, contexts, ev_labels) if cx == "Left" and lb == "Foot Off")
    np.testing.assert_allclose(offs, np.round(truth["events"]["left"]["toe_off_s"], 2), atol=1e-6)


def test_sync_pulses_follow_the_controller_clock_offset(tiny):
    truth = json.loads((tiny / "truth" / "AMP01" / "cont_01.json").read_text())
    c = ezc3d.c3d(str(tiny / "raw" / "AMP01" / "c3d" / "cont_01.c3d"))
    labels = c["parameters"]["ANALOG"]["LABELS"]["value"]
    sync = c["data"]["analogs"][0, labels.index("Voltage.Sync")]
    t = c["header"]["points"]["first_frame"] / 100.0 + np.arange(sync.size) / 1000.0
    rises = t[np.nonzero((sync[:-1] < 2.5) & (sync[1:] >= 2.5))[0] + 1]
    log = pd.read_csv(tiny / "raw" / "AMP01" / "controller" / "cont_01.csv.gz")
    resets = log["time_s"].to_numpy()[np.nonzero(np.diff(log["phase"]) < -0.5)[0] + 1]
    offset = truth["controller"]["time_offset_s"]
    in_capture = resets - offset
    in_capture = in_capture[(in_capture > t[0]) & (in_capture < t[-1] - 0.05)]
    np.testing.assert_allclose(rises, in_capture, atol=1.5e-3)   # 1 ms analog grid


def test_toe_off_states_contract_at_the_true_rate(tiny):
    truth = json.loads((tiny / "truth" / "AMP01" / "disc_01.json").read_text())
    lya = truth["lyapunov"]
    states = np.array(lya["toe_off_states"])
    a0, a1 = lya["halves"]["A"]
    b0, b1 = lya["halves"]["B"]
    d = np.linalg.norm(states[a0:a1 + 1] - states[b0:b1 + 1], axis=1)
    slope = np.polyfit(np.arange(d.size), np.log(d), 1)[0]
    assert slope == pytest.approx(lya["rate_per_cycle"], abs=0.02)   # noise is small against the perturbations
    assert lya["rate_per_cycle"] == -0.0428


def test_logged_ankle_state_at_toe_off_matches_truth(tiny):
    truth = json.loads((tiny / "truth" / "AMP01" / "cont_01.json").read_text())
    log = pd.read_csv(tiny / "raw" / "AMP01" / "controller" / "cont_01.csv.gz")
    t_cap = log["time_s"].to_numpy() - truth["controller"]["time_offset_s"]
    for cyc, state in zip(truth["analysed_cycles"], truth["lyapunov"]["toe_off_states"]):
        angle = np.interp(cyc["toe_off_s"], t_cap, log["ankle_angle_rad"])
        assert angle == pytest.approx(state[0], abs=0.01)   # 200 Hz linear interpolation of a smooth angle


def test_controller_only_truth_times_are_on_the_log_clock():
    from gaitstats.simulate import AB01
    from gaitstats.simulate.spec import TrialSpec
    from gaitstats.simulate.trial import simulate_trial

    spec = TrialSpec(AB01, "set_A", "reference_angle_sets", {"set": "A"}, "level_set", 0.7, 4,
                     ("controller_log",), joints=("ankle",), set_name="A")
    sim = simulate_trial(spec, rng=np.random.default_rng(3))
    truth, log = sim.truth, sim.controller_log
    assert truth["clock"] == "controller" and truth["window_s"][0] == 0.0
    resets = log["time_s"][np.flatnonzero(np.diff(log["phase"]) < -0.5) + 1]
    strikes = np.array([c["heel_strike_s"] for c in truth["analysed_cycles"]])
    lag = np.array([resets[resets >= s].min() - s for s in strikes]) - truth["controller"]["heel_strike_latency_s"]
    assert lag.min() >= -1e-9 and lag.max() < 0.005 + 1e-9       # detection rounds up to the next 200 Hz sample
