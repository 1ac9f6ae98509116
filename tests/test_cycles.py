"""Tests for gaitstats.signals.cycles: cycle table, normalisation to 101 points, mean ± SD."""

import numpy as np
import pandas as pd
import pytest

from gaitstats.signals.cycles import cycle_mean_sd, cycle_table, normalize_to_cycles, robust_z
from gaitstats.errors import GaitDataError, GaitDataWarning

FS = 100.0


def test_normalize_gives_101_points_per_cycle_from_0_to_100_pct():
    t = np.arange(0.0, 5.0, 1 / FS)
    strikes = np.array([0.5, 1.5, 2.5, 3.5])
    table = normalize_to_cycles(t, {"x_m": t}, strikes, n_points=101)
    assert table.groupby("cycle").size().tolist() == [101, 101, 101]
    assert table["cycle"].unique().tolist() == [0, 1, 2]
    np.testing.assert_allclose(table["cycle_pct"].iloc[:101], np.arange(101.0))
    assert list(table.columns) == ["cycle", "cycle_pct", "time_s", "x_m"]


def test_normalize_interpolates_linearly():
    t = np.arange(0.0, 3.0, 1 / FS)
    table = normalize_to_cycles(t, {"x_m": 2.0 * t + 1.0}, [0.503, 1.517], n_points=11)
    # linear interpolation reproduces a linear signal exactly at any instant
    np.testing.assert_allclose(table["x_m"], 2.0 * table["time_s"] + 1.0, atol=1e-12)
    assert table["time_s"].iloc[-1] == pytest.approx(1.517)


def test_normalize_drops_cycles_outside_the_recording():
    t = np.arange(1.0, 3.0, 1 / FS)
    table = normalize_to_cycles(t, {"x_m": t}, [0.5, 1.5, 2.5, 3.5])
    assert table["cycle"].unique().tolist() == [1]  # keeps its number among the heel strikes


def test_normalize_drops_cycle_with_nan_and_warns():
    t = np.arange(0.0, 4.0, 1 / FS)
    x = np.sin(t)
    x[150] = np.nan  # inside cycle 1 (1.0 - 2.0 s)
    with pytest.warns(GaitDataWarning, match=r"dropped cycle\(s\) \[1\]"):
        table = normalize_to_cycles(t, {"x_rad": x}, [0.0, 1.0, 2.0, 3.0])
    assert table["cycle"].unique().tolist() == [0, 2]


def test_normalize_refuses_when_no_complete_cycle():
    t = np.arange(0.0, 1.0, 1 / FS)
    with pytest.raises(GaitDataError, match="no complete gait cycle"):
        normalize_to_cycles(t, {"x_m": t}, [0.5, 1.5])


def test_normalize_refuses_wrong_signal_length():
    t = np.arange(0.0, 1.0, 1 / FS)
    with pytest.raises(GaitDataError, match="shape"):
        normalize_to_cycles(t, {"x_m": t[:-1]}, [0.1, 0.5])


def test_stance_fraction_of_square_contact():
    # contact from heel strike for 0.6 s of each 1.0 s cycle: toe-off at 60 %
    t = np.arange(0.0, 5.0, 1 / FS)
    loaded = (t % 1.0) < 0.6
    strikes = t[np.flatnonzero(np.diff(loaded.astype(int)) == 1) + 1]
    offs = t[np.flatnonzero(np.diff(loaded.astype(int)) == -1) + 1]
    table = cycle_table(np.concatenate(([0.0], strikes)), toe_offs_s=offs)
    np.testing.assert_allclose(table["stance_pct"], 60.0, atol=1e-6)
    np.testing.assert_allclose(table["duration_s"], 1.0, atol=1e-9)
    assert len(table) == 4


def test_cycle_without_toe_off_has_nan_stance():
    table = cycle_table([0.0, 1.0, 2.0], toe_offs_s=[0.6])
    assert table["stance_pct"].iloc[0] == pytest.approx(60.0)
    assert np.isnan(table["toe_off_s"].iloc[1]) and np.isnan(table["stance_pct"].iloc[1])


def test_outlier_flag_follows_robust_z_rule():
    durations = np.array([1.0, 1.02, 0.98, 1.01, 0.99, 1.0, 2.0])  # last: a missed heel strike
    strikes = np.concatenate(([0.0], np.cumsum(durations)))
    table = cycle_table(strikes, outlier_max_robust_z=3.5)
    assert table["outlier"].tolist() == [False] * 6 + [True]
    # |2.0 - 1.0| / (1.4826 * 0.01) = 67.4
    assert table["duration_robust_z"].iloc[-1] == pytest.approx(1.0 / (1.4826 * 0.01), rel=1e-6)


def test_robust_z_with_zero_mad():
    np.testing.assert_array_equal(robust_z([1.0, 1.0, 1.0, 2.0]), [0.0, 0.0, 0.0, np.inf])


def test_toe_off_state_interpolated_and_integer_state_held():
    t = np.arange(0.0, 3.0, 1 / FS)
    state = (t % 1.0 < 0.6).astype(np.int64)  # 1 in stance, 0 in swing
    table = cycle_table([0.0, 1.0, 2.0], toe_offs_s=[0.605, 1.605], time_s=t,
                        signals={"ankle_angle_rad": 2.0 * t, "state": state})
    np.testing.assert_allclose(table["ankle_angle_rad_at_toe_off"], [1.21, 3.21], atol=1e-9)
    assert table["state_at_toe_off"].tolist() == [0.0, 0.0]  # last sample before: t = 0.60 -> 0


def test_cycle_mean_sd():
    t = np.arange(0.0, 3.0, 1 / FS)
    x = np.where(t < 1.0, 1.0, 3.0)  # cycle 1 all 1, cycle 2 all 3 (sampled inside)
    table = normalize_to_cycles(t, {"x_m": x}, [0.0, 0.99, 1.0, 1.99], n_points=5)
    table = table[table["cycle"] != 1]
    summary = cycle_mean_sd(table, ["x_m"])
    assert list(summary.columns) == ["cycle_pct", "n_cycles", "x_m_mean", "x_m_sd"]
    np.testing.assert_allclose(summary["x_m_mean"], 2.0)
    np.testing.assert_allclose(summary["x_m_sd"], np.sqrt(2.0))  # SD of {1, 3}, ddof = 1
    assert (summary["n_cycles"] == 2).all()


def test_cycle_mean_sd_groups_by_keys():
    table = pd.DataFrame({"trial": ["a", "a", "b", "b"], "cycle": [0, 1, 0, 1],
                          "cycle_pct": [0.0] * 4, "x_m": [1.0, 3.0, 5.0, 5.0]})
    summary = cycle_mean_sd(table, ["x_m"], by=["trial"])
    assert summary["x_m_mean"].tolist() == [2.0, 5.0]


def test_heel_strikes_must_increase():
    with pytest.raises(GaitDataError, match="strictly increasing"):
        cycle_table([0.0, 2.0, 1.0])
