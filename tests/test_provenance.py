"""Methods text and provenance (gaitstats.workflow.provenance)."""

import hashlib
from pathlib import Path

from gaitstats.config import load_config
from gaitstats.workflow.provenance import config_hash, methods_text, provenance

CONFIG = load_config(Path(__file__).resolve().parents[1] / "config" / "config.yaml")


def test_methods_text_follows_the_settings():
    changed = {**CONFIG, "filter": {**CONFIG["filter"], "grf": {"cutoff_hz": 12.5, "order": 4}},
               "events": {**CONFIG["events"], "toe_off_fraction_of_body_weight": 0.05},
               "stats": {**CONFIG["stats"], "lsd": "pooled"}}
    text = methods_text(changed)
    assert "ground reaction forces at 12.5 Hz (order 4)" in text
    assert "below 5 % of body weight" in text
    assert "pooled ANOVA error" in text
    assert "12.5 Hz" not in methods_text(CONFIG)


def test_config_hash_ignores_key_order():
    assert config_hash({"a": 1, "b": {"c": 2, "d": 3}}) == config_hash({"b": {"d": 3, "c": 2}, "a": 1})


def test_provenance_lists_input_checksums_relative_to_root(tmp_path):
    f = tmp_path / "raw" / "S01" / "subject.yaml"
    f.parent.mkdir(parents=True)
    f.write_bytes(b"id: S01\n")
    record = provenance(CONFIG, [f], root=tmp_path)
    assert record["inputs_sha256"] == {"raw/S01/subject.yaml": hashlib.sha256(b"id: S01\n").hexdigest()}
    assert record["config_sha256"] == config_hash(CONFIG)
    assert record["software"]["ezc3d"] == "1.7.2"


def test_provenance_of_a_folder_lists_its_own_files(tmp_path):
    out = tmp_path / "results" / "metrics" / "brace.csv"
    out.parent.mkdir(parents=True)
    out.write_bytes(b"subject\nBR01\n")
    record = provenance(CONFIG, [], root=tmp_path, outputs=[out])
    assert record["outputs_sha256"] == {"results/metrics/brace.csv": hashlib.sha256(b"subject\nBR01\n").hexdigest()}
