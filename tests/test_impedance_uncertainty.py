"""Tests for the bands, sensitivity, active constraints and options of the impedance fits (issue #35).

Truth comes from the table A.2 functions (gaitstats.impedance.published) on the synthetic
trajectory, with noise from gaitstats.impedance.synthetic.noisy_cycles.
"""

import json

import numpy as np
import pandas as pd
import pytest
from test_impedance_fit import _continuous_case, _widened

from gaitstats.cli import main
from gaitstats.errors import GaitDataError
from gaitstats.impedance import published, uncertainty
from gaitstats.impedance.continuous import fit_continuous, roughness_rows
from gaitstats.impedance.model import FitResult, from_monomial
from gaitstats.impedance.synthetic import noisy_cycles

STANCE_END = published.coefficients()["stance_end"]


@pytest.fixture(scope="module")
def ankle_fit():
    t, theta, omega, tau = _continuous_case("ankle")
    return (t, theta, omega, tau), fit_continuous(t, theta, omega, tau, joint="ankle", bounds=_widened("ankle"))


# --------------------------------------------------------------------------- sensitivity
def test_jacobian_equals_finite_differences_of_a_hand_written_torque(ankle_fit):
    (t, theta, omega, _), fit = ankle_fit
    stance = t < STANCE_END
    x = 2.0 * t[stance] / STANCE_END - 1.0
    a = np.concatenate([from_monomial(c, stance_end=STANCE_END)
                        for c in (fit.stiffness_coeffs, fit.damping_coeffs, fit.ref_angles_rad)])

    def torque(a):  # eq. 3.1 with Legendre stance polynomials, written out independently of the package
        K, D, r = (np.polynomial.legendre.legval(x, a[5 * i:5 * i + 5]) for i in range(3))
        return K * (theta[stance] - r) + D * omega[stance]

    h = 1e-6 * np.maximum(np.abs(a), 1.0)
    fd = np.column_stack([(torque(a + h[j] * np.eye(15)[j]) - torque(a - h[j] * np.eye(15)[j])) / (2 * h[j])
                          for j in range(15)])
    J, names = uncertainty.jacobian(fit, theta[stance], omega[stance])
    # the torque is bilinear: central differences are exact up to rounding
    np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())
    s = np.linalg.svd(fd / np.linalg.norm(fd, axis=0), compute_uv=False)
    sens = uncertainty.sensitivity(fit, theta[stance], omega[stance])
    # about 1.5e7 on this trajectory (docs/impedance.md); so large a ratio carries the differences' rounding
    # to its smallest singular value, hence 1e-3
    assert sens["condition_number"] == pytest.approx(s[0] / s[-1], rel=1e-3)
    assert sens["condition_number"] > 1e6
    assert names[0] == "K_P0" and names[-1] == "theta_ref_P4"


def test_constant_angle_leaves_stiffness_and_reference_unresolved():
    # theta constant, K constant: K (theta - theta_ref) depends on K and theta_ref only through their
    # product, so a K-theta_ref combination is unresolved and D is not in it
    t = np.linspace(0.0, 0.6, 61)
    theta, omega = np.full(t.size, 0.1), np.sin(2 * np.pi * t)
    fit = FitResult("continuous", STANCE_END, np.array([100.0, 0, 0, 0, 0]), np.array([1.0, 0, 0, 0, 0]),
                    np.array([0.05, 0, 0, 0, 0]), np.array([0.0]), 1, np.zeros(1), t, np.ones(t.size),
                    np.ones(t.size), settings={"bounds": {"K_Nm_per_rad": [0, 200], "D_Nms_per_rad": [0, 3],
                                                          "theta_ref_deg": [-30, 30]}})
    sens = uncertainty.sensitivity(fit, theta, omega)
    assert sens["condition_number"] > 1e12
    share = sens["unresolved"][0]["share"]
    assert share["D"] < 1e-12 and share["K"] > 1e-3 and share["theta_ref"] > 1e-3


