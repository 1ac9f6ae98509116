"""Subject discovery and metadata checks (gaitstats.manifest)."""

from pathlib import Path

import pytest
import yaml

from gaitstats.errors import GaitDataError
from gaitstats.config import check_config, load_config
from gaitstats.manifest import find_subjects, find_trials, load_subject, subject_folders

ROOT = Path(__file__).resolve().parents[1]
CONFIG = load_config(ROOT / "config" / "config.yaml")
STUDIES = CONFIG["studies"]


def _subject(**overrides):
    data = {
        "format": "gaitstats-raw/1",
        "id": "S01",
        "sex": "F",
        "age_years": 30,
        "height_m": 1.64,
        "mass_kg": 66.0,
        "group": "able-bodied",
        "device_side": "right",
        "knee_width_m": 0.1,
        "notes": "",
        "trials": [
            {
                "id": "brace_sa",
                "study": "brace",
                "conditions": {"brace": "SA"},
                "files": {"brace_force": "brace/brace_sa.csv"},
                "measurements": {"brace_f0_top_N": 20.0, "brace_f0_bottom_N": 18.0, "migration_mm": 9.0},
            }
        ],
    }
    data.update(overrides)
    return data


def _write(raw: Path, data: dict, folder: str | None = None) -> Path:
    sub = raw / (folder or data["id"])
    (sub / "brace").mkdir(parents=True, exist_ok=True)
    (sub / "brace" / "brace_sa.csv").write_text("time_s,strap_top_N,strap_bottom_N\n")
    (sub / "subject.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    return sub


def test_find_subjects_returns_sorted_ids_and_ignores_other_entries(tmp_path):
    for sid in ("S10", "S02", "S01"):
        _write(tmp_path, _subject(id=sid))
    (tmp_path / "README.md").write_text("simulated")
    (tmp_path / "notes").mkdir()
    assert find_subjects(tmp_path, studies=STUDIES) == ["S01", "S02", "S10"]


def test_subject_folders_skip_hidden_and_underscore_folders_without_checking_them(tmp_path):
    for folder in ("S02", "S01", ".S03", "_S04"):
        _write(tmp_path, _subject(id=folder.strip("._")), folder=folder)
    (tmp_path / "S01" / "subject.yaml").write_text("id: [unclosed\n")
    assert subject_folders(tmp_path) == [tmp_path / "S01", tmp_path / "S02"]


def test_subject_folders_of_a_missing_folder_is_an_error(tmp_path):
    with pytest.raises(GaitDataError, match="raw-data folder not found"):
        subject_folders(tmp_path / "missing")


def test_find_trials_lists_manifest_order(tmp_path):
    _write(tmp_path, _subject())
    assert find_trials(tmp_path, "S01") == ["brace_sa"]


def test_load_subject_gives_absolute_paths_and_typed_fields(tmp_path):
    _write(tmp_path, _subject())
    subject = load_subject(tmp_path, "S01", studies=STUDIES)
    assert subject.mass_kg == 66.0
    assert subject.trial("brace_sa").files["brace_force"] == tmp_path / "S01" / "brace" / "brace_sa.csv"


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"mass_kg": 0}, r"subject\.yaml: field mass_kg: expected a number > 10.*found 0"),
        ({"height_m": -1.7}, r"field height_m: expected a number > 0\.5.*found -1\.7"),
        ({"sex": "female"}, r"field sex: expected one of \['F', 'M', 'X'\]; found 'female'"),
        ({"mass_kg": "66 kg"}, r"field mass_kg: expected type number; found '66 kg'"),
        ({"id": "S99"}, r"field id: expected the folder name 'S01'; found 'S99'"),
        ({"group": "transfemoral amputee", "device_side": None}, r"field device_side: expected left or right"),
    ],
)
def test_bad_subject_field_is_named_with_expected_and_found(tmp_path, overrides, message):
    data = _subject(**overrides)
    _write(tmp_path, data, folder="S01")
    with pytest.raises(GaitDataError, match=message):
        find_subjects(tmp_path, studies=STUDIES)


def test_missing_mass_is_reported_as_missing_field(tmp_path):
    data = _subject()
    del data["mass_kg"]
    _write(tmp_path, data)
    with pytest.raises(GaitDataError, match=r"S01/subject\.yaml: field \(top level\): missing required field 'mass_kg'"):
        find_subjects(tmp_path, studies=STUDIES)


