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


HENON = Path(__file__).resolve().parents[2] / "shared" / "reference" / "kantz" / "henon"


@pytest.mark.skipif(not (HENON / "lyap_k.out").exists(),
                    reason=f"TISEAN reference output {HENON / 'lyap_k.out'} is absent (../shared is not checked out)")
@pytest.mark.parametrize("altered", [False, True], ids=["as TISEAN wrote it", "one count altered"])
def test_bench_kantz_compares_a_lyap_k_output_with_the_kernel_block_by_block(tmp_path, altered):
    """--tisean: the output of a lyap_k run (here TISEAN's own reference file, handed back by a stand-in
    binary) against the kernel's table on the same series: every count, and S to its printed digits."""
    sys.path.insert(0, str(BENCHMARKS))
    try:
        kantz = importlib.import_module("bench_kantz")
    finally:
        sys.path.remove(str(BENCHMARKS))
    from gaitstats.nonlinear import kantz_stretching, lyap_k_radii

    reference = (HENON / "lyap_k.out").read_text()
    if altered:
        reference = reference.replace("\n3 -6.300264e+00 3504\n", "\n3 -6.300264e+00 3503\n", 1)
    (tmp_path / "lyap_k.out").write_text(reference)
    binary = tmp_path / "lyap_k"
    binary.write_text('#!/bin/sh\nwhile [ $# -gt 0 ]; do [ "$1" = -o ] && out=$2; shift; done\n'
                      f'cp {tmp_path / "lyap_k.out"} "$out"\n')
    binary.chmod(0o755)
    x = kantz.henon_x(5000)   # the series of input.dat
    options = {**kantz.OPTIONS, "dim_max": 4}   # the reference run's -M4
    table = kantz_stretching(x, radii=lyap_k_radii(x), **options)
    here = kantz.tisean_here(binary, x, table, 1, tmp_path)
    assert here["blocks"] == 15 and len(here["tisean_runs_s"]) == 1
    assert here["counts_identical"] is (not altered)
    assert here["max_abs_dS_vs_printed"] <= 5e-7   # 7 printed digits of |S| < 10
