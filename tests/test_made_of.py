"""A body made of what its vessel holds takes its place (official 0043 protein shake, issue 19)."""

from __future__ import annotations

from pathlib import Path

import pytest
from units import obj, unit

import executor
import foon
from executor.motion.driver import Driver
from executor.motion.transfer import wedged
from executor.scene import build_scene
from executor.scene.appear import appear

ALWAYS = executor.RunConfig(seed=0, success="always", max_retries=0, max_replans=0)
MADE_OF = ("strawberry", "flaxseed", "sweetener", "milk")


def test_a_body_made_of_its_vessels_contents_takes_their_place() -> None:
    """Official 0043 FU 12 blends the strawberry, flaxseed, sweetener, milk… of a blender cup into a
    protein shake. The shake appeared among them, 6 cm wide in the 8.8 cm cup, wedged into its walls,
    and the pour that lifted it out (FU 27) lifted the cup and all with it ("protein shake landed
    7.0 cm outside cup #3"). Where it finds no free spot, what it is made of leaves the scene."""
    cup = obj("blender cup", ingredients=MADE_OF)
    kitchen = [cup, *(obj(lab, container="blender cup") for lab in MADE_OF)]
    shake = obj("protein shake", ingredients=MADE_OF, container="blender cup")
    full = obj("blender cup", ingredients=("protein shake",))
    blend = unit(kitchen, "blend", [full, shake])
    out = [
        obj("cup", ingredients=("protein shake",)),
        obj("protein shake", ingredients=MADE_OF, container="cup"),
    ]
    pour = unit([full, shake, obj("cup", "empty")], "pour", out)
    scene = build_scene([blend, pour], [*kitchen, obj("cup", "empty")])
    drv = Driver(scene)
    drv.dwell(0.5)
    assert appear(scene, "protein shake", "blender cup", MADE_OF)
    assert not wedged(drv, scene.objects["protein shake"])
    assert not {"strawberry", "flaxseed", "sweetener", "milk"} & scene.present
    drv.dwell(0.5)
    assert drv.inside(scene.objects["blender cup"], drv.d.xpos[scene.objects["protein shake"].body], 0.0)


@pytest.mark.slow
def test_official_protein_shake_succeeds(official_dir: Path) -> None:
    p = foon.load_problem(official_dir / "0043-protein_shake.txt")
    r = executor.run(foon.retrieve(p, "h1"), p, config=ALWAYS)
    assert r.status == "succeeded", r.reason
