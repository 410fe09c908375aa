"""Pour-family mechanisms the unperturbed official sweep failed on (issue 19), each from the data: what
a step lays ``on [X]`` lies on the step's own ``X``; a liquid put on a food is poured onto it; a body
lying on its side is set down with its centre over the spot; a vessel
poured from is lifted to travel height before it is carried back; what lands on a food that is now in
pieces has landed; a bowl on a mixer is not lifted by the finger that switched the mixer on."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from units import obj, unit

import executor
import foon
from executor.motion import families as P
from executor.motion.driver import TRAVEL_Z, Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from executor.scene.aliases import scene_plan
from foon.loading import load_foon

ALWAYS = executor.RunConfig(seed=0, success="always", max_retries=0, max_replans=0)


def _unit(path: Path, motion: str, subject: str):
    """The first unit of ``path`` with ``motion`` that takes ``subject``."""
    units = load_foon([path]).units
    return next(u for u in units if u.motion.name == motion and any(o.label == subject for o in u.inputs))


def test_an_object_laid_on_a_holder_lies_on_the_steps_instance_of_it(official_dir: Path) -> None:
    """Official 0077 bread toast: its sub-plan (a pan on the stove, a buttered slice on the pan) is
    repeated; every slice's ``on [cooking pan]`` was the first pan of the kitchen, taken off the stove
    when the second was put there, and the four slices were stacked on it (FU 19: the milk poured on
    the top slice knocked the stack over, 0/4 landed)."""
    p = foon.load_problem(official_dir / "0077-bread_toast.txt")
    t = foon.retrieve(p, "h1")
    b = scene_plan(t.units, p.kitchen, p.utensils)
    laid = 0
    for sb in b.steps:
        for o in sb.unit.outputs:
            on = [s.args[0] for s in o.states if s.name == "on" and s.bracket == "[" and s.args]
            if o.label.startswith("bread") and on and on[0].startswith("cooking pan"):
                assert on[0] in sb.inputs, (sb.inputs, o.label, on)
                laid += 1
    assert laid >= 2
    pans = {
        next(s.args[0] for s in o.states if s.name == "on" and s.args)
        for sb in b.steps
        for o in sb.unit.outputs
        if o.label.startswith("bread") and any(s.name == "on" and s.args for s in o.states)
    }
    assert len(pans - {"plate"}) >= 2  # each slice on its own pan


def test_a_liquid_put_on_a_food_is_poured_onto_it(official_dir: Path) -> None:
    """Official 0014 grilled shrimp FU 8 ``add``: olive oil, salt and black pepper end ``on [shrimp]``;
    a food is no holder, so each "had nowhere to go". A liquid or powder the unit puts on a food it
    takes is poured onto that food."""
    u = _unit(official_dir / "0014-grilled_shrimp.txt", "add*", "shrimp")
    scene = build_scene([u], [o for o in u.inputs], labels=[o.label for o in u.inputs])
    roles = P.resolve_roles(u, scene)
    assert roles.family == P.POUR
    assert {m[0]: m[2] for m in roles.moves} == {
        "olive oil": "shrimp",
        "salt": "shrimp",
        "black pepper": "shrimp",
    }
    assert {m[0]: m[1] for m in roles.moves} == {
        "olive oil": "bottle",
        "salt": "grinder",
        "black pepper": "pepper mill",
    }


def test_a_body_lying_on_its_side_is_set_down_with_its_centre_over_the_spot() -> None:
    """Official 0086 apple turnover FU 27: the filling lay on its side, so its grasp site was on a side
    face, 3 cm from its centre; the gripper was put over the dough's middle, the filling's centre over
    its edge, and it fell off ("landed 4.5 cm outside dough #4")."""
    dough = obj("dough", "flattened")
    filling = obj("filling", container="plate")
    pour = unit(
        [dough, filling],
        "pour",
        [obj("dough", "flattened", ingredients=("filling",)), obj("filling", "on [dough]")],
    )
    scene = build_scene([pour], [dough, filling, obj("plate")], labels=["dough", "filling", "plate"])
    m, d = scene.model, scene.data
    f = scene.objects["filling"]
    q = int(m.jnt_qposadr[int(m.body_jntadr[f.body])])
    d.qpos[q + 3 : q + 7] = (np.sqrt(0.5), 0.0, -np.sqrt(0.5), 0.0)  # on its side, as it lay
    mujoco.mj_forward(m, d)
    for _ in range(200):
        mujoco.mj_step(m, d)
    site, centre = d.site_xpos[f.site], d.xpos[f.body]
    assert float(np.hypot(*(site - centre)[:2])) > 0.02  # the case this is about
    check = run_primitive(Driver(scene), P.resolve_roles(pour, scene))
    assert check.ok, check.why


@pytest.mark.slow
def test_a_vessel_poured_from_rises_before_it_is_carried_back(official_dir: Path) -> None:
    """Official ACT-0068 apple cake FU 26: the bottle poured into the mug was carried back from 30 cm
    up, through the 20 cm blender jar standing between, which fell over (FU 28: the butter "landed
    4.5 cm outside blender jar #2"). It rises to travel height first; the recipe succeeds."""
    p = foon.load_problem(official_dir / "ACT-0068-apple_cake.txt")
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    assert r.status == "succeeded", r.reason
    assert TRAVEL_Z > 0.4


@pytest.mark.slow
@pytest.mark.parametrize(
    "recipe",
    [
        "0016-easy_garlic_bread-one-pot-chef",  # butter spread on a sliced bread: its pieces
        "0077-bread_toast",  # each slice on its own pan
        "0014-grilled_shrimp",  # oil, salt and pepper onto the shrimp
        "0069-potato_croquette",  # the meat mix made in the step's cooking pan
        "EPIC-P04_23-massaman_curry_paste",  # the galangal held by a side face, set in the mortar
    ],  # 0058 (the bowl stays on the mixer: 4 min of a run) is left to benchmarks/official_recipes.py
)
def test_official_pour_recipes_succeed(official_dir: Path, recipe: str) -> None:
    p = foon.load_problem(official_dir / f"{recipe}.txt")
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    assert r.status == "succeeded", r.reason


def test_a_made_object_in_a_head_word_holder_is_in_the_steps_vessel(official_dir: Path) -> None:
    """Official 0069 potato croquette: the mix makes ``meat mix (in [pan])`` in the ``cooking pan``
    that then ``contains {meat mix}``; no step has a ``pan``, so the meat mix was made in a bare pan
    of the kitchen, where it toppled as it appeared, and the scrape's grasp missed it by 4.5 cm (FU 61).
    The step's output whose head word is the holder and that contains it is where it is made."""
    p = foon.load_problem(official_dir / "0069-potato_croquette.txt")
    t = foon.retrieve(p, "h1")
    b = scene_plan(t.units, p.kitchen, p.utensils)
    made = [
        (sb, o)
        for sb in b.steps
        for o in sb.unit.outputs
        if o.label.startswith("meat mix") and sb.unit.motion.name == "mix"
    ]
    assert made
    for sb, o in made:
        assert o.container is not None and o.container.startswith("cooking pan"), o.container
        assert o.container in sb.outputs


def test_a_bowl_on_a_mixer_stays_when_the_mixer_is_switched_on() -> None:
    """Official 0058 chocolate cake FU 23: the bowl on the mixer overhangs its front, over the knob; the
    finger that turned the knob rose under the bowl's rim, lifted it 4 cm and tipped it off the mixer,
    and the water poured into it next all spilled (FU 24, 0/4); at FU 55, the knob already on, the
    finger came down beside the lever onto the bowl's rim."""
    bowl = obj("bowl", ingredients=("milk",), container="mixer")
    milk = obj("milk", container="bowl")
    on = unit([obj("mixer", "off"), bowl], "turn on", [obj("mixer", "on"), bowl])
    scene = build_scene([on], [obj("mixer", "off"), bowl, milk], labels=["mixer", "bowl", "milk"])
    drv = Driver(scene)
    drv.dwell(0.3)
    b = scene.objects["bowl"]
    start = drv.d.xpos[b.body].copy()
    for _ in range(2):  # and again at a knob already on (the repeated sub-plan's FU 55)
        check = run_primitive(drv, P.resolve_roles(on, scene))
        assert check.ok, check.why
        drv.dwell(0.5)
        moved = float(np.linalg.norm(drv.d.xpos[b.body] - start))
        assert moved < 0.005, f"the bowl moved {100 * moved:.1f} cm"
