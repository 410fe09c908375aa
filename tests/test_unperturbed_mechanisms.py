"""Mechanisms the unperturbed course and official sweeps failed on (issue 19), each from the data: a
body a unit makes appears where nothing lies (it is not pushed out of what it overlaps, away from the
gripper)."""

from __future__ import annotations

import mujoco
import numpy as np
from units import obj, unit

from executor.motion import families as P
from executor.motion import transfer as T
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from executor.scene.appear import appear
from executor.scene.bodies import FILM
from executor.scene.model import wake
from foon.model import FoonObject, FunctionalUnit


def _mix_then_scoop(bowl: FoonObject, contents: list[FoonObject]) -> tuple[FunctionalUnit, FunctionalUnit]:
    """Carrot salad mixed in ``bowl`` from ``contents`` with a spoon, then scooped into an empty bowl."""
    mix = unit(
        [bowl, *contents, obj("spoon")],
        "mix",
        [obj("salad bowl", ingredients=("carrot salad",)), obj("carrot salad", container="salad bowl")],
    )
    made = obj("carrot salad", container="salad bowl")
    scoop = unit(
        [obj("salad bowl", ingredients=("carrot salad",)), made, obj("bowl", "empty"), obj("spoon")],
        "scoop and pour",
        [obj("bowl", ingredients=("carrot salad",)), obj("carrot salad", container="bowl")],
    )
    return mix, scoop


def test_a_made_body_appears_beside_what_lies_in_its_vessel() -> None:
    """Course carrot salad (ids, h1, h2; seed 0, always): the mix made ``carrot salad`` in the salad
    bowl on top of the raisin and the pineapple; the first steps pushed it 2.3-4.0 cm out of them and
    the scoop's gripper came down where it had been ("gripper 2.3 cm from the grasp point of carrot
    salad: no grasp"). It now appears where its footprint overlaps nothing, and stays there."""
    bowl = obj("salad bowl", ingredients=("raisin", "pineapple"))
    raisin, pineapple = obj("raisin", container="salad bowl"), obj("pineapple", container="salad bowl")
    mix, scoop = _mix_then_scoop(bowl, [raisin, pineapple])
    kitchen = [bowl, raisin, pineapple, obj("spoon"), obj("bowl", "empty")]
    scene = build_scene([mix, scoop], kitchen, frozenset({"spoon", "bowl"}))
    m, d = scene.model, scene.data
    # the raisin lies where the salad bowl's third body used to be put: 3.75 cm left of its middle
    vessel, r = scene.objects["salad bowl"], scene.objects["raisin"]
    j = int(m.body_jntadr[r.body])
    c = d.xpos[vessel.body]
    floor = c[2] - vessel.spec.size[2] + 2 * vessel.spec.floor
    d.qpos[m.jnt_qposadr[j] : m.jnt_qposadr[j] + 3] = (c[0] - 0.0375, c[1], floor + r.spec.size[2] + 0.001)
    mujoco.mj_forward(m, d)
    for _ in range(300):  # what the kitchen holds settles first
        mujoco.mj_step(m, d)
    assert appear(scene, "carrot salad", "salad bowl")
    salad = scene.objects["carrot salad"]
    start = d.xpos[salad.body].copy()
    for _ in range(300):
        mujoco.mj_step(m, d)
    moved = float(np.linalg.norm(d.xpos[salad.body][:2] - start[:2]))
    assert moved < 0.005, f"carrot salad moved {100 * moved:.1f} cm after it appeared"
    check = run_primitive(Driver(scene), P.resolve_roles(scoop, scene))
    assert check.ok, check.why


def test_a_second_pot_is_heated_on_the_burner_the_first_one_stood_on() -> None:
    """Official 0008 (buckeye candy, its sub-plan repeated) FU 36 boil: double boiler #2 was set down
    on the stove beside double boiler #1, which still stood on the burner ("reached only 20 °C: 0% of
    it stood on the heated zone"). A cook takes the first pot off the burner: what stands on the
    heated zone and is not heated now is moved to its table spot first."""
    boil = [
        unit(
            [obj(pot, ingredients=("water",)), obj("stove", "on")],
            "boil",
            [obj(pot, "hot", ingredients=("water",)), obj("stove", "on")],
        )
        for pot in ("pot", "pot #2")
    ]
    kitchen = [obj("pot", ingredients=("water",)), obj("pot #2", ingredients=("water",)), obj("stove", "on")]
    scene = build_scene(boil, kitchen, kinds_of={"pot #2": "pot"})
    drv = Driver(scene)
    first = run_primitive(drv, P.resolve_roles(boil[0], scene))
    assert first.ok, first.why
    second = run_primitive(drv, P.resolve_roles(boil[1], scene))
    assert second.ok, second.why
    # and not by heating both: the first pot stands on the table again
    stove, pot = scene.objects["stove"], scene.objects["pot"]
    assert not drv.inside(stove, drv.d.xpos[pot.body], above=0.3)


