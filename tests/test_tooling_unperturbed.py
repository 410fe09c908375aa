"""Cut and mix succeed unperturbed where the physics allows it: each test sets up the situation an
unperturbed course run met (pieces lying on their side, a thick tool in a bowl) on a minimal scene and
runs the primitive."""

from __future__ import annotations

import math

import mujoco
import numpy as np
from units import obj, unit

from executor.motion import families as P
from executor.motion.driver import Driver
from executor.motion.primitives import run_primitive
from executor.scene import build_scene
from foon.model import FoonObject


def _lay_on_side(scene, body: int, xy: tuple[float, float], floor: float) -> None:
    """Put a piece down turned a quarter about y (its local x axis vertical), as a thin slab-shaped
    piece comes to rest after a carry."""
    m, d = scene.model, scene.data
    j = int(m.body_jntadr[body])
    qa, va = int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j])
    g = int(np.flatnonzero(m.geom_bodyid == body)[0])
    hx = float(m.geom_size[g][0])
    d.qpos[qa : qa + 3] = (xy[0], xy[1], floor + hx + 0.001)
    d.qpos[qa + 3 : qa + 7] = (math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0)
    d.qvel[va : va + 6] = 0.0


def test_cutting_again_reaches_pieces_lying_on_their_side() -> None:
    """shrimp mango salad (h2, seed 0, always) FU 19: the knife stopped 4 mm above cilantro pieces that
    lay on their side, because their top was taken as centre + the half length along their own z."""
    chop = unit([obj("tomato", "whole"), obj("knife")], "chop", [obj("tomato", "chopped"), obj("knife")])
    scene = build_scene([chop], [], labels=["tomato", "knife"], cut_labels=["tomato"])
    drv = Driver(scene)
    roles = P.resolve_roles(chop, scene)
    assert run_primitive(drv, roles).ok
    tomato = scene.objects["tomato"]
    assert tomato.in_pieces
    x0, y0 = scene.staging.get("tomato", (0.0, 0.0))
    for j, b in enumerate(tomato.particles):
        _lay_on_side(scene, b, (x0 + (j - 1) * 0.07, y0), 0.0)
    mujoco.mj_forward(scene.model, scene.data)
    drv.dwell(0.5)  # at rest on the table
    for b, g in zip(tomato.particles, tomato.particle_geoms, strict=True):
        z = scene.data.xmat[b].reshape(3, 3)[2]
        assert abs(z[0]) > 0.99, "the piece lies on its side"
        assert scene.data.xpos[b][2] < scene.model.geom_size[g][2], "its centre is lower than its half length"
    check = run_primitive(drv, roles)
    assert check.ok, check.why


def _stir_scene(tool: str | None):
    ins = [FoonObject.make("bowl", (), ("sugar",), None), obj("sugar", container="bowl")]
    if tool is not None:
        ins.append(obj(tool))
    u = unit(ins, "stir", [FoonObject.make("bowl", ("mixed",), ("sugar",), None), *ins[2:]])
    labels = ["bowl", "sugar", *([tool] if tool else [])]
    scene = build_scene([u], [obj("sugar", container="bowl")], labels=labels)
    return u, scene


def test_a_thick_stirring_tool_keeps_off_the_walls() -> None:
    """macaroni and cheese (h2, seed 0, always) FU 12: the whisk (3 cm across) was stirred out to 0.85 of
    the bowl's inner half width, its side 3 mm into the walls: it rammed them, pushed the bowl and
    swept particles over the rim (with a packet it dragged out, 54% of the contents ended outside)."""
    u, scene = _stir_scene("whisk")
    bowl, whisk = scene.objects["bowl"], scene.objects["whisk"]
    walls = {int(g) for g in bowl.geoms}  # floor and walls
    rammed = [0]

    def watch(drv: Driver) -> None:
        d = drv.d
        for i in range(d.ncon):
            g1, g2 = int(d.contact[i].geom1), int(d.contact[i].geom2)
            if (g1 in whisk.geoms and g2 in walls) or (g2 in whisk.geoms and g1 in walls):
                rammed[0] += 1
                return

    drv = Driver(scene, observers=[watch])
    check = run_primitive(drv, P.resolve_roles(u, scene))
    assert check.ok, check.why
    assert rammed[0] == 0, f"the whisk touched the bowl in {rammed[0]} steps"
