"""The typed event stream of a run: the only thing recorders see.

The executor emits these events, in order, to every :class:`EventSink` it is given. Sinks (Rerun,
MCAP, an in-memory list, …) know nothing about the executor, and the executor knows nothing about
file formats: adding a sink touches no executor code.

Conventions
-----------
* ``sim_ns`` is simulation time in integer nanoseconds, ``step`` the physics step counter; both
  are deterministic.
* Every field whose name starts with ``wall`` is wall-clock and is the only thing allowed to
  differ between two runs with the same inputs and seed (see :func:`deterministic_dict`).
* Objects are carried as the kitchen/goal JSON shape (``FoonObject.to_dict()``), so the events
  are plain data and :meth:`Event.to_dict` is JSON-ready (pose arrays excepted, see
  :class:`PoseBatch`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol

import numpy as np

ObjDict = dict[str, Any]  # {"label", "states", "ingredients", "container"}
#: fields written only when they say something (empty: left out; the schemas do not require them)
OPTIONAL = frozenset({"defect"})


@dataclass(frozen=True)
class Event:
    kind: ClassVar[str] = "event"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict with a ``type`` field (tuples become lists)."""
        d: dict[str, Any] = {"type": self.kind}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.name in OPTIONAL and not v:
                continue
            d[f.name] = _plain(v)
        return d


_SCALARS = frozenset({str, int, float, bool, type(None)})
_FIELDS: dict[type, tuple[str, ...]] = {}  # dataclass -> its field names (dataclasses.fields is slow)


def _plain(v: Any) -> Any:
    """``v`` as plain JSON-ready data: arrays and tuples as lists, dataclasses as dicts. The exact
    built-in types are looked up first (most values); anything else goes through the checks in
    order, so a subclass is handled as before."""
    t = type(v)
    if t in _SCALARS:
        return v
    if t is list or t is tuple:
        return [_plain(x) for x in v]
    if t is dict:
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, (tuple, list)):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        names = _FIELDS.get(t)
        if names is None:
            names = _FIELDS[t] = tuple(f.name for f in dataclasses.fields(v))
        return {name: _plain(getattr(v, name)) for name in names}
    return v


def deterministic_dict(ev: Event) -> dict[str, Any]:
    """``ev.to_dict()`` without wall-clock fields: equal for two runs with the same seed."""
    return _strip_wall(ev.to_dict())


def _strip_wall(v: Any) -> Any:
    t = type(v)
    if t in _SCALARS:
        return v
    if isinstance(v, dict):
        return {k: _strip_wall(x) for k, x in v.items() if not k.startswith("wall")}
    if isinstance(v, list):
        return [_strip_wall(x) for x in v]
    return v


@dataclass(frozen=True)
class InputFile:
    role: str  # "foon" | "kitchen" | "motions" | "utensils" | "goals"
    path: str
    sha256: str


@dataclass(frozen=True)
class RunStarted(Event):
    kind: ClassVar[str] = "run_started"
    run_id: str
    goal: ObjDict
    method: str
    semantics: str
    seed: int
    inputs: tuple[InputFile, ...]
    versions: dict[str, str]  # {"foon", "mujoco", "numpy", "python"}
    settings: dict[str, Any]  # success mode, max_retries, max_replans, timestep, pose_rate_hz, camera…
    wall_time_start: float = 0.0  # unix seconds


@dataclass(frozen=True)
class BodyInfo:
    name: str  # MuJoCo body name, unique, e.g. "obj03_bowl"
    label: str  # FOON label it stands for ("" for table/gripper)
    # kind: container | utensil | appliance | ingredient | particle | table | gripper | generic
    kind: str
    shape: str  # "box" | "cylinder" | "sphere"
    size: tuple[float, ...]  # half extents (box), (radius, half height) (cylinder), (radius,) (sphere)
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True)
class GeomInfo:
    """One geom of the compiled model, as MuJoCo simulates it (``model.geom_*``, no materials)."""

    body: str  # the BodyInfo name whose pose moves it; "" for a static geom (pose in the world frame)
    name: str  # MuJoCo geom name ("" when unnamed)
    type: str  # "plane" | "sphere" | "capsule" | "ellipsoid" | "cylinder" | "box"
    size: tuple[float, float, float]  # model.geom_size: MuJoCo's half sizes / radii for ``type``
    pos: tuple[float, float, float]  # in the body's frame (the world's when ``body`` is "")
    quat_xyzw: tuple[float, float, float, float]
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True)
class SceneBuilt(Event):
    """The scene as drawn: one entry per body whose pose is sampled in :class:`PoseBatch`."""

    kind: ClassVar[str] = "scene_built"
    bodies: tuple[BodyInfo, ...]
    timestep: float
    model_sha256: str  # digest of the compiled model (``mj_saveModel`` bytes): same tree → same digest
    unknown_labels: tuple[str, ...] = ()  # labels placed as generic boxes
    initial_state: tuple[ObjDict, ...] = ()  # the world state at t = 0: the kitchen's objects
    geoms: tuple[GeomInfo, ...] = ()  # every geom of the compiled model (older recordings: none)
    park_z: float = -1e3  # m: a body centred below this height is not in the scene (parked under the table)


@dataclass(frozen=True)
class TaskTreeReady(Event):
    """The plan about to run (the first one, or a replan's)."""

    kind: ClassVar[str] = "task_tree"
    revision: int  # 0 for the first plan, k for the k-th replan
    tree: dict[str, Any]  # the task tree JSON (foon.tasktree JSON form)
    foon_text: str  # the same tree as FOON text


