"""Tests for the impedance fits (gaitstats.impedance.discrete / continuous, thesis sections 3.2-3.3).

The generating functions come from the published tables through gaitstats.impedance.published;
the fits must give them back from the torque alone.
"""

import numpy as np
import pytest

from gaitstats.errors import GaitDataError
from gaitstats.impedance import published
from gaitstats.impedance._qp import CONSTRAINT_TOL, QuadraticProgram, bounds, equal
from gaitstats.impedance.continuous import TABLE_3_4_BOUNDS, fit_continuous
from gaitstats.impedance.discrete import fit_discrete
from gaitstats.impedance.model import polynomial
from gaitstats.impedance.synthetic import meet_discrete_constraints, trajectory

STANCE_END = published.coefficients()["stance_end"]


def _set_a_case():
    """Ankle torque of table A.1 set A K, D (moved into eq. 3.5-3.7) and table 3.2 angles."""
    ls = published.coefficients()["level_sets"]
    k = meet_discrete_constraints(ls["stiffness_coeffs_Nm_per_rad"]["A"], stance_end=STANCE_END)
    d = meet_discrete_constraints(ls["damping_coeffs_Nms_per_rad"]["A"], stance_end=STANCE_END)
    refs = np.asarray(ls["theta_ref_optimized_rad"]["A"])
    starts = [lo for lo, _ in ls["sections"]["A"]]

    def smooth_ref(t):  # the trajectory deflects from a smooth version of the section angles
        return np.interp(t, [0.0, 0.2, 0.45, STANCE_END], [refs[0], refs[1], refs[2], refs[2]])

    t, theta, omega = trajectory(smooth_ref, joint="ankle", stance_end=STANCE_END)
    stance = t < STANCE_END
    K = np.where(stance, polynomial(k, t), k[0])
    D = np.where(stance, polynomial(d, t), d[0])
    ref = refs[np.searchsorted(starts, t, side="right") - 1]
    tau = published.impedance_torque_Nm(theta, omega, stiffness_Nm_per_rad=K, damping_Nms_per_rad=D,
                                        ref_angle_rad=ref)
    return t, theta, omega, tau, K, D, refs, starts


@pytest.fixture(scope="module")
def set_a_fit():
    t, theta, omega, tau, K, D, refs, starts = _set_a_case()
    return fit_discrete(t, theta, omega, tau, section_starts=starts), (t, K, D, refs)


def test_discrete_fit_reproduces_the_torque_to_under_1_pct_of_peak(set_a_fit):
    fit, _ = set_a_fit
    assert fit.torque_rms_error_pct_of_peak < 1.0


def test_discrete_fit_recovers_K_D_within_2_pct_and_table_3_2_angles(set_a_fit):
    fit, (t, K, D, refs) = set_a_fit
    stance = t < STANCE_END
    K_fit, D_fit, _ = fit.parameters(t)
    # 2 % of the function's peak over stance: the tolerance, relative to scale (K crosses 0)
    assert np.max(np.abs(K_fit - K)[stance]) < 0.02 * np.max(K[stance])
    assert np.max(np.abs(D_fit - D)[stance]) < 0.02 * np.max(D[stance])
    np.testing.assert_allclose(fit.ref_angles_rad, refs, atol=1e-3)  # 0.06 deg; table 3.2 has 4 decimals


def test_discrete_fit_meets_eq_3_5_to_3_8_to_1e_6(set_a_fit):
    fit, _ = set_a_fit
    assert set(fit.violations) >= {"K >= 0 (eq. 3.5)", "D >= 0 (eq. 3.5)", "continuity of K and D at toe off (eq. 3.7)"}
    assert max(fit.violations.values()) <= CONSTRAINT_TOL
    grid = np.linspace(0.0, STANCE_END - 1e-12, 500)
    K, D, _ = fit.parameters(grid)
    assert K.min() >= -1e-6 and D.min() >= -1e-6
    K_end, D_end, _ = fit.parameters(np.array([STANCE_END - 1e-12, STANCE_END, 1.0]))
    np.testing.assert_allclose(K_end, K_end[0], atol=1e-6)     # eq. 3.6-3.7
    np.testing.assert_allclose(D_end, D_end[0], atol=1e-6)


def test_discrete_fit_converges_by_eq_3_20(set_a_fit):
    fit, _ = set_a_fit
    assert fit.iterations >= 5 and sum(fit.step_changes[-5:]) <= 0.01


