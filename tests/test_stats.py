"""Tests for gaitstats.stats: every number of the R reference files, then bad and degenerate input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from scipy import stats as sps

from gaitstats import stats
from gaitstats.errors import GaitDataError, GaitDataWarning

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared"
REFERENCE = SHARED / "reference" / "stats"
DATASETS = ["a_clear_3cond", "c_four_with_control"]

R_RTOL = 1e-6  # tolerance rule of the reference files: |python - R| <= 1e-6 * max(1, |R|)
SHAPIRO_RTOL = 1e-7  # SciPy and R implement Royston's algorithm separately; they differ by ~3e-9


def assert_r(actual, expected, *, rtol=R_RTOL):
    """Assert the reference files' rule |actual - expected| <= rtol * max(1, |expected|)."""
    assert actual is not None
    assert_allclose(actual, expected, rtol=0, atol=rtol * max(1.0, abs(expected)))


@pytest.fixture(scope="module", params=DATASETS)
def reference(request):
    path = REFERENCE / f"{request.param}.json"
    if not path.is_file():
        pytest.skip(f"R reference {path} is absent (../shared is not checked out beside the project)")
    doc = json.loads(path.read_text())
    table = pd.DataFrame(doc["data_long"])
    report = stats.analyze_repeated_measures(table, subject="subject", within="condition", dv="value")
    return doc["reference"], table, report


def _contrast(contrasts, label, *, attribute="contrast"):
    """Return (row, sign) for ``label``; sign is -1 when the row is labelled the other way round."""
    a, b = label.split(" - ")
    for row in contrasts:
        if getattr(row, attribute) == label:
            return row, 1.0
        if getattr(row, attribute) == f"{b} - {a}":
            return row, -1.0
    raise AssertionError(f"no contrast {label!r} in {[getattr(r, attribute) for r in contrasts]}")


def _assert_lsd_matches(contrasts, expected_rows):
    assert len(contrasts) == len(expected_rows)
    for expected in expected_rows:
        row, sign = _contrast(contrasts, expected["contrast"])
        assert row.status == stats.COMPUTED
        assert row.df == expected["df"]
        assert_r(sign * row.estimate, expected["estimate"])
        assert_r(row.se, expected["SE"])
        assert_r(sign * row.t, expected["t"])
        assert_r(row.p, expected["p"])


def _long(wide, conditions=None):
    """Long table from {subject: [value per condition]}."""
    conditions = conditions or [f"C{j + 1}" for j in range(len(next(iter(wide.values()))))]
    rows = [
        {"subject": s, "condition": c, "value": v}
        for s, values in wide.items()
        for c, v in zip(conditions, values)
    ]
    return pd.DataFrame(rows)


def _prepare(table, **kwargs):
    return stats.prepare_repeated_measures(table, subject="subject", within="condition", dv="value", **kwargs)


CLEAR = {  # 6 subjects, a clear effect of C3, non-additive noise
    "P1": [1.0, 1.2, 2.1],
    "P2": [1.4, 1.3, 2.6],
    "P3": [0.9, 1.1, 1.7],
    "P4": [1.2, 1.6, 2.4],
    "P5": [1.1, 1.0, 2.0],
    "P6": [1.5, 1.7, 2.9],
}


# --------------------------------------------------------------------------- R reference


def test_subjects_and_condition_means_match_r(reference):
    ref, _, report = reference
    assert report.data.n_subjects == ref["n_subjects"]
    assert list(report.data.conditions) == ref["levels"]
    for d in report.descriptives:
        assert_r(d.mean, ref["means"][d.condition])


def test_shapiro_per_condition_matches_r(reference):
    ref, _, report = reference
    by_label = {s.label: s for s in report.shapiro}
    for expected in ref["shapiro"]:
        got = by_label[expected["condition"]]
        assert_r(got.w, expected["W"], rtol=SHAPIRO_RTOL)
        assert_r(got.p, expected["p"], rtol=SHAPIRO_RTOL)


def test_shapiro_of_paired_differences_matches_r(reference):
    ref, _, report = reference
    for expected in ref["shapiro_of_paired_differences"]:
        got, _ = _contrast(report.shapiro_differences, expected["contrast"], attribute="label")  # sign-free
        assert_r(got.w, expected["W"], rtol=SHAPIRO_RTOL)
        assert_r(got.p, expected["p"], rtol=SHAPIRO_RTOL)


