"""Writer: FOON text in each dialect parses back to the same units (and attributes)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from foon.errors import FoonError
from foon.examples import FOON
from foon.model import FoonObject, FunctionalUnit, Motion, State
from foon.parser import parse_file, parse_text
from foon.writer import dumps_units, write_units


def obj_attrs(o: FoonObject, dialect: str) -> tuple[Any, ...]:
    base: tuple[Any, ...] = (o.key, tuple(s.key for s in o.states))
    if dialect == "course":
        return base
    extra = (o.moving, o.marker, o.goal_mark)
    if dialect == "lab":
        extra += (o.id, tuple(s.id for s in o.states))
    return base + extra


def unit_attrs(u: FunctionalUnit, dialect: str) -> tuple[Any, ...]:
    m = u.motion
    motion: tuple[Any, ...] = (m.name,)
    if dialect != "course":
        motion += (m.start, m.end, m.agent, m.rate)
    if dialect == "lab":
        motion += (m.id,)
    return (
        tuple(obj_attrs(o, dialect) for o in u.inputs),
        motion,
        tuple(obj_attrs(o, dialect) for o in u.outputs),
    )


def assert_round_trip(units: tuple[FunctionalUnit, ...], dialect: str) -> None:
    text = dumps_units(units, dialect)
    back = parse_text(text, "round-trip")
    assert [d for d in back.diagnostics if d.severity == "error"] == []
    assert list(back.units) == list(units)  # identity level
    assert [unit_attrs(u, dialect) for u in back.units] == [unit_attrs(u, dialect) for u in units]
    assert dumps_units(back.units, dialect) == text  # a fixed point


@pytest.mark.parametrize("dialect", ["course", "seed", "lab"])
def test_bundled_example_round_trip(dialect: str) -> None:
    assert_round_trip(parse_file(FOON).units, dialect)


def test_attributes_survive_lab_and_seed() -> None:
    states = (State("contains", "{", ("salt", "salt", "oil"), id=23), State("on", "[", ("plate",), id=81))
    bowl = FoonObject("bowl", states, moving=True, id=46, marker=12, goal_mark=True)
    spoon = FoonObject("spoon", (State("clean", id=16),), id=400)
    u = FunctionalUnit(
        (bowl, spoon),
        Motion("mix*", id=46, start="0:10", end="1:02:03", agent="Robot", rate=0.625),
        (bowl,),
    )
    for dialect in ("course", "seed", "lab"):
        assert_round_trip((u,), dialect)
    lab = dumps_units((u,), "lab")
    assert "O46\tbowl\t1\t12\t!" in lab and "S23\tcontains\t{salt,salt,oil}" in lab
    assert "M46\tmix*\t0:10\t1:02:03\tRobot\t0.625" in lab
    seed = dumps_units((u,), "seed")
    assert "O\tbowl\t1\t12\t!" in seed and "M\tmix*\t0:10\t1:02:03\tRobot\t0.625" in seed
    course = dumps_units((u,), "course")
    assert "O\tbowl\n" in course and "M\tmix*\n" in course and "S\tcontains" in course


def test_tail_without_times_writes_assumed() -> None:
    u = FunctionalUnit(
        (FoonObject("a"),), Motion("pour", agent="Human", rate=0.5), (FoonObject("b", (State("x"),)),)
    )
    back = parse_text(dumps_units((u,), "seed")).units[0].motion
    assert (back.start, back.end, back.agent, back.rate) == ("Assumed", "Assumed", "Human", 0.5)


@pytest.mark.parametrize(
    "unit",
    [
        FunctionalUnit(
            (FoonObject("a"),), Motion("m"), (FoonObject("b", (State("contains", "{", ("x,y",)),)),)
        ),
        FunctionalUnit((FoonObject("a", (State("x{"),)),), Motion("m"), ()),
        FunctionalUnit((FoonObject("a!"),), Motion("m"), ()),
        FunctionalUnit((FoonObject("a"),), Motion("m", rate=0.5), ()),
        FunctionalUnit((FoonObject(""),), Motion("m"), ()),
    ],
)
def test_unwritable_text_raises(unit: FunctionalUnit) -> None:
    with pytest.raises(FoonError):
        dumps_units((unit,), "seed")


def test_unknown_dialect() -> None:
    with pytest.raises(FoonError, match="dialect"):
        dumps_units((), "yaml")


def test_write_units_is_atomic(tmp_path: Path) -> None:
    units = parse_file(FOON).units
    out = tmp_path / "out.txt"
    write_units(out, units, "lab")
    assert list(parse_file(out).units) == list(units)
    bad = FunctionalUnit((FoonObject("a", (State("contains", "{", ("x,y",)),)),), Motion("m"), ())
    with pytest.raises(FoonError):
        write_units(tmp_path / "bad.txt", (*units, bad))
    assert not (tmp_path / "bad.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]


@pytest.mark.dataset
@pytest.mark.parametrize("dialect", ["course", "seed", "lab"])
def test_official_files_round_trip(official_dir: Path, dialect: str) -> None:
    files = sorted(official_dir.glob("*.txt"))
    assert len(files) == 111
    for f in files:
        assert_round_trip(parse_file(f).units, dialect)


@pytest.mark.dataset
def test_course_foon_round_trip(course_dir: Path) -> None:
    assert_round_trip(parse_file(course_dir / "FOON.txt").units, "course")
