"""Unperturbed pours into a small vessel: a wide vessel tipped over its straight lip poured a stream as
wide as its contents lay across it (a pot into a measuring cup: 1/4 landed; cilantro-lime rice FU 3),
so it is tipped over a corner; and matter that rests on what else lies in the target (solids that came
along with the pour heap above a shallow strainer's rim) has landed (chocolate chip muffin FU 10)."""

from __future__ import annotations

import pytest
from units import obj

from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.families import cut_labels
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from foon.model import FunctionalUnit, Motion


def pour_unit(matter: str, src: str, dst: str, held: tuple[str, ...] = ()) -> FunctionalUnit:
    ins = (obj(dst, ingredients=held), obj(matter, container=src))
    return FunctionalUnit(ins, Motion("pour"), (obj(dst, ingredients=(matter, *held)),))


def pour(matter: str, src: str, dst: str, held: tuple[str, ...] = ()):
    u = pour_unit(matter, src, dst, held)
    kitchen = [obj(matter, container=src)] + [obj(x, container=dst) for x in held]
    scene = build_scene([u], kitchen, labels=[dst, matter, src, *held], cut_labels=cut_labels([u]))
    drv = Driver(scene)
    return run_primitive(drv, P.resolve_roles(u, scene)), drv, scene


@pytest.mark.parametrize("src", ["pot", "mixing bowl", "bowl"])
def test_a_wide_vessel_pours_into_a_measuring_cup(src: str) -> None:
    # before: pot 1/4, mixing bowl 0/4, bowl 2/4 (the particles left the straight lip where they lay)
    check, _, _ = pour("water", src, "measuring cup")
    assert check.ok and check.value >= 0.75, check.why


def test_a_bottle_still_pours_over_its_lip() -> None:
    """A vessel whose contents already fit the target's mouth is not turned to a corner."""
    for dst in ("shot glass", "bowl"):
        check, _, _ = pour("water", "bottle", dst)
        assert check.ok and check.value == 1.0, check.why


def test_matter_resting_on_the_targets_contents_has_landed() -> None:
    held = ("apple", "orange", "banana", "potato", "bread")  # pieces that fill a shallow strainer
    check, drv, scene = pour("flour", "jar", "strainer", held)
    assert check.ok, check.why  # before: 0/4 landed, the 3 on the pieces counted as spilled
    strainer = scene.objects["strainer"]
    over_rim = [
        b
        for b in scene.objects["flour"].particles
        if drv.local(strainer, drv.d.xpos[b])[2] > strainer.spec.size[2] + 0.01
        and drv.inside(strainer, drv.d.xpos[b], above=0.1)
    ]
    assert over_rim  # the case this is about: particles resting on the pieces, above the rim
