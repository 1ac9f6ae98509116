"""gaitstats.findings: each check type on hand-made tables (holds, fails, table absent), and the bundled list."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats import findings as F
from gaitstats.errors import GaitDataError

ROOT = Path(__file__).resolve().parents[1]
THESIS = ROOT.parent / "shared" / "thesis" / "dissertation.txt"


def _metrics(power_cont=1.2, power_disc=1.6):
    """A continuous-vs-discrete metric table: the thesis's direction (continuous lower) by default."""
    return pd.DataFrame({
        "trial": ["disc_01", "cont_01"], "controller": ["discrete", "continuous"], "speed_m_s": [0.67, 0.67],
        "metric": ["peak_ankle_power_W_per_kg"] * 2, "mean": [power_disc, power_cont], "sd": [0.5, 0.2],
        "n_cycles": [30, 30]})


def _sel(controller, field="mean"):
    return {"table": "metrics", "study": "continuous_vs_discrete", "metric": "peak_ankle_power_W_per_kg",
            "field": field, "where": {"controller": controller}, "label": controller}


POWER_LOWER = {"type": "compare", "relation": "less", "a": _sel("continuous"), "b": _sel("discrete")}


def _curves(amplitudes):
    """Curves of one signal per set: amplitude x sin over 0-100 %, so the peak is at 25 %."""
    pct = np.arange(101)
    rows = []
    for label, amp in amplitudes.items():
        for p in pct:
            rows.append({"trial": f"set_{label}", "set": label, "signal": "ankle_angle_deg", "cycle_pct": p,
                         "mean": amp * np.sin(2 * np.pi * p / 100), "sd": 0.1, "n_cycles": 20})
    return pd.DataFrame(rows)


def _posthoc(p, estimate):
    return pd.DataFrame({"condition_a": ["SA"], "condition_b": ["PSC"], "estimate": [estimate], "p": [p],
                         "status": ["computed"]})


# --- compare -------------------------------------------------------------------------------------

def test_compare_holds_when_the_direction_is_the_thesis_one():
    result = F.evaluate_check(POWER_LOWER, {"metrics/continuous_vs_discrete": _metrics()})
    assert result["holds"] is True
    assert result["thesis"] == "continuous < discrete"
    assert result["run"] == "continuous: 1.2; discrete: 1.6"


def test_compare_fails_when_the_direction_is_reversed():
    tables = {"metrics/continuous_vs_discrete": _metrics(power_cont=2.44, power_disc=1.68)}
    result = F.evaluate_check(POWER_LOWER, tables)
    assert result["holds"] is False
    assert "2.44" in result["run"] and "1.68" in result["run"]


def test_a_missing_table_gives_none_and_names_the_file():
    result = F.evaluate_check(POWER_LOWER, {})
    assert result["holds"] is None
    assert result["note"] == "results/metrics/continuous_vs_discrete.csv is not in this run"


def test_missing_rows_give_none_not_false():
    table = _metrics().query("controller == 'discrete'")
    result = F.evaluate_check(POWER_LOWER, {"metrics/continuous_vs_discrete": table})
    assert result["holds"] is None and "controller=continuous" in result["note"]


def test_compare_of_sds_reads_the_sd_column():
    check = {"type": "compare", "relation": "greater", "a": _sel("discrete", "sd"), "b": _sel("continuous", "sd")}
    assert F.evaluate_check(check, {"metrics/continuous_vs_discrete": _metrics()})["holds"] is True


def test_paired_compare_matches_groups():
    brace = pd.DataFrame({"subject": ["S1", "S1", "S2", "S2"], "brace": ["Control", "SA"] * 2,
                          "peak_top_N": [10.0, 20.0, 30.0, 25.0]})
    check = {"type": "compare", "relation": "less", "paired": True,
             "a": {"table": "metrics", "study": "brace", "field": "peak_top_N", "per": "subject",
                   "where": {"brace": "Control"}},
             "b": {"table": "metrics", "study": "brace", "field": "peak_top_N", "per": "subject",
                   "where": {"brace": "SA"}}}
    assert F.evaluate_check(check, {"metrics/brace": brace})["holds"] is False   # S2: 30 > 25
    brace.loc[2, "peak_top_N"] = 24.0
    assert F.evaluate_check(check, {"metrics/brace": brace})["holds"] is True


