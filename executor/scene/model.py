"""The compiled scene: the label → body map (:class:`SceneObject`) and :class:`Scene` itself."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import mujoco
import numpy as np

from executor.events import BodyInfo, GeomInfo
from executor.scene.kinds import CONTAINER, FIXTURE, KindSpec


@dataclass(frozen=True)
class SceneObject:
    """One label's body (or, for a liquid/powder in a vessel, its particles).

    ``body`` is -1 for a material drawn only as particles. ``eq`` is the weld equality that grasps the
    body (None when it cannot be grasped: static appliances and fixtures, particles). ``knob_*`` are set
    for appliances. ``made``: the label is made by a unit of the tree; its bodies are parked out of the
    scene (asleep, colliding with nothing) until that unit succeeds (:func:`executor.scene.appear`).
    ``pieces``: parked bodies that replace the object when it is cut.
    """

    label: str
    spec: KindSpec
    body: int
    body_name: str
    site: int
    eq: int | None
    geoms: tuple[int, ...]
    home: tuple[float, float, float]
    particles: tuple[int, ...] = ()  # particle body ids
    particle_geoms: tuple[int, ...] = ()
    knob_body: int | None = None
    knob_site: int | None = None
    knob_eq: int | None = None
    knob_qpos: int | None = None
    made: bool = False
    pieces: tuple[int, ...] = ()
    piece_geoms: tuple[int, ...] = ()
    piece_parts: tuple[SceneObject, ...] = ()  # each piece as an object of its own (to carry it)
    in_pieces: bool = False  # cut: ``particles`` are now its pieces and ``body`` is parked

    @property
    def kind(self) -> str:
        return self.spec.kind

    @property
    def free(self) -> bool:
        return self.eq is not None

    @property
    def vessel(self) -> bool:
        """Things can be put in or on it (a container or a fixture)."""
        return self.kind in (CONTAINER, FIXTURE)

    @property
    def inner(self) -> tuple[float, float]:
        """Inner half widths of a vessel (the outer ones for anything else, and for a sheet)."""
        hx, hy, _ = self.spec.size
        if self.vessel and not self.spec.flat:
            return (hx - self.spec.wall, hy - self.spec.wall)
        return (hx, hy)

    @property
    def all_bodies(self) -> tuple[int, ...]:
        return ((self.body,) if self.body >= 0 else ()) + self.particles


@dataclass
class Scene:
    """The compiled scene: model, data and the label → body map. ``model_sha256`` digests the model.

    ``collide`` keeps each parked geom's collision bits, restored when it appears; ``present`` lists the
    labels whose bodies are in the scene now (not parked).
    """

    model: mujoco.MjModel
    data: mujoco.MjData
    objects: dict[str, SceneObject]
    bodies: tuple[BodyInfo, ...]
    pose_bodies: np.ndarray  # body ids in the order of ``bodies``
    gripper_body: int
    gripper_mocap: int
    gripper_site: int
    gripper_geom: int
    finger_geom: int  # a colliding geom at the gripper, enabled when the gripper itself is the tool
    unknown_labels: tuple[str, ...]
    model_sha256: str
    staging: dict[str, tuple[float, float]] = field(default_factory=dict)  # free table spot per label
    collide: dict[int, tuple[int, int]] = field(default_factory=dict)
    present: set[str] = field(default_factory=set)
    holders: dict[str, str] = field(default_factory=dict)  # label -> the label it starts in or on
    slots: dict[str, tuple[float, float]] = field(default_factory=dict)  # table slot of unheld labels
    park: dict[int, tuple[float, float, float]] = field(default_factory=dict)  # body -> shelf position

    def obj(self, label: str | None) -> SceneObject | None:
        if label is None:
            return None
        return self.objects.get(label)


def set_collision(model: mujoco.MjModel, geom: int, contype: int, conaffinity: int) -> None:
    """Change a geom's collision bits at run time, and its body's aggregate bits with them (the broad
    phase prunes body pairs on ``body_contype``/``body_conaffinity``, computed once at compile time)."""
    model.geom_contype[geom] = contype
    model.geom_conaffinity[geom] = conaffinity
    b = int(model.geom_bodyid[geom])
    gs = np.flatnonzero(model.geom_bodyid == b)
    model.body_contype[b] = int(np.bitwise_or.reduce(model.geom_contype[gs]))
    model.body_conaffinity[b] = int(np.bitwise_or.reduce(model.geom_conaffinity[gs]))


def wake(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> None:
    """Wake ``body``'s tree if it sleeps, changing nothing else: its zero velocities are written as
    -0.0, which MuJoCo's wake test (a bytewise comparison to 0) takes for a touch. Collision bits
    changed on a sleeping tree otherwise reach the collision pass before any wake signal."""
    va, n = int(model.body_dofadr[body]), int(model.body_dofnum[body])
    if n == 0:
        return  # static: never asleep
    v = data.qvel[va : va + n]
    v[v == 0.0] = -0.0


def model_digest(model: mujoco.MjModel) -> str:
    """sha256 of the compiled model as ``mj_saveModel`` writes it."""
    buf = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    return hashlib.sha256(buf.tobytes()).hexdigest()


GEOM_TYPES = {0: "plane", 2: "sphere", 3: "capsule", 4: "ellipsoid", 5: "cylinder", 6: "box"}  # mjtGeom
PARK_MARGIN = 0.05  # m under the table top's underside: a body centred lower is out of the scene


def scene_geoms(scene: Scene) -> tuple[GeomInfo, ...]:
    """Every geom of the compiled model as plain data for the recorders (which import no MuJoCo):
    type, ``geom_size``, pose in its body's frame (in the world's for a body whose pose is not
    sampled), ``geom_rgba``. Geoms of types the recorders cannot draw (meshes, height fields) are
    left out; the scene builder makes none."""
    m = scene.model
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)  # static bodies' world poses
    sampled = {int(b): info.name for b, info in zip(scene.pose_bodies, scene.bodies, strict=True)}
    out = []
    for g in range(m.ngeom):
        kind = GEOM_TYPES.get(int(m.geom_type[g]))
        if kind is None:
            continue
        b = int(m.geom_bodyid[g])
        pos, quat = m.geom_pos[g].copy(), m.geom_quat[g].copy()  # wxyz, in the body's frame
        if b not in sampled:
            wpos, wquat = np.zeros(3), np.zeros(4)
            mujoco.mju_mulPose(wpos, wquat, d.xpos[b], d.xquat[b], pos, quat)
            pos, quat = wpos, wquat
        out.append(
            GeomInfo(
                body=sampled.get(b, ""),
                name=m.geom(g).name,
                type=kind,
                size=(float(m.geom_size[g][0]), float(m.geom_size[g][1]), float(m.geom_size[g][2])),
                pos=(float(pos[0]), float(pos[1]), float(pos[2])),
                quat_xyzw=(float(quat[1]), float(quat[2]), float(quat[3]), float(quat[0])),
                rgba=tuple(float(v) for v in m.geom_rgba[g]),  # type: ignore[arg-type]
            )
        )
    return tuple(out)


def park_height(scene: Scene) -> float:
    """The height under which a body is not in the scene: below the table top's underside (parked
    on the shelf under the table), :data:`PARK_MARGIN` lower still."""
    m, d = scene.model, mujoco.MjData(scene.model)
    mujoco.mj_kinematics(m, d)
    g = m.geom("table_top").id
    return float(d.geom_xpos[g][2] - m.geom_size[g][2]) - PARK_MARGIN
