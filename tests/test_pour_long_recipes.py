"""Pour-family mechanisms of the long official recipes the unperturbed sweep failed on (issue 19), each
from the data: a vessel poured over a food that lies in a deeper vessel clears that vessel's rim and
the matter landing in it is with the food; a place written with a list's braces (``on {dough}``) is
where the object goes, not an ingredient it gains."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from executor.scene.appear import appear, split
from foon.loading import load_foon
from foon.model import FunctionalUnit


def _units(path: Path) -> list[FunctionalUnit]:
    return list(load_foon([path]).units)


def test_a_pour_onto_a_food_in_a_deep_vessel_clears_its_rim(official_dir: Path) -> None:
    """Official 0075 pesto linguine FU 32 ``pour and blend``: olive oil from a bottle onto the basil
    mixture the blend made in the 20 cm blender jar. The bottle came down to 3 cm over the mixture,
    through the jar's wall, pushed the jar 42 cm aside and the oil fell on the table ("0/4 of the
    olive oil particles landed in basil mixture #2; 100% spilled")."""
    units = _units(official_dir / "0075-pesto_linguine.txt")
    k = next(i for i, u in enumerate(units) if u.motion.name == "pour and blend")
    blend, pour = units[k - 1], units[k]
    kitchen = [o for o in (*blend.inputs, *pour.inputs) if o.label != "basil mixture"]
    scene = build_scene([blend, pour], kitchen)
    drv = Driver(scene)
    appear(scene, "basil mixture", "blender jar")  # as the blend made it
    jar = scene.objects["blender jar"]
    start = drv.d.xpos[jar.body].copy()
    roles = P.resolve_roles(pour, scene)
    assert roles.moves == (("olive oil", "bottle", "basil mixture"),)
    check = run_primitive(drv, roles)
    moved = float(np.linalg.norm(drv.d.xpos[jar.body][:2] - start[:2]))
    assert moved < 0.01, f"the blender jar was pushed {100 * moved:.1f} cm"
    assert check.ok, check.why


def test_a_place_written_as_a_list_is_no_ingredient(official_dir: Path) -> None:
    """Official 0085 breakfast pizza FU 81 sprinkles onion and bacon ``on {pizza dough}``, 0082 cheese
    pizza spreads mozzarella ``on {pizza dough}``: read as an ingredient the onion gained, the pizza
    dough was carried onto the onion after it ("pizza dough rests in onion #2"). Only the toppings
    move, onto the dough."""
    seen = 0
    for name, motion in (
        ("0085-mini_bacon_egg_breakfast_pizza", "sprinkle"),
        ("0082-homemade_cheese_pizza", "spread"),
    ):
        for u in _units(official_dir / f"{name}.txt"):
            outs = [o for o in u.outputs if any(s.name == "on" and s.bracket == "{" for s in o.states)]
            if u.motion.name != motion or not outs:
                continue
            roles = P.resolve_roles(u, build_scene([u], list(u.inputs)))
            assert roles.family == P.POUR
            assert {m[0] for m in roles.moves} == {o.label for o in outs}, roles.moves
            assert {m[2] for m in roles.moves} == {"pizza dough"}, roles.moves
            seen += 1
    assert seen >= 2


def test_what_runs_off_a_food_in_a_pan_stays_with_it(official_dir: Path) -> None:
    """Official 0065 chicken-broccoli alfredo FU 274 pours cream on the pasta alfredo in the pan, on
    which the grated parmesan lies (FU 273); the cream ran off the parmesan onto the pan's floor, 4-8 cm
    from the pasta, and was judged spilled ("0/4 of the cream particles landed in pasta alfredo #5").
    The unit's output says it: ``cream (in [pan])``. What lands in the pan the food lies in is with it."""
    units = _units(official_dir / "0065-chicken-broccoli_alfredo.txt")
    k = next(
        i
        for i, u in enumerate(units)
        if u.motion.name == "pour" and {"cream", "pasta alfredo"} <= {o.label for o in u.inputs}
    )
    made = next(
        u
        for u in reversed(units[:k])
        if any(o.label == "pasta alfredo" for o in u.outputs)
        and not any(o.label == "pasta alfredo" for o in u.inputs)
    )
    parmesan, cream = units[k - 1], units[k]
    kitchen = {
        o.label: o for o in (*made.inputs, *parmesan.inputs, *cream.inputs) if o.label != "pasta alfredo"
    }
    scene = build_scene([made, parmesan, cream], list(kitchen.values()))
    drv = Driver(scene)
    appear(scene, "pasta alfredo", "cooking pan")  # as the cook made it
    for u in (parmesan, cream):
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, check.why
    pan = scene.objects["cooking pan"]
    assert all(drv.inside(pan, drv.d.xpos[b]) for b in scene.objects["cream"].particles)


def test_a_pizza_dough_holds_its_toppings(official_dir: Path) -> None:
    """Official 0085 breakfast pizza FU 81: as a 6 cm cube the rolled pizza dough's top held the sea salt
    and pepper sprinkled first, and the onion and bacon laid on it next fell off beside it ("0/3
    pieces of bacon #2 landed in pizza dough"). A pizza dough is a flat slab."""
    units = [
        u
        for u in _units(official_dir / "0085-mini_bacon_egg_breakfast_pizza.txt")
        if u.motion.name == "sprinkle" and any(o.label == "pizza dough" for o in u.inputs)
    ]
    salt, toppings = units[:2]
    kitchen = {o.label: o for o in (*salt.inputs, *toppings.inputs)}
    scene = build_scene([salt, toppings], list(kitchen.values()), cut_labels=["onion", "bacon"])
    drv = Driver(scene)
    for lab in ("onion", "bacon"):
        split(scene, lab)  # sliced, chopped
    for u in (salt, toppings):
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, check.why