def _continuous_case(joint):
    c = published.coefficients()["continuous"][joint]
    t, theta, omega = trajectory(lambda t: polynomial(c["theta_ref_coeffs_rad"], t), joint=joint,
                                 stance_end=STANCE_END)
    K, D, ref = published.continuous_parameters(joint, t)
    tau = published.impedance_torque_Nm(theta, omega, stiffness_Nm_per_rad=K, damping_Nms_per_rad=D,
                                        ref_angle_rad=ref)
    return t, theta, omega, tau


def _widened(joint):
    # table A.2 as printed leaves table 3.4 by a hair (ankle K peaks at 250.03, D dips to 0.095;
    # knee K 19.92, D 0.098): widen the bounds by 5 % so the generating truth is feasible
    return {key: (0.95 * lo if lo > 0 else lo, 1.05 * hi) for key, (lo, hi) in TABLE_3_4_BOUNDS[joint].items()}


@pytest.fixture(scope="module", params=["ankle", "knee"])
def continuous_fit(request):
    joint = request.param
    t, theta, omega, tau = _continuous_case(joint)
    return joint, fit_continuous(t, theta, omega, tau, joint=joint, bounds=_widened(joint))


def test_continuous_fit_converges_and_reproduces_the_torque(continuous_fit):
    joint, fit = continuous_fit
    assert sum(fit.step_changes[-5:]) <= 0.01                      # eq. 3.20
    assert fit.torque_rms_error_pct_of_peak < 1.0
    assert max(fit.violations.values()) <= CONSTRAINT_TOL


def test_continuous_fit_returns_table_A2_functions_within_the_identifiable_accuracy(continuous_fit):
    joint, fit = continuous_fit
    K_fit, D_fit, ref_fit = fit.parameters(fit.phase)
    K, D, ref = published.continuous_parameters(joint, fit.phase)
    # K (theta - theta_ref) and D dtheta/dt trade off along a nearly flat valley (docs/impedance.md,
    # "identifiability"); with exact sub-problem solutions the alternation follows it down to the truth
    # (ankle K 0.01 %, D 0.04 %; knee 0.02 %, 0.05 %), so the 2 % holds with a wide margin;
    # theta_ref is pinned by eq. 3.16-3.17.
    assert np.max(np.abs(K_fit - K)) < 0.02 * np.max(K)
    assert np.max(np.abs(D_fit - D)) < 0.02 * np.max(D)
    assert np.max(np.abs(ref_fit - ref)) < np.deg2rad(0.1)


def test_continuous_fit_meets_eq_3_16_and_3_17(continuous_fit):
    joint, fit = continuous_fit
    t, theta, _, _ = _continuous_case(joint)
    _, _, ref = fit.parameters(np.array([0.0, STANCE_END - 1e-12]))
    np.testing.assert_allclose(ref, [theta[-1], np.interp(STANCE_END, t, theta)], atol=1e-6)


def test_infeasible_sub_problem_names_the_constraint():
    t, theta, omega, tau = _continuous_case("ankle")
    theta = theta - np.deg2rad(20.0)           # toe-off angle below the -12 deg bound of table 3.4
    with pytest.raises(GaitDataError, match=r"infeasible.*-12 <= theta_ref <= 12 deg \(eq\. 3\.15"):
        fit_continuous(t, theta, omega, tau, joint="ankle")


def test_quadratic_program_equals_cvxpy_with_clarabel():
    cp = pytest.importorskip("cvxpy")
    rng = np.random.default_rng(3)
    A, f, tau = rng.normal(size=(40, 5)), rng.normal(size=40), rng.normal(size=40)
    rows = rng.normal(size=(8, 5))
    qp = QuadraticProgram("test", [bounds("box", rows, -0.2, 0.3), equal("sum", np.ones(5), 0.1)])
    x = cp.Variable(5)
    problem = cp.Problem(cp.Minimize(cp.sum_squares(A @ x + f - tau)),
                         [rows @ x >= -0.2, rows @ x <= 0.3, cp.sum(x) == 0.1])
    problem.solve(solver=cp.CLARABEL)
    np.testing.assert_allclose(qp.solve(A, f, tau), x.value, atol=1e-6)   # both at Clarabel's 1e-8 gap


# --------------------------------------------------------------------------- families (chapter 4)
def _known_family():
    """K of five slopes from an orthogonalised table A.3 ankle basis and table 4.2-like weights."""
    basis = published.coefficients()["slopes"]["basis_coeffs_per_kg"]["ankle"]["stiffness"]
    u = np.linspace(0.0, 1.0, 101)
    raw = np.array([polynomial(basis[c], u * STANCE_END) for c in ("comp1", "comp2")])
    q, _ = np.linalg.qr(raw.T)                               # orthonormal pair spanning comp1, comp2
    true_basis = q.T
    slopes = np.array([-10.0, -5.0, 0.0, 5.0, 10.0])
    # first component dominant; weight columns orthogonal (sum(slopes) = 0, sum(slopes^2) = 250), else
    # an SVD returns a rotation of the basis within the same span, not the basis itself
    weights = np.column_stack([20.0 + 0.5 * slopes, 0.375 - 0.3 * slopes])
    return u, slopes, true_basis, weights