# --- curves ---------------------------------------------------------------------------------------

def test_curve_reducers_on_a_sine():
    pct = np.arange(101.0)
    values = np.sin(2 * np.pi * pct / 100)
    assert F._reduce_curve(pct, values, "argmax", 0.0) == 25.0
    assert F._reduce_curve(pct, values, "argmin", 0.0) == 75.0
    # -sin is negative over 0-50 % and rises through 0 at 50 %; +sin never rises through 0.5 after 25 %
    assert F._reduce_curve(pct, -values, "first_up_crossing", 0.0) == pytest.approx(50.0, abs=1e-9)
    assert np.isnan(F._reduce_curve(pct[30:], values[30:], "first_up_crossing", 0.5))
    assert F._reduce_curve(pct[:26], values[:26], "max_drop", 0.0) == 0.0      # rising all the way
    assert F._reduce_curve(pct, values, "max_drop", 0.0) == pytest.approx(2.0)  # from +1 down to -1
    # the largest 1-% step of a sine of amplitude 1 is near its zero crossings: 2 pi / 100 per %
    assert F._reduce_curve(pct, values, "max_abs_step", 0.0) == pytest.approx(2 * np.pi / 100, rel=1e-3)


def test_threshold_on_a_curve_window_holds_and_fails():
    tables = {"curves/reference_angle_sets": _curves({"A": 5.0, "D": -3.0})}
    check = {"type": "threshold", "max": 0,
             "value": {"table": "curves", "study": "reference_angle_sets", "signal": "ankle_angle_deg",
                       "window_pct": [63, 100], "reduce": "max", "where": {"set": "D"}, "label": "set D"}}
    # D = -3 sin: positive over 50-100 % (largest +3 at 75 %): dorsiflexion in swing, the check fails
    result = F.evaluate_check(check, tables)
    assert result["holds"] is False and result["run"] == "set D: 3"
    check["value"]["where"] = {"set": "A"}                  # A = 5 sin: negative in swing
    assert F.evaluate_check(check, tables)["holds"] is True


def test_per_group_values_compare_every_member():
    tables = {"curves/reference_angle_sets": _curves({"A": 5.0, "B": 4.0, "C": 6.0})}
    sel = {"table": "curves", "study": "reference_angle_sets", "signal": "ankle_angle_deg", "reduce": "max"}
    check = {"type": "compare", "relation": "greater", "a": {**sel, "where": {"set": "A"}},
             "b": {**sel, "where": {"set": ["B", "C"]}, "per": "set"}}
    assert F.evaluate_check(check, tables)["holds"] is False      # C peaks higher than A
    check["b"]["where"] = {"set": ["B"]}
    assert F.evaluate_check(check, tables)["holds"] is True


def test_per_groups_follow_the_table_and_leave_out_rows_without_a_group():
    brace = pd.DataFrame({"subject": ["S2", None, "S1", "S2"], "brace": "SA", "peak_top_N": [10.0, 99.0, 30.0, 20.0]})
    check = {"type": "threshold", "min": 0,
             "value": {"table": "metrics", "study": "brace", "field": "peak_top_N", "per": "subject",
                       "aggregate": "mean", "where": {"brace": "SA"}}}
    assert F.evaluate_check(check, {"metrics/brace": brace})["run"] == "brace=SA: S2 15, S1 30"


def _cycles():
    """Two trials of one study, the first with an outlier cycle; velocity = cycle number."""
    return pd.DataFrame({"study": "continuous_vs_discrete", "subject": "AMP01",
                         "trial": ["t1"] * 4 + ["t2"] * 3, "cycle": [1, 2, 3, 4, 1, 2, 3],
                         "outlier": [False, True, False, False, False, False, False],
                         "peak_velocity": [1.0, 100.0, 3.0, 4.0, 10.0, 20.0, 30.0]})


def test_first_cycles_skip_outliers_and_count_per_trial():
    sel = {"table": "cycles", "study": "continuous_vs_discrete", "field": "peak_velocity", "first_cycles": 2,
           "aggregate": "sd", "label": "first two"}
    check = {"type": "threshold", "value": sel, "min": 0}
    result = F.evaluate_check(check, {"cycles": _cycles()})
    # t1: cycles 1 and 3 (2 is an outlier), t2: cycles 1 and 2 -> 1, 3, 10, 20
    assert result["run"] == f"first two: {np.std([1.0, 3.0, 10.0, 20.0], ddof=1):.4g}"
    sel["aggregate"] = "count"
    assert F.evaluate_check(check, {"cycles": _cycles()})["run"] == "first two: 4"


