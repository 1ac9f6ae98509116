"""Tests for gaitstats.stats.spm against references that do not come from spm1d.

* one node: the SPM statistic at a node equals the classical test of that node's values
  (R 4.2.2 for the RM-ANOVA and paired t, gaitstats.stats, SciPy for the independent designs);
* smooth Gaussian null curves of known FWHM at the sample sizes of the thesis studies: the
  family-wise false-positive rate at alpha = 0.05 lies in 0.03-0.07 over 1000 studies;
* known true mean curves: clusters cover where the means differ by more than 2 SD of the
  cycle-to-cycle noise, and never reach where they do not differ.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from scipy import stats as sps
from scipy.ndimage import gaussian_filter1d

pytest.importorskip("spm1d", reason="spm1d (the optional extra gaitstats[spm]) is not installed")

from gaitstats import stats  # noqa: E402
from gaitstats.errors import GaitDataError  # noqa: E402
from gaitstats.stats import spm  # noqa: E402

REFERENCE = Path(__file__).resolve().parents[1] / ".." / "shared" / "reference" / "stats" / "a_clear_3cond.json"
R_RTOL = 1e-6          # the reference file's rule: |python - R| <= 1e-6 * max(1, |R|)
EXACT_RTOL = 1e-9      # the same formula in two implementations: rounding only
N_NODES, NODE = 101, 37


def smooth_gaussian(rng, n, *, fwhm_nodes, n_nodes=N_NODES):
    """Unit-variance stationary Gaussian curves of known FWHM (white noise convolved with a Gaussian kernel).

    The kernel's SD is fwhm / sqrt(8 ln 2); the field's FWHM equals the kernel's (Worsley's
    convention); padding of 4 kernel SDs keeps the edges stationary; the factor makes the
    variance 1 (a Gaussian kernel of SD s has squared L2 norm 1 / (2 s sqrt(pi))).
    """
    sd = fwhm_nodes / np.sqrt(8 * np.log(2))
    pad = int(np.ceil(4 * sd))
    white = rng.standard_normal((n, n_nodes + 2 * pad))
    return gaussian_filter1d(white, sd, axis=1, mode="constant", truncate=4.0)[:, pad:-pad] * np.sqrt(
        2 * sd * np.sqrt(np.pi))


def _with_node(values, rng):
    """Curves (n, 101) holding ``values`` exactly at NODE, smooth noise around them elsewhere."""
    values = np.asarray(values, dtype=float)
    y = values[:, None] + 0.1 * smooth_gaussian(rng, values.size, fwhm_nodes=15)
    y[:, NODE] = values
    return y


@pytest.fixture(scope="module")
def r_reference():
    if not REFERENCE.is_file():
        pytest.skip(f"R reference {REFERENCE} is absent (../shared is not checked out beside the project)")
    doc = json.loads(REFERENCE.read_text())
    table = pd.DataFrame(doc["data_long"])
    wide = table.pivot(index="subject", columns="condition", values="value")[doc["reference"]["levels"]]
    return doc["reference"], table, wide


# ------------------------------------------------------------------------------ one node


@pytest.mark.parametrize("method", spm.METHODS)
def test_rm_anova_at_one_node_equals_r_and_gaitstats_stats(r_reference, method):
    ref, table, wide = r_reference
    rng = np.random.default_rng(1)
    curves = [_with_node(wide[c].to_numpy(), rng) for c in wide.columns]
    result = spm.spm_rm_anova(curves, method=method, iterations=200)
    classical = stats.rm_anova(stats.prepare_repeated_measures(table, subject="subject", within="condition",
                                                                dv="value"))
    assert_allclose(result.z[NODE], ref["rm_anova"]["F"], rtol=0, atol=R_RTOL * ref["rm_anova"]["F"])
    assert_allclose(result.z[NODE], classical.f, rtol=EXACT_RTOL)
    assert result.df == (ref["rm_anova"]["df1"], ref["rm_anova"]["df2"])


@pytest.mark.parametrize("method", spm.METHODS)
def test_paired_t_at_one_node_equals_r_paired_t(r_reference, method):
    ref, _, wide = r_reference
    rng = np.random.default_rng(2)
    for row in ref["lsd_paired_t"]:
        a, b = row["contrast"].split(" - ")
        result = spm.spm_paired_t(_with_node(wide[a].to_numpy(), rng), _with_node(wide[b].to_numpy(), rng),
                                  method=method, iterations=200)
        assert_allclose(result.z[NODE], row["t"], rtol=0, atol=R_RTOL * max(1, abs(row["t"])))
        assert result.df == (row["df"],)


@pytest.mark.parametrize("method", spm.METHODS)
def test_two_sample_t_and_one_way_anova_at_one_node_equal_scipy(method):
    rng = np.random.default_rng(3)
    groups = [rng.normal(mu, 1.0, size=n) for mu, n in ((0.0, 20), (0.6, 18), (1.1, 20), (0.2, 22))]
    curves = [_with_node(g, rng) for g in groups]
    t = spm.spm_two_sample_t(curves[0], curves[1], method=method, iterations=200)
    assert_allclose(t.z[NODE], sps.ttest_ind(groups[0], groups[1], equal_var=True).statistic, rtol=EXACT_RTOL)
    f = spm.spm_one_way_anova(curves, method=method, iterations=200)
    assert_allclose(f.z[NODE], sps.f_oneway(*groups).statistic, rtol=EXACT_RTOL)
    assert f.df == (3.0, 76.0)


def test_sidak_alpha_keeps_the_family_wise_error():
    a = spm.sidak_alpha(0.05, 6)
    assert 1 - (1 - a) ** 6 == pytest.approx(0.05, abs=1e-15)


# ------------------------------------------------------------------------------ false positives

#: (design, observations per condition, conditions): the thesis studies' samples.
THESIS_SAMPLES = [
    ("two_sample_t", 30, 2),    # ch. 3.3: 30 cycles per scheme, one subject
    ("one_way_anova", 20, 4),   # ch. 3.2: 20 cycles of sets A-D, one subject
    ("rm_anova", 10, 3),        # ch. 5: 10 participants, three braces
]
FPR_STUDIES = 1000
#: The suite runs one design per method (~10-20 s each on an idle core); GAITSTATS_SPM_FPR_ALL=1 runs all six.
_ALL_FPR = os.environ.get("GAITSTATS_SPM_FPR_ALL") == "1"


def _fpr_params(kept):
    skip = pytest.mark.skip(reason="one design per method in the suite; GAITSTATS_SPM_FPR_ALL=1 runs every design")
    return [pytest.param(d, n, k, id=d, marks=() if _ALL_FPR or d == kept else skip) for d, n, k in THESIS_SAMPLES]
FWHM_NODES = 20.0   # smoothness of the null curves, nodes (= % of the cycle at 101 points)


def _null_study(rng, design, n, k):
    if design == "rm_anova":
        subject = smooth_gaussian(rng, n, fwhm_nodes=FWHM_NODES)   # a subject effect shared by its conditions
        return [subject + smooth_gaussian(rng, n, fwhm_nodes=FWHM_NODES) for _ in range(k)]
    return [smooth_gaussian(rng, n, fwhm_nodes=FWHM_NODES) for _ in range(k)]


def _run(design, curves, **kw):
    if design == "two_sample_t":
        return spm.spm_two_sample_t(*curves, **kw)
    return {"one_way_anova": spm.spm_one_way_anova, "rm_anova": spm.spm_rm_anova}[design](curves, **kw)


@pytest.mark.slow
@pytest.mark.parametrize("design,n,k", _fpr_params("two_sample_t"))
def test_parametric_family_wise_false_positive_rate_is_alpha(design, n, k):
    rng = np.random.default_rng(20240601)
    hits = [_run(design, _null_study(rng, design, n, k), alpha=0.05).significant for _ in range(FPR_STUDIES)]
    assert 0.03 <= np.mean(hits) <= 0.07


@pytest.mark.slow
@pytest.mark.parametrize("design,n,k", _fpr_params("rm_anova"))
def test_nonparametric_family_wise_false_positive_rate_is_alpha(design, n, k):
    # 100 permutations per study: enough at alpha = 0.05 (threshold = the 95th largest maximum);
    # the rate over studies is what is tested, and it is exact for a permutation test
    rng = np.random.default_rng(20240602)
    hits = [_run(design, _null_study(rng, design, n, k), alpha=0.05, method="nonparametric", iterations=100,
                 seed=i).significant for i in range(FPR_STUDIES)]
    assert 0.03 <= np.mean(hits) <= 0.07


def test_parametric_smoothness_estimate_recovers_the_known_fwhm():
    rng = np.random.default_rng(5)
    result = spm.spm_two_sample_t(*_null_study(rng, "two_sample_t", 30, 2))
    assert result.fwhm_pct == pytest.approx(FWHM_NODES, rel=0.25)   # one study of 60 curves: ~10 % spread


# ------------------------------------------------------------------------------ ground truth

def _true_difference(pct, sd):
    """3 SD over 40-60 %, falling linearly to 0 at 25 and 75 %, zero elsewhere."""
    far = np.abs(pct - 50)
    return sd * np.where(far <= 10, 3.0, np.where(far <= 25, 3.0 * (25 - far) / 15, 0.0))


#: (design, cycles per condition, conditions): the single-subject studies of the thesis (ch. 3.3 and 3.2).
TRUTH_SAMPLES = [("two_sample_t", 30, 2), ("one_way_anova", 20, 4)]


@pytest.mark.parametrize("design,n,k", TRUTH_SAMPLES, ids=[d for d, _, _ in TRUTH_SAMPLES])
@pytest.mark.parametrize("method", spm.METHODS)
def test_clusters_cover_true_differences_above_2_sd_and_nothing_where_there_is_none(design, n, k, method):
    # one condition's true mean curve differs from the others' by _true_difference; the cycles
    # scatter around it with smooth Gaussian noise of SD 1 (FWHM 10 %), as cycle-to-cycle variability
    rng = np.random.default_rng(7)
    pct, sd = np.arange(N_NODES, dtype=float), 1.0
    diff = _true_difference(pct, sd)
    base = 10 * np.sin(2 * np.pi * pct / 100)
    for _ in range(10):
        curves = [base + (diff if i == 1 else 0.0) + sd * smooth_gaussian(rng, n, fwhm_nodes=10) for i in range(k)]
        result = _run(design, curves, method=method, iterations=500)
        covered = np.zeros(N_NODES, dtype=bool)
        for c in result.clusters:
            covered |= (pct >= c.start_pct) & (pct <= c.end_pct)
        assert covered[diff > 2.0 * sd].all()
        assert not covered[diff == 0.0].any()


# ------------------------------------------------------------------------------ rules and bad input


def test_design_follows_subjects_and_conditions():
    assert spm.choose_design(n_subjects=10, n_conditions=2, min_subjects=6) == "paired_t"
    assert spm.choose_design(n_subjects=10, n_conditions=4, min_subjects=6) == "rm_anova"
    assert spm.choose_design(n_subjects=1, n_conditions=2, min_subjects=6) == "two_sample_t"
    assert spm.choose_design(n_subjects=2, n_conditions=5, min_subjects=6) == "one_way_anova"


def test_method_rule_takes_permutations_for_small_samples_non_normal_residuals_and_no_sphericity():
    kw = dict(min_sample=10, alpha=0.05)
    assert spm.choose_method("auto", n_min=8, normality_rejected=False, **kw)[0] == "nonparametric"
    assert spm.choose_method("auto", n_min=20, normality_rejected=True, **kw)[0] == "nonparametric"
    assert spm.choose_method("auto", n_min=20, normality_rejected=False, mauchly_p=0.01, **kw)[0] == "nonparametric"
    assert spm.choose_method("auto", n_min=20, normality_rejected=False, mauchly_p=0.5, **kw)[0] == "parametric"
    assert spm.choose_method("never", n_min=3, normality_rejected=True, **kw)[0] == "parametric"


def test_normality_rejects_skewed_residuals_and_not_gaussian_ones():
    rng = np.random.default_rng(11)
    gaussian = [smooth_gaussian(rng, 30, fwhm_nodes=20) for _ in range(2)]
    skewed = [np.exp(2 * g) for g in gaussian]
    assert spm.residual_normality_rejected("two_sample_t", gaussian, alpha=0.05) is False
    assert spm.residual_normality_rejected("two_sample_t", skewed, alpha=0.05) is True


def test_nan_in_a_curve_is_an_error_naming_the_nodes():
    rng = np.random.default_rng(12)
    a, b = smooth_gaussian(rng, 10, fwhm_nodes=20), smooth_gaussian(rng, 10, fwhm_nodes=20)
    a[3, 40] = np.nan
    with pytest.raises(GaitDataError, match=r"condition A: missing or infinite values at nodes \[40\]"):
        spm.spm_two_sample_t(a, b)


def test_constant_curves_and_one_cycle_are_errors():
    with pytest.raises(GaitDataError, match="every curve is the same"):
        spm.spm_two_sample_t(np.ones((5, 101)), np.ones((5, 101)))
    with pytest.raises(GaitDataError, match="1 curve"):
        spm.spm_two_sample_t(np.ones((1, 101)), np.ones((5, 101)))


def test_too_few_permutations_is_an_error():
    rng = np.random.default_rng(13)
    a, b = smooth_gaussian(rng, 3, fwhm_nodes=20), smooth_gaussian(rng, 3, fwhm_nodes=20)
    with pytest.raises(GaitDataError, match="only 8 distinct permutations"):
        spm.spm_paired_t(a, b, method="nonparametric")


# ------------------------------------------------------------------------------ config and the study step


def _config(**spm_cfg):
    from gaitstats.config import load_config

    config = load_config(Path(__file__).resolve().parents[1] / "config" / "config.yaml")
    config["spm"].update({"enabled": True, **spm_cfg})   # the bundled config has it off (its demo cost)
    return config


def test_spm_of_a_study_without_gait_cycles_is_a_config_error_naming_the_field():
    from gaitstats.workflow.jobs import check_spm_config

    config = _config(studies={"brace": {"signals": ["ankle_angle_deg"], "by": []}})
    with pytest.raises(GaitDataError, match=r"config/config.yaml: spm.studies.brace: the study has no gait trials"):
        check_spm_config(config, {"slopes"})
    config = _config(studies={"slope": {"signals": ["ankle_angle_deg"], "by": []}})
    with pytest.raises(GaitDataError, match=r"spm.studies.slope: no such study"):
        check_spm_config(config, {"slopes"})


def test_switched_off_spm_declares_no_files():
    from gaitstats.workflow.jobs import spm_figure_files, spm_wanted

    config = _config(enabled=False)
    assert not spm_wanted("slopes", config) and spm_figure_files("slopes", config) == {}


def _study_cycles(rng, *, n_cycles=12, signal="ankle_angle_deg"):
    rows = []
    for level, shift in (("A", 0.0), ("B", 3.0), ("C", 0.0)):
        y = np.sin(np.linspace(0, 2 * np.pi, 101)) + smooth_gaussian(rng, n_cycles, fwhm_nodes=20)
        y[:, 40:60] += shift
        for c in range(n_cycles):
            rows.append(pd.DataFrame({"subject": "S1", "trial": f"t{level}", "side": "right", "set": level,
                                      "cycle": c, "cycle_pct": np.arange(101.0), signal: y[c]}))
    return pd.concat(rows, ignore_index=True)


def test_study_tables_name_the_design_and_find_the_shifted_condition():
    tables = spm.spm_tables(_study_cycles(np.random.default_rng(21)), signals=["ankle_angle_deg"], within="set",
                            levels=["A", "B", "C"], by=[], settings=spm.SpmSettings(nonparametric="never"),
                            source="test")
    omnibus = tables["tests"].set_index("test").loc["omnibus"]
    assert omnibus["design"] == "one_way_anova" and omnibus["group"] == "S1 / right"
    clusters = tables["clusters"][tables["clusters"]["test"] == "omnibus"]
    assert len(clusters) == 1 and clusters["start_pct"].iloc[0] < 45 and clusters["end_pct"].iloc[0] > 55
    assert set(tables["tests"]["test"]) == {"omnibus", "A - B", "A - C", "B - C"}
    assert tables["clusters"]["test"].isin(["A - C"]).sum() == 0   # A and C do not differ


def test_study_tables_with_a_missing_signal_say_which_and_how_to_fix():
    with pytest.raises(GaitDataError, match=r"study x: no column\(s\) \['knee_angle_deg'\] for SPM.*spm.studies"):
        spm.spm_tables(_study_cycles(np.random.default_rng(22)), signals=["knee_angle_deg"], within="set",
                       levels=["A", "B", "C"], by=[], settings=spm.SpmSettings(), source="study x")


def test_post_hoc_permutation_tests_that_cannot_reach_sidak_alpha_are_reported_not_computed():
    # 3 levels of 3 cycles: the omnibus has 9! / 3!^3 = 1680 labellings (>= 1 / 0.05), each pair only
    # C(6, 3) = 20, fewer than the 59 that Sidak's alpha 0.01695 for 3 pairs needs
    tables = spm.spm_tables(_study_cycles(np.random.default_rng(23), n_cycles=3), signals=["ankle_angle_deg"],
                            within="set", levels=["A", "B", "C"], by=[],
                            settings=spm.SpmSettings(nonparametric="always", iterations=200), source="test")
    rows = tables["tests"].set_index("test")
    assert rows.loc["omnibus", "status"] == "computed"
    assert rows.loc["A - B", "status"].startswith("not computed: two sample t: only 20 distinct permutations")


def test_few_cycles_enumerate_every_distinct_labelling_quickly():
    # 6 + 6 cycles: C(12, 6) = 924 labellings (fewer than 1000 iterations, so all of them), from 12! = 479 million orders
    rng = np.random.default_rng(24)
    a, b = smooth_gaussian(rng, 6, fwhm_nodes=20), smooth_gaussian(rng, 6, fwhm_nodes=20) + 3.0
    result = spm.spm_two_sample_t(a, b, method="nonparametric", iterations=1000)
    assert result.iterations == 924 and result.significant