def test_rm_anova_matches_r(reference):
    ref, _, report = reference
    expected, got = ref["rm_anova"], report.anova
    assert (got.df1, got.df2) == (expected["df1"], expected["df2"])
    assert_r(got.f, expected["F"])
    assert_r(got.p, expected["p_uncorrected"])
    assert_r(got.ms_error, expected["ms_error"])
    assert_r(got.ss_effect, expected["ss"]["ss_condition"])
    assert_r(got.ss_subject, expected["ss"]["ss_subject"])
    assert_r(got.ss_error, expected["ss"]["ss_error"])
    assert_r(got.ss_total, expected["ss"]["ss_total"])
    assert_r(got.partial_eta_sq, expected["partial_eta_sq"])
    assert_r(got.generalized_eta_sq, expected["generalized_eta_sq"])


def test_sphericity_matches_r_car_and_afex(reference):
    ref, _, report = reference
    expected, got = ref["sphericity"], report.anova.sphericity
    assert (got.status, got.mauchly_status, got.hf_status) == (stats.COMPUTED,) * 3
    assert got.mauchly_df == expected["mauchly_chi2_df"]
    assert_r(got.mauchly_w, expected["mauchly_W"])
    assert_r(got.mauchly_chi2, expected["mauchly_chi2"])
    assert_r(got.mauchly_p, expected["mauchly_p"])
    assert_r(got.gg_epsilon, expected["gg_epsilon"])
    assert_r(got.gg_df1, expected["gg_df1"])
    assert_r(got.gg_df2, expected["gg_df2"])
    assert_r(got.p_gg, expected["p_gg"])
    assert_r(got.hf_epsilon_uncapped, expected["hf_epsilon_uncapped"])
    assert_r(got.hf_epsilon, expected["hf_epsilon_used"])
    assert_r(got.p_hf, expected["p_hf"])


def test_lsd_paired_matches_r_paired_t_tests(reference):
    ref, _, report = reference
    assert report.posthoc.definition == "paired"
    _assert_lsd_matches(report.posthoc.contrasts, ref["lsd_paired_t"])


def test_lsd_pooled_matches_r_emmeans_univariate(reference):
    ref, table, report = reference
    pooled = stats.lsd_posthoc(report.data, definition="pooled", anova=report.anova)
    assert pooled.definition == "pooled"
    _assert_lsd_matches(pooled.contrasts, ref["lsd_pooled_error_term"])


def test_holm_and_bonferroni_adjusted_paired_p_match_r(reference):
    ref, _, report = reference
    labels = [row["contrast"] for row in ref["lsd_paired_t"]]  # the order of R's adjusted vectors
    for label, holm, bonferroni in zip(labels, ref["paired_t_holm"], ref["paired_t_bonferroni"]):
        row, _ = _contrast(report.posthoc.contrasts, label)
        assert_r(row.p_holm, holm)
        assert_r(row.p_bonferroni, bonferroni)


def test_lsd_matches_r_when_conditions_are_listed_in_reverse(reference):
    ref, table, _ = reference
    data = _prepare(table, conditions=ref["levels"][::-1])
    assert data.conditions[0] == ref["levels"][-1]
    _assert_lsd_matches(stats.lsd_posthoc(data).contrasts, ref["lsd_paired_t"])
    _assert_lsd_matches(stats.lsd_posthoc(data, definition="pooled").contrasts, ref["lsd_pooled_error_term"])


# --------------------------------------------------------------------------- known answers


def test_lsd_paired_p_equals_scipy_ttest_rel():
    data = _prepare(_long(CLEAR))
    for row in stats.lsd_posthoc(data).contrasts:
        expected = sps.ttest_rel(data.values[row.condition_a], data.values[row.condition_b])
        assert_allclose(row.t, expected.statistic, rtol=1e-12)  # same formula, rounding only
        assert_allclose(row.p, expected.pvalue, rtol=1e-12)  # same t distribution


def test_two_conditions_give_f_equal_to_squared_paired_t_and_no_sphericity_numbers():
    data = _prepare(_long({s: v[:2] for s, v in CLEAR.items()}))
    anova = stats.rm_anova(data)
    (row,) = stats.lsd_posthoc(data, anova=anova).contrasts
    assert_allclose(anova.f, row.t**2, rtol=1e-10)  # F(1, n-1) = t(n-1)^2 exactly
    assert_allclose(anova.p, row.p, rtol=1e-10)  # hence the same p
    sph = anova.sphericity
    assert sph.status.startswith("not applicable: with 2 conditions")
    assert (sph.mauchly_w, sph.mauchly_p, sph.gg_epsilon, sph.hf_epsilon, sph.p_gg) == (None,) * 5
    assert anova.omnibus_p("greenhouse-geisser") == anova.p


