"""Knee-brace metrics (gaitstats.metrics.brace), on analytic signals and on the simulated study."""

import json
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gaitstats.errors import GaitDataError
from gaitstats.io.brace import read_brace_force
from gaitstats.config import load_config
from gaitstats.manifest import load_subject
from gaitstats.metrics.brace import (
    METRIC_COLUMNS,
    brace_metrics_table,
    lowpass_strap_force,
    normalized_migration,
    normalized_peak_force,
    peak_strap_force,
    strap_force_peaks,
)
from gaitstats.simulate.brace import write_brace_study

ROOT = Path(__file__).resolve().parents[1]
CONFIG = load_config(ROOT / "config" / "config.yaml")
FS = 90.0
lowpass = partial(lowpass_strap_force, sampling_rate_hz=FS, cutoff_hz=10.0)


# --------------------------------------------------------------------------- filter


def test_lowpass_keeps_a_2_hz_sine_at_90_hz():
    t = np.arange(0.0, 20.0, 1 / FS)
    core = slice(90, -90)  # skip 1 s of edge transient
    slow = np.sin(2 * np.pi * 2.0 * t)
    # gain of the double pass at 2 Hz is 1/(1 + (2/10)^4) = 0.9984, so the loss is < 0.2 %
    np.testing.assert_allclose(lowpass(slow)[core], slow[core], atol=2e-3)


def test_lowpass_halves_a_sine_at_the_cutoff():
    t = np.arange(0.0, 20.0, 1 / FS)
    core = slice(180, -180)  # 2 s edges; 16 s = 160 whole cycles of 10 Hz
    at_cut = np.sin(2 * np.pi * 10.0 * t)
    rms = lambda x: np.sqrt(np.mean(x[core] ** 2))  # noqa: E731 - sampled peak-to-peak depends on phase
    # -3 dB of one pass is -6 dB (gain 0.5) of the forward-backward result
    assert rms(lowpass(at_cut)) / rms(at_cut) == pytest.approx(0.5, abs=2e-3)


def test_cutoff_at_or_above_nyquist_is_refused():
    with pytest.raises(GaitDataError, match=r"cut-off 45.0 Hz is not between 0 and the Nyquist frequency 45 Hz"):
        lowpass_strap_force(np.ones(100), sampling_rate_hz=FS, cutoff_hz=45.0)


def test_too_short_signal_is_refused():
    with pytest.raises(GaitDataError, match=r"9 samples are too short .* more than 9 are needed"):
        lowpass(np.ones(9))


def test_non_finite_signal_is_refused():
    x = np.ones(100)
    x[40] = np.nan
    with pytest.raises(GaitDataError, match=r"1 sample\(s\) are NaN or infinite \(first at sample 40\)"):
        lowpass(x)


def test_peak_of_a_slow_raised_cosine_pulse_is_its_top():
    t = np.arange(0.0, 10.0, 1 / FS)
    pulse = 20.0 + 30.0 * 0.5 * (1 - np.cos(2 * np.pi * np.clip((t - 3.0) / 3.0, 0, 1)))  # 3 s leg raise
    # a 3 s pulse has no content near 10 Hz: the filter changes its top by < 1e-3 N
    assert peak_strap_force(pulse, sampling_rate_hz=FS) == pytest.approx(50.0, abs=1e-3)


# --------------------------------------------------------------------------- normalisation


def test_normalized_peak_force_is_eq_5_2():
    assert normalized_peak_force(peak_N=45.0, f0_N=20.0, subject="BR01") == 1.25


def test_zero_fit_force_is_refused_naming_the_subject():
    with pytest.raises(GaitDataError, match=r"subject BR07: fit force brace_f0_bottom_N is 0.0 N"):
        normalized_peak_force(peak_N=45.0, f0_N=0.0, subject="BR07", sensor="bottom")


def test_normalized_migration_is_eq_5_1():
    got = normalized_migration({"Control": 8.0, "SA": 12.0, "PPC": 16.0, "PSC": 6.0}, subject="BR01")
    assert got == {"SA": 0.5, "PPC": 1.0, "PSC": -0.25}