# --------------------------------------------------------------------------- bands
def test_noise_free_cycles_give_bands_of_zero_width_around_the_truth():
    t, theta, omega, tau = _continuous_case("ankle")
    cycles = [np.tile(a, (5, 1)) for a in (theta, omega, tau)]

    def fit_fn(*c):
        return fit_continuous(*c, joint="ankle", bounds=_widened("ankle"))
    fit, bands = uncertainty.bootstrap_bands(fit_fn, t, *cycles, rng=np.random.default_rng(0), resamples=3)
    K, D, ref = published.continuous_parameters("ankle", fit.phase)
    assert bands.method == "cycle bootstrap"
    for name, truth in (("K", K), ("D", D), ("theta_ref", np.rad2deg(ref))):
        # recovery as in test_impedance_fit (K 0.01 %, D 0.04 % of peak): well inside 0.1 %
        assert np.max(np.abs(bands.estimate[name] - truth)) < 1e-3 * np.max(np.abs(truth))
        np.testing.assert_allclose(bands.width(name), 0.0, atol=1e-9 * bands.ranges[name])   # identical resamples
        assert not bands.undetermined(name).any()


def test_bands_from_noisy_cycles_cover_the_truth_at_90_pct_of_stance():
    # the case: 1 % torque noise, 0.5 deg angle error, 20 cycles; here 3 data sets x 40
    # resamples (benchmarks/bench_impedance.py --coverage runs 100 x 100)
    for seed in range(3):
        rng = np.random.default_rng(100 + seed)
        t, theta, omega, tau, truth = noisy_cycles("ankle", n_cycles=20, rng=rng)
        b = _widened("ankle")
        fit = fit_continuous(t, theta.mean(0), omega.mean(0), tau.mean(0), joint="ankle", bounds=b,
                             cost_tol=uncertainty.BOOTSTRAP_COST_TOL)

        def refit(*c, fit=fit, b=b):
            return fit_continuous(*c, joint="ankle", bounds=b, initial_ref_rad=fit.ref_angles_rad,
                                  cost_tol=uncertainty.BOOTSTRAP_COST_TOL)
        _, bands = uncertainty.bootstrap_bands(refit, t, theta, omega, tau, rng=rng, resamples=40, fit=fit)
        stance = t < STANCE_END
        for name, true in (("K", truth["K"]), ("D", truth["D"]), ("theta_ref", np.rad2deg(truth["theta_ref"]))):
            inside = (bands.lower[name] <= true[stance] + 1e-9) & (true[stance] <= bands.upper[name] + 1e-9)
            assert inside.mean() >= 0.9, (seed, name, inside.mean())
        assert bands.undetermined("D").mean() > 0.5        # the finding: D is not determined by these data
        assert not bands.undetermined("theta_ref").any()   # theta_ref is, to a few degrees


def test_residual_bootstrap_of_a_noise_free_mean_curve_has_negligible_width(ankle_fit):
    (t, theta, omega, tau), fit = ankle_fit

    def refit(*c):
        return fit_continuous(*c, joint="ankle", bounds=_widened("ankle"), initial_ref_rad=fit.ref_angles_rad,
                              cost_tol=uncertainty.BOOTSTRAP_COST_TOL)
    _, bands = uncertainty.bootstrap_bands(refit, t, theta, omega, tau, rng=np.random.default_rng(1), resamples=5,
                                           fit=fit)
    assert bands.method == "residual block bootstrap" and bands.block >= 1
    for name in uncertainty.PARAMETERS:   # residuals are 1e-5 % of peak: the refits stay within 0.1 % of the range
        assert np.max(bands.width(name)) < 1e-3 * bands.ranges[name]


def test_block_length_is_the_first_lag_of_non_positive_autocorrelation():
    r = np.sin(2 * np.pi * np.arange(4000) / 41.0)    # ACF ~ cos(2 pi lag / 41): 0.04 at lag 10, < 0 at 11
    assert uncertainty.block_length(r) == 11


# --------------------------------------------------------------------------- constraints and options
def test_a_narrowed_stiffness_bound_is_reported_active_where_K_sits_on_it():
    t, theta, omega, tau = _continuous_case("ankle")
    b = _widened("ankle") | {"K_Nm_per_rad": (19.0, 150.0)}       # table A.2 ankle K peaks at 250
    fit = fit_continuous(t, theta, omega, tau, joint="ankle", bounds=b)
    grid = np.linspace(0.0, STANCE_END, 201)[:-1]     # the grid the bounds are imposed on (the last point is toe off)
    active = uncertainty.active_constraints(fit, grid)
    K, _, _ = fit.parameters(grid)
    on = active["K_at_bound"].to_numpy() == "upper"
    assert on.any() and np.allclose(K[on], 150.0, atol=1e-3)
    summary = uncertainty.constraint_summary(fit, active)
    assert summary["K upper bound"]["active"] and not summary["D upper bound"]["active"]
    assert fit.active["19 <= K <= 150 (eq. 3.13, table 3.4)"]


