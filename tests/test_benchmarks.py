"""benchmarks/: how a benchmark judges a goal on a VM whose speed moves (speed.py, bench_pipeline.pair_ratios)."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.fixture(scope="module")
def bench():
    """benchmarks/speed.py and bench_pipeline.py, imported as the scripts import each other."""
    sys.path.insert(0, str(BENCHMARKS))
    try:
        yield importlib.import_module("speed"), importlib.import_module("bench_pipeline")
    finally:
        sys.path.remove(str(BENCHMARKS))


def test_a_goal_is_decided_only_when_every_pair_agrees(bench):
    speed, _ = bench
    assert speed.verdict([0.52, 0.58, 0.6], 0.6) == "met"          # at the bound counts as met
    assert speed.verdict([0.61, 0.7], 0.6) == "not met"
    assert speed.verdict([0.52, 0.81, 0.66], 0.6) == "within the noise"
    assert speed.verdict([0.7], 0.6) == "not met"                  # one pair decides alone


def test_pair_ratios_judge_every_pair_and_measure_the_one_process_spread(bench):
    _, pipeline = bench
    runs = [{"workflow_wall_s": 20.0, "workflow_cpu_s": 39.0, "script_wall_s": 30.0, "script_cpu_s": 30.0},
            {"workflow_wall_s": 21.0, "workflow_cpu_s": 45.0, "script_wall_s": 40.0, "script_cpu_s": 40.0},
            {"workflow_wall_s": 19.0, "workflow_cpu_s": 36.0, "script_wall_s": 32.0, "script_cpu_s": 32.0}]
    out = pipeline.pair_ratios(runs)
    assert out["wall_over_script"] == [0.667, 0.525, 0.594]
    assert out["median_wall_over_script"] == 0.594 and out["meets_goal_wall"] is True
    assert out["verdict_wall"] == "within the noise"       # one pair at 0.667 > 0.6
    assert out["cpu_over_script"] == [1.3, 1.125, 1.125] and out["verdict_cpu"] == "met"
    assert out["one_process_spread"] == pytest.approx(40 / 30 - 1, abs=1e-3)


def test_the_probe_is_recorded_with_what_it_was_next_to(bench):
    speed, _ = bench
    before = len(speed.PROBES)
    seconds = speed.speed_probe("a test", repeats=1)
    assert seconds > 0 and speed.PROBES[before:] == [("a test", round(seconds, 4))]
    summary = speed.noise_summary()
    assert summary["fastest_s"] <= round(seconds, 4) <= summary["slowest_s"]
    assert summary["spread"] == pytest.approx(summary["slowest_s"] / summary["fastest_s"] - 1, abs=1e-3)
