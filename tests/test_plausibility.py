"""gaitstats.plausibility: bands, likely causes and cross-check helpers, on inputs whose answer is known."""

from __future__ import annotations

import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

from gaitstats.config import apply_defaults
from gaitstats.plausibility import (ankle_stance_sign_problem, body_problems, cycle_count_warning, dominant_sign_problem, fit_scale,
                                    flat_run_problem, likely_cause, longest_flat_run, range_problem, ratio_problem,
                                    value_problem)

BANDS = apply_defaults({"raw_dir": "raw", "studies": {}})["plausibility"]


@pytest.mark.parametrize(("low", "high", "band", "unit", "cause"), [
    (-0.35, 0.22, (-1.95, 1.70), "rad", ""),                            # inside: nothing to explain
    (-0.35 * 57.2958, 0.22 * 57.2958, (-1.95, 1.70), "rad", "degrees"),
    (-3.0 * 57.2958, 2.0 * 57.2958, (-20, 20), "rad/s", "deg/s"),
    (0.0005, 0.7, (0.3, 3.55), "BW", ""),                               # low end of a dead belt: no factor
    (0.0011, 0.0011, (0.3, 3.55), "BW", "kN"),
    (0.11, 0.11, (0.3, 3.55), "BW", "kgf"),
    (145.5, 145.5, (20, 140), "kg", "pounds"),
    (164.0, 164.0, (1.0, 2.3), "m", "in cm"),
    (0.83, 0.83, (1.0, 60.0), "mm", "in cm"),
    (-1.44, 0.19, (-0.5, 3.0), "N*m/kg", "sign"),
    (0.0, 1023.0, (-10, 500), "N", "ADC"),
])
def test_likely_cause_names_the_known_factor(low, high, band, unit, cause):
    found = likely_cause(low, high, band, unit=unit)
    assert (cause in found) if cause else found == ""


def test_a_large_factor_does_not_explain_a_signal_that_spans_zero():
    """/1000 shrinks any signal into a band around 0; that is not evidence of kN."""
    assert "N*mm" not in likely_cause(-1.44, 0.19, (-0.5, 3.0), unit="N*m/kg")


def test_range_problem_names_column_value_time_band_and_cause():
    time = np.arange(0, 10, 0.005)
    angle = np.deg2rad(20) * np.sin(2 * np.pi * time) * 57.2958   # a log in degrees
    msg = range_problem(angle, band=BANDS["joint_angle_rad"]["ankle"], column="ankle_angle_rad", unit="rad",
                        source="c.csv", setting="joint_angle_rad.ankle", time_s=time)
    assert msg.startswith("c.csv: column ankle_angle_rad: max 19.99 rad at t = ")   # the 99.5th percentile
    assert "[-1.95, 1.7] rad (config plausibility.joint_angle_rad.ankle)" in msg
    assert msg.endswith("Likely cause: the values are in degrees, not radians (x57.3).")


def test_range_problem_ignores_a_few_spikes_but_not_a_shifted_signal():
    x = np.zeros(1000)
    x[:4] = 100.0   # 0.4 % of the samples: an artefact at the start of a capture
    assert range_problem(x, band=(-1, 1), column="x", unit="rad", source="f", setting="s") is None
    assert range_problem(x + 50, band=(-1, 1), column="x", unit="rad", source="f", setting="s") is not None


def test_value_problem_passes_inside_and_names_the_field_outside():
    assert value_problem(66.0, band=(20, 250), field="mass_kg", unit="kg", source="s", setting="mass_kg") is None
    assert "field migration_mm: 0.45 mm" in value_problem(0.45, band=(1, 60), field="migration_mm", unit="mm",
                                                          source="s", setting="migration_mm")


def test_ratio_problem_names_the_nearest_known_ratio():
    msg = ratio_problem(0.454, band=(0.85, 1.15), what="plates / mass", source="t.csv", setting="x",
                        causes=[(1 / 2.20462, "pounds"), (1e-3, "kN")])
    assert msg.endswith("Likely cause: pounds.")
    assert ratio_problem(1.02, band=(0.85, 1.15), what="r", source="t", setting="x") is None
    assert "Likely cause" not in ratio_problem(0.7, band=(0.85, 1.15), what="r", source="t", setting="x",
                                               causes=[(1 / 2.20462, "pounds")])


def test_longest_flat_run_and_its_refusal():
    assert longest_flat_run([]) == (0, 0, pytest.approx(np.nan, nan_ok=True))
    assert longest_flat_run([np.nan, np.nan, 1.0]) == (0, 1, pytest.approx(np.nan, nan_ok=True))
    x = np.r_[np.linspace(0, 1, 100), np.full(600, 1023.0), np.linspace(1, 0, 100)]
    msg = flat_run_problem(x, sampling_rate_hz=100.0, max_s=5.0, column="strap_top_N", unit="N", source="b.csv")
    assert "1023 N for 600 consecutive samples (6.00 s) from sample 100" in msg
    assert "maximum of an ADC" in msg
    assert flat_run_problem(x, sampling_rate_hz=100.0, max_s=7.0, column="c", unit="N", source="b") is None


def test_fit_scale_recovers_an_affine_relation():
    rng = np.random.default_rng(17)
    x = rng.normal(size=500)
    scale, bias, r2 = fit_scale(x, -2.0 * x + 0.3)
    assert_allclose([scale, bias, r2], [-2.0, 0.3, 1.0], atol=1e-12)   # exact data: rounding only
    assert np.isnan(fit_scale(np.ones(5), np.arange(5.0))[0])


