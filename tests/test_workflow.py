"""The Snakemake workflow on a temporary copy of the tiny simulated dataset (tests/data/raw).

One full run is shared by the tests of this module (module-scoped fixture); each test
checks one promise: lint, dry run, outputs, a headline number against the simulator's
ground truth, raw/ untouched, a broken subject.yaml stopping the parse with a clear
message, and an added subject re-running only its own jobs and the group jobs.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import time
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from conftest import copy_workflow as _copy_workflow
from conftest import damage_brace_logs
from conftest import result_files as _result_files
from conftest import run_snakemake

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "raw"
TRUTH = ROOT / "tests" / "data" / "truth_tiny"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")

pytestmark = pytest.mark.slow


def _snakemake(workdir: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    return run_snakemake(workdir, *args, check=check)


def _checksums(folder: Path) -> dict[str, str]:
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def run(tiny_run):
    return tiny_run


def test_lint_is_clean_but_for_the_conda_notice(tmp_path):
    work = _copy_workflow(tmp_path / "wf", TINY)
    proc = _snakemake(work, "--lint", check=False)
    text = proc.stdout + proc.stderr
    problems = [line for line in text.splitlines() if line.startswith("    * ") and "conda" not in line.lower()]
    assert problems == [], text


def test_dry_run_lists_one_job_per_subject_and_per_study(tmp_path):
    work = _copy_workflow(tmp_path / "wf", TINY)
    out = _snakemake(work, "-n", "--quiet", "rules").stdout
    jobs = {line.split()[0]: int(line.split()[1]) for line in out.splitlines()
            if len(line.split()) == 2 and line.split()[1].isdigit()}
    subjects = {f"process_{s}": 1 for s in ("AMP01", "BR01", "BR02")}
    studies = {f"analyse_{s}": 1 for s in ("brace", "continuous_vs_discrete")}   # tables, statistics, figures
    figures = {f"render_{name}": 1 for name in ("fig3_1_ankle_impedance_by_set",          # no study data:
                                                "fig3_5_continuous_parameter_functions",  # a job each
                                                "fig4_2_slope_basis_and_weights",
                                                "figA_2_joint_parameters_across_slopes")}
    total = jobs.pop("total")
    assert jobs == {**subjects, **studies, **figures, "write_provenance": 1, "evaluate_findings": 1,
                    "derive_impedance": 1, "all": 1}
    assert total == sum(jobs.values())


def test_full_run_writes_tables_and_figures(run):
    work, _ = run
    results = work / "results"
    for path in ("metrics/continuous_vs_discrete.csv", "curves/continuous_vs_discrete.csv",
                 "lyapunov/continuous_vs_discrete.csv", "metrics/brace.csv",
                 "stats/brace/migration_norm.json", "figures/fig3_9_ankle_phase_portrait.pdf",
                 "figures/fig3_9_ankle_phase_portrait.png", "figures/fig5_8_brace_forces_and_migration.pdf",
                 "figures/fig3_1_ankle_impedance_by_set.pdf", "provenance.json", "metrics/provenance.json",
                 "stats/provenance.json", "figures/provenance.json"):
        assert (results / path).is_file(), path


def test_peak_push_off_power_matches_the_simulated_law(run):
    """Headline number: mean peak ankle push-off power vs the generating law (ground truth)."""
    work, _ = run
    metrics = pd.read_csv(work / "results" / "metrics" / "continuous_vs_discrete.csv")
    for trial in ("cont_01", "disc_01"):
        truth = json.loads((TRUTH / "AMP01" / f"{trial}.json").read_text())
        true_peaks = [c["peak_ankle_power_W_per_kg"] for c in truth["controller"]["cycles"]]
        row = metrics[(metrics["trial"] == trial) & (metrics["metric"] == "peak_ankle_power_W_per_kg")]
        # the 20 Hz zero-lag filter and the 200 Hz log leave the peak within 5 % of the law's value
        assert row["mean"].iloc[0] == pytest.approx(sum(true_peaks) / len(true_peaks), rel=0.05)


def test_each_results_folder_records_its_files_and_the_raw_inputs(run):
    work, before = run
    record = json.loads((work / "results" / "metrics" / "provenance.json").read_text())
    assert "results/metrics/brace.csv" in record["outputs_sha256"]
    assert {k.removeprefix("raw/") for k in record["inputs_sha256"]} == set(before) - {"README.md"}
    assert len(record["config_sha256"]) == 64


def test_report_shows_each_figure_and_fills_every_caption(run, tmp_path):
    """`snakemake --report` (README): self-contained HTML, captions filled from the jobs' params."""
    work, _ = run
    report = tmp_path / "report.html"
    _snakemake(work, "--report", str(report))
    html = report.read_text(encoding="utf-8", errors="replace")
    assert "Toe-off Lyapunov exponents of study continuous_vs_discrete" in html
    assert "Study brace, the metric and table named in the labels: Shapiro-Wilk per condition" in html
    assert "of study  (" not in html and "Study , the" not in html   # no caption with an empty field
    for png in (work / "results" / "figures").glob("*.png"):
        assert png.name in html


def test_brace_stats_with_two_subjects_are_not_computed(run):
    work, _ = run
    summary = json.loads((work / "results" / "stats" / "brace" / "migration_norm.json").read_text())
    assert summary["anova"]["status"].startswith("not computed")
    assert summary["anova"]["f"] is None


