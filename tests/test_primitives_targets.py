"""Primitives do what a unit says on the targets recipes name (issue 19): oil sprayed onto a slice stays
on it, pieces put on a plate that holds some find room, a scoop goes down where the matter lies, a stir
moves contents spread over a bowl's floor; and the destinations the official data writes (``in [pan]``
for the cooking pan, ``in [muff]``, ``on [meat]``) resolve to the input that gains the matter. Every
check threshold is in the one table, with a reason."""

from __future__ import annotations

from pathlib import Path

import mujoco
import pytest
from units import obj, unit, unit_of

from executor.motion import checks as C
from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from foon.model import FoonObject


def _place_particles(scene, bodies, points) -> None:
    m, d = scene.model, scene.data
    for b, p in zip(bodies, points, strict=True):
        j = int(m.body_jntadr[b])
        qa, va = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])
        d.qpos[qa : qa + 3] = p
        d.qpos[qa + 3 : qa + 7] = (1, 0, 0, 0)
        d.qvel[va : va + 6] = 0
    mujoco.mj_forward(m, d)


def test_oil_sprayed_onto_a_slice_stays_on_it() -> None:
    """grilled cheese sandwich (every method, seed 0, always) FU 1: the spray bottle's four particles
    landed on the bread at 0.7 m/s and rolled off onto the plate (0/4 landed)."""
    bread, plate = obj("bread", "sliced"), obj("plate", "empty")
    on_plate = obj("bread", "sliced", container="plate")
    place = unit([bread, plate], "pick-and-place", [obj("plate", ingredients=("bread",)), on_plate])
    spray = unit(
        [
            obj("plate", ingredients=("bread",)),
            on_plate,
            obj("cooking spray", ingredients=("olive oil",)),
            obj("olive oil", "liquid", container="spray bottle"),
        ],
        "spray",
        [
            obj("bread", "sliced", ingredients=("olive oil",), container="plate"),
            obj("olive oil", "liquid", container="bread"),
        ],
    )
    kitchen = [bread, plate, obj("cooking spray", ingredients=("olive oil",))]
    kitchen.append(obj("olive oil", "liquid", container="spray bottle"))
    scene = build_scene([place, spray], kitchen, frozenset({"cooking spray"}))
    drv = Driver(scene)
    assert run_primitive(drv, P.resolve_roles(place, scene)).ok
    roles = P.resolve_roles(spray, scene)
    assert roles.target == "bread"
    check = run_primitive(drv, roles)
    assert check.ok and check.value >= C.POUR_SHARE, check.why


def test_pieces_put_on_a_plate_that_holds_some_find_room() -> None:
    """wrap (h1, ids; seed 0, always) FU 15: the second piece was released over the edge of the first
    and slid off the plate (1/3 landed)."""
    cut = unit([obj("wrap", "rolled"), obj("knife")], "slice", [obj("wrap", "sliced"), obj("knife")])
    place = unit(
        [obj("wrap", "sliced"), obj("plate", "empty")],
        "pick-and-place",
        [obj("wrap", "sliced", container="plate"), obj("plate", ingredients=("wrap",))],
    )
    scene = build_scene([cut, place], [], labels=["wrap", "knife", "plate"], cut_labels=["wrap"])
    drv = Driver(scene)
    assert run_primitive(drv, P.resolve_roles(cut, scene)).ok
    check = run_primitive(drv, P.resolve_roles(place, scene))
    assert check.ok and check.value == 1.0, check.why


def _bowl_of(matter: str, tool: str | None, motion: str, out: list[FoonObject]):
    ins = [obj("bowl", ingredients=(matter,)), obj(matter, container="bowl")]
    if tool is not None:
        ins.append(obj(tool))
    u = unit(ins, motion, out)
    scene = build_scene([u], [obj(matter, container="bowl")], frozenset({tool} if tool else ()))
    return u, scene


def test_a_scoop_goes_down_where_the_matter_lies() -> None:
    """macaroni and cheese (h2, ids; seed 0, always) FU 4: four salt particles lay in the bowl's
    corners; the spoon went down at their centroid and touched none."""
    u, scene = _bowl_of("salt", "spoon", "scoop", [obj("salt", container="spoon"), obj("spoon")])
    bowl, salt = scene.objects["bowl"], scene.objects["salt"]
    c = scene.data.xpos[bowl.body].copy()
    ix, _ = bowl.inner
    r = scene.model.geom_size[salt.particle_geoms[0]][0]
    floor = c[2] - bowl.spec.size[2] + 2 * bowl.spec.floor + r
    k = ix - r - 0.002
    _place_particles(scene, salt.particles, [(c[0] + sx * k, c[1] + sy * k, floor) for sx, sy in C_CORNERS])
    drv = Driver(scene)
    check = run_primitive(drv, P.resolve_roles(u, scene))
    assert check.ok, check.why