def test_numbers_in_an_object_column_are_read_as_numbers():
    """Concatenating an empty cycle table makes every column object: its numbers still count."""
    header = pd.DataFrame(columns=["study", "subject", "trial", "outlier", "peak_velocity"])
    cycles = pd.concat([header, _cycles()], ignore_index=True)
    assert cycles["peak_velocity"].dtype == object
    sel = {"table": "cycles", "study": "continuous_vs_discrete", "field": "peak_velocity", "first_cycles": 2,
           "aggregate": "sd", "label": "first two"}
    result = F.evaluate_check({"type": "threshold", "value": sel, "min": 0}, {"cycles": cycles})
    assert result["run"] == f"first two: {np.std([1.0, 3.0, 10.0, 20.0], ddof=1):.4g}"


def test_two_sides_of_one_trial_are_two_curves_and_the_check_is_not_measured_on_both():
    both = pd.concat([_curves({"A": 5.0}).assign(side="left"), _curves({"A": 4.0}).assign(side="right")])
    sel = {"table": "curves", "study": "reference_angle_sets", "signal": "ankle_angle_deg", "reduce": "max",
           "per": "set"}
    result = F.evaluate_check({"type": "threshold", "max": 9, "value": sel}, {"curves/reference_angle_sets": both})
    assert result["holds"] is None and "several curves (trials or sides) for set=A" in result["note"]
    sel["where"] = {"side": "right"}
    result = F.evaluate_check({"type": "threshold", "max": 9, "value": sel}, {"curves/reference_angle_sets": both})
    assert result["run"] == "side=right: A 4"
    # without a side column the two curves share every cycle_pct: not measured, rather than merged
    result = F.evaluate_check({"type": "threshold", "max": 9, "value": {**sel, "where": {}}},
                              {"curves/reference_angle_sets": both.drop(columns="side")})
    assert result["holds"] is None and "several points at one cycle_pct" in result["note"]


def test_nullable_columns_are_numbers_with_their_missing_values_left_out():
    brace = pd.DataFrame({"subject": ["S1", "S1", "S2"], "brace": ["SA", "SA", "SA"],
                          "peak_top_N": pd.array([10, pd.NA, 30], dtype="Int64")})
    check = {"type": "threshold", "min": 0,
             "value": {"table": "metrics", "study": "brace", "field": "peak_top_N", "per": "subject",
                       "aggregate": "mean", "where": {"brace": "SA"}}}
    assert F.evaluate_check(check, {"metrics/brace": brace})["run"] == "brace=SA: S1 10, S2 30"


def test_a_missing_curve_field_is_absent_and_a_text_field_is_refused():
    tables = {"curves/reference_angle_sets": _curves({"A": 5.0}).assign(note="x")}
    sel = {"table": "curves", "study": "reference_angle_sets", "signal": "ankle_angle_deg", "reduce": "max"}
    result = F.evaluate_check({"type": "threshold", "max": 9, "value": {**sel, "field": "peak"}}, tables)
    assert result["holds"] is None and result["note"] == "results/curves/reference_angle_sets.csv has no column 'peak'"
    with pytest.raises(GaitDataError, match="column 'note' holds 'x' where a check needs numbers"):
        F.evaluate_check({"type": "threshold", "max": 9, "value": {**sel, "field": "note"}}, tables)


# --- monotonic, levels ---------------------------------------------------------------------------

def _slopes(values):
    return pd.DataFrame({"trial": [f"s{v}" for v in values], "slope_deg": list(values), "metric": "p",
                         "mean": list(values.values()), "speed_m_s": 0.54})


def test_monotonic_holds_fails_and_misses_a_level():
    check = {"type": "monotonic", "order": [-5, 0, 5],
             "value": {"table": "metrics", "study": "slopes", "metric": "p", "per": "slope_deg"}}
    assert F.evaluate_check(check, {"metrics/slopes": _slopes({-5: 1.0, 0: 1.5, 5: 2.0})})["holds"] is True
    assert F.evaluate_check(check, {"metrics/slopes": _slopes({-5: 1.0, 0: 2.5, 5: 2.0})})["holds"] is False
    result = F.evaluate_check(check, {"metrics/slopes": _slopes({-5: 1.0, 5: 2.0})})
    assert result["holds"] is None and "[0.0]" in result["note"]


