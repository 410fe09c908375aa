"""The label → :class:`SceneObject` map of a compiled scene, and the pieces a cut object becomes."""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence

import mujoco
import numpy as np

from executor.scene import bodies as B
from executor.scene.kinds import APPLIANCE, FIXTURE, INGREDIENT, PARTICLE, KindSpec
from executor.scene.model import SceneObject

PIECES = 3  # a cut object becomes this many pieces


def piece_spec(s: KindSpec) -> KindSpec:
    """One of the :data:`PIECES` pieces a cut object becomes: a third of it along x, a shade darker."""
    hx, hy, hz = s.size
    rgba = (s.rgba[0] * 0.85, s.rgba[1] * 0.85, s.rgba[2] * 0.85, s.rgba[3])
    return KindSpec(INGREDIENT, (hx / PIECES, hy, hz * 0.8), rgba, s.rule + ", piece", s.wall)


def index_objects(
    model: mujoco.MjModel,
    labels: Sequence[str],
    specs: Mapping[str, KindSpec],
    made_labels: Collection[str],
    cut: Collection[str],
    names: Mapping[str, str],
    homes: Mapping[str, tuple[float, float, float]],
) -> dict[str, SceneObject]:
    """The label → :class:`SceneObject` map of the compiled model."""
    objects: dict[str, SceneObject] = {}
    for lab in labels:
        s = specs[lab]
        bname = names[lab]
        made = lab in made_labels
        if s.kind == PARTICLE:
            pids = tuple(model.body(f"{bname}_p{j}").id for j in range(B.PARTICLES))
            pgeoms = tuple(model.geom(f"{bname}_p{j}_g").id for j in range(B.PARTICLES))
            objects[lab] = SceneObject(lab, s, -1, bname, -1, None, (), homes[lab], pids, pgeoms, made=made)
            continue
        bid = model.body(bname).id
        geoms = tuple(int(g) for g in np.flatnonzero(model.geom_bodyid == bid))
        site = model.site(bname + "_site").id
        if s.kind == APPLIANCE:
            jid = model.joint(bname + "_knob_hinge").id
            objects[lab] = SceneObject(
                lab,
                s,
                bid,
                bname,
                site,
                None,
                geoms,
                homes[lab],
                knob_body=model.body(bname + "_knob").id,
                knob_site=model.site(bname + "_knob_site").id,
                knob_eq=model.equality(f"grasp_{bname}_knob").id,
                knob_qpos=int(model.jnt_qposadr[jid]),
            )
            continue
        eq = None if s.kind == FIXTURE else model.equality(f"grasp_{bname}").id
        pieces: tuple[int, ...] = ()
        pgeoms: tuple[int, ...] = ()
        parts: list[SceneObject] = []
        if lab in cut:
            ps = piece_spec(s)
            for j in range(PIECES):
                pn = f"{bname}_piece{j}"
                pb = model.body(pn).id
                parts.append(
                    SceneObject(
                        lab,
                        ps,
                        pb,
                        pn,
                        model.site(pn + "_site").id,
                        model.equality(f"grasp_{pn}").id,
                        (model.geom(pn + "_g").id,),
                        homes[lab],
                        made=True,
                    )
                )
            pieces = tuple(p.body for p in parts)
            pgeoms = tuple(p.geoms[0] for p in parts)
        objects[lab] = SceneObject(
            lab,
            s,
            bid,
            bname,
            site,
            eq,
            geoms,
            homes[lab],
            made=made,
            pieces=pieces,
            piece_geoms=pgeoms,
            piece_parts=tuple(parts),
        )
    return objects
