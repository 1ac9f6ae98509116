"""Tests for gaitstats.signals.alignment: controller <-> C3D clock offset."""

from pathlib import Path

import numpy as np
import pytest
from conftest import SIMULATED, simulated_c3d_trials

from gaitstats.signals.alignment import estimate_clock_offset, offset_from_sync, sync_rising_edges
from gaitstats.errors import GaitDataError


def _walk(rng, n=40, stride_s=1.05, stride_sd_s=0.02, start_s=2.0):
    """Heel strikes of one foot with stride-to-stride variability."""
    return start_s + np.cumsum(rng.normal(stride_s, stride_sd_s, n))


def test_recovers_known_offset_with_jitter():
    rng = np.random.default_rng(1)
    c3d = _walk(rng)
    controller = c3d + 7.321 + rng.normal(0.0, 0.003, c3d.size)  # 3 ms sensor jitter
    fit = estimate_clock_offset(controller, c3d)
    # median of 40 differences with 3 ms jitter: error well below 2 ms
    assert fit.offset_s == pytest.approx(7.321, abs=2e-3)
    assert fit.n_matched == 40
    assert fit.residual_rms_s == pytest.approx(0.003, abs=0.0015)
    np.testing.assert_allclose(fit.to_c3d_time(controller), c3d, atol=0.015)


def test_longer_controller_log_with_missing_and_extra_events():
    rng = np.random.default_rng(2)
    strikes = _walk(rng, n=80)                  # the controller logs the whole session
    c3d = strikes[20:50]                         # the C3D captures 30 of them
    controller = np.delete(strikes, [3, 33]) + rng.normal(0.0, 0.004, 78) - 12.5
    controller = np.sort(np.append(controller, [controller[10] + 0.3]))  # a spurious edge
    fit = estimate_clock_offset(controller, c3d)
    assert fit.offset_s == pytest.approx(-12.5, abs=3e-3)
    assert fit.n_matched == 29                  # one of the 30 was missed by the heel sensor


def test_refuses_when_too_few_events_match():
    rng = np.random.default_rng(3)
    with pytest.raises(GaitDataError, match="need at least 3"):
        estimate_clock_offset([1.0, 2.0], _walk(rng))


def test_refuses_unrelated_event_trains():
    rng = np.random.default_rng(4)
    controller = np.sort(rng.uniform(0.0, 60.0, 40))
    c3d = np.sort(rng.uniform(0.0, 60.0, 40))
    with pytest.raises(GaitDataError, match="cannot align the clocks|do not line up"):
        estimate_clock_offset(controller, c3d, match_tolerance_s=0.02, min_matched=10,
                              max_residual_rms_s=0.005)


def test_refuses_large_residual():
    rng = np.random.default_rng(5)
    c3d = _walk(rng)
    controller = c3d + 1.0 + rng.normal(0.0, 0.03, c3d.size)  # 30 ms jitter
    with pytest.raises(GaitDataError, match="ms apart"):
        estimate_clock_offset(controller, c3d, match_tolerance_s=0.15, max_residual_rms_s=0.01)


def test_sync_pulse_single_edge():
    t_c = np.arange(0.0, 10.0, 1 / 200)
    t_3 = np.arange(0.0, 12.0, 1 / 1000)
    pulse_c = ((t_c >= 4.2) & (t_c < 4.4)).astype(float)
    pulse_3 = 5.0 * ((t_3 >= 6.0) & (t_3 < 6.2))  # volts
    edges = sync_rising_edges(t_c, pulse_c, interpolate=False)
    fit = offset_from_sync(edges, t_3, pulse_3)
    # controller 4.2 s = C3D 6.0 s; the C3D edge is interpolated within its 1 ms sample
    assert fit.offset_s == pytest.approx(-1.8, abs=1e-3)
    assert fit.method == "sync" and fit.n_matched == 1


def test_sync_rising_edges_interpolates():
    t = np.arange(0.0, 1.0, 0.1)
    x = np.array([0, 0, 0, 0.25, 1, 1, 0, 0, 1, 1], float)
    np.testing.assert_allclose(sync_rising_edges(t, x, threshold=0.5), [0.3 + 0.1 / 3, 0.75])


def test_sync_refuses_flat_channel():
    t = np.arange(0.0, 1.0, 0.01)
    with pytest.raises(GaitDataError, match="C3D sync pulse has no rising edge"):
        offset_from_sync([0.5], t, np.zeros_like(t))


def test_sync_rising_edges_of_a_flag_is_the_setting_sample():
    t = np.arange(0.0, 1.0, 0.1)
    flag = np.array([0, 0, 1, 1, 0, 0, 0, 1, 1, 1])
    np.testing.assert_allclose(sync_rising_edges(t, flag, interpolate=False), [0.2, 0.7])


