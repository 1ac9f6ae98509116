"""`gaitstats kantz` and `gaitstats toe-off-lyapunov`: smoke tests through gaitstats.cli.main."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.cli import main

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared"
LC_CASE = SHARED / "reference" / "kantz" / "lc_relax_section"

needs_reference = pytest.mark.skipif(
    not LC_CASE.is_dir(),
    reason=f"TISEAN lyap_k reference outputs not found at {LC_CASE} (the shared folder beside the project)",
)

# lyap_k input.dat -m2 -M2 -d1 -s30 -t0 (README.md of the case)
LC_ARGS = ["--dim-min", "2", "--dim-max", "2", "--delay", "1", "--steps", "30", "--theiler", "0"]


@needs_reference
def test_kantz_text_output_is_that_of_lyap_k(capsys):
    assert main(["kantz", str(LC_CASE / "input.dat"), *LC_ARGS]) == 0
    assert capsys.readouterr().out == (LC_CASE / "lyap_k.out").read_text()


@needs_reference
def test_kantz_csv_has_one_row_per_lyap_k_row(capsys):
    assert main(["kantz", str(LC_CASE / "input.dat"), *LC_ARGS, "--csv"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "epsilon,dim,dn,S,count"
    rows = [line.split(",") for line in lines[1:]]
    tisean = pd.read_csv(LC_CASE / "lyap_k.csv")
    assert [int(r[4]) for r in rows] == tisean["count"].tolist()


@needs_reference
def test_kantz_fit_adds_the_slope_of_each_block(capsys):
    assert main(["kantz", str(LC_CASE / "input.dat"), *LC_ARGS, "--csv", "--fit", "0:30"]) == 0
    out = capsys.readouterr().out
    slopes = out.split("\n\n")[1].splitlines()
    assert slopes[0] == "epsilon,dim,dn_first,dn_last,slope_per_sample,count"
    values = [float(line.split(",")[4]) for line in slopes[1:]]
    # the case is an exact exp(-0.1) contraction per cycle, 1e-10 noise on radius 0.5
    np.testing.assert_allclose(values, -0.1, atol=1e-6)
    assert len(values) == 5


def test_kantz_names_file_and_line_of_a_non_number(tmp_path, capsys):
    series = tmp_path / "series.dat"
    series.write_text("0.1\n0.2\n# a comment\nabc\n")
    assert main(["kantz", str(series)]) == 1
    assert capsys.readouterr().err.strip() == (
        f"error: {series}: line 4, column 1: expected a number, found 'abc'.")


def test_kantz_reports_a_constant_series(tmp_path, capsys):
    series = tmp_path / "flat.dat"
    series.write_text("1.0\n" * 200)
    assert main(["kantz", str(series), "--steps", "5"]) == 1
    assert "constant" in capsys.readouterr().err


def _points_csv(path: Path, lam: float, *, n_half=15, sd_deg=(6.0, 110.0)) -> Path:
    """Toe-off CSV (deg, deg/s) whose separation scaled by sd_deg is 0.4 * exp(lam * k)."""
    k = np.arange(n_half)
    a = np.column_stack([12.0 + np.sin(k), -150.0 + 5.0 * np.cos(k)])
    offset = 0.4 * np.exp(lam * k)[:, None] * np.column_stack([np.cos(0.5 * k), np.sin(0.5 * k)])
    points = np.vstack([a, a + offset * sd_deg])
    lines = ["toe_off_index,angle_deg,velocity_deg_per_s"]
    lines += [f"{100 * (c + 1)},{float(angle)!r},{float(velocity)!r}" for c, (angle, velocity) in enumerate(points)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_toe_off_lyapunov_json_recovers_the_exponent(tmp_path, capsys):
    points = _points_csv(tmp_path / "toe_off.csv", -0.1059)
    assert main(["toe-off-lyapunov", str(points), "--scale", "6", "110", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(result["exponent_per_cycle"], -0.1059, atol=1e-12)  # exact data, rounding only
    np.testing.assert_allclose(result["multiplier_per_cycle"], math.exp(-0.1059), atol=1e-12)
    assert (result["n_pairs"], len(result["separations"]), result["fit_window"]) == (15, 15, [0, 14])


def test_toe_off_lyapunov_raw_and_window_options(tmp_path, capsys):
    points = _points_csv(tmp_path / "toe_off.csv", -0.1, sd_deg=(1.0, 1.0))  # raw = scaled here
    assert main(["toe-off-lyapunov", str(points), "--raw", "--fit-window", "3:12", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(result["exponent_per_cycle"], -0.1, atol=1e-12)  # rounding only
    assert (result["scaled"], result["n_pairs"], result["fit_window"]) == (False, 10, [3, 12])


def test_toe_off_lyapunov_prints_a_summary_without_json(tmp_path, capsys):
    points = _points_csv(tmp_path / "toe_off.csv", -0.0428)
    assert main(["toe-off-lyapunov", str(points), "--scale", "6", "110"]) == 0
    assert "lambda = -0.0428 per gait cycle" in capsys.readouterr().out


def test_toe_off_lyapunov_exits_1_with_the_reason_for_too_few_cycles(tmp_path, capsys):
    points = _points_csv(tmp_path / "short.csv", -0.1, n_half=4)
    assert main(["toe-off-lyapunov", str(points), "--scale", "6", "110"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "need at least 5" in err[0]


def test_toe_off_lyapunov_names_the_file_for_a_missing_column(tmp_path, capsys):
    points = tmp_path / "bad.csv"
    points.write_text("toe_off_index,angle_deg\n1,2.0\n")
    assert main(["toe-off-lyapunov", str(points), "--raw"]) == 1
    assert f"{points}: missing column(s) ['velocity_deg_per_s']" in capsys.readouterr().err


def test_toe_off_lyapunov_names_the_line_of_a_nan(tmp_path, capsys):
    points = _points_csv(tmp_path / "toe_off.csv", -0.1)
    lines = points.read_text().splitlines()
    lines[3] = "400,nan,-150.0"
    points.write_text("\n".join(lines) + "\n")
    assert main(["toe-off-lyapunov", str(points), "--raw"]) == 1
    assert f"{points}: line 4: NaN or inf" in capsys.readouterr().err


def test_toe_off_lyapunov_needs_scale_or_raw(tmp_path, capsys):
    points = _points_csv(tmp_path / "toe_off.csv", -0.1)
    with pytest.raises(SystemExit) as stop:
        main(["toe-off-lyapunov", str(points)])
    assert stop.value.code == 2
    assert "one of the arguments --scale --raw is required" in capsys.readouterr().err


@needs_reference
def test_kantz_fit_in_text_mode_appends_one_slope_line_per_block(capsys):
    assert main(["kantz", str(LC_CASE / "input.dat"), *LC_ARGS, "--fit", "0:30"]) == 0
    lines = capsys.readouterr().out.splitlines()
    slopes = [line for line in lines if line.startswith("#slope ")]
    assert len(slopes) == 5 and lines[-5:] == slopes
    values = [float(line.rsplit("slope= ", 1)[1]) for line in slopes]
    np.testing.assert_allclose(values, -0.1, atol=1e-6)  # exp(-0.1) contraction under 1e-10 noise
