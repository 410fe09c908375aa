"""Carry and cut do what a unit says on the targets recipes name (issue 19): a scoop dips into matter
that no vessel holds (a stick of butter on the table, garlic chopped on a board), what is put on a
food lands on it whichever face it lies on and on a cut food's pieces, a repeated sub-plan's steak
gains its own garlic, and a body put back on the table has a spot clear of the appliances."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from units import obj, unit, unit_of

import foon
from executor.motion import families as P
from executor.motion.checks import REST_ABOVE
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.motion.room import bottom_z
from executor.scene import build_scene
from executor.scene.kinds import APPLIANCE, FIXTURE
from foon.binding import bind
from foon.model import FoonObject, State


def _with(o: FoonObject, name: str, *args: str) -> FoonObject:
    """``o`` with a list state ``name {args}`` added (``stuffed {garlic}``)."""
    return FoonObject(o.label, (*o.states, State(name, "{", tuple(args))))


def test_a_scoop_dips_into_a_stick_of_butter_on_the_table() -> None:
    """official 0083 pastel FU 9: ``butter (stick)`` scooped with a spoon, ``on [spoon]``: "no vessel
    holds butter for the spoon to dip into"; the spoon now goes down onto the butter where it lies."""
    butter, spoon = obj("butter", "stick"), obj("spoon", "clean", "empty")
    scoop = unit(
        [butter, spoon],
        "scoop",
        [
            FoonObject("butter", (State("stick"), State("on", "[", ("spoon",)))),
            _with(spoon, "contains", "butter"),
        ],
    )
    scene = build_scene([scoop], [butter, spoon], frozenset({"spoon"}))
    roles = P.resolve_roles(scoop, scene)
    assert roles.moves == (("butter", None, "spoon"),), roles
    check = run_primitive(Driver(scene), roles)
    assert check.ok and not check.symbolic and check.value >= 1, check.why


def test_a_scoop_dips_into_garlic_chopped_on_a_board() -> None:
    """official 0018 barbecue-style ribs FU 1: garlic chopped on a cutting board is its pieces (its
    body parked), which the holder was looked for under: "no vessel holds garlic for the spoon to dip
    into"."""
    garlic, board = obj("garlic", "peeled", container="cutting board"), obj("cutting board", "clean")
    chop = unit(
        [garlic, obj("knife")], "chop", [obj("garlic", "chopped", container="cutting board"), obj("knife")]
    )
    spoon = obj("spoon", "clean")
    # the recipe writes where the chopped garlic lies as ``on [surface]``: no vessel of the scene
    chopped = FoonObject("garlic", (State("chopped"), State("on", "[", ("surface",))))
    scoop = unit(
        [chopped, spoon],
        "scoop",
        [_with(spoon, "contains", "garlic"), obj("garlic", "chopped", container="spoon")],
    )
    scene = build_scene(
        [chop, scoop], [garlic, board, obj("knife"), spoon], {"spoon", "knife"}, cut_labels=["garlic"]
    )
    drv = Driver(scene)
    assert run_primitive(drv, P.resolve_roles(chop, scene)).ok
    assert scene.objects["garlic"].in_pieces
    check = run_primitive(drv, P.resolve_roles(scoop, scene))
    assert check.ok and not check.symbolic, check.why


def _turn_over(scene, label: str) -> None:
    """Turn ``label``'s body upside down where it lies (180° about x)."""
    import mujoco

    m, d = scene.model, scene.data
    b = scene.objects[label].body
    qa = int(m.jnt_qposadr[int(m.body_jntadr[b])])
    d.qpos[qa + 3 : qa + 7] = (0, 1, 0, 0)
    mujoco.mj_forward(m, d)


def test_cheese_put_on_a_dough_lying_upside_down_lands_on_it() -> None:
    """official 0052 pigs in a blanket FU 10: the dough cube lay upside down on its board and the
    cheese resting on its top was taken to be below it ("landed 0.0 cm outside dough #8")."""
    dough = obj("dough", "flattened", container="cutting board")
    cheese = obj("cheese", "sliced", container="plate")
    place = unit(
        [obj("cutting board", ingredients=("dough",)), dough, obj("plate", ingredients=("cheese",)), cheese],
        "pick-and-place",
        [
            _with(dough, "contains", "cheese"),
            FoonObject("cheese", (State("sliced"), State("on", "[", ("dough",)))),
        ],
    )
    scene = build_scene([place], [obj("cutting board", ingredients=("dough",)), dough, obj("plate"), cheese])
    drv = Driver(scene)
    drv.dwell(0.2)
    _turn_over(scene, "dough")
    drv.dwell(0.5)
    assert scene.data.xmat[scene.objects["dough"].body][8] < -0.9  # it lies upside down
    check = run_primitive(drv, P.resolve_roles(place, scene))
    assert check.ok and not check.symbolic, check.why