def test_missing_control_is_refused_naming_the_subject():
    with pytest.raises(GaitDataError, match=r"subject BR03: no Control brace trial"):
        normalized_migration({"SA": 12.0, "PPC": 16.0}, subject="BR03")


def test_zero_control_migration_is_refused_naming_the_subject():
    with pytest.raises(GaitDataError, match=r"subject BR04: migration_mm of the Control brace is 0 mm"):
        normalized_migration({"Control": 0.0, "SA": 12.0}, subject="BR04")


# --------------------------------------------------------------------------- table


def _trials():
    rows = []
    for subject, m_control in (("S1", 5.0), ("S2", 8.0)):
        for brace, m, peak in (
            ("Control", m_control, 30.0),
            ("SA", 10.0, 40.0),
            ("PPC", 12.0, 50.0),
            ("PSC", 6.0, 42.0),
        ):
            rows.append(
                {
                    "subject": subject,
                    "trial": f"brace_{brace.lower()}",
                    "brace": brace,
                    "f0_top_N": 20.0,
                    "f0_bottom_N": 16.0,
                    "peak_top_N": peak,
                    "peak_bottom_N": peak - 4.0,
                    "migration_mm": m,
                }
            )
    return pd.DataFrame(rows)


def test_table_has_one_row_per_subject_and_brace_with_metric_columns():
    table = brace_metrics_table(_trials())
    assert list(table.columns) == ["subject", "trial", "brace", "f0_top_N", "f0_bottom_N", *METRIC_COLUMNS]
    assert list(zip(table["subject"], table["brace"]))[:4] == [("S1", b) for b in ("Control", "SA", "PPC", "PSC")]
    s1 = table[table["subject"] == "S1"].set_index("brace")
    assert s1.loc["PPC", "force_top_norm"] == 1.5  # (50 - 20) / 20
    assert s1.loc["PPC", "force_bottom_norm"] == 1.875  # (46 - 16) / 16
    assert s1.loc["SA", "migration_norm"] == 1.0  # (10 - 5) / 5
    assert np.isnan(s1.loc["Control", "migration_norm"])  # the reference, not an observation


def test_table_does_not_depend_on_input_row_order():
    trials = _trials()
    shuffled = trials.sample(frac=1.0, random_state=np.random.default_rng(0).integers(1 << 31))
    pd.testing.assert_frame_equal(brace_metrics_table(shuffled), brace_metrics_table(trials))


def test_table_missing_column_is_refused():
    with pytest.raises(GaitDataError, match=r"missing column\(s\) \['migration_mm'\]"):
        brace_metrics_table(_trials().drop(columns="migration_mm"))


def test_table_subject_without_control_is_refused_naming_it():
    trials = _trials()
    trials = trials[~((trials["subject"] == "S2") & (trials["brace"] == "Control"))]
    with pytest.raises(GaitDataError, match=r"subject S2: no Control brace trial"):
        brace_metrics_table(trials)


def test_table_zero_fit_force_is_refused_naming_subject_and_trial():
    trials = _trials()
    trials.loc[5, "f0_top_N"] = 0.0
    with pytest.raises(GaitDataError, match=r"subject S2 trial brace_sa: fit force brace_f0_top_N is 0.0 N"):
        brace_metrics_table(trials)


def test_table_two_trials_of_one_brace_are_refused():
    trials = pd.concat([_trials(), _trials().iloc[[1]].assign(trial="brace_sa_2")], ignore_index=True)
    with pytest.raises(GaitDataError, match=r"subject S1 has 2 trials of brace SA"):
        brace_metrics_table(trials)


