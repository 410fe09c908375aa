"""Bodies start where they fit: flat foods are slabs, a food stands in its holder only if it fits,
and solids in a vessel start on the liquid or powder it holds, not inside it.

A slice of bread, a tortilla, a rolled wrap and a rack of ribs were drawn as 5-6 cm cubes (and a bare
"wrap" as plastic wrap), so what a recipe spreads, sprinkles or sprays on them fell off: unperturbed
course runs failed at "0/4 of the crayfish mixture particles landed in tortilla" (wrap, FU 6) and
"0/3 of the black pepper particles landed in rib" (rib, FU 4). A rack of ribs "in [packet]" was laid
into a packet narrower than itself, and pineapple into the lemon juice of its bowl: on the 20
strict-reachable course goals (h2), 39 body pairs started inside each other by more than 5 mm."""

from __future__ import annotations

import mujoco
import pytest
from units import obj, unit

import executor
import foon
from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from executor.scene.aliases import InstanceMap, scene_plan
from executor.scene.kinds import CONTAINER, INGREDIENT, PARTICLE, classify
from executor.scene.layout import holders


@pytest.mark.parametrize("label", ["bread", "tortilla", "rib", "ribs"])
def test_flat_foods_are_slabs(label: str) -> None:
    s = classify(label)
    hx, hy, hz = s.size
    assert s.kind == INGREDIENT
    assert hz <= min(hx, hy) / 2, f"{label}: {s.size} is not flat"


def test_a_wrap_is_food_and_plastic_wrap_a_sheet() -> None:
    assert classify("wrap").kind == INGREDIENT  # the rolled tortilla of both data sets
    for label in ("plastic wrap", "saran wrap"):
        s = classify(label)
        assert s.kind == CONTAINER and s.flat


def test_an_extract_is_a_liquid_and_a_lid_rests_on_its_vessel() -> None:
    """Course chocolate chip muffin (ids) FU 28 ``pour``: ``vanilla extract`` was an unknown label, a
    grey box carried into a full bowl, from which it rolled out ("landed 8.2 cm outside bowl #8"); it is
    poured now. A pot lid is wider than the pot, a pan lid than the pan (it rests on the rim)."""
    for label in ("vanilla extract", "almond extract", "vanilla essence"):
        assert classify(label).kind == PARTICLE, label
    for lid, vessel in (("pot lid", "pot"), ("pan lid", "pan"), ("pot lid", "saucepan")):
        assert (
            classify(lid).size[0] > classify(vessel).size[0]
            and classify(lid).size[1] > classify(vessel).size[1]
        )


def test_a_food_that_does_not_fit_its_holder_stands_beside_it() -> None:
    names = ["packet", "bowl", "rib", "banana"]
    specs = {lab: classify(lab) for lab in names}
    starts = {"rib": obj("rib", "raw", container="packet"), "banana": obj("banana", container="bowl")}
    held = holders(names, specs, starts, {})
    assert "rib" not in held  # 14 cm of ribs in a 9 cm packet
    assert held["banana"] == "bowl"  # what fits is still held


def test_ribs_taken_from_their_packet_are_seasoned_in_the_tray() -> None:
    """The rib run's first steps on the slab: out of the packet (which it no longer overlaps), into
    the tray on the oven, salt and pepper sprinkled on it. A guard for the new shape: the old cube
    passed this too; the course run below is the one that failed."""
    packet = obj("packet", ingredients=("ribs",))
    raw = obj("rib", "raw", container="packet")
    rib = obj("rib", "raw", container="baking tray")
    salted = obj("rib", "raw", ingredients=("salt",), container="baking tray")
    place = unit(
        [packet, obj("baking tray", "empty"), raw],
        "pick-and-place",
        [obj("baking tray", ingredients=("ribs",)), rib],
    )
    oven = unit(
        [obj("baking tray", ingredients=("ribs",)), obj("oven", "on", "empty")],
        "put inside",
        [
            obj("oven", "on", ingredients=("baking tray",)),
            obj("baking tray", ingredients=("ribs",), container="oven"),
        ],
    )
    salt = unit(
        [obj("bowl", ingredients=("salt",)), obj("salt", container="bowl"), rib],
        "sprinkle",
        [salted, obj("salt", container="ribs")],
    )
    pepper = unit(
        [obj("bowl 2", ingredients=("black pepper",)), obj("black pepper", container="bowl 2"), salted],
        "sprinkle",
        [
            obj("rib", "raw", ingredients=("black pepper", "salt"), container="baking tray"),
            obj("black pepper", container="ribs"),
        ],
    )
    kitchen = [
        packet,
        raw,
        obj("baking tray", "empty"),
        obj("oven", "on", "empty"),
        obj("salt", container="bowl"),
    ]
    kitchen.append(obj("black pepper", container="bowl 2"))
    labels = ["packet", "rib", "baking tray", "oven", "bowl", "salt", "bowl 2", "black pepper"]
    scene = build_scene([place, oven, salt, pepper], kitchen, labels=labels)
    drv = Driver(scene)
    for u in (place, oven, salt, pepper):
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, f"{u.motion.name}: {check.why}"