def test_a_second_bowl_put_in_the_microwave_finds_it_emptied() -> None:
    """Course salmon (h2; seed 0, always) FU 74 ``put inside``: the microwave still held bowl #11 (with
    its salmon) that an earlier step had put in; bowl #12 came to rest on it, not inside ("bowl #12
    landed 0.0 cm outside microwave"). What an earlier step left on an appliance with no room left is
    taken out first; what the unit itself moves stays. (In this two-bowl scene the second bowl stacked
    on the first still passes the carry check: what fails without the fix is that the first bowl is
    still in the microwave.)"""
    put = []
    kitchen = [obj("microwave")]
    for b, fish in (("bowl", "salmon"), ("bowl #2", "salmon #2")):
        full, fish_in = obj(b, ingredients=(fish,)), obj(fish, "raw", container=b)
        kitchen += [full, fish_in]
        put.append(
            unit(
                [full, fish_in, obj("microwave")],
                "put inside",
                [obj(b, ingredients=(fish,), container="microwave")],
            )
        )
    scene = build_scene(put, kitchen, kinds_of={"bowl #2": "bowl", "salmon #2": "salmon"})
    drv = Driver(scene)
    for u in put:
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, check.why
    micro = scene.objects["microwave"]
    assert not drv.inside(micro, drv.d.xpos[scene.objects["bowl"].body], above=0.3)


def test_oil_poured_onto_a_shrimp_lands_on_it() -> None:
    """Course shrimp mango salad (ids; seed 0, always) FU 83: olive oil poured from a bottle onto a
    shrimp on a plate landed beyond it (1/4 on it): the stream's lead was the one measured for pours
    into a vessel, where it falls on to the floor. Onto a surface it drifts less (POUR_LEAD_SURFACE):
    3 or 4 of the 4 particles land on the shrimp (2 before)."""
    shrimp = obj("shrimp", "cooked", container="plate")
    oil = obj("olive oil", "liquid", container="bottle")
    kitchen = [obj("plate", ingredients=("shrimp",)), shrimp, obj("bottle", ingredients=("olive oil",)), oil]
    pour = unit(
        kitchen,
        "pour",
        [
            obj("shrimp", "cooked", ingredients=("olive oil",), container="plate"),
            obj("olive oil", container="shrimp"),
        ],
    )
    scene = build_scene([pour], kitchen)
    roles = P.resolve_roles(pour, scene)
    assert roles.target == "shrimp"
    check = run_primitive(Driver(scene), roles)
    assert check.ok and check.value >= 0.75, check.why


def test_a_body_wedged_into_another_is_grasped_where_it_is_pushed_to() -> None:
    """Course carrot salad (h2; seed 0, always) FU 78: with no free spot in the salad bowl the made
    salad appeared in its middle, overlapping a piece; the first steps pushed it 3.3 cm aside while
    the gripper came down where it had been ("gripper 3.3 cm from the grasp point of carrot salad").
    A carry first lets a wedged body be pushed out (:func:`executor.motion.transfer.wedged`). Here
    the salad is wedged 2.5 cm into the bowl's wall."""
    bowl = obj("salad bowl", ingredients=("raisin",))
    raisin = obj("raisin", container="salad bowl")
    mix, scoop = _mix_then_scoop(bowl, [raisin])
    scene = build_scene(
        [mix, scoop], [bowl, raisin, obj("spoon"), obj("bowl", "empty")], frozenset({"spoon", "bowl"})
    )
    m, d = scene.model, scene.data
    assert appear(scene, "carrot salad", "salad bowl")
    salad, vessel = scene.objects["carrot salad"], scene.objects["salad bowl"]
    j = int(m.body_jntadr[salad.body])
    p = d.xpos[salad.body].copy()
    p[:2] = d.xpos[vessel.body][:2]
    p[1] += vessel.inner[1] - salad.spec.size[1] + 0.025  # 2.5 cm into the bowl's wall
    d.qpos[m.jnt_qposadr[j] : m.jnt_qposadr[j] + 3] = p
    mujoco.mj_forward(m, d)
    check = run_primitive(Driver(scene), P.resolve_roles(scoop, scene))
    assert check.ok, check.why


