"""The JSON Schemas of the MCAP channels: one file per schema name in the repository's ``schemas/``.

An installed wheel carries the same files as the package ``foon_schemas`` (see ``pyproject.toml``);
a source checkout reads them from ``schemas/`` directly.

Each file is self-contained (draft 2020-12, versioned ``$id``) and is registered in the MCAP byte
for byte, so a reader can validate a recording from the file alone.
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

from jsonschema import Draft202012Validator

from foon.errors import FoonError


def _schema_dir() -> Path:
    """The installed ``foon_schemas`` (a wheel, or an editable install), else the checkout's."""
    from importlib.util import find_spec

    spec = find_spec("foon_schemas")
    if spec is not None and spec.submodule_search_locations:
        return Path(next(iter(spec.submodule_search_locations)))
    return Path(__file__).resolve().parents[2] / "schemas"


SCHEMA_DIR = _schema_dir()
SCHEMA_ENCODING = "jsonschema"


def schema_path(name: str) -> Path:
    return SCHEMA_DIR / f"{name}.schema.json"


@cache
def schema_bytes(name: str) -> bytes:
    """The schema file's bytes (what goes into the MCAP schema record)."""
    p = schema_path(name)
    try:
        return p.read_bytes()
    except FileNotFoundError:
        raise FoonError(f"no JSON Schema for {name!r}", str(p)) from None


@cache
def load_schema(name: str) -> dict[str, Any]:
    try:
        return json.loads(schema_bytes(name))
    except json.JSONDecodeError as e:
        raise FoonError(f"invalid JSON Schema: {e.msg}", str(schema_path(name)), e.lineno) from None


@cache
def validator(name: str) -> Draft202012Validator:
    """A draft 2020-12 validator for schema ``name`` (checked itself first)."""
    s = load_schema(name)
    Draft202012Validator.check_schema(s)
    return Draft202012Validator(s)
