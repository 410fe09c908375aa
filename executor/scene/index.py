"""The label → :class:`SceneObject` map of a compiled scene, and the pieces a cut object becomes."""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass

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


@dataclass(frozen=True)
class _Body:
    """What indexing one label needs: the model, the label, its kind, body name and home, and whether a
    unit makes it and whether it is cut."""

    model: mujoco.MjModel
    label: str
    spec: KindSpec
    name: str
    home: tuple[float, float, float]
    made: bool
    cut: bool


def index_objects(
    model: mujoco.MjModel,
    labels: Sequence[str],
    specs: Mapping[str, KindSpec],
    made_labels: Collection[str],
    cut: Collection[str],
    names: Mapping[str, str],
    homes: Mapping[str, tuple[float, float, float]],
) -> dict[str, SceneObject]:
    """The label → :class:`SceneObject` map of the compiled model (one indexer per kind:
    :data:`_INDEXERS`, the solid one for any other kind)."""
    objects: dict[str, SceneObject] = {}
    for lab in labels:
        s = specs[lab]
        body = _Body(model, lab, s, names[lab], homes[lab], lab in made_labels, lab in cut)
        objects[lab] = _INDEXERS.get(s.kind, _solid)(body)
    return objects


def _particles(b: _Body) -> SceneObject:
    """A liquid or powder: its :data:`~executor.scene.bodies.PARTICLES` spheres, no body of its own."""
    model, bname = b.model, b.name
    pids = tuple(model.body(f"{bname}_p{j}").id for j in range(B.PARTICLES))
    pgeoms = tuple(model.geom(f"{bname}_p{j}_g").id for j in range(B.PARTICLES))
    return SceneObject(b.label, b.spec, -1, bname, -1, None, (), b.home, pids, pgeoms, made=b.made)


def _geoms(model: mujoco.MjModel, bid: int) -> tuple[int, ...]:
    return tuple(int(g) for g in np.flatnonzero(model.geom_bodyid == bid))


def _appliance(b: _Body) -> SceneObject:
    """An appliance: its body and its knob (body, site, grasp weld, hinge position)."""
    model, bname = b.model, b.name
    bid = model.body(bname).id
    jid = model.joint(bname + "_knob_hinge").id
    return SceneObject(
        b.label,
        b.spec,
        bid,
        bname,
        model.site(bname + "_site").id,
        None,
        _geoms(model, bid),
        b.home,
        knob_body=model.body(bname + "_knob").id,
        knob_site=model.site(bname + "_knob_site").id,
        knob_eq=model.equality(f"grasp_{bname}_knob").id,
        knob_qpos=int(model.jnt_qposadr[jid]),
    )


def _solid(b: _Body) -> SceneObject:
    """Any other body: graspable through its weld unless a fixture, with its pieces when it is cut."""
    model, bname = b.model, b.name
    bid = model.body(bname).id
    eq = None if b.spec.kind == FIXTURE else model.equality(f"grasp_{bname}").id
    parts = _pieces(b) if b.cut else ()
    return SceneObject(
        b.label,
        b.spec,
        bid,
        bname,
        model.site(bname + "_site").id,
        eq,
        _geoms(model, bid),
        b.home,
        made=b.made,
        pieces=tuple(p.body for p in parts),
        piece_geoms=tuple(p.geoms[0] for p in parts),
        piece_parts=parts,
    )


def _pieces(b: _Body) -> tuple[SceneObject, ...]:
    """The :data:`PIECES` bodies a cut object becomes (made: parked until the cut)."""
    model, ps = b.model, piece_spec(b.spec)
    parts = []
    for j in range(PIECES):
        pn = f"{b.name}_piece{j}"
        parts.append(
            SceneObject(
                b.label,
                ps,
                model.body(pn).id,
                pn,
                model.site(pn + "_site").id,
                model.equality(f"grasp_{pn}").id,
                (model.geom(pn + "_g").id,),
                b.home,
                made=True,
            )
        )
    return tuple(parts)


_INDEXERS: dict[str, Callable[[_Body], SceneObject]] = {PARTICLE: _particles, APPLIANCE: _appliance}
