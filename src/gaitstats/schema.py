"""YAML files and their JSON schemas: one loader, one way to word a schema violation.

Used by :mod:`gaitstats.manifest` (``subject.yaml``) and :mod:`gaitstats.config`
(``config/config.yaml``); the schemas live in ``gaitstats/schemas/``.
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from gaitstats.errors import GaitDataError

__all__ = ["load_resource", "load_yaml", "schema", "schema_problems"]

#: libyaml's loader when PyYAML was built with it (about 10x faster); the same documents come out.
_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_resource(*parts: str) -> Any:
    """A YAML file bundled with gaitstats (``gaitstats/<parts>``), read with libyaml when PyYAML has it."""
    text = resources.files("gaitstats").joinpath(*parts).read_text(encoding="utf-8")
    return yaml.load(text, Loader=_FAST_LOADER)


@functools.cache
def schema(name: str) -> dict:
    """The schema ``name`` of ``gaitstats/schemas/`` as a mapping (read once per process)."""
    return load_resource("schemas", name)


def load_yaml(path: Path) -> Any:
    """Read a YAML file; a syntax error becomes a GaitDataError with line and column."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise GaitDataError(f"{path}: file not found.") from None
    except UnicodeDecodeError as exc:
        raise GaitDataError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start}).") from None
    try:
        return yaml.load(text, Loader=_FAST_LOADER)
    except yaml.YAMLError:
        pass  # parse again with the pure-Python loader, whose messages name the problem best
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise GaitDataError(f"{path}:{where}: not valid YAML ({problem}).") from None


def _field_path(error) -> str:
    parts = []
    for p in error.absolute_path:
        parts.append(f"[{p}]" if isinstance(p, int) else (f".{p}" if parts else str(p)))
    return "".join(parts) or "(top level)"


def schema_problems(data: Any, schema: dict, where: Path, *, label: str = "") -> list[str]:
    """Every way ``data`` breaks ``schema``, one line each naming ``where`` and the field."""
    import jsonschema  # imported here: importing gaitstats stays cheap

    validator = jsonschema.Draft202012Validator(schema)
    problems = []
    for error in sorted(validator.iter_errors(data), key=lambda e: list(map(str, e.absolute_path))):
        found = error.instance
        shown = repr(found) if not isinstance(found, (dict, list)) else type(found).__name__
        if error.validator == "required":
            missing = error.message.split("'")[1] if "'" in error.message else error.message
            problems.append(f"{where}: field {_field_path(error)}: missing required field {missing!r}.")
        elif error.validator == "additionalProperties":
            allowed = sorted(error.schema.get("properties") or {})
            expected = f"; expected some of {allowed}" if allowed and error.schema.get("additionalProperties") is False else ""
            problems.append(f"{where}: field {_field_path(error)}: {error.message}{expected}.")
        else:
            expected = _describe_expected(error)
            problems.append(f"{where}: field {_field_path(error)}: expected {expected}; found {shown}.")
    return problems


def _describe_expected(error) -> str:
    v, s = error.validator, error.schema
    if v == "enum":
        return f"one of {s['enum']}"
    if v == "const":
        return repr(s["const"])
    if v == "type":
        return f"type {s['type']}"
    if v in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        parts = []
        for key, sym in (("exclusiveMinimum", ">"), ("minimum", ">="), ("exclusiveMaximum", "<"), ("maximum", "<=")):
            if key in s:
                parts.append(f"{sym} {s[key]}")
        unit = f" ({s['description']})" if "description" in s else ""
        return "a number " + " and ".join(parts) + unit
    if v == "pattern":
        return f"text matching {s['pattern']!r}"
    if v == "minItems":
        return f"at least {s['minItems']} item(s)"
    if v == "minProperties":
        return f"at least {s['minProperties']} entry(ies)"
    return error.message
