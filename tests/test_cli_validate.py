"""`gaitstats validate`: one line per problem, exit 1 on any."""

from pathlib import Path

import yaml

from gaitstats.cli import main

ROOT = Path(__file__).resolve().parents[1]
CONFIG = str(ROOT / "config" / "config.yaml")


def _brace_subject(raw: Path, *, mass_kg=60.0, rows="0.0,20.0,18.0\n") -> Path:
    sub = raw / "BR01"
    (sub / "brace").mkdir(parents=True)
    lines = "time_s,strap_top_N,strap_bottom_N\n" + "".join(
        f"{i / 90:.6f},{20 + (i % 9)},{18 + (i % 7)}\n" for i in range(900)
    )
    (sub / "brace" / "control.csv").write_text(lines)
    data = {
        "format": "gaitstats-raw/1", "id": "BR01", "sex": "M", "height_m": 1.7, "mass_kg": mass_kg,
        "group": "able-bodied", "device_side": "right",
        "trials": [{"id": "control", "study": "brace", "conditions": {"brace": "Control"},
                    "files": {"brace_force": "brace/control.csv"},
                    "measurements": {"brace_f0_top_N": 20.0, "brace_f0_bottom_N": 18.0, "migration_mm": 10.0}}],
    }
    (sub / "subject.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    return sub


def test_validate_metadata_of_a_good_folder_exits_0(tmp_path, capsys):
    _brace_subject(tmp_path)
    assert main(["validate", str(tmp_path), "--config", CONFIG, "--metadata-only"]) == 0
    assert "ok" in capsys.readouterr().out


def test_validate_prints_one_line_per_problem_and_exits_1(tmp_path, capsys):
    sub = _brace_subject(tmp_path, mass_kg=0)
    data = yaml.safe_load((sub / "subject.yaml").read_text())
    data["sex"] = "female"
    (sub / "subject.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["validate", str(tmp_path), "--config", CONFIG, "--metadata-only"]) == 1
    err = capsys.readouterr().err.splitlines()
    problems = [line for line in err if line.startswith("error: ")]
    assert len(problems) == 2
    assert all("BR01/subject.yaml: field " in line for line in problems)


def test_inspect_of_a_csv_reports_kind_and_rate(tmp_path, capsys):
    sub = _brace_subject(tmp_path)
    assert main(["inspect", str(sub / "brace" / "control.csv"), "--json"]) == 0
    import json

    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "brace_force"
    assert info["rate_hz"] == 90.0  # time column written at exactly 1/90 s steps
