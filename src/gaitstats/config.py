"""The analysis configuration (``config/config.yaml``): checked, and completed from its schema.

The schema (``gaitstats/schemas/config.schema.yaml``) is the one place a setting's
default lives.  :func:`load_config` (CLI, library, tests) fills the defaults in the
way ``snakemake.utils.validate(config, schema)`` does for the workflow: every
property with a ``default`` that the file leaves out is set, recursively, also
inside sections that are themselves filled from a default.  Code downstream reads
``config["events"]["min_contact_s"]`` and never repeats a default.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Mapping

from gaitstats.errors import GaitDataError
from gaitstats.schema import load_yaml, schema, schema_problems

__all__ = ["TRIAL_SETTINGS", "apply_defaults", "check_config", "load_config", "trial_config"]

_SCHEMA = "config.schema.yaml"


def _defaults_validator():
    """A Draft 2020-12 validator that sets each missing property's ``default`` as it descends."""
    from jsonschema import Draft202012Validator, validators

    check_properties = Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, subschema):
        if isinstance(instance, dict):
            for name, prop in properties.items():
                if "default" in prop and name not in instance:
                    instance[name] = copy.deepcopy(prop["default"])
        yield from check_properties(validator, properties, instance, subschema)

    return validators.extend(Draft202012Validator, {"properties": set_defaults})


def apply_defaults(config: Mapping[str, Any]) -> dict:
    """Return a deep copy of ``config`` with every schema default filled in.

    Parameters
    ----------
    config : mapping
        A configuration that follows the schema (check it first with :func:`check_config`).

    Returns
    -------
    dict
        The same settings plus the defaults of every left-out key.

    Examples
    --------
    >>> cfg = apply_defaults({"raw_dir": "raw", "studies": {}})
    >>> cfg["events"]["toe_off_fraction_of_body_weight"], cfg["filter"]["brace_force"]["cutoff_hz"]
    (0.1, 10.0)
    """
    filled = copy.deepcopy(dict(config))
    for _ in _defaults_validator()(schema(_SCHEMA)).iter_errors(filled):
        pass  # violations are check_config's business; iterating sets the defaults
    return filled


def check_config(config: Any, *, source: str = "config/config.yaml") -> dict:
    """Validate a config mapping against the schema; return it with the defaults filled in.

    Raises
    ------
    GaitDataError
        Naming ``source`` and every key that does not follow the schema.
    """
    problems = schema_problems(config, schema(_SCHEMA), Path(source))
    if problems:
        raise GaitDataError("\n".join(problems))
    return apply_defaults(config)


def load_config(path: Path) -> dict:
    """Read ``config/config.yaml``, validate it and fill in the schema's defaults.

    Raises
    ------
    GaitDataError
        Naming the file and every key that does not follow the schema.
    """
    return check_config(load_yaml(Path(path)), source=str(path))


#: Config sections a subject.yaml ``settings`` block may override (schemas/subject.schema.yaml).
TRIAL_SETTINGS = ("events", "markers", "model_outputs")


def trial_config(config: Mapping[str, Any], settings: Mapping[str, Any], *, source: str) -> dict:
    """The config one trial is analysed with: ``config`` with the trial's ``settings`` over it.

    Parameters
    ----------
    config : mapping
        The checked config (:func:`check_config`).
    settings : mapping
        ``Trial.settings`` (the subject's and the trial's subject.yaml ``settings``); keys
        other than :data:`TRIAL_SETTINGS` (``analysed_side``) are not config keys and are skipped.
    source : str
        Where the settings come from, for messages (``raw/AB01/subject.yaml, trial walk``).

    Raises
    ------
    GaitDataError
        Naming ``source`` and each overridden key that does not follow the config schema.

    Examples
    --------
    >>> cfg = load_config(Path("config/config.yaml"))
    >>> trial_config(cfg, {"events": {"source": "auto"}}, source="x")["events"]["source"]
    'auto'
    """
    sections = {key: value for key, value in settings.items() if key in TRIAL_SETTINGS}
    if not sections:
        return dict(config)
    merged = copy.deepcopy(dict(config))
    for key, value in sections.items():
        merged[key] = {**merged.get(key, {}), **value}
    return check_config(merged, source=f"{source} settings (over config/config.yaml)")

