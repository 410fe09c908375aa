"""Mix-family mechanisms the unperturbed official sweep failed on (issue 19), each built from the
recipe's own units: what stands between the stirring tool and the contents, and where it is."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from units import obj, unit

import foon
from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from executor.scene.aliases import scene_plan
from foon.model import FoonObject, FunctionalUnit


def _cover_then_blend(cup: str) -> tuple[list[FoonObject], list[FunctionalUnit]]:
    """Official 0021 (watermelon-strawberry-passion smoothie) FU 19-20: the blender cup holding
    strawberry and sugar syrup is covered with the blender lid, then blended."""
    full = obj(cup, ingredients=("strawberry", "sugar syrup"))
    covered = obj(cup, "covered", ingredients=("strawberry", "sugar syrup"))
    fruit = [obj("strawberry", container=cup), obj("sugar syrup", container=cup)]
    lid = obj("blender lid", "clean")
    cover = unit([full, *fruit, lid], "cover", [covered, *fruit, obj("blender lid", f"on [{cup}]")])
    blend = unit(
        [obj("blender", "on"), covered, *fruit],
        "blend",
        [obj("blender", "on"), covered, obj("strawberry", "liquid", container=cup), fruit[1]],
    )
    return [full, *fruit, lid, obj("blender", "on")], [cover, blend]


def test_a_covered_vessel_is_stirred_with_its_lid_taken_off_and_put_back() -> None:
    """Official 0021 FU 20 and 0084 FU 20 ``blend``: the finger came down on the blender cup's lid
    and drove the cup through the table ("100% of the contents were knocked out of blender cup");
    0074 FU 10 and 0010 FU 10: the lid lay on the food in the blender jar and the stir moved it
    0.5-0.7 cm. The lid is taken off to the table and the contents stirred; a lid as wide as
    the vessel is put back on its rim (a narrower one, put back on ACT-0080's full blender jar, fell
    in and drove the jar through the table)."""
    kitchen, (cover, blend) = _cover_then_blend("blender cup")
    scene = build_scene([cover, blend], kitchen)
    drv = Driver(scene)
    covered = run_primitive(drv, P.resolve_roles(cover, scene))
    assert covered.ok, covered.why
    cup, lid = scene.objects["blender cup"], scene.objects["blender lid"]
    floor = float(drv.d.xpos[cup.body][2])
    check = run_primitive(drv, P.resolve_roles(blend, scene))
    assert check.ok, check.why
    assert abs(float(drv.d.xpos[cup.body][2]) - floor) < 0.005, "the stir moved the cup up or down"
    assert drv.inside(cup, drv.d.xpos[lid.body], above=0.03), "the lid was not put back on the cup"


def test_what_a_repeated_cover_puts_on_a_vessel_lies_on_the_steps_own_vessel(official_dir: Path) -> None:
    """Official 0084 (watermelon lemonade, its sub-plan repeated) FU 28 ``cover``: the lid the step
    puts ``on [blender cup]`` went on the first blender cup, which the first cover had covered
    ("blender lid #2 landed 0.0 cm outside blender cup"), not on the step's blender cup #4. An ``on
    [X]`` names the step's instance of ``X``, as an ``in [X]`` does."""
    p = foon.load_problem(official_dir / "0084-watermelon_lemonade.txt")
    tree = foon.retrieve(p, "h1")
    b = scene_plan(tree.units, p.kitchen, p.utensils)
    covers = [sb for u, sb in zip(tree.units, b.steps, strict=True) if u.motion.name == "cover"]
    assert len(covers) >= 2
    for sb in covers:
        cup = next(lab for lab in sb.inputs if lab.startswith("blender cup"))
        lid = next(o for o in sb.unit.outputs if o.label.startswith("blender lid"))
        assert P.place(lid) == cup, (sb.inputs, lid)


