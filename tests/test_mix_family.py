"""Mix-family units of the official recipes that failed unperturbed (issue 19, second round), each
from the recipe's own plan: which instance a mix takes, where ground matter starts and lands."""

from __future__ import annotations

from pathlib import Path

from units import obj, unit

import foon
from executor.scene.aliases import scene_plan
from foon.binding import Binding
from foon.model import FunctionalUnit


def _plan(path: Path) -> tuple[list[FunctionalUnit], Binding]:
    p = foon.load_problem(path)
    tree = foon.retrieve(p, "h1")
    return list(tree.units), scene_plan(tree.units, p.kitchen, p.utensils)


def test_an_instance_consumed_is_not_taken_again_as_it_was(official_dir: Path) -> None:
    """Official 0074 (tuna patties) cracks two eggs into two bowls, beats the second and pours it into
    the patty mix; the plan then beats the first. The second egg, pooled twice when its crack made
    it, stayed in the pool of unbeaten eggs when the beat consumed it: the last mix took it again,
    and stirred the first bowl, which held no egg of its own in the scene ("bowl holds nothing to
    mix")."""
    units, b = _plan(official_dir / "0074-tuna_patties.txt")
    cracked_into = {
        sb.outputs[1]: sb.outputs[0] for u, sb in zip(units, b.steps, strict=True) if u.motion.name == "crack"
    }
    beats = [
        sb
        for u, sb in zip(units, b.steps, strict=True)
        if u.motion.name == "mix" and len(sb.inputs) == 3 and sb.inputs[1] in cracked_into
    ]
    assert len(beats) >= 2
    for sb in beats:  # each beat (bowl, egg, fork) takes the egg its own bowl holds
        assert cracked_into[sb.inputs[1]] == sb.inputs[0], sb.inputs


def test_a_mixed_vessel_takes_what_it_contains_though_written_elsewhere(official_dir: Path) -> None:
    """Official 0034 (mushroom soup) FU 2 ``mix`` takes the measuring cup ``contains {chicken
    broth,flour}`` and the flour still written ``in [bowl]``, where it was before FU 1 poured it into
    the cup: that flour is the one in the cup, not a second flour from the kitchen."""
    units, b = _plan(official_dir / "0034-mushroom_soup.txt")
    k = next(i for i, u in enumerate(units) if u.motion.name == "mix")
    poured = b.steps[k - 1]
    assert "flour" in poured.outputs
    assert b.steps[k].inputs[:2] == ("measuring cup", "flour"), b.steps[k].inputs


def test_matter_in_a_holder_the_plan_never_introduces_starts_in_the_vessel_listing_it(
    official_dir: Path,
) -> None:
    """Official 0047 (seasoned green beans) grinds ``salt (in [shaker])`` from ``grinder (contains
    {salt})``, then black pepper, also ``in [shaker]``, from a second grinder. No step takes a shaker
    and the kitchen has none: both started in one new shaker and the first grind poured them both.
    Each starts in the grinder that lists it."""
    _, b = _plan(official_dir / "0047-seasoned_green_beans.txt")
    starts = {k.label: k.container for k in b.kitchen}
    assert starts["salt"] == "grinder"
    assert starts["black pepper"] == "grinder #2"


def test_a_tool_listing_the_matter_does_not_hold_it() -> None:
    """A ``cooking spray (contains {vegetable oil})`` with ``vegetable oil (in [spray bottle])``, no
    spray bottle anywhere (official 0055, 0058, ACT-0013): the cooking spray is a tool, its body holds
    no particles, so the oil is not put in it; a grinder, a vessel, holds the salt it lists."""
    from foon.binding import bind

    oil = obj("vegetable oil", container="spray bottle")
    spray = unit(
        [obj("baking tray", "empty"), obj("cooking spray", ingredients=("vegetable oil",)), oil],
        "spray",
        [obj("baking tray", ingredients=("vegetable oil",))],
    )
    salt = obj("salt", container="shaker")
    grind = unit(
        [obj("bowl"), obj("grinder", ingredients=("salt",)), salt],
        "grind",
        [obj("bowl", ingredients=("salt",))],
    )
    kitchen = [*spray.inputs, *grind.inputs]
    b = bind([spray, grind], kitchen, vessels=("baking tray", "spray bottle", "bowl", "grinder"))
    starts = {k.label: k.container for k in b.kitchen}
    assert starts["vegetable oil"] == "spray bottle"
    assert starts["salt"] == "grinder"


def test_salt_ground_onto_the_beans_on_a_foil_is_poured_over_them(official_dir: Path) -> None:
    """Official 0047 FU 11-12 ``grind`` salt, then black pepper, from a grinder onto the green beans
    lying on the aluminium foil, which gains them: the unit was a stir of the foil, whose finger
    pushed the beans about it ("contents of aluminium foil moved 1.0 cm"). Matter ground from a mill
    onto a sheet is poured, as onto a food."""
    from executor.motion import families as P
    from executor.motion.driver import Driver
    from executor.motion.primitives import run_primitive
    from executor.scene import build_scene

    p = foon.load_problem(official_dir / "0047-seasoned_green_beans.txt")
    tree = foon.retrieve(p, "h1")
    b = scene_plan(tree.units, p.kitchen, p.utensils)
    units = [sb.unit for sb in b.steps]
    k = next(i for i, u in enumerate(tree.units) if u.motion.name == "grind")
    scene = build_scene(units[: k + 2], list(b.kitchen))
    drv = Driver(scene)
    for u in units[: k + 2]:
        roles = P.resolve_roles(u, scene)
        if u is units[k]:
            assert roles.family == P.POUR, roles
        check = run_primitive(drv, roles)
        assert check.ok, (u.motion.name, check.why)


def test_an_egg_cracked_into_a_bowl_is_in_the_bowl_that_is_beaten(official_dir: Path) -> None:
    """Official 0078 (crispy onion ring) FU 2-3: ``crack`` the egg, its output ``egg (cracked; in
    [bowl])``, then ``beat`` the bowl: the crack left the egg on the table, and the beat found the
    bowl empty ("bowl holds nothing to mix"). A cut that leaves its object whole and puts it
    elsewhere carries it there."""
    from executor.motion import families as P
    from executor.motion.driver import Driver
    from executor.motion.primitives import run_primitive
    from executor.scene import build_scene
    from foon.parser import parse_file

    units = parse_file(official_dir / "0078-crispy_onion_ring.txt").units
    crack = next(u for u in units if u.motion.name == "crack")
    beat = next(u for u in units if u.motion.name == "beat")
    scene = build_scene([crack, beat], [*crack.inputs, *beat.inputs])
    drv = Driver(scene)
    for u in (crack, beat):
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, (u.motion.name, check.why)
    egg, bowl = scene.objects["egg"], scene.objects["bowl"]
    assert drv.inside(bowl, drv.d.xpos[egg.body], above=0.05)