def _oiled_shrimp_then(motion: str, matter: str, mill: str) -> tuple[list[FoonObject], list[FunctionalUnit]]:
    """Olive oil poured onto a shrimp on a plate, then ``matter`` from ``mill`` onto it by ``motion``
    (course shrimp mango salad FU 83-85)."""
    plate, shrimp = obj("plate", ingredients=("shrimp",)), obj("shrimp", "raw", container="plate")
    oiled = obj("shrimp", "raw", ingredients=("olive oil",), container="plate")
    kitchen = [
        plate,
        shrimp,
        obj("bottle", ingredients=("olive oil",)),
        obj("olive oil", "liquid", container="bottle"),
        obj(mill, ingredients=(matter,)),
        obj(matter, "granulated", container=mill),
    ]
    pour = unit(kitchen[:4], "pour", [oiled, obj("olive oil", container="shrimp")])
    season = unit(
        [plate, oiled, kitchen[4], kitchen[5]],
        motion,
        [
            obj("shrimp", "raw", ingredients=("olive oil", matter), container="plate"),
            obj(matter, "granulated", container="shrimp"),
        ],
    )
    return kitchen, [pour, season]


def test_salt_ground_onto_an_oiled_shrimp_lands_on_the_shrimp() -> None:
    """Course shrimp mango salad (all four methods) FU 84 ``grind and sprinkle``: the salt fell on the
    drops of oil lying on the shrimp and rolled off them (1/4 on the shrimp, the rest 6 cm beside it).
    Oil that has landed on a surface is a film on it (bodies.FILM): it rests on the shrimp and no
    other particle touches it, so the salt lands on the shrimp (4/4; 1/4 without films)."""
    kitchen, units = _oiled_shrimp_then("grind and sprinkle", "salt", "grinder")
    scene = build_scene(units, kitchen)
    drv = Driver(scene)
    oiled = run_primitive(drv, P.resolve_roles(units[0], scene))
    assert oiled.ok, oiled.why
    salted = run_primitive(drv, P.resolve_roles(units[1], scene))
    assert salted.ok and salted.value >= 0.75, salted.why


def test_pepper_ground_from_a_grinder_onto_a_shrimp_is_poured_not_stirred() -> None:
    """Course shrimp mango salad FU 85 ``grind`` (a mix-family motion: grinding in a mortar): black
    pepper from a grinder onto the shrimp on a plate, which no vessel gains. The mix stirred the plate
    under the shrimp ("60% of the contents were knocked out of plate"). Matter moved out of a vessel
    onto a food that gains it is poured."""
    kitchen, units = _oiled_shrimp_then("grind", "black pepper", "grinder")
    scene = build_scene(units, kitchen)
    roles = P.resolve_roles(units[1], scene)
    assert (roles.family, roles.subject, roles.source, roles.target) == (
        P.POUR,
        "black pepper",
        "grinder",
        "shrimp",
    )
    assert "mix executed as a pour" in roles.note
    # grinding in a bowl stays a mix: the bowl gains what is ground
    bowl = [obj("bowl", ingredients=("pepper",)), obj("pepper", "whole", container="bowl"), obj("pestle")]
    grind = unit(
        bowl, "grind", [obj("bowl", ingredients=("pepper",)), obj("pepper", "ground", container="bowl")]
    )
    assert P.resolve_roles(grind, build_scene([grind], bowl)).family == P.MIX
    # chocolate chips tossed in the flour of the bowl both lie in (chocolate chip muffin FU 6): a mix
    toss_in = [
        obj("bowl", ingredients=("chocolate chip", "flour")),
        obj("flour", "powder", container="bowl"),
        obj("chocolate chip", container="bowl"),
        obj("spatula"),
    ]
    toss = unit(toss_in, "mix", [obj("chocolate chip", ingredients=("flour",), container="bowl")])
    assert P.resolve_roles(toss, build_scene([toss], toss_in)).family == P.MIX
    # salmon put into the bowl of oil and pepper it is mixed with (salmon FU 39; the bowl is written
    # as containing the salmon before and after): a mix
    oil_in = [
        obj("bowl", ingredients=("black pepper", "salmon", "sesame oil")),
        obj("black pepper", "ground", container="bowl"),
        obj("sesame oil", "liquid", container="bowl"),
        obj("salmon", "diced", container="plate"),
        obj("plate", ingredients=("salmon",)),
    ]
    coat = unit(
        oil_in[:4],
        "mix",
        [
            obj("bowl", ingredients=("black pepper", "salmon", "sesame oil")),
            obj("salmon", "oiled", ingredients=("black pepper", "sesame oil"), container="bowl"),
        ],
    )
    assert P.resolve_roles(coat, build_scene([coat], oil_in)).family == P.MIX


