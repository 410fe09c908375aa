"""The run loop: execute a task tree in the headless scene and emit the event stream.

Order of events (see ``executor.events``): ``RunStarted``, ``SceneBuilt``, ``TaskTreeReady(0)``; per FU
``FUStarted``, then per attempt the ``PoseBatch`` of that attempt (and ``CameraFrame`` events while it
runs) and ``FUAttempt``, then on success one ``StateTransition`` per changed object, then
``FUFinished``. An FU still failing after ``max_retries`` retries triggers a replan — strict retrieval
from the current world state with every failed FU so far excluded — announced by ``Replanned`` and,
when a plan was found, ``TaskTreeReady(k)``; at most ``max_replans`` times. ``LogMessage`` events say
what is worth knowing (unknown labels, unknown motions, a unit run as symbolic, no GL for the
camera). ``RunFinished`` is last; the sinks are not closed here (the caller owns them).

The run ends ``succeeded`` (the goal is in the world state), ``failed`` (an FU failed and no replan
could make the goal, or the plan ran out without making it) or ``aborted`` (an FU's input was not
present: the FU and the input are named).

A replanned tree may use labels that have no body in the scene (the scene is built once, from the
first tree, so that ``SceneBuilt`` and the pose arrays stay valid for the whole run): their roles are
left empty, which makes the unit symbolic as ``executor.motion.families`` documents, and a warning
names those labels. Objects a unit makes appear in the scene when it succeeds
(:func:`executor.scene.appear`).
"""

from __future__ import annotations

import hashlib
import json
import platform
import time
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from executor.camera import open_camera
from executor.events import (
    CameraFrame,
    Event,
    EventSink,
    FUAttempt,
    FUFinished,
    FUStarted,
    InputFile,
    LogMessage,
    PoseBatch,
    Replanned,
    RunFinished,
    RunStarted,
    SceneBuilt,
    StateTransition,
    TaskTreeReady,
)
from executor.motion.driver import Driver
from executor.motion.families import cut_labels, family_of, resolve_roles
from executor.motion.perturb import Noise, unit_key
from executor.motion.primitives import run_primitive
from executor.scene import Scene, appear, build_scene, scene_labels
from executor.success import SuccessModel
from executor.world import World
from foon.errors import FoonError
from foon.model import FoonObject, FunctionalUnit
from foon.retrieval import SEARCH_METHODS, retrieve
from foon.tasktree import InputDigest, TaskTree
from foon.universal import Foon

STATUSES = ("succeeded", "failed", "aborted", "unreachable")  # unreachable: not run (see executor.run)


@dataclass(frozen=True)
class RunConfig:
    """Settings of a run. ``pose_hz`` and ``camera_hz`` are fixed sampling rates in simulated time
    (rounded to a whole number of physics steps). ``default_rate`` is the success rate of a motion that
    is not in the motion table (0.5: a coin flip, neither trusted nor ruled out)."""

    seed: int = 0
    success: str = "physical"  # "physical" | "sampled" | "always" (executor.success)
    max_retries: int = 2
    max_replans: int = 2
    camera: bool = False
    camera_size: tuple[int, int] = (320, 240)  # width, height
    camera_hz: float = 10.0
    pose_hz: float = 50.0
    timestep: float = 0.002
    default_rate: float = 0.5

    def settings(self) -> dict[str, Any]:
        d = asdict(self)
        d["camera_size"] = list(self.camera_size)
        d["pose_rate_hz"] = self.pose_hz
        return d


@dataclass(frozen=True)
class FUResult:
    index: int
    revision: int  # which plan (0 = first, k = k-th replan)
    plan_index: int
    motion: str
    family: str
    outcome: str
    attempts: int
    why: str
    sim_ns_start: int
    sim_ns_end: int
    steps: int


@dataclass(frozen=True)
class RunResult:
    run_id: str
    status: str
    reason: str
    fus: tuple[FUResult, ...]
    fus_executed: int
    fus_succeeded: int
    attempts: int
    replans: int
    final_state: tuple[FoonObject, ...]
    goal_made: bool
    sim_ns: int
    steps: int
    wall_s: float
    trees: tuple[TaskTree, ...] = field(default=(), repr=False)  # the first plan and every replan's
    directory: Path | None = None  # the run directory, when the run was recorded
    summary: dict[str, Any] = field(default_factory=dict, repr=False)  # the ``summary.json`` document

    @property
    def sim_s(self) -> float:
        return self.sim_ns / 1e9

    @property
    def realtime_factor(self) -> float:
        return self.sim_s / self.wall_s if self.wall_s > 0 else float("inf")


