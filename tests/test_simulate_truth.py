"""Tests of the committed simulated data (raw/) against its ground truth (tests/data/truth/).

The truth times must be on the clock the truth names (``clock``), and the logged
controller parameters must be the values of :mod:`gaitstats.impedance.published`, so the
pipeline's results can be compared with the truth without corrections.
"""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gaitstats.impedance import published
from gaitstats.workflow import steps as pipeline
from gaitstats.config import load_config
from gaitstats.manifest import load_subject

ROOT = Path(__file__).parent.parent
RAW = ROOT / "raw"
TRUTH = ROOT / "tests" / "data" / "truth"
SAMPLE_S = 1.0 / 200.0          # controller log period
EPS_S = 1e-9                    # float slack on times written to 3 decimals

pytestmark = pytest.mark.skipif(not (RAW / "AB01" / "subject.yaml").exists(), reason="raw/ not generated")


def _truth(subject, trial):
    return json.loads((TRUTH / subject / f"{trial}.json").read_text())


def _log(subject, trial):
    return pd.read_csv(RAW / subject / "controller" / f"{trial}.csv.gz")


@pytest.fixture(scope="module")
def set_events():
    """Pipeline events (ingest, filter, detect) of the four controller-only AB01 trials."""
    config = load_config(ROOT / "config" / "config.yaml")
    subject = load_subject(RAW, "AB01", studies=config["studies"])
    out = {}
    for name in "ABCD":
        signals, grf, report, _ = pipeline.ingest_trial(subject, subject.trial(f"set_{name}"), config)
        signals, grf = pipeline.filter_trial(signals, grf, report, config)
        out[name] = (report, pipeline.detect_trial_events(signals, grf, report, config))
    return out


def _nearest(found, expected):
    """For each expected time, the found time nearest to it."""
    found = np.asarray(found)
    return found[np.abs(found[None, :] - np.asarray(expected)[:, None]).argmin(axis=1)]


@pytest.mark.parametrize("name", list("ABCD"))
def test_controller_only_truth_is_on_the_log_clock(name):
    truth, log = _truth("AB01", f"set_{name}"), _log("AB01", f"set_{name}")
    assert truth["clock"] == "controller"
    start, end = truth["window_s"]
    assert start == 0.0                                                    # the log's first sample
    last = log["time_s"].iloc[-1]
    assert last + SAMPLE_S - EPS_S <= end < last + 2 * SAMPLE_S + EPS_S   # the log holds whole samples before end
    # every phase reset of the log follows a truth heel strike by the latency (+ < 1 sample)
    resets = log["time_s"].to_numpy()[np.flatnonzero(np.diff(log["phase"]) < -0.5) + 1]
    strikes = np.array(truth["events"]["right"]["heel_strike_s"])
    lag = resets - _nearest(strikes, resets)
    latency = truth["controller"]["heel_strike_latency_s"]
    assert np.all(lag >= latency - EPS_S) and np.all(lag < latency + SAMPLE_S + EPS_S)


@pytest.mark.parametrize("name", list("ABCD"))
def test_pipeline_heel_strikes_match_truth_within_one_controller_sample(set_events, name):
    report, events = set_events[name]
    truth = _truth("AB01", f"set_{name}")
    assert report["clock"] == "controller" and (events["source"] == "controller").all()
    found = events.loc[events["kind"] == "heel_strike", "time_s"].to_numpy()
    expected = np.array(truth["events"]["right"]["heel_strike_s"])
    assert found.size == expected.size
    # the heel sensor rises at the controller's detection: the documented latency, then
    # rounded up to the next 200 Hz sample, so 0 <= lag - latency < one sample
    lag = _nearest(found, expected) - expected - truth["controller"]["heel_strike_latency_s"]
    assert lag.min() >= -EPS_S and lag.max() < SAMPLE_S + EPS_S