def test_periodic_events_warn_that_the_offset_is_ambiguous():
    from gaitstats.errors import GaitDataWarning

    c3d = np.arange(30) * 1.0          # a metronome: shifts by whole strides fit as well
    controller = np.arange(-10, 40) * 1.0 + 0.25
    with pytest.warns(GaitDataWarning, match="ambiguous"):
        estimate_clock_offset(controller, c3d)


# --- simulated data with ground truth (gaitstats simulate) ---------------------------------

ROOT = Path(__file__).resolve().parents[1]
#: (raw folder, truth folder) pairs written by `gaitstats simulate`, tiny set first.


def _simulated_sync_trial():
    import json

    import yaml

    for raw, truth_dir in SIMULATED:
        for path in sorted(truth_dir.glob("*/*.json")) if truth_dir.is_dir() else ():
            truth = json.loads(path.read_text())
            manifest_path = raw / truth.get("subject", "") / "subject.yaml"
            if not truth.get("sync_channel") or not manifest_path.exists():
                continue
            manifest = yaml.safe_load(manifest_path.read_text())
            entry = next(t for t in manifest["trials"] if t["id"] == truth["trial"])
            return entry, truth, manifest_path.parent
    pytest.skip("no simulated trial with a sync channel and ground truth (gaitstats simulate)")


def test_simulated_sync_pulse_recovers_the_offset():
    from gaitstats.signals.events import controller_events
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.prosthesis_log import read_controller_log

    entry, truth, folder = _simulated_sync_trial()
    trial = read_c3d(folder / entry["files"]["c3d"])
    log = read_controller_log(folder / entry["files"]["controller_log"])
    # the simulated controller sends its pulse at each heel-strike detection
    detections = controller_events(log.time_s, log.heel_contact)["time_s"]
    fit = offset_from_sync(detections, trial.analog_time_s, trial.analogs[truth["sync_channel"]])
    # pulse edges interpolated within a 1 ms analog sample
    assert fit.offset_s == pytest.approx(truth["controller"]["time_offset_s"], abs=1e-3)
    assert fit.n_matched >= truth["n_cycles"]


# --- refinement by a signal seen on both clocks (joint angle) ---------------------------------

def _gait_angle(t, stride_s=1.1):
    """A gait-like ankle angle, rad: a few harmonics of the stride frequency."""
    w = 2 * np.pi * t / stride_s
    return (0.12 * np.sin(w) + 0.06 * np.sin(2 * w + 0.7) + 0.025 * np.sin(3 * w + 1.9)
            + 0.01 * np.sin(5 * w + 0.3))


def _two_clocks(offset_s=2.0213, *, bias=0.05, scale=1.0, noise=0.0, seed=0, duration_s=40.0):
    """Controller at 200 Hz, capture at 100 Hz; controller time = capture time + offset."""
    rng = np.random.default_rng(seed)
    t_cap = np.arange(0.0, duration_s, 0.01)
    t_ctrl = np.arange(-3.0, duration_s + 3.0, 0.005) + offset_s + 0.0013   # its own sample phase
    x_ctrl = _gait_angle(t_ctrl - offset_s)
    y_cap = bias + scale * _gait_angle(t_cap) + noise * rng.normal(size=t_cap.size)
    return t_ctrl, x_ctrl, t_cap, y_cap


@pytest.mark.parametrize("start_error_s", [0.007, -0.012, 0.0, 0.0186])
def test_signal_refinement_recovers_the_shift_with_constant_offset(start_error_s):
    from gaitstats.signals.alignment import refine_offset_by_signal

    t_ctrl, x_ctrl, t_cap, y_cap = _two_clocks(bias=0.087)   # 5 deg marker-placement offset
    fit = refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, y_cap, initial_offset_s=2.0213 + start_error_s)
    assert abs(fit.offset_s - 2.0213) < 1e-4               # sub-sample: < 0.1 ms
    assert fit.bias == pytest.approx(0.087, abs=1e-3) and fit.scale == pytest.approx(1.0, abs=1e-3)
    assert fit.method == "joint angle" and fit.n_samples > 3000
    assert fit.residual_rms < 1e-3 and fit.r_squared > 0.999
    assert fit.shift_s == pytest.approx(fit.offset_s - fit.initial_offset_s)
    np.testing.assert_allclose(fit.to_c3d_time(fit.to_controller_time(t_cap)), t_cap)
    assert list(fit.cost.columns) == ["offset_s", "residual_rms"]


def test_signal_refinement_with_scale_noise_and_gaps():
    from gaitstats.signals.alignment import refine_offset_by_signal

    t_ctrl, x_ctrl, t_cap, y_cap = _two_clocks(bias=-0.03, scale=0.93, noise=np.deg2rad(0.5))
    y_cap[1000:1150] = np.nan                                # a marker gap
    x_ctrl = x_ctrl.copy()
    x_ctrl[3000:3010] = np.nan                               # a dropped log packet
    fit = refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, y_cap, initial_offset_s=2.0213 + 0.007)
    assert abs(fit.offset_s - 2.0213) < 2e-4
    assert fit.scale == pytest.approx(0.93, abs=0.01)
    assert fit.n_samples < t_cap.size - 150
    assert fit.residual_rms == pytest.approx(np.deg2rad(0.5), rel=0.1)


