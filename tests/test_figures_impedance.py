"""The "published vs re-derived" impedance figures (figs 3.1, 3.5, 4.2 overlays and the fig. A.1-style fit).

The re-derived input tables are made here from the published coefficients themselves (per kg:
divided by the mass), so each overlay must put the re-derived curve on the published one.
"""

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure
from numpy.testing import assert_allclose

from gaitstats.figures import (
    ankle_impedance_by_set_rederived,
    continuous_parameter_functions_rederived,
    impedance_fit_torque,
    slope_basis_and_weights_rederived,
)
from gaitstats.impedance import published

MASS = 70.0
C = published.coefficients()
PHI = C["stance_end"]
# the same polynomials evaluated in two ways (polyval vs polyval of divided coefficients times MASS)
RTOL, ATOL = 1e-12, 1e-9


def _coefficient_columns(prefix, unit, values):
    return {f"{prefix}{i}_{unit}": v for i, v in enumerate(values)}


def _discrete_fits():
    ls = C["level_sets"]
    return pd.DataFrame([{"condition": "Free", "set": s, "stance_end": PHI,
                          **_coefficient_columns("k", "Nm_per_rad_per_kg",
                                                 np.divide(ls["stiffness_coeffs_Nm_per_rad"][s], MASS)),
                          **_coefficient_columns("d", "Nms_per_rad_per_kg",
                                                 np.divide(ls["damping_coeffs_Nms_per_rad"][s], MASS))}
                         for s in published.LEVEL_SETS])


def _continuous_fits():
    rows = []
    for joint in published.JOINTS:
        p = C["continuous"][joint]
        rows.append({"joint": joint, "condition": "Free", "condition_value": 0.43, "stance_end": PHI,
                     **_coefficient_columns("k", "Nm_per_rad_per_kg", np.divide(p["stiffness_coeffs_Nm_per_rad"], MASS)),
                     **_coefficient_columns("d", "Nms_per_rad_per_kg", np.divide(p["damping_coeffs_Nms_per_rad"], MASS)),
                     **_coefficient_columns("theta_ref", "rad", p["theta_ref_coeffs_rad"])})
    return pd.DataFrame(rows)


def _family_tables(sign=-1.0):
    """The published basis, flipped by ``sign`` and scaled, with weights 1 and 2 at two conditions."""
    u = np.linspace(0.0, 1.0, 101)
    basis, weights = [], []
    for joint in published.JOINTS:
        for param, name in (("K", "stiffness"), ("D", "damping")):
            for comp in (1, 2):
                b = published.polynomial(C["slopes"]["basis_coeffs_per_kg"][joint][name][f"comp{comp}"], u * PHI)
                basis.append(pd.DataFrame({"joint": joint, "parameter": param, "component": comp, "stance_u": u,
                                           "value_per_kg": sign * 3.0 * b}))
                weights.append(pd.DataFrame({"joint": joint, "parameter": param, "component": comp,
                                             "condition_value": [0.2, 0.6], "weight": [1.0, 2.0],
                                             "weight_function": [1.0, 2.0]}))
    return pd.concat(basis), pd.concat(weights)


def test_fig3_1_overlay_of_table_A1_divided_by_the_mass_lies_on_table_A1():
    data = ankle_impedance_by_set_rederived.figure_data({"discrete_fits": _discrete_fits()}, mass_kg=MASS)
    for key, rows in data.groupby(["parameter", "set"]):
        pub = rows[rows["source"] == "published"].set_index("cycle_pct")["value"]
        new = rows[rows["source"] == "re-derived"].set_index("cycle_pct")["value"]
        assert_allclose(new.to_numpy(), pub.to_numpy(), rtol=RTOL, atol=ATOL, err_msg=str(key))
    assert isinstance(ankle_impedance_by_set_rederived.build(data), Figure)


