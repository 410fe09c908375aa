"""Kitchen/goal JSON, motion tables and utensil lists: loading and every error naming file and line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from foon import examples
from foon.companions import load_goals, load_json, load_kitchen, load_motion_table, load_utensils
from foon.errors import FoonError
from foon.model import FoonObject, State
from foon.parser import parse_file


def write(tmp_path: Path, name: str, text: str | bytes) -> Path:
    p = tmp_path / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text)
    return p


# -- kitchen and goals ----------------------------------------------------------------------------
def test_bundled_kitchen_and_goals() -> None:
    kitchen = load_kitchen(examples.KITCHEN)
    goals = load_goals(examples.GOALS)
    assert len(kitchen) == 19 and len(goals) == 3
    assert FoonObject.make("milk", container="carton") in kitchen
    smoothie = goals[0]
    assert smoothie.label == "smoothie" and smoothie.container == "glass"
    assert smoothie.ingredients == ("banana", "milk", "strawberry")
    # every goal is produced somewhere in the bundled FOON
    outputs = {o for u in parse_file(examples.FOON).units for o in u.outputs}
    assert set(goals) <= outputs


def test_kitchen_object_shapes(tmp_path: Path) -> None:
    p = write(
        tmp_path,
        "k.json",
        json.dumps(
            [
                {"label": " Bowl ", "states": ["empty", "on [table]"], "ingredients": [], "container": None},
                {"label": "salt", "ingredients": ["a", "a"]},
                {"label": "knife"},
            ]
        ),
    )
    bowl, salt, knife = load_kitchen(p)
    assert bowl.label == "bowl" and bowl.plain_states == ("empty", "on [table]")
    assert bowl == FoonObject("bowl", (State("empty"), State("on", "[", ("table",))))
    assert salt.ingredients == ("a", "a") and knife.is_bare


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ('[\n  {"label": "a"},\n  {"label": "b",}\n]', 3, "malformed JSON"),
        ('{"label": "a"}', 1, "expected a JSON list"),
        ("[]", 1, "empty list"),
        ('[\n {"label": "a"},\n "bowl"\n]', 3, "item 1"),
        ('[\n {"label": ""}\n]', 2, "'label'"),
        ('[\n {"label": 3}\n]', 2, "'label'"),
        ('[\n {"label": "a",\n  "states": "raw"}\n]', 2, "'states'"),
        ('[\n {"label": "a", "ingredients": [1]}\n]', 2, "'ingredients'"),
        ('[\n {"label": "a", "container": ""}\n]', 2, "'container'"),
        ('[\n {"label": "a"},\n\n {"label": "b", "colour": "red"}\n]', 4, "unknown key"),
    ],
)
def test_object_file_errors(tmp_path: Path, text: str, line: int, fragment: str) -> None:
    p = write(tmp_path, "kitchen.json", text)
    with pytest.raises(FoonError) as e:
        load_kitchen(p)
    assert e.value.path == str(p) and e.value.line == line and fragment in e.value.message, str(e.value)


def test_object_file_read_errors(tmp_path: Path) -> None:
    with pytest.raises(FoonError, match="empty file"):
        load_goals(write(tmp_path, "g.json", ""))
    with pytest.raises(FoonError, match="binary"):
        load_goals(write(tmp_path, "g2.json", b"[\x00]"))
    with pytest.raises(FoonError, match="directory"):
        load_goals(tmp_path)
    with pytest.raises(FoonError, match="malformed JSON") as e:
        load_json(write(tmp_path, "x.json", "{\n\n  nope\n}"))
    assert e.value.line == 3


# -- motion tables --------------------------------------------------------------------------------
def test_bundled_motion_table() -> None:
    table = load_motion_table(examples.MOTIONS)
    assert table["pour"] == 0.9 and table["turn on"] == 0.3 and len(table) == 16


def test_motion_table_keys_and_comments(tmp_path: Path) -> None:
    p = write(tmp_path, "m.txt", "# rates\r\nPour*\t0.9\r\n\r\n  Turn  On \t0.3\r\npour\t0.90\r\n")
    assert load_motion_table(p) == {"pour": 0.9, "turn on": 0.3}


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("pour\t0.9\nmix\t1.5\n", 2, "outside [0, 1]"),
        ("pour\t-0.1\n", 1, "outside [0, 1]"),
        ("pour\tnan\n", 1, "outside [0, 1]"),
        ("pour\thigh\n", 1, "not a number"),
        ("pour 0.9\n", 1, "motion TAB rate"),
        ("pour\t0.9\t1\n", 1, "motion TAB rate"),
        ("pour\t0.9\nstir\t0.5\npour*\t0.8\n", 3, "different rates"),
        ("*\t0.5\n", 1, "empty motion"),
    ],
)
def test_motion_table_errors(tmp_path: Path, text: str, line: int, fragment: str) -> None:
    p = write(tmp_path, "m.txt", text)
    with pytest.raises(FoonError) as e:
        load_motion_table(p)
    assert (e.value.path, e.value.line) == (str(p), line) and fragment in e.value.message, str(e.value)


def test_motion_table_empty(tmp_path: Path) -> None:
    with pytest.raises(FoonError, match="empty file"):
        load_motion_table(write(tmp_path, "m.txt", "\n\n"))
    with pytest.raises(FoonError, match="no motions"):
        load_motion_table(write(tmp_path, "m2.txt", "# only a comment\n"))


# -- utensils -------------------------------------------------------------------------------------
def test_utensils(tmp_path: Path) -> None:
    assert "mixing bowl" in load_utensils(examples.UTENSILS)
    p = write(tmp_path, "u.txt", "# tools\nMixing  Bowl\r\nknife\n\nknife\n")
    assert load_utensils(p) == frozenset({"mixing bowl", "knife"})


def test_utensil_errors(tmp_path: Path) -> None:
    with pytest.raises(FoonError) as e:
        load_utensils(write(tmp_path, "u.txt", "knife\nbowl\t2\n"))
    assert e.value.line == 2
    with pytest.raises(FoonError, match="no utensils"):
        load_utensils(write(tmp_path, "u2.txt", "# none\n"))
    with pytest.raises(FoonError, match="UTF-8"):
        load_utensils(write(tmp_path, "u3.txt", b"kn\xffife\n"))


# -- the course data ------------------------------------------------------------------------------
@pytest.mark.dataset
def test_course_companions(course_dir: Path) -> None:
    kitchen = load_kitchen(course_dir / "kitchen.json")
    goals = load_goals(course_dir / "goal_nodes.json")
    motions = load_motion_table(course_dir / "motion.txt")
    utensils = load_utensils(course_dir / "utensils.txt")
    assert len(kitchen) == 1174 and len(goals) == 25
    assert len(motions) == 129 and all(0.0 <= r <= 1.0 for r in motions.values())
    assert len(utensils) == 109 and "bowl" in utensils
    foon_motions = {u.motion.base for u in parse_file(course_dir / "FOON.txt").units}
    assert foon_motions <= set(motions)


def test_kitchen_counts(tmp_path: Path) -> None:
    from foon.companions import load_kitchen_stock

    p = tmp_path / "k.json"
    p.write_text(
        '[\n{"label": "bowl", "states": ["empty"], "count": 2},\n{"label": "knife"},\n'
        '{"label": "bowl", "states": ["empty"], "count": 1}\n]'
    )
    k = load_kitchen_stock(p)
    bowl = FoonObject.make("bowl", ["empty"])
    assert k.objects == (bowl, FoonObject.make("knife")) and k.counts == {bowl: 3}
    assert k.supply_once().counts == {bowl: 1, FoonObject.make("knife"): 1}
    assert load_kitchen(p) == k.objects
    p.write_text('[\n{"label": "knife"},\n\n{"label": "bowl", "count": 0}\n]')
    with pytest.raises(FoonError, match=r"item 1: 'count' must be an integer") as e:
        load_kitchen_stock(p)
    assert e.value.line == 4
    p.write_text('[{"label": "bowl", "count": true}]')
    with pytest.raises(FoonError, match="'count' must be"):
        load_kitchen_stock(p)
    p.write_text('[{"label": "cake", "count": 2}]')
    with pytest.raises(FoonError, match="unknown key"):  # goals take no count
        load_goals(p)
