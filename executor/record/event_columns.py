"""Events as structured Rerun components: the one encoding the Rerun sink writes and the .rrd reader reads.

Each event is one row of a custom archetype named ``foon.<EventClass>`` (``foon.FUAttempt``, …),
one component per field of the event, so the viewer's selection panel shows the fields and a reader
needs no text parsing:

* ``int``, ``float``, ``str`` and ``bool`` fields are components of that Arrow type, under the
  field's name;
* any other field (objects, tuples, dicts, optional values) is its JSON text under
  ``<field>_json`` (a new field of any type is recorded without touching the sink);
* ``event_number`` counts the recorded events, so a reader restores their order across entities.

Wall-clock fields are left out unless the run asks for them (the same body as the MCAP message).
An event type the sink has no handler for is still recorded, at ``events/<kind>``.
Pose batches and camera frames are not events here: they are the Transform3D columns and images.
"""

from __future__ import annotations

import dataclasses
import typing
from functools import cache
from typing import Any, Final

import orjson

from executor import events as E

ARCHETYPE_PREFIX: Final = "foon."
ORDER: Final = "event_number"
JSON_SUFFIX: Final = "_json"
NOT_RECORDED: Final = frozenset({E.PoseBatch.kind, E.CameraFrame.kind})
_SCALARS: Final = {int: int, float: float, str: str, bool: bool}


def kind_of(arch: str) -> str | None:
    """The event kind of an archetype name (``fu_attempt`` for ``foon.FUAttempt``), else None."""
    if not arch.startswith(ARCHETYPE_PREFIX):
        return None
    name = arch[len(ARCHETYPE_PREFIX) :]
    return next((kind for kind, cls in E.EVENT_TYPES.items() if cls.__name__ == name), None)


def archetype(kind: str) -> str:
    """``foon.FUAttempt`` for ``fu_attempt``."""
    return f"{ARCHETYPE_PREFIX}{E.EVENT_TYPES[kind].__name__}"


@cache
def _codecs(kind: str) -> tuple[tuple[str, Any], ...]:
    """``(field, python type or None for JSON)`` per field of the event class."""
    cls = E.EVENT_TYPES[kind]
    hints = typing.get_type_hints(cls)
    return tuple((f.name, _SCALARS.get(hints.get(f.name))) for f in dataclasses.fields(cls))


def encode(kind: str, body: dict[str, Any], number: int) -> dict[str, Any]:
    """The components of one event (``body`` is its recorded dict: ``to_dict()`` without wall clock
    unless asked). Values are plain Python; the caller batches them per component."""
    out: dict[str, Any] = {ORDER: int(number)}
    for name, typ in _codecs(kind):
        if name not in body:
            continue
        v = body[name]
        if typ is None:
            out[name + JSON_SUFFIX] = orjson.dumps(v).decode()
        else:
            out[name] = typ(v)
    return out


def decode(arch: str, components: dict[str, Any]) -> tuple[int, dict[str, Any]] | None:
    """``(event_number, event dict)`` from one row's components (``{field: value}`` without the
    archetype prefix), or None when ``arch`` is not an event archetype."""
    kind = kind_of(arch)
    if kind is None:
        return None
    body: dict[str, Any] = {"type": kind}
    number = -1
    for name, v in components.items():
        if name == ORDER:
            number = int(v)
        elif name.endswith(JSON_SUFFIX):
            body[name[: -len(JSON_SUFFIX)]] = orjson.loads(v)
        else:
            body[name] = v
    return number, body
