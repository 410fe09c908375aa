"""Pour-family mechanisms of issue 19's sprinkle and scrape failures, from the official data: the
powders of one vessel are poured in one tipping and each is judged on what was in the vessel; a plate
of particles is tipped where its matter lies; a film poured off its surface is particles again."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from units import obj, unit, unit_of

import executor
import foon
from executor.motion import families as P
from executor.motion import transfer
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from executor.scene.aliases import scene_plan

ALWAYS = executor.RunConfig(seed=0, success="always", max_retries=0, max_replans=0)


def _scene(u):
    return build_scene([u], list(u.inputs), labels=[o.label for o in u.inputs])


def test_the_powders_of_one_bowl_are_poured_in_one_tipping(official_dir: Path) -> None:
    """Official 0045 cook pork chops FU 6: salt and black pepper in one bowl, sprinkled on a chop.
    The pepper's pour took most of the salt along; the salt was then judged on the one particle left
    in the bowl ("0/1 of the salt particles landed") and its second tipping knocked the chop off its
    plate. Both are now judged on the particles the bowl held, and the bowl is tipped once."""
    u = unit_of(official_dir / "0045-cook_pork_chops.txt", "sprinkle", "seasoned")
    scene = _scene(u)
    roles = P.resolve_roles(u, scene)
    assert len(roles.moves) == 2 and roles.moves[0][1:] == roles.moves[1][1:]
    drv = Driver(scene)
    chop = scene.objects[roles.moves[0][2]]
    start = drv.d.xpos[chop.body].copy()
    tips: list[int] = []
    real = transfer.pour_from
    transfer.pour_from = lambda *a, **k: tips.append(1) or real(*a, **k)  # type: ignore[assignment]
    try:
        check = run_primitive(drv, roles)
    finally:
        transfer.pour_from = real  # type: ignore[assignment]
    assert "/4 of the salt" in check.why and "/4 of the black pepper" in check.why, check.why
    assert len(tips) == 1
    assert float(np.linalg.norm(drv.d.xpos[chop.body][:2] - start[:2])) < 0.02  # the chop stays


@pytest.mark.slow
def test_matter_at_a_plates_edge_is_tipped_where_it_lies(official_dir: Path) -> None:
    """Official ACT-0010 choco brownie FU 7 scrape: the instant coffee the scoop left along the plate's
    -y edge; the plate was tipped with that edge over the bowl's middle, the edge swung in from under
    the coffee as it tipped, and it fell where it lay, on the bowl's rim (1/4 landed).
    With the film poured off it being particles again (FU 8's stir), the recipe succeeds."""
    p = foon.load_problem(official_dir / "ACT-0010-choco_brownie.txt")
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    fus = {f["index"]: f for f in r.summary["fus"]}
    assert fus[7]["motion"] == "scrape"
    assert fus[7]["outcome"] == "succeeded", fus[7].get("why")
    assert r.status == "succeeded", r.reason


def test_a_film_poured_off_its_surface_lands_on_the_vessels_floor() -> None:
    """Official ACT-0010 choco brownie FU 8: the instant coffee spooned onto a plate became a film on
    it (it touches only that surface and the table); scraped into a bowl, it fell through the bowl's
    floor onto the table, where the stir's spoon never touched it. Poured off, a film is particles
    again: salt poured onto a plate and from it into a pot lies on the pot's floor."""
    kitchen = [obj("bowl", ingredients=("salt",)), obj("salt", container="bowl"), obj("plate", "empty")]
    onto = unit(kitchen, "pour", [obj("plate", ingredients=("salt",)), obj("salt", container="plate")])
    off = unit(
        [obj("plate", ingredients=("salt",)), obj("salt", container="plate"), obj("pot", "empty")],
        "pour",
        [obj("pot", ingredients=("salt",)), obj("salt", container="pot")],
    )
    b = scene_plan([onto, off], [*kitchen, obj("pot", "empty")], ())
    units = [s.unit for s in b.steps]
    scene = build_scene(units, b.kitchen, (), kinds_of=b.label_of())
    drv = Driver(scene)
    for u in units:
        run_primitive(drv, P.resolve_roles(u, scene))
    pot, salt = scene.objects["pot"], scene.objects["salt"]
    floor_top = float(drv.d.xpos[pot.body][2] - pot.spec.size[2] + 2 * pot.spec.floor)
    inside = [b for b in salt.particles if drv.inside(pot, drv.d.xpos[b], above=0.03)]
    assert inside
    assert all(float(drv.d.xpos[b][2]) > floor_top for b in inside)  # on its floor, not under it
