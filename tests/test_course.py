"""The course data: every goal with every method and semantics; classic equals the course code.

``course_reference`` is a line-by-line transliteration of the published course search (lists,
``pop(0)``, ``not in items_to_search``), used here as an independent oracle for the classic
engine.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
from foon.loading import load_foon
from foon.model import FoonObject
from foon.retrieval import Planner
from foon.tasktree import check_units
from foon.universal import Foon

pytestmark = pytest.mark.dataset

METHODS = ("ids", "h1", "h2", "optimal")


@pytest.fixture(scope="module")
def course(course_dir: Path) -> tuple[Planner, tuple[FoonObject, ...], dict[str, float], frozenset[str]]:
    foon = load_foon([course_dir / "FOON.txt"])
    motions = load_motion_table(course_dir / "motion.txt")
    utensils = load_utensils(course_dir / "utensils.txt")
    planner = Planner(foon, load_kitchen(course_dir / "kitchen.json"), motions, utensils)
    return planner, load_goals(course_dir / "goal_nodes.json"), motions, utensils


def course_reference(
    foon: Foon,
    goal: FoonObject,
    kitchen: frozenset[FoonObject],
    method: str,
    rates: dict[str, float],
    utensils: frozenset[str],
) -> list[int]:
    units = foon.units
    object_to_fu: dict[FoonObject, list[int]] = {}
    for i, u in enumerate(units):
        for o in u.outputs:
            if o.states and i not in object_to_fu.setdefault(o, []):
                object_to_fu[o].append(i)
    reference_task_tree: list[int] = []
    items_to_search = [goal]
    items_already_searched: list[FoonObject] = []
    while len(items_to_search) > 0:
        current_item = items_to_search.pop(0)
        if current_item in items_already_searched:
            continue
        items_already_searched.append(current_item)
        if current_item in kitchen:
            continue
        candidate_units = object_to_fu.get(current_item, [])
        if not candidate_units:
            continue  # the course code would stop here with a KeyError; we record it as missing
        selected = candidate_units[0]
        if method == "h1":
            best = -1.0
            for c in candidate_units:
                r = rates.get(units[c].motion.base, 0.0)
                if r > best:
                    best, selected = r, c
        elif method == "h2":
            fewest = None
            for c in candidate_units:
                n = len(units[c].inputs)
                if fewest is None or n < fewest:
                    fewest, selected = n, c
        if selected in reference_task_tree:
            continue
        reference_task_tree.append(selected)
        for node in units[selected].inputs:
            if node not in items_to_search:
                flag = True
                if node.label in utensils and len(node.ingredients) == 1:
                    for node2 in units[selected].inputs:
                        if node2.label == node.ingredients[0] and node2.container == node.label:
                            flag = False
                            break
                if flag:
                    items_to_search.append(node)
    reference_task_tree.reverse()
    return reference_task_tree


def test_classic_equals_the_course_code(course) -> None:  # type: ignore[no-untyped-def]
    planner, goals, motions, utensils = course
    for goal in goals:
        for method in ("ids", "h1", "h2"):
            t = planner.retrieve(goal, method, "classic")
            expected = course_reference(planner.foon, goal, planner.kitchen, method, motions, utensils)
            assert [planner.index.unit_id[u] for u in t.units] == expected, (goal.label, method)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("semantics", ["classic", "strict"])
def test_every_goal_every_method(course, method: str, semantics: str) -> None:  # type: ignore[no-untyped-def]
    planner, goals, _, _ = course
    assert len(goals) == 25
    for goal in goals:
        t = planner.retrieve(goal, method, semantics)
        independent = check_units(t.units, planner.kitchen, goal)
        if t.units:
            assert t.check.ok == independent.ok, goal.label
        if not t.check.ok:
            assert t.check.message  # a reason, always
            if t.units:  # a tree that fails the check names the FU and the missing input
                assert t.check.failed_index == independent.failed_index is not None
                assert t.check.missing_input == independent.missing_input
        if semantics == "strict":
            assert t.check.ok or not t.units, goal.label


def test_classic_trees_failing_the_check_are_reported(course) -> None:  # type: ignore[no-untyped-def]
    planner, goals, _, _ = course
    trees = [planner.retrieve(g, "ids", "classic") for g in goals]
    failing = [t for t in trees if not t.check.ok]
    assert failing and len(failing) < len(trees)
    for t in failing:
        assert t.check.failed_index is not None or t.missing
        assert "cannot run" in t.check.message or "not made" in t.check.message or t.missing


def test_strict_plans_for_exactly_the_goals_the_fixpoint_reaches(course) -> None:  # type: ignore[no-untyped-def]
    """Every strict method makes the same 20 of the 25 course goals: those the forward fixpoint
    from the (stock) kitchen reaches; the other 5 come back with a reason naming the leaves."""
    planner, goals, _, _ = course
    oid = planner.index.obj_id
    reached = [
        oid[g] in planner.rounds(oid[g], frozenset()) if g in oid else g in planner.kitchen for g in goals
    ]
    assert sum(reached) == 20
    for method in METHODS:
        trees = [planner.retrieve(g, method, "strict") for g in goals]
        assert [t.check.ok for t in trees] == reached, method
        for t, ok in zip(trees, reached, strict=True):
            if ok:
                assert check_units(t.units, planner.kitchen, t.goal).ok
            else:
                assert "cannot be made" in t.check.message, t.check.message


def test_an_index_of_the_goals_cones_gives_the_same_trees(course_dir: Path) -> None:  # type: ignore[no-untyped-def]
    """A planner told its goals indexes only their cones (stopping at the stock kitchen): the same
    trees, checks and notes as over the whole FOON, for every method and semantics; a goal outside
    those cones (or optimal, whose ties follow the whole FOON's object order) brings in the rest."""
    foon = load_foon([course_dir / "FOON.txt"])
    kitchen = load_kitchen(course_dir / "kitchen.json")
    motions = load_motion_table(course_dir / "motion.txt")
    utensils = load_utensils(course_dir / "utensils.txt")
    goals = load_goals(course_dir / "goal_nodes.json")
    ones = [Planner(foon, kitchen, motions, utensils, goals=[g]) for g in goals]  # before any full index
    spare = Planner(foon, kitchen, motions, utensils, goals=goals[:1])
    assert all(len(p.index.units) < len(foon.units) // 2 for p in ones)
    full = Planner(foon, kitchen, motions, utensils)
    assert full.index.fu_index is None
    for g, one in zip(goals, ones, strict=True):
        for method in METHODS:
            for semantics in ("classic", "strict"):
                a, b = one.retrieve(g, method, semantics), full.retrieve(g, method, semantics)
                assert (a.units, a.check, a.leaves, a.missing, a.notes) == (
                    b.units,
                    b.check,
                    b.leaves,
                    b.missing,
                    b.notes,
                ), (g.label, method, semantics)
    assert spare.index.fu_index is not None and not spare.index.covers(goals[2])
    t = spare.retrieve(goals[2], "h1", "classic")  # outside its cone: the full index is brought in
    assert spare.index is full.index and t.units == full.retrieve(goals[2], "h1", "classic").units
