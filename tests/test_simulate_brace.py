"""Simulated knee-brace study (gaitstats.simulate.brace)."""

import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from gaitstats.config import load_config
from gaitstats.manifest import subject_problems
from gaitstats.simulate.brace import BRACES, load_participants, study_participants, write_brace_study

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "src" / "gaitstats" / "schemas" / "subject.schema.yaml").read_text())
STUDIES = load_config(ROOT / "config" / "config.yaml")["studies"]
WALKING_S = 10.0  # shortest allowed bout keeps the test fast; the format does not depend on it


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    base = tmp_path_factory.mktemp("brace_sim")
    ids = write_brace_study(base / "raw", base / "truth", seed=7, n_participants=2, walking_s=WALKING_S)
    return base, ids


def test_returns_table_a4_subject_ids(study):
    _, ids = study
    assert ids == ["BR01", "BR02"]


def test_regeneration_is_byte_identical(study, tmp_path):
    base, _ = study
    write_brace_study(tmp_path / "raw", tmp_path / "truth", seed=7, n_participants=2, walking_s=WALKING_S)
    for part in ("raw", "truth"):
        first, again = _files(base / part), _files(tmp_path / part)
        assert list(first) == list(again)
        assert first == again


def test_other_seed_gives_other_signals(study, tmp_path):
    base, _ = study
    write_brace_study(tmp_path / "raw", tmp_path / "truth", seed=8, n_participants=1, walking_s=WALKING_S)
    rel = "BR01/brace/brace_sa.csv.gz"
    assert (tmp_path / "raw" / rel).read_bytes() != (base / "raw" / rel).read_bytes()


def test_participant_does_not_depend_on_study_size(study, tmp_path):
    base, _ = study
    write_brace_study(tmp_path / "raw", tmp_path / "truth", seed=7, n_participants=1, walking_s=WALKING_S)
    assert _files(tmp_path / "raw" / "BR01") == _files(base / "raw" / "BR01")


def test_subject_yaml_follows_schema(study):
    base, ids = study
    validator = jsonschema.Draft202012Validator(SCHEMA)
    for subject in ids:
        data = yaml.safe_load((base / "raw" / subject / "subject.yaml").read_text())
        assert [e.message for e in validator.iter_errors(data)] == []


def test_subject_folder_passes_layout_checks_with_config_studies(study):
    base, ids = study
    for subject in ids:
        assert subject_problems(base / "raw" / subject, studies=STUDIES) == []


def test_manifest_has_one_brace_trial_per_brace_with_measurements(study):
    base, _ = study
    data = yaml.safe_load((base / "raw" / "BR01" / "subject.yaml").read_text())
    assert data["simulated"] is True and data["group"] == "able-bodied" and data["device_side"] == "right"
    assert [t["conditions"]["brace"] for t in data["trials"]] == list(BRACES)
    for trial in data["trials"]:
        assert trial["study"] == "brace"
        assert trial["files"] == {"brace_force": f"brace/{trial['id']}.csv.gz"}
        assert set(trial["measurements"]) == {"brace_f0_top_N", "brace_f0_bottom_N", "migration_mm"}


def test_subject_yaml_carries_table_a4_values(study):
    base, _ = study
    data = yaml.safe_load((base / "raw" / "BR02" / "subject.yaml").read_text())
    # table A.4, participant 2: 51.0 kg, 164.0 cm, 28 years, knee width 9.3 cm, female
    assert (data["mass_kg"], data["height_m"], data["age_years"], data["knee_width_m"], data["sex"]) == (
        51.0,
        1.64,
        28,
        0.093,
        "F",
    )


def test_constrained_braces_fitted_within_1_N_and_control_lower(study):
    base, _ = study
    for trial_file in ("BR01", "BR02"):
        m = {
            t["conditions"]["brace"]: t["measurements"]
            for t in yaml.safe_load((base / "raw" / trial_file / "subject.yaml").read_text())["trials"]
        }
        for key in ("brace_f0_top_N", "brace_f0_bottom_N"):
            constrained = [m[b][key] for b in ("SA", "PPC", "PSC")]
            assert max(constrained) - min(constrained) <= 1.0 + 1e-9  # thesis §5.4.1 fit tolerance
            assert 10.0 <= min(constrained) and max(constrained) <= 40.0
            assert m["Control"][key] < min(constrained)


def test_truth_records_the_shortened_walking_bout_and_seed(study):
    base, _ = study
    truth = json.loads((base / "truth" / "BR01" / "brace_ppc.json").read_text())
    assert truth["walking_s"] == WALKING_S and truth["walking_s_thesis"] == 420.0
    assert truth["seed"] == {"entropy": 7, "spawn_key": [1, 2, 2]}
    start, end = truth["phases_s"]["walking"]
    assert end - start == pytest.approx(WALKING_S)
    assert truth["migration_norm_expected"] == pytest.approx(
        (truth["migration_mm"] - truth["migration_control_mm"]) / truth["migration_control_mm"], abs=1e-9
    )


def test_control_truth_has_no_normalised_migration(study):
    base, _ = study
    assert json.loads((base / "truth" / "BR01" / "brace_control.json").read_text())["migration_norm_expected"] is None


@pytest.mark.parametrize("trial", ["brace_control", "brace_sa", "brace_ppc", "brace_psc"])
def test_noiseless_peak_is_the_target_load_plus_at_most_the_drift(study, trial):
    base, _ = study
    truth = json.loads((base / "truth" / "BR02" / f"{trial}.json").read_text())
    # The largest leg raise adds F*_target * f0 to f0; walking adds at most 75 % of that; the linear
    # drift adds between min(drift, 0) and max(drift, 0).  1e-3 covers the raise peak falling between
    # two samples (relative loss < 1e-4) and the 9-digit rounding of the JSON.
    for sensor in ("top", "bottom"):
        target, drift = truth[f"force_{sensor}_norm_target"], truth[f"drift_{sensor}_N"] / truth[f"f0_{sensor}_N"]
        got = truth[f"force_{sensor}_norm_noiseless"]
        assert target + min(drift, 0.0) - 1e-3 <= got <= target + max(drift, 0.0) + 1e-3


def test_study_participants_beyond_ten_stay_in_table_a4_ranges():
    table = load_participants()
    extra = study_participants(30, seed=3)[10:]
    assert [p["subject"] for p in extra[:2]] == ["BR11", "BR12"]
    for key in ("height_m", "mass_kg", "age_years", "knee_width_m"):
        lo, hi = min(p[key] for p in table), max(p[key] for p in table)
        assert all(lo <= p[key] <= hi for p in extra), key
    assert study_participants(30, seed=3) == study_participants(30, seed=3)
    assert study_participants(12, seed=3)[:12] == study_participants(30, seed=3)[:12]


def test_first_ten_participants_are_table_a4():
    assert study_participants(10, seed=0) == load_participants()
    assert len(load_participants()) == 10


@pytest.mark.parametrize("kwargs", [{"n_participants": 0}, {"walking_s": 5.0}])
def test_bad_arguments_are_refused(tmp_path, kwargs):
    with pytest.raises(ValueError, match="n_participants|walking_s"):
        write_brace_study(tmp_path / "raw", tmp_path / "truth", seed=1, **kwargs)
