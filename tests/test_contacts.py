"""Tests for gaitstats.signals.contacts: analytic signals and the Fukuchi et al. (2018) treadmill GRF."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gaitstats.signals.contacts import contact_threshold_N, detect_contacts

FUKUCHI = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "reference" / "fukuchi2018"
FS = 1000.0


def _steps(levels_and_seconds):
    """A piecewise-constant force: [(level_N, duration_s), ...] at 1 kHz."""
    return np.concatenate([np.full(int(round(d * FS)), float(v)) for v, d in levels_and_seconds])


def test_one_step_gives_one_contact_at_its_edges():
    force = _steps([(0, 0.5), (700, 0.6), (0, 0.5)])
    (c,) = detect_contacts(force, sampling_rate_hz=FS)
    assert (c.on_index, c.off_index, c.starts_at_edge, c.ends_at_edge) == (500, 1100, False, False)


def test_default_threshold_is_20_N_without_body_weight():
    assert contact_threshold_N() == 20.0


def test_threshold_is_5_percent_of_body_weight_when_given():
    assert contact_threshold_N(body_weight_N=700.0) == pytest.approx(35.0)


def test_explicit_threshold_wins_over_body_weight():
    assert contact_threshold_N(body_weight_N=700.0, threshold_N=50.0) == 50.0


def test_body_weight_threshold_ignores_a_30_N_offset():
    force = _steps([(30, 0.5), (700, 0.6), (30, 0.5)])
    assert len(detect_contacts(force, sampling_rate_hz=FS, body_weight_N=700.0)) == 1
    assert detect_contacts(force, sampling_rate_hz=FS)[0].starts_at_edge  # 20 N: loaded from sample 0


def test_hysteresis_keeps_noise_around_threshold_from_toggling():
    # 2 N-peak noise about 19 N crosses 20 N often; off-threshold 15 N is never reached.
    rng = np.random.default_rng(0)
    force = _steps([(0, 0.2), (19, 1.0), (0, 0.3)])
    force[200:1200] += rng.uniform(-2.0, 2.0, 1000) + 2.0
    contacts = detect_contacts(force, sampling_rate_hz=FS, min_contact_s=0.0, min_swing_s=0.0)
    assert len(contacts) == 1


def test_short_swing_is_closed():
    force = _steps([(0, 0.3), (600, 0.3), (0, 0.02), (600, 0.3), (0, 0.3)])
    assert len(detect_contacts(force, sampling_rate_hz=FS)) == 1
    assert len(detect_contacts(force, sampling_rate_hz=FS, min_swing_s=0.0)) == 2


def test_short_contact_is_dropped():
    force = _steps([(0, 0.3), (600, 0.05), (0, 0.3)])
    assert detect_contacts(force, sampling_rate_hz=FS) == []


def test_contact_cut_by_recording_end_is_flagged():
    (c,) = detect_contacts(_steps([(0, 0.3), (600, 0.3)]), sampling_rate_hz=FS)
    assert (c.off_index, c.ends_at_edge) == (600, True)


def test_nan_counts_as_unloaded():
    force = _steps([(0, 0.3), (600, 0.3), (0, 0.3)])
    force[300:320] = np.nan
    assert detect_contacts(force, sampling_rate_hz=FS)[0].on_index == 320


def test_duration_in_seconds():
    (c,) = detect_contacts(_steps([(0, 0.3), (600, 0.25), (0, 0.3)]), sampling_rate_hz=FS)
    assert c.duration_s(sampling_rate_hz=FS) == pytest.approx(0.25)


def test_two_dimensional_force_is_rejected():
    with pytest.raises(ValueError, match="one-dimensional"):
        detect_contacts(np.zeros((10, 3)), sampling_rate_hz=FS)


# ---- Fukuchi et al. (2018), WBDS04, dual-belt treadmill, 300 Hz, y vertical --------------------
def _fukuchi_vertical(trial, belt):
    if not FUKUCHI.is_dir():
        pytest.skip(f"shared Fukuchi 2018 data not found at {FUKUCHI}")
    from scipy.signal import butter, filtfilt

    data = np.genfromtxt(FUKUCHI / f"WBDS04walkT0{trial}grf.txt", names=True, delimiter="\t")
    b, a = butter(2, 20.0 / (300.0 / 2.0))  # README: 20 Hz low-pass before the 100 N threshold
    return filtfilt(b, a, data[f"Fy{belt}"])


def test_fukuchi_spurious_stride_appears_without_minimum_durations():
    force = _fukuchi_vertical(5, 2)
    onsets = [c.on_index for c in detect_contacts(force, sampling_rate_hz=300.0, threshold_N=100.0,
                                                  hysteresis_N=0.0, min_contact_s=0.0, min_swing_s=0.0)]
    assert np.diff(onsets).min() / 300.0 < 0.05  # README: one 0.03 s "stride"


@pytest.mark.parametrize("trial", [5, 6, 7, 8])
@pytest.mark.parametrize("belt", [1, 2])
def test_fukuchi_contacts_per_belt_are_29_to_34(trial, belt):
    contacts = detect_contacts(_fukuchi_vertical(trial, belt), sampling_rate_hz=300.0, threshold_N=100.0)
    assert 29 <= len(contacts) <= 34


@pytest.mark.parametrize("trial", [5, 6, 7, 8])
@pytest.mark.parametrize("belt", [1, 2])
def test_fukuchi_strides_between_full_contacts_are_plausible(trial, belt):
    contacts = detect_contacts(_fukuchi_vertical(trial, belt), sampling_rate_hz=300.0, threshold_N=100.0)
    onsets = np.array([c.on_index for c in contacts if not c.starts_at_edge]) / 300.0
    strides = np.diff(onsets)
    assert np.median(strides) == pytest.approx(1.0, abs=0.15)  # README: 0.88 to 1.01 s
    assert strides.min() > 0.3