# --------------------------------------------------------------------------- simulated study


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    """The ten participants of table A.4 (walking shortened to 10 s), read and analysed like the workflow."""
    base = tmp_path_factory.mktemp("brace_metrics")
    ids = write_brace_study(base / "raw", base / "truth", seed=2024, n_participants=10, walking_s=10.0)
    rows, truths = [], {}
    for subject_id in ids:
        subject = load_subject(base / "raw", subject_id, studies=CONFIG["studies"])
        for trial in subject.trials:
            log = read_brace_force(trial.files["brace_force"], **CONFIG["brace_force"])
            peaks = strap_force_peaks(
                log.strap_top_N, log.strap_bottom_N, sampling_rate_hz=log.rate_hz, **CONFIG["filter"]["brace_force"]
            )
            rows.append(
                {
                    "subject": subject_id,
                    "trial": trial.id,
                    "brace": trial.conditions["brace"],
                    "f0_top_N": trial.measurements["brace_f0_top_N"],
                    "f0_bottom_N": trial.measurements["brace_f0_bottom_N"],
                    "migration_mm": trial.measurements["migration_mm"],
                    **peaks,
                }
            )
            truths[subject_id, trial.id] = json.loads((base / "truth" / subject_id / f"{trial.id}.json").read_text())
    return brace_metrics_table(pd.DataFrame(rows)), truths


def test_peaks_equal_the_filtered_truth(simulated):
    table, truths = simulated
    for row in table.itertuples():
        truth = truths[row.subject, row.trial]
        # Same samples and filter; the measured rate differs from 90 Hz by < 1e-5 (time to 0.1 ms), which moves
        # the cut-off by < 1e-4 Hz and the peak by far less than 1e-4 N.
        assert row.peak_top_N == pytest.approx(truth["peak_top_N_filtered"], abs=1e-4)
        assert row.peak_bottom_N == pytest.approx(truth["peak_bottom_N_filtered"], abs=1e-4)


def test_peaks_recover_the_noiseless_truth(simulated):
    table, truths = simulated
    for row in table.itertuples():
        truth = truths[row.subject, row.trial]
        for sensor in ("top", "bottom"):
            clean = truth[f"peak_{sensor}_N_noiseless"]
            # Sensor noise SD at the peak is 0.15 N + 1 % of the force (<= 1.0 N at the largest simulated peaks);
            # the 10 Hz low-pass at 90 Hz keeps about 40 % of it (<= 0.4 N), and the maximum over the broad
            # leg-raise peak is biased upwards by about one filtered SD.  1.5 N is about 4 filtered SDs,
            # plus 0.01 N quantisation; the thesis fits the braces to +-1 N, so the error is below the fit tolerance
            # in practice (see the mean-bias check).
            assert getattr(row, f"peak_{sensor}_N") == pytest.approx(clean, abs=1.5)
    bias = np.mean([r.peak_top_N - truths[r.subject, r.trial]["peak_top_N_noiseless"] for r in table.itertuples()])
    assert (
        0.0 < bias < 1.0
    )  # the noisy maximum lies above the noiseless peak on average, by less than the fit tolerance


def test_normalised_values_are_exact_from_the_truth_inputs(simulated):
    table, truths = simulated
    for row in table.itertuples():
        truth = truths[row.subject, row.trial]
        assert row.f0_top_N == truth["f0_top_N"] and row.migration_mm == truth["migration_mm"]
        assert row.force_top_norm == (row.peak_top_N - truth["f0_top_N"]) / truth["f0_top_N"]
        assert row.force_bottom_norm == (row.peak_bottom_N - truth["f0_bottom_N"]) / truth["f0_bottom_N"]
        assert row.force_top_norm == pytest.approx(truth["force_top_norm_filtered"], abs=1e-5)
        if row.brace == "Control":
            assert np.isnan(row.migration_norm) and truth["migration_norm_expected"] is None
        else:
            m_c = truth["migration_control_mm"]
            assert row.migration_norm == (truth["migration_mm"] - m_c) / m_c
            assert row.migration_norm == pytest.approx(truth["migration_norm_expected"], abs=1e-9)  # JSON: 9 digits


def test_group_pattern_has_the_direction_of_figure_5_8(simulated):
    table, _ = simulated
    means = table.groupby("brace")[["migration_norm", "force_top_norm", "force_bottom_norm"]].mean()
    assert means.loc["PSC", "migration_norm"] < min(
        means.loc["SA", "migration_norm"], means.loc["PPC", "migration_norm"]
    )
    for force in ("force_top_norm", "force_bottom_norm"):
        assert means[force].idxmax() == "PPC"
