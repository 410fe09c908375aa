"""The bundled example: the exact tree of every method and semantics (FU indexes in the example)."""

from __future__ import annotations

import pytest

from foon import examples
from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
from foon.loading import load_foon
from foon.retrieval import Planner


@pytest.fixture(scope="module")
def planner() -> Planner:
    return Planner(
        load_foon(),
        load_kitchen(examples.KITCHEN),
        load_motion_table(examples.MOTIONS),
        load_utensils(examples.UTENSILS),
    )


EXPECTED = {
    # goal: {(method, semantics): (FU indexes in execution order, executable)}
    "smoothie": {
        ("ids", "classic"): ([9, 10, 7, 0, 2], True),
        ("h1", "classic"): ([9, 6, 8, 10, 5, 4, 3, 1, 2], False),  # scoop needs the board's content
        ("h2", "classic"): ([9, 7, 10, 5, 4, 3, 1, 2], True),
        ("ids", "strict"): ([9, 7, 10, 0, 2], True),
        ("h1", "strict"): ([9, 7, 5, 10, 4, 3, 1, 2], True),
        ("h2", "strict"): ([9, 7, 5, 10, 4, 3, 1, 2], True),
        ("optimal", "strict"): ([9, 7, 10, 0, 2], True),
    },
    "salad": {
        ("ids", "classic"): ([17, 19, 16, 20, 15, 14, 12], True),
        ("h1", "classic"): ([18, 19, 16, 20, 15, 14, 12], True),
        ("h2", "classic"): ([18, 19, 16, 20, 15, 14, 13], True),
        ("ids", "strict"): ([17, 16, 19, 15, 20, 14, 12], True),
        ("h1", "strict"): ([18, 16, 19, 15, 20, 14, 12], True),
        ("h2", "strict"): ([18, 16, 19, 15, 20, 14, 13], True),
        ("optimal", "strict"): ([18, 16, 19, 15, 20, 14, 12], True),
    },
    "whipped cream": {
        ("ids", "classic"): ([24, 21], False),  # mixer (on): its first producer is beat itself
        ("h1", "classic"): ([24, 21], False),
        ("h2", "classic"): ([27, 26, 23, 25, 21], True),
        ("ids", "strict"): ([24, 23, 21], True),
        ("h1", "strict"): ([24, 23, 21], True),
        ("h2", "strict"): ([26, 27, 25, 23, 21], True),
        ("optimal", "strict"): ([24, 22], True),  # whisk 0.9*0.7 beats turn on + beat 0.9*0.3*0.85
    },
}


@pytest.mark.parametrize("label", list(EXPECTED))
def test_every_method_on_the_example(planner: Planner, label: str) -> None:
    goal = next(g for g in load_goals(examples.GOALS) if g.label == label)
    for (method, semantics), (units, ok) in EXPECTED[label].items():
        t = planner.retrieve(goal, method, semantics)
        assert [planner.index.unit_id[u] for u in t.units] == units, (method, semantics)
        assert t.check.ok is ok, (method, semantics, t.check.message)


def test_the_example_separates_the_methods(planner: Planner) -> None:
    """Across the three goals every pair of strict methods retrieves different trees somewhere."""
    goals = load_goals(examples.GOALS)
    trees = {
        m: [planner.retrieve(g, m, "strict").units for g in goals] for m in ("ids", "h1", "h2", "optimal")
    }
    for a, b in [("ids", "h1"), ("h1", "h2"), ("ids", "h2"), ("h1", "optimal"), ("ids", "optimal")]:
        assert trees[a] != trees[b], (a, b)


def test_optimal_scores_on_the_example(planner: Planner) -> None:
    goals = {g.label: g for g in load_goals(examples.GOALS)}
    assert planner.retrieve(goals["smoothie"], "optimal").score == pytest.approx(0.7 * 0.5 * 0.6 * 0.7 * 0.9)
    steps = planner.retrieve(goals["whipped cream"], "optimal", objective="steps")
    assert steps.score == 2 and len(steps.units) == 2
