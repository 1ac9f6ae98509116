"""Figures made from the published controller coefficients (thesis figures 3.1, 3.5, 4.2, A.2).

The expected values are computed here from coefficients copied literally from the
dissertation's tables (via /work/shared/thesis/tables.yaml), not from the package's
coefficient file, so a transcription or evaluation error in either place shows up.
"""

from __future__ import annotations

import importlib

import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure
from numpy.testing import assert_allclose

from gaitstats.figures import (
    ankle_impedance_by_set,
    continuous_parameter_functions,
    joint_parameters_across_slopes,
    slope_basis_and_weights,
)

# Tolerances: the package and the test evaluate the same polynomials in a different
# order (polyval vs the explicit sum), which differs by a few ulp of the largest term.
RTOL, ATOL = 1e-12, 1e-9

MODULES = {  # module name -> number of axes of its figure
    "ankle_impedance_by_set": 2,
    "continuous_parameter_functions": 3,
    "slope_basis_and_weights": 8,
    "joint_parameters_across_slopes": 3,
}

# Table A.1 (k_0..k_4, Nm/rad; d_0..d_4, Nms/rad) and section 3.2.2.3 (tuning)
A1_STIFFNESS = {"A": [2.21, 586.04, -7061.82, 28322.46, -29870.57], "D": [0.00, 136.56, -2596.67, 14144.17, -16520.32]}
A1_DAMPING = {"A": [0.12, 18.76, -76.20, 88.08, -22.45], "D": [0.26, 34.53, -182.97, 311.36, -171.23]}
TUNING_3_2 = {"A": (0.4, 0.2, 20.0), "D": (0.5, 0.166, 0.0)}  # alpha, beta, gamma
# Table A.2 (i = 0..4)
A2 = {
    ("ankle", "stiffness"): [80.0, 329.3717, -3209.4435, 14008.72, -15098.92],
    ("ankle", "damping"): [2.71, -52.46, 344.72, -818.08, 635.71],
    ("ankle", "ref_angle"): [0.06, -0.72, 1.30, 1.04, -3.54],
    ("knee", "stiffness"): [20.0, 2156.18, -4625.69, -4089.81, 9774.90],
    ("knee", "damping"): [0.13, -2.82, 64.78, -139.05, 86.94],
    ("knee", "ref_angle"): [0.03, 1.69, -6.62, 2.09, 10.47],
}
# Table A.3 (c_0..c_4, per kg)
A3 = {
    ("ankle", "stiffness"): ([0.66, 35.23, -160.63, 234.61, -108.61], [0.52, 14.63, -146.91, 493.56, -476.16]),
    ("ankle", "damping"): ([0.00, 0.58, -3.18, 5.75, -3.41], [0.01, -0.02, 0.36, -1.60, 1.75]),
    ("knee", "stiffness"): ([2.525, -27.672, 96.030, -74.669, -13.291], [2.317, 2.949, -8.480, -41.999, 77.418]),
    ("knee", "damping"): ([0.001, -0.074, 1.622, -4.844, 3.905], [0.000, 0.866, -6.402, 16.146, -13.022]),
}
# Table 4.2, written as printed
WEIGHTS_4_2 = {
    "ankle": {
        "w_K1": lambda p: -0.137 * p - 0.060 if p < 0 else 0.0,
        "w_K2": lambda p: 0.032 * p + 0.84,
        "w_D1": lambda p: -0.05 * p if p < 0 else 0.0,
        "w_D2": lambda p: 0.5,
    },
    "knee": {
        "w_K1": lambda p: 0.005 * p**2 + 0.090 * p - 0.270,
        "w_K2": lambda p: -0.001 * p**2 - 0.065 * p + 1.106,
        "w_D1": lambda p: 0.001 * p**3 + 0.014 * p**2 - 0.002 * p - 0.621,
        "w_D2": lambda p: -0.003 * p**2 - 0.007 * p + 1.118,
    },
}


def poly(coeffs, t):
    return sum(c * t**i for i, c in enumerate(coeffs))


def at(data, *, pct=None, slope=None, **keys):
    """The single value of ``data`` at ``cycle_pct`` ~ pct, ``slope_deg == slope`` and the keys.

    Slope grids are exact binary fractions (0.25 deg steps); cycle_pct is 100 * t, so it is
    matched within 1e-9 (the last instant before toe off is 1e-14 % before it: avoid toe off).
    """
    mask = np.ones(len(data), dtype=bool)
    for column, value in keys.items():
        mask &= (data[column] == value).to_numpy()
    if pct is not None:
        mask &= np.isclose(data["cycle_pct"], pct, rtol=0, atol=1e-9)
    if slope is not None:
        mask &= (data["slope_deg"] == slope).to_numpy()
    values = data.loc[mask, "value"].to_numpy()
    assert values.size == 1, f"{values.size} rows match {keys}, pct={pct}, slope={slope}"
    return float(values[0])


@pytest.fixture(scope="module")
def fig31():
    return ankle_impedance_by_set.figure_data()


