"""Model construction: the public constructors and the parsers' builders make the same frozen objects."""

from __future__ import annotations

import dataclasses

import pytest

from foon.model import (
    FoonObject,
    FunctionalUnit,
    Motion,
    SourceRef,
    State,
    build_object,
    build_state,
    build_unit,
    norm,
    state_identity,
)


def bowl() -> FoonObject:
    return FoonObject(" Bowl ", (State("Contains", "{", ("Milk ", "egg")), State("in", "[", ("table",))))


def test_instances_are_the_frozen_classes_and_cannot_be_changed() -> None:
    o = bowl()
    s = o.states[0]
    u = FunctionalUnit((o,), Motion("mix"), (o,), SourceRef("f.txt", 3))
    for value, cls, name in (
        (o, FoonObject, "label"),
        (s, State, "name"),
        (u, FunctionalUnit, "motion"),
        (u.source, SourceRef, "line"),
    ):
        assert type(value) is cls
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(value, name, None)
    assert (o.label, o.ingredients, o.container) == ("bowl", ("egg", "milk"), "table")
    assert s.args == ("milk", "egg") and s.key == ("contains", "{", ("egg", "milk"))


def test_builders_match_the_constructors() -> None:
    o = bowl()
    states = tuple(build_state(s.name, s.bracket, s.args, s.id) for s in o.states)
    assert states == o.states and [s.key for s in states] == [s.key for s in o.states]
    built = build_object(norm(" Bowl "), states, False, None, None, False, state_identity(states))
    assert built == o and hash(built) == hash(o) and built.key == o.key
    u = FunctionalUnit([o], Motion("mix"), [o])
    assert build_unit((built,), Motion("MIX"), (built,), None) == u


def test_replace_and_fields_still_work() -> None:
    o = bowl()
    pear = dataclasses.replace(o, label="Pear")
    assert pear.label == "pear" and pear.states == o.states and pear != o
    assert [f.name for f in dataclasses.fields(FoonObject) if not f.name.startswith("_")] == [
        "label",
        "states",
        "moving",
        "id",
        "marker",
        "goal_mark",
    ]
    assert [f.name for f in dataclasses.fields(FunctionalUnit) if not f.name.startswith("_")] == [
        "inputs",
        "motion",
        "outputs",
        "source",
    ]


def test_unit_identity_is_motion_and_multisets() -> None:
    a, b = FoonObject("egg", (State("whole"),)), FoonObject("milk", (State("cold"),))
    u = FunctionalUnit((a, b, a), Motion("pour*"), (b,), SourceRef("x", 1))
    assert u == FunctionalUnit((b, a, a), Motion("Pour"), (b,), SourceRef("y", 9))
    assert hash(u) == hash(FunctionalUnit((a, a, b), Motion("pour"), (b,)))
    assert u != FunctionalUnit((a, b), Motion("pour"), (b,))  # a multiset: the repeat counts
    assert u != FunctionalUnit((a, b, a), Motion("mix"), (b,))
    assert u != FunctionalUnit((a, b, a), Motion("pour"), (a,))


def test_equal_unit_hashes_of_different_units_are_settled_by_the_objects() -> None:
    a, b = FoonObject("egg", (State("whole"),)), FoonObject("milk", (State("cold"),))
    u = FunctionalUnit((a,), Motion("pour"), (b,))
    v = FunctionalUnit((b,), Motion("pour"), (a,))
    object.__setattr__(v, "_hash", u._hash)  # a forced collision
    assert u != v and len({u, v}) == 2
