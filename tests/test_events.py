"""Tests for gaitstats.signals.events: heel strikes and toe-offs from belt loads and the heel sensor."""

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.signals.events import (
    EVENT_COLUMNS,
    belt_events,
    contact_intervals,
    controller_events,
    estimate_body_weight_N,
    identify_prosthetic_belt,
    controller_toe_offs,
    phase_reset_times_s,
)
from gaitstats.signals.filtering import butterworth_lowpass

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared"
FUKUCHI = SHARED / "data" / "reference" / "fukuchi2018"
TREADMILL_C3D = SHARED / "data" / "c3d" / "treadmill_events.c3d"
FS = 1000.0
BW = 700.0
STANCE = 0.62


def _hump(t, *, shift_s=0.1, stride_s=1.0):
    phase = (t - shift_s) % stride_s
    return np.where(phase < STANCE, 1.1 * BW * np.sin(np.pi * phase / STANCE), 0.0)


def test_belt_events_at_analytic_instants():
    t = np.arange(0.0, 5.0, 1 / FS)
    events = belt_events(t, _hump(t), body_weight_N=BW)
    assert tuple(events.columns) == EVENT_COLUMNS
    strikes = events.loc[events["kind"] == "heel_strike", "time_s"].to_numpy()
    offs = events.loc[events["kind"] == "toe_off", "time_s"].to_numpy()
    # 1.1 BW sin(pi x / stance) crosses 20 N and 10 % BW at these phases
    onset = STANCE / np.pi * np.arcsin(20.0 / (1.1 * BW))
    toe_off = STANCE - STANCE / np.pi * np.arcsin(0.10 / 1.1)
    np.testing.assert_allclose(strikes, 0.1 + np.arange(5) + onset, atol=1.5 / FS)  # first sample past
    np.testing.assert_allclose(offs, 0.1 + np.arange(5) + toe_off, atol=1.5 / FS)
    assert (events["sample"] == np.round(events["time_s"] * FS)).all()


def test_belt_events_ignore_chatter():
    t = np.arange(0.0, 5.0, 1 / FS)
    fz = _hump(t)
    fz[(t > 0.3) & (t < 0.33)] = 10.0    # 30 ms dropout in stance: not a swing
    fz[(t > 0.85) & (t < 0.9)] = 200.0   # 50 ms blip in swing: not a contact
    events = belt_events(t, fz, body_weight_N=BW)
    assert (events["kind"] == "heel_strike").sum() == 5
    assert (events["kind"] == "toe_off").sum() == 5


def test_contact_at_recording_edges_has_no_edge_event():
    t = np.arange(0.0, 2.0, 1 / FS)
    events = belt_events(t, _hump(t, shift_s=-0.3), body_weight_N=BW)  # loaded at t = 0
    assert events["kind"].tolist() == ["toe_off", "heel_strike", "toe_off", "heel_strike"]


def test_toe_off_threshold_follows_body_weight_fraction():
    t = np.arange(0.0, 3.0, 1 / FS)
    fz = _hump(t)
    late = belt_events(t, fz, body_weight_N=BW, toe_off_fraction_of_body_weight=0.05)
    early = belt_events(t, fz, body_weight_N=BW, toe_off_fraction_of_body_weight=0.20)
    offs = lambda e: e.loc[e["kind"] == "toe_off", "time_s"].to_numpy()  # noqa: E731
    assert (offs(late) > offs(early)).all()


def test_heel_strike_threshold_above_toe_off_threshold_is_refused():
    t = np.arange(0.0, 1.0, 1 / FS)
    with pytest.raises(GaitDataError, match="above the toe-off threshold 70 N"):
        belt_events(t, _hump(t), body_weight_N=BW, heel_strike_threshold_N=100.0)


def test_belt_events_refuse_nan():
    t = np.arange(0.0, 1.0, 1 / FS)
    fz = _hump(t)
    fz[5] = np.nan
    with pytest.raises(GaitDataError, match="NaN"):
        belt_events(t, fz, body_weight_N=BW)


