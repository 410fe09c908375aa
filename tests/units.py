"""Objects and units written as the kitchen/goal JSON writes them, for the scene and primitive tests."""

from __future__ import annotations

from foon.model import FoonObject, FunctionalUnit, Motion


def obj(
    label: str, *states: str, ingredients: tuple[str, ...] = (), container: str | None = None
) -> FoonObject:
    return FoonObject.make(label, states, ingredients, container)


def unit(ins: list[FoonObject], motion: str, outs: list[FoonObject]) -> FunctionalUnit:
    return FunctionalUnit(tuple(ins), Motion(motion), tuple(outs))