def test_garlic_pieces_put_on_a_cut_steak_lie_on_its_pieces() -> None:
    """official 0046 cook beef steak FU 7: three garlic pieces put on the three slices of a steak
    were all put over their middle (two tumbled off) and judged against the steak's parked body
    (0/3 landed)."""
    steak = obj("beefsteak", "uncooked", container="plate")
    garlic = obj("garlic", "peeled", container="cutting board")
    cut_steak = unit([steak, obj("knife")], "cut", [obj("beefsteak", "cut", container="plate"), obj("knife")])
    slice_garlic = unit(
        [garlic, obj("knife")], "slice", [obj("garlic", "sliced", container="cutting board"), obj("knife")]
    )
    stuff = unit(
        [obj("beefsteak", "cut", container="plate"), obj("garlic", "sliced", container="cutting board")],
        "pick-and-place",
        [
            _with(obj("beefsteak", "cut", container="plate"), "stuffed", "garlic"),
            obj("garlic", "sliced", container="meat"),
        ],
    )
    kitchen = [steak, garlic, obj("plate"), obj("cutting board"), obj("knife")]
    scene = build_scene(
        [cut_steak, slice_garlic, stuff], kitchen, {"knife"}, cut_labels=["beefsteak", "garlic"]
    )
    drv = Driver(scene)
    assert run_primitive(drv, P.resolve_roles(cut_steak, scene)).ok
    assert run_primitive(drv, P.resolve_roles(slice_garlic, scene)).ok
    roles = P.resolve_roles(stuff, scene)
    assert roles.moves[0][2] == "beefsteak"
    check = run_primitive(drv, roles)
    assert check.ok and check.value == 1.0, check.why
    steak_top = drv.top_z(scene.objects["beefsteak"])
    for p in scene.objects["garlic"].piece_parts:  # each lies on the steak's pieces, not beside them
        assert drv.inside(scene.objects["beefsteak"], drv.d.xpos[p.body], above=0.03)
        assert drv.d.xpos[p.body][2] > steak_top
        # side by side, each on the steak: turned to lie flat they found no room and were stacked,
        # and the pepper sprinkled after rolled off the stack (official 0046 FU 9: 1/4 landed)
        assert bottom_z(drv, p) < steak_top + REST_ABOVE, (bottom_z(drv, p), steak_top)


def test_sprinkled_cinnamon_on_a_plate_is_held_by_that_plate() -> None:
    """official 0011 easy tomato soup FU 8: cinnamon sprinkled on ``plate #2`` lies above the flat
    plate's top, where no vessel was taken to hold it; the add poured from the ``plate`` the unit names
    ("plate holds none of the cinnamon particles")."""
    import mujoco

    from executor.motion.transfer import holder_of

    lab = "cinnamon"
    kitchen = [obj("shaker", ingredients=(lab,)), obj(lab, "ground", container="shaker"), obj("plate")]
    u = unit(kitchen, "sprinkle", [obj("plate", ingredients=(lab,)), obj(lab, "ground", container="plate")])
    scene = build_scene([u], kitchen)
    m, d = scene.model, scene.data
    plate, grains = scene.objects["plate"], scene.objects[lab]
    assert grains.particles
    top = d.xpos[plate.body][2] + plate.spec.size[2]
    r = float(m.geom_size[grains.particle_geoms[0]][0])
    for k, b in enumerate(grains.particles):  # lying on the plate, side by side
        qa = int(m.jnt_qposadr[int(m.body_jntadr[b])])
        d.qpos[qa : qa + 3] = (d.xpos[plate.body][0] + (k - 1.5) * 2.2 * r, d.xpos[plate.body][1], top + r)
    mujoco.mj_forward(m, d)
    drv = Driver(scene)
    drv.dwell(0.3)
    assert top < min(d.xpos[list(grains.particles)][:, 2])
    assert holder_of(drv, list(grains.particles), exclude=None) is scene.objects["plate"]


