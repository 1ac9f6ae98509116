"""Gait metrics per cycle (gaitstats.metrics.gait)."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.conventions import joint_power_W
from gaitstats.errors import GaitDataError
from gaitstats.metrics import gait
from gaitstats.metrics.gait import (
    dimensionless_speed,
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


def test_normalisation_divides_by_the_push_off_peak_of_the_healthy_mean_curve():
    ref = load_healthy_reference()
    summary = pd.DataFrame({"metric": ["peak_ankle_power_W_per_kg"], "mean": [0.9102835709729055], "sd": [0.1]})
    out = normalize_to_healthy(summary, ref, speed_group="Slow")
    # Schwartz 2008 Slow group: the mean ankle-power curve peaks at 1.6667 W/kg at 56 % of the cycle
    assert out["mean_norm"].iloc[0] == pytest.approx(0.9102835709729055 / 1.6667, rel=1e-12)
    assert out["healthy_group"].iloc[0] == "Slow"


def test_normalisation_follows_the_dimensionless_speed_between_two_groups():
    ref = load_healthy_reference()
    summary = pd.DataFrame({"metric": ["peak_ankle_power_W_per_kg", "stance_pct"], "mean": [1.0, 60.0],
                            "sd": [0.1, 1.0]})
    # the amputee's 0.23 lies between VerySlow (0.1721, 0.8057 W/kg) and Slow (0.2902, 1.6667 W/kg)
    out = normalize_to_healthy(summary, ref, dimensionless_speed=0.23)
    w = (0.23 - 0.1721) / (0.2902 - 0.1721)
    assert out["healthy_mean"].iloc[0] == pytest.approx((1 - w) * 0.8057 + w * 1.6667, rel=1e-12)
    assert "VerySlow-Slow interpolated at speed 0.230" in out["healthy_group"].iloc[0]
    assert np.isnan(out["healthy_mean"].iloc[1])                    # no reference for stance_pct
    fast = normalize_to_healthy(summary, ref, dimensionless_speed=0.9)    # beyond VeryFast: nearest group
    assert fast["healthy_mean"].iloc[0] == pytest.approx(3.6083) and "nearest" in fast["healthy_group"].iloc[0]
    # one value per row
    rows = normalize_to_healthy(summary.iloc[[0, 0]].reset_index(drop=True), ref,
                                dimensionless_speed=pd.Series([0.1721, 0.2902]))
    np.testing.assert_allclose(rows["healthy_mean"], [0.8057, 1.6667], rtol=1e-12)


def test_normalisation_refuses_an_unknown_group_a_zero_reference_and_an_ambiguous_request():
    ref = load_healthy_reference()
    summary = pd.DataFrame({"metric": ["peak_ankle_power_W_per_kg"], "mean": [1.0], "sd": [0.1]})
    with pytest.raises(GaitDataError, match=r"no rows for speed group 'Brisk'"):
        normalize_to_healthy(summary, ref, speed_group="Brisk")
    zero = ref.copy()
    zero.loc[zero["metric"] == "peak_ankle_power_W_per_kg", "mean"] = 0.0
    with pytest.raises(GaitDataError, match=r"is 0 for Slow"):
        normalize_to_healthy(summary, zero, speed_group="Slow")
    with pytest.raises(GaitDataError, match="either a speed group or the dimensionless speed"):
        normalize_to_healthy(summary, ref)
    with pytest.raises(GaitDataError, match="no dimensionless_speed column"):
        normalize_to_healthy(summary, ref.drop(columns="dimensionless_speed"), dimensionless_speed=0.3)


SCHWARTZ = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "reference" / "schwartz2008"


@pytest.mark.skipif(not SCHWARTZ.is_dir(), reason=f"Schwartz 2008 reference data not found at {SCHWARTZ}")
def test_bundled_healthy_reference_is_what_its_generator_makes_from_the_schwartz_curves():
    from conftest import load_script

    module = load_script(Path(gait.__file__).parent.parent / "data" / "make_healthy_reference.py",
                         "make_healthy_reference")
    made = module.mean_curve_metrics(pd.read_csv(SCHWARTZ / "schwartz2008_curves.csv"),
                                     pd.read_csv(SCHWARTZ / "schwartz2008_cycle_events.csv"),
                                     pd.read_csv(SCHWARTZ / "schwartz2008_group_descriptives.csv"))
    bundled = load_healthy_reference()
    pd.testing.assert_frame_equal(made.reset_index(drop=True), bundled, check_dtype=False)
    # the push-off peak of each group's mean curve lies above the spreadsheet's "Max Ankle Power Gen"
    power = bundled[bundled["metric"] == "peak_ankle_power_W_per_kg"].set_index("speed_group")["mean"]
    assert (power > pd.Series({"VerySlow": 0.2096, "Slow": 0.4551, "Free": 1.2806, "Fast": 2.4646,
                               "VeryFast": 3.5589})).all()


def test_dimensionless_speed_uses_leg_length_from_height():
    assert dimensionless_speed(1.0, 1.0) == pytest.approx(1.0 / np.sqrt(9.80665 * 0.53), rel=1e-12)
    with pytest.raises(GaitDataError, match="positive speed and height"):
        dimensionless_speed(0.0, 1.7)