def test_a_food_folded_over_its_filling_is_a_shape_change_and_folding_into_batter_a_mix() -> None:
    """Official 0070 (gyoza) FU 12 ``fold``: the finger stirred the dumpling wrapper (a flat vessel in
    the scene) and pushed the filling off it ("100% of the contents were knocked out"); 0028 FU 15
    stirred the plate under the tortilla ("plate #11 holds nothing to mix"). Folding a food over what
    it holds changes its shape: symbolic. Chocolate chips folded into the batter (ACT-0009, the
    batter gains them) stay a mix."""
    wrapper = obj("dumpling wrapper", ingredients=("gyoza filling",), container="hand")
    filling = obj("gyoza filling", "on [wrapper]")
    gyoza = unit(
        [wrapper, filling],
        "fold",
        [
            obj("dumpling", "wrapped", ingredients=("gyoza filling",), container="hand"),
            obj("gyoza filling", container="dumpling"),
        ],
    )
    plate, tortilla = (
        obj("plate", ingredients=("tortilla",)),
        obj("tortilla", "on [plate]", ingredients=("cheese",)),
    )
    quesadilla = unit([plate, tortilla], "fold", [obj("tortilla", "folded {cheese}", "on [plate]")])
    bowl = obj("bowl", ingredients=("muffin batter", "chocolate chip"))
    batter = obj("muffin batter", ingredients=("flour",), container="bowl")
    chips = obj("chocolate chip", container="bowl")
    muffin = unit(
        [obj("spatula"), bowl, batter, chips],
        "fold",
        [bowl, obj("muffin batter", ingredients=("flour", "chocolate chip"), container="bowl")],
    )
    for u in (gyoza, quesadilla):
        scene = build_scene([u], list(u.inputs))
        roles = P.resolve_roles(u, scene)
        assert roles.symbolic and "folded over" in roles.note, roles
    scene = build_scene([muffin], list(muffin.inputs))
    assert P.resolve_roles(muffin, scene).family == P.MIX


def test_a_tool_dips_into_a_solid_that_lies_on_the_table() -> None:
    """Official 0083 (pastel) FU 9 ``scoop`` butter (a stick) onto a spoon, 0074 (tuna patties) FU 28
    ``insert`` the garlic into the garlic press: neither lies in a vessel, and the dip failed ("no
    vessel holds butter for the spoon to dip into"). The tool dips into the matter where it lies."""
    butter, spoon = obj("butter", "stick"), obj("spoon", "clean", "empty")
    scoop = unit(
        [butter, spoon],
        "scoop",
        [obj("butter", "stick", "on [spoon]"), obj("spoon", ingredients=("butter",))],
    )
    scene = build_scene([scoop], [butter, spoon])
    drv = Driver(scene)
    b = scene.objects["butter"]
    start = drv.d.xpos[b.body].copy()
    check = run_primitive(drv, P.resolve_roles(scoop, scene))
    assert check.ok, check.why
    assert abs(float(drv.d.xpos[b.body][2] - start[2])) < 0.005, "the spoon pressed the butter into the table"


def test_the_stirring_finger_goes_down_beside_a_solid_not_onto_it() -> None:
    """Official 0053 (beef enchiladas) FU 2 ``cook and stir``: the stirring path starts in the middle of
    the pan, where the ground beef lay; the finger came down on it, pressed it into the pan's floor
    and shot it out ("100% of the contents were knocked out of cooking pan"). The finger goes down
    at the first point of its path clear of the solid."""
    stove = obj("stove", "on", "with [pan]")
    pan = obj("cooking pan", ingredients=("ground beef",), container="stove")
    beef = obj("ground beef", "uncooked", container="cooking pan")
    stir = unit([stove, pan, beef], "cook and stir", [obj("ground beef", "cooked", container="cooking pan")])
    scene = build_scene([stir], [stove, pan, beef])
    m, d = scene.model, scene.data
    vessel, b = scene.objects["cooking pan"], scene.objects["ground beef"]
    j = int(m.body_jntadr[b.body])  # where the run's beef lay: in the middle of the pan
    c = d.xpos[vessel.body]
    floor = c[2] - vessel.spec.size[2] + 2 * vessel.spec.floor
    d.qpos[m.jnt_qposadr[j] : m.jnt_qposadr[j] + 3] = (c[0], c[1], floor + b.spec.size[2] + 0.001)
    mujoco.mj_forward(m, d)
    check = run_primitive(Driver(scene), P.resolve_roles(stir, scene))
    assert check.ok, check.why


def test_a_solid_that_fills_the_vessel_leaves_the_stir_path_as_it_was() -> None:
    """A ground paste filling a mortar leaves no room beside it: the tool is not sent down between it
    and the wall (official EPIC-P04_23 FU 74, 86% of the contents levered out); a small solid in a wide
    pan still moves the start beside it (0053)."""
    from executor.motion.tooling import _beside_room

    tool = np.array([0.006, 0.006, 0.05])
    small = (np.zeros(2), np.array([0.015, 0.012]))
    filling = (np.zeros(2), np.array([0.036, 0.035]))
    assert _beside_room([small, filling], (0.04, 0.04), tool) == [small]
