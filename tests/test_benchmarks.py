"""benchmarks/: the lab benchmark's arithmetic and a tiny run of it, how bench_figures judges a goal on a VM whose
speed moves (speed.py), and bench_kantz's comparison.  Speed targets live in the benchmarks, never here."""

from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _script(name: str):
    """A module of benchmarks/, imported as the scripts import each other."""
    sys.path.insert(0, str(BENCHMARKS))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(str(BENCHMARKS))


@pytest.fixture(scope="module")
def speed():
    """benchmarks/speed.py."""
    return _script("speed")


@pytest.fixture(scope="module")
def lab():
    """benchmarks/bench_lab.py."""
    return _script("bench_lab")


#: The columns of a Snakemake ``benchmark:`` file.
SNAKEMAKE_COLUMNS = ("s", "h:m:s", "max_rss", "max_vms", "max_uss", "max_pss", "io_in", "io_out", "mean_load",
                     "cpu_time")


def _benchmark_file(path: Path, s: float, max_rss, cpu_time) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    row = (s, "0:00:01", max_rss, 500.0, 90.0, 95.0, 1.0, 2.0, 99.0, cpu_time)
    path.write_text("\t".join(SNAKEMAKE_COLUMNS) + "\n" + "\t".join(map(str, row)) + "\n")


def test_lab_overhead_is_the_wall_beyond_the_jobs_packed_on_every_core(lab, tmp_path):
    """Two cores: one runs a 3-s then a 5-s job, the other an 8-s one, between 1 s of start and 1 s of exit.
    Wall 10 s; the jobs alone would fill both cores for (3 + 5 + 8) / 2 = 8 s: 2 s of overhead, 0.2 of the wall."""
    bench = tmp_path / "results" / "benchmarks"
    _benchmark_file(bench / "process_subject" / "AMP01.tsv", 3.0, 210.5, 2.9)
    _benchmark_file(bench / "process_subject" / "AB02.tsv", 5.0, 230.0, "NA")   # shorter than Snakemake's first sample
    _benchmark_file(bench / "analyse_study" / "slopes.tsv", 8.0, 300.25, 7.5)
    records = lab.job_records(tmp_path)
    assert records["process_subject"]["AB02"]["cpu_time"] is None and records["analyse_study"]["slopes"]["s"] == 8.0
    out = lab.overhead(10.0, records, cores=2)
    assert out["sum_job_s"] == 16.0 and out["ideal_wall_s"] == 8.0
    assert out["overhead_s"] == 2.0 and out["fraction"] == 0.2
    assert out["sum_job_cpu_time_s"] == pytest.approx(10.4) and out["jobs_without_cpu_time"] == 1
    assert lab.overhead(17.0, records, cores=1)["fraction"] == pytest.approx(1 / 17, abs=1e-4)   # one core: 16 s of jobs
    peaks = lab.peak_memory(records)
    assert peaks["process_subject"] == {"max_rss_mb": 230.0, "job": "AB02", "jobs": 2}


def test_lab_science_is_a_subjects_job_time_per_trial_over_each_trials_floor(lab):
    """A 4-s job of 2 trials is 2 s a trial: 4x a trial whose floor is 0.5 s, 2x one of 1 s."""
    records = {"process_subject": {"AMP01": {"s": 4.0}, "AB02": {"s": 3.0}}}
    floor = {"AMP01/a": {"s": 0.5}, "AMP01/b": {"s": 1.0}, "AB02/c": {"s": 1.0}}
    out = lab.science(records, floor, {"AMP01": ["a", "b"], "AB02": ["c"]})
    assert out["subjects"]["AMP01"]["per_trial_s"] == 2.0
    assert (out["subjects"]["AMP01"]["ratio_max"], out["subjects"]["AMP01"]["ratio_min"]) == (4.0, 2.0)
    assert out["median_ratio"] == 3.0 and out["max_ratio"] == 4.0 and out["trials"] == 3
    memory = lab.memory({"process_subject": {"max_rss_mb": 200.0}}, {"process_subject": {"max_rss_mb": 250.0}},
                        (5, 20))
    assert memory["kinds"]["process_subject"]["growth"] == 1.25


@pytest.mark.slow
def test_bench_lab_on_a_tiny_study_reports_the_four_figures_with_their_verdicts(lab, tmp_path):
    """2 subjects x 8 trials of 10 s, one cold run at --cores 2 (no impedance fits, no demo), a third subject added."""
    out = tmp_path / "lab.json"
    lab.main(["--subjects", "2", "--seconds", "10", "--cores", "2", "--sizes", "2", "2", "--no-demo",
              "--no-impedance", "--floor-repeats", "1", "--work", str(tmp_path / "work"), "--out", str(out)])
    report = json.loads(out.read_text())
    assert set(report["goals"]) == {"overhead", "science", "add_subject", "memory"}
    assert all(goal["verdict"] in ("met", "not met") for goal in report["goals"].values())
    assert report["study"]["trials"] == 16 and report["floor"]["channels_match_pipeline"]
    assert set(report["science"]["subjects"]) == {"AMP01", "AB02"}
    assert report["add_subject"]["subject"] == "AMP03" and "process_subject/AMP03" in report["add_subject"]["jobs_run_s"]
    assert {"process_subject", "analyse_study", "render_figures"} <= set(report["memory"]["kinds"])
    assert report["cold"][0]["overhead"]["jobs"] == sum(len(v) for v in report["cold"][0]["records"].values())
    assert report["machine"]["cpu_model"] and report["machine"]["snakemake"]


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
