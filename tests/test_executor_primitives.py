"""Each primitive family on a minimal scene: the check passes for the right motion and fails when the
motion is aimed at a deliberately wrong target. Also: the motion → family table and the kinds table."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from executor import primitives as P
from executor.kinds import APPLIANCE, CONTAINER, GENERIC, INGREDIENT, PARTICLE, UTENSIL, classify
from executor.scene import build_scene
from foon.model import FoonObject, FunctionalUnit, Motion

EXAMPLES = Path(__file__).resolve().parents[1] / "foon" / "examples"


def obj(
    label: str, *states: str, ingredients: tuple[str, ...] = (), container: str | None = None
) -> FoonObject:
    return FoonObject.make(label, states, ingredients, container)


def unit(ins: list[FoonObject], motion: str, outs: list[FoonObject]) -> FunctionalUnit:
    return FunctionalUnit(tuple(ins), Motion(motion), tuple(outs))


def run(u: FunctionalUnit, labels: list[str], kitchen: list[FoonObject] = (), aim: str | None = None):
    scene = build_scene([u], kitchen, labels=labels)
    drv = P.Driver(scene)
    roles = P.resolve_roles(u, scene)
    return roles, P.run_primitive(drv, roles, aim=aim), drv


CASES = {
    "carry": (
        unit([obj("banana", "cut"), obj("bowl", "empty")], "add", [obj("bowl", ingredients=("banana",))]),
        ["banana", "bowl", "plate"],
        [],
        "plate",
    ),
    "pour": (
        unit(
            [obj("bowl", "empty"), obj("milk", container="carton")],
            "pour",
            [obj("bowl", ingredients=("milk",))],
        ),
        ["bowl", "milk", "carton", "pot"],
        [obj("milk", container="carton")],
        "pot",
    ),
    "cut": (
        unit([obj("tomato", "whole"), obj("knife")], "dice", [obj("tomato", "diced"), obj("knife")]),
        ["tomato", "knife", "banana"],
        [],
        "banana",
    ),
    "mix": (
        unit(
            [obj("bowl", ingredients=("egg",)), obj("whisk")],
            "whisk",
            [obj("bowl", "whisked", ingredients=("egg",)), obj("whisk")],
        ),
        ["bowl", "whisk", "pot"],
        [],
        "pot",
    ),
    "switch": (
        unit([obj("stove", "off")], "turn on", [obj("stove", "on")]),
        ["stove", "mixer"],
        [],
        "mixer",
    ),
    "generic": (
        unit([obj("glass", "empty")], "rinse", [obj("glass", "empty")]),
        ["glass", "plate"],
        [],
        "plate",
    ),
}


@pytest.mark.parametrize("family", sorted(CASES))
def test_primitive_passes_for_the_right_motion(family: str) -> None:
    u, labels, kitchen, _ = CASES[family]
    roles, check, _ = run(u, labels, kitchen)
    assert roles.family == family
    assert check.ok, check.why


@pytest.mark.parametrize("family", sorted(CASES))
def test_primitive_fails_for_a_wrong_target(family: str) -> None:
    u, labels, kitchen, decoy = CASES[family]
    roles, check, _ = run(u, labels, kitchen, aim=decoy)
    assert roles.family == family
    assert not check.ok, check.why


def test_switch_off_turns_the_knob_back() -> None:
    u = unit([obj("stove", "on")], "turn off", [obj("stove", "off")])
    scene = build_scene([u], [obj("stove", "on")], labels=["stove"])
    so = scene.objects["stove"]
    assert scene.data.qpos[so.knob_qpos] > 1.0  # starts on, from the kitchen state
    roles = P.resolve_roles(u, scene)
    assert not roles.switch_on
    check = P.run_primitive(P.Driver(scene), roles)
    assert check.ok, check.why
    assert scene.data.qpos[so.knob_qpos] <= P.SWITCH_OFF_MAX


def test_cut_changes_the_look_of_the_object() -> None:
    u, labels, kitchen, _ = CASES["cut"]
    scene = build_scene([u], kitchen, labels=labels)
    g = scene.objects["tomato"].geoms[0]
    before = (scene.model.geom_rgba[g].copy(), scene.model.geom_size[g].copy())
    check = P.run_primitive(P.Driver(scene), P.resolve_roles(u, scene))
    assert check.ok
    assert (scene.model.geom_rgba[g][:3] < before[0][:3]).all()
    assert scene.model.geom_size[g][2] < before[1][2]


def test_carry_of_a_liquid_is_a_pour() -> None:
    u = unit(
        [obj("bowl", "empty"), obj("sugar", container="jar")], "add", [obj("bowl", ingredients=("sugar",))]
    )
    roles, check, _ = run(u, ["bowl", "sugar", "jar"], [obj("sugar", container="jar")])
    assert roles.family == "pour" and "pour" in roles.note
    assert check.ok, check.why


def test_grasp_needs_the_gripper_at_the_site() -> None:
    u, labels, kitchen, _ = CASES["carry"]
    scene = build_scene([u], kitchen, labels=labels)
    drv = P.Driver(scene)
    banana = scene.objects["banana"]
    assert not drv.grasp(banana.site, banana.eq)  # gripper is at its home, far away
    drv.move_to(drv.site_pos(banana))
    assert drv.grasp(banana.site, banana.eq)
    drv.release()
    assert not drv.holding


def test_example_motions_are_all_in_the_table() -> None:
    names = [
        line.split("\t")[0] for line in (EXAMPLES / "motions.txt").read_text().splitlines() if line.strip()
    ]
    assert names
    missing = [n for n in names if n not in P.FAMILY]
    assert not missing


@pytest.mark.dataset
def test_every_course_motion_maps_to_a_family(course_dir: Path) -> None:
    names = [
        line.split("\t")[0].strip().lower()
        for line in (course_dir / "motion.txt").read_text().splitlines()
        if line.strip()
    ]
    assert len(names) > 100
    missing = [n for n in names if n not in P.FAMILY]
    assert not missing, missing
    assert {P.family_of(n) for n in names} == set(P.FAMILIES)


def test_family_fallbacks() -> None:
    assert P.family_of("Chop*") == "cut"
    assert P.family_of("chop finely") == "cut"  # first word
    assert P.family_of("levitate") == "generic"


def test_kinds_table_and_fallbacks() -> None:
    assert classify("mixing bowl").kind == CONTAINER
    assert classify("knife").kind == UTENSIL
    assert classify("oven").kind == APPLIANCE
    assert classify("milk").kind == PARTICLE
    assert classify("banana").kind == INGREDIENT
    assert classify("red onion").rule == "head word"
    assert classify("chicken breast").rule == "keyword"
    assert classify("frobnicator", ["frobnicator"]).rule == "utensils list"
    unknown = classify("zorblax")
    assert unknown.kind == GENERIC and not unknown.known


def test_a_second_turn_on_keeps_the_knob_on() -> None:
    """The grasp keeps the knob's angle relative to the gripper (a regression: the compiler marks a site
    aligned with its body "same frame", which made the weld snap the knob back to the gripper's yaw)."""
    u, labels, kitchen, _ = CASES["switch"]
    scene = build_scene([u], kitchen, labels=labels)
    drv = P.Driver(scene)
    roles = P.resolve_roles(u, scene)
    for _ in range(2):
        check = P.run_primitive(drv, roles)
        assert check.ok, check.why
    knob = scene.objects["stove"].knob_site
    assert scene.model.site_sameframe[knob] != 0  # restored on release