def test_levels_compares_the_set_of_values():
    check = {"type": "levels", "expected": [-5, 0, 5],
             "value": {"table": "metrics", "study": "slopes", "metric": "p", "field": "slope_deg"}}
    assert F.evaluate_check(check, {"metrics/slopes": _slopes({-5: 1.0, 0: 1.5, 5: 2.0})})["holds"] is True
    assert F.evaluate_check(check, {"metrics/slopes": _slopes({-10: 1.0, 0: 1.5, 5: 2.0})})["holds"] is False


# --- p-values --------------------------------------------------------------------------------------

@pytest.mark.parametrize("p, cls", [(0.0043, "**"), (0.005, "*"), (0.022, "*"), (0.05, "n.s."), (0.3, "n.s.")])
def test_significance_class_follows_figure_5_8(p, cls):
    assert F.significance_class(p) == cls


def test_p_value_needs_the_class_and_a_factor_of_three():
    check = {"type": "p_value", "source": "posthoc", "study": "brace", "metric": "migration_norm",
             "contrast": ["SA", "PSC"], "p": 0.022, "direction": "greater"}
    key = "posthoc/brace/migration_norm"
    assert F.evaluate_check(check, {key: _posthoc(0.03, 0.5)})["holds"] is True
    assert F.evaluate_check(check, {key: _posthoc(0.0074, 0.5)})["holds"] is True        # 1/2.97 of 0.022
    low = F.evaluate_check(check, {key: _posthoc(0.006, 0.5)})                            # *, but 1/3.7
    assert low["holds"] is False and "allowed 1/3-3" in low["run"]
    other_class = F.evaluate_check(check, {key: _posthoc(0.0045, 0.5)})                   # **, 1/4.9
    assert other_class["holds"] is False and "class ** instead of *" in other_class["run"]
    reversed_ = F.evaluate_check(check, {key: _posthoc(0.02, -0.5)})
    assert reversed_["holds"] is False and "direction reversed" in reversed_["run"]


def test_posthoc_contrast_found_in_either_order_flips_the_sign():
    check = {"type": "p_value", "source": "posthoc", "study": "brace", "metric": "m", "contrast": ["PSC", "SA"],
             "class": "n.s.", "direction": "less"}
    # the table holds SA - PSC = +0.5, i.e. PSC - SA = -0.5: PSC is lower, as claimed
    assert F.evaluate_check(check, {"posthoc/brace/m": _posthoc(0.4, 0.5)})["holds"] is True


def test_shapiro_checks_the_class_only():
    table = pd.DataFrame({"label": ["SA"], "p": [0.9], "w": [0.97]})
    check = {"type": "p_value", "source": "shapiro", "study": "brace", "metric": "m", "label": "SA", "p": 0.135}
    assert F.evaluate_check(check, {"shapiro/brace/m": table})["holds"] is True     # 6.7x, still normal
    table["p"] = 0.007
    assert F.evaluate_check(check, {"shapiro/brace/m": table})["holds"] is False


def test_a_p_value_not_computed_gives_none():
    table = pd.DataFrame({"p": [np.nan], "status": ["not computed: 2 subjects"]})
    check = {"type": "p_value", "source": "anova", "study": "brace", "metric": "m", "p": 0.0043}
    result = F.evaluate_check(check, {"anova/brace/m": table})
    assert result["holds"] is None and "not computed" in result["note"]


# --- Lyapunov, combinations ---------------------------------------------------------------------

def test_lyapunov_holds_inside_the_ci_only():
    table = pd.DataFrame({"controller": ["discrete"], "exponent_per_cycle": [-0.041], "ci95_low": [-0.043],
                          "ci95_high": [-0.039]})
    check = {"type": "lyapunov_ci", "study": "cvd", "where": {"controller": "discrete"}, "value": -0.0428}
    assert F.evaluate_check(check, {"lyapunov/cvd": table})["holds"] is True
    check["value"] = -0.1059
    assert F.evaluate_check(check, {"lyapunov/cvd": table})["holds"] is False


