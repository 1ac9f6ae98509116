"""benchmarks/: how a benchmark judges a goal on a VM whose speed moves (speed.py), and bench_kantz's comparison."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.fixture(scope="module")
def speed():
    """benchmarks/speed.py, imported as the scripts import it."""
    sys.path.insert(0, str(BENCHMARKS))
    try:
        yield importlib.import_module("speed")
    finally:
        sys.path.remove(str(BENCHMARKS))


def test_a_goal_is_decided_only_when_every_pair_agrees(speed):
    assert speed.verdict([0.52, 0.58, 0.6], 0.6) == "met"          # at the bound counts as met
    assert speed.verdict([0.61, 0.7], 0.6) == "not met"
    assert speed.verdict([0.52, 0.81, 0.66], 0.6) == "within the noise"
    assert speed.verdict([0.7], 0.6) == "not met"                  # one pair decides alone


def test_the_probe_is_recorded_with_what_it_was_next_to(speed):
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