def test_a_grasp_keeps_the_objects_orientation() -> None:
    u, labels, kitchen, _ = CASES["carry"]
    scene = build_scene([u], kitchen, labels=labels)
    drv = P.Driver(scene)
    banana = scene.objects["banana"]
    drv.move_to(drv.site_pos(banana), P._quat_about((0, 0, 1), 0.7))  # gripper yawed, banana not
    before = scene.data.xquat[banana.body].copy()
    assert drv.grasp(banana.site, banana.eq)
    drv.move_to(drv.pos + np.array([0.0, 0.0, 0.1]))
    assert np.allclose(scene.data.xquat[banana.body], before, atol=1e-3)


def test_a_retried_pour_finds_the_material_already_in_the_target() -> None:
    u, labels, kitchen, decoy = CASES["pour"]
    scene = build_scene([u], kitchen, labels=labels)
    drv = P.Driver(scene)
    roles = P.resolve_roles(u, scene)
    assert P.run_primitive(drv, roles).ok
    again = P.run_primitive(drv, roles)
    assert again.ok and "already in" in again.why
    # poured into the decoy instead, the retry pours from the vessel that now holds the milk
    scene = build_scene([u], kitchen, labels=labels)
    drv = P.Driver(scene)
    assert not P.run_primitive(drv, roles, aim=decoy).ok
    pot = scene.objects[decoy]
    assert P._holder(drv, list(scene.objects["milk"].particles), exclude="bowl") == pot
    assert P.run_primitive(drv, roles).ok


def test_the_blade_turns_away_from_a_tall_neighbour() -> None:
    import mujoco

    u = unit([obj("tomato", "whole"), obj("knife")], "slice", [obj("tomato", "sliced"), obj("knife")])
    scene = build_scene([u], [], labels=["tomato", "knife", "pot"])
    m, d = scene.model, scene.data
    tomato, pot = scene.objects["tomato"], scene.objects["pot"]
    adr = m.jnt_qposadr[m.body_jntadr[pot.body]]
    d.qpos[adr : adr + 3] = d.xpos[tomato.body] + np.array([0.135, 0.0, 0.032])  # beside it, along x
    mujoco.mj_forward(m, d)
    drv = P.Driver(scene)
    roles = P.resolve_roles(u, scene)
    assert drv.pick(scene.objects["knife"])
    assert P._blade_yaw(drv, scene.objects["knife"], tomato) != 0.0
    drv.put_back(scene.objects["knife"])
    before = d.xpos[pot.body].copy()
    check = P.run_primitive(drv, roles)
    assert check.ok, check.why
    assert np.linalg.norm(d.xpos[pot.body] - before) < 0.01  # the blade did not shove the pot aside
