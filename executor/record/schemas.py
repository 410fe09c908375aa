"""The JSON Schemas of the MCAP channels, in the repository's ``schemas/`` (installed as the package
``foon_schemas``, see ``pyproject.toml``; a source checkout reads ``schemas/`` directly).

Two files per schema name:

``schemas/<name>.schema.json`` (registered)
    What every ``run.mcap`` carries, byte for byte: a schema Foxglove's JSON-schema reader accepts
    (a top-level object, every field typed; no ``$ref``, ``oneOf``, type unions, untyped ``const`` or
    ``enum``). The ``foxglove.*`` files are the published Foxglove schemas verbatim (npm
    ``@foxglove/schemas``); the ``foon.*`` files are made from the strict ones by
    :func:`registered_form` (``python -m executor.record.schemas --write`` rewrites them).
``schemas/strict/<name>.schema.json`` (validation only)
    The event's dict shape (``Event.to_dict()``, nulls included) with every constraint we check:
    per-type fields of ``foon.FUEvent``, nullable fields, ranges, required fields of the ``foxglove.*``
    messages foon writes. Never registered in a file.

On the wire a ``foon.*`` body leaves out the fields the strict schema allows to be null when they are
null (:func:`to_wire`); a reader puts them back (:func:`from_wire`), so readers see exactly
``Event.to_dict()``. A message must be valid against the registered schema as written and against
the strict schema once its nulls are back. Recordings made before (their schemas are the strict
files as they were then, :data:`LEGACY_SHA256`) wrote the dict shape itself: their messages are
checked against the strict schemas as they are.

Validation is here too: :func:`validator` and :func:`strict_validator` (``jsonschema``, each schema
checked against its metaschema first) and the compiled validators the readers and the audit use on
every message (:func:`package_validator`, :func:`message_error`, :func:`message_checker`,
``jsonschema_rs``).
"""

from __future__ import annotations

import copy
import hashlib
import json
import sys
from dataclasses import dataclass, field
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
STRICT_DIR = SCHEMA_DIR / "strict"
SCHEMA_ENCODING = "jsonschema"

# sha256 of each schema as recordings made before the registered/strict split carry it (the strict
# files of that day, byte for byte): their messages are the dict shape, nulls written out.
LEGACY_SHA256: dict[str, str] = {
    "foon.FUEvent": "f0cfe6dd3cf5c591b1b508ad1b368c2b514256f7e0adb036604203d16865e4e5",
    "foon.Replan": "8fad55e6bab3dce282d95b618aebd2b5d454d195c0b552bb3af546c2e005dad3",
    "foon.RunHeader": "241fcc0137ab5121a63013f2da0d93c154223f0c37342f9ae8bf8ea44827887c",
    "foon.RunSummary": "0dd54aaec123c20504b191d118d71229f085edc9284fc7a6ba2ca248e54c6cde",
    "foon.Scene": "a2a5000d43f28413326821669621990e45c5ebd804544b863771aa67b8b8c3bc",
    "foon.StateTransition": "45b3cb5c05eb0765c72a9cce76c344b446487fb8f121a4c87d837304d60e1156",
    "foon.TaskTree": "147d97453f83ad97e9c5cedf882ab9de14b6295f05f57a0041f91ff57df9ada2",
    "foon.Timing": "624a3368205528a0a2b642d490ef72b78b7511298fa556ecb145277511630f62",
    "foxglove.CompressedImage": "b4dc98eae892d63040ab80e73e74108d3be6516327b3bbabff7486a0b563fef9",
    "foxglove.FrameTransforms": "727d7364b3a1f4c100df697b0e618a67354f803a8d05a38677d3af3f5f7bd230",
    "foxglove.Log": "07892c2edb4c6d93182916fbb57d8257eed51be6db856f37ec16c549c0ef1093",
    "foxglove.SceneUpdate": "8287148e178c42f9716b4a62ca5c22c8a96ab02656eb12fd0be502ff30962b11",
}


def schema_path(name: str) -> Path:
    """The registered schema of ``name`` (what a recording carries)."""
    return SCHEMA_DIR / f"{name}.schema.json"


def strict_path(name: str) -> Path:
    """The strict (validation-only) schema of ``name``."""
    return STRICT_DIR / f"{name}.schema.json"


def _read(p: Path, name: str) -> bytes:
    try:
        return p.read_bytes()
    except FileNotFoundError:
        raise FoonError(f"no JSON Schema for {name!r}", str(p)) from None


