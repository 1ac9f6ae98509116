"""Per-subject and per-trial settings, study requirements and the run's failure summary (issue #31)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest

from gaitstats.config import load_config, trial_config
from gaitstats.errors import GaitDataError
from gaitstats.manifest import merged_settings
from gaitstats.workflow.checks import requirement_problems
from gaitstats.workflow.joblog import failure_summary

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def config():
    return load_config(ROOT / "config" / "config.yaml")


def test_a_trials_settings_override_the_subjects_which_override_the_config(config):
    settings = merged_settings({"events": {"source": "auto"}, "markers": {"preset": "bts"}},
                               {"events": {"source": "markers"}, "analysed_side": "left"})
    out = trial_config(config, settings, source="raw/X/subject.yaml, trial walk")
    assert out["events"]["source"] == "markers" and out["markers"]["preset"] == "bts"
    assert out["events"]["min_contact_s"] == config["events"]["min_contact_s"]   # the rest of the section kept
    assert config["events"]["source"] == "force" and config["markers"]["preset"] == "auto"   # not modified


def test_a_bad_setting_is_refused_naming_the_subject_file_and_the_field(config):
    with pytest.raises(GaitDataError, match=r"raw/X/subject.yaml, trial walk settings .*events.source"):
        trial_config(config, {"events": {"source": "belts"}}, source="raw/X/subject.yaml, trial walk")


def _trial(study="walk", files=None):
    return SimpleNamespace(study=study, id="walk", files=files or {"c3d": Path("raw/X/c3d/walk.c3d")})


def test_a_study_requirement_the_trial_lacks_is_one_line_naming_the_file_and_why(config):
    cfg = dict(config, studies={"walk": {"requires": ["ankle_angle", "ankle_power", "grf", "heel_markers"]}})
    signals = pd.DataFrame({"time_s": [0.0], "side": ["left"]})
    markers = pd.DataFrame({"time_s": [0.0], "left_heel_x_m": [0.0]})
    report = {"kinematics": "absent: no model outputs in the file (walk.c3d: POINT:ANGLES lists none)",
              "markers": {"preset": "plug_in_gait"}}
    problems = requirement_problems(_trial(), cfg, signals=signals, has_force=True, foot_markers=markers,
                                    report=report)
    assert len(problems) == 3
    assert all(p.startswith("raw/X/c3d/walk.c3d: study 'walk' requires ") for p in problems)
    assert "ankle_angle" in problems[0] and "no model outputs" in problems[0]
    assert "heel_markers" in problems[2] and "markers.map" in problems[2]


def test_a_power_counts_as_given_when_moment_and_velocity_are(config):
    cfg = dict(config, studies={"walk": {"requires": ["ankle_power"]}})
    signals = pd.DataFrame({"time_s": [0.0], "ankle_moment_Nm": [1.0], "ankle_velocity_rad_s": [0.1]})
    assert requirement_problems(_trial(), cfg, signals=signals, has_force=False,
                                foot_markers=pd.DataFrame({"time_s": []}), report={}) == []


def test_the_failure_summary_names_each_failed_subject_with_its_first_error(tmp_path):
    logs = tmp_path / "results" / "logs" / "process_subject"
    logs.mkdir(parents=True)
    (logs / "QTM01.log").write_text("UserWarning: something\nerror: raw/QTM01/c3d/w.c3d: no plates\nerror: more\n")
    (logs / "OLD01.log").write_text("error: an old failure of a job that did not run this time\n")
    run_log = tmp_path / "run.log"
    run_log.write_text("[Fri Dec 25]\nError in rule process_QTM01:\n    jobid: 3\nError in rule analyse_walk:\n")
    text = failure_summary(run_log, tmp_path)
    assert "subject QTM01: raw/QTM01/c3d/w.c3d: no plates" in text
    assert "study walk: failed; see" in text and "OLD01" not in text
    assert failure_summary(tmp_path / "missing.log", tmp_path) == ""
