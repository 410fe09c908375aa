"""Objects and units written as the kitchen/goal JSON writes them, for the scene and primitive tests."""

from __future__ import annotations

from pathlib import Path

from foon.model import FoonObject, FunctionalUnit, Motion
from foon.parser import parse_file


def obj(
    label: str, *states: str, ingredients: tuple[str, ...] = (), container: str | None = None
) -> FoonObject:
    return FoonObject.make(label, states, ingredients, container)


def unit(ins: list[FoonObject], motion: str, outs: list[FoonObject]) -> FunctionalUnit:
    return FunctionalUnit(tuple(ins), Motion(motion), tuple(outs))


def unit_of(path: Path, motion: str, needle: str) -> FunctionalUnit:
    """The first unit of the file ``path`` with ``motion`` whose states mention ``needle``."""
    for u in parse_file(path).units:
        text = " ".join(s.text() for o in (*u.inputs, *u.outputs) for s in o.states)
        if u.motion.name == motion and needle in text:
            return u
    raise AssertionError(f"no {motion} unit naming {needle} in {path.name}")