def test_dominant_sign_problem_flags_a_flipped_moment_only_when_there_is_stance():
    t = np.linspace(0, 1, 1000)
    moment = 1.4 * np.sin(np.pi * t) ** 4 - 0.2 * np.sin(2 * np.pi * t).clip(0)   # plantarflexor dominates
    kw = dict(column="ankle_moment_Nm", unit="N*m/kg", source="f", positive="plantarflexor", negative="dorsiflexor",
              reference="r", min_peak=0.3)
    assert dominant_sign_problem(moment, **kw) is None
    assert "sign is flipped" in dominant_sign_problem(-moment, **kw)
    assert dominant_sign_problem(-0.1 * moment, **kw) is None   # no loaded stance: nothing to judge


def test_body_problems_catch_pounds_grams_and_centimetres():
    kw = dict(mass_band=BANDS["mass_kg"], height_band=BANDS["height_m"], bmi_band=BANDS["bmi_kg_per_m2"], source="s")
    assert body_problems(50.0, 1.64, **kw) == []                    # the lightest demo subject (BMI 18.6)
    assert "pounds" in body_problems(66.0 * 2.20462, 1.64, **kw)[0]
    assert "grams" in body_problems(66000.0, 1.64, **kw)[0]
    assert "in cm" in body_problems(66.0, 164.0, **kw)[0]


def test_cycle_count_warning_tolerates_a_miscount():
    assert cycle_count_warning(23, 22, tolerance=2, source="t") is None
    assert cycle_count_warning(13, None, tolerance=2, source="t") is None
    assert "13 gait cycles found" in cycle_count_warning(13, 30, tolerance=2, source="t")


def test_bands_are_documented_with_units_in_the_schema():
    from gaitstats.schema import schema

    section = schema("config.schema.yaml")["properties"]["plausibility"]
    for name, spec in section["properties"].items():
        assert "default" in spec or "properties" in spec, name
        assert spec.get("description"), name


def test_duplicate_keys_in_subject_yaml_are_refused(tmp_path):
    from gaitstats.manifest import duplicate_key_problems

    path = tmp_path / "subject.yaml"
    path.write_text("id: S1\nmass_kg: 66.0\nmass_kg: 60.0\ntrials:\n- id: a\n  study: x\n  study: y\n",
                    encoding="utf-8")
    problems = duplicate_key_problems(path)
    assert problems[0] == (f"{path}: line 3: field mass_kg appears twice (also line 2); YAML would keep the last "
                           "value silently. Expected each field once: delete one.")
    assert "field trials[0].study appears twice" in problems[1]
    path.write_text("id: S1\nmass_kg: 66.0\n", encoding="utf-8")
    assert duplicate_key_problems(path) == []


# --------------------------------------------------------------------------- ankle sign from the gait phase (#34)
def _stance_ankle(n_strides=6, rate_hz=200.0, stride_s=1.0):
    """Analytic strides: phase 0-1, stance to 0.6; dorsiflexion rises to 0.2 rad at 80 % of stance, then falls fast
    under a plantarflexor moment (push-off generates), swing returns to 0."""
    t = np.arange(0.0, n_strides * stride_s, 1.0 / rate_hz)
    phase = (t % stride_s) / stride_s
    s = phase / 0.6
    angle = np.where(s < 0.8, -0.05 + 0.25 * s / 0.8, np.where(s <= 1.0, 0.2 - 1.5 * (s - 0.8), -0.1 + 0.1 * (s - 1)))
    velocity = np.gradient(angle, t)
    moment = np.where(s <= 1.0, 80.0 * np.clip(s, 0, 1), 0.0)   # plantarflexor through stance
    state = np.where(s < 1.0, 1, 0)
    return t, phase, state, angle, velocity, moment


_SIGN = {"mass_kg": 70.0, "min_rise_rad": 0.05, "min_push_off_W_per_kg": 0.05, "source": "log.csv"}


def test_ankle_sign_from_the_phase_accepts_dorsiflexion_rising_and_push_off_generating():
    t, phase, state, angle, velocity, moment = _stance_ankle()
    assert ankle_stance_sign_problem(t, phase, state, angle, velocity, moment, **_SIGN) is None


def test_ankle_angle_and_velocity_negated_are_named_as_a_flipped_encoder():
    t, phase, state, angle, velocity, moment = _stance_ankle()
    message = ankle_stance_sign_problem(t, phase, state, -angle, -velocity, moment, **_SIGN)
    # rise: mean over 60-80 % of stance (0.169 rad) minus 10-25 % (0.005 rad) = 0.164 rad = 9.4 deg, negated
    assert re.search(r"changes by -9\.\d deg", message) and "encoder is mounted the other way" in message


def test_ankle_sign_needs_both_pieces_of_evidence():
    t, phase, state, angle, velocity, moment = _stance_ankle()
    assert ankle_stance_sign_problem(t, phase, state, -angle, velocity, moment, **_SIGN) is None   # push-off right
    assert ankle_stance_sign_problem(t, phase, state, angle, -velocity, moment, **_SIGN) is None   # rise right


def test_ankle_sign_is_not_judged_without_toe_offs():
    t, phase, state, angle, velocity, moment = _stance_ankle()
    assert ankle_stance_sign_problem(t, phase, np.ones_like(state), -angle, -velocity, moment, **_SIGN) is None