def test_celery_salt_tipped_from_a_board_lands_in_the_glass() -> None:
    """Course cocktail (all four methods) FU 7 ``sprinkle``: celery salt from a cutting board into a
    highball glass. A board was turned level at travel height like a bottle, so the salt left it 30 cm
    up and landed 15 cm beyond the glass (0/4). A shallow source is tipped over the target, its lower
    edge just above the rim (transfer.SHALLOW): 4/4."""
    salt, board = "celery salt", "cutting board"
    onto_board = unit(
        [
            obj(board, "empty"),
            obj("shaker", ingredients=(salt,)),
            obj(salt, "granulated", container="shaker"),
        ],
        "sprinkle",
        [obj(board, ingredients=(salt,)), obj(salt, "granulated", container=board)],
    )
    glass = obj("highball glass", ingredients=("vodka",))
    into_glass = unit(
        [glass, obj("vodka", "liquid", container="highball glass"), *onto_board.outputs],
        "sprinkle",
        [
            obj("highball glass", ingredients=("vodka", salt)),
            obj(salt, "granulated", container="highball glass"),
            obj("vodka", "liquid", container="highball glass"),
        ],
    )
    kitchen = [*onto_board.inputs, glass, into_glass.inputs[1]]
    scene = build_scene([onto_board, into_glass], kitchen, frozenset({board, "shaker"}))
    drv = Driver(scene)
    for u in (onto_board, into_glass):
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok and check.value >= 0.75, check.why


def test_only_the_pots_that_fit_start_on_the_stove() -> None:
    """Course cilantro-lime rice (all four methods) takes the kitchen's ``pot (heated; in [stove])``
    nine times: nine pots were stacked on one burner, the one the recipe used first on top, and a lid
    put on it fell to the table. An appliance holds the bodies that stand side by side on its top;
    the rest start beside it on the table (and a heat step carries them on)."""
    pots = ["pot", "pot #2", "pot #3"]
    kitchen = [*[obj(p, "heated", container="stove") for p in pots], obj("stove", "on")]
    heats = [
        unit(
            [obj(p, "heated", container="stove"), obj("stove", "on")],
            "cook",
            [obj(p, "hot", container="stove"), obj("stove", "on")],
        )
        for p in pots
    ]
    scene = build_scene(heats, kitchen, kinds_of={"pot #2": "pot", "pot #3": "pot"})
    assert {lab: h for lab, h in scene.holders.items() if h == "stove"} == {"pot": "stove"}
    drv = Driver(scene)
    zs = [float(drv.d.xpos[scene.objects[p].body][2]) for p in pots]
    assert max(zs) - min(zs) > 0.05  # one on the stove, two on the table: none on top of another
    for u in heats[1:]:
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, check.why


def test_a_lid_stays_on_its_pot_while_the_pot_is_cooked_and_comes_off() -> None:
    """Course cilantro-lime rice FU 34-36: the cover put a pot lid 18 cm wide into a pot 18.8 cm wide
    inside, onto the rice, and when the cook lifted the pot the lid fell out; as wide as the pot, it
    slipped and wedged between the walls. A lid is wider than its vessel (kinds.LID_OVERHANG) and
    rests on the rim, stays there while the pot is cooked, and comes off; a pot that stands on the
    burner is cooked where it stands (appliance.ON_ZONE; h2 FU 32 lifted it by its lid's grasp point
    and the lid fell)."""
    pot = obj("pot", ingredients=("rice",), container="stove")
    rice = obj("rice", "cooked", container="pot")
    covered = obj("pot", "covered", ingredients=("rice",), container="stove")
    cover = unit([pot, rice, obj("pot lid")], "cover", [covered, rice, obj("pot lid", container="pot")])
    cook = unit(
        [covered, rice, obj("stove", "on")],
        "cook",
        [covered, obj("rice", "hot", container="pot"), obj("stove", "on")],
    )
    uncover = unit([covered, obj("pot lid", container="pot")], "uncover", [pot, obj("pot lid")])
    scene = build_scene([cover, cook, uncover], [pot, rice, obj("pot lid"), obj("stove", "on")])
    drv = Driver(scene)
    p, lid = scene.objects["pot"], scene.objects["pot lid"]
    assert run_primitive(drv, P.resolve_roles(cover, scene)).ok
    rim = float(drv.d.xpos[p.body][2] + p.spec.size[2])
    assert float(drv.d.xpos[lid.body][2]) >= rim, "the lid fell into the pot"
    before = drv.d.xpos[p.body].copy()
    cooked = run_primitive(drv, P.resolve_roles(cook, scene))
    assert cooked.ok, cooked.why
    assert np.linalg.norm(drv.d.xpos[p.body] - before) < 0.005, "a pot on the burner was lifted to be cooked"
    assert drv.inside(p, drv.d.xpos[lid.body], above=0.03), "the lid came off the pot while it cooked"
    off = run_primitive(drv, P.resolve_roles(uncover, scene))
    assert off.ok, off.why


