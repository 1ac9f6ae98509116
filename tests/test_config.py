"""Tests for gaitstats.config: the schema is the one source of defaults."""

import copy
from pathlib import Path

import pytest
from snakemake.utils import validate

from gaitstats.config import apply_defaults, check_config, load_config
from gaitstats.errors import GaitDataError
from gaitstats.schema import load_yaml, schema

ROOT = Path(__file__).resolve().parents[1]
SCHEMA_FILE = ROOT / "src" / "gaitstats" / "schemas" / "config.schema.yaml"
MINIMAL = {"raw_dir": "raw", "studies": {"walk": {"title": "Walking", "within": "speed",
                                                   "conditions": {"speed": {"type": "number"}}}}}


def _snakemake_filled(config):
    filled = copy.deepcopy(config)
    validate(filled, str(SCHEMA_FILE))   # what the workflow does in common.smk
    return filled


@pytest.mark.parametrize("config", [MINIMAL, load_yaml(ROOT / "config" / "config.yaml")], ids=["minimal", "bundled"])
def test_defaults_equal_what_snakemake_validation_sets(config):
    assert apply_defaults(config) == _snakemake_filled(config)


def test_a_minimal_config_gets_every_setting_the_steps_read():
    cfg = apply_defaults(MINIMAL)
    assert cfg["filter"]["kinematics"] == {"cutoff_hz": 20.0, "order": 2}
    assert cfg["filter"]["brace_force"] == {"cutoff_hz": 10.0, "order": 2}
    assert cfg["events"]["toe_off_fraction_of_body_weight"] == 0.1   # thesis §2.1
    assert cfg["cycles"] == {"n_points": 101, "outlier_max_robust_z": 3.5, "stance_pct_band": [45.0, 75.0]}
    assert cfg["alignment"]["joint_angle"]["search_s"] == 0.02
    assert cfg["brace_force"] == {"rate_hz": 90.0, "rate_tolerance_pct": 2.0, "rename": {}, "scale": {},
                                  "saturation_min_s": 0.5, "clip_min_flat_tops": 3,
                                  "clip_top_excess": 3.0}
    assert cfg["controller_log"]["states"] is None   # declared in the bundled config, not by default
    assert cfg["studies"]["walk"]["cycles"] == {"first": 0, "count": None}
    assert cfg["stats"] == {"alpha": 0.05, "lsd": "paired", "correction": "none"}


def _leaf_defaults(node, path=()):
    """Every (path, default) of a schema property that is not an object section."""
    for name, prop in (node.get("properties") or {}).items():
        if "default" in prop and not isinstance(prop["default"], dict):
            yield path + (name,), prop["default"]
        yield from _leaf_defaults(prop, path + (name,))


def test_every_leaf_default_of_a_top_level_section_is_filled_in():
    cfg = apply_defaults(MINIMAL)
    for path, default in _leaf_defaults(schema("config.schema.yaml")):
        node = cfg
        for key in path:
            node = node[key]
        assert node == default, path


def test_apply_defaults_does_not_touch_its_argument_or_the_schema():
    before = copy.deepcopy(MINIMAL)
    first = apply_defaults(MINIMAL)
    first["events"]["min_contact_s"] = 99.0
    assert MINIMAL == before
    assert apply_defaults(MINIMAL)["events"]["min_contact_s"] == 0.2


def test_the_bundled_config_states_no_value_that_differs_from_its_meaning():
    # load_config adds defaults only: every key the file sets keeps its value
    raw = load_yaml(ROOT / "config" / "config.yaml")
    loaded = load_config(ROOT / "config" / "config.yaml")

    def same(a, b):
        for k, v in a.items():
            if isinstance(v, dict):
                same(v, b[k])
            else:
                assert b[k] == v, k
    same(raw, loaded)


def test_a_misspelt_key_is_refused_naming_the_file_and_field():
    bad = {**MINIMAL, "events": {"toe_of_fraction": 0.1}}
    with pytest.raises(GaitDataError, match=r"my\.yaml: field events.*toe_of_fraction"):
        check_config(bad, source="my.yaml")
