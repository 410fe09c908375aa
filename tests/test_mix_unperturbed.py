"""Mix-family mechanisms the unperturbed official sweep failed on (issue 19), each built from the
recipe's own units: what stands between the stirring tool and the contents, and where it is."""

from __future__ import annotations

from pathlib import Path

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
    0.5-0.7 cm. The lid is taken off to the table, the contents stirred, and the lid put back."""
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
