"""Unperturbed carries that failed on the course: food wider than the vessel it starts in was laid
across that vessel's walls, wedged between them, and carried the vessel (and the rest wedged in it)
along wherever it went (breakfast muffin: bacon and cheddar in a packet 4.8 cm wide inside; the packet
and the cheddar rode with the bacon to the griddle and back, and the bacon pieces ended up on top of
them, above the board)."""

from __future__ import annotations

import numpy as np
from units import obj, unit

from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.families import cut_labels
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from executor.scene.kinds import classify
from executor.scene.layout import can_hold

# the course's unit: bacon taken out of its packet and put on the griddle
BACON_TO_GRIDDLE = unit(
    [
        obj("packet", "open", ingredients=("bacon",)),
        obj("griddle", "on"),
        obj("bacon", "raw", container="packet"),
    ],
    "pick-and-place",
    [obj("griddle", "on", ingredients=("bacon",)), obj("bacon", "raw", container="griddle")],
)
KITCHEN = [
    obj("bacon", "raw", container="packet"),
    obj("cheddar", "block", container="packet"),
    obj("packet", "open", ingredients=("bacon", "cheddar")),
]


def test_food_wider_than_a_vessel_is_not_put_in_it() -> None:
    packet, bacon = classify("packet"), classify("bacon")
    inside_y = 2 * (packet.size[1] - packet.wall)
    assert 2 * bacon.size[1] > inside_y  # the premise: 5.6 cm of bacon, 4.8 cm of packet inside
    assert not can_hold(packet, bacon)
    assert can_hold(classify("griddle"), bacon)  # it fits a griddle
    assert can_hold(classify("cutting board"), bacon)


def test_carrying_the_bacon_leaves_its_packet_where_it_was() -> None:
    labels = ["packet", "griddle", "bacon", "cheddar"]
    scene = build_scene([BACON_TO_GRIDDLE], KITCHEN, labels=labels, cut_labels=cut_labels([BACON_TO_GRIDDLE]))
    drv = Driver(scene)
    drv.dwell(0.3)
    d = scene.data
    start = {lab: d.xpos[scene.objects[lab].body].copy() for lab in ("packet", "cheddar")}
    roles = P.resolve_roles(BACON_TO_GRIDDLE, scene)
    check = run_primitive(drv, roles)
    assert check.ok, check.why
    griddle = scene.objects["griddle"]
    for lab, p0 in start.items():
        p = d.xpos[scene.objects[lab].body]
        assert float(np.linalg.norm(p - p0)) < 0.02, f"{lab} moved from {p0} to {p}"
        assert not drv.inside(griddle, p, above=0.1), f"{lab} came along onto the griddle"