def test_results_do_not_depend_on_row_order():
    table = _long(CLEAR)
    shuffled = table.sample(frac=1.0, random_state=np.random.default_rng(7).integers(2**31))
    a = stats.rm_anova(_prepare(table))
    b = stats.rm_anova(_prepare(shuffled, conditions=["C1", "C2", "C3"]))
    assert_allclose(
        [b.f, b.p, b.sphericity.mauchly_w, b.sphericity.gg_epsilon],
        [a.f, a.p, a.sphericity.mauchly_w, a.sphericity.gg_epsilon],
        rtol=1e-12,  # same sums in another order: rounding only
    )


def test_rm_anova_refuses_to_report_when_statsmodels_disagrees(monkeypatch):
    import statsmodels.stats.anova

    class WrongAnovaRM:
        def __init__(self, *args, **kwargs):
            pass

        def fit(self):
            table = pd.DataFrame({"F Value": [1.0], "Num DF": [2.0], "Den DF": [10.0], "Pr > F": [0.4]})
            return type("Fit", (), {"anova_table": table})()

    monkeypatch.setattr(statsmodels.stats.anova, "AnovaRM", WrongAnovaRM)
    with pytest.raises(RuntimeError, match=r"statsmodels AnovaRM gives F\(2.0, 10.0\) = 1.0"):
        stats.rm_anova(_prepare(_long(CLEAR)))


def test_huynh_feldt_epsilon_is_capped_at_one_for_p():
    anova = stats.rm_anova(_prepare(_long(CLEAR)))
    sph = anova.sphericity
    assert sph.hf_epsilon == min(1.0, sph.hf_epsilon_uncapped)
    assert_allclose(
        sph.p_hf, sps.f.sf(anova.f, sph.hf_epsilon * 2, sph.hf_epsilon * 10), rtol=1e-12
    )  # definition


# --------------------------------------------------------------------------- bad input


def test_duplicate_subject_condition_rows_are_refused_naming_them():
    table = _long(CLEAR)
    table = pd.concat([table, table[(table.subject == "P3") & (table.condition == "C2")]])
    with pytest.raises(GaitDataError, match=r"walk\.csv: 1 subject × condition.*P3/C2 \(2 rows\)"):
        _prepare(table, source="walk.csv")


def test_missing_column_names_the_file_and_lists_the_columns_found():
    with pytest.raises(
        GaitDataError, match=r"walk\.csv: no column \['brace'\].*found \['subject', 'condition', 'value'\]"
    ):
        stats.prepare_repeated_measures(
            _long(CLEAR), subject="subject", within="brace", dv="value", source="walk.csv"
        )


def test_non_numeric_dv_is_refused_naming_the_cell():
    table = _long(CLEAR).astype({"value": object})
    table.loc[4, "value"] = "n/a"
    with pytest.raises(GaitDataError, match=r"must be numeric; found P2/C2: 'n/a'"):
        _prepare(table)


def test_infinite_dv_is_refused_naming_the_cell():
    table = _long(CLEAR)
    table.loc[0, "value"] = np.inf
    with pytest.raises(GaitDataError, match=r"infinite for P1/C1"):
        _prepare(table)


def test_requested_condition_absent_is_refused():
    with pytest.raises(GaitDataError, match=r"condition\(s\) \['PSC'\] not found"):
        _prepare(_long(CLEAR), conditions=["C1", "PSC"])


def test_single_condition_is_refused():
    with pytest.raises(GaitDataError, match=r"at least 2"):
        _prepare(_long(CLEAR), conditions=["C1"])


def test_missing_row_drops_the_subject_listwise_and_records_why():
    table = _long(CLEAR)
    table = table[~((table.subject == "P2") & (table.condition == "C3"))]
    with pytest.warns(GaitDataWarning, match=r"dropped 1 subject.*P2 \(no row for condition\(s\) C3\)"):
        data = _prepare(table)
    assert data.dropped == {"P2": "no row for condition(s) C3"}
    assert "P2" not in data.subjects and data.n_subjects == 5


def test_nan_value_drops_the_subject_listwise_and_records_why():
    table = _long(CLEAR)
    table.loc[(table.subject == "P4") & (table.condition == "C1"), "value"] = np.nan
    with pytest.warns(GaitDataWarning, match="P4"):
        data = _prepare(table)
    assert data.dropped == {"P4": "value is missing (NaN) for condition(s) C1"}