@pytest.fixture(scope="module")
def fig35():
    return continuous_parameter_functions.figure_data()


@pytest.fixture(scope="module")
def fig42():
    return slope_basis_and_weights.figure_data()


@pytest.fixture(scope="module")
def figa2():
    return joint_parameters_across_slopes.figure_data()


# --------------------------------------------------------------------------- figure 3.1
@pytest.mark.parametrize("set_name", ["A", "D"])
def test_fig3_1_optimized_stance_values_are_the_table_A1_quartics(fig31, set_name):
    t = 0.2
    stiffness = at(fig31, pct=20, parameter="stiffness", set=set_name, variant="optimized")
    damping = at(fig31, pct=20, parameter="damping", set=set_name, variant="optimized")
    assert_allclose([stiffness, damping], [poly(A1_STIFFNESS[set_name], t), poly(A1_DAMPING[set_name], t)],
                    rtol=RTOL, atol=ATOL)


def test_fig3_1_swing_values_are_the_constant_terms(fig31):
    for pct in (64, 80, 100):  # t >= 0.63 (eq. 3.2-3.3)
        assert at(fig31, pct=pct, parameter="stiffness", set="A", variant="optimized") == A1_STIFFNESS["A"][0]
        assert at(fig31, pct=pct, parameter="damping", set="A", variant="optimized") == A1_DAMPING["A"][0]


@pytest.mark.parametrize("set_name", ["A", "D"])
@pytest.mark.parametrize("pct", [20, 50, 80])
def test_fig3_1_tuned_is_alpha_K_plus_gamma_and_beta_D(fig31, set_name, pct):
    alpha, beta, gamma = TUNING_3_2[set_name]
    keys = {"set": set_name, "pct": pct}
    assert_allclose(at(fig31, parameter="stiffness", variant="tuned", **keys),
                    alpha * at(fig31, parameter="stiffness", variant="optimized", **keys) + gamma, rtol=RTOL)
    assert_allclose(at(fig31, parameter="damping", variant="tuned", **keys),
                    beta * at(fig31, parameter="damping", variant="optimized", **keys), rtol=RTOL)


def test_fig3_1_has_every_set_and_variant_on_the_101_point_cycle(fig31):
    assert sorted(fig31["set"].unique()) == ["A", "B", "C", "D"]
    counts = fig31.groupby(["parameter", "set", "variant"]).size()
    assert len(counts) == 16 and set(counts) == {102}  # 101 points + the last instant before toe off
    assert set(fig31["unit"]) == {"N·m/rad", "N·m·s/rad"}


# --------------------------------------------------------------------------- figure 3.5
@pytest.mark.parametrize("joint", ["ankle", "knee"])
def test_fig3_5_stance_values_are_the_table_A2_quartics(fig35, joint):
    t = 0.3
    for parameter in ("stiffness", "damping"):
        assert_allclose(at(fig35, pct=30, joint=joint, parameter=parameter), poly(A2[joint, parameter], t),
                        rtol=RTOL, atol=ATOL)
    assert_allclose(at(fig35, pct=30, joint=joint, parameter="ref_angle"),
                    np.rad2deg(poly(A2[joint, "ref_angle"], t)), rtol=RTOL, atol=ATOL)


def test_fig3_5_stiffness_and_damping_are_drawn_in_stance_only(fig35):
    kd = fig35[fig35["parameter"].isin(["stiffness", "damping"])]
    assert set(kd["phase"]) == {"stance"} and kd["cycle_pct"].max() < 63.0
    assert kd["cycle_pct"].max() == pytest.approx(63.0, abs=1e-9)  # reaches toe off


@pytest.mark.parametrize("joint", ["ankle", "knee"])
def test_fig3_5_reference_joins_stance_to_swing_and_returns_to_heel_strike(fig35, joint):
    ref = fig35[(fig35["joint"] == joint) & (fig35["parameter"] == "ref_angle")].sort_values("cycle_pct")
    stance, swing = ref[ref["phase"] == "stance"], ref[ref["phase"] == "swing"]
    # the last stance sample is 1e-16 before toe off, the first swing sample at it
    assert_allclose(swing["value"].iloc[0], stance["value"].iloc[-1], atol=1e-9)
    assert_allclose(swing["value"].iloc[-1], np.rad2deg(A2[joint, "ref_angle"][0]), atol=1e-9)  # theta_ref(0)
    assert (ref["unit"] == "deg").all()


# --------------------------------------------------------------------------- figure 4.2
@pytest.mark.parametrize("key", list(A3))
def test_fig4_2_basis_functions_are_the_table_A3_polynomials(fig42, key):
    joint, parameter = key
    for component in (1, 2):
        got = at(fig42, pct=40, joint=joint, parameter=parameter, quantity="basis", component=component)
        assert_allclose(got, poly(A3[key][component - 1], 0.4), rtol=RTOL, atol=ATOL)