def test_pca_returns_a_known_two_component_basis_and_its_weights():
    from gaitstats.impedance.family import pca_basis

    u, slopes, true_basis, weights = _known_family()
    basis, w, explained = pca_basis(weights @ true_basis, n_components=2)
    for j in range(2):
        sign = np.sign(basis[j] @ true_basis[j])               # up to sign; both are unit norm
        np.testing.assert_allclose(sign * basis[j], true_basis[j], atol=1e-9)
        np.testing.assert_allclose(sign * w[:, j], weights[:, j], atol=1e-9)
    assert explained.sum() == pytest.approx(1.0, abs=1e-12)   # exactly two components


def test_weight_functions_recover_table_4_2_forms():
    from gaitstats.impedance.family import fit_weight, weight_value

    slopes = np.array([-10.0, -5.0, -2.5, 0.0, 5.0, 10.0])
    spec = published.coefficients()["slopes"]["weights"]["ankle"]["w_K1"]   # -0.137 psi - 0.060 below 0
    w = np.array([published.slope_weights("ankle", slope_deg=s)["w_K1"] for s in slopes])
    coeffs = fit_weight(slopes, w, form="linear_below_zero")
    np.testing.assert_allclose(coeffs, spec["coeffs"], atol=1e-12)
    assert weight_value(coeffs, 3.0, form="linear_below_zero") == 0.0


def test_family_controller_gives_the_generating_functions_at_a_new_condition():
    from gaitstats.impedance.family import fit_family
    from gaitstats.impedance.model import FitResult

    u, slopes, true_basis, weights = _known_family()
    fits = []
    for w in weights:
        k = np.polynomial.polynomial.polyfit(u * STANCE_END, w @ true_basis, 4)  # exact: quartics
        fits.append(FitResult("continuous", STANCE_END, k, 0.1 * k, np.zeros(5), np.array([0.0]), 1,
                              np.zeros(1), u, u, u))
    family = fit_family(slopes, fits, weight_forms=("linear", "linear"))
    t = np.linspace(0.0, STANCE_END * 0.999, 50)
    K, D = family.parameters(t, condition=2.5, mass_kg=70.0)
    w_true = np.array([20.0 + 0.5 * 2.5, 0.375 - 0.3 * 2.5])
    expected = 70.0 * (w_true @ true_basis)
    np.testing.assert_allclose(K, np.interp(t / STANCE_END, u, expected), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(D, 0.1 * K, rtol=1e-6, atol=1e-6)


# --------------------------------------------------------------------------- command line
def _write_curves(path, t, theta, omega, tau, *, moment_col="ankle_moment_Nm"):
    import pandas as pd

    pd.DataFrame({"cycle_pct": 100 * t, "ankle_angle_rad": theta, "ankle_velocity_rad_s": omega,
                  moment_col: tau}).to_csv(path, index=False)


def test_cli_discrete_fit_prints_json(tmp_path, capsys):
    import json

    from gaitstats.cli import main

    t, theta, omega, tau, *_ = _set_a_case()
    _write_curves(tmp_path / "curves.csv", t, theta, omega, tau)
    assert main(["impedance", "fit", str(tmp_path / "curves.csv"), "--scheme", "discrete", "--sets", "A",
                 "--resamples", "0", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["scheme"] == "discrete" and doc["torque_rms_error_pct_of_peak"] < 1.0
    assert len(doc["ref_angles_rad"]) == 4


def test_cli_missing_column_is_one_error_line_naming_file_and_column(tmp_path, capsys):
    from gaitstats.cli import main

    t, theta, omega, tau, *_ = _set_a_case()
    _write_curves(tmp_path / "c.csv", t, theta, omega, tau, moment_col="ankle_torque")
    assert main(["impedance", "fit", str(tmp_path / "c.csv"), "--scheme", "discrete"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "c.csv" in err and "ankle_moment_Nm" in err


def test_cli_degrees_in_a_rad_column_are_refused(tmp_path, capsys):
    from gaitstats.cli import main

    t, theta, omega, tau, *_ = _set_a_case()
    _write_curves(tmp_path / "d.csv", t, np.rad2deg(theta), omega, tau)
    assert main(["impedance", "fit", str(tmp_path / "d.csv"), "--scheme", "continuous"]) == 1
    assert "ankle_angle_deg" in capsys.readouterr().err