def test_dropped_subject_is_left_out_of_every_test():
    table = _long(CLEAR)
    table.loc[(table.subject == "P4") & (table.condition == "C1"), "value"] = np.nan
    with pytest.warns(GaitDataWarning):
        report = stats.analyze_repeated_measures(table, subject="subject", within="condition", dv="value")
    without = {s: v for s, v in CLEAR.items() if s != "P4"}
    expected = stats.analyze_repeated_measures(
        _long(without), subject="subject", within="condition", dv="value"
    )
    assert [s.n for s in report.shapiro] == [5, 5, 5]
    assert report.anova.n_subjects == 5
    assert_allclose(  # same numbers as on a table that never had P4: identical arithmetic
        [report.shapiro[0].w, report.anova.f, report.posthoc.contrasts[0].p],
        [expected.shapiro[0].w, expected.anova.f, expected.posthoc.contrasts[0].p],
        rtol=1e-12,
    )
    assert stats.summary_dict(report)["subjects_dropped"] == {
        "P4": "value is missing (NaN) for condition(s) C1"
    }


def test_subject_without_any_requested_condition_is_recorded_as_dropped():
    table = pd.concat([_long(CLEAR), pd.DataFrame([{"subject": "P9", "condition": "Control", "value": 1.0}])])
    with pytest.warns(GaitDataWarning, match="P9"):
        data = _prepare(table, conditions=["C1", "C2", "C3"])
    assert data.dropped == {"P9": "no row for condition(s) C1, C2, C3"}


# --------------------------------------------------------------------------- not computed


def test_fewer_than_three_subjects_are_not_computed():
    data = _prepare(_long({"P1": [1.0, 2.0, 3.5], "P2": [1.5, 2.2, 3.0]}))
    for result in stats.shapiro_wilk(data):
        assert result.status == "not computed: n = 2 values, Shapiro-Wilk needs at least 3"
        assert (result.w, result.p, result.normal) == (None, None, None)
    anova = stats.rm_anova(data)
    assert anova.status == "not computed: 2 subject(s); the ANOVA needs at least 3"
    assert (anova.f, anova.p, anova.sphericity) == (None, None, None)


def test_constant_condition_is_not_computed_by_shapiro():
    wide = {s: [v[0], 2.0, v[2]] for s, v in CLEAR.items()}
    sw = stats.shapiro_wilk(_prepare(_long(wide)))
    assert sw[1].status == "not computed: all 6 values are equal (2), so W is undefined"
    assert sw[1].w is None and sw[0].status == stats.COMPUTED


def test_values_equal_up_to_rounding_count_as_constant():
    wide = {s: [v[0], v[0] + 0.5, v[2]] for s, v in CLEAR.items()}  # C2 - C1 is 0.5 up to rounding
    (first,) = stats.shapiro_wilk_differences(_prepare(_long(wide)))[:1]
    assert first.label == "C1 - C2" and first.status.startswith("not computed: all 6 values are equal (-0.5)")


def test_constant_data_are_not_computed_by_the_anova():
    anova = stats.rm_anova(_prepare(_long({s: [1.5, 1.5, 1.5] for s in CLEAR})))
    assert anova.status == "not computed: all values are equal (1.5)"
    assert anova.f is None


def test_zero_error_variance_is_not_computed_by_the_anova():
    wide = {f"P{i}": [i + 0.0, i + 1.0, i + 3.0] for i in range(1, 6)}  # subject + condition, no residual
    anova = stats.rm_anova(_prepare(_long(wide)))
    assert anova.status.startswith("not computed: zero error variance")
    assert (anova.f, anova.p, anova.ss_error) == (None, None, None)


def test_mauchly_is_not_computed_with_fewer_subjects_than_conditions():
    wide = {"P1": [1.0, 1.3, 2.0, 0.7], "P2": [1.4, 1.2, 2.5, 1.0], "P3": [0.8, 1.5, 1.9, 0.2]}
    sph = stats.rm_anova(_prepare(_long(wide))).sphericity
    assert sph.mauchly_status.startswith("not computed: 3 subjects for 4 conditions")
    assert (sph.mauchly_w, sph.mauchly_p) == (None, None)
    assert sph.gg_epsilon is not None


def test_pooled_lsd_is_not_computed_without_the_anova():
    data = _prepare(_long({s: [1.5, 1.5, 1.5] for s in CLEAR}))
    result = stats.lsd_posthoc(data, definition="pooled")
    assert all(
        r.status.startswith("not computed: the pooled error needs the ANOVA") for r in result.contrasts
    )
    assert all(r.flag.startswith("unprotected: omnibus test not computed") for r in result.contrasts)