def test_end_constraints_off_fits_curves_that_break_eq_3_17():
    t, theta, omega, tau = _continuous_case("ankle")
    theta = theta - np.deg2rad(20.0)     # toe-off angle below -12 deg: infeasible with eq. 3.17
    with pytest.raises(GaitDataError, match="infeasible"):
        fit_continuous(t, theta, omega, tau, joint="ankle")
    fit = fit_continuous(t, theta, omega, tau, joint="ankle", end_constraints=False, cost_tol=1e-4)
    assert fit.settings["end_constraints"] is False
    assert not any("3.16" in label or "3.17" in label for label in fit.violations)


def test_zero_smoothness_is_the_thesis_fit_and_a_weight_smooths(ankle_fit):
    (t, theta, omega, tau), fit = ankle_fit
    same = fit_continuous(t, theta, omega, tau, joint="ankle", bounds=_widened("ankle"), smoothness=0.0)
    np.testing.assert_array_equal(same.stiffness_coeffs, fit.stiffness_coeffs)    # the same arithmetic
    smooth = fit_continuous(t, theta, omega, tau, joint="ankle", bounds=_widened("ankle"), smoothness=1e-4)

    def roughness(f):   # the penalised quantity: K, D, theta_ref roughness per bound range (roughness_rows)
        R_kd, R_ref = roughness_rows(stance_end=STANCE_END, order=4, b=f.settings["bounds"])
        kd = np.concatenate([from_monomial(c, stance_end=STANCE_END) for c in (f.stiffness_coeffs, f.damping_coeffs)])
        return np.sum((R_kd @ kd) ** 2) + np.sum((R_ref @ from_monomial(f.ref_angles_rad, stance_end=STANCE_END)) ** 2)
    assert roughness(smooth) < 0.5 * roughness(fit)
    assert smooth.torque_rms_error_pct_of_peak > fit.torque_rms_error_pct_of_peak


def test_gcv_picks_no_penalty_for_noise_free_data_and_reports_every_candidate(ankle_fit):
    (t, theta, omega, tau), _ = ankle_fit
    stance = t < STANCE_END

    def fit_fn(lam):
        return fit_continuous(t, theta, omega, tau, joint="ankle", bounds=_widened("ankle"), smoothness=lam)
    best, table = uncertainty.choose_smoothness(fit_fn, theta[stance], omega[stance], weights=[0.0, 1e-8, 1e-5])
    assert best == 0.0                           # exact data: any penalty only adds residual
    assert list(table.columns) == ["smoothness", "rss", "dof", "gcv"] and table["gcv"].notna().all()


# --------------------------------------------------------------------------- command line
def _write(path, t, theta, omega, tau, **extra):
    pd.DataFrame({**extra, "cycle_pct": 100 * t, "ankle_angle_rad": theta, "ankle_velocity_rad_s": omega,
                  "ankle_moment_Nm": tau}).to_csv(path, index=False)


def _error(capsys):
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("error: ")
    return err


@pytest.mark.parametrize("content, expected", [("", "the file is empty"),
                                               ("cycle_pct,ankle_angle_rad\n", "no data rows")])
def test_cli_empty_or_header_only_curves_are_one_error_line(tmp_path, capsys, content, expected):
    (tmp_path / "e.csv").write_text(content)
    assert main(["impedance", "fit", str(tmp_path / "e.csv"), "--scheme", "continuous"]) == 1
    err = _error(capsys)
    assert "e.csv" in err and expected in err


@pytest.mark.parametrize("order, expected", [("reversed", "reversed phase"), ("swapped", "does not increase")])
def test_cli_refuses_rows_out_of_order_instead_of_sorting(tmp_path, capsys, order, expected):
    t, theta, omega, tau = _continuous_case("ankle")
    index = np.arange(t.size)[::-1] if order == "reversed" else np.r_[0, 2, 1, 3:t.size]
    _write(tmp_path / "o.csv", t[index], theta[index], omega[index], tau[index])
    assert main(["impedance", "fit", str(tmp_path / "o.csv"), "--scheme", "continuous"]) == 1
    err = _error(capsys)
    assert "o.csv" in err and "cycle_pct" in err and expected in err


