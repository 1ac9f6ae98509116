"""Tests for gaitstats.signals.filtering: zero-lag Butterworth low-pass and short-gap filling."""

from functools import partial

import numpy as np
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.signals.filtering import butterworth_lowpass, fill_short_gaps, sosfiltfilt_padlen

FS = 1000.0
T = np.arange(0.0, 4.0, 1.0 / FS)
CORE = slice(500, -500)  # skip 0.5 s of edge transient
lowpass = partial(butterworth_lowpass, sampling_rate_hz=FS, cutoff_hz=10.0)


def test_lowpass_keeps_slow_sine():
    slow = np.sin(2 * np.pi * 2 * T)
    np.testing.assert_allclose(lowpass(slow)[CORE], slow[CORE], atol=5e-3)  # pass-band loss < 0.5 %


def test_lowpass_halves_amplitude_at_cutoff_after_double_pass():
    at_cut = np.sin(2 * np.pi * 10 * T)
    assert np.ptp(lowpass(at_cut)[CORE]) / np.ptp(at_cut[CORE]) == pytest.approx(0.5, abs=1e-3)


def test_lowpass_has_no_phase_lag():
    at_cut = np.sin(2 * np.pi * 10 * T)
    filtered = lowpass(at_cut)
    # zero phase: the filtered wave is 0.5 x the input sample for sample
    np.testing.assert_allclose(filtered[CORE], 0.5 * at_cut[CORE], atol=2e-3)


def test_lowpass_filters_columns_along_axis_0():
    two = np.column_stack([np.sin(2 * np.pi * 2 * T), np.sin(2 * np.pi * 10 * T)])
    out = lowpass(two)
    assert out.shape == two.shape
    np.testing.assert_allclose(out[:, 0], lowpass(two[:, 0]), atol=1e-12)  # same as one column


def test_lowpass_refuses_cutoff_at_or_above_nyquist():
    with pytest.raises(GaitDataError, match="Nyquist frequency 500 Hz"):
        butterworth_lowpass(np.zeros(100), sampling_rate_hz=FS, cutoff_hz=500.0)


def test_lowpass_refuses_signal_not_longer_than_padlen():
    with pytest.raises(GaitDataError, match="more than 9 are needed"):
        lowpass(np.zeros(9))


def test_padlen_matches_scipy_for_order_2():
    from scipy import signal

    sos = signal.butter(2, 10.0, fs=FS, output="sos")
    assert sosfiltfilt_padlen(sos) == 9
    signal.sosfiltfilt(sos, np.zeros(10))  # 10 > 9 samples: scipy accepts it


def test_lowpass_refuses_nan():
    x = np.sin(2 * np.pi * 2 * T)
    x[100] = np.nan
    with pytest.raises(GaitDataError, match="first at sample 100.*fill_short_gaps"):
        lowpass(x)


def test_lowpass_refuses_non_integer_order():
    with pytest.raises(TypeError, match="positive integer"):
        butterworth_lowpass(np.zeros(100), sampling_rate_hz=FS, cutoff_hz=10.0, order=2.5)


def test_fill_short_gaps_linear_restores_a_line_and_warns():
    x = np.linspace(0.0, 1.0, 101)
    holed = x.copy()
    holed[10:15] = np.nan
    with pytest.warns(GaitDataWarning, match="samples 10-14"):
        filled = fill_short_gaps(holed, sampling_rate_hz=100.0, max_gap_s=0.05)
    np.testing.assert_allclose(filled, x, atol=1e-12)  # a line is interpolated exactly


def test_fill_short_gaps_cubic_restores_a_cubic():
    t = np.linspace(0.0, 1.0, 101)
    x = t**3 - t
    holed = x.copy()
    holed[40:44] = np.nan
    with pytest.warns(GaitDataWarning, match="cubic"):
        filled = fill_short_gaps(holed, sampling_rate_hz=100.0, max_gap_s=0.05, method="cubic")
    np.testing.assert_allclose(filled, x, atol=1e-6)  # not-a-knot spline ~ exact for a cubic


def test_fill_short_gaps_refuses_long_gap():
    x = np.ones(100)
    x[20:40] = np.nan
    with pytest.raises(GaitDataError, match="samples 20-39 .* longer than max_gap_s"):
        fill_short_gaps(x, sampling_rate_hz=100.0, max_gap_s=0.1)


def test_fill_short_gaps_refuses_gap_at_the_edge():
    x = np.ones(100)
    x[:2] = np.nan
    with pytest.raises(GaitDataError, match="samples 0-1 are missing at the start"):
        fill_short_gaps(x, sampling_rate_hz=100.0, max_gap_s=0.1)


def test_fill_short_gaps_leaves_complete_signal_alone():
    x = np.arange(10.0)
    np.testing.assert_array_equal(fill_short_gaps(x, sampling_rate_hz=10.0, max_gap_s=0.1), x)