def test_signal_refinement_fixed_scale():
    from gaitstats.signals.alignment import refine_offset_by_signal

    t_ctrl, x_ctrl, t_cap, y_cap = _two_clocks(offset_s=-12.5, bias=0.2)
    fit = refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, y_cap, initial_offset_s=-12.51, fit_scale=False)
    assert abs(fit.offset_s + 12.5) < 1e-4 and fit.scale == 1.0 and fit.bias == pytest.approx(0.2, abs=1e-3)


def test_signal_refinement_refuses_a_minimum_at_the_window_edge():
    from gaitstats.signals.alignment import refine_offset_by_signal

    t_ctrl, x_ctrl, t_cap, y_cap = _two_clocks()
    with pytest.raises(GaitDataError, match="no clear minimum.*at the edge"):
        refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, y_cap, initial_offset_s=2.0213 + 0.035)


def test_signal_refinement_refuses_unrelated_signals():
    from gaitstats.signals.alignment import refine_offset_by_signal

    rng = np.random.default_rng(7)
    t_ctrl, x_ctrl, t_cap, _ = _two_clocks()
    with pytest.raises(GaitDataError, match="no clear minimum|do not match"):
        refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, rng.normal(size=t_cap.size), initial_offset_s=2.0213)


def test_signal_refinement_refuses_opposite_signs():
    from gaitstats.signals.alignment import refine_offset_by_signal

    t_ctrl, x_ctrl, t_cap, y_cap = _two_clocks()
    with pytest.raises(GaitDataError, match="do not match.*scale"):
        refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, -y_cap, initial_offset_s=2.0213)


def test_signal_refinement_refuses_too_little_overlap():
    from gaitstats.signals.alignment import refine_offset_by_signal

    t_ctrl, x_ctrl, t_cap, y_cap = _two_clocks()
    y_cap[50:] = np.nan
    with pytest.raises(GaitDataError, match=r"only 50 capture samples.*need 100"):
        refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, y_cap, initial_offset_s=2.0213)
    with pytest.raises(GaitDataError, match="only 0 capture samples"):   # the clocks do not overlap
        refine_offset_by_signal(t_ctrl, x_ctrl, t_cap, _two_clocks()[3], initial_offset_s=100.0)


@pytest.mark.parametrize(("folder", "entry", "truth"), simulated_c3d_trials())
def test_simulated_joint_angle_refinement_removes_the_heel_strike_bias(folder, entry, truth):
    """raw/AMP01 disc_01, cont_01 (and the tiny copies): heel strikes are ~7 ms off, the angle < 1 ms."""
    from gaitstats.config import load_config
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.prosthesis_log import read_controller_log
    from gaitstats.io.treadmill import belts_from_c3d
    from gaitstats.signals.alignment import refine_offset_by_signal
    from gaitstats.signals.events import belt_heel_strikes_s, identify_prosthetic_belt, phase_reset_times_s

    c3d = read_c3d(folder / entry["files"]["c3d"])
    log = read_controller_log(folder / entry["files"]["controller_log"])
    mass = __import__("yaml").safe_load((folder / "subject.yaml").read_text())["mass_kg"]
    # the event settings of config/config.yaml (20 Hz GRF filter, 10 % BW toe-off)
    defaults = load_config(ROOT / "config" / "config.yaml")
    ev = defaults["events"]
    options = {key: ev[key] for key in ("toe_off_fraction_of_body_weight", "heel_strike_threshold_N",
                                        "min_contact_s", "min_swing_s")}
    strikes = belt_heel_strikes_s(belts_from_c3d(c3d), body_weight_N=mass * 9.80665,
                                  cutoff_hz=defaults["filter"]["grf"]["cutoff_hz"],
                                  order=defaults["filter"]["grf"]["order"], **options)
    controller_strikes = phase_reset_times_s(log.time_s, log.data["phase"])
    heel = identify_prosthetic_belt(controller_strikes, strikes).alignment.offset_s
    true = truth["controller"]["time_offset_s"]
    assert 0.003 < heel - true < 0.012                     # the bias this refinement removes

    from gaitstats.signals.kinematics import ankle_angle_from_c3d

    time, angle = ankle_angle_from_c3d(c3d, truth["prosthetic_side"])
    fit = refine_offset_by_signal(log.time_s, log.data["ankle_angle_rad"].to_numpy(), time, angle,
                                  initial_offset_s=heel, source=entry["id"])
    assert fit.offset_s == pytest.approx(true, abs=1e-3)
    assert fit.residual_rms < np.deg2rad(0.1) and fit.scale == pytest.approx(1.0, abs=0.01)
