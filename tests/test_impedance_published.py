"""Tests for gaitstats.impedance.published: the parameter functions equal the thesis tables."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from gaitstats.impedance import published

TABLES = Path("/work/shared/thesis/tables.yaml")
PHASES_STANCE = np.array([0.0, 0.1, 0.25, 0.5, 0.62])
PHASES_SWING = np.array([0.63, 0.8, 1.0])


@pytest.fixture(scope="module")
def tables():
    if not TABLES.exists():
        pytest.skip("the shared thesis tables are not available")
    return yaml.safe_load(TABLES.read_text())


def _poly(c, t):
    return sum(ci * t**i for i, ci in enumerate(c))


@pytest.mark.parametrize("set_name", ["A", "B", "C", "D"])
def test_level_set_parameters_equal_table_A1_with_tuning_and_table_3_3(tables, set_name):
    ls = tables["level_sets"]
    tune = ls["tuning"][set_name]
    K, D, ref = published.level_set_parameters(set_name, PHASES_STANCE, tuned=True)
    k, d = ls["stiffness_coeffs"][set_name], ls["damping_coeffs"][set_name]
    np.testing.assert_allclose(K, tune["alpha"] * _poly(k, PHASES_STANCE) + tune["gamma"], rtol=1e-12)
    np.testing.assert_allclose(D, tune["beta"] * _poly(d, PHASES_STANCE), rtol=1e-12, atol=1e-12)
    Ks, Ds, refs = published.level_set_parameters(set_name, PHASES_SWING, tuned=True)
    np.testing.assert_allclose(Ks, tune["alpha"] * k[0] + tune["gamma"])   # eq. 3.2: k_swing = k_0
    np.testing.assert_allclose(Ds, tune["beta"] * d[0])
    np.testing.assert_allclose(refs, ls["theta_ref_tuned_rad"][set_name][-1])  # last section covers swing
    assert ref[0] == ls["theta_ref_tuned_rad"][set_name][0]


def test_level_set_untuned_uses_table_3_2():
    K, D, ref = published.level_set_parameters("A", np.array([0.05, 0.2, 0.5, 0.9]), tuned=False)
    np.testing.assert_allclose(ref, [0.0294, -0.3428, -0.3491, 0.3029])  # table 3.2, set A
    assert K[0] == pytest.approx(2.21 + 586.04 * 0.05 - 7061.82 * 0.05**2 + 28322.46 * 0.05**3 - 29870.57 * 0.05**4)


@pytest.mark.parametrize("joint", ["ankle", "knee"])
def test_continuous_parameters_equal_table_A2_in_stance(tables, joint):
    p = tables["continuous"][joint]
    K, D, ref = published.continuous_parameters(joint, PHASES_STANCE)
    np.testing.assert_allclose(K, _poly(p["stiffness_coeffs"], PHASES_STANCE), rtol=1e-12)
    np.testing.assert_allclose(D, _poly(p["damping_coeffs"], PHASES_STANCE), rtol=1e-12)
    np.testing.assert_allclose(ref, _poly(p["theta_ref_coeffs_rad"], PHASES_STANCE), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("joint", ["ankle", "knee"])
def test_continuous_swing_reference_is_continuous_at_toe_off_and_heel_strike(joint):
    t = np.array([0.63 - 1e-9, 0.63, 1.0, 0.0])
    _, _, ref = published.continuous_parameters(joint, t)
    np.testing.assert_allclose(ref[0], ref[1], atol=1e-6)
    np.testing.assert_allclose(ref[2], ref[3], atol=1e-12)


@pytest.mark.parametrize("joint", ["ankle", "knee"])
def test_discrete_parameters_combine_table_A3_with_section_3_3_3_weights(tables, joint):
    w1, w2 = tables["continuous"]["discrete_scheme_component_weights"][joint]
    basis = tables["slopes"]["basis_coeffs_per_kg"]
    K, D, ref = published.discrete_parameters(joint, PHASES_STANCE, mass_kg=66.0)
    ks, ds = basis[f"{joint}_stiffness"], basis[f"{joint}_damping"]
    np.testing.assert_allclose(K, 66.0 * (w1 * _poly(ks["comp1"], PHASES_STANCE) + w2 * _poly(ks["comp2"], PHASES_STANCE)))
    np.testing.assert_allclose(D, 66.0 * (w1 * _poly(ds["comp1"], PHASES_STANCE) + w2 * _poly(ds["comp2"], PHASES_STANCE)),
                               atol=1e-12)
    level = tables["slopes"]["reference_angles_deg"][f"{joint}_tuned"][2]      # table 4.1 at 0 deg
    np.testing.assert_allclose(np.rad2deg(ref), [level[0], level[0], level[1], level[2], level[2]])


@pytest.mark.parametrize("psi", [-10.0, -5.0, 0.0, 5.0, 10.0])
@pytest.mark.parametrize("joint", ["ankle", "knee"])
def test_slope_parameters_follow_eq_4_10_4_11_with_table_4_2_weights(tables, joint, psi):
    s = tables["slopes"]
    weights = {name: eval(expr, {"psi": psi}) for name, expr in s["weights"][joint].items()}  # noqa: S307
    basis = s["basis_coeffs_per_kg"]
    ks, ds = basis[f"{joint}_stiffness"], basis[f"{joint}_damping"]
    alpha = s["tuning"]["alpha_downslope"] if psi < 0 else s["tuning"]["alpha"]
    t = np.array([0.0, 0.2, 0.45, 0.6])
    K, D, ref = published.slope_parameters(joint, t, slope_deg=psi, mass_kg=66.0)
    K_expected = alpha * 66.0 * (weights["w_K1"] * _poly(ks["comp1"], t) + weights["w_K2"] * _poly(ks["comp2"], t)) + 50.0
    D_expected = 66.0 * (weights["w_D1"] * _poly(ds["comp1"], t) + weights["w_D2"] * _poly(ds["comp2"], t))
    np.testing.assert_allclose(K, K_expected, rtol=1e-9)
    np.testing.assert_allclose(D, D_expected, rtol=1e-9, atol=1e-9)
    table = s["reference_angles_deg"]
    row = table["slopes"].index(psi)
    np.testing.assert_allclose(published.reference_angles_deg(psi, joint), table[f"{joint}_tuned"][row])
    np.testing.assert_allclose(published.reference_angles_deg(psi, joint, tuned=False), table[f"{joint}_optimized"][row])


def test_reference_angles_interpolate_linearly_between_table_slopes():
    # table 4.1 post tuning, ankle state 1: 0 deg at 0 deg slope, 4 deg at +5 deg
    assert published.reference_angles_deg(2.5, "ankle")[0] == pytest.approx(2.0)
    assert published.reference_angles_deg(-7.5, "knee")[0] == pytest.approx((11.97 + 11.12) / 2)


def test_ankle_weights_are_zero_upslope_for_downslope_only_terms():
    w = published.slope_weights("ankle", slope_deg=5.0)
    assert w["w_K1"] == 0.0 and w["w_D1"] == 0.0
    assert w["w_K2"] == pytest.approx(0.032 * 5 + 0.84)


def test_impedance_torque_is_eq_3_1():
    tau = published.impedance_torque_Nm(np.array([0.1, -0.2]), np.array([1.0, -2.0]), stiffness_Nm_per_rad=100.0,
                                         damping_Nms_per_rad=3.0, ref_angle_rad=-0.1)
    np.testing.assert_allclose(tau, [100 * 0.2 + 3.0, 100 * -0.1 - 6.0])


def test_states_are_sections_in_stance_and_zero_in_swing():
    t = np.array([0.0, 0.12, 0.13, 0.39, 0.40, 0.62, 0.63, 1.0])
    np.testing.assert_array_equal(published.level_set_state("A", t), [1, 1, 2, 2, 3, 3, 0, 0])
    np.testing.assert_array_equal(published.level_set_state("D", t), [1, 1, 1, 1, 1, 1, 0, 0])
    np.testing.assert_array_equal(published.slope_state(t, slope_deg=0.0), [1, 1, 2, 2, 3, 3, 0, 0])


def test_phase_outside_zero_one_is_refused():
    from gaitstats.errors import GaitDataError

    with pytest.raises(GaitDataError, match="phase"):
        published.continuous_parameters("ankle", np.array([1.2]))


@pytest.mark.parametrize("psi", [-10.0, -5.0, 0.0, 5.0, 10.0])
def test_slope_state_bounds_are_fixed_at_every_slope(psi):
    # section 4.7: the phase-variable scheme does not move toe off with slope
    assert published.slope_state_bounds(slope_deg=psi) == (0.13, 0.40, 0.63)
    t = np.array([0.0, 0.12, 0.13, 0.39, 0.40, 0.62, 0.63, 0.66, 1.0])
    np.testing.assert_array_equal(published.slope_state(t, slope_deg=psi), [1, 1, 2, 2, 3, 3, 0, 0, 0])


@pytest.mark.parametrize("joint", ["ankle", "knee"])
def test_slope_polynomials_end_at_0_63_on_the_steepest_upslope(tables, joint):
    # at +10 deg the polynomials must not run past 0.63 (where they go negative)
    basis = tables["slopes"]["basis_coeffs_per_kg"]
    ks, ds = basis[f"{joint}_stiffness"], basis[f"{joint}_damping"]
    w = published.slope_weights(joint, slope_deg=10.0)
    K, D, _ = published.slope_parameters(joint, np.array([0.63, 0.64, 0.65]), slope_deg=10.0, mass_kg=1.0,
                                          tuned=False)
    np.testing.assert_allclose(K, w["w_K1"] * ks["comp1"][0] + w["w_K2"] * ks["comp2"][0], rtol=1e-12)  # k_0
    np.testing.assert_allclose(D, w["w_D1"] * ds["comp1"][0] + w["w_D2"] * ds["comp2"][0], rtol=1e-12)  # d_0


@pytest.mark.parametrize("psi", [-10.5, 10.5, 20.0, float("nan")])
def test_slope_outside_tables_4_1_4_2_is_refused(psi):
    from gaitstats.errors import GaitDataError

    with pytest.raises(GaitDataError, match="slope_deg"):
        published.slope_weights("knee", slope_deg=psi)
    with pytest.raises(GaitDataError, match="slope_deg"):
        published.slope_parameters("ankle", np.array([0.2]), slope_deg=psi, mass_kg=66.0)


def test_extrapolate_evaluates_the_table_4_2_polynomials_beyond_the_range():
    w = published.slope_weights("ankle", slope_deg=12.0, extrapolate=True)
    assert w["w_K2"] == pytest.approx(0.032 * 12.0 + 0.84) and w["w_K1"] == 0.0
    K, _, ref = published.slope_parameters("ankle", np.array([0.0]), slope_deg=12.0, mass_kg=1.0, tuned=False,
                                            extrapolate=True)
    assert K[0] == pytest.approx(w["w_K2"] * 0.52)                                   # comp2 k_0 of table A.3
    np.testing.assert_allclose(np.rad2deg(ref), published.reference_angles_deg(10.0, "ankle", tuned=False)[0])
    assert published.tabulated_slope_range_deg() == (-10.0, 10.0)


def test_published_stiffness_is_returned_negative_at_the_end_of_stance(tables):
    # table A.1 set A is negative from t = 0.617; tuned (0.4 K + 20) still from t = 0.629
    k, tune = tables["level_sets"]["stiffness_coeffs"]["A"], tables["level_sets"]["tuning"]["A"]
    K, _, _ = published.level_set_parameters("A", np.array([0.6295]), tuned=True)
    assert K[0] == pytest.approx(tune["alpha"] * _poly(k, 0.6295) + tune["gamma"], rel=1e-12)
    assert K[0] < 0.0


def test_published_knee_damping_combination_is_returned_negative_in_swing():
    # section 3.3.3 scalars (-0.6, 1.315) on table A.3 d_0 values (0.001, 0.0): -0.0006 N*m*s/rad/kg
    _, D, _ = published.discrete_parameters("knee", np.array([0.8]), mass_kg=66.0)
    assert D[0] == pytest.approx(66.0 * -0.6 * 0.001, rel=1e-12)
