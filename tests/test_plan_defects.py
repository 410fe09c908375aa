"""Plan defects told apart from physics failures (``executor.defects``), on recipes run as written."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from test_recipe import recipe
from units import obj, unit

import executor
import foon
from executor.defects import cause_of, plan_defect, reconcile
from executor.motion import families as P
from executor.motion.appliance import is_on
from executor.motion.driver import Driver
from executor.motion.perturb import Noise
from executor.motion.primitives import run_primitive
from executor.scene import build_scene

ALWAYS = executor.RunConfig(seed=0, success="always", max_retries=0, max_replans=0)


def test_heat_on_an_appliance_the_plan_never_switches_on_is_a_plan_defect(tmp_path: Path) -> None:
    p = foon.load_problem(recipe(tmp_path, "off"))
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    boil = next(f for f in r.fus if f.motion == "boil")
    assert boil.outcome == "failed" and boil.defect == "appliance-off"
    assert boil.why.startswith("plan defect: boil needs stove on, takes it off, and the plan never switches")
    assert r.status == "failed" and r.defect == "appliance-off" and "(plan defect: boil" in r.reason
    assert cause_of(r) == ("plan defect", "appliance-off")
    fin = r.summary["fus"][-1]
    assert fin["defect"] == "appliance-off" and r.summary["result"]["defect"] == "appliance-off"


def test_an_appliance_the_unit_takes_on_is_on_in_the_scene(tmp_path: Path) -> None:
    """The kitchen's stove is on (the unit takes it on; official 0008): never "stove is off"."""
    p = foon.load_problem(recipe(tmp_path, "on"))
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    boil = next(f for f in r.fus if f.motion == "boil")
    assert boil.outcome == "succeeded", boil.why
    assert r.status == "succeeded" and "stove is off" not in str(r.summary)


def _heat_scene(stove: str):
    switch = unit([obj("stove", "off")], "turn on", [obj("stove", "on")])
    boil = unit([obj("pot", ingredients=("water",)), obj("stove", stove)], "boil", [obj("pot", "boiled")])
    scene = build_scene([switch, boil], [obj("stove", "off")], labels=["pot", "stove"])
    return switch, boil, Driver(scene), P.resolve_roles(boil, scene)


def test_an_off_appliance_the_plan_switched_on_is_physics() -> None:
    switch, boil, drv, roles = _heat_scene("hot")
    check = run_primitive(drv, roles)
    assert not check.ok and "is off" in check.why
    assert plan_defect(boil, roles, drv, []) is not None  # never switched on: the plan's
    assert plan_defect(boil, roles, drv, [switch]) is None  # switched on, off now: the switch's physics


def test_a_heat_that_misses_the_zone_stays_physics() -> None:
    _, boil, drv, roles = _heat_scene("on")
    assert reconcile(boil, roles, drv) and is_on(drv, drv.scene.objects["stove"])
    drv.noise = Noise(aim=(0.12, 0.10), sigma=0.05)  # set down on the stove's corner
    check = run_primitive(drv, roles)
    assert not check.ok and "heated zone" in check.why
    assert plan_defect(boil, roles, drv, []) is None


def test_matter_poured_into_a_label_no_object_is_a_plan_defect() -> None:
    pour = unit(
        [obj("milk", container="carton"), obj("bowl", "empty")],
        "pour",
        [obj("milk", container="muff"), obj("bowl", "empty")],
    )
    scene = build_scene([pour], [obj("milk", container="carton")], labels=["milk", "carton", "bowl"])
    drv = Driver(scene)
    roles = P.resolve_roles(pour, scene)
    check = run_primitive(drv, roles)
    assert not check.ok
    d = plan_defect(pour, roles, drv)
    assert d is not None and d.code == "unknown-destination" and "'muff'" in d.why


@pytest.mark.dataset
@pytest.mark.slow
def test_official_0008s_stove_is_on(official_dir: Path) -> None:
    p = foon.load_problem(official_dir / "0008-buckeye_candy-allrecipes.txt")
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    boil = next(f for f in r.fus if f.motion == "boil")
    assert boil.outcome == "succeeded", boil.why


@pytest.mark.slow
def test_official_0030s_microwave_is_never_switched_on(official_dir: Path) -> None:
    p = foon.load_problem(official_dir / "0030-5_easy_microwave_desserts-chocolate_chip_cookie.txt")
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    assert cause_of(r) == ("plan defect", "appliance-off"), r.reason
    assert "microwave" in r.reason


@pytest.mark.slow
def test_a_sweep_counts_plan_defects_apart_from_physics(tmp_path: Path) -> None:
    """One recipe file, no kitchen (its own), two goals: one run a plan defect, one a success."""
    from executor.sweep import Inputs, Settings, run_sweep
    from executor.sweep.report import summarize
    from executor.sweep.results import load_tables

    goals = tmp_path / "goals.json"
    boiled = {"label": "pot", "states": ["boiled", "on [stove]"], "ingredients": ["water"]}
    filled = {"label": "pot", "states": ["on [stove]"], "ingredients": ["water"]}
    goals.write_text(json.dumps([boiled, filled]), encoding="utf-8")
    inputs = Inputs(files=(str(recipe(tmp_path, "off")),), goals=str(goals))
    settings = Settings(success="always", max_retries=0, max_replans=0)
    run_sweep(inputs, tmp_path / "s", methods=("h1",), seeds=(0,), settings=settings, workers=1)
    runs, attempts, _ = load_tables(tmp_path / "s")
    rows = {r["goal"][:6] + str(r["status"]): r for r in runs.to_pylist()}
    assert {(r["outcome"], r["cause"]) for r in rows.values()} == {
        ("plan defect", "appliance-off"),
        ("success", ""),
    }
    assert "appliance-off" in {a["defect"] for a in attempts.to_pylist()}
    causes = summarize(tmp_path / "s").causes
    assert {(c["outcome"], c["cause"], c["cases"]) for c in causes} == {
        ("plan defect", "appliance-off", 1),
        ("success", "", 1),
    }