def test_all_and_same_as_combine_false_before_none():
    tables = {"metrics/continuous_vs_discrete": _metrics(power_cont=2.0)}
    failing = {"type": "all", "checks": [POWER_LOWER, {**POWER_LOWER, "a": {**_sel("continuous"), "study": "x"}}]}
    assert F.evaluate_check(failing, tables)["holds"] is False
    findings = [{"id": "a", "figure": "3.8", "section": "3.3.4", "line": 500, "claim": "c", "quantity": "q",
                 "check": {"type": "same_as", "ids": ["b"]}},
                {"id": "b", "figure": "3.8", "section": "3.3.4", "line": 500, "claim": "c", "quantity": "q",
                 "check": POWER_LOWER},
                {"id": "n", "figure": "3.8", "section": "3.3.4", "line": 502, "claim": "c", "quantity": "q",
                 "measurable": False, "reason": "trust is not recorded"}]
    table = F.evaluate_findings(findings, {"metrics/continuous_vs_discrete": _metrics()})
    assert list(table["id"]) == ["a", "b", "n"]
    assert list(table["holds"]) == [True, True, None]
    assert table.loc[2, "note"] == "not measurable: trust is not recorded"


# --- files ----------------------------------------------------------------------------------------

def test_table_keys_of_the_results_layout():
    assert F.table_key("results/curves/slopes.csv") == "curves/slopes"
    assert F.table_key("results/stats/brace/migration_norm.csv") == "anova/brace/migration_norm"
    assert F.table_key("results/stats/brace/migration_norm.shapiro.csv") == "shapiro/brace/migration_norm"
    assert F.table_key("results/stats/brace/migration_norm.json") is None
    assert F.table_key("results/cycles/AMP01/cont_01.table.csv") == "cycles"
    assert F.table_key("results/cycles/AMP01/cont_01.csv.gz") is None
    assert F.table_key("results/lyapunov/AMP01/cont_01.json") is None


def test_read_tables_concatenates_the_cycle_tables(tmp_path):
    for trial in ("a", "b"):
        folder = tmp_path / "results" / "cycles" / "S1"
        folder.mkdir(parents=True, exist_ok=True)
        pd.DataFrame({"study": ["s"], "trial": [trial], "cycle": [0]}).to_csv(folder / f"{trial}.table.csv",
                                                                              index=False)
    paths = sorted(str(p) for p in (tmp_path / "results").rglob("*.csv"))
    assert F.input_tables(paths + ["results/figures/x.csv"]) == paths
    assert list(F.read_tables(paths)["cycles"]["trial"]) == ["a", "b"]


def test_a_findings_file_that_is_not_yaml_is_refused_naming_file_line_and_column(tmp_path):
    path = tmp_path / "f.yaml"
    path.write_text("findings:\n- {id: x, claim: [unclosed\n")
    with pytest.raises(GaitDataError, match=r"f\.yaml: line 3, column 1: not valid YAML"):
        F.load_findings(path)


def test_a_malformed_list_is_refused_naming_the_entry(tmp_path):
    path = tmp_path / "f.yaml"
    path.write_text("findings:\n- {id: x, figure: '3.3', section: '3.2', line: 1, claim: c, quantity: q}\n")
    with pytest.raises(GaitDataError, match=r"f.yaml: finding 1 \(x\): a measurable finding needs a 'check'"):
        F.load_findings(path)
    path.write_text("findings:\n- {id: x, figure: '3.3', section: '3.2', line: 1, claim: c, quantity: q,"
                    " check: {type: same_as, ids: [y]}}\n")
    with pytest.raises(GaitDataError, match="unknown id 'y'"):
        F.load_findings(path)


# --- the bundled list -----------------------------------------------------------------------------

def test_the_bundled_list_loads_and_covers_every_figure():
    findings = F.load_findings()
    assert {str(f["figure"]) for f in findings} == {"3.3", "3.7", "3.8", "3.9", "4.5", "4.6", "4.7", "4.8", "5.8"}
    assert len(findings) > 100
    assert F.evaluate_findings(findings, {})["holds"].isna().all()     # no tables: no verdicts, no errors


def test_every_p_value_of_chapter_5_is_in_the_list():
    """§5.5 reports 9 Shapiro-Wilk, 3 ANOVA and 6 LSD p-values: each is checked."""
    checks = [f["check"] for f in F.load_findings() if f.get("check", {}).get("type") == "p_value"]
    published = sorted(c["p"] for c in checks if "p" in c)
    assert published == sorted([0.325, 0.109, 0.176, 0.055, 0.205, 0.262, 0.135, 0.188, 0.331,
                                0.0043, 0.007, 0.0029, 0.022, 0.007, 0.004, 0.016, 0.005])