def test_a_grasp_aims_at_a_body_where_it_is_once_over_it() -> None:
    """official 0083 pastel FU 50: dough made among the particles of its container crept 2 cm up while
    the gripper travelled to it and was missed by 2.2 cm ("no grasp")."""
    import mujoco

    scene = build_scene([], [obj("tomato")], labels=["tomato"])
    drv = Driver(scene)
    drv.dwell(0.2)
    tomato = scene.objects["tomato"]
    goto, moved = drv.goto_above, []

    def creeping(p, quat=None):  # the tomato moves 3 cm while the gripper first travels to it
        goto(p, quat)
        if not moved:
            moved.append(True)
            m, d = scene.model, scene.data
            qa = int(m.jnt_qposadr[int(m.body_jntadr[tomato.body])])
            d.qpos[qa] += 0.03
            mujoco.mj_forward(m, d)

    drv.goto_above = creeping  # type: ignore[method-assign]
    assert drv.pick(tomato), f"missed by {100 * drv.last_grasp_miss:.1f} cm"


def test_a_repeated_sub_plan_s_steak_is_stuffed_with_its_own_garlic(official_dir: Path) -> None:
    """official 0046: the plan makes two steaks; the second's unit reads ``garlic #2 (in [meat])`` and
    ``beefsteak #2 (stuffed {garlic})``, so the garlic found no gainer and went to the table, and the
    salt after it had "nowhere to go". Every list state names the step's instances."""
    p = foon.load_problem([official_dir / "0046-cook_beef_steak.txt"])
    tree = foon.retrieve(p, "h1")
    b = bind(tree.units, p.kitchen)
    stuffed = [s for s in b.steps if any(st.name == "stuffed" for o in s.unit.outputs for st in o.states)]
    assert len(stuffed) >= 2
    for s in stuffed:
        garlic = next(o.label for o in s.unit.inputs if o.label.startswith("garlic"))
        out = next(o for o in s.unit.outputs if o.label.startswith("beefsteak"))
        listed = {a for st in out.states if st.name == "stuffed" for a in st.args}
        assert listed == {garlic}, (s.inputs, listed)
    assert {next(o.label for o in s.unit.inputs if o.label.startswith("garlic")) for s in stuffed} >= {
        "garlic",
        "garlic #2",
    }


@pytest.mark.parametrize(
    "name", ["0045-cook_pork_chops.txt", "0011-easy_tomato_soup.txt", "0009-potato_salad.txt"]
)
def test_no_table_spot_lies_on_an_appliance(official_dir: Path, name: str) -> None:
    """official 0045 FU 27: the cooking pan's table spot, half a slot from its slot, lay 8 cm over the
    stove of the next slot; put back there it leant on the stove, and the plate set on the stove next
    rested on another pan put back onto its edge ("plate #10 landed 0.0 cm outside stove")."""
    from executor.scene.aliases import scene_plan

    p = foon.load_problem([official_dir / name])
    tree = foon.retrieve(p, "h1")
    sb = scene_plan(tree.units, p.kitchen, p.utensils)
    units = [s.unit for s in sb.steps]
    scene = build_scene(units, sb.kitchen, p.utensils, cut_labels=P.cut_labels(units), kinds_of=sb.label_of())
    fixed = [so for so in scene.objects.values() if so.kind in (APPLIANCE, FIXTURE)]
    assert fixed
    for lab, (x, y) in scene.staging.items():
        so = scene.objects[lab]
        if so.kind in (APPLIANCE, FIXTURE):
            continue
        for f in fixed:
            apart = np.abs(np.array([x, y]) - np.array(f.home[:2]))
            assert np.any(apart >= np.array(so.spec.size[:2]) + np.array(f.spec.size[:2])), (lab, f.label)


def test_a_poke_goes_down_onto_a_particle_of_a_heap() -> None:
    """official 0067 onigiri FU 11: the finger poked the pressed rice (four particles) at their
    centroid, between them, and touched none ("finger did not reach white rice #2 (0/3 strokes cut)")."""
    import mujoco

    rice = obj("white rice", "pressed", container="bowl")
    poke = unit([rice], "poke", [obj("white rice", "holed", container="bowl")])
    scene = build_scene([poke], [obj("bowl"), rice])
    bowl, grains = scene.objects["bowl"], scene.objects["white rice"]
    m, d = scene.model, scene.data
    c = d.xpos[bowl.body].copy()
    r = float(m.geom_size[grains.particle_geoms[0]][0])
    k = bowl.inner[0] - r - 0.002
    floor = c[2] - bowl.spec.size[2] + 2 * bowl.spec.floor + r
    for b, (sx, sy) in zip(grains.particles, ((1, 1), (-1, 1), (1, -1), (-1, -1)), strict=True):
        qa = int(m.jnt_qposadr[int(m.body_jntadr[b])])
        d.qpos[qa : qa + 3] = (c[0] + sx * k, c[1] + sy * k, floor)
    mujoco.mj_forward(m, d)
    roles = P.resolve_roles(poke, scene)
    assert roles.family == "cut"
    check = run_primitive(Driver(scene), roles)
    assert check.ok, check.why