C_CORNERS = ((1, 1), (-1, 1), (1, -1), (-1, -1))

#: where 14 particles lay in salmon's bowl (h1, seed 0, always) at FU 63, from the bowl's centre (m):
#: the finger's star of 12 spokes moved them 0.1 cm on average
SALMON_BOWL = (
    (0.065, 0.023),
    (-0.001, 0.005),
    (0.025, -0.042),
    (-0.049, -0.071),
    (0.054, -0.051),
    (0.023, -0.064),
    (-0.063, -0.029),
    (0.025, 0.07),
    (0.072, -0.063),
    (-0.024, -0.041),
    (-0.055, -0.05),
    (-0.055, -0.006),
    (-0.028, -0.063),
    (-0.066, 0.014),
)


def test_a_stir_moves_contents_spread_over_the_floor() -> None:
    mats = ["sugar", "salt", "flour", "water"]
    ins = [obj("bowl", ingredients=tuple(mats)), *(obj(x, container="bowl") for x in mats)]
    u = unit(ins, "stir", [obj("bowl", "mixed", ingredients=tuple(mats))])
    scene = build_scene([u], [obj(x, container="bowl") for x in mats], labels=["bowl", *mats])
    bowl = scene.objects["bowl"]
    parts = [b for x in mats for b in scene.objects[x].particles][: len(SALMON_BOWL)]
    assert len(parts) == len(SALMON_BOWL)  # 4 materials of 4 particles: 14 of them where salmon's lay
    c = scene.data.xpos[bowl.body]
    r = scene.model.geom_size[scene.objects["sugar"].particle_geoms[0]][0]
    z = c[2] - bowl.spec.size[2] + 2 * bowl.spec.floor + r
    _place_particles(scene, parts, [(c[0] + x, c[1] + y, z) for x, y in SALMON_BOWL])
    for b in {b for x in mats for b in scene.objects[x].particles} - set(parts):  # the two left over
        _place_particles(scene, [b], [(c[0] + 2 * bowl.spec.size[0], c[1], z)])
    drv = Driver(scene)
    drv.dwell(0.3)
    check = run_primitive(drv, P.resolve_roles(u, scene))
    assert check.ok and check.value >= C.MIX_MOVE, check.why


@pytest.mark.parametrize(
    ("name", "motion", "needle", "matter", "target"),
    [
        # the pour moves chopped onion ``on [plate]`` to ``in [pan]``; the unit's vessel is the cooking
        # pan, which gains it (the mix after it found the cooking pan empty: "holds nothing to mix")
        ("0042-perfect_omelette.txt", "pour", "[pan]", "onion", "cooking pan"),
        # ``vegetable oil (in [muff])`` with ``muffin pan (greased {vegetable oil})``
        ("ACT-0013-rosemary_biscuits.txt", "spray", "[muff]", "vegetable oil", "muffin pan"),
        # ``salt (on [meat])`` with ``beefsteak (salted {garlic,salt})``: "salt has nowhere to go"
        ("0046-cook_beef_steak.txt", "sprinkle", "salted", "salt", "beefsteak"),
    ],
)
def test_destinations_the_data_writes_resolve_to_who_gains_the_matter(
    official_dir: Path, name: str, motion: str, needle: str, matter: str, target: str
) -> None:
    u = unit_of(official_dir / name, motion, needle)
    scene = build_scene([u], list(u.inputs))
    roles = P.resolve_roles(u, scene)
    assert roles.family == "pour"
    assert (matter, target) in [(m[0], m[2]) for m in roles.moves], roles.moves


def test_every_threshold_is_in_the_table_with_its_reason() -> None:
    for name, t in C.THRESHOLDS.items():
        assert getattr(C, name) == t.value, name
        assert len(t.reason) > 40 and t.unit and t.families, name
    for motion, t in C.HEAT_NEED.items():
        assert t.reason and t.unit == "°C", motion
    from executor.motion import appliance, driver, tooling, transfer

    assert driver.GRASP_TOL is C.GRASP_TOL and transfer.POUR_SHARE is C.POUR_SHARE
    assert tooling.MIX_MOVE is C.MIX_MOVE and tooling.CUT_NEED is C.CUT_NEED
    assert appliance.SWITCH_ON_MIN is C.SWITCH_ON_MIN
    assert {m: t.value for m, t in C.HEAT_NEED.items()} == appliance.NEED_C