@pytest.mark.parametrize("joint", ["ankle", "knee"])
@pytest.mark.parametrize("psi", [-10.0, 0.0, 7.0])
def test_fig4_2_weights_follow_table_4_2(fig42, joint, psi):
    for name, formula in WEIGHTS_4_2[joint].items():
        got = at(fig42, slope=psi, joint=joint, quantity="weight", series=name)
        assert_allclose(got, formula(psi), atol=1e-12, err_msg=f"{joint} {name} at {psi} deg")


def test_fig4_2_ankle_downslope_weight_steps_at_level(fig42):
    w = fig42[(fig42["joint"] == "ankle") & (fig42["series"] == "w_K1")].sort_values("slope_deg")
    below = w[w["slope_deg"] < 0].iloc[-1]  # the largest float below 0
    assert below["value"] == pytest.approx(-0.060) and at(fig42, slope=0.0, joint="ankle", series="w_K1") == 0.0


def test_fig4_2_panels_are_A1_to_D2(fig42):
    assert sorted(fig42["figure_panel"].unique()) == [f"{r}{c}" for r in "ABCD" for c in "12"]


# --------------------------------------------------------------------------- figure A.2
def _per_kg(joint, parameter, psi, t):
    w = WEIGHTS_4_2[joint]
    symbol = "K" if parameter == "stiffness" else "D"
    c1, c2 = A3[joint, parameter]
    return w[f"w_{symbol}1"](psi) * poly(c1, t) + w[f"w_{symbol}2"](psi) * poly(c2, t)


@pytest.mark.parametrize("psi", [-10.0, -5.0, 0.0, 5.0, 10.0])
def test_figA_2_per_kg_functions_are_eq_4_10_4_11_untuned(figa2, psi):
    for joint, parameter in (("ankle", "stiffness"), ("knee", "stiffness"), ("knee", "damping")):
        got = at(figa2, pct=30, slope=psi, joint=joint, parameter=parameter)
        assert_allclose(got, _per_kg(joint, parameter, psi, 0.3), rtol=RTOL, atol=ATOL)
    assert set(figa2["unit"]) == {"N·m/rad/kg", "N·m·s/rad/kg"}


@pytest.mark.parametrize(("psi", "alpha"), [(-5.0, 0.67), (5.0, 1.0)])  # section 4.5
def test_figA_2_for_a_mass_is_tuned_with_section_4_5(psi, alpha):
    data = joint_parameters_across_slopes.figure_data(mass_kg=66.0, slopes_deg=[psi])
    stiffness = at(data, pct=30, joint="knee", parameter="stiffness")
    damping = at(data, pct=30, joint="knee", parameter="damping")
    assert_allclose(stiffness, alpha * 66.0 * _per_kg("knee", "stiffness", psi, 0.3) + 50.0, rtol=RTOL)
    assert_allclose(damping, 1.0 * 66.0 * _per_kg("knee", "damping", psi, 0.3), rtol=RTOL)
    assert set(data["unit"]) == {"N·m/rad", "N·m·s/rad"}


def test_figA_2_swing_values_are_the_constant_terms(figa2):
    assert_allclose(at(figa2, pct=90, slope=0.0, joint="ankle", parameter="stiffness"),
                    _per_kg("ankle", "stiffness", 0.0, 0.0), rtol=RTOL)


@pytest.mark.parametrize("kwargs", [{"slopes_deg": [12.0]}, {"mass_kg": 0.0}])
def test_figA_2_refuses_an_untabulated_slope_or_a_non_positive_mass(kwargs):
    with pytest.raises(ValueError, match="tabulated -10 to 10 deg|positive body mass"):
        joint_parameters_across_slopes.figure_data(**kwargs)


# --------------------------------------------------------------------------- all four
@pytest.mark.parametrize("name", list(MODULES))
def test_module_follows_the_figure_contract(name):
    module = importlib.import_module(f"gaitstats.figures.{name}")
    assert module.NAME.startswith("fig") and module.THESIS_FIGURE in module.NAME.replace("_", ".")
    assert isinstance(module.TITLE, str) and "\n" not in module.TITLE
    data = module.figure_data(None)
    assert {"figure_panel", "value", "unit"} <= set(data.columns)
    assert np.isfinite(data["value"]).all()


@pytest.mark.parametrize("name", list(MODULES))
def test_build_draws_every_panel_and_leaves_rcparams_alone(name):
    module = importlib.import_module(f"gaitstats.figures.{name}")
    data = module.figure_data(None)
    before = dict(matplotlib.rcParams)
    fig = module.build(data)
    assert dict(matplotlib.rcParams) == before
    assert isinstance(fig, Figure) and len(fig.axes) == MODULES[name]
    for ax in fig.axes:
        curves = [line for line in ax.get_lines() if len(line.get_xdata()) > 2]
        assert curves, f"{name}: an axis without a curve"
        assert ax.get_xlabel() or ax.get_shared_x_axes().get_siblings(ax) != [ax]
        assert "[" in ax.get_ylabel() and "]" in ax.get_ylabel()  # unit in brackets