def _parse(p: Path, data: bytes) -> dict[str, Any]:
    try:
        return json.loads(data)
    except json.JSONDecodeError as e:
        raise FoonError(f"invalid JSON Schema: {e.msg}", str(p), e.lineno) from None


@cache
def schema_bytes(name: str) -> bytes:
    """The registered schema file's bytes (what goes into the MCAP schema record)."""
    return _read(schema_path(name), name)


@cache
def load_schema(name: str) -> dict[str, Any]:
    return _parse(schema_path(name), schema_bytes(name))


@cache
def strict_bytes(name: str) -> bytes:
    return _read(strict_path(name), name)


@cache
def load_strict(name: str) -> dict[str, Any]:
    return _parse(strict_path(name), strict_bytes(name))


def is_legacy(name: str, data: bytes) -> bool:
    """``data`` is the schema ``name`` as recordings made before the split carry it."""
    return LEGACY_SHA256.get(name) == hashlib.sha256(data).hexdigest()


@cache
def validator(name: str) -> Draft202012Validator:
    """A draft 2020-12 validator of the registered schema ``name`` (checked itself first)."""
    s = load_schema(name)
    Draft202012Validator.check_schema(s)
    return Draft202012Validator(s)


@cache
def strict_validator(name: str) -> Draft202012Validator:
    """A draft 2020-12 validator of the strict schema ``name`` (checked itself first)."""
    s = load_strict(name)
    Draft202012Validator.check_schema(s)
    return Draft202012Validator(s)


# -- nulls on the wire ------------------------------------------------------------------------------
@dataclass(frozen=True)
class NullPlan:
    """Where a schema's nullable fields are: ``nulls`` (the properties that allow null: ``to_dict``
    always writes them) of this object in its property ``order``, the plans of its properties and
    array items, and per ``type`` value for a discriminated ``oneOf``."""

    order: tuple[str, ...] = ()
    nulls: frozenset[str] = frozenset()
    props: dict[str, NullPlan] = field(default_factory=dict)
    items: NullPlan | None = None
    variants: dict[str, NullPlan] = field(default_factory=dict)


def _deref(node: dict[str, Any], root: dict[str, Any]) -> dict[str, Any]:
    seen = 0
    while "$ref" in node:
        ref = node["$ref"]
        if not ref.startswith("#/$defs/") or seen > 16:
            raise FoonError(f"unsupported $ref {ref!r} in a strict schema")
        node = root["$defs"][ref.removeprefix("#/$defs/")]
        seen += 1
    return node


def _types(node: dict[str, Any]) -> list[str]:
    t = node.get("type")
    return [t] if isinstance(t, str) else list(t or [])


def allows_null(node: dict[str, Any], root: dict[str, Any]) -> bool:
    node = _deref(node, root)
    if "null" in _types(node):
        return True
    return any(allows_null(a, root) for a in node.get("oneOf", ()))


def _non_null(alts: list[dict[str, Any]], root: dict[str, Any]) -> list[dict[str, Any]]:
    return [a for a in (_deref(x, root) for x in alts) if _types(a) != ["null"]]


def _plan(node: dict[str, Any], root: dict[str, Any]) -> NullPlan | None:
    node = _deref(node, root)
    if "oneOf" in node:
        alts = _non_null(node["oneOf"], root)
        if len(alts) == 1:
            return _plan(alts[0], root)
        variants = {a["properties"]["type"]["const"]: _plan(a, root) for a in alts}
        kept = {k: v for k, v in variants.items() if v is not None}
        return NullPlan(variants=kept) if kept else None
    items = _plan(node["items"], root) if isinstance(node.get("items"), dict) else None
    props = node.get("properties", {})
    nulls = frozenset(k for k, s in props.items() if allows_null(s, root))
    sub = {k: p for k, s in props.items() if (p := _plan(s, root)) is not None}
    if not (nulls or sub or items):
        return None
    return NullPlan(order=tuple(props), nulls=nulls, props=sub, items=items)


@cache
def null_plan(name: str) -> NullPlan | None:
    """Where the strict schema ``name`` allows nulls (None: nowhere, or no strict schema ``name``)."""
    if not strict_path(name).is_file():
        return None
    s = load_strict(name)
    return _plan(s, s)