def _collide(m: mujoco.MjModel, g1: int, g2: int) -> bool:
    """MuJoCo's contact filter on two geoms' collision bits."""
    return bool(m.geom_contype[g1] & m.geom_conaffinity[g2] or m.geom_contype[g2] & m.geom_conaffinity[g1])


def test_a_film_touches_only_the_surface_it_landed_on_and_the_table() -> None:
    """Course grilled cheese sandwich (ids, h1) FU 92 ``scoop and pour``: the melted cheese put on a
    slice of bread that olive oil had been sprayed on rested on the drops and slid off ("cheese #2
    landed 3.9 cm outside bread #9"; the unperturbed run succeeds now). Oil that lands on the bread
    is a film (bodies.FILM): it touches the bread and the table, not the cheese or other particles."""
    bread = obj("bread", "sliced", container="plate")
    oiled = obj("bread", "sliced", ingredients=("olive oil",), container="plate")
    kitchen = [
        obj("plate", ingredients=("bread",)),
        bread,
        obj("bottle", ingredients=("olive oil",)),
        obj("olive oil", "liquid", container="bottle"),
        obj("bowl", ingredients=("cheese", "salt")),
        obj("cheese", "melted", container="bowl"),
        obj("salt", container="bowl"),
    ]
    pour = unit(kitchen[:4], "pour", [oiled, obj("olive oil", container="bread")])
    later = unit([oiled, *kitchen[4:]], "pick-and-place", [obj("cheese", "melted", container="bread")])
    scene = build_scene([pour, later], kitchen)
    m = scene.model
    oil = scene.objects["olive oil"]
    assert run_primitive(Driver(scene), P.resolve_roles(pour, scene)).ok
    films = [g for g in oil.particle_geoms if m.geom_contype[g] == FILM[0]]
    assert len(films) >= 2
    table = m.geom("table_top").id
    for g in films:
        assert _collide(m, g, table) and all(_collide(m, g, b) for b in scene.objects["bread"].geoms)
        assert not any(_collide(m, g, c) for c in scene.objects["cheese"].geoms)
        assert not any(_collide(m, g, p) for p in scene.objects["salt"].particle_geoms)
    # the salt still touches the bread, the table and the cheese
    salt = scene.objects["salt"].particle_geoms[0]
    assert _collide(m, salt, table) and _collide(m, salt, scene.objects["cheese"].geoms[0])


def test_a_sandwich_filling_put_on_the_filling_before_it_has_landed_on_the_bread() -> None:
    """Official 0061 (club sandwich) FU 7: turkey put on the ham on the mayonnaise on a slice of bread
    rested 15 cm above the bread, higher than what the bread was taken to hold (only what lay within
    its own height of the bread): "turkey landed 0.0 cm outside bread #5". What is stacked on the
    contents is contents too (transfer.contents)."""
    fill = ["mayonnaise", "ham", "turkey", "cheese"]
    kitchen = [
        obj("cutting board", ingredients=("bread",)),
        obj("bread", "sliced", container="cutting board"),
        *[obj(x, container="plate") for x in fill],
        obj("plate", ingredients=tuple(fill)),
    ]
    units, have = [], []
    for x in fill:
        before = obj("bread", "sliced", ingredients=tuple(sorted(have)), container="cutting board")
        have.append(x)
        after = obj("bread", "sliced", ingredients=tuple(sorted(have)), container="cutting board")
        units.append(
            unit([before, obj(x, container="plate")], "pick-and-place", [after, obj(x, container="bread")])
        )
    scene = build_scene(units, kitchen)
    drv = Driver(scene)
    for u in units:
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, check.why


