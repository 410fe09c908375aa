"""A scene for every unit of both data sets (compile only), and roles for every motion of both.

The course FOON and the 111 official subgraphs: every unit gets a scene (nested containers, sheets,
appliances holding containers, unknown labels), every motion is in the one family table, and the roles
resolved on each unit's own scene obey the rules of ``executor.motion.families``."""

from __future__ import annotations

from pathlib import Path

import pytest

from executor.motion.families import (
    CARRY,
    FAMILIES,
    MIX,
    MOTIONS,
    POUR,
    SYMBOLIC,
    cut_labels,
    family_of,
    resolve_roles,
)
from executor.scene import build_scene
from executor.scene.kinds import APPLIANCE, CONTAINER, FIXTURE, INGREDIENT, UTENSIL, classify
from foon.companions import load_kitchen, load_utensils
from foon.loading import load_foon, parse_all
from foon.model import motion_base


@pytest.fixture(scope="module")
def data(course_dir: Path, official_dir: Path):
    kitchen = load_kitchen(course_dir / "kitchen.json")
    utensils = load_utensils(course_dir / "utensils.txt")
    course = tuple(load_foon([course_dir / "FOON.txt"]).units)
    official = tuple(u for p in sorted(official_dir.glob("*.txt")) for u in parse_all([p])[0].units)
    assert len(course) == 2376 and len(official) > 2000
    return kitchen, utensils, course, official


@pytest.mark.dataset
@pytest.mark.slow
def test_every_unit_of_both_data_sets_gets_a_scene_and_roles(data) -> None:
    kitchen, utensils, course, official = data
    failures: list[str] = []
    bad_roles: list[str] = []
    for u in course + official:
        try:
            scene = build_scene([u], kitchen, utensils, cut_labels=cut_labels([u]))
        except Exception as e:
            failures.append(f"{u.describe()}: {type(e).__name__}: {e}")
            continue
        roles = resolve_roles(u, scene)
        objs = scene.objects
        if roles.family != SYMBOLIC:
            assert roles.family in FAMILIES
        for subj, _src, dst in roles.moves:
            if dst is not None and objs[dst].kind == APPLIANCE and motion_base(u.motion.name) == "detach":
                bad_roles.append(f"detach moves {subj} into {dst}: {u.describe()}")
            if subj == dst:
                bad_roles.append(f"{subj} moved into itself: {u.describe()}")
        if roles.family == MIX:
            # never a mix (scrape, stir…) of an empty vessel: the vessel gains ingredients or holds some
            vessel = roles.target
            holds = any(h == vessel for h in scene.holders.values()) or any(
                o.label == vessel and o.ingredients for o in u.inputs
            )
            gains = any(m[2] == vessel for m in roles.pre) or any(
                o.label == vessel and o.ingredients for o in u.outputs
            )
            if not (holds or gains):
                bad_roles.append(f"mix of an empty {vessel}: {u.describe()}")
        if roles.family in (CARRY, POUR) and not roles.moves:
            bad_roles.append(f"{roles.family} with nothing to move: {u.describe()}")
    assert not failures, f"{len(failures)} scene failures, e.g. {failures[:3]}"
    assert not bad_roles, f"{len(bad_roles)} bad roles, e.g. {bad_roles[:5]}"


@pytest.mark.dataset
def test_every_motion_of_both_data_sets_is_in_the_table(data, course_dir: Path) -> None:
    _, _, course, official = data
    names = {motion_base(u.motion.name) for u in course + official}
    names |= {
        line.split("\t")[0].strip().lower()
        for line in (course_dir / "motion.txt").read_text().splitlines()
        if line.strip()
    }
    missing = sorted(n for n in names if n not in MOTIONS)
    assert not missing, missing
    assert {family_of(n) for n in names} == set(FAMILIES)


def test_kinds_fixes() -> None:
    for lab in ("bell pepper", "chili pepper", "green pepper"):
        assert classify(lab).kind == INGREDIENT, lab
    assert classify("table", ["table"]).kind == FIXTURE
    assert classify("tea bag").kind == INGREDIENT
    assert classify("pan cover").kind == UTENSIL
    for lab in ("teaspoon", "tong", "chopstick", "pestle"):
        assert classify(lab).kind == UTENSIL, lab
    for lab in ("sink", "scale"):
        assert classify(lab).kind == FIXTURE, lab
    assert classify("blender").kind == APPLIANCE
    assert classify("blender jar").kind == CONTAINER
    assert classify("aluminium foil").flat and classify("parchment paper").flat


def test_scene_with_fixtures_pieces_and_parked_bodies_matches_its_schema() -> None:
    import json

    import jsonschema

    from executor.events import SceneBuilt
    from foon.model import FoonObject, FunctionalUnit, Motion

    o = FoonObject.make
    cut = FunctionalUnit((o("tomato", ["whole"]), o("knife")), Motion("dice"), (o("tomato", ["diced"]),))
    make = FunctionalUnit(
        (o("tomato", ["diced"]), o("bowl"), o("sink")), Motion("mix"), (o("salsa", [], (), "bowl"),)
    )
    use = FunctionalUnit((o("salsa", [], (), "bowl"), o("plate")), Motion("pour"), (o("plate"),))
    scene = build_scene([cut, make, use], [], cut_labels=["tomato"])
    assert scene.objects["salsa"].made and scene.objects["sink"].kind == FIXTURE
    ev = SceneBuilt(scene.bodies, 0.002, scene.model_sha256, scene.unknown_labels)
    root = Path(__file__).resolve().parents[1] / "schemas" / "foon.Scene.schema.json"
    jsonschema.validate(ev.to_dict(), json.loads(root.read_text(encoding="utf-8")))
