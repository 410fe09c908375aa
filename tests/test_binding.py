"""Object instances (foon.binding): every input of every step is one instance, every instance has bodies
of its own, and the binding is recorded.

One scene body stood for every object of a label: a repeated sub-plan or a second use of a stock item
acted on the body the first use had moved, emptied or cut (issue 19: chocolate chip muffin, ids, FU 46
"shaker holds none of the cinnamon particles" because FU 12 had poured them)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from units import obj, unit

import executor
import foon
from executor.events import FUAttempt, FUStarted, ListSink, StateTransition
from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.offline.diff import Side, Step, diff_sides
from executor.read import read_recording
from executor.run_api import execute_with
from executor.run_loop import RunConfig, execute
from executor.scene import build_scene
from foon.binding import KITCHEN, bind, misspelling
from foon.loading import load_foon
from foon.tasktree import TaskTree

SHAKER = obj("shaker", ingredients=("salt",))
SALT = obj("salt", "granulated", container="shaker")
BOWL = obj("bowl", "empty")
POUR = unit([SHAKER, SALT, BOWL], "pour", [obj("bowl", ingredients=("salt",)), obj("salt", container="bowl")])

ONION = obj("onion", "whole", container="cutting board")
BOARD, KNIFE = obj("cutting board"), obj("knife")
SLICED = obj("onion", "sliced", container="cutting board")
SLICE = unit([ONION, KNIFE], "slice", [SLICED, KNIFE])
PLACE = unit(
    [SLICED, BOWL],
    "pick-and-place",
    [obj("bowl", ingredients=("onion",)), obj("onion", "sliced", container="bowl")],
)


def test_a_stock_item_used_twice_is_two_instances() -> None:
    b = bind([POUR, POUR], [SHAKER, SALT, BOWL])
    assert [s.inputs for s in b.steps] == [("shaker", "salt", "bowl"), ("shaker #2", "salt #2", "bowl #2")]
    assert [s.outputs for s in b.steps] == [("bowl", "salt"), ("bowl #2", "salt #2")]
    second = b.steps[1].unit
    assert second.inputs[1].container == "shaker #2" and second.outputs[1].container == "bowl #2"
    assert {i.name: i.origin for i in b.instances} == {n: KITCHEN for n in ("shaker", "salt", "bowl")} | {
        n: KITCHEN for n in ("shaker #2", "salt #2", "bowl #2")
    }


def test_an_appliance_is_one_instance_and_a_board_holding_food_is_not_empty() -> None:
    """A kitchen has one stove, whatever state a step names it in; a board a step put an onion on (and
    did not list again) is not the empty board of the next step."""
    off, on = obj("stove", "off"), obj("stove", "on")
    pot = obj("pot", "empty", container="stove")
    turn_on = unit([off], "turn on", [on])
    heat = unit([pot, on], "heat", [obj("pot", "hot", container="stove"), on])
    b = bind([turn_on, heat, turn_on], [off, pot], single=["stove"])
    assert [s.inputs for s in b.steps] == [("stove",), ("pot", "stove"), ("stove",)]
    assert b.steps[1].unit.inputs[0].container == "stove"
    # the macaroni's pot stands "in [stove]" before a step takes the kitchen's "stove (on)": the one
    # stove starts on, as the plan first takes it
    kitchen = [off, on, obj("pot", "empty", container="stove"), obj("pitcher", ingredients=("water",))]
    water = obj("water", container="pitcher")
    fill = unit(
        [kitchen[2], kitchen[3], water],
        "pour",
        [obj("pot", ingredients=("water",), container="stove"), obj("water", container="pot")],
    )
    boil = unit(
        [obj("pot", ingredients=("water",), container="stove"), on],
        "boil",
        [
            obj("pot", "hot", ingredients=("water",), container="stove"),
            obj("water", "boiling", container="pot"),
            on,
        ],
    )
    b = bind([fill, boil], [*kitchen, water], single=["stove"])
    assert {i.name: i.start for i in b.instances}["stove"] == on
    assert b.steps[1].outputs == ("pot", "water", "stove")  # the water poured in boils: no second water
    assert [i.name for i in b.instances] == ["pot", "pitcher", "water", "stove"]
    empty = obj("cutting board", "empty")
    place = unit(
        [obj("onion", "whole"), empty], "pick-and-place", [obj("onion", "whole", container="cutting board")]
    )
    b = bind([place, place], [obj("onion", "whole"), empty], utensils=["cutting board"])
    assert [s.inputs for s in b.steps] == [("onion", "cutting board"), ("onion #2", "cutting board #2")]
    spoon = obj("spoon")
    stir = unit(
        [obj("pot", ingredients=("water",)), spoon], "stir", [obj("pot", "stirred", ingredients=("water",))]
    )
    b = bind([stir, stir], [obj("pot", ingredients=("water",)), spoon], utensils=["spoon"])
    assert [s.inputs for s in b.steps] == [("pot", "spoon"), ("pot #2", "spoon")]  # one spoon, put back


def test_a_filled_bowl_named_in_a_holder_no_step_put_it_in_is_the_bowl_its_contents_are_in() -> None:
    """Official 0008 (buckeye candy): peanut butter is scooped into the bowl, then ``blend*`` takes
    ``bowl (contains {peanut butter}) in [mixer]`` with ``peanut butter in [bowl]``. No step put a bowl
    in a mixer, so that bowl is recipe stock, but the peanut butter the step lists lies in the first
    bowl: the blend acts on that bowl (it stirred an empty second bowl: "finger never touched the
    contents of bowl #2"). A stock bowl whose contents lie elsewhere stays a second bowl."""
    jar, pb = obj("jar", ingredients=("peanut butter",)), obj("peanut butter", container="jar")
    bowl = obj("bowl", "empty")
    scoop = unit(
        [bowl, jar, pb],
        "scoop",
        [obj("bowl", ingredients=("peanut butter",)), obj("peanut butter", container="bowl")],
    )
    in_mixer = obj("bowl", ingredients=("peanut butter",), container="mixer")
    blend = unit(
        [in_mixer, obj("peanut butter", container="bowl")],
        "blend",
        [obj("bowl", ingredients=("peanut mixture",)), obj("peanut mixture", container="bowl")],
    )
    b = bind([scoop, blend], [bowl, jar, pb, in_mixer])
    assert b.steps[1].inputs == ("bowl", "peanut butter")
    assert [i.name for i in b.instances if i.label == "bowl"] == ["bowl"]
    # the same bowl from the kitchen, its peanut butter in it too: no present bowl holds it, a new bowl
    b = bind([blend], [in_mixer, obj("peanut butter", container="bowl")])
    assert b.steps[0].inputs == ("bowl", "peanut butter")
    b = bind([scoop, unit([bowl, jar, pb], "scoop", scoop.outputs), blend], [bowl, jar, pb, in_mixer])
    assert b.steps[2].inputs == ("bowl #2", "peanut butter #2")  # the latest bowl holding peanut butter


def test_a_second_stock_liquid_comes_in_its_own_vessel() -> None:
    """Course grilled cheese sandwich (all four methods), FU 6 ``spray``: every slice is sprayed with
    ``olive oil (liquid; in [spray bottle])`` from the stock. Four uses are four olive oils; in one spray
    bottle, the first spray emptied all of them ("spray bottle holds none of the olive oil #2
    particles"). Each stock instance starts in a spray bottle of its own."""
    bread, plate = obj("bread", "sliced", container="plate"), obj("plate", ingredients=("bread",))
    oil = obj("olive oil", "liquid", container="spray bottle")
    spray = unit(
        [plate, bread, obj("cooking spray", ingredients=("olive oil",)), oil],
        "spray",
        [
            obj("bread", "sliced", ingredients=("olive oil",), container="plate"),
            obj("olive oil", container="bread"),
        ],
    )
    b = bind(
        [spray, spray],
        [plate, bread, oil, obj("spray bottle"), obj("cooking spray", ingredients=("olive oil",))],
    )
    assert [s.unit.inputs[3].container for s in b.steps] == ["spray bottle", "spray bottle #2"]
    starts = {k.label: k.container for k in b.kitchen if k.label.startswith("olive oil")}
    assert starts == {"olive oil": "spray bottle", "olive oil #2": "spray bottle #2"}


def test_a_stock_item_used_twice_gets_two_bodies() -> None:
    """Two pours from the kitchen's shaker of salt into an empty bowl: two shakers, two bowls, each
    bowl with its own salt (one body per label poured the emptied shaker again, "salt already in bowl")."""
    b = bind([POUR, POUR], [SHAKER, SALT, BOWL])
    units = [s.unit for s in b.steps]
    scene = build_scene(units, b.kitchen, kinds_of=b.label_of())
    drv = Driver(scene)
    for u in units:
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok and check.value == 1.0, f"{u.motion.name}: {check.why}"
    for bowl, salt in (("bowl", "salt"), ("bowl #2", "salt #2")):
        vessel = scene.objects[bowl]
        assert all(drv.inside(vessel, drv.d.xpos[p], above=0.03) for p in scene.objects[salt].particles)


def test_a_run_records_the_instances_of_every_step() -> None:
    tree = TaskTree(obj("bowl", ingredients=("salt",)), (POUR, POUR), "h2", "strict")
    sink = ListSink()
    cfg = RunConfig(seed=0, success="always", max_retries=0, max_replans=0)
    res = execute(tree, foon=load_foon(), kitchen=[SHAKER, SALT, BOWL], motions={}, config=cfg, sinks=[sink])
    whys = [e.why for e in sink.events if isinstance(e, FUAttempt)]
    assert res.status == "succeeded", whys
    started = [e for e in sink.events if isinstance(e, FUStarted)]
    assert [e.input_instances for e in started] == [
        ("shaker", "salt", "bowl"),
        ("shaker #2", "salt #2", "bowl #2"),
    ]
    changed = {e.label: e.instance for e in sink.events if isinstance(e, StateTransition)}
    assert changed == {"bowl": "bowl", "salt": "salt"}  # the second pour adds a second of each: no change


def test_a_repeated_sub_plan_acts_on_its_own_instances() -> None:
    """Slice an onion and put it in a bowl, twice: the second onion is sliced on the board and goes
    into a second bowl; the first bowl keeps the first onion's pieces, and gets none of the second's."""
    kitchen = [ONION, BOARD, KNIFE, BOWL]
    b = bind([SLICE, PLACE, SLICE, PLACE], kitchen)
    assert [s.inputs for s in b.steps] == [
        ("onion", "knife"),
        ("onion", "bowl"),
        ("onion #2", "knife"),  # the knife is handed back: the same knife
        ("onion #2", "bowl #2"),
    ]
    units = [s.unit for s in b.steps]
    # the second stock onion lies on a board of its own: the first board held the first onion from
    # the start (one holder per stock instance of a label, see the olive oil test below)
    assert units[2].inputs[0].container == "cutting board #2"
    scene = build_scene(units, b.kitchen, cut_labels=["onion", "onion #2"], kinds_of=b.label_of())
    drv = Driver(scene)
    for u in units:
        check = run_primitive(drv, P.resolve_roles(u, scene))
        assert check.ok, f"{u.motion.name}: {check.why}"
    for bowl, onion, other in (("bowl", "onion", "onion #2"), ("bowl #2", "onion #2", "onion")):
        vessel = scene.objects[bowl]
        pieces = scene.objects[onion].particles
        assert scene.objects[onion].in_pieces and len(pieces) == 3
        assert all(drv.inside(vessel, drv.d.xpos[p], above=0.03) for p in pieces), f"{onion} not in {bowl}"
        assert not any(drv.inside(vessel, drv.d.xpos[p], above=0.03) for p in scene.objects[other].particles)


def _course(course_dir: Path, goal: str) -> foon.Problem:
    return foon.load_problem(
        [course_dir / "FOON.txt"],
        kitchen=course_dir / "kitchen.json",
        motions=course_dir / "motion.txt",
        utensils=course_dir / "utensils.txt",
        goals=course_dir / "goal_nodes.json",
        goal=goal,
    )


def test_the_binding_is_a_function_of_the_plan(course_dir: Path) -> None:
    """Bound twice, a course plan binds the same way; every instance has one name, every step's
    inputs are distinct instances, and a repeated step binds instances of its own."""
    p = _course(course_dir, "chocolate chip muffin")
    t = foon.retrieve(p, method="ids")
    a, b = bind(t.units, p.kitchen, p.utensils), bind(t.units, p.kitchen, p.utensils)
    assert json.dumps(a.to_json()) == json.dumps(b.to_json())
    names = [i.name for i in a.instances]
    assert len(names) == len(set(names))
    for s in a.steps:
        assert len(set(s.inputs)) == len(set(s.unit.inputs))
    first: dict[object, tuple[str, ...]] = {}
    for u, s in zip(t.units, a.steps, strict=True):
        if u in first and any(o not in u.outputs for o in u.inputs):  # a repeated step that consumes
            assert s.inputs != first[u]
        first.setdefault(u, s.inputs)


@pytest.mark.slow
def test_the_binding_is_in_summary_json_and_the_mcap(tmp_path: Path) -> None:
    p = foon.load_problem(goal="salad")
    t = foon.retrieve(p, method="h2")
    cfg = RunConfig(seed=0, success="always", max_retries=0, max_replans=0)
    executor.run(t, p, config=cfg, out=tmp_path / "run")
    want = [s.to_dict() for s in bind(t.units, p.kitchen, p.utensils).steps]
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    got = [{"inputs": f["input_instances"], "outputs": f["output_instances"]} for f in summary["fus"]]
    assert got == want
    rec = read_recording(tmp_path / "run" / "run.mcap")
    fus = [
        {"inputs": f.started["input_instances"], "outputs": f.started["output_instances"]} for f in rec.fus()
    ]
    assert fus == want


@pytest.mark.slow
def test_a_course_run_that_failed_on_one_body_per_label_now_succeeds(course_dir: Path) -> None:
    """carrot salad, ids: the plan squeezes and pours lemon juice twice (FUs 5-7, again 33-35). With
    one body per label the second pour found the juice already poured, "bowl holds none of the lemon
    juice particles" (FU 35); now it pours a second bowl of juice. The plan's first 36 FUs are run
    (the whole run succeeds too, in about twice the time)."""
    p = _course(course_dir, "carrot salad")
    t = foon.retrieve(p, method="ids")
    assert t.units[35].motion.name == "pour"
    head = TaskTree(t.units[35].outputs[0], t.units[:36], "ids", "strict")
    cfg = RunConfig(seed=0, success="always", max_retries=0, max_replans=0)
    sink = ListSink()
    r = execute_with(head, p, cfg, [sink], "carrot-salad")
    assert r.status == "succeeded", r.reason
    started = {e.index: e for e in sink.events if isinstance(e, FUStarted)}
    assert started[35].input_instances == ("salad bowl #2", "bowl #3", "lemon juice #2")


def test_diff_names_a_step_bound_to_other_instances() -> None:
    a = Side(
        "a", "recording", (Step(POUR, "succeeded", instances=("shaker", "salt", "bowl", "bowl", "salt")),)
    )
    b = Side(
        "b",
        "recording",
        (Step(POUR, "succeeded", instances=("shaker", "salt", "bowl #2", "bowl #2", "salt")),),
    )
    d = diff_sides(a, b)
    assert [c.kind for c in d.changes] == ["instances"]
    assert "bowl #2" in d.changes[0].detail
    assert diff_sides(a, a).same


def test_an_input_with_a_misspelt_label_is_the_present_instance_it_names() -> None:
    """Course cocktail (all four methods) FU 7 ``sprinkle``: the glass the earlier steps filled is
    ``highball glass``; the sprinkle takes ``highball glas (contains {…})`` (the data's misspelling) and
    makes ``highball glass``. That was a second, empty glass from the kitchen, and the celery salt
    was aimed at it (1/4 landed). A present instance that is the input but for a misspelt label is
    it, and the output continues it."""
    glass = obj("highball glass", ingredients=("vodka",))
    fill = unit(
        [
            obj("highball glass", "empty"),
            obj("jigger", ingredients=("vodka",)),
            obj("vodka", container="jigger"),
        ],
        "pour",
        [glass, obj("vodka", container="highball glass")],
    )
    salted = obj("highball glass", ingredients=("celery salt", "vodka"))
    sprinkle = unit(
        [obj("highball glas", ingredients=("vodka",)), obj("celery salt", container="shaker")],
        "sprinkle",
        [salted, obj("celery salt", container="highball glass")],
    )
    kitchen = [
        obj("highball glass", "empty"),
        obj("jigger", ingredients=("vodka",)),
        obj("vodka", container="jigger"),
    ]
    b = bind([fill, sprinkle], [*kitchen, obj("highball glas", ingredients=("vodka",)), sprinkle.inputs[1]])
    assert b.steps[1].inputs[0] == "highball glass" and b.steps[1].outputs[0] == "highball glass"
    assert [i.name for i in b.instances if "glas" in i.label] == ["highball glass"]
    # a label that is not a misspelling of the present one stays a kitchen item of its own
    other = unit([obj("shot glass", ingredients=("vodka",))], "pour", [obj("shot glass", "empty")])
    assert bind([fill, other], [*kitchen, other.inputs[0]]).steps[1].inputs == ("shot glass",)


def test_misspelling_is_a_short_tail_or_one_letter_of_a_long_label() -> None:
    assert misspelling("highball glas", "highball glass") and misspelling("shot glas", "shot glass")
    assert misspelling("cutting board", "cuttng board")
    assert not misspelling("pan", "pot") and not misspelling("tomato", "potato")
    assert not misspelling("salad", "salsa") and not misspelling("lemon", "melon")
    assert not misspelling("onion", "onion") and not misspelling("bowl", "bowls")


def test_a_filled_vessel_is_the_one_holding_most_of_its_contents() -> None:
    """Course breakfast muffin (all four methods) FU 22 ``mix``: ``muffin pan (contains {egg, bacon,
    potato, cheddar})`` with bacon, potato and cheddar in the muffin pan FU 21 sprinkled them into and
    the egg in the first muffin pan (FU 21 used up the second pan's egg). No one pan holds all four,
    so the mix took a third, empty pan ("muffin pan #3 holds nothing to mix"). It is the pan that
    holds most of them (3 of 4); with no pan holding more than half, a stock pan of its own."""
    egg = obj("egg", container="muffin pan")
    pour = unit(
        [obj("muffin pan", "empty"), obj("bowl", ingredients=("egg",)), obj("egg", container="bowl")],
        "pour",
        [obj("muffin pan", ingredients=("egg",)), egg],
    )
    on_board = [obj(x, container="board") for x in ("bacon", "potato", "cheddar")]
    board = obj("board", ingredients=("bacon", "cheddar", "potato"))
    sprinkle = unit(
        [obj("muffin pan", ingredients=("egg",)), egg, board, *on_board],
        "sprinkle",
        [
            obj("muffin pan", ingredients=("bacon", "cheddar", "egg", "oil", "potato")),
            *[obj(x, container="muffin pan") for x in ("bacon", "potato", "cheddar")],
        ],
    )
    made = [obj("muffin pan", ingredients=("egg mixture",)), obj("egg mixture", container="muffin pan")]
    stock = obj("muffin pan", ingredients=("bacon", "cheddar", "egg", "potato"))
    inside = [egg, *[obj(x, container="muffin pan") for x in ("bacon", "potato", "cheddar")]]
    mix = unit([stock, *inside, obj("fork")], "mix", made)
    kitchen = [*pour.inputs, board, *on_board, stock, obj("fork")]
    b = bind([pour, pour, sprinkle, mix], kitchen)
    assert b.steps[2].outputs[0] == "muffin pan #2"
    assert b.steps[3].inputs[:2] == ("muffin pan #2", "egg")  # the egg in the first pan, bacon… in #2
    half = unit([stock, inside[0], inside[1], obj("fork")], "mix", made)
    b = bind([pour, pour, sprinkle, half], kitchen)
    assert b.steps[3].inputs[0] == "muffin pan #3"


def test_a_vessel_no_output_lists_stays_while_it_holds_what_it_contains() -> None:
    """Course shrimp mango salad (all four methods) FU 83-86: oil is poured on the shrimp on a plate, and
    the pour lists the plate as an input only; the next steps each take ``plate (contains {shrimp})``.
    The plate ended with the pour, so each step took a new stock plate and moved the shrimp onto it.
    A vessel still holding what the step took it as containing stays, and is the next step's plate."""
    plate = obj("plate", ingredients=("shrimp",))
    shrimp = obj("shrimp", container="plate")
    oiled = obj("shrimp", ingredients=("olive oil",), container="plate")
    oil = unit(
        [obj("bottle", ingredients=("olive oil",)), obj("olive oil", container="bottle"), plate, shrimp],
        "pour",
        [oiled, obj("olive oil", container="shrimp")],
    )
    salt = unit(
        [plate, oiled, obj("salt", container="grinder")],
        "grind and sprinkle",
        [obj("shrimp", ingredients=("olive oil", "salt"), container="plate")],
    )
    b = bind([oil, salt], [*oil.inputs, obj("salt", container="grinder")])
    assert b.steps[1].inputs[:2] == ("plate", "shrimp")
    assert [i.name for i in b.instances if i.label == "plate"] == ["plate"]


def test_a_lid_put_in_a_holder_that_is_nowhere_covers_the_pot_and_is_the_lid_taken_off() -> None:
    """Course cilantro-lime rice (all four methods) FU 34 ``cover``: the pot becomes ``covered`` and
    the lid ends ``in [pan]``, a label no step, instance or kitchen item is: it was given a pan of its
    own, and FU 36 ``uncover`` (``pot lid (in [pot])``) took a second lid from the kitchen, which the
    scene had laid on the pot's floor under the rice. The lid of a step that covers a vessel is on that
    vessel, and the lid the uncover takes is the one on the pot."""
    pot = obj("pot", ingredients=("rice",), container="stove")
    cover = unit(
        [pot, obj("pot lid")],
        "cover",
        [obj("pot", "covered", ingredients=("rice",), container="stove"), obj("pot lid", container="pan")],
    )
    uncover = unit(
        [obj("pot", "covered", ingredients=("rice",), container="stove"), obj("pot lid", container="pot")],
        "uncover",
        [pot, obj("pot lid")],
    )
    b = bind([cover, uncover], [pot, obj("pot lid"), obj("pot lid", container="pot"), obj("stove")])
    assert b.steps[0].unit.outputs[1].container == "pot"
    assert b.steps[1].inputs == ("pot", "pot lid")
    assert [i.name for i in b.instances] == ["pot", "pot lid", "stove"]
    # a holder that is a kitchen item stays what the step names
    kept = bind([cover], [pot, obj("pot lid"), obj("pan"), obj("stove")])
    assert kept.steps[0].unit.outputs[1].container == "pan"