def test_controller_heel_strikes_debounced():
    t = np.arange(0.0, 3.0, 1 / 200)
    contact = ((t % 1.0) < 0.35).astype(int)
    contact[np.flatnonzero(np.isclose(t, 1.01))] = 0  # sensor bounce 10 ms after strike
    contact[np.flatnonzero(np.isclose(t, 0.7))] = 1   # a 5 ms blip in swing
    events = controller_events(t, contact)
    np.testing.assert_allclose(events["time_s"], [1.0, 2.0])  # t = 0 is an edge, not a strike
    assert set(events["belt"]) == {"controller"}


def test_estimate_body_weight_from_two_belts():
    t = np.arange(0.0, 10.0, 1 / FS)
    # two belts with stance shifted by half a stride; scale so the mean total is exactly BW
    total = _hump(t) + _hump(t, shift_s=0.6)
    scale = BW / total.mean()
    assert estimate_body_weight_N(t, [scale * _hump(t), scale * _hump(t, shift_s=0.6)]) == \
        pytest.approx(BW)


def test_identify_prosthetic_belt_by_matching_heel_strikes():
    rng = np.random.default_rng(7)
    strides = rng.normal(1.1, 0.025, 40)
    belt1 = 3.0 + np.cumsum(strides)
    belt2 = belt1[:-1] + strides[1:] * rng.normal(0.5, 0.03, 39)  # asymmetric, variable steps
    controller = belt2 + 42.0 + rng.normal(0.0, 0.004, belt2.size)
    found = identify_prosthetic_belt(controller, {"belt1": belt1, "belt2": belt2})
    assert found.belt == "belt2"
    assert found.alignment.offset_s == pytest.approx(42.0, abs=3e-3)
    assert found.alignment.residual_rms_s < found.candidates["belt1"].residual_rms_s / 3


def test_identify_prosthetic_belt_with_known_offset():
    rng = np.random.default_rng(8)
    belt1 = np.cumsum(rng.normal(1.0, 0.02, 30))
    belt2 = belt1 + 0.5
    found = identify_prosthetic_belt(belt1 + 5.0, {"belt1": belt1, "belt2": belt2},
                                     time_offset_s=5.0)
    assert found.belt == "belt1"
    assert found.alignment.offset_s == pytest.approx(5.0, abs=1e-9)
    assert isinstance(found.candidates["belt2"], str)  # nothing matches near the known offset


def test_identify_prosthetic_belt_fails_without_matches():
    with pytest.raises(GaitDataError, match="prosthetic belt is unknown"):
        identify_prosthetic_belt([1.0, 2.0, 3.0, 4.0], {"belt1": [10.5], "belt2": []})


def test_phase_resets_are_the_controllers_heel_strike_detections():
    time = np.arange(0.0, 3.0, 0.005)
    phase = (time / 1.1) % 1.0          # a stride of 1.1 s
    np.testing.assert_allclose(phase_reset_times_s(time, phase), [1.1, 2.2], atol=0.005)


def test_controller_toe_offs_are_the_first_swing_samples():
    state = np.array([0, 1, 1, 2, 0, 0, 1, 2, 2, 0])   # starts in swing: no toe-off at sample 0
    out = controller_toe_offs(np.arange(10) * 0.005, state)
    assert out["sample"].tolist() == [4, 9]
    assert set(out["kind"]) == {"toe_off"} and set(out["belt"]) == {"controller"}
    np.testing.assert_allclose(out["time_s"], [0.02, 0.045])


# --- real data -------------------------------------------------------------------------


def _fukuchi(trial):
    data = pd.read_csv(FUKUCHI / f"WBDS04walk{trial}grf.txt", sep="\t")
    time = (data["Time"].to_numpy() - 1) / 300.0  # sample number at 300 Hz (README)
    vertical = {b: butterworth_lowpass(data[f"Fy{b}"].to_numpy(), sampling_rate_hz=300.0,
                                       cutoff_hz=20.0) for b in "12"}  # y is vertical
    return time, vertical


@pytest.mark.skipif(not FUKUCHI.exists(), reason="shared/data/reference/fukuchi2018 not available")
@pytest.mark.parametrize("trial, stride_s", [("T05", 1.01), ("T06", 0.95), ("T07", 0.91),
                                             ("T08", 0.88)])