# The controller enters swing (state 0) at phase 0.63 of the previous detected stride,
# counted from its delayed heel-strike detection; the simulated toe-off (10 % BW) is at
# about 0.61 of the current stride.  Latency (10-15 ms) + 0.02 stride (~30 ms) + the
# stride-to-stride variation (1.2 % SD, ~+-25 ms) stay below 80 ms (5.5 % of a 1.45 s
# stride); the state machine does not track the true toe-off (thesis section 4.7).
TOE_OFF_TOLERANCE_S = 0.080


@pytest.mark.parametrize("name", list("ABCD"))
def test_pipeline_toe_offs_match_truth_within_the_stated_tolerance(set_events, name):
    _, events = set_events[name]
    truth = _truth("AB01", f"set_{name}")
    found = events.loc[events["kind"] == "toe_off", "time_s"].to_numpy()
    expected = np.array(truth["events"]["right"]["toe_off_s"])
    assert found.size == expected.size
    np.testing.assert_allclose(_nearest(found, expected), expected, atol=TOE_OFF_TOLERANCE_S, rtol=0)


def _expected_parameters(scheme, joint, phase, *, mass_kg, set_name=None, slope_deg=0.0):
    if scheme == "level_set":
        return published.level_set_parameters(set_name, phase, tuned=True)
    if scheme == "continuous":
        return published.continuous_parameters(joint, phase)
    if scheme == "discrete":
        return published.discrete_parameters(joint, phase, mass_kg=mass_kg)
    return published.slope_parameters(joint, phase, slope_deg=slope_deg, mass_kg=mass_kg)


def _expected_state(scheme, phase, *, set_name=None, slope_deg=0.0):
    if scheme == "level_set":
        return published.level_set_state(set_name, phase)
    if scheme == "slope":
        return published.slope_state(phase, slope_deg=slope_deg)
    return published.level_set_state("A", phase)


@pytest.mark.parametrize(("subject", "trial"), [("AB01", "set_A"), ("AMP01", "disc_01"), ("AMP01", "cont_01"),
                                                ("AMP01", "ampro_p05"), ("AB02", "slope_m10"),
                                                ("AB02", "slope_p10")])
def test_logged_stiffness_damping_and_state_are_the_controller_values(subject, trial):
    truth, log = _truth(subject, trial), _log(subject, trial)
    manifest = yaml.safe_load((RAW / subject / "subject.yaml").read_text())
    scheme, conditions = truth["scheme"], truth["conditions"]
    keys = {"set_name": conditions.get("set"), "slope_deg": float(conditions.get("slope_deg", 0.0))}
    phase = log["phase"].to_numpy()
    np.testing.assert_array_equal(log["state"], _expected_state(scheme, phase, **keys))
    joints = [j for j in published.JOINTS if f"{j}_stiffness_Nm_per_rad" in log]
    for joint in joints:
        K, D, _ = _expected_parameters(scheme, joint, phase, mass_kg=manifest["mass_kg"], **keys)
        # the log keeps 4 (K) and 5 (D) decimals of the value at the logged phase: nothing clipped
        np.testing.assert_allclose(log[f"{joint}_stiffness_Nm_per_rad"], K, atol=0.5e-4 + 1e-9, rtol=0)
        np.testing.assert_allclose(log[f"{joint}_damping_Nms_per_rad"], D, atol=0.5e-5 + 1e-10, rtol=0)
        tau = log[f"{joint}_stiffness_Nm_per_rad"] * (log[f"{joint}_angle_rad"] - log[f"{joint}_ref_angle_rad"]) + (
            log[f"{joint}_damping_Nms_per_rad"] * log[f"{joint}_velocity_rad_s"])
        np.testing.assert_allclose(log[f"{joint}_torque_Nm"], tau, atol=0.5e-6 + 1e-9)  # torque to 6 decimals


def test_negative_published_damping_is_logged_unclipped():
    # section 3.3.3 knee scalars on table A.3: d_0 = 66 * -0.6 * 0.001 = -0.0396 N*m*s/rad in swing
    log = _log("AMP01", "disc_01")
    swing = log["state"] == 0
    np.testing.assert_allclose(log.loc[swing, "knee_damping_Nms_per_rad"], -0.0396, atol=0.5e-5)