@pytest.mark.skipif(not THESIS.is_file(), reason="../shared/thesis/dissertation.txt is absent")
def test_each_cited_line_names_its_figure_section_or_quantity():
    """The cited line exists; a finding quoting a number cites the line that prints it."""
    lines = THESIS.read_text(encoding="utf-8").splitlines()
    for f in F.load_findings():
        assert 1 <= f["line"] <= len(lines), f["id"]
        text = lines[f["line"] - 1]
        assert text.strip(), f"{f['id']}: line {f['line']} is empty"
        check = f.get("check", {})
        number = check.get("p", check.get("value") if check.get("type") == "lyapunov_ci" else None)
        if isinstance(number, float):
            assert f"{number}".lstrip("-") in text, f"{f['id']}: {number} not on line {f['line']}"


def test_docs_list_is_generated_from_the_yaml():
    expected = F.findings_markdown(F.load_findings())
    assert (ROOT / "docs" / "thesis-findings.md").read_text(encoding="utf-8") == expected, (
        "docs/thesis-findings.md is stale: regenerate it as its header says")


# --- the workflow ---------------------------------------------------------------------------------

DEMO = ROOT / "raw"


@pytest.fixture(scope="module")
def demo_findings(tmp_path_factory):
    """The whole workflow on a copy of the demo raw/ with the project's own config; its findings table."""
    import shutil

    from conftest import copy_workflow, run_snakemake

    if not (DEMO / "AMP01" / "subject.yaml").is_file():
        pytest.skip("raw/ holds no demo data (regenerate with gaitstats simulate --preset demo)")
    work = copy_workflow(tmp_path_factory.mktemp("demo_run"), DEMO)
    shutil.copy2(ROOT / "config" / "config.yaml", work / "config" / "config.yaml")   # the thesis's 30 cycles
    run_snakemake(work, "--cores", "2")
    return pd.read_csv(work / "results" / "report" / "thesis-findings.csv", keep_default_na=False)


def _failing(table: pd.DataFrame) -> list[str]:
    return [f"{r.id}: thesis {r.thesis} | this run {r.this_run}" for r in table.itertuples() if r.holds == "False"]


@pytest.mark.slow
def test_demo_run_gives_every_measurable_finding_a_verdict(demo_findings):
    findings = F.load_findings()
    assert list(demo_findings["id"]) == [f["id"] for f in findings]
    measurable = {f["id"] for f in findings if f.get("measurable", True)}
    no_verdict = demo_findings[demo_findings["id"].isin(measurable) & (demo_findings["holds"] == "")]
    assert no_verdict.empty, no_verdict[["id", "note"]].to_string()
    held = (demo_findings["holds"] == "True").sum()
    print(f"\n{held} of {len(measurable)} measurable findings hold on the demo; failing:\n  "
          + "\n  ".join(_failing(demo_findings)))


@pytest.mark.slow
def test_demo_run_reproduces_every_measurable_finding(demo_findings):
    """The simulator is built to the thesis's findings (simulate.body effects, simulate.brace._DESIGN)."""
    failing = _failing(demo_findings)
    assert failing == [], "\n".join(failing)


@pytest.mark.slow
def test_tiny_run_reports_the_findings_and_gives_no_verdict_without_a_study(tiny_run, tmp_path):
    """The tiny set has no slopes or sets study: those findings say which table is missing; the report shows it."""
    from conftest import run_snakemake

    work, _ = tiny_run
    table = pd.read_csv(work / "results" / "report" / "thesis-findings.csv", keep_default_na=False)
    slopes = table[table["id"] == "f4_8.power_rises_able_bodied"].iloc[0]
    assert slopes["holds"] == "" and slopes["note"] == "results/metrics/slopes.csv is not in this run"
    assert (table[table["id"] == "f3_9.lyapunov_discrete"]["holds"] != "").all()   # its study is in the tiny set
    report = tmp_path / "report.html"
    run_snakemake(work, "--report", str(report))
    html = report.read_text(encoding="utf-8", errors="replace")
    assert "thesis-findings.csv" in html and "Thesis findings" in html