def test_fukuchi_contacts_and_strides(trial, stride_s):
    time, vertical = _fukuchi(trial)
    body_weight = estimate_body_weight_N(time, vertical.values())
    for belt, fz in vertical.items():
        events = belt_events(time, fz, body_weight_N=body_weight, belt=belt)
        strikes = events.loc[events["kind"] == "heel_strike", "time_s"].to_numpy()
        offs = events.loc[events["kind"] == "toe_off", "time_s"].to_numpy()
        assert 29 <= max(strikes.size, offs.size) <= 34  # README: 29 to 34 contacts per belt
        strides = np.diff(strikes)
        assert np.median(strides) == pytest.approx(stride_s, abs=0.015)  # README strides
        assert strides.min() > 0.9 * stride_s  # no spurious stride


@pytest.mark.skipif(not FUKUCHI.exists(), reason="shared/data/reference/fukuchi2018 not available")
def test_fukuchi_t05_belt2_spurious_stride_needs_minimum_durations():
    time, vertical = _fukuchi("T05")
    raw = contact_intervals(vertical["2"], sampling_rate_hz=300.0, threshold_N=100.0,
                            min_contact_s=0.0, min_swing_s=0.0)
    gaps_s = (raw[1:, 0] - raw[:-1, 1]) / 300.0
    assert gaps_s.min() < 0.05  # README: one spurious 0.03 s "stride" at 100 N
    clean = contact_intervals(vertical["2"], sampling_rate_hz=300.0, threshold_N=100.0)
    assert ((clean[1:, 0] - clean[:-1, 1]) / 300.0).min() > 0.3
    # the 0.03 s gap is bridged and a 17 ms blip at the very start is dropped
    assert len(clean) == len(raw) - 2


def _nexus_agreement(detected_s, nexus_s, *, tolerance_s):
    """Number of Nexus events with a detected event within tolerance, and the differences."""
    differences = np.array([detected_s[np.argmin(np.abs(detected_s - t))] - t for t in nexus_s])
    return int((np.abs(differences) <= tolerance_s).sum()), differences


@pytest.mark.skipif(not TREADMILL_C3D.exists(), reason="shared treadmill_events.c3d not available")
def test_treadmill_c3d_events_agree_with_nexus():
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.treadmill import belts_from_c3d

    trial = read_c3d(TREADMILL_C3D)
    grf = belts_from_c3d(trial)
    vertical = {b.name: butterworth_lowpass(b.vertical_N, sampling_rate_hz=grf.rate_hz_measured,
                                            cutoff_hz=20.0) for b in grf.belts}
    body_weight = estimate_body_weight_N(grf.time_s, vertical.values())
    nexus = pd.DataFrame(list(trial.events), columns=["context", "label", "time_s"])
    two_frames = 2.0 / trial.point_rate_hz
    agreement = {}
    for belt, side in (("belt1", "Left"), ("belt2", "Right")):  # README: plate 1 is left
        events = belt_events(grf.time_s, vertical[belt], body_weight_N=body_weight, belt=belt)
        for kind, label in (("heel_strike", "Foot Strike"), ("toe_off", "Foot Off")):
            detected = events.loc[events["kind"] == kind, "time_s"].to_numpy()
            marked = nexus.loc[(nexus["context"] == side) & (nexus["label"] == label),
                               "time_s"].to_numpy()
            agreement[belt, kind] = (*_nexus_agreement(detected, marked, tolerance_s=two_frames),
                                     marked.size)
    # Heel strikes: within 2 frames (median 5-8 ms, detected first); the misses are steps
    # where the other foot also loads this belt (cross-over), which a belt force cannot split.
    assert agreement["belt1", "heel_strike"][0] >= 10  # of 11
    assert agreement["belt2", "heel_strike"][0] >= 10  # of 11
    # Toe-offs at 10 % BW agree with Nexus' Foot Off within 2 frames on the clean steps;
    # on cross-over steps the belt stays loaded by the other foot for 0.1-0.35 s longer.
    assert agreement["belt1", "toe_off"][0] >= 5   # of 11
    assert agreement["belt2", "toe_off"][0] >= 8   # of 10
    for _n, differences, _ in agreement.values():
        close = np.abs(differences) <= two_frames
        assert np.median(np.abs(differences[close])) <= 0.008  # typically 5-8 ms