def derive_run_id(tree: TaskTree, inputs: Sequence[InputDigest], config: RunConfig) -> str:
    """Deterministic id: a digest of the inputs, the tree, the seed and the settings."""
    blob = json.dumps(
        {
            "inputs": [d.to_dict() for d in inputs],
            "tree": tree.to_json(),
            "settings": config.settings(),
        },
        sort_keys=True,
    ).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def versions() -> dict[str, str]:

    try:
        foon_v = metadata.version("foon")
    except metadata.PackageNotFoundError:
        foon_v = "unknown"
    return {
        "foon": foon_v,
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }


class _Sampler:
    """Samples body poses every ``every`` steps into buffers; ``flush`` turns them into a PoseBatch."""

    def __init__(self, scene: Scene, every: int) -> None:
        self.ids = scene.pose_bodies
        self.every = every
        self.ns: list[int] = []
        self.steps: list[int] = []
        self.pos: list[np.ndarray] = []
        self.quat: list[np.ndarray] = []

    def __call__(self, drv: Driver) -> None:
        if drv.step % self.every:
            return
        d = drv.d
        self.ns.append(drv.sim_ns)
        self.steps.append(drv.step)
        self.pos.append(d.xpos[self.ids].copy())
        self.quat.append(d.xquat[self.ids][:, [1, 2, 3, 0]].copy())  # wxyz -> xyzw

    def flush(self) -> PoseBatch | None:
        if not self.ns:
            return None
        batch = PoseBatch(
            sim_ns=np.array(self.ns, dtype=np.int64),
            steps=np.array(self.steps, dtype=np.int64),
            positions=np.stack(self.pos),
            quats_xyzw=np.stack(self.quat),
        )
        self.ns, self.steps, self.pos, self.quat = [], [], [], []
        return batch


