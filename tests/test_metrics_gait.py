"""Gait metrics per cycle (gaitstats.metrics.gait)."""

import numpy as np
import pandas as pd
import pytest

from gaitstats.conventions import joint_power_W
from gaitstats.errors import GaitDataError
from gaitstats.metrics.gait import (
    gait_cycle_metrics,
    load_healthy_reference,
    normalize_to_healthy,
    select_cycles,
    summarize_trial_metrics,
)

PCT = np.linspace(0.0, 100.0, 101)


def _trial(n_cycles=3, *, a_nm=90.0, b_rad_s=3.0, stance=62.0):
    rows = []
    for c in range(n_cycles):
        # push-off: moment A sin and angle velocity -B sin over 40-62 %, zero elsewhere
        phase = np.clip((PCT - 40.0) / (stance - 40.0), 0, 1)
        bump = np.where((PCT >= 40) & (PCT <= stance), np.sin(np.pi * phase), 0.0)
        moment = a_nm * bump
        velocity = -b_rad_s * bump
        angle = np.deg2rad(10.0 * np.sin(np.pi * PCT / stance) * (PCT <= stance) - 15.0 * (PCT > stance) + c)
        grf = 700.0 * (np.sin(np.pi * PCT / stance) * (PCT <= stance))
        rows.append(pd.DataFrame({
            "cycle": c, "cycle_pct": PCT, "ankle_angle_rad": angle, "ankle_moment_Nm": moment,
            "ankle_power_W": joint_power_W(moment, velocity), "grf_vertical_N": grf,
        }))
    cycles = pd.concat(rows, ignore_index=True)
    table = pd.DataFrame({"cycle": range(n_cycles), "stance_pct": stance})
    return cycles, table


def test_peak_push_off_power_is_product_of_amplitudes_per_kg():
    cycles, table = _trial(a_nm=90.0, b_rad_s=3.0)
    out = gait_cycle_metrics(cycles, table, mass_kg=60.0)
    # P = A*B*sin^2 peaks at A*B = 270 W at the bump centre (51 %, on the grid): 4.5 W/kg
    np.testing.assert_allclose(out["peak_ankle_power_W_per_kg"], 270.0 / 60.0, rtol=1e-12)


def test_peak_dorsiflexion_is_reported_in_degrees_per_cycle():
    cycles, table = _trial()
    out = gait_cycle_metrics(cycles, table, mass_kg=60.0)
    # 10 deg sine peak (at 31 %, on the grid) plus the cycle index offset
    np.testing.assert_allclose(out["peak_dorsiflexion_deg"], [10.0, 11.0, 12.0], atol=1e-2)


def test_grf_peaks_are_given_in_newtons_and_body_weights():
    cycles, table = _trial()
    out = gait_cycle_metrics(cycles, table, mass_kg=700.0 / 9.80665)
    assert out["grf_peak1_BW"].iloc[0] == pytest.approx(1.0, abs=2e-3)  # 700 N over 700 N of body weight


def test_metrics_without_their_signal_are_not_computed():
    cycles, table = _trial()
    out = gait_cycle_metrics(cycles, table, mass_kg=60.0)
    assert "peak_knee_flexion_stance_deg" not in out.columns


def test_nan_inside_a_window_is_an_error_not_a_nan():
    cycles, table = _trial()
    cycles.loc[(cycles["cycle"] == 1) & (cycles["cycle_pct"] > 30), "ankle_power_W"] = np.nan
    with pytest.raises(GaitDataError, match=r"cycle 1: no finite ankle_power_W between 30 and 72 %"):
        gait_cycle_metrics(cycles, table, mass_kg=60.0)


def test_zero_mass_is_refused():
    cycles, table = _trial()
    with pytest.raises(GaitDataError, match="body mass must be a positive number"):
        gait_cycle_metrics(cycles, table, mass_kg=0.0)


def test_select_cycles_refuses_too_few():
    per_cycle = pd.DataFrame({"cycle": range(8), "x": 1.0})
    with pytest.raises(GaitDataError, match=r"10 consecutive usable cycles requested .* only 8 available"):
        select_cycles(per_cycle, count=10)
    assert list(select_cycles(per_cycle, count=5, exclude=[1])["cycle"]) == [0, 2, 3, 4, 5]


def test_summary_gives_mean_sd_and_count():
    per_cycle = pd.DataFrame({"cycle": [0, 1, 2], "x": [1.0, 2.0, 3.0]})
    s = summarize_trial_metrics(per_cycle).set_index("metric")
    assert (s.loc["x", "mean"], s.loc["x", "sd"], s.loc["x", "n_cycles"]) == (2.0, 1.0, 3)


def test_normalisation_divides_by_the_bundled_schwartz_value():
    ref = load_healthy_reference()
    summary = pd.DataFrame({"metric": ["peak_ankle_power_W_per_kg"], "mean": [0.9102835709729055], "sd": [0.1]})
    out = normalize_to_healthy(summary, ref, speed_group="Slow")
    # Schwartz 2008 'Slow' Max Ankle Power Gen (stance) = 0.4551 W/kg (rounded in the table)
    assert out["mean_norm"].iloc[0] == pytest.approx(0.9102835709729055 / 0.4551, rel=1e-12)