def test_manifest_naming_a_missing_file_is_refused(tmp_path):
    data = _subject()
    data["trials"][0]["files"]["brace_force"] = "brace/nothere.csv"
    _write(tmp_path, data)
    with pytest.raises(GaitDataError, match=r"trials\[0\]\.files\.brace_force: file 'brace/nothere\.csv' does not exist"):
        find_subjects(tmp_path, studies=STUDIES)


def test_duplicate_trial_id_is_refused(tmp_path):
    data = _subject()
    data["trials"].append(dict(data["trials"][0]))
    _write(tmp_path, data)
    with pytest.raises(GaitDataError, match=r"trials\[1\]\.id: duplicate trial id 'brace_sa' \(also trials\[0\]\)"):
        find_subjects(tmp_path, studies=STUDIES)


def test_unknown_study_and_condition_level_are_refused(tmp_path):
    data = _subject()
    data["trials"][0]["study"] = "stairs"
    _write(tmp_path, data)
    with pytest.raises(GaitDataError, match=r"trials\[0\]\.study: unknown study 'stairs'"):
        find_subjects(tmp_path, studies=STUDIES)
    data["trials"][0]["study"] = "brace"
    data["trials"][0]["conditions"] = {"brace": "XYZ"}
    _write(tmp_path, data)
    with pytest.raises(GaitDataError, match=r"conditions\.brace: expected one of \['Control', 'SA', 'PPC', 'PSC'\]; found 'XYZ'"):
        find_subjects(tmp_path, studies=STUDIES)


def test_brace_trial_without_fit_forces_is_refused(tmp_path):
    data = _subject()
    data["trials"][0]["measurements"] = {"migration_mm": 5.0}
    _write(tmp_path, data)
    with pytest.raises(GaitDataError, match=r"measurements\.brace_f0_top_N: required for a brace trial"):
        find_subjects(tmp_path, studies=STUDIES)


def test_yaml_syntax_error_names_line_and_column(tmp_path):
    sub = _write(tmp_path, _subject())
    (sub / "subject.yaml").write_text("format: gaitstats-raw/1\nid: [S01\n")
    with pytest.raises(GaitDataError, match=r"subject\.yaml: line \d+, column \d+: not valid YAML"):
        find_subjects(tmp_path, studies=STUDIES)


def test_empty_raw_folder_is_an_error(tmp_path):
    with pytest.raises(GaitDataError, match="no subject folders"):
        find_subjects(tmp_path)


def test_misspelt_config_key_is_refused():
    bad = dict(CONFIG, filtr={})
    with pytest.raises(GaitDataError, match=r"Additional properties are not allowed \('filtr' was unexpected\)"):
        check_config(bad)


def test_cutoff_must_be_positive_in_config():
    bad = dict(CONFIG, filter={"kinematics": {"cutoff_hz": 0}})
    with pytest.raises(GaitDataError, match=r"field filter\.kinematics\.cutoff_hz: expected a number > 0"):
        check_config(bad)


# --------------------------------------------------------------------------- per-trial sampling rates (#15.6)
def _treadmill_subject(tmp_path, rate_hz=None):
    """A subject with one treadmill trial recorded at 300 Hz (config declares 1000 Hz)."""
    import numpy as np

    t = np.arange(3000) / 300.0
    columns, data = ["time_s"], [t]
    for belt, shift in (("belt1", 0.1), ("belt2", 0.6)):
        phase = (t - shift) % 1.0
        fz = np.where(phase < 0.62, 770.0 * np.sin(np.pi * phase / 0.62), 0.0)
        for name, values in zip(("Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"),
                                (0.2 * fz, 0.05 * fz, fz, 0.01 * fz, 0.1 * fz, 0.001 * fz)):
            columns.append(f"{belt}_{name}")
            data.append(values)
    trial = {"id": "walk_01", "study": "slopes", "conditions": {"slope_deg": 0},
             "files": {"treadmill": "treadmill/walk_01.csv"}}
    if rate_hz is not None:
        trial["rate_hz"] = rate_hz
    data_yaml = _subject(trials=[trial])
    sub = tmp_path / "S01"
    (sub / "treadmill").mkdir(parents=True)
    np.savetxt(sub / "treadmill" / "walk_01.csv", np.column_stack(data), delimiter=",", header=",".join(columns),
               comments="", fmt="%.6f")
    (sub / "subject.yaml").write_text(yaml.safe_dump(data_yaml, sort_keys=False))
    return sub