def test_cli_names_a_nan_row_as_nan_with_its_column_and_line(tmp_path, capsys):
    t, theta, omega, tau = _continuous_case("ankle")
    tau = tau.copy()
    tau[7] = np.nan
    _write(tmp_path / "n.csv", t, theta, omega, tau)
    assert main(["impedance", "fit", str(tmp_path / "n.csv"), "--scheme", "continuous"]) == 1
    err = _error(capsys)
    assert "n.csv" in err and "'ankle_moment_Nm' is NaN" in err and "line 9" in err   # header is line 1


def test_cli_catches_small_degree_values_in_a_rad_column_by_the_velocity(tmp_path, capsys):
    # degrees x 0.1 (5.7 x the radians): inside the plausible angle band, but the angle changes 5.7 times
    # faster than the velocity says (a 6.9-s stride)
    t, theta, omega, tau = _continuous_case("ankle")
    _write(tmp_path / "d.csv", t, 0.1 * np.rad2deg(theta), omega, tau)
    assert main(["impedance", "fit", str(tmp_path / "d.csv"), "--scheme", "continuous"]) == 1
    err = _error(capsys)
    assert "d.csv" in err and "ankle_angle_rad" in err and "stride time" in err


def test_cli_infeasible_fit_names_file_condition_and_constraint(tmp_path, capsys):
    t, theta, omega, tau = _continuous_case("ankle")
    _write(tmp_path / "i.csv", t, theta - np.deg2rad(20.0), omega, tau, condition="slow")
    assert main(["impedance", "fit", str(tmp_path / "i.csv"), "--scheme", "continuous", "--resamples", "0"]) == 1
    err = _error(capsys)
    assert "i.csv" in err and "condition slow" in err and "eq. 3.15" in err


def test_cli_bounds_and_no_end_constraints_are_applied_and_echoed(tmp_path, capsys):
    t, theta, omega, tau = _continuous_case("ankle")
    _write(tmp_path / "c.csv", t, theta - np.deg2rad(20.0), omega, tau)
    (tmp_path / "b.yaml").write_text("D: [0.05, 3.2]\n")
    assert main(["impedance", "fit", str(tmp_path / "c.csv"), "--scheme", "continuous", "--no-end-constraints",
                 "--bounds", "K=19:263", "--bounds", str(tmp_path / "b.yaml"), "--bounds", "theta_ref=-40:40",
                 "--resamples", "3", "--bands", str(tmp_path / "bands.csv"), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["settings"]["bounds"] == {"K_Nm_per_rad": [19.0, 263.0], "D_Nms_per_rad": [0.05, 3.2],
                                         "theta_ref_deg": [-40.0, 40.0]}
    assert doc["options"]["end_constraints"] is False and doc["settings"]["end_constraints"] is False
    assert doc["bands"]["method"] == "residual block bootstrap" and doc["bands"]["resamples"] == 3
    assert "condition_number" in doc["sensitivity"] and "K upper bound" in doc["active_constraints"]
    bands = pd.read_csv(tmp_path / "bands.csv")
    assert {"K_lower_Nm_per_rad", "D_undetermined", "theta_ref_at_bound"} <= set(bands.columns)


def test_cli_uses_the_cycle_bootstrap_when_the_table_has_cycles(tmp_path, capsys):
    t, theta, omega, tau, _ = noisy_cycles("ankle", n_cycles=4, rng=np.random.default_rng(5))
    frames = [pd.DataFrame({"cycle": k, "cycle_pct": 100 * t, "ankle_angle_rad": theta[k],
                            "ankle_velocity_rad_s": omega[k], "ankle_moment_Nm": tau[k]}) for k in range(4)]
    pd.concat(frames).to_csv(tmp_path / "cycles.csv", index=False)
    assert main(["impedance", "fit", str(tmp_path / "cycles.csv"), "--scheme", "continuous", "--bounds", "K=19:263",
                 "--bounds", "D=0.095:3.15", "--bounds", "theta_ref=-12.6:12.6", "--resamples", "3", "--json"]) == 0
    # noisy cycles: eq. 3.20 alone does not hold within 5000 iterations; --cost-tol (default 1e-4) stops the crawl
    doc = json.loads(capsys.readouterr().out)
    assert doc["cycles"] == 4 and doc["bands"]["method"] == "cycle bootstrap"


def test_cli_unknown_bound_key_is_refused_naming_the_keys(capsys):
    assert main(["impedance", "fit", "x.csv", "--scheme", "continuous", "--bounds", "stiffness=1:2"]) == 1
    assert "unknown bound 'stiffness'" in _error(capsys)