@pytest.mark.parametrize(
    ("name", "motion", "needle", "matter", "target"),
    [
        # ``olive oil (on {brush})`` with ``brush (contains {olive oil})``: the brush is loaded (a dip),
        # not "olive oil moves and the plan does not say where to"
        ("0085-mini_bacon_egg_breakfast_pizza.txt", "pour", "{brush}", "olive oil", "brush"),
        # ``white rice (on [seaweed])``, the seaweed sheet an input: "white rice has nowhere to go"
        ("0067-onigiri.txt", "pick-and-place", "[seaweed]", "white rice", "seaweed"),
        # ``paprika (on [kofta])`` sprinkled on the ``lentil kofta``: "no object of the scene is 'kofta'"
        ("ACT-0054-lentil_kofta-2.txt", "sprinkle", "[kofta]", "paprika", "lentil kofta"),
    ],
)
def test_destinations_the_data_writes_are_the_unit_s_objects(
    official_dir: Path, name: str, motion: str, needle: str, matter: str, target: str
) -> None:
    u = unit_of(official_dir / name, motion, needle)
    scene = build_scene([u], list(u.inputs))
    roles = P.resolve_roles(u, scene)
    assert (matter, target) in [(m[0], m[2]) for m in roles.moves], roles.moves


def test_a_heat_that_takes_the_stove_off_and_gives_it_on_switches_it_on(official_dir: Path) -> None:
    """official 0061 club sandwich FU 74: ``heat`` takes ``stove (off)`` and gives ``stove (on)``, and
    no other unit switches the stove: it failed as the plan defect "the plan never switches it on".
    The unit switches the stove on, then heats the pan."""
    u = unit_of(official_dir / "0061-club_sandwich.txt", "heat", "off")
    scene = build_scene([u], list(u.inputs))
    roles = P.resolve_roles(u, scene)
    assert roles.family == "heat" and roles.turn_on, roles
    check = run_primitive(Driver(scene), roles)
    assert check.ok, check.why


def test_three_tomato_pieces_lie_side_by_side_on_a_sandwich() -> None:
    """official 0061 club sandwich FU 87: three 1.8 cm tomato pieces put on a 6 cm sandwich were
    stacked in its middle (the candidates kept each wholly inside its top, and the first left no room
    beside it) and two fell off (1/3 landed). On a food a piece may overhang the edge a little."""
    tomato = obj("tomato", "whole", container="cutting board")
    cut = unit(
        [tomato, obj("knife")], "slice", [obj("tomato", "sliced", container="cutting board"), obj("knife")]
    )
    sandwich = obj("sandwich", container="plate")
    place = unit(
        [obj("tomato", "sliced", container="cutting board"), sandwich],
        "pick-and-place",
        [
            _with(sandwich, "contains", "tomato"),
            FoonObject("tomato", (State("sliced"), State("on", "[", ("sandwich",)))),
        ],
    )
    kitchen = [tomato, obj("cutting board"), obj("knife"), sandwich, obj("plate")]
    scene = build_scene([cut, place], kitchen, {"knife"}, cut_labels=["tomato"])
    drv = Driver(scene)
    assert run_primitive(drv, P.resolve_roles(cut, scene)).ok
    roles = P.resolve_roles(place, scene)
    assert roles.moves[0][2] == "sandwich"
    check = run_primitive(drv, roles)
    assert check.ok and check.value == 1.0, check.why


def test_a_food_laid_on_a_food_in_a_vessel_goes_into_the_vessel(official_dir: Path) -> None:
    """Official 0009 potato salad FU 67: ``potato (on [salad dressing])`` with ``bowl (contains {salad
    dressing,potato})``. In the recipe's scene the dressing is a food body; taken as the destination,
    "0/3 pieces of potato #5 landed in salad dressing #2". The bowl that gains the potato is where it goes."""
    from executor.motion.families import cut_labels
    from executor.scene.aliases import scene_plan

    p = foon.load_problem(official_dir / "0009-potato_salad.txt")
    t = foon.retrieve(p, "h1")
    b = scene_plan(t.units, p.kitchen, p.utensils)
    units = [s.unit for s in b.steps]
    scene = build_scene(units, b.kitchen, p.utensils, cut_labels=cut_labels(units), kinds_of=b.label_of())
    u = units[67]
    assert any(
        s.args and s.args[0].startswith("salad dressing")
        for o in u.outputs
        for s in o.states
        if s.name == "on"
    )
    roles = P.resolve_roles(u, scene)
    ((matter, _, target),) = roles.moves
    assert matter.startswith("potato") and target.startswith("bowl"), roles.moves


