"""PDDL export: one ground action per FU, parsed back by unified-planning's PDDL reader; and
``--method plan`` (a classical planner through unified-planning + up-fast-downward) as an oracle:
every strict method is executable exactly when the planner finds a plan, and ``optimal
--objective steps`` is never shorter than the planner's (optimal) plan.

The planner tests are slow (each solve starts the Fast Downward translator) and need the
``planner`` extra; they skip with a reason without it.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from retrieval_helpers import foon as make_foon
from retrieval_helpers import fu, kitchen, obj
from test_properties import MOTIONS, fixpoint_rounds, foons

from foon.errors import FoonError
from foon.model import FoonObject
from foon.pddl import texts
from foon.retrieval import Planner
from foon.tasktree import check_units
from foon.universal import Foon

HAVE_PLANNER = all(importlib.util.find_spec(m) for m in ("unified_planning", "up_fast_downward"))
WHY = "needs the planner extra: pip install -e '.[planner]'"
needs_planner = pytest.mark.skipif(not HAVE_PLANNER, reason=WHY)

BOWLS = make_foon(
    fu(["bowl:empty", "flour"], "pour", ["bowl{flour}"]),  # 0
    fu(["bowl:empty", "sugar"], "pour", ["bowl{sugar}"]),  # 1
    fu(["bowl{flour}", "bowl{sugar}", "whisk!"], "combine", ["g", "whisk!"]),  # 2: the whisk stays
    fu(["cupboard"], "take", ["bowl:empty", "cupboard"]),  # 3
    fu(["g", "whisk!"], "stir", ["g", "whisk!"]),  # 4: a no-op, left out
)


@pytest.mark.slow
def test_pddl_has_one_ground_action_per_fu_and_parses_back(tmp_path: Path) -> None:
    pytest.importorskip("unified_planning", reason=WHY)
    from unified_planning.io import PDDLReader

    p = Planner(BOWLS, kitchen("bowl:empty", "flour", "sugar", "cupboard", "whisk!"))
    model = p.ground_model(obj("g"))
    domain, problem = texts(model)
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(problem)
    up = PDDLReader().parse_problem(str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl"))
    assert [a.name for a in up.actions] == ["fu0-pour", "fu1-pour", "fu2-combine"]
    combine = up.action("fu2-combine")
    assert len(combine.preconditions[0].args) == 3  # its three inputs
    deleted = {str(e.fluent) for e in combine.effects if e.value.is_false()}
    added = {str(e.fluent) for e in combine.effects if e.value.is_true()}
    oid = p.index.obj_id
    assert deleted == {f"o{oid[obj('bowl{flour}')]}", f"o{oid[obj('bowl{sugar}')]}"}  # not the whisk
    assert added == {f"o{oid[obj('g')]}"}
    pour = up.action("fu0-pour")
    assert not any(e.value.is_false() for e in pour.effects)  # the kitchen's bowl and flour are stock
    # the cupboard's FU is not in the cone: a stock bowl is never made
    assert len(up.goals) == 1 and sum(up.initial_values[f].is_true() for f in up.initial_values) == 4


def test_pddl_of_a_counted_kitchen_deletes_its_objects_and_refuses_counts_above_one() -> None:
    once = Planner(BOWLS, kitchen("bowl:empty", "flour", "sugar", "cupboard"), counts={obj("bowl:empty"): 1})
    domain, _ = texts(once.ground_model(obj("g")))
    bowl = f"o{once.index.obj_id[obj('bowl:empty')]}"
    assert f"(not ({bowl}))" in domain and "(:action fu3-take" in domain
    twice = Planner(BOWLS, kitchen("bowl:empty", "flour"), counts={obj("bowl:empty"): 2})
    with pytest.raises(FoonError, match="count above 1"):
        twice.ground_model(obj("g"))


def test_cli_writes_domain_and_problem(tmp_path: Path, course_dir: Path) -> None:
    from foon_cli.cli import main

    c = course_dir
    rc = main(
        [
            "retrieve",
            str(c / "FOON.txt"),
            "--kitchen",
            str(c / "kitchen.json"),
            "--goals",
            str(c / "goal_nodes.json"),
            "--goal",
            "macaroni",
            "--format",
            "pddl",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 0
    domain = (tmp_path / "domain.pddl").read_text()
    assert domain.startswith("; FOON domain") and "(:requirements :strips)" in domain
    assert "(:goal (and (o" in (tmp_path / "problem.pddl").read_text()


def test_plan_without_the_extra_is_one_line_naming_it(monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real = builtins.__import__

    def no_up(name: str, *a, **k):  # type: ignore[no-untyped-def]
        if name.startswith(("unified_planning", "up_fast_downward")):
            raise ImportError(name)
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_up)
    p = Planner(BOWLS, kitchen("bowl:empty", "flour", "sugar", "whisk!"))
    with pytest.raises(FoonError, match=r"pip install 'foon\[planner\]'") as e:
        p.retrieve(obj("g"), "plan")
    assert "\n" not in str(e.value)


# -- the planner as an oracle -----------------------------------------------------------------------
def _oracle(foon: Foon, kit: list[FoonObject], goal: FoonObject) -> None:
    from foon.retrieval import classical

    p = Planner(foon, kit, MOTIONS)
    if goal in kit:
        return
    planned = classical.solve(p.ground_model(goal), "optimal")
    assert planned.plan is not None or planned.status == "unsolvable_proven", planned.status
    found = planned.plan is not None
    assert found == (goal in fixpoint_rounds(foon, kit))
    if found:
        units = [foon.units[u] for u in planned.plan]
        assert check_units(units, kit, goal).ok  # the planner's plan passes the same check
    for method in ("ids", "h1", "h2", "optimal"):
        t = p.retrieve(goal, method, "strict")
        assert t.check.ok == found, (method, t.check.message)
    if found:
        steps = p.retrieve(goal, "optimal", "strict", objective="steps")
        assert len(steps.units) >= len(planned.plan)


@pytest.mark.slow
@needs_planner
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(foons(max_units=6))
def test_strict_methods_agree_with_the_planner_on_random_foons(
    case: tuple[Foon, list[FoonObject], FoonObject],
) -> None:
    _oracle(*case)


@pytest.mark.slow
@pytest.mark.dataset
@needs_planner
def test_plan_method_on_course_goals(course_dir: Path) -> None:
    """A few course goals (each solve costs seconds): the plan method's tree is executable, every
    strict method is, and optimal --objective steps is never shorter."""
    from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
    from foon.loading import load_foon

    c = course_dir
    p = Planner(
        load_foon([c / "FOON.txt"]),
        load_kitchen(c / "kitchen.json"),
        load_motion_table(c / "motion.txt"),
        load_utensils(c / "utensils.txt"),
    )
    goals = {g.label: g for g in load_goals(c / "goal_nodes.json")}
    for label in ("sweet potato", "vinaigrette", "cocktail", "club sandwich"):
        g = goals[label]
        t = p.retrieve(g, "plan")
        assert t.check.ok and t.units, (label, t.check.message)
        for method in ("ids", "h1", "h2", "optimal"):
            assert p.retrieve(g, method).check.ok, (label, method)
        assert len(p.retrieve(g, "optimal", objective="steps").units) >= len(t.units), label
    t = p.retrieve(goals["whipped cream"], "plan")  # the fixpoint does not reach it: no planner call
    assert not t.check.ok and "cannot be made" in t.check.message


@pytest.mark.slow
@needs_planner
def test_the_planner_writes_nothing_into_the_working_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    p = Planner(BOWLS, kitchen("bowl:empty", "flour", "sugar", "whisk!"))
    t = p.retrieve(obj("g"), "plan")
    assert t.check.ok and len(t.units) == 3 and t.score == 3
    assert list(tmp_path.iterdir()) == []