class _Run:
    def __init__(
        self,
        tree: TaskTree,
        foon: Foon,
        kitchen: Sequence[FoonObject],
        motions: Mapping[str, float],
        utensils: frozenset[str],
        config: RunConfig,
        sinks: Sequence[EventSink],
        inputs: Sequence[InputDigest],
        run_id: str | None,
    ) -> None:
        self.tree = tree
        self.foon = foon
        self.kitchen = tuple(kitchen)
        self.counts: dict[FoonObject, int] = {}  # kitchen objects limited to n uses (set by execute)
        self.motions = motions
        self.utensils = utensils
        self.config = config
        self.sinks = tuple(sinks)
        self.inputs = tuple(inputs)
        self.run_id = run_id or derive_run_id(tree, inputs, config)
        self.success = SuccessModel(config.success, motions, config.default_rate, config.seed)
        self.t0 = time.perf_counter()
        self.seq = 0
        self.records: list[FUResult] = []
        self.attempts = 0
        self.unknown_motions: set[str] = set()
        self.occurrences: dict[int, int] = {}  # unit key -> how many times it has run

    # -- plumbing --------------------------------------------------------------------------------
    def emit(self, ev: Event) -> None:
        for s in self.sinks:
            s.handle(ev)

    def wall(self) -> float:
        return time.perf_counter() - self.t0

    def log(self, level: str, message: str) -> None:
        self.emit(LogMessage(level, message, self.drv.sim_ns, self.drv.step))

    # -- the run ---------------------------------------------------------------------------------
    def run(self) -> RunResult:
        cfg = self.config
        if cfg.max_retries < 0 or cfg.max_replans < 0:
            raise FoonError("max_retries and max_replans must be ≥ 0")
        self.emit(
            RunStarted(
                run_id=self.run_id,
                goal=self.tree.goal.to_dict(),
                method=self.tree.method,
                semantics=self.tree.semantics,
                seed=cfg.seed,
                inputs=tuple(InputFile(d.role, d.path, d.sha256) for d in self.inputs),
                versions=versions(),
                settings=cfg.settings(),
                wall_time_start=time.time(),
            )
        )
        scene = build_scene(
            self.tree.units,
            self.kitchen,
            self.utensils,
            timestep=cfg.timestep,
            cut_labels=cut_labels(self.tree.units),
        )
        self.scene = scene
        initial = tuple(o.to_dict() for o in self.kitchen)  # the World's state at t = 0
        self.emit(SceneBuilt(scene.bodies, cfg.timestep, scene.model_sha256, scene.unknown_labels, initial))
        self.sampler = _Sampler(scene, max(1, round(1.0 / (cfg.pose_hz * cfg.timestep))))
        self.drv = Driver(scene, [self.sampler])
        self.sampler(self.drv)  # step 0: the poses at t = 0 open the first batch (bodies placed at once)
        if scene.unknown_labels:
            self.log("warning", f"unknown labels placed as generic boxes: {', '.join(scene.unknown_labels)}")
        camera = None
        if cfg.camera:
            camera, why = open_camera(scene, *cfg.camera_size)
            if camera is None:
                self.log("warning", why)
            else:
                self.drv.observers.append(self._camera_observer(camera, cfg))
        try:
            return self._execute()
        finally:
            if camera is not None:
                camera.close()

    def _camera_observer(self, camera: Any, cfg: RunConfig) -> Any:
        every = max(1, round(1.0 / (cfg.camera_hz * cfg.timestep)))

        def observe(drv: Driver) -> None:
            if drv.step % every == 0:
                f = camera.render(drv.d)
                self.emit(CameraFrame(drv.sim_ns, drv.step, f.width, f.height, f.jpeg))

        return observe

    def _execute(self) -> RunResult:
        cfg = self.config
        world = World(self.kitchen, self.counts)
        plan = self.tree
        trees = [plan]
        self.emit(TaskTreeReady(0, plan.to_json(), plan.to_foon_text()))
        excluded: list[FunctionalUnit] = []
        replans = 0
        status = reason = ""
        run_index = 0
        while not status:
            restart = False
            for plan_index, unit in enumerate(plan.units):
                miss = world.missing(unit)
                if miss is not None:
                    status = "aborted"
                    reason = (
                        f"FU {run_index} (plan {len(trees) - 1} step {plan_index}, {unit.motion.name}) "
                        f"cannot run: input {miss.describe()} is not present"
                    )
                    self.log("error", reason)
                    break
                ok = self._fu(unit, run_index, len(trees) - 1, plan_index, world)
                run_index += 1
                if ok:
                    continue
                if replans >= cfg.max_replans:
                    status = "failed"
                    reason = (
                        f"FU {run_index - 1} ({unit.motion.name}) failed after "
                        f"{cfg.max_retries + 1} attempts and {replans} replans"
                    )
                    break
                replans += 1
                excluded.append(unit)
                new = self._replan(plan.goal, world, excluded)
                found = new.check.ok and (bool(new.units) or plan.goal in world)
                why = (
                    f"new plan of {len(new.units)} FUs"
                    if found
                    else f"no plan: {new.check.message}"
                    + (f"; missing {', '.join(o.describe() for o in new.missing)}" if new.missing else "")
                )
                self.emit(
                    Replanned(
                        number=replans,
                        failed_index=run_index - 1,
                        failed_motion=unit.motion.name,
                        excluded=tuple(u.describe() for u in excluded),
                        succeeded=found,
                        reason=why,
                        sim_ns=self.drv.sim_ns,
                        new_length=len(new.units) if found else 0,
                    )
                )
                if not found:
                    status = "failed"
                    reason = f"FU {run_index - 1} ({unit.motion.name}) failed; replan {replans} found {why}"
                    break
                plan = new
                trees.append(plan)
                self.emit(TaskTreeReady(len(trees) - 1, plan.to_json(), plan.to_foon_text()))
                absent = [lab for lab in scene_labels(plan.units) if lab not in self.scene.objects]
                if absent:
                    self.log(
                        "warning",
                        f"replanned tree uses labels without a body in the scene: {', '.join(absent)}",
                    )
                restart = True
                break
            if status or restart:
                continue
            made = plan.goal in world
            status = "succeeded" if made else "failed"
            reason = "goal made" if made else f"plan finished without making {plan.goal.describe()}"
        goal_made = self.tree.goal in world
        wall_s = self.wall()
        succ = sum(1 for r in self.records if r.outcome == "succeeded")
        self.emit(
            RunFinished(
                status=status,
                reason=reason,
                fus_executed=len(self.records),
                fus_succeeded=succ,
                attempts=self.attempts,
                replans=replans,
                sim_ns=self.drv.sim_ns,
                steps=self.drv.step,
                final_state=tuple(o.to_dict() for o in world.objects),
                goal_made=goal_made,
                wall_s=wall_s,
            )
        )
        return RunResult(
            run_id=self.run_id,
            status=status,
            reason=reason,
            fus=tuple(self.records),
            fus_executed=len(self.records),
            fus_succeeded=succ,
            attempts=self.attempts,
            replans=replans,
            final_state=world.objects,
            goal_made=goal_made,
            sim_ns=self.drv.sim_ns,
            steps=self.drv.step,
            wall_s=wall_s,
            trees=tuple(trees),
        )

    def _replan(self, goal: FoonObject, world: World, excluded: Sequence[FunctionalUnit]) -> TaskTree:

        return retrieve(
            self.foon,
            goal,
            world.objects,
            method=self.tree.method if self.tree.method in SEARCH_METHODS else "h2",
            semantics="strict",
            motions=self.motions,
            utensils=self.utensils,
            exclude=tuple(excluded),
            inputs=self.inputs,
            counts=world.counts(),  # what was made is counted; the kitchen stays stock
        )

    def _fu(self, unit: FunctionalUnit, index: int, revision: int, plan_index: int, world: World) -> bool:
        cfg, drv = self.config, self.drv
        roles = resolve_roles(unit, self.scene, family_of(unit.motion.name))
        ns0, step0, w0 = drv.sim_ns, drv.step, self.wall()
        self.emit(
            FUStarted(
                index=index,
                plan_index=plan_index,
                motion=unit.motion.name,
                family=roles.family,
                inputs=tuple(o.to_dict() for o in unit.inputs),
                outputs=tuple(o.to_dict() for o in unit.outputs),
                sim_ns=ns0,
                step=step0,
                wall_time=time.time(),
            )
        )
        base = unit.motion.base
        if not self.success.known(base) and base not in self.unknown_motions:
            self.unknown_motions.add(base)
            self.log(
                "warning", f"motion {base!r} is not in the motion table: default rate {cfg.default_rate}"
            )
        if roles.note:
            self.log("info", f"FU {index} ({unit.motion.name}): {roles.note}")
        ok = False
        why = ""
        attempt = 0
        key = unit_key(unit)
        occurrence = self.occurrences.get(key, 0)
        self.occurrences[key] = occurrence + 1
        for attempt in range(cfg.max_retries + 1):
            a_ns, a_step, a_w = drv.sim_ns, drv.step, self.wall()
            noise = self.success.noise(unit.motion.name, roles.family, key, occurrence, attempt)
            drv.noise = noise
            check = run_primitive(drv, roles)
            drv.noise = Noise()
            batch = self.sampler.flush()
            if batch is not None:
                self.emit(batch)
            why_physical = check.why
            if noise.sigma > 0 and not check.ok:
                why_physical += f" ({noise.describe()})"  # the perturbation that led there
            dec = self.success.decide(
                unit.motion.name, key, occurrence, attempt, check.ok, why_physical, check.symbolic
            )
            self.attempts += 1
            why = dec.why
            self.emit(
                FUAttempt(
                    index=index,
                    attempt=attempt,
                    motion=unit.motion.name,
                    rate=dec.rate,
                    draw=dec.draw,
                    sampled_ok=dec.sampled_ok,
                    physical_ok=check.ok,
                    outcome="succeeded" if dec.ok else "failed",
                    why=why,
                    sim_ns_start=a_ns,
                    sim_ns_end=drv.sim_ns,
                    steps=drv.step - a_step,
                    wall_s=self.wall() - a_w,
                    measure=check.measure,
                    value=None if check.symbolic else check.value,
                    threshold=None if check.symbolic else check.threshold,
                    symbolic=check.symbolic,
                    perturbation=(
                        {
                            "aim": list(noise.aim),
                            "grasp": list(noise.grasp),
                            "tilt": noise.tilt,
                            "sigma": noise.sigma,
                        }
                        if cfg.success == "physical" and not check.symbolic
                        else None
                    ),
                )
            )
            if dec.ok:
                ok = True
                break
        if ok:
            for ch in world.apply(unit):
                self.seq += 1
                self.emit(
                    StateTransition(
                        index=index,
                        seq=self.seq,
                        label=ch.label,
                        before=ch.before.to_dict() if ch.before is not None else None,
                        after=ch.after.to_dict() if ch.after is not None else None,
                        sim_ns=drv.sim_ns,
                        step=drv.step,
                    )
                )
            for o in unit.outputs:  # objects the unit makes appear now
                appear(self.scene, o.label, o.container)
        outcome = "succeeded" if ok else "failed"
        self.emit(
            FUFinished(
                index=index,
                motion=unit.motion.name,
                outcome=outcome,
                attempts=attempt + 1,
                why=why,
                sim_ns=drv.sim_ns,
                sim_duration_ns=drv.sim_ns - ns0,
                steps=drv.step - step0,
                wall_s=self.wall() - w0,
            )
        )
        self.records.append(
            FUResult(
                index,
                revision,
                plan_index,
                unit.motion.name,
                roles.family,
                outcome,
                attempt + 1,
                why,
                ns0,
                drv.sim_ns,
                drv.step - step0,
            )
        )
        return ok


def execute(
    tree: TaskTree,
    *,
    foon: Foon,
    kitchen: Sequence[FoonObject],
    motions: Mapping[str, float],
    utensils: frozenset[str] = frozenset(),
    config: RunConfig = RunConfig(),
    sinks: Sequence[EventSink] = (),
    inputs: Sequence[InputDigest] = (),
    run_id: str | None = None,
    counts: Mapping[FoonObject, int] | None = None,
) -> RunResult:
    """Execute ``tree`` headless and emit its events to ``sinks`` (see the module docstring).
    ``counts`` limits kitchen objects to n uses (the rest are stock, never used up)."""
    run = _Run(tree, foon, kitchen, motions, utensils, config, sinks, inputs, run_id)
    run.counts = dict(counts or {})
    return run.run()
