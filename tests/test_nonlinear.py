"""Tests of gaitstats/nonlinear.py: Kantz's S(dn) against TISEAN lyap_k, the toe-off exponent, nolds."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.nonlinear import (
    kantz_slopes,
    kantz_stretching,
    lyap_k_radii,
    lyapunov_kantz_toe_off,
    nolds_lyap_r,
)

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared"
KANTZ_REFERENCE = SHARED / "reference" / "kantz"
CASES = ["henon", "logistic", "lc_relax_section"]

needs_reference = pytest.mark.skipif(
    not KANTZ_REFERENCE.is_dir(),
    reason=f"TISEAN lyap_k reference outputs not found at {KANTZ_REFERENCE} (the shared folder beside the project)",
)


def _lyap_k_options(case: str) -> dict[str, int]:
    """Parse -m -M -d -s -t of the lyap_k command line recorded in params.json."""
    command = json.loads((KANTZ_REFERENCE / case / "params.json").read_text())["lyap_k_command"]
    flags = {word[1]: int(word[2:]) for word in command.split() if word[:2] in {"-m", "-M", "-d", "-s", "-t"}}
    return {"dim_min": flags["m"], "dim_max": flags["M"], "delay": flags["d"], "steps": flags["s"],
            "theiler_window": flags["t"]}


@lru_cache(maxsize=None)
def _ours_and_tisean(case: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    x = np.loadtxt(KANTZ_REFERENCE / case / "input.dat")
    ours = kantz_stretching(x, radii=lyap_k_radii(x), **_lyap_k_options(case))
    return ours, pd.read_csv(KANTZ_REFERENCE / case / "lyap_k.csv")


# --- Kantz stretching function against TISEAN 3.0.1 lyap_k ------------------------------------

@needs_reference
@pytest.mark.parametrize("case", CASES)
def test_stretching_has_exactly_the_rows_of_lyap_k(case):
    ours, tisean = _ours_and_tisean(case)
    assert ours[["dim", "dn"]].to_numpy().tolist() == tisean[["dim", "dn"]].to_numpy().tolist()


@needs_reference
@pytest.mark.parametrize("case", CASES)
def test_stretching_counts_equal_lyap_k(case):
    ours, tisean = _ours_and_tisean(case)
    np.testing.assert_array_equal(ours["count"].to_numpy(), tisean["count"].to_numpy())


@needs_reference
@pytest.mark.parametrize("case", CASES)
def test_stretching_equals_lyap_k_to_print_precision(case):
    ours, tisean = _ours_and_tisean(case)
    # lyap_k prints %e (7 significant digits): a correctly rounded value is within 5e-7 relative.
    np.testing.assert_allclose(ours["S"], tisean["S"], rtol=5e-7, atol=0)


@needs_reference
@pytest.mark.parametrize("case", CASES)
def test_default_radii_are_those_of_lyap_k(case):
    ours, tisean = _ours_and_tisean(case)
    # same %e print precision for epsilon as for S
    np.testing.assert_allclose(ours["epsilon"], tisean["epsilon"], rtol=5e-7, atol=0)


@needs_reference
@pytest.mark.parametrize("case", CASES)
def test_slopes_of_lyap_k_output_match_the_reference_read_off(case):
    params = json.loads((KANTZ_REFERENCE / case / "params.json").read_text())
    first, last = params["fit_range_dn"]
    _, tisean = _ours_and_tisean(case)
    slopes = kantz_slopes(tisean, dn_first=first, dn_last=last).sort_values(["dim", "epsilon"])
    expected = [block["slope_per_sample"] for block in params["lyap_k_blocks"]]
    # params.json gives the slopes rounded to 6 decimals
    np.testing.assert_allclose(slopes["slope_per_sample"], expected, rtol=0, atol=5e-7 + 1e-12)


@needs_reference
def test_slopes_report_the_reference_count_at_dn_0():
    params = json.loads((KANTZ_REFERENCE / "henon" / "params.json").read_text())
    ours, _ = _ours_and_tisean("henon")
    slopes = kantz_slopes(ours, dn_first=2, dn_last=8).sort_values(["dim", "epsilon"])
    assert slopes["count"].tolist() == [block["count"] for block in params["lyap_k_blocks"]]


def _logistic(n: int) -> np.ndarray:
    x, out = 0.1234567890123, np.empty(n)
    for _ in range(1000):  # leave the transient
        x = 4.0 * x * (1.0 - x)
    for k in range(n):
        out[k] = x
        x = 4.0 * x * (1.0 - x)
    return out


def test_logistic_map_at_r4_gives_ln2_per_iteration():
    x = _logistic(3000)
    table = kantz_stretching(x, dim_min=2, dim_max=2, delay=1, steps=10, theiler_window=0, radii=lyap_k_radii(x))
    slopes = kantz_slopes(table, dn_first=1, dn_last=6)["slope_per_sample"]
    # finite-epsilon bias of Kantz's method: TISEAN's own logistic blocks span 0.696-0.704
    np.testing.assert_allclose(slopes, math.log(2.0), atol=0.015)


def _direct_lyap_k(x, *, dim_min, dim_max, delay, steps, theiler_window, radii):
    """The lyap_k definition evaluated literally, one reference point and neighbour at a time."""
    y = (x - x.min()) / (x.max() - x.min())
    n_ref = len(y) - steps - (dim_max - 1) * delay
    rows = []
    for radius in radii:
        eps = radius / (x.max() - x.min())
        for m in range(dim_min, dim_max + 1):
            def vector(i, m=m):
                return y[i + delay * np.arange(m)]
            logs = [[] for _ in range(steps + 1)]
            for i in range(n_ref):
                nbrs = [j for j in range(n_ref) if abs(i - j) > theiler_window
                        and np.sum((vector(i) - vector(j)) ** 2) <= eps**2]
                for dn in range(steps + 1):
                    d2 = [np.sum((vector(i + dn) - vector(j + dn)) ** 2) for j in nbrs]
                    d2 = [v for v in d2 if v > 0]
                    if d2:
                        logs[dn].append(0.5 * math.log(np.mean(d2)))
            rows += [(radius, m, dn, np.mean(v), len(v)) for dn, v in enumerate(logs) if v]
    return pd.DataFrame(rows, columns=["epsilon", "dim", "dn", "S", "count"])


@pytest.mark.parametrize("max_boxes", [1024, 2, 1])
def test_stretching_with_delay_window_ties_and_boxes_equals_direct_definition(monkeypatch, max_boxes):
    # Integers from a small alphabet give exactly repeated vectors (zero distances are
    # skipped), delay 2 and window 3 are paths the TISEAN cases do not take, and dim 1 uses
    # one-dimensional boxes.  Fewer, larger boxes than the radius needs (2 per axis, or
    # one box for all) must give the same pairs.
    from gaitstats import _kantz_kernel

    monkeypatch.setattr(_kantz_kernel, "MAX_BOXES_PER_AXIS", max_boxes)
    x = np.random.default_rng(5).integers(0, 4, size=90).astype(float)
    options = dict(dim_min=1, dim_max=3, delay=2, steps=4, theiler_window=3, radii=[0.2, 0.4, 0.8])
    ours, direct = kantz_stretching(x, **options), _direct_lyap_k(x, **options)
    assert (direct["count"] < direct.groupby(["epsilon", "dim"])["count"].transform("max")).any()  # zeros skipped
    assert ours[["epsilon", "dim", "dn", "count"]].to_numpy().tolist() == \
        direct[["epsilon", "dim", "dn", "count"]].to_numpy().tolist()
    np.testing.assert_allclose(ours["S"], direct["S"], rtol=1e-12)  # same sums in another order


def test_radii_can_be_given_in_data_units():
    x = np.linspace(-2.0, 3.0, 11)  # range 5
    np.testing.assert_allclose(lyap_k_radii(x, eps_min=0.01, eps_max=0.1, n_eps=3),
                               [0.01, 0.01 * math.sqrt(10.0), 0.1], rtol=1e-15)  # float rounding only


def test_radii_refuse_eps_min_above_eps_max():
    with pytest.raises(GaitDataError, match="eps_min .* is larger than eps_max"):
        lyap_k_radii(np.arange(10.0), eps_min=0.5, eps_max=0.1)


def _kantz(x, **changes):
    options = dict(dim_min=2, dim_max=2, delay=1, steps=5, theiler_window=0, radii=[0.1, 0.2])
    return kantz_stretching(x, **{**options, **changes})


def test_stretching_refuses_too_few_samples():
    with pytest.raises(GaitDataError, match="too few samples"):
        _kantz(np.arange(7.0))


def test_stretching_refuses_nan():
    x = np.sin(np.arange(100.0))
    x[17] = np.nan
    with pytest.raises(GaitDataError, match="non-finite .* sample 17"):
        _kantz(x)


def test_stretching_refuses_a_constant_series():
    with pytest.raises(GaitDataError, match="constant"):
        _kantz(np.full(100, 2.5))


def test_stretching_refuses_a_negative_theiler_window():
    with pytest.raises(GaitDataError, match="theiler_window must be >= 0"):
        _kantz(np.sin(np.arange(100.0)), theiler_window=-1)


def test_stretching_refuses_a_theiler_window_that_excludes_every_pair():
    with pytest.raises(GaitDataError, match="theiler_window=93 excludes every pair"):
        _kantz(np.sin(np.arange(100.0)), theiler_window=93)


def test_stretching_refuses_radii_that_do_not_increase():
    with pytest.raises(GaitDataError, match="radii must increase"):
        _kantz(np.sin(np.arange(100.0)), radii=[0.2, 0.1])


def test_stretching_wants_integer_dimensions():
    with pytest.raises(TypeError, match="dim_max must be an integer"):
        _kantz(np.sin(np.arange(100.0)), dim_max=2.0)


# --- toe-off exponent, two-trajectory design -------------------------------------------------

SD = (0.12, 1.9)  # rad, rad/s: standard deviations of the continuous signals


def _two_halves(lam, *, n_half=15, d0=0.5, noise=0.0, rng=None):
    """Toe-off points whose scaled separation is d0 * exp(lam * k), plus optional noise (scaled units)."""
    k = np.arange(n_half)
    a = np.column_stack([0.2 + 0.01 * np.sin(k), -3.0 + 0.05 * np.cos(k)])  # any first-half path
    theta = 0.7 * k  # the direction of the separation turns; only its length matters
    offset = d0 * np.exp(lam * k)[:, None] * np.column_stack([np.cos(theta), np.sin(theta)])
    b = a + offset * SD
    if noise:
        b = b + rng.normal(0.0, noise, size=b.shape) * SD
    return np.vstack([a, b])


def test_toe_off_exponent_is_exact_for_an_exact_contraction():
    result = lyapunov_kantz_toe_off(_two_halves(-0.1059), axis_sd=SD)
    np.testing.assert_allclose(result.exponent_per_cycle, -0.1059, rtol=0, atol=1e-12)  # rounding only


def test_toe_off_fit_reports_intercept_multiplier_and_separations():
    result = lyapunov_kantz_toe_off(_two_halves(-0.1059), axis_sd=SD)
    np.testing.assert_allclose(
        [result.intercept, result.multiplier_per_cycle, result.r_squared], [math.log(0.5), math.exp(-0.1059), 1.0],
        rtol=0, atol=1e-12)  # exact line, rounding only
    np.testing.assert_allclose(result.separations, 0.5 * np.exp(-0.1059 * np.arange(15)), rtol=1e-12)
    assert (result.n_pairs, result.fit_window, result.scaled) == (15, (0, 14), True)


def test_toe_off_fit_of_a_constant_separation_is_exact_and_flat():
    points = np.vstack([np.zeros((10, 2)), np.tile([1.0, 0.0], (10, 1))])  # d_k = 1, ln d_k = 0 exactly
    result = lyapunov_kantz_toe_off(points, raw_units=True)
    assert (result.exponent_per_cycle, result.standard_error, result.intercept, result.r_squared) == (0, 0, 0, 1)


def test_toe_off_confidence_interval_covers_the_true_exponent_with_noise():
    result = lyapunov_kantz_toe_off(_two_halves(-0.0428, noise=0.01, rng=np.random.default_rng(3)), axis_sd=SD)
    low, high = result.ci95_per_cycle
    assert low < -0.0428 < high
    assert result.standard_error > 0
    np.testing.assert_allclose(high - low, 2 * 2.160369 * result.standard_error, rtol=1e-6)  # t(0.975, 13)


def test_toe_off_fit_window_uses_only_those_pairs():
    points = _two_halves(-0.2)
    points[14] = points[29] + np.array([0.3, 0.0])  # spoil pair 14 only; outside the window
    result = lyapunov_kantz_toe_off(points, axis_sd=SD, fit_window=(2, 11))
    np.testing.assert_allclose(result.exponent_per_cycle, -0.2, atol=1e-12)  # rounding only
    assert (result.n_pairs, result.fit_window, len(result.separations)) == (10, (2, 11), 15)


def test_toe_off_scaling_by_sd_makes_the_result_independent_of_axis_units():
    points = _two_halves(-0.1, noise=0.02, rng=np.random.default_rng(1))
    in_rad = lyapunov_kantz_toe_off(points, axis_sd=SD)
    in_deg = lyapunov_kantz_toe_off(np.rad2deg(points) * [1.0, 10.0], axis_sd=np.rad2deg(SD) * [1.0, 10.0])
    np.testing.assert_allclose(in_deg.exponent_per_cycle, in_rad.exponent_per_cycle, rtol=1e-12)  # rounding


def test_toe_off_raw_units_weigh_the_axes_as_given():
    points = _two_halves(-0.1, noise=0.02, rng=np.random.default_rng(1))
    raw = lyapunov_kantz_toe_off(points, raw_units=True)
    expected = np.linalg.norm(points[:15] - points[15:], axis=1)
    np.testing.assert_allclose(raw.separations, expected, rtol=1e-15)  # same formula
    assert raw.scaled is False


def test_toe_off_odd_count_drops_the_last_point_with_a_warning():
    points = np.vstack([_two_halves(-0.1), [[9.0, 9.0]]])
    with pytest.warns(GaitDataWarning, match=r"odd count \(31\); dropped the last point \(cycle 30"):
        result = lyapunov_kantz_toe_off(points, axis_sd=SD)
    np.testing.assert_allclose(result.exponent_per_cycle, -0.1, atol=1e-12)  # the extra point is unused


def test_toe_off_refuses_fewer_than_five_pairs():
    with pytest.raises(GaitDataError, match="give 4 pair.*need at least 5"):
        lyapunov_kantz_toe_off(_two_halves(-0.1, n_half=4), axis_sd=SD)


def test_toe_off_refuses_a_fit_window_of_fewer_than_five_pairs():
    with pytest.raises(GaitDataError, match="fit window 3:6 holds 4 pair"):
        lyapunov_kantz_toe_off(_two_halves(-0.1), axis_sd=SD, fit_window=(3, 6))


def test_toe_off_refuses_nan():
    points = _two_halves(-0.1)
    points[7, 1] = np.nan
    with pytest.raises(GaitDataError, match="point 7 .* NaN"):
        lyapunov_kantz_toe_off(points, axis_sd=SD)


def test_toe_off_refuses_a_zero_separation():
    points = _two_halves(-0.1)
    points[15 + 4] = points[4]
    with pytest.raises(GaitDataError, match="pair 4 has zero separation"):
        lyapunov_kantz_toe_off(points, axis_sd=SD)


def test_toe_off_refuses_a_zero_standard_deviation():
    with pytest.raises(GaitDataError, match="axis_sd must be two positive"):
        lyapunov_kantz_toe_off(_two_halves(-0.1), axis_sd=(0.1, 0.0))


def test_toe_off_needs_an_explicit_choice_of_scaling():
    with pytest.raises(TypeError, match="exactly one of axis_sd"):
        lyapunov_kantz_toe_off(_two_halves(-0.1))


# --- nolds cross-check ---------------------------------------------------------------------------

@needs_reference
def test_nolds_lyap_r_returns_the_value_the_henon_reference_records():
    params = json.loads((KANTZ_REFERENCE / "henon" / "params.json").read_text())
    x = np.loadtxt(KANTZ_REFERENCE / "henon" / "input.dat")
    value = nolds_lyap_r(x, emb_dim=2, lag=1, min_tsep=0, trajectory_len=21)
    # README/params.json round to 4 decimals; 0.3428, not the 0.414 of the linear range
    np.testing.assert_allclose(value, params["nolds"]["returned_default_fit"], atol=5e-5)


def test_importing_nonlinear_does_not_import_nolds():
    code = "import sys, gaitstats.nonlinear; print('nolds' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_nolds_cross_check_decimates_to_about_50_hz_and_excludes_one_stride():
    from gaitstats.nonlinear import nolds_cross_check_settings

    s = nolds_cross_check_settings(sampling_rate_hz=200.0, stride_s=1.1)
    assert (s["step"], s["sampling_rate_hz"]) == (4, 50.0)
    assert (s["lag_samples"], s["min_tsep_samples"]) == (2, 55)       # 0.04 s and 1.1 s at 50 Hz
    assert nolds_cross_check_settings(sampling_rate_hz=40.0, stride_s=1.0)["step"] == 1   # never upsampled
