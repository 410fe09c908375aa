"""Property tests on random small FOONs (hypothesis).

* every strict plan passes the check, and every strict method (ids, h1, h2, optimal) returns
  one exactly when the goal is achievable: reached by a forward fixpoint from the (stock)
  kitchen, computed here independently; a goal it reaches called unreachable is the bug;
* with a counted kitchen (every object once) strict plans still pass the counted check;
* optimal is never worse than the strict h1 plan on its own objective (the AND-OR cost of a
  plan is evaluated independently here);
* ids's depth is the goal's fixpoint round, the least depth of any plan.
"""

from __future__ import annotations

import math
from functools import cache

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from profiles import examples

from foon.model import FoonObject, FunctionalUnit, Motion
from foon.retrieval import retrieve
from foon.tasktree import check_units
from foon.universal import Foon

LABELS = ["a", "b", "c", "d"]  # few labels and states: shared objects, cycles and consumption are common
STATES = ["s0", "s1"]
MOTIONS = {"m0": 0.2, "m1": 0.5, "m2": 0.9, "m3": 1.0}
OBJECTS = [FoonObject.make(label, [state]) for label in LABELS for state in STATES]
SETTINGS = settings(max_examples=examples(300), deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def foons(
    draw: st.DrawFn, max_units: int = 7, monotone: bool = False
) -> tuple[Foon, list[FoonObject], FoonObject]:
    n = draw(st.integers(1, max_units))
    units = []
    for _ in range(n):
        ins = draw(st.lists(st.sampled_from(OBJECTS), min_size=1, max_size=3, unique=True))
        pool = [o for o in OBJECTS if not monotone or o.label not in {i.label for i in ins}]
        outs = draw(st.lists(st.sampled_from(pool), min_size=1, max_size=2, unique=True))
        units.append(FunctionalUnit(tuple(ins), Motion(draw(st.sampled_from(sorted(MOTIONS)))), tuple(outs)))
    foon = Foon.from_units(units)
    kitchen = draw(st.lists(st.sampled_from(OBJECTS), max_size=4, unique=True))
    made = sorted({o for u in foon.units for o in u.outputs}, key=OBJECTS.index)
    goal = draw(st.sampled_from(made))
    return foon, kitchen, goal


def _o(spec: str) -> FoonObject:
    label, state = spec.split(":")
    return FoonObject.make(label, [state])


def _case(
    units: list[tuple[list[str], list[str]]], kitchen: list[str], goal: str
) -> tuple[Foon, list[FoonObject], FoonObject]:
    fus = [FunctionalUnit(tuple(map(_o, i)), Motion("m2"), tuple(map(_o, o))) for i, o in units]
    return Foon.from_units(fus), [_o(k) for k in kitchen], _o(goal)


# making one input uses up another (a:s0 becomes a:s1): the inputs must be revisited
SIBLING_CONSUMES = _case([(["a:s0", "a:s1"], ["b:s0"]), (["a:s0"], ["a:s1"])], ["a:s0"], "b:s0")
# d:s0 is made at depth 1 for b:s0 and reused by b:s1 on the other branch: the plan is 4 deep
SHARED_DEEPER = _case(
    [
        (["b:s0", "c:s0"], ["a:s0"]),
        (["d:s0"], ["b:s0"]),
        (["c:s1"], ["d:s0"]),
        (["b:s1"], ["c:s0"]),
        (["d:s0"], ["b:s1"]),
    ],
    ["c:s1"],
    "a:s0",
)


def fixpoint_rounds(foon: Foon, kitchen: list[FoonObject]) -> dict[FoonObject, int]:
    """Round in which each object first becomes achievable (kitchen 0; bare outputs make nothing)."""
    rounds = dict.fromkeys(kitchen, 0)
    r = 0
    while True:
        r += 1
        new = {
            o
            for u in foon.units
            if all(i in rounds for i in u.inputs)
            for o in u.outputs
            if not o.is_bare and o not in rounds
        }
        if not new:
            return rounds
        rounds.update(dict.fromkeys(new, r))


@SETTINGS
@given(foons(), st.sampled_from(["ids", "h1", "h2", "optimal"]))
@example(SIBLING_CONSUMES, "ids")
@example(SIBLING_CONSUMES, "h2")
@example(SHARED_DEEPER, "h1")
def test_strict_plans_pass_the_check_exactly_for_achievable_goals(
    case: tuple[Foon, list[FoonObject], FoonObject], method: str
) -> None:
    foon, kitchen, goal = case
    t = retrieve(foon, goal, kitchen, method, "strict", MOTIONS)
    achievable = goal in fixpoint_rounds(foon, kitchen)
    assert t.check.ok == achievable, (method, t.check.message)
    if t.units:
        assert check_units(t.units, kitchen, goal).ok
    if not achievable:
        assert t.units == () and "cannot be made" in t.check.message


@SETTINGS
@given(foons(), st.sampled_from(["ids", "h1", "h2", "optimal"]))
def test_strict_plans_with_a_counted_kitchen_pass_the_counted_check(
    case: tuple[Foon, list[FoonObject], FoonObject], method: str
) -> None:
    foon, kitchen, goal = case
    once = dict.fromkeys(kitchen, 1)
    t = retrieve(foon, goal, kitchen, method, "strict", MOTIONS, counts=once)
    if t.units:
        assert t.check.ok and check_units(t.units, kitchen, goal, once).ok
    elif goal not in kitchen:
        assert not t.check.ok and t.check.message


def and_or_cost(
    units: tuple[FunctionalUnit, ...], kitchen: list[FoonObject], goal: FoonObject, weight
) -> float:  # type: ignore[no-untyped-def]
    """Least AND-OR cost of ``goal`` using only ``units``, each FU's inputs made by earlier FUs."""
    have = set(kitchen)

    @cache
    def cost(o: FoonObject, k: int) -> float:
        if o in have:
            return 0.0
        best = math.inf
        for j in range(k):
            u = units[j]
            if o in u.outputs and not o.is_bare:
                best = min(best, weight(u) + sum(cost(i, j) for i in dict.fromkeys(u.inputs)))
        return best

    return cost(goal, len(units))


@SETTINGS
@given(foons(), st.sampled_from(["rate", "steps"]))
def test_optimal_is_never_worse_than_h1(
    case: tuple[Foon, list[FoonObject], FoonObject], objective: str
) -> None:
    foon, kitchen, goal = case
    h1 = retrieve(foon, goal, kitchen, "h1", "strict", MOTIONS)
    opt = retrieve(foon, goal, kitchen, "optimal", "strict", MOTIONS, objective=objective)
    if not h1.check.ok:
        return
    if objective == "steps":
        h1_cost = and_or_cost(h1.units, kitchen, goal, lambda u: 1.0)
        opt_cost = opt.score if opt.units or goal not in kitchen else 0.0
        assert opt_cost is not None and opt_cost <= h1_cost + 1e-9
    else:
        h1_cost = and_or_cost(h1.units, kitchen, goal, lambda u: -math.log(MOTIONS[u.motion.base]))
        opt_score = opt.score if goal not in kitchen else 1.0
        assert opt_score is not None and opt_score >= math.exp(-h1_cost) - 1e-12


@SETTINGS
@given(foons())
@example(SHARED_DEEPER)
def test_ids_depth_is_the_fixpoint_round(case: tuple[Foon, list[FoonObject], FoonObject]) -> None:
    foon, kitchen, goal = case
    rounds = fixpoint_rounds(foon, kitchen)
    t = retrieve(foon, goal, kitchen, "ids", "strict")
    assert t.check.ok == (goal in rounds)
    if t.units:
        assert f"ids: shallowest plan at depth {rounds[goal]}" in t.notes
