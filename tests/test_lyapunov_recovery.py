"""End-to-end recovery of the simulator's toe-off Lyapunov rates (thesis §3.3.4).

The real pipeline steps (``ingest_trial -> filter_trial -> detect_trial_events ->
normalize_trial_cycles -> estimate_trial_lyapunov``) run on the bundled ``raw/AMP01``
trials ``disc_01`` (true rate -0.0428 per cycle) and ``cont_01`` (-0.1059), with
``config/config.yaml``.  The truth is ``tests/data/truth/AMP01/<trial>.json``.

What limits the recovery (measured on these trials and over 65 further simulator seeds):

* The toe-off layer and the OLS interval are sound: fitted to the simulator's own toe-off
  states the interval covers the true rate in 92-94 % of seeds, with no bias.
* Detecting toe-off where the belt force falls below 10 % BW (thesis §2.1) dates it
  0.8-1.0 ms late, with 0.3 ms jitter.  The ankle decelerates at about 63 rad/s^2 there,
  so the jitter adds about 0.018 rad/s of noise to the velocity, 3 times the simulator's
  state noise.  This is part of the thesis's definition; the interval widens with it.
* The clock offset between the controller log and the C3D is about 7 ms too large, in
  every seed: heel strikes are matched, and the controller dates heel strike 10 ms late
  plus up to one 5 ms sample, while the belt's load onset comes 5-9 ms late.  With a sync
  channel (cont_01) ``ingest_trial`` replaces the exact sync offset (within 0.02 ms) by
  this biased heel-strike offset.  Sampling the log 7 ms late moves the toe-off velocity
  by about 0.45 rad/s, and by 0.03-0.05 rad/s more or less from cycle to cycle.  That
  doubles the spread of the estimate across seeds (discrete 0.0017 -> 0.0032 per cycle)
  and is what moved disc_01 to -0.0385 [-0.0422, -0.0349], just missing -0.0428.

Without a sync pulse the pipeline now refines the heel-strike offset by matching the
controller's ankle angle against the marker ankle angle (``gaitstats.signals.alignment.
refine_offset_by_signal``), which removes that bias; with a sync pulse the pulse offset is
used as exact.  The same pipeline run with the true offset checks every later step.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gaitstats.workflow import steps as P
from gaitstats.config import load_config
from gaitstats.manifest import load_subject

ROOT = Path(__file__).resolve().parents[1]
RAW = ROOT / "raw"
TRUTH = ROOT / "tests" / "data" / "truth"
TRIALS = ("disc_01", "cont_01")
#: Largest accepted |estimate - true rate|, 1/gait cycle.  About 1.5 times the spread of
#: the estimate across simulator seeds for the continuous trial with the clocks aligned
#: (0.0038; discrete 0.0017); the two true rates are 0.063 apart.
RATE_TOLERANCE_PER_CYCLE = 0.006
#: Largest accepted clock-offset error, s (the sync pulse gives 0.02 ms, heel strikes 7 ms).
OFFSET_TOLERANCE_S = 0.001


def _downstream(subject, trial, config, signals, grf, report):
    filtered, filtered_grf = P.filter_trial(signals, grf, report, config)
    events = P.detect_trial_events(filtered, filtered_grf, report, config)
    cycles, table = P.normalize_trial_cycles(filtered, filtered_grf, events, report, config)
    summary, _ = P.estimate_trial_lyapunov(subject, trial, config, signals=filtered, cycles=cycles,
                                           cycle_table=table)
    return summary


@pytest.fixture(scope="module")
def runs():
    """Per trial: the truth, the ingest report, and the summaries with the pipeline's and the true offset."""
    if not (RAW / "AMP01").is_dir():
        pytest.skip(f"bundled simulated data not found at {RAW / 'AMP01'}")
    config = load_config(ROOT / "config" / "config.yaml")
    subject = load_subject(RAW, "AMP01", studies=config["studies"])
    out = {}
    for trial_id in TRIALS:
        truth = json.loads((TRUTH / "AMP01" / f"{trial_id}.json").read_text())
        trial = subject.trial(trial_id)
        signals, grf, report, _ = P.ingest_trial(subject, trial, config)
        as_run = _downstream(subject, trial, config, signals, grf, report)
        aligned_signals = signals.copy()
        # put the log on the capture clock with the simulator's offset instead of the estimate
        aligned_signals["time_s"] += report["time_offset_s"] - truth["controller"]["time_offset_s"]
        aligned = _downstream(subject, trial, config, aligned_signals, grf, report)
        out[trial_id] = {"truth": truth, "report": report, "as_run": as_run, "aligned": aligned}
    return out


def _check_recovery(summary, truth):
    rate = truth["lyapunov"]["rate_per_cycle"]
    low, high = summary["ci95_low"], summary["ci95_high"]
    estimate = summary["exponent_per_cycle"]
    assert summary["n_pairs"] == 15 and summary["fit_window"] == [0, 14]
    assert summary["cycles"] == [c["cycle"] for c in truth["analysed_cycles"]]
    assert low <= rate <= high, f"true rate {rate} outside the reported CI [{low:.4f}, {high:.4f}]"
    assert abs(estimate - rate) <= RATE_TOLERANCE_PER_CYCLE, f"estimate {estimate:.4f} vs true {rate}"


@pytest.mark.parametrize("trial_id", ["disc_01", "cont_01"])   # cont_01: sync pulse; disc_01: heel strikes + ankle angle
def test_clock_offset_matches_truth(runs, trial_id):
    run = runs[trial_id]
    found, true = run["report"]["time_offset_s"], run["truth"]["controller"]["time_offset_s"]
    assert found == pytest.approx(true, abs=OFFSET_TOLERANCE_S), f"offset error {(found - true) * 1e3:.2f} ms"


@pytest.mark.parametrize("trial_id", ["disc_01", "cont_01"])
def test_pipeline_recovers_true_rate(runs, trial_id):
    """The real pipeline, clock offset as it estimates it."""
    _check_recovery(runs[trial_id]["as_run"], runs[trial_id]["truth"])


@pytest.mark.parametrize("trial_id", TRIALS)
def test_pipeline_recovers_true_rate_with_aligned_clocks(runs, trial_id):
    """Events, filter, toe-off points and the fit recover the rate once the clocks agree."""
    _check_recovery(runs[trial_id]["aligned"], runs[trial_id]["truth"])


def test_continuous_converges_faster_than_discrete(runs):
    """Thesis §3.3.4: the continuous scheme's exponent is the more negative."""
    disc, cont = runs["disc_01"]["as_run"], runs["cont_01"]["as_run"]
    assert cont["ci95_high"] < disc["ci95_low"]