def _walk(plan: NullPlan, doc: Any, put: bool) -> Any:
    if isinstance(doc, list):
        return [_walk(plan.items, x, put) for x in doc] if plan.items is not None else doc
    if not isinstance(doc, dict):
        return doc
    if plan.variants:
        kind = doc.get("type")
        v = plan.variants.get(kind) if isinstance(kind, str) else None  # a hostile "type" is left as is
        return _walk(v, doc, put) if v is not None else doc
    out: dict[str, Any] = {}
    for k in plan.order:
        if k in doc:
            v = doc[k]
            if v is None and not put and k in plan.nulls:
                continue
            sub = plan.props.get(k)
            out[k] = _walk(sub, v, put) if sub is not None and v is not None else v
        elif put and k in plan.nulls:
            out[k] = None
    for k, v in doc.items():
        if k not in out and (k not in plan.nulls or v is not None or put):
            out.setdefault(k, v)
    return out


def to_wire(name: str, doc: dict[str, Any]) -> dict[str, Any]:
    """``doc`` as the MCAP carries it: the strict schema's nullable fields left out when null."""
    plan = null_plan(name)
    return _walk(plan, doc, False) if plan is not None else doc


def from_wire(name: str, doc: Any) -> Any:
    """The dict shape back from the wire form: each nullable field that is absent set to null, in its
    schema position (so the result equals ``Event.to_dict()``, key order included)."""
    plan = null_plan(name)
    return _walk(plan, doc, True) if plan is not None else doc


# -- the registered form of a strict schema -------------------------------------------------------
_JSON_TYPES = ((bool, "boolean"), (int, "integer"), (float, "number"), (str, "string"))


def _type_of(values: list[Any]) -> str:
    names = {next(n for t, n in _JSON_TYPES if isinstance(v, t)) for v in values}
    if names == {"integer", "number"}:
        return "number"
    if len(names) != 1:
        raise FoonError(f"enum/const of mixed types {sorted(names)} has no single Foxglove type")
    return names.pop()


def _merge_variants(alts: list[dict[str, Any]], root: dict[str, Any]) -> dict[str, Any]:
    """One object for a ``oneOf`` told apart by ``type``: every variant's properties (a name shared by
    two variants must have the same type), ``type`` an enum of the variants' values."""
    props: dict[str, Any] = {}
    for a in alts:
        for k, s in a["properties"].items():
            f = _flat(s, root)
            if k in props and _types(props[k]) != _types(f):
                raise FoonError(f"field {k!r} has two types across the variants")
            props.setdefault(k, f)
    consts = [a["properties"]["type"]["const"] for a in alts]
    props["type"] = {"type": "string", "enum": consts}
    required = [k for k in alts[0].get("required", []) if all(k in set(a.get("required", [])) for a in alts)]
    out: dict[str, Any] = {"type": "object", "properties": props, "required": required}
    if all(a.get("additionalProperties") is False for a in alts):
        out["additionalProperties"] = False
    return out


def _flat(node: dict[str, Any], root: dict[str, Any]) -> dict[str, Any]:
    node = _deref(node, root)
    if "oneOf" in node:
        alts = _non_null(node["oneOf"], root)
        extra = {k: v for k, v in node.items() if k not in ("oneOf", "$defs")}
        if len(alts) == 1:
            return {**extra, **_flat(alts[0], root)}
        return {**extra, **_merge_variants(alts, root)}
    out: dict[str, Any] = {}
    t = [x for x in _types(node) if x != "null"]
    if len(t) > 1:
        raise FoonError(f"type union {t} has no single Foxglove type")
    if not t and ("const" in node or "enum" in node):
        t = [_type_of([node["const"]] if "const" in node else list(node["enum"]))]
    if t:
        out["type"] = t[0]
    if t == ["object"] and "properties" not in node:
        out["properties"] = {}  # Foxglove 1.48 reads every object's properties (a map: none)
    for k, v in node.items():
        if k in ("type", "$defs"):
            continue
        if k == "properties":
            out[k] = {p: _flat(s, root) for p, s in v.items()}
        elif k == "items" and isinstance(v, dict):
            out[k] = _flat(v, root)
        elif k == "required":
            props = node.get("properties", {})
            out[k] = [r for r in v if not (r in props and allows_null(props[r], root))]
        else:
            out[k] = copy.deepcopy(v)
    return out


def registered_form(strict: dict[str, Any]) -> dict[str, Any]:
    """The schema to register for a strict one: the same fields and constraints where Foxglove's
    reader can follow them (``$ref`` inlined, ``oneOf`` variants merged, a nullable field optional
    and of its non-null type, ``const``/``enum`` typed, ``properties`` on every object);
    ``$id`` version 2 (the wire form)."""
    out = _flat(strict, strict)
    if "$id" in out:
        out["$id"] = str(out["$id"]).replace("/v1.json", "/v2.json")
    head = {k: out.pop(k) for k in ("$schema", "$id", "title", "description") if k in out}
    return {**head, **out}