@pytest.mark.skipif(not TREADMILL_C3D.exists(), reason="shared treadmill_events.c3d not available")
def test_treadmill_c3d_left_belt_identified_from_nexus_strikes():
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.treadmill import belts_from_c3d

    trial = read_c3d(TREADMILL_C3D)
    grf = belts_from_c3d(trial)
    strikes = {}
    for belt in grf.belts:
        fz = butterworth_lowpass(belt.vertical_N, sampling_rate_hz=1000.0, cutoff_hz=20.0)
        events = belt_events(grf.time_s, fz, body_weight_N=550.0, belt=belt.name)
        strikes[belt.name] = events.loc[events["kind"] == "heel_strike", "time_s"].to_numpy()
    # stand-in for a controller on the left leg: Nexus' left strikes on a clock 3.7 s ahead
    left = np.array([t for c, label, t in trial.events if c == "Left" and label == "Foot Strike"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", GaitDataWarning)
        found = identify_prosthetic_belt(left + 3.7, strikes, max_offset_s=10.0)
    assert found.belt == "belt1"
    assert found.alignment.offset_s == pytest.approx(3.7, abs=0.01)


def test_contact_cut_by_the_end_keeps_its_heel_strike():
    t = np.arange(0.0, 1.2, 1 / FS)  # the second contact starts at 1.1 s: 0.1 s recorded
    events = belt_events(t, _hump(t), body_weight_N=BW)
    assert events["kind"].tolist() == ["heel_strike", "toe_off", "heel_strike"]


def test_identify_prosthetic_belt_warns_when_belts_fit_alike():
    belt1 = np.arange(20) * 1.0
    belt2 = belt1 + 0.5
    with pytest.warns(GaitDataWarning, match="prosthetic belt uncertain"):
        identify_prosthetic_belt(belt1 + 3.0, {"belt1": belt1, "belt2": belt2})


# --- simulated data with ground truth (gaitstats simulate) ---------------------------------

ROOT = Path(__file__).resolve().parents[1]
#: (raw folder, truth folder) pairs written by `gaitstats simulate`, tiny set first.
SIMULATED = [(ROOT / "tests" / "data" / "raw", ROOT / "tests" / "data" / "truth_tiny"),
             (ROOT / "raw", ROOT / "tests" / "data" / "truth")]


def _simulated_trials(kinds):
    """Yield (manifest, trial entry, truth, raw subject folder) for trials with these files."""
    import json

    import yaml

    for raw, truth_dir in SIMULATED:
        if not truth_dir.is_dir():
            continue
        for path in sorted(truth_dir.glob("*/*.json")):
            truth = json.loads(path.read_text())
            manifest_path = raw / truth.get("subject", "") / "subject.yaml"
            if "events" not in truth or not manifest_path.exists():
                continue
            manifest = yaml.safe_load(manifest_path.read_text())
            entry = next((t for t in manifest["trials"] if t["id"] == truth["trial"]), None)
            if entry and all(kind in entry["files"] for kind in kinds):
                yield manifest, entry, truth, manifest_path.parent


def _first_simulated(kinds, *, sync=None):
    for item in _simulated_trials(kinds):
        if sync is None or bool(item[2].get("sync_channel")) == sync:
            return item
    pytest.skip(f"no simulated trial with {kinds} and ground truth (run gaitstats simulate)")


def _capture_strikes_and_events(manifest, entry, folder):
    """Belt events of a simulated trial: from the treadmill CSV, else from the C3D plates."""
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.treadmill import belts_from_c3d, read_treadmill_csv

    if "treadmill" in entry["files"]:
        grf = read_treadmill_csv(folder / entry["files"]["treadmill"])
    else:
        grf = belts_from_c3d(read_c3d(folder / entry["files"]["c3d"]))
    body_weight = manifest["mass_kg"] * 9.80665
    events = {}
    for belt in grf.belts:
        fz = butterworth_lowpass(belt.vertical_N, sampling_rate_hz=grf.rate_hz_measured,
                                 cutoff_hz=20.0)
        events[belt.name] = belt_events(grf.time_s, fz, body_weight_N=body_weight, belt=belt.name)
    return grf, events


def _assert_events_match_truth(events, truth, window_s):
    for belt, side in (("belt1", "left"), ("belt2", "right")):  # simulator: belt 1 = left foot
        for kind, key, tolerance in (("heel_strike", "heel_strike_s", 0.012),
                                     ("toe_off", "toe_off_s", 0.003)):
            detected = events[belt].loc[events[belt]["kind"] == kind, "time_s"].to_numpy()
            # events within min_contact_s of the recording edges belong to cut contacts
            expected = np.array([t for t in truth["events"][side][key]
                                 if window_s[0] + 0.2 < t < window_s[1] - 0.2])
            assert detected.size >= expected.size
            nearest = np.abs(detected[None, :] - expected[:, None]).min(axis=1)
            # heel strike: belt onset at 20 N lags the true load start by 5-9 ms;
            # toe-off: the 10 % BW crossing of the 20 Hz-filtered force, within 2 ms
            assert nearest.max() <= tolerance, (belt, kind, nearest.max())


def test_simulated_treadmill_events_recover_truth():
    manifest, entry, truth, folder = _first_simulated(("treadmill",))
    grf, events = _capture_strikes_and_events(manifest, entry, folder)
    _assert_events_match_truth(events, truth, (grf.time_s[0], grf.time_s[-1]))


def test_simulated_c3d_events_recover_truth():
    manifest, entry, truth, folder = _first_simulated(("c3d", "controller_log"))
    grf, events = _capture_strikes_and_events(manifest, entry, folder)
    _assert_events_match_truth(events, truth, (grf.time_s[0], grf.time_s[-1]))


@pytest.mark.parametrize("kinds", [("treadmill", "controller_log"), ("c3d", "controller_log")])
def test_simulated_prosthetic_belt_and_offset_recovered(kinds):
    from gaitstats.io.prosthesis_log import read_controller_log

    manifest, entry, truth, folder = _first_simulated(kinds)
    _, events = _capture_strikes_and_events(manifest, entry, folder)
    log = read_controller_log(folder / entry["files"]["controller_log"])
    controller = controller_events(log.time_s, log.heel_contact)["time_s"].to_numpy()
    strikes = {belt: table.loc[table["kind"] == "heel_strike", "time_s"].to_numpy()
               for belt, table in events.items()}
    found = identify_prosthetic_belt(controller, strikes)
    assert found.belt == f"belt{truth['prosthetic_belt']}"
    # the controller dates heel strike 10 ms late (truth heel_strike_latency_s) and up to
    # one 5 ms sample later; the belt onset is 5-9 ms late: net bias a few ms
    assert found.alignment.offset_s == pytest.approx(truth["controller"]["time_offset_s"],
                                                     abs=0.008)


def test_simulated_toe_off_instants_and_cycles():
    from gaitstats.signals.cycles import cycle_table

    manifest, entry, truth, folder = _first_simulated(("c3d", "controller_log"))
    _, events = _capture_strikes_and_events(manifest, entry, folder)
    prosthetic = events[f"belt{truth['prosthetic_belt']}"]
    table = cycle_table(prosthetic.loc[prosthetic["kind"] == "heel_strike", "time_s"],
                        toe_offs_s=prosthetic.loc[prosthetic["kind"] == "toe_off", "time_s"])
    expected = pd.DataFrame(truth["analysed_cycles"])
    assert len(table) >= truth["n_cycles"]
    nearest = np.abs(table["toe_off_s"].to_numpy()[None, :]
                     - expected["toe_off_s"].to_numpy()[:, None]).min(axis=1)
    assert nearest.max() <= 0.003  # toe-off instants (the Lyapunov points) within 3 ms
