"""Figure 5.8 (gaitstats.figures.brace_forces_and_migration): the data behind the plot, and the plot."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.figures import brace_forces_and_migration as fig58
from gaitstats.workflow.figures import render_figure
from gaitstats.io.brace import read_brace_force
from gaitstats.config import load_config
from gaitstats.manifest import load_subject
from gaitstats.metrics.brace import brace_metrics_table, strap_force_peaks
from gaitstats.workflow.products import write_table
from gaitstats.simulate.brace import write_brace_study
from gaitstats.stats import StatsSettings, analyze_repeated_measures, significance_mark, summary_tables

ROOT = Path(__file__).resolve().parents[1]
CONFIG = load_config(ROOT / "config" / "config.yaml")
METRICS = ("force_top_norm", "force_bottom_norm", "migration_norm")
BRACES = ["SA", "PPC", "PSC"]


def _csv_round_trip(table: pd.DataFrame, path: Path) -> pd.DataFrame:
    """Write a table as the workflow does and read it back as the renderer does."""
    write_table(table, path)
    return pd.read_csv(path)


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    """Four simulated participants (10 s of walking), analysed like the workflow; inputs as CSV paths and tables."""
    base = tmp_path_factory.mktemp("fig58")
    ids = write_brace_study(base / "raw", base / "truth", seed=2024, n_participants=4, walking_s=10.0)
    rows = []
    for subject_id in ids:
        subject = load_subject(base / "raw", subject_id, studies=CONFIG["studies"])
        for trial in subject.trials:
            log = read_brace_force(trial.files["brace_force"], **CONFIG["brace_force"])
            peaks = strap_force_peaks(
                log.strap_top_N, log.strap_bottom_N, sampling_rate_hz=log.rate_hz, **CONFIG["filter"]["brace_force"]
            )
            rows.append({
                "subject": subject_id, "trial": trial.id, "brace": trial.conditions["brace"],
                "f0_top_N": trial.measurements["brace_f0_top_N"],
                "f0_bottom_N": trial.measurements["brace_f0_bottom_N"],
                "migration_mm": trial.measurements["migration_mm"], **peaks,
            })
    metrics = brace_metrics_table(pd.DataFrame(rows))
    paths = {"metrics": base / "metrics.csv"}
    inputs = {"metrics": _csv_round_trip(metrics, paths["metrics"])}
    reports = {}
    for dv in METRICS:
        reports[dv] = analyze_repeated_measures(
            metrics, subject="subject", within="brace", dv=dv, settings=StatsSettings(**CONFIG["stats"]),
            conditions=BRACES,
        )
        paths[f"posthoc_{dv}"] = base / f"posthoc_{dv}.csv"
        inputs[f"posthoc_{dv}"] = _csv_round_trip(summary_tables(reports[dv])["posthoc"], paths[f"posthoc_{dv}"])
    return {"metrics": metrics, "inputs": inputs, "paths": paths, "reports": reports}


def _bars(data):
    return data[data["row_type"] == "bar"]


def _contrasts(data):
    return data[data["row_type"] == "contrast"]


# --------------------------------------------------------------------------- figure_data on the simulated study


def test_bar_means_and_sds_equal_pandas(simulated):
    data = fig58.figure_data(simulated["inputs"])
    metrics = simulated["inputs"]["metrics"]  # as read from CSV, like the renderer
    expected = (
        metrics[metrics["brace"].isin(BRACES)]
        .groupby("brace")[list(METRICS)].agg(["mean", "std", "count"])
    )
    bars = _bars(data)
    assert len(bars) == 3 * 3
    for row in bars.itertuples():
        assert row.mean == pytest.approx(expected.at[row.brace, (row.metric, "mean")], rel=1e-9)
        assert row.sd == pytest.approx(expected.at[row.brace, (row.metric, "std")], rel=1e-9)  # ddof = 1
        assert row.n == expected.at[row.brace, (row.metric, "count")] == 4
    # the bars are the stats stage's own descriptives (computed before the CSV's 10 significant digits)
    for dv, report in simulated["reports"].items():
        for d in report.descriptives:
            row = bars[(bars["metric"] == dv) & (bars["brace"] == d.condition)].iloc[0]
            assert (row["mean"], row["sd"], row["n"]) == pytest.approx((d.mean, d.sd, d.n), rel=1e-8)
    assert list(bars["brace"].iloc[:3]) == BRACES
    assert list(dict.fromkeys(bars["metric"])) == list(METRICS)
    assert list(dict.fromkeys(bars["figure_panel"])) == ["left", "middle", "right"]


def test_brackets_are_exactly_the_pairs_with_p_below_0_05(simulated):
    data = fig58.figure_data(simulated["inputs"])
    n_brackets = 0
    for dv, report in simulated["reports"].items():
        rows = _contrasts(data)[_contrasts(data)["metric"] == dv].set_index("contrast")
        assert sorted(rows.index) == sorted(c.contrast for c in report.posthoc.contrasts)
        for c in report.posthoc.contrasts:
            row = rows.loc[c.contrast]
            assert row["p"] == pytest.approx(c.p, rel=1e-8)
            assert bool(row["bracket"]) is (c.p < 0.05)
            assert row["mark"] == c.mark == significance_mark(c.p)
            assert bool(row["protected"]) is report.posthoc.protected
            assert row["definition"] == CONFIG["stats"]["lsd"]
            n_brackets += bool(row["bracket"])
    assert n_brackets > 0  # the simulated effects give at least one significant pair


def test_a_posthoc_table_of_another_metric_is_refused(simulated):
    inputs = dict(simulated["inputs"], posthoc_migration_norm=simulated["inputs"]["posthoc_force_top_norm"])
    with pytest.raises(GaitDataError, match=r"posthoc_migration_norm: contrast 'SA - PPC' has estimate .* not of this"):
        fig58.figure_data(inputs)


def test_a_missing_input_is_named(simulated):
    inputs = {k: v for k, v in simulated["inputs"].items() if k != "posthoc_force_bottom_norm"}
    with pytest.raises(GaitDataError, match=r"missing input table\(s\) \['posthoc_force_bottom_norm'\]"):
        fig58.figure_data(inputs)
    with pytest.raises(GaitDataError, match=r"missing input table"):
        fig58.figure_data(None)


# --------------------------------------------------------------------------- hand-made inputs with known values


def _hand_inputs(*, marks, protected=True):
    """Three subjects with known values; one post-hoc table per metric with the given marks (contrast -> mark)."""
    values = {  # brace -> per-subject value, the same for every metric (Control is the migration reference)
        "Control": [0.1, 0.2, 0.3], "SA": [1.0, 2.0, 3.0], "PPC": [4.0, 5.0, 9.0], "PSC": [0.0, 0.5, 1.0],
    }
    rows = []
    for brace, xs in values.items():
        for i, x in enumerate(xs):
            rows.append({"subject": f"S{i + 1}", "brace": brace, "force_top_norm": x, "force_bottom_norm": x,
                         "migration_norm": math.nan if brace == "Control" else x})
    metrics = pd.DataFrame(rows)
    means = {b: float(np.mean(v)) for b, v in values.items()}  # SA 2, PPC 6, PSC 0.5
    p_of = {"": 0.3, "*": 0.02, "**": 0.001}
    flag = "" if protected else "unprotected: omnibus p = 0.08 >= alpha = 0.05"
    posthoc = pd.DataFrame([
        {"definition": "paired", "contrast": f"{a} - {b}", "condition_a": a, "condition_b": b,
         "status": "computed", "flag": flag, "estimate": means[a] - means[b], "p": p_of[marks[f"{a} - {b}"]],
         "mark": marks[f"{a} - {b}"], "protected": protected}
        for a, b in (("SA", "PPC"), ("SA", "PSC"), ("PPC", "PSC"))
    ])
    inputs = {"metrics": metrics, **{f"posthoc_{m}": posthoc for m in METRICS}}
    return inputs, means


def test_known_means_sds_and_marks():
    inputs, _ = _hand_inputs(marks={"SA - PPC": "**", "SA - PSC": "", "PPC - PSC": "*"})
    data = fig58.figure_data(inputs)
    bars = _bars(data).set_index(["metric", "brace"])
    for metric in METRICS:
        assert bars.loc[(metric, "SA"), "mean"] == pytest.approx(2.0)
        assert bars.loc[(metric, "SA"), "sd"] == pytest.approx(1.0)
        assert bars.loc[(metric, "PPC"), "mean"] == pytest.approx(6.0)
        assert bars.loc[(metric, "PPC"), "sd"] == pytest.approx(math.sqrt(7.0))  # deviations -2, -1, 3
        assert bars.loc[(metric, "PSC"), "sd"] == pytest.approx(0.5)
    drawn = _contrasts(data)[_contrasts(data)["bracket"].astype(bool)]
    assert set(zip(drawn["contrast"], drawn["mark"])) == {("PPC - PSC", "*"), ("SA - PPC", "**")}
    assert len(drawn) == 2 * 3  # in each of the three panels
    assert drawn["protected"].astype(bool).all()
    assert set(data.columns) == set(fig58.COLUMNS)


def test_bars_use_the_complete_case_subjects_of_the_statistics():
    inputs, _ = _hand_inputs(marks={"SA - PPC": "", "SA - PSC": "", "PPC - PSC": ""})
    metrics = inputs["metrics"].copy()
    metrics.loc[(metrics["subject"] == "S3") & (metrics["brace"] == "PSC"), "migration_norm"] = math.nan
    with pytest.warns(GaitDataWarning, match="dropped 1 subject"):
        report = analyze_repeated_measures(metrics, subject="subject", within="brace", dv="migration_norm",
                                           conditions=BRACES)
    inputs = dict(inputs, metrics=metrics, posthoc_migration_norm=summary_tables(report)["posthoc"])
    bars = _bars(fig58.figure_data(inputs)).set_index(["metric", "brace"])
    for d in report.descriptives:  # S1 and S2 only, for every brace
        row = bars.loc[("migration_norm", d.condition)]
        assert (row["mean"], row["sd"], row["n"]) == pytest.approx((d.mean, d.sd, 2))
    assert bars.loc[("migration_norm", "SA"), "mean"] == pytest.approx(1.5)
    assert bars.loc[("force_top_norm", "SA"), "n"] == 3


def _mark_texts(ax):
    return [t for t in ax.texts if t.get_text() in ("*", "**")]


def _n_brackets(ax):
    """Brackets are the only 4-point lines (the zero line has 2 points, the SD caps are markers)."""
    return sum(len(line.get_xdata()) == 4 for line in ax.lines)


def test_build_returns_three_axes_and_keeps_rcparams():
    inputs, _ = _hand_inputs(marks={"SA - PPC": "**", "SA - PSC": "*", "PPC - PSC": "*"})
    before = dict(matplotlib.rcParams)
    fig = fig58.build(fig58.figure_data(inputs))
    assert dict(matplotlib.rcParams) == before
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 3
    assert [ax.get_ylabel() for ax in fig.axes] == [
        "Normalised peak force F* [-]", "Normalised peak force F* [-]", "Normalised migration M [-]"]
    for ax in fig.axes:
        assert [t.get_text() for t in ax.get_xticklabels()] == BRACES
        marks = {t.get_position()[0]: t for t in _mark_texts(ax)}
        assert sorted(marks) == [0.5, 1.0, 1.5]  # SA-PPC, SA-PSC (wide), PPC-PSC
        assert _n_brackets(ax) == 3
        # the wide bracket clears both narrow ones, which clear PPC's mean + SD
        assert marks[1.0].get_position()[1] > max(marks[0.5].get_position()[1], marks[1.5].get_position()[1])
        assert min(marks[0.5].get_position()[1], marks[1.5].get_position()[1]) > 6.0 + math.sqrt(7.0)
        assert all(matplotlib.colors.to_hex(t.get_color()) == "#1a1a1a" for t in marks.values())
        assert ax.get_ylim()[1] > marks[1.0].get_position()[1]


def test_unprotected_marks_are_grey_and_said_so():
    inputs, _ = _hand_inputs(marks={"SA - PPC": "*", "SA - PSC": "", "PPC - PSC": ""}, protected=False)
    data = fig58.figure_data(inputs)
    drawn = _contrasts(data)[_contrasts(data)["bracket"].astype(bool)]
    assert len(drawn) == 3 and not drawn["protected"].astype(bool).any()
    assert drawn["flag"].str.startswith("unprotected").all()
    fig = fig58.build(data)
    for ax in fig.axes:
        (mark,) = _mark_texts(ax)
        assert matplotlib.colors.to_hex(mark.get_color()) == matplotlib.colors.to_hex("0.55")
    assert "unprotected" in fig.get_supxlabel()


def test_no_marks_no_brackets():
    inputs, _ = _hand_inputs(marks={"SA - PPC": "", "SA - PSC": "", "PPC - PSC": ""})
    fig = fig58.build(fig58.figure_data(inputs))
    assert all(not _mark_texts(ax) for ax in fig.axes)
    assert all(_n_brackets(ax) == 0 for ax in fig.axes)


# --------------------------------------------------------------------------- through the renderer


def test_render_figure_writes_pdf_png_and_data(simulated, tmp_path):
    paths = simulated["paths"]
    out = {k: tmp_path / f"{fig58.NAME}.{k}" for k in ("pdf", "png", "csv")}
    render_figure("brace_forces_and_migration", paths, pdf_path=out["pdf"], png_path=out["png"], data_path=out["csv"])
    assert out["pdf"].read_bytes().startswith(b"%PDF")
    assert out["png"].read_bytes().startswith(b"\x89PNG")
    written = pd.read_csv(out["csv"])
    expected = fig58.figure_data(simulated["inputs"])
    assert list(written.columns) == list(fig58.COLUMNS)
    np.testing.assert_allclose(written["mean"], expected["mean"].astype(float), rtol=1e-9)
    assert fig58.THESIS_FIGURE == "5.8" and fig58.NAME == "fig5_8_brace_forces_and_migration"