@dataclass(frozen=True)
class FUStarted(Event):
    kind: ClassVar[str] = "fu_started"
    index: int  # position in the run (0, 1, …) — counts every FU executed, across replans
    plan_index: int  # position in the current task tree
    motion: str
    family: str  # primitive family: carry | pour | cut | mix | switch | generic
    inputs: tuple[ObjDict, ...]
    outputs: tuple[ObjDict, ...]
    sim_ns: int
    step: int
    wall_time: float = 0.0
    # the object instance (``bowl``, ``bowl #2``: foon.binding) each input / output is, in their order
    input_instances: tuple[str, ...] = ()
    output_instances: tuple[str, ...] = ()


@dataclass(frozen=True)
class FUAttempt(Event):
    kind: ClassVar[str] = "fu_attempt"
    index: int
    attempt: int  # 0-based
    motion: str
    rate: float  # success rate used for the draw
    draw: float | None  # the uniform draw in [0,1) (None with --success always)
    sampled_ok: bool
    physical_ok: bool
    outcome: str  # "succeeded" | "failed"
    why: str  # human-readable reason, e.g. "draw 0.93 >= rate 0.80" or "41% of the particles spilled"
    sim_ns_start: int
    sim_ns_end: int
    steps: int
    wall_s: float = 0.0
    # the physical measure of the primitive's check (e.g. "landed share" 0.59 against 0.5)
    measure: str = ""
    value: float | None = None
    threshold: float | None = None
    symbolic: bool = False  # the unit has no physical effect the simulation models: nothing ran
    # the seeded physical perturbation of the attempt (physical mode): aim and grasp errors (m, x y),
    # pour tilt error (rad), appliance power error (relative: heat delivered is 1 + power times
    # nominal), and the motion's calibrated scale sigma (m)
    perturbation: dict[str, Any] | None = None
    defect: str = ""  # the plan defect that failed it (executor.defects), "" for none


@dataclass(frozen=True)
class FUFinished(Event):
    kind: ClassVar[str] = "fu_finished"
    index: int
    motion: str
    outcome: str  # "succeeded" | "failed"
    attempts: int
    why: str
    sim_ns: int  # sim time when it finished
    sim_duration_ns: int
    steps: int
    wall_s: float = 0.0
    defect: str = ""  # the plan defect that failed it (executor.defects), "" for none


@dataclass(frozen=True)
class StateTransition(Event):
    """One object of the symbolic world state changes. ``before`` None: appears; ``after`` None: consumed."""

    kind: ClassVar[str] = "state_transition"
    index: int  # FU index that caused it
    seq: int  # running counter over the run (for ordering checks)
    label: str
    before: ObjDict | None
    after: ObjDict | None
    sim_ns: int
    step: int
    instance: str = ""  # the object instance that changes (``bowl #2``: foon.binding)


@dataclass(frozen=True)
class Replanned(Event):
    kind: ClassVar[str] = "replan"
    number: int  # 1, 2, …
    failed_index: int
    failed_motion: str
    excluded: tuple[str, ...]  # descriptions of the FUs excluded from retrieval
    succeeded: bool
    reason: str
    sim_ns: int
    new_length: int = 0  # FUs in the new plan


@dataclass(frozen=True, eq=False)
class PoseBatch(Event):
    """Body poses sampled at a fixed rate, batched (one batch per FU attempt, say).

    ``positions`` has shape (T, N, 3), ``quats_xyzw`` (T, N, 4) in the order of ``SceneBuilt.bodies``;
    ``sim_ns`` and ``steps`` have shape (T,). Recorders should log these with ``send_columns``.
    """

    kind: ClassVar[str] = "pose_batch"
    sim_ns: np.ndarray
    steps: np.ndarray
    positions: np.ndarray
    quats_xyzw: np.ndarray


@dataclass(frozen=True, eq=False)
class CameraFrame(Event):
    kind: ClassVar[str] = "camera_frame"
    sim_ns: int
    step: int
    width: int
    height: int
    jpeg: bytes = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        return {
            "type": self.kind,
            "sim_ns": self.sim_ns,
            "step": self.step,
            "width": self.width,
            "height": self.height,
            "jpeg_bytes": len(self.jpeg),
        }


@dataclass(frozen=True)
class LogMessage(Event):
    kind: ClassVar[str] = "log"
    level: str  # "debug" | "info" | "warning" | "error"
    message: str
    sim_ns: int
    step: int


@dataclass(frozen=True)
class RunFinished(Event):
    kind: ClassVar[str] = "run_finished"
    status: str  # "succeeded" | "failed" | "aborted"
    reason: str
    fus_executed: int
    fus_succeeded: int
    attempts: int
    replans: int
    sim_ns: int
    steps: int
    final_state: tuple[ObjDict, ...]
    goal_made: bool
    wall_s: float = 0.0
    defect: str = ""  # failed: the plan defect of the FU that ended it (executor.defects), "" for none


class EventSink(Protocol):
    """What a recorder implements. ``close`` is called once, after :class:`RunFinished` or on error."""

    def handle(self, event: Event) -> None: ...

    def close(self) -> None: ...


class ListSink:
    """Keeps every event in memory (tests, replay comparisons)."""

    def __init__(self) -> None:
        self.events: list[Event] = []

    def handle(self, event: Event) -> None:
        self.events.append(event)

    def close(self) -> None:
        pass


EVENT_TYPES: dict[str, type[Event]] = {
    c.kind: c
    for c in (
        RunStarted,
        SceneBuilt,
        TaskTreeReady,
        FUStarted,
        FUAttempt,
        FUFinished,
        StateTransition,
        Replanned,
        PoseBatch,
        CameraFrame,
        LogMessage,
        RunFinished,
    )
}
