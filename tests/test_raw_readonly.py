"""raw/ is read-only to gaitstats (docs/raw-data.md §1): validate and the readers change no byte.

Runs on a COPY of tests/data/raw, so a reader that does write cannot damage the demo data.
(The workflow-level read-only test is separate.)
"""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import pytest

from gaitstats.cli import main
from gaitstats.commands.validate import validate_raw
from gaitstats.config import load_config
from gaitstats.manifest import find_subjects, load_subject
from gaitstats.workflow.checks import read_trial_file

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"


def _snapshot(folder: Path) -> dict[str, tuple[str, int, int]]:
    """{relative path: (sha256, size, mtime_ns)} of every file and folder under ``folder``."""
    out = {}
    for path in sorted(folder.rglob("*")):
        st = path.stat()
        digest = hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else "dir"
        out[str(path.relative_to(folder))] = (digest, st.st_size if path.is_file() else 0, st.st_mtime_ns)
    return out


@pytest.fixture
def raw_copy(tmp_path):
    copy = tmp_path / "raw"
    shutil.copytree(ROOT / "tests" / "data" / "raw", copy)
    return copy


def test_validate_and_readers_leave_raw_untouched(raw_copy, capsys):
    before = _snapshot(raw_copy)
    assert len([k for k, v in before.items() if v[0] != "dir"]) >= 10

    assert main(["validate", str(raw_copy), "--config", str(CONFIG)]) == 0
    assert main(["validate", str(raw_copy), "--config", str(CONFIG), "--metadata-only"]) == 0
    config = load_config(CONFIG)
    assert validate_raw(raw_copy, config=config) == ([], [])
    n_read = 0
    for subject_id in find_subjects(raw_copy, studies=config["studies"]):
        subject = load_subject(raw_copy, subject_id, studies=config["studies"])
        for trial in subject.trials:
            for kind, path in trial.files.items():
                read_trial_file(kind, path, config, rate_hz=trial.rate_hz.get(kind))
                n_read += 1
                if kind != "c3d":
                    assert main(["inspect", str(path), "--json"]) == 0
    assert n_read >= 10
    capsys.readouterr()

    after = _snapshot(raw_copy)
    assert after.keys() == before.keys(), f"files added or removed: {sorted(after.keys() ^ before.keys())}"
    changed = [name for name in before if before[name] != after[name]]
    assert not changed, f"changed under raw/: {changed}"


def test_copy_is_byte_identical_to_the_demo_data(raw_copy):
    source = ROOT / "tests" / "data" / "raw"
    for path in sorted(source.rglob("*")):
        if path.is_file():
            assert (raw_copy / path.relative_to(source)).read_bytes() == path.read_bytes()
