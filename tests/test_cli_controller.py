"""Tests for ``gaitstats controller`` (gaitstats/commands/controller.py), through gaitstats.cli.main.

Expected numbers are computed here from table 4.1, 4.2 and A.3 values copied literally
from the dissertation (via /work/shared/thesis/tables.yaml).
"""

from __future__ import annotations

import io
import json
import warnings

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from gaitstats import cli

# Table 4.1, post tuning / from optimization, deg; rows -10, -5, 0, +5, +10 deg
ANKLE_TUNED = {-10: [0.00, 2.50, -5.00, 0.00], -5: [0.00, 0.50, -7.50, 0.00], 0: [0.00, -2.00, -10.00, 2.00],
               5: [4.00, -2.00, -10.00, 4.00], 10: [8.00, -2.00, -10.00, 8.00]}
KNEE_TUNED = {-10: [11.97, 10.26, 16.33], -5: [11.12, 8.04, 13.86], 0: [10.26, 8.00, 13.86],
              5: [11.12, 8.04, 13.85], 10: [11.97, 10.26, 13.85]}
ANKLE_OPTIMIZED = {0: [5.60, -11.06, -16.00, 0.84], 5: [4.82, -14.78, -16.00, 0.75]}
# Table A.3 (c_0..c_4, per kg) and table 4.2
KNEE_K = ([2.525, -27.672, 96.030, -74.669, -13.291], [2.317, 2.949, -8.480, -41.999, 77.418])
ANKLE_D = ([0.00, 0.58, -3.18, 5.75, -3.41], [0.01, -0.02, 0.36, -1.60, 1.75])


def knee_w_k(p):
    return 0.005 * p**2 + 0.090 * p - 0.270, -0.001 * p**2 - 0.065 * p + 1.106


def ankle_w_d(p):
    return (-0.05 * p if p < 0 else 0.0), 0.5


def poly(coeffs, t):
    return sum(c * t**i for i, c in enumerate(coeffs))


@pytest.fixture(autouse=True)
def _keep_showwarning(monkeypatch):
    monkeypatch.setattr(warnings, "showwarning", warnings.showwarning)  # cli.main replaces it


def run_csv(capsys, *args):
    assert cli.main(["controller", *args, "--csv"]) == 0
    return pd.read_csv(io.StringIO(capsys.readouterr().out))


@pytest.mark.parametrize(("psi", "alpha"), [(-5.0, 0.67), (5.0, 1.0)])  # section 4.5: alpha 0.67 downslope
def test_knee_stiffness_is_eq_4_10_for_the_slope_and_mass(capsys, psi, alpha):
    table = run_csv(capsys, "--slope", str(psi), "--mass", "66", "--joint", "knee", "--points", "6")
    row = table[np.isclose(table["cycle_pct"], 20.0)].iloc[0]
    w1, w2 = knee_w_k(psi)
    expected = alpha * 66.0 * (w1 * poly(KNEE_K[0], 0.2) + w2 * poly(KNEE_K[1], 0.2)) + 50.0  # gamma = 50
    assert_allclose(row["stiffness_Nm_per_rad"], expected, rtol=1e-9)  # CSV keeps 10 significant digits


def test_ankle_damping_in_swing_is_the_constant_term_eq_4_11(capsys):
    table = run_csv(capsys, "--slope", "-10", "--mass", "50", "--joint", "ankle", "--points", "11")
    swing = table[table["cycle_pct"] >= 80.0]
    w1, w2 = ankle_w_d(-10.0)
    assert_allclose(swing["damping_Nms_per_rad"], 50.0 * (w1 * ANKLE_D[0][0] + w2 * ANKLE_D[1][0]), rtol=1e-9)
    assert (swing["state"] == 0).all()


def test_csv_has_one_row_per_point_and_joint(capsys):
    table = run_csv(capsys, "--slope", "2.5", "--mass", "66", "--points", "21")
    assert list(table.columns) == ["joint", "cycle_pct", "state", "stiffness_Nm_per_rad", "damping_Nms_per_rad",
                                   "ref_angle_deg"]
    assert table.groupby("joint").size().to_dict() == {"ankle": 21, "knee": 21}
    assert table["cycle_pct"].iloc[[0, 20]].tolist() == [0.0, 100.0]


