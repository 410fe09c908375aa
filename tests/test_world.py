"""The symbolic world of a run: stock kitchen, counted objects, consumption; a plan whose steps
repeat runs step for step."""

from __future__ import annotations

from test_retrieval_helpers import fu, kitchen, obj
from test_tasktree import REPEATS, _repeated_tree

from executor.runner import RunConfig, execute
from executor.world import World
from foon.universal import Foon


def test_kitchen_is_stock_made_objects_are_counted() -> None:
    w = World(kitchen("bowl:empty", "flour"))
    make = fu(["bowl:empty", "flour"], "pour", ["bowl{flour}"])
    use = fu(["bowl{flour}"], "bake", ["cake"])
    w.apply(make)
    w.apply(make)
    assert w.count(obj("bowl{flour}")) == 2 and w.count(obj("bowl:empty")) is None
    assert obj("bowl:empty") in w and obj("flour") in w  # stock: never used up
    w.apply(use)
    assert w.count(obj("bowl{flour}")) == 1 and w.missing(use) is None
    w.apply(use)
    assert w.missing(use) == obj("bowl{flour}") and w.count(obj("cake")) == 2
    assert w.counts() == {obj("cake"): 2}


def test_a_counted_kitchen_object_runs_out() -> None:
    w = World(kitchen("bowl:empty", "flour"), {obj("bowl:empty"): 1})
    make = fu(["bowl:empty", "flour"], "pour", ["bowl{flour}"])
    changes = w.apply(make)
    assert [(c.before, c.after) for c in changes] == [
        (obj("bowl:empty"), obj("bowl{flour}")),  # paired by label
        (obj("flour"), None),  # consumed (a stock object: still present)
    ]
    assert obj("flour") in w
    assert w.missing(make) == obj("bowl:empty")


def test_a_plan_with_a_repeated_step_runs_to_the_goal() -> None:
    t = _repeated_tree()
    res = execute(
        t,
        foon=Foon.from_units(REPEATS),
        kitchen=kitchen("bowl:empty", "flour", "egg", "milk", "whisk!"),
        motions={},
        config=RunConfig(success="always"),
    )
    assert res.status == "succeeded" and res.fus_executed == 5
    assert [f.plan_index for f in res.fus] == [0, 1, 2, 3, 4]
    assert obj("g") in res.final_state and obj("bowl{flour}") not in res.final_state