def test_matter_poured_onto_a_heap_above_the_rim_has_landed() -> None:
    """Official 0065 (chicken broccoli alfredo) FU 14: chicken broth poured into a cooking pan heaped
    with chicken and garlic pieces rested on the pieces above the pan's low rim, and counted as
    spilled (0/4): the heap was measured at the pieces' centres, not their tops (contents_top measures
    tops). A particle resting on a particle that lies above the rim has landed."""
    pan = obj("cooking pan", ingredients=("rice",))
    kitchen = [
        pan,
        obj("rice", container="cooking pan"),
        obj("cup", ingredients=("broth",)),
        obj("broth", container="cup"),
    ]
    pour = unit(
        [*kitchen],
        "pour",
        [obj("cooking pan", ingredients=("broth", "rice")), obj("broth", container="cooking pan")],
    )
    scene = build_scene([pour], kitchen)
    m, d = scene.model, scene.data
    p, rice, broth = scene.objects["cooking pan"], scene.objects["rice"], scene.objects["broth"]
    c = d.xpos[p.body].copy()
    rim = c[2] + p.spec.size[2]
    r = float(m.geom_size[rice.particle_geoms[0], 0])
    for body, z in ((rice.particles[0], rim + 0.01), (broth.particles[0], rim + 0.01 + 2 * r)):
        j = int(m.body_jntadr[body])
        d.qpos[m.jnt_qposadr[j] : m.jnt_qposadr[j] + 3] = (c[0], c[1], z)
    mujoco.mj_forward(m, d)
    check = T._landed(Driver(scene), [broth.particles[0]], "broth particles", scene.objects["cup"], p)
    assert check.ok, check.why


def test_wake_wakes_a_sleeping_tree_and_changes_no_velocity() -> None:
    """A film changes collision bits of trees that may be asleep (official 0082 ended in MuJoCo's
    "countContact: contact 14 involves sleeping geom 12"); scene.model.wake wakes them first."""
    bowl = [obj("bowl", ingredients=("salt",)), obj("salt", container="bowl")]
    scene = build_scene([unit(bowl, "mix", bowl)], bowl)
    m, d = scene.model, scene.data
    body = scene.objects["salt"].particles[0]
    tree = int(m.body_treeid[body])
    for _ in range(2000):
        mujoco.mj_step(m, d)
        if d.tree_asleep[tree] >= 0:
            break
    assert d.tree_asleep[tree] >= 0, "the salt never fell asleep"
    wake(m, d, body)
    va = int(m.body_dofadr[body])
    assert np.all(d.qvel[va : va + 6] == 0.0)
    mujoco.mj_step(m, d)
    assert d.tree_asleep[tree] < 0


def test_a_vessel_a_scrape_moves_onto_the_stove_is_set_on_it() -> None:
    """Official EPIC-P01_01 (stir-fry rice) FU 22 ``scrape``: the celery is scraped off the board into
    the cooking pan, which ends ``on [stove]``. A pour-family move of a vessel onto an appliance tipped
    the pan's contents onto the stove ("0/3 of the contents of cooking pan landed in stove"); an
    appliance holds no particles, so the pan is set on it."""
    kitchen = [
        obj("cutting board", ingredients=("celery",)),
        obj("celery", "sliced", "on [cutting board]"),
        obj("knife", "clean"),
        obj("cooking pan", "empty"),
        obj("stove", "on"),
    ]
    scrape = unit(
        kitchen[:4],
        "scrape",
        [
            obj("knife", "dirty"),
            obj("cutting board", "dirty"),
            obj("cooking pan", "on [stove]", ingredients=("celery",)),
            obj("celery", "sliced", container="pan"),
        ],
    )
    later = unit([obj("stove", "on")], "turn off", [obj("stove", "off")])  # the recipe's stove
    scene = build_scene([scrape, later], kitchen, frozenset({"knife", "cutting board"}))
    drv = Driver(scene)
    check = run_primitive(drv, P.resolve_roles(scrape, scene))
    assert check.ok, check.why
    pan, stove = scene.objects["cooking pan"], scene.objects["stove"]
    assert drv.inside(stove, drv.d.xpos[pan.body], above=0.1)
    celery = scene.objects["celery"]
    assert all(drv.inside(pan, drv.d.xpos[b], above=0.05) for b in celery.particles)