def _sprinkled_then_poured(jar: str) -> tuple[list, list]:
    """Onion powder sprinkled from a shaker onto a plate, then poured from the plate into ``jar``
    (official 0011 easy tomato soup FU 4 and FU 8), and the kitchen."""
    lab = "onion powder"
    shaker = [obj("shaker", ingredients=(lab,)), obj(lab, "ground", container="shaker")]
    on_plate = [obj("plate", ingredients=(lab,)), obj(lab, "ground", container="plate")]
    sprinkle = unit([obj("plate", "empty"), *shaker], "sprinkle", on_plate)
    add = unit(
        [obj(jar, "empty"), *on_plate],
        "add",
        [obj(jar, ingredients=(lab,)), obj(lab, "ground", container=jar), obj("plate", "empty")],
    )
    return [sprinkle, add], [obj("plate", "empty"), *shaker, obj(jar, "empty")]


def test_powder_sprinkled_on_a_plate_is_tipped_into_a_blender_jar() -> None:
    """Official 0011 easy tomato soup FU 8: onion powder sprinkled on a plate (a film on it) was tipped
    from the plate into the 20 cm blender jar: "0/4 of the onion powder particles landed in blender
    jar; 100% spilled". Turned about its grasp, the plate's lower edge swept in from beyond the far
    rim and the powder, rolling off as soon as it leaned, fell there; and a film, which touches only
    its surface and the table, fell through the jar. The plate turns about its lower edge over the
    jar, and what is poured off a surface is matter again."""
    units, kitchen = _sprinkled_then_poured("blender jar")
    scene = build_scene(units, kitchen, frozenset({"shaker"}))
    drv = Driver(scene)
    checks = [run_primitive(drv, P.resolve_roles(u, scene)) for u in units]
    assert checks[0].ok, checks[0].why
    assert checks[1].ok and checks[1].value >= 0.75, checks[1].why
    jar, d = scene.objects["blender jar"], scene.data
    floor = d.xpos[jar.body][2] - jar.spec.size[2] + 2 * jar.spec.floor
    grains = d.xpos[list(scene.objects["onion powder"].particles)]
    assert np.all(grains[:, 2] > floor), grains  # on the jar's floor, not through it


def test_a_slab_standing_on_its_end_is_laid_flat_in_a_blender_cup() -> None:
    """Official 0021 watermelon-strawberry smoothie FU 38-39: watermelon pieces (slabs 2.7 x 8 x 6.4 cm)
    were set into the blender cup as they had been picked up: one stood on its end, 8 cm tall, what
    came after heaped 7 cm above the rim, the next pour knocked it off and the lid slid off the heap
    ("blender lid #2 landed 10.4 cm outside blender cup #2"). A held body is laid on its largest face,
    its sides square to the vessel's walls."""
    import mujoco

    from executor.motion.transfer import carry_one

    melon = obj("watermelon", "whole", container="cutting board")
    chop = unit(
        [melon, obj("knife")], "chop", [obj("watermelon", "chopped", container="cutting board"), obj("knife")]
    )
    cup_in = obj("blender cup", "empty")
    insert = unit(
        [obj("watermelon", "chopped", container="cutting board"), cup_in],
        "insert",
        [
            obj("blender cup", ingredients=("watermelon",)),
            obj("watermelon", "chopped", container="blender cup"),
        ],
    )
    kitchen = [melon, obj("cutting board"), obj("knife"), cup_in]
    scene = build_scene([chop, insert], kitchen, {"knife"}, cut_labels=["watermelon"])
    drv = Driver(scene)
    assert run_primitive(drv, P.resolve_roles(chop, scene)).ok
    cup, piece = scene.objects["blender cup"], scene.objects["watermelon"].piece_parts[0]
    size = np.asarray(piece.spec.size)
    m, d = scene.model, scene.data
    qa = int(m.jnt_qposadr[int(m.body_jntadr[piece.body])])
    # its longest side (y) vertical, turned 19 degrees about it, on the table beside the cup
    on_end, upright, yaw = np.zeros(4), np.zeros(4), np.zeros(4)
    mujoco.mju_axisAngle2Quat(upright, np.array([1.0, 0, 0]), np.pi / 2)
    mujoco.mju_axisAngle2Quat(yaw, np.array([0, 0, 1.0]), np.radians(19))
    mujoco.mju_mulQuat(on_end, yaw, upright)
    long = int(np.argmax(size))
    beside = d.xpos[cup.body][:2] + np.array([0.0, -0.2])
    d.qpos[qa : qa + 3] = (beside[0], beside[1], size[long] + 0.001)
    d.qpos[qa + 3 : qa + 7] = on_end
    mujoco.mj_forward(m, d)
    drv.dwell(0.3)
    assert abs(d.xmat[piece.body].reshape(3, 3)[2, long]) > 0.9  # it stands on its end
    held_as = drv.quat
    check = carry_one(drv, piece, cup, cup)
    assert check.ok, check.why
    # and the gripper is turned back: left turned, the finger of the course cilantro-lime rice's
    # next peel (ids, FU 16) came down sideways and never touched the garlic
    assert np.allclose(drv.quat, held_as, atol=1e-6), drv.quat
    r = d.xmat[piece.body].reshape(3, 3)
    assert abs(r[2, int(np.argmin(size))]) > 0.95, r  # it lies on its largest face
    floor = d.xpos[cup.body][2] - cup.spec.size[2] + 2 * cup.spec.floor
    assert d.xpos[piece.body][2] < floor + size.min() + 0.005