def registered_text(name: str) -> str:
    """The registered ``foon.*`` schema file as :func:`registered_form` writes it."""
    return json.dumps(registered_form(load_strict(name)), indent=2, ensure_ascii=False) + "\n"


def foon_schema_names() -> list[str]:
    return sorted(p.name.removesuffix(".schema.json") for p in STRICT_DIR.glob("foon.*.schema.json"))


# -- validation of recordings: the package's schemas compiled by jsonschema_rs ---------------------
def _no_retrieval(uri: str) -> Any:
    raise ValueError(f"external $ref {uri!r} is not followed")


def _compile(p: Any) -> Any:
    import jsonschema_rs

    return jsonschema_rs.validator_for(p.read_text(encoding="utf-8"), retriever=_no_retrieval)


@cache
def package_validator(name: str) -> Any:
    """The compiled validator of the package's strict schema ``name`` (``jsonschema_rs``, draft
    2020-12; the dict shape, nulls included), None when the package has no such schema. Only the
    package's schemas validate a recording: a schema a file carries is compared with them, never
    compiled, and no ``$ref`` is ever fetched."""
    p = strict_path(name)
    return _compile(p) if p.is_file() else None


@cache
def registered_validator(name: str) -> Any:
    """The compiled validator of the registered schema ``name`` (the wire form), None without one."""
    p = schema_path(name)
    return _compile(p) if p.is_file() else None


@cache
def package_schema_bytes(name: str) -> bytes | None:
    """The registered schema ``name`` as the package writes it into a recording."""
    p = schema_path(name)
    return p.read_bytes() if p.is_file() else None


def known_schema(name: str, data: bytes) -> bool:
    """``data`` is the package's schema ``name``: the registered one, or one older recordings carry."""
    return data == package_schema_bytes(name) or is_legacy(name, data)


def wire_form(name: str, data: bytes | None) -> bool:
    """Messages under the schema record ``data`` are the wire form (nulls left out): every
    recording but those made before the registered/strict split (:data:`LEGACY_SHA256`)."""
    return data is None or not is_legacy(name, data)


def message_checker(name: str, wire: bool) -> Any:
    """``check(doc) -> bool``: the decoded message is valid for schema ``name``. The wire form must
    satisfy the registered schema as written and the strict one with its nulls back; a legacy
    message (the dict shape) the strict one. None when the package has no strict schema ``name``."""
    strict = package_validator(name)
    if strict is None:
        return None
    if not wire:
        return strict.is_valid
    reg = registered_validator(name)
    ok_reg = reg.is_valid if reg is not None else (lambda _d: True)
    ok_strict = strict.is_valid
    return lambda doc: ok_reg(doc) and ok_strict(from_wire(name, doc))


def message_error(name: str, doc: Any, wire: bool) -> str | None:
    """The first violation of a decoded message (see :func:`message_checker`), None when valid or
    when the package has no schema ``name``."""
    strict = package_validator(name)
    if strict is None:
        return None
    if wire:
        reg = registered_validator(name)
        err = field_error(reg, doc) if reg is not None else None
        if err is not None:
            return err
        doc = from_wire(name, doc)
    return field_error(strict, doc)


def field_error(validator: Any, doc: Any) -> str | None:
    """The first schema violation of ``doc`` as ``<json path>: <message>`` (None: valid)."""
    if validator.is_valid(doc):
        return None
    e0 = next(iter(validator.iter_errors(doc)))
    where = "/".join(str(x) for x in e0.instance_path) or "(root)"
    msg = e0.message if len(e0.message) <= 120 else e0.message[:117] + "..."
    return f"{where}: {msg}"


def main(argv: list[str]) -> int:
    """``--write``: rewrite the registered ``foon.*`` schemas from the strict ones; ``--check``: exit 1
    when one differs."""
    stale = [
        n
        for n in foon_schema_names()
        if not schema_path(n).is_file() or schema_path(n).read_text(encoding="utf-8") != registered_text(n)
    ]
    if "--write" in argv:
        for n in stale:
            schema_path(n).write_text(registered_text(n), encoding="utf-8")
            print(f"wrote {schema_path(n)}")
        return 0
    for n in stale:
        print(f"{schema_path(n)} differs from its strict schema (run with --write)")
    return 1 if stale else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