def test_fig3_5_overlay_of_table_A2_lies_on_table_A2_in_stance():
    data = continuous_parameter_functions_rederived.figure_data({"continuous_fits": _continuous_fits()},
                                                                mass_kg=MASS)
    assert data["cycle_pct"].max() < 100 * PHI
    for key, rows in data.groupby(["parameter", "joint"]):
        pub = rows[rows["source"] == "published"]["value"].to_numpy()
        new = rows[rows["source"] == "re-derived"]["value"].to_numpy()
        assert_allclose(new, pub, rtol=RTOL, atol=ATOL, err_msg=str(key))
    fig = continuous_parameter_functions_rederived.build(data)
    assert len(fig.axes) == 6


def test_fig4_2_overlay_undoes_the_sign_and_scale_of_a_pca_basis_and_keeps_weight_times_basis():
    basis, weights = _family_tables(sign=-1.0)
    data = slope_basis_and_weights_rederived.figure_data({"family_basis": basis, "family_weights": weights})
    b = data[data["quantity"] == "basis"]
    for key, rows in b.groupby(["joint", "parameter", "component"]):
        pub = rows[rows["source"] == "published"]["value"].to_numpy()
        new = rows[rows["source"] == "re-derived"]["value"].to_numpy()
        assert_allclose(new, pub, atol=1e-12, err_msg=str(key))   # sign and scale undone exactly
        assert np.max(np.abs(pub)) == pytest.approx(1.0)
    w = data[(data["source"] == "re-derived") & (data["quantity"] == "weight")]
    scale = w["scale"].to_numpy()
    assert_allclose(w["value"].to_numpy() / scale, -np.tile([1.0, 2.0], len(w) // 2))   # sign moved to weights
    assert len(slope_basis_and_weights_rederived.build(data).axes) == 12


def test_fit_torque_figure_reports_the_rms_error_as_pct_of_peak():
    cycle = np.linspace(0, 100, 101)
    data_tau = np.sin(2 * np.pi * cycle / 100)
    torques = pd.DataFrame({"joint": "ankle", "condition": "Free", "scheme": "discrete", "set": "A",
                            "cycle_pct": cycle, "torque_data_Nm_per_kg": data_tau,
                            "torque_fit_Nm_per_kg": data_tau + 0.01})
    data = impedance_fit_torque.figure_data({"torque_fits": torques, "discrete_fits": _discrete_fits()})
    assert list(data["panel"].unique()) == ["ankle, set A"]
    assert data["rms_error_pct_of_peak"].iloc[0] == pytest.approx(1.0)   # 0.01 over a peak of 1
    assert isinstance(impedance_fit_torque.build(data), Figure)


def test_fig3_5_draws_the_bands_times_the_mass_and_names_band_method_and_regularisation():
    pct = np.array([0.0, 10.0, 20.0])
    bands = pd.DataFrame({"reference": "r", "joint": "ankle", "condition": "Free", "condition_value": 0.43,
                          "cycle_pct": pct, "K_Nm_per_rad": 2.0, "K_lower_Nm_per_rad": 1.0,
                          "K_upper_Nm_per_rad": 3.0, "K_undetermined": [False, True, False],
                          **{f"{n}{s}_{u}": v for n, u in (("D", "Nms_per_rad"), ("theta_ref", "deg"))
                             for s, v in (("", 0.5), ("_lower", 0.4), ("_upper", 0.6))},
                          "D_undetermined": False, "theta_ref_undetermined": False})
    ident = pd.DataFrame({"smoothness": ["none"], "end_constraints": [True], "band_method": ["residual block bootstrap"],
                          "level": [0.95], "resamples": [20]})
    data = continuous_parameter_functions_rederived.figure_data(
        {"continuous_fits": _continuous_fits(), "continuous_bands": bands, "continuous_identifiability": ident},
        mass_kg=MASS)
    k = data[(data["source"] == "band") & (data["parameter"] == "stiffness")]
    assert_allclose(k[["lower", "value", "upper"]].to_numpy()[0], [MASS, 2 * MASS, 3 * MASS])   # per kg x mass
    assert k["undetermined"].tolist() == [False, True, False]
    note = k["note"].iloc[0]
    assert "95 % residual block bootstrap (20 resamples)" in note and "no regularisation" in note
    assert len(continuous_parameter_functions_rederived.build(data).axes) == 6