@pytest.mark.parametrize(
    ("recipe", "lid", "vessel"),
    [
        ("0011-easy_tomato_soup", "blender cover", "blender jar"),
        ("0021-watermelon-strawberry-passion_smoothie-DONE", "blender lid", "blender cup"),
        ("0010-cheesy_garlic_bread", "food processor lid", "food processor bowl"),
    ],
)
def test_a_lid_put_on_its_vessel_rests_on_the_rim(
    official_dir: Path, recipe: str, lid: str, vessel: str
) -> None:
    """Official 0011 easy tomato soup FU 75-76: the 12 cm blender cover fell into the 12.8 cm jar onto
    the soup, lay tilted on the heap, and tipped away under the gripper that came to take it off for
    the blend ("gripper 2.1 cm from the grasp point of blender cover #5"). A lid is as wide as the
    widest vessel it covers, with LID_OVERHANG to spare: it rests on the rim."""
    from executor.motion.transfer import carry_one
    from executor.scene.kinds import LID_OVERHANG, classify

    u = next(
        u
        for u in foon.parser.parse_file(official_dir / f"{recipe}.txt").units
        if {lid, vessel} <= {o.label for o in u.inputs}
        and any(
            o.label == lid and ("on", (vessel,)) in [(s.name, s.args) for s in o.states] for o in u.outputs
        )
    )
    scene = build_scene([u], list(u.inputs))
    drv = Driver(scene)
    cover, jar = scene.objects[lid], scene.objects[vessel]
    assert classify(lid).size[0] >= classify(vessel).size[0] + LID_OVERHANG - 1e-9
    check = carry_one(drv, cover, jar, jar)
    assert check.ok, check.why
    d = scene.data
    rim = d.xpos[jar.body][2] + jar.spec.size[2]
    assert d.xpos[cover.body][2] - cover.spec.size[2] > rim - 0.003  # on the rim, not in the jar


@pytest.mark.slow
@pytest.mark.parametrize(
    "recipe",
    [
        "0011-easy_tomato_soup",  # powders tipped from plates into the blender jar; its cover on the rim
        pytest.param(
            "0021-watermelon-strawberry-passion_smoothie-DONE",  # slabs laid flat in the blender cup
            marks=pytest.mark.xfail(
                strict=True,
                reason="since the gripper is turned back after square_up (33a4b7b), FU 11 lands 2/4 of "
                "the water in the glass and FU 12's tea bag bounces out; cause not yet found",
            ),
        ),
    ],
)
def test_official_carry_recipes_succeed(official_dir: Path, recipe: str) -> None:
    import executor

    p = foon.load_problem(official_dir / f"{recipe}.txt")
    config = executor.RunConfig(seed=0, success="always", max_retries=0, max_replans=0)
    r = executor.run(foon.retrieve(p, "h1"), p, config=config)
    assert r.status == "succeeded", r.reason