def test_trial_rate_overrides_the_config_rate_for_its_kind(tmp_path):
    from gaitstats.workflow.checks import read_trial_file

    _treadmill_subject(tmp_path / "global")
    trial = load_subject(tmp_path / "global", "S01").trial("walk_01")
    assert trial.rate_hz == {}
    with pytest.raises(GaitDataError, match=r"sampling rate 300(\.0\d*)? Hz.*declared 1000 Hz.*rate_hz\.treadmill"):
        read_trial_file("treadmill", trial.files["treadmill"], CONFIG, rate_hz=trial.rate_hz.get("treadmill"))

    _treadmill_subject(tmp_path / "own", rate_hz={"treadmill": 300})
    trial = load_subject(tmp_path / "own", "S01").trial("walk_01")
    assert trial.rate_hz == {"treadmill": 300.0}
    grf = read_trial_file("treadmill", trial.files["treadmill"], CONFIG, rate_hz=trial.rate_hz.get("treadmill"))
    assert grf.rate_hz_measured == pytest.approx(300.0, rel=1e-6)   # 2999 steps over 2999/300 s, 6 decimals
    assert CONFIG["treadmill"]["rate_hz"] == 1000.0                 # the config is left as it was


def test_trial_rate_is_still_checked_against_the_tolerance(tmp_path):
    from gaitstats.workflow.checks import read_trial_file

    _treadmill_subject(tmp_path, rate_hz={"treadmill": 310.0})   # 3.3 % off; tolerance 1 %
    trial = load_subject(tmp_path, "S01").trial("walk_01")
    with pytest.raises(GaitDataError, match=r"declared 310 Hz.*tolerance 1 %"):
        read_trial_file("treadmill", trial.files["treadmill"], CONFIG, rate_hz=trial.rate_hz["treadmill"])


@pytest.mark.parametrize(
    ("rate_hz", "message"),
    [
        ({"c3d": 100.0}, r"field trials\[0\]\.rate_hz: Additional properties are not allowed \('c3d' was "
                         r"unexpected\); expected some of \['brace_force', 'controller_log', 'treadmill'\]"),
        ({"treadmil": 300.0}, r"\('treadmil' was unexpected\)"),
        ({"treadmill": 0}, r"field trials\[0\]\.rate_hz\.treadmill: expected a number > 0 .*found 0"),
        ({"treadmill": "300 Hz"}, r"field trials\[0\]\.rate_hz\.treadmill: expected type number; found '300 Hz'"),
    ],
)
def test_trial_rate_with_an_unknown_kind_or_a_bad_value_is_refused(tmp_path, rate_hz, message):
    _treadmill_subject(tmp_path, rate_hz=rate_hz)
    with pytest.raises(GaitDataError, match=message):
        load_subject(tmp_path, "S01")


def test_validate_reads_each_file_at_its_trial_rate(tmp_path):
    from gaitstats.commands.validate import validate_subject

    problems, _ = validate_subject(_treadmill_subject(tmp_path / "global"), config=CONFIG)
    assert any("declared 1000 Hz" in p for p in problems)
    problems, _ = validate_subject(_treadmill_subject(tmp_path / "own", rate_hz={"treadmill": 300.0}), config=CONFIG)
    assert not any("sampling rate" in p for p in problems)


def test_an_id_with_a_look_alike_letter_names_the_character_in_one_line(tmp_path):
    from gaitstats.manifest import subject_problems

    folder = tmp_path / "AMP01"
    folder.mkdir()
    (folder / "subject.yaml").write_text(
        "format: gaitstats-raw/1\nid: AMP\u041e1\nsex: F\nheight_m: 1.6\nmass_kg: 60\ngroup: able-bodied\n"
        "trials: [{id: t, study: s, conditions: {}, files: {c3d: x.c3d}}]\n", encoding="utf-8")
    id_lines = [p for p in subject_problems(folder) if "field id" in p]
    assert len(id_lines) == 1   # not also "expected the folder name"
    assert "U+041E CYRILLIC CAPITAL LETTER O at position 4" in id_lines[0]