def test_solids_start_on_the_particles_of_their_vessel() -> None:
    """Pineapple and raisins in a bowl of lemon juice: they start resting on it, not inside it."""
    bowl = obj("bowl", ingredients=("lemon juice", "pineapple", "raisin"))
    kitchen = [bowl, *(obj(x, container="bowl") for x in ("lemon juice", "pineapple", "raisin"))]
    mix = unit(kitchen, "mix", [obj("bowl", "mixed", ingredients=("lemon juice", "pineapple", "raisin"))])
    scene = build_scene([mix], kitchen, labels=["bowl", "lemon juice", "pineapple", "raisin"])
    m, d = scene.model, scene.data
    mujoco.mj_forward(m, d)
    deepest = min((c.dist for c in d.contact[: d.ncon]), default=0.0)
    assert deepest > -0.002, f"bodies start {-100 * deepest:.1f} cm inside each other"
    juice_top = max(d.xpos[b][2] for b in scene.objects["lemon juice"].particles)
    for x in ("pineapple", "raisin"):
        so = scene.objects[x]
        assert d.xpos[so.body][2] - so.spec.size[2] > juice_top


@pytest.mark.slow
@pytest.mark.parametrize("goal", ["wrap", "rib"])
def test_course_runs_on_flat_foods_succeed_unperturbed(course_dir, goal: str) -> None:
    """Unperturbed (physics only, no retries), the whole course run succeeds."""
    result = run_course(course_dir, goal, "h2")
    assert result.status == "succeeded", result.reason


@pytest.mark.slow
def test_a_tortilla_put_on_lemon_slices_has_landed(course_dir) -> None:
    """wrap with h1 puts the tortilla (FU 5) on a board that holds lemon slices: it rests on them,
    and the board's contents were once judged by the slices' centres, not their tops ("tortilla
    landed 0.0 cm outside cutting board")."""
    result = run_course(course_dir, "wrap", "h1")
    fu = result.fus[5]
    assert (fu.motion, fu.outcome) == ("pick-and-place", "succeeded"), fu.why


def run_course(course_dir, goal: str, method: str) -> executor.RunResult:
    problem = foon.load_problem(
        [course_dir / "FOON.txt"],
        kitchen=course_dir / "kitchen.json",
        motions=course_dir / "motion.txt",
        utensils=course_dir / "utensils.txt",
        goals=course_dir / "goal_nodes.json",
        goal=goal,
    )
    tree = foon.retrieve(problem, method=method)
    cfg = executor.RunConfig(seed=0, success="always", max_retries=0, max_replans=0)
    return executor.run(tree, problem, config=cfg)


def test_a_kitchen_bowl_of_pepper_is_not_the_bowl_the_salt_went_into() -> None:
    """The rib recipe: salt is poured into the empty bowl, and pepper comes in the kitchen's own bowl
    of pepper. One body for both bowls poured the salt out with the pepper."""
    ribs = obj("rib", "raw", container="baking tray")
    kitchen = [
        obj("bowl", "empty"),
        obj("bowl", ingredients=("black pepper",)),
        obj("black pepper", "ground", container="bowl"),
        obj("shaker", ingredients=("salt",)),
        obj("salt", container="shaker"),
        obj("baking tray", ingredients=("ribs",)),
        ribs,
    ]
    pour_salt = unit(
        [kitchen[3], kitchen[4], kitchen[0]],
        "pour",
        [obj("bowl", ingredients=("salt",)), obj("salt", container="bowl")],
    )
    pepper = unit(
        [kitchen[1], kitchen[2], ribs],
        "sprinkle",
        [
            obj("rib", "raw", ingredients=("black pepper",), container="baking tray"),
            obj("black pepper", container="ribs"),
        ],
    )
    binding = scene_plan([pour_salt, pepper], kitchen, ())
    bound = [s.inputs for s in binding.steps]
    assert bound == [("shaker", "salt", "bowl"), ("bowl #2", "black pepper", "rib")]
    units = [s.unit for s in binding.steps]
    scene = build_scene(units, binding.kitchen, kinds_of=binding.label_of())
    assert scene.holders["black pepper"] == "bowl #2" and scene.holders["salt"] == "shaker"
    drv = Driver(scene)
    for u in units:
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, f"{u.motion.name}: {check.why}"
    bowl = scene.objects["bowl"]
    assert all(drv.inside(bowl, drv.d.xpos[b], above=0.02) for b in scene.objects["salt"].particles)


def test_a_unit_runs_on_the_instances_it_is_bound_to_until_they_are_used_up() -> None:
    mixed = obj("bowl", "mixed", ingredients=("flour", "sugar"))
    kitchen_bowl = obj("bowl", ingredients=("flour", "sugar"))
    flour = obj("flour", container="bowl")
    kitchen = [obj("bowl", "empty"), obj("egg"), kitchen_bowl, flour, obj("whisk"), obj("pan", "empty")]
    other = unit([kitchen[0], kitchen[1]], "crack", [obj("bowl", ingredients=("egg",))])
    mix = unit([kitchen_bowl, flour, obj("whisk")], "mix", [mixed, obj("whisk")])
    pour = unit([mixed, obj("pan", "empty")], "pour", [obj("pan", ingredients=("flour", "sugar"))])
    instances = InstanceMap(kitchen)
    assert instances.unit(other).inputs == ("bowl", "egg")
    instances.advance()
    m = instances.unit(mix).unit
    assert [o.label for o in m.inputs] == ["bowl #2", "flour", "whisk"]
    assert m.inputs[1].container == "bowl #2" and m.outputs[0].label == "bowl #2"
    instances.advance()
    p = instances.unit(pour)  # the mixed bowl is the kitchen's second bowl; the egg's bowl keeps its body
    assert p.inputs == ("bowl #2", "pan") and p.unit.outputs[0].label == "pan"
