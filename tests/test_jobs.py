"""The jobs of the workflow (gaitstats.workflow.jobs): the files each writes, and a subject's job end to end."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from conftest import damage_brace_logs
from gaitstats.workflow import jobs
from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.config import load_config
from gaitstats.manifest import load_subject

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "raw"


@pytest.fixture(scope="module")
def config():
    cfg = load_config(ROOT / "config" / "config.yaml")
    cfg["raw_dir"] = str(TINY)
    cfg["studies"]["continuous_vs_discrete"]["cycles"] = {"first": 0, "count": None}  # tiny trials: 12 cycles
    return cfg


def test_a_brace_trial_writes_signals_and_metrics_only(config):
    trial = load_subject(TINY, "BR01", studies=config["studies"]).trial("brace_sa")
    assert jobs.trial_outputs(trial, config) == {
        "ingest_report": "results/ingest/BR01/brace_sa.json",
        "ingest_signals": "results/ingest/BR01/brace_sa.parquet",
        "ingest_grf": "results/ingest/BR01/brace_sa.grf.parquet",
        "filtered_signals": "results/filtered/BR01/brace_sa.parquet",
        "filtered_grf": "results/filtered/BR01/brace_sa.grf.parquet",
        "metrics": "results/metrics/BR01/brace_sa.csv",
    }


def test_a_gait_trial_of_a_lyapunov_study_also_writes_events_cycles_and_exponent(config):
    trial = load_subject(TINY, "AMP01", studies=config["studies"]).trial("cont_01")
    assert config["studies"]["continuous_vs_discrete"]["lyapunov"]
    out = jobs.trial_outputs(trial, config)
    assert set(out) == {"ingest_report", "ingest_signals", "ingest_grf", "filtered_signals", "filtered_grf",
                        "ingest_markers", "events", "cycles", "cycle_table", "metrics", "spatiotemporal", "lyapunov",
                        "portrait"}
    assert set(jobs.study_inputs(trial, config)) == {"metrics", "cycles", "cycle_table", "lyapunov", "portrait",
                                                     "spatiotemporal"}


def test_a_subjects_job_writes_its_stamp_first_then_each_trial_in_manifest_order(config):
    subject = load_subject(TINY, "BR01", studies=config["studies"])
    files = jobs.subject_outputs(subject, config)
    assert files[0] == "results/validated/BR01.txt"
    trials = [f.split("/")[-1].split(".")[0] for f in files[1:] if f.startswith("results/metrics/")]
    assert trials == [t.id for t in subject.trials]
    assert len(files) == len(set(files))


def test_study_outputs_name_four_tables_per_tested_metric(config):
    subject = load_subject(TINY, "BR01", studies=config["studies"])
    out = jobs.study_outputs("brace", config, list(subject.trials))
    metrics = config["studies"]["brace"]["stats_metrics"]
    assert set(out) == {"metrics"} | {f"stats.{m}.{t}" for m in metrics for t in ("json", "anova", "posthoc",
                                                                                    "shapiro")}
    assert out["stats.migration_norm.posthoc"] == "results/stats/brace/migration_norm.posthoc.csv"


def test_process_trial_products_match_the_declared_files(config):
    subject = load_subject(TINY, "AMP01", studies=config["studies"])
    trial = subject.trial("cont_01")
    with pytest.warns(GaitDataWarning, match="odd count"):   # the tiny trial has 11 usable cycles
        products = jobs.process_trial(subject, trial, config)
    assert set(products) == set(jobs.trial_outputs(trial, config))
    assert products["ingest_report"]["offset_method"] == "sync"   # cont_01 has a sync channel
    assert products["lyapunov"]["n_pairs"] > 0


def test_process_subject_reports_every_bad_file_then_stops(config, tmp_path):
    raw = tmp_path / "raw"
    shutil.copytree(TINY / "BR01", raw / "BR01")
    damage_brace_logs(raw / "BR01")
    subject = load_subject(raw, "BR01", studies=config["studies"])
    done = []
    with pytest.raises(GaitDataError) as err:
        for trial, _ in jobs.process_subject(subject, config):
            done.append(trial.id)
    assert done == ["brace_control", "brace_psc"]          # the good trials are still processed
    lines = str(err.value).splitlines()
    assert len(lines) == 2
    assert "brace_sa.csv.gz: missing column(s) ['strap_top_N']" in lines[0]
    assert "brace_ppc.csv.gz: text in a numeric column at line 3" in lines[1]


def test_check_declared_names_missing_and_extra_files():
    with pytest.raises(RuntimeError, match=r"missing \['b'\], extra \['c'\]"):
        jobs.check_declared(["a", "c"], ["a", "b"], job="process_X")
    jobs.check_declared(["b", "a"], ["a", "b"], job="process_X")
