"""The symbolic world of a run: stock kitchen, counted objects, consumption; a plan whose steps
repeat runs step for step."""

from __future__ import annotations

import pytest
from retrieval_helpers import fu, kitchen, obj
from test_tasktree import REPEATS, _repeated_tree

from executor.run_loop import RunConfig, execute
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
    # the changes of what is present: the bowl's last instance becomes the bowl of flour (paired by
    # label); stock flour is consumed but still present, so it does not change
    assert [(c.before, c.after) for c in changes] == [(obj("bowl:empty"), obj("bowl{flour}"))]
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


@pytest.mark.slow
def test_a_recorded_plan_with_a_repeated_step_passes_the_audit(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Stock objects used twice and an object made twice: the recorded transitions still chain."""
    import executor
    from foon.problem import Problem

    t = _repeated_tree()
    p = Problem(
        foon=Foon.from_units(REPEATS),
        goal=t.goal,
        kitchen=tuple(kitchen("bowl:empty", "flour", "egg", "milk", "whisk!")),
        motions={},
        utensils=frozenset(),
        inputs=(),
    )
    r = executor.run(t, p, out=tmp_path / "run", config=RunConfig(success="always"))
    assert r.status == "succeeded" and r.fus_executed == 5
    for name in ("run.mcap", "run.rrd"):
        report = executor.audit(tmp_path / "run" / name)
        assert report.ok, [c for c in report.checks if not c.ok]