def test_reference_angle_of_each_stance_state_is_table_4_1(capsys):
    table = run_csv(capsys, "--slope", "5", "--mass", "66", "--joint", "ankle", "--points", "101")
    by_state = table[table["state"] > 0].groupby("state")["ref_angle_deg"].agg(["min", "max"])
    assert_allclose(by_state["min"], ANKLE_TUNED[5][:3], atol=1e-12)
    assert_allclose(by_state["max"], ANKLE_TUNED[5][:3], atol=1e-12)  # constant within a state


@pytest.mark.parametrize("psi", [-10, -5, 0, 5, 10])
def test_reference_angles_at_a_tabulated_slope_are_table_4_1(capsys, psi):
    table = run_csv(capsys, "--slope", str(psi), "--reference-angles")
    ankle, knee = table[table["joint"] == "ankle"], table[table["joint"] == "knee"]
    assert_allclose(ankle["ref_angle_tuned_deg"], ANKLE_TUNED[psi], atol=1e-12)
    assert_allclose(knee["ref_angle_tuned_deg"], KNEE_TUNED[psi], atol=1e-12)
    if psi in ANKLE_OPTIMIZED:
        assert_allclose(ankle["ref_angle_optimized_deg"], ANKLE_OPTIMIZED[psi], atol=1e-12)


def test_reference_angles_at_2_5_deg_are_the_midpoint_of_0_and_5(capsys):
    table = run_csv(capsys, "--slope", "2.5", "--reference-angles")
    mid = lambda rows: (np.array(rows[0]) + np.array(rows[5])) / 2  # noqa: E731
    assert_allclose(table.loc[table["joint"] == "ankle", "ref_angle_tuned_deg"], mid(ANKLE_TUNED), atol=1e-12)
    assert_allclose(table.loc[table["joint"] == "knee", "ref_angle_tuned_deg"], mid(KNEE_TUNED), atol=1e-12)
    assert_allclose(table.loc[table["joint"] == "ankle", "ref_angle_optimized_deg"], mid(ANKLE_OPTIMIZED),
                    atol=1e-12)


def test_reference_angles_need_no_mass_and_print_as_text(capsys):
    assert cli.main(["controller", "--slope", "2.5", "--reference-angles", "--joint", "knee"]) == 0
    out = capsys.readouterr().out
    assert "table 4.1" in out and "ankle" not in out.split("\n", 1)[1]
    assert "13.855" in out  # knee state 3: (13.86 + 13.85) / 2


def test_json_holds_weights_tuning_and_parameters(capsys):
    assert cli.main(["controller", "--slope", "-5", "--mass", "66", "--points", "11", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["tuning"] == {"alpha": 0.67, "beta": 1.0, "gamma_Nm_per_rad": 50.0}
    assert_allclose(list(doc["weights"]["knee"].values())[:2], knee_w_k(-5.0), atol=1e-12)
    assert_allclose(doc["reference_angles_deg"]["ankle"], ANKLE_TUNED[-5], atol=1e-12)
    assert len(doc["parameters"]["ankle"]["stiffness_Nm_per_rad"]) == 11


def test_text_output_names_the_equations_and_lists_the_points(capsys):
    assert cli.main(["controller", "--slope", "2.5", "--mass", "66", "--joint", "ankle", "--points", "5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "eq. 4.10-4.11" in lines[0]
    assert lines[0].startswith("# slope +2.5 deg, body mass 66 kg")
    assert len([line for line in lines if line.strip().startswith("ankle")]) == 5


@pytest.mark.parametrize("slope", ["10.5", "-12", "nan"])
def test_slope_outside_the_tabulated_range_is_an_error_not_an_extrapolation(capsys, slope):
    assert cli.main(["controller", "--slope", slope, "--mass", "66"]) == 1
    err = capsys.readouterr().err
    assert "outside the tabulated range -10 to +10 deg" in err and "not extrapolated" in err


@pytest.mark.parametrize("mass", ["0", "-66"])
def test_non_positive_mass_is_an_error(capsys, mass):
    assert cli.main(["controller", "--slope", "0", "--mass", mass]) == 1
    assert "--mass must be a positive body mass in kg" in capsys.readouterr().err


def test_missing_mass_is_a_usage_error(capsys):
    assert cli.main(["controller", "--slope", "0"]) == 2
    assert "--mass KG is required" in capsys.readouterr().err


def test_fewer_than_two_points_is_an_error(capsys):
    assert cli.main(["controller", "--slope", "0", "--mass", "66", "--points", "1"]) == 1
    assert "--points must be 2 or more" in capsys.readouterr().err