def test_paired_lsd_row_with_identical_differences_is_not_computed():
    wide = {s: [v[0], v[0] + 0.5, v[2]] for s, v in CLEAR.items()}  # C2 - C1 = 0.5 for everyone
    rows = stats.lsd_posthoc(_prepare(_long(wide))).contrasts
    assert rows[0].contrast == "C1 - C2"
    assert (
        rows[0].status
        == "not computed: the difference is the same for every subject (SE = 0), so t is undefined"
    )
    assert rows[0].p is None and rows[0].mark == ""


def test_pooled_lsd_row_is_computed_when_that_pair_has_identical_differences():
    wide = {s: [v[0], v[0] + 0.5, v[2]] for s, v in CLEAR.items()}  # the pooled error comes from all pairs
    data = _prepare(_long(wide))
    anova = stats.rm_anova(data)
    row = stats.lsd_posthoc(data, definition="pooled", anova=anova).contrasts[0]
    assert row.status == stats.COMPUTED
    assert_allclose(row.t, -0.5 / np.sqrt(2 * anova.ms_error / 6), rtol=1e-12)  # the pooled formula


# --------------------------------------------------------------------------- protection, marks, output


def test_lsd_rows_are_flagged_unprotected_when_omnibus_p_is_not_below_alpha():
    data = _prepare(_long(CLEAR))
    anova = stats.rm_anova(data)
    result = stats.lsd_posthoc(data, alpha=anova.p / 2, anova=anova)
    assert not result.protected
    assert all(
        r.flag.startswith("unprotected: omnibus p =") and r.status == stats.COMPUTED for r in result.contrasts
    )
    assert stats.lsd_posthoc(data, alpha=0.05, anova=anova).contrasts[0].flag == ""


def test_every_lsd_result_carries_its_definition_and_description():
    data = _prepare(_long(CLEAR))
    for name in ("paired", "pooled"):
        result = stats.lsd_posthoc(data, definition=name)
        assert (result.definition, result.description) == (name, stats.LSD_DEFINITIONS[name])
        assert result.description.count(". ") == 0 and result.description.endswith(".")  # one sentence


def test_unknown_lsd_definition_is_refused():
    with pytest.raises(ValueError, match="definition must be one of"):
        stats.lsd_posthoc(_prepare(_long(CLEAR)), definition="tukey")


@pytest.mark.parametrize(
    ("p", "mark"),
    [(0.0001, "**"), (0.004999, "**"), (0.005, "*"), (0.0499, "*"), (0.05, ""), (0.7, ""), (None, "")],
)
def test_significance_mark_follows_figure_5_8(p, mark):
    assert stats.significance_mark(p) == mark


def test_summary_dict_is_strict_json_and_lists_subjects():
    table = _long({"P1": [1.0, 2.0, 3.5], "P2": [1.5, 2.2, 3.0]})  # nothing computable
    report = stats.analyze_repeated_measures(table, subject="subject", within="condition", dv="value")
    doc = json.loads(json.dumps(stats.summary_dict(report), allow_nan=False))
    assert doc["subjects_used"] == ["P1", "P2"] and doc["subjects_dropped"] == {}
    assert doc["anova"]["f"] is None and doc["anova"]["status"].startswith("not computed")
    assert doc["posthoc"]["definition"] == "paired"


def test_summary_tables_hold_one_row_per_item_and_none_for_numbers_not_computed():
    table = _long(CLEAR)
    table.loc[(table.subject == "P6") & (table.condition == "C2"), "value"] = np.nan
    with pytest.warns(GaitDataWarning):
        report = stats.analyze_repeated_measures(table, subject="subject", within="condition", dv="value")
    tables = stats.summary_tables(report)
    assert tables["subjects"].to_dict("records")[-1] == {
        "subject": "P6",
        "used": False,
        "reason": "value is missing (NaN) for condition(s) C2",
    }
    assert len(tables["shapiro"]) == 3 and len(tables["posthoc"]) == 3 and len(tables["anova"]) == 1
    assert set(tables["posthoc"]["description"]) == {stats.LSD_DEFINITIONS["paired"]}
    assert tables["anova"]["omnibus_p"].iloc[0] == report.anova.p


def test_methods_paragraph_states_the_settings_used():
    text = stats.methods_paragraph({"alpha": 0.01, "lsd": "pooled", "correction": "greenhouse-geisser"})
    assert "alpha = 0.01" in text
    assert "pooled ANOVA error" in text
    assert "Greenhouse-Geisser corrected p-value was taken as the omnibus test" in text
    assert "paired t-tests" in stats.methods_paragraph(stats.StatsSettings())


def test_settings_refuse_an_unknown_correction():
    with pytest.raises(ValueError, match="correction must be one of"):
        stats.StatsSettings(correction="bonferroni")