def test_raw_folder_is_unchanged_by_a_run(run):
    work, before = run
    assert _checksums(work / "raw") == before


def test_broken_subject_yaml_stops_the_dry_run_naming_file_and_field(tmp_path):
    work = _copy_workflow(tmp_path / "wf", TINY)
    path = work / "raw" / "BR01" / "subject.yaml"
    data = yaml.safe_load(path.read_text())
    data["mass_kg"] = -3
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    proc = _snakemake(work, "-n", check=False)
    assert proc.returncode != 0
    assert "raw/BR01/subject.yaml: field mass_kg: expected a number > 10" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_subject_with_two_damaged_files_names_both_and_no_traceback(tmp_path):
    """A subject's job reads every raw file once; it reports each bad file, not only the first."""
    work = _copy_workflow(tmp_path / "wf", TINY)
    damage_brace_logs(work / "raw" / "BR01")
    proc = _snakemake(work, "--cores", "2", "results/validated/BR01.txt", check=False)
    assert proc.returncode != 0
    log = (work / "results" / "logs" / "process_subject" / "BR01.log").read_text()
    for text in (proc.stderr, log):
        assert "raw/BR01/brace/brace_sa.csv.gz" in text and "strap_tip_N" in text
        assert "raw/BR01/brace/brace_ppc.csv.gz" in text and "line 3" in text
    assert "Traceback" not in proc.stderr
    assert not (work / "results" / "validated" / "BR01.txt").exists()


def test_added_subject_reruns_only_its_jobs_and_the_group_jobs(run):
    work, _ = run
    shutil.copytree(work / "raw" / "BR02", work / "raw" / "BR03")
    path = work / "raw" / "BR03" / "subject.yaml"
    path.write_text(path.read_text().replace("id: BR02", "id: BR03"))
    try:
        out = _snakemake(work, "-n", "--quiet", "rules").stdout
    finally:
        shutil.rmtree(work / "raw" / "BR03")
    jobs = {line.split()[0]: int(line.split()[1]) for line in out.splitlines()
            if len(line.split()) == 2 and line.split()[1].isdigit()}
    jobs.pop("total")
    assert jobs == {"process_BR03": 1,                              # the new subject's one job
                    "analyse_brace": 1,                             # its study's tables, statistics, figure
                    "write_provenance": 1,                          # raw inputs and tables changed
                    "evaluate_findings": 1,                         # the brace tables changed
                    "all": 1}


def test_a_config_change_reruns_exactly_the_jobs_that_read_it(tmp_path):
    """Editing config/config.yaml must not leave stale results: each job's settings are its params."""
    work = _copy_workflow(tmp_path / "wf", TINY)
    target = "results/metrics/brace.csv"
    _snakemake(work, "--cores", "2", target)
    path = work / "config" / "config.yaml"
    original = yaml.safe_load(path.read_text())

    def planned(change):
        config = yaml.safe_load(yaml.safe_dump(original))
        change(config)
        path.write_text(yaml.safe_dump(config, sort_keys=False))
        out = _snakemake(work, target, "-n", "--quiet", "rules").stdout
        return {line.split()[0] for line in out.splitlines()
                if len(line.split()) == 2 and line.split()[1].isdigit()} - {"total"}

    assert planned(lambda c: None) == set()
    assert planned(lambda c: c["stats"].update(alpha=0.01)) == {"analyse_brace"}
    assert planned(lambda c: c["filter"]["brace_force"].update(cutoff_hz=8.0)) == {
        "process_BR01", "process_BR02", "analyse_brace"}
    # another study's settings: nothing the brace table needs
    assert planned(lambda c: c["studies"]["continuous_vs_discrete"].update(lyapunov=False)) == set()


def test_killed_run_resumes_and_equals_a_clean_run(run, tmp_path):
    """Interrupt a run mid-way (Ctrl-C), run again: it completes, and every table equals a clean run's.

    The clean run is the session's shared run in another folder, so this also shows that two
    runs give byte-identical tables, JSON and figure data (the CSV behind each figure; PDF and
    PNG bytes are not compared).  After a SIGKILL, Snakemake's lock stays behind:
    `snakemake --unlock` first, as README says.
    """
    clean, _ = run
    work = _copy_workflow(tmp_path / "wf", TINY)
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.Popen([str(SNAKEMAKE), "--cores", "2"], cwd=work, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        start = time.monotonic()
        while time.monotonic() - start < 300 and proc.poll() is None:
            if len(list((work / "results").glob("filtered/*/*.parquet"))) >= 4:
                break
            time.sleep(0.1)
        assert proc.poll() is None, "the run finished before it could be interrupted"
        os.killpg(proc.pid, signal.SIGINT)   # Ctrl-C: snakemake and its running jobs, mid-way
        proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    _snakemake(work, "--cores", "2")        # the default profile re-runs incomplete jobs
    compared = (".csv", ".gz", ".json", ".txt", ".parquet")
    resumed = {k: v for k, v in _result_files(work / "results").items() if k.endswith(compared)}
    reference = {k: v for k, v in _result_files(clean / "results").items() if k.endswith(compared)}
    assert sorted(resumed) == sorted(reference)
    assert [name for name in resumed if resumed[name] != reference[name]] == []
