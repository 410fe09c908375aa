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

import time
from collections.abc import Mapping, Sequence
from typing import Any

from executor.camera import open_camera
from executor.defects import Defect, plan_defect, reconcile
from executor.events import (
    CameraFrame,
    Event,
    EventSink,
    FUAttempt,
    FUFinished,
    FUStarted,
    InputFile,
    LogMessage,
    Replanned,
    RunFinished,
    RunStarted,
    SceneBuilt,
    StateTransition,
    TaskTreeReady,
)
from executor.motion.driver import Driver
from executor.motion.families import Roles, cut_labels, family_of, resolve_roles
from executor.motion.perturb import Noise, unit_key
from executor.motion.primitives import run_primitive
from executor.result import FUResult, RunConfig, RunResult, derive_run_id, versions
from executor.sampling import PoseSampler
from executor.scene import appear, build_scene, scene_labels
from executor.scene.aliases import InstanceMap, scene_plan, single_labels, vessel_labels
from executor.scene.model import park_height, scene_geoms
from executor.success import SuccessModel
from executor.world import World
from foon.binding import StepBinding
from foon.errors import FoonError
from foon.model import FoonObject, FunctionalUnit
from foon.retrieval import SEARCH_METHODS, retrieve
from foon.tasktree import InputDigest, TaskTree
from foon.universal import Foon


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
        self.done: list[FunctionalUnit] = []  # the units that succeeded, in order
        self.defect_why = ""  # the last plan defect found (executor.defects)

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
        # one body per object instance: the scene is built from the plan written on its instances
        binding = scene_plan(self.tree.units, self.kitchen, self.utensils)
        scene_units = [s.unit for s in binding.steps]
        scene = build_scene(
            scene_units,
            binding.kitchen,
            self.utensils,
            timestep=cfg.timestep,
            cut_labels=cut_labels(scene_units),
            kinds_of=binding.label_of(),
        )
        self.scene = scene
        single = single_labels(self.tree.units, self.kitchen, self.utensils)
        vessels = vessel_labels(self.tree.units, self.kitchen, self.utensils)
        # which instance each object is
        self.instances = InstanceMap(self.kitchen, self.utensils, single, vessels)
        initial = tuple(o.to_dict() for o in self.kitchen)  # the World's state at t = 0
        geoms, park_z = scene_geoms(scene), park_height(scene)  # the geometry simulated is the one drawn
        self.emit(
            SceneBuilt(
                scene.bodies, cfg.timestep, scene.model_sha256, scene.unknown_labels, initial, geoms, park_z
            )
        )
        self.sampler = PoseSampler(scene, max(1, round(1.0 / (cfg.pose_hz * cfg.timestep))))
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

        observe.every = every  # type: ignore[attr-defined]  # the driver calls it only at its steps
        return observe

    def _execute(self) -> RunResult:
        """Run the plan, replanning after a failed FU, until a status is reached; then finish."""
        world = World(self.kitchen, self.counts)
        loop = _Loop([self.tree])
        self.emit(TaskTreeReady(0, self.tree.to_json(), self.tree.to_foon_text()))
        status = reason = ""
        while not status:
            status, reason = self._run_plan(loop, world)
        return self._finish(status, reason, loop, world)

    def _run_plan(self, loop: _Loop, world: World) -> tuple[str, str]:
        """Run the current plan's FUs in order: (status, reason) when the run ends, ("", "") when a
        replan replaced the plan (the loop runs the new one)."""
        plan = loop.plan
        for plan_index, unit in enumerate(plan.units):
            miss = world.missing(unit)
            if miss is not None:
                reason = (
                    f"FU {loop.run_index} (plan {loop.revision} step {plan_index}, {unit.motion.name}) "
                    f"cannot run: input {miss.describe()} is not present"
                )
                self.log("error", reason)
                return "aborted", reason
            ok = self._fu(unit, loop.run_index, loop.revision, plan_index, world)
            loop.run_index += 1
            if not ok:
                return self._after_failure(unit, loop, world)
        if plan.goal in world:
            return "succeeded", "goal made"
        return "failed", f"plan finished without making {plan.goal.describe()}"

    def _after_failure(self, unit: FunctionalUnit, loop: _Loop, world: World) -> tuple[str, str]:
        """``unit`` failed: replan with it excluded. ("", "") when a new plan continues the run, else
        the status and reason that end it (no replan left, or none found)."""
        failed = loop.run_index - 1
        if loop.replans >= self.config.max_replans:
            return "failed", (
                f"FU {failed} ({unit.motion.name}) failed after "
                f"{self.records[-1].attempts} attempts and {loop.replans} replans{self._defect_note()}"
            )
        loop.replans += 1
        loop.excluded.append(unit)
        goal = loop.plan.goal
        new = self._replan(goal, world, loop.excluded)
        found = new.check.ok and (bool(new.units) or goal in world)
        why = (
            f"new plan of {len(new.units)} FUs"
            if found
            else f"no plan: {new.check.message}"
            + (f"; missing {', '.join(o.describe() for o in new.missing)}" if new.missing else "")
        )
        self.emit(
            Replanned(
                number=loop.replans,
                failed_index=failed,
                failed_motion=unit.motion.name,
                excluded=tuple(u.describe() for u in loop.excluded),
                succeeded=found,
                reason=why,
                sim_ns=self.drv.sim_ns,
                new_length=len(new.units) if found else 0,
            )
        )
        if not found:
            return "failed", (
                f"FU {failed} ({unit.motion.name}) failed{self._defect_note()}; "
                f"replan {loop.replans} found {why}"
            )
        self._adopt(new, loop)
        return "", ""

    def _adopt(self, plan: TaskTree, loop: _Loop) -> None:
        """Make ``plan`` the current one: announce it, and warn of its labels without a body."""
        loop.trees.append(plan)
        self.emit(TaskTreeReady(loop.revision, plan.to_json(), plan.to_foon_text()))
        labels = scene_labels(self.instances.probe(plan.units))
        absent = [lab for lab in labels if lab not in self.scene.objects]
        if absent:
            self.log(
                "warning",
                f"replanned tree uses labels without a body in the scene: {', '.join(absent)}",
            )

    def _finish(self, status: str, reason: str, loop: _Loop, world: World) -> RunResult:
        """Emit ``RunFinished`` and return the run's result."""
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
                replans=loop.replans,
                sim_ns=self.drv.sim_ns,
                steps=self.drv.step,
                final_state=tuple(o.to_dict() for o in world.objects),
                goal_made=goal_made,
                wall_s=wall_s,
                defect=self._ending_defect(status),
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
            replans=loop.replans,
            final_state=world.objects,
            goal_made=goal_made,
            sim_ns=self.drv.sim_ns,
            steps=self.drv.step,
            wall_s=wall_s,
            trees=tuple(loop.trees),
            defect=self._ending_defect(status),
        )

    def _defect_note(self) -> str:
        """`` (plan defect: …)`` when the last FU failed for the plan's defect, else ""."""
        return f" ({self.defect_why})" if self.records[-1].defect else ""

    def _ending_defect(self, status: str) -> str:
        """The plan defect of the FU whose failure ended the run ("" for none)."""
        last = self.records[-1] if self.records else None
        return last.defect if status == "failed" and last is not None and last.outcome == "failed" else ""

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
        """Run one FU: announce it, try it up to ``max_retries + 1`` times, apply it to the world
        when an attempt succeeds, and record it. True when it succeeded."""
        drv = self.drv
        bound = self.instances.unit(unit)  # the unit on the instances it takes (events keep ``unit``)
        roles = resolve_roles(bound.unit, self.scene, family_of(unit.motion.name))
        start = (drv.sim_ns, drv.step, self.wall())
        self._start_fu(unit, index, plan_index, bound, roles)
        tries = self._attempts(unit, index, bound.unit, roles)
        if tries.ok:
            self._apply(unit, index, bound, world)
        self._finish_fu(unit, index, revision, plan_index, roles.family, tries, start)
        return tries.ok

    def _start_fu(
        self, unit: FunctionalUnit, index: int, plan_index: int, bound: StepBinding, roles: Roles
    ) -> None:
        """Emit ``FUStarted``, the notes about the unit, and bring the scene in line with the world."""
        drv = self.drv
        self.emit(
            FUStarted(
                index=index,
                plan_index=plan_index,
                motion=unit.motion.name,
                family=roles.family,
                inputs=tuple(o.to_dict() for o in unit.inputs),
                outputs=tuple(o.to_dict() for o in unit.outputs),
                sim_ns=drv.sim_ns,
                step=drv.step,
                wall_time=time.time(),
                input_instances=bound.inputs,
                output_instances=bound.outputs,
            )
        )
        base = unit.motion.base
        if not self.success.known(base) and base not in self.unknown_motions:
            self.unknown_motions.add(base)
            self.log(
                "warning",
                f"motion {base!r} is not in the motion table: default rate {self.config.default_rate}",
            )
        if roles.note:
            self.log("info", f"FU {index} ({unit.motion.name}): {roles.note}")
        note = reconcile(bound.unit, roles, drv)  # the scene follows what the world grants (executor.defects)
        if note:
            self.log("info", f"FU {index} ({unit.motion.name}): {note}")

    def _attempts(self, unit: FunctionalUnit, index: int, in_scene: FunctionalUnit, roles: Roles) -> _Tries:
        """The attempts at ``unit`` until one succeeds, the retries run out, or a plan defect (which
        another attempt cannot change) is found."""
        key = unit_key(unit)
        occurrence = self.occurrences.get(key, 0)
        self.occurrences[key] = occurrence + 1
        tries = _Tries()
        for attempt in range(self.config.max_retries + 1):
            tries.attempt = attempt
            tries.ok, tries.why, tries.defect = self._attempt(
                unit, index, in_scene, roles, key, occurrence, attempt
            )
            if tries.ok or tries.defect is not None:
                break
        return tries

    def _attempt(
        self,
        unit: FunctionalUnit,
        index: int,
        in_scene: FunctionalUnit,
        roles: Roles,
        key: int,
        occurrence: int,
        attempt: int,
    ) -> tuple[bool, str, Defect | None]:
        """One attempt: run the primitive under its noise, emit its poses and ``FUAttempt``, and
        return (succeeded, why, the plan defect found or None)."""
        drv = self.drv
        a_ns, a_step, a_w = drv.sim_ns, drv.step, self.wall()
        noise = self.success.noise(unit.motion.name, roles.family, key, occurrence, attempt)
        drv.noise = noise
        check = run_primitive(drv, roles)
        drv.noise = Noise()
        batch = self.sampler.flush()
        if batch is not None:
            self.emit(batch)
        why_physical = check.why
        defect = None if check.ok else plan_defect(in_scene, roles, drv, self.done)
        if defect is not None:
            why_physical = f"{defect.why} ({check.why})"
            self.defect_why = defect.why
        elif noise.sigma > 0 and not check.ok:
            why_physical += f" ({noise.describe()})"  # the perturbation that led there
        dec = self.success.decide(
            unit.motion.name, key, occurrence, attempt, check.ok, why_physical, check.symbolic
        )
        self.attempts += 1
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
                why=dec.why,
                sim_ns_start=a_ns,
                sim_ns_end=drv.sim_ns,
                steps=drv.step - a_step,
                wall_s=self.wall() - a_w,
                measure=check.measure,
                value=None if check.symbolic else check.value,
                threshold=None if check.symbolic else check.threshold,
                symbolic=check.symbolic,
                perturbation=self._perturbation(noise, check.symbolic),
                defect=defect.code if defect is not None else "",
            )
        )
        return dec.ok, dec.why, defect

    def _perturbation(self, noise: Noise, symbolic: bool) -> dict[str, Any] | None:
        """The noise an attempt ran under, as ``FUAttempt`` records it (physical, non-symbolic only)."""
        if self.config.success != "physical" or symbolic:
            return None
        return {
            "aim": list(noise.aim),
            "grasp": list(noise.grasp),
            "tilt": noise.tilt,
            "power": noise.power,
            "sigma": noise.sigma,
        }

    def _apply(self, unit: FunctionalUnit, index: int, bound: StepBinding, world: World) -> None:
        """A succeeded FU: apply it to the world (one ``StateTransition`` per change) and make the
        objects it makes appear in the scene."""
        drv = self.drv
        named = _instance_names(unit, bound.inputs, bound.outputs)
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
                    instance=named.get(ch.after if ch.after is not None else ch.before, ""),
                )
            )
        self.instances.advance()
        self.done.append(unit)
        for o in bound.unit.outputs:  # objects the unit makes appear now
            appear(self.scene, o.label, o.container, o.ingredients)

    def _finish_fu(
        self,
        unit: FunctionalUnit,
        index: int,
        revision: int,
        plan_index: int,
        family: str,
        tries: _Tries,
        start: tuple[int, int, float],
    ) -> None:
        """Emit ``FUFinished`` and record the FU's result."""
        drv = self.drv
        ns0, step0, w0 = start
        outcome = "succeeded" if tries.ok else "failed"
        fu_defect = tries.defect.code if not tries.ok and tries.defect is not None else ""
        self.emit(
            FUFinished(
                index=index,
                motion=unit.motion.name,
                outcome=outcome,
                attempts=tries.attempt + 1,
                why=tries.why,
                sim_ns=drv.sim_ns,
                sim_duration_ns=drv.sim_ns - ns0,
                steps=drv.step - step0,
                wall_s=self.wall() - w0,
                defect=fu_defect,
            )
        )
        self.records.append(
            FUResult(
                index,
                revision,
                plan_index,
                unit.motion.name,
                family,
                outcome,
                tries.attempt + 1,
                tries.why,
                ns0,
                drv.sim_ns,
                drv.step - step0,
                fu_defect,
            )
        )


class _Loop:
    """Where the run loop is: the trees so far (the last is the current plan), the FUs excluded by
    replans, how many replans ran, and the index of the next FU run."""

    __slots__ = ("excluded", "replans", "run_index", "trees")

    def __init__(self, trees: list[TaskTree]) -> None:
        self.trees = trees
        self.excluded: list[FunctionalUnit] = []
        self.replans = 0
        self.run_index = 0

    @property
    def plan(self) -> TaskTree:
        return self.trees[-1]

    @property
    def revision(self) -> int:
        """The current plan's number (0: the first tree, k: the k-th replan's)."""
        return len(self.trees) - 1


class _Tries:
    """The attempts at one FU so far: the last attempt's number, whether it succeeded, why, and the
    plan defect it found (None: none)."""

    __slots__ = ("attempt", "defect", "ok", "why")

    def __init__(self) -> None:
        self.attempt = 0
        self.ok = False
        self.why = ""
        self.defect: Defect | None = None


def _instance_names(
    unit: FunctionalUnit, inputs: Sequence[str], outputs: Sequence[str]
) -> dict[FoonObject, str]:
    """Object → the instance it is in ``unit`` (an output's name wins over an input's)."""
    named = dict(zip(unit.inputs, inputs, strict=True))
    named.update(zip(unit.outputs, outputs, strict=True))
    return named


def execute(
    tree: TaskTree,
    *,
    foon: Foon,
    kitchen: Sequence[FoonObject],
    motions: Mapping[str, float],
    utensils: frozenset[str] = frozenset(),
    config: RunConfig | None = None,
    sinks: Sequence[EventSink] = (),
    inputs: Sequence[InputDigest] = (),
    run_id: str | None = None,
    counts: Mapping[FoonObject, int] | None = None,
) -> RunResult:
    """Execute ``tree`` headless and emit its events to ``sinks`` (see the module docstring).
    ``config`` defaults to ``RunConfig()``; ``counts`` limits kitchen objects to n uses (the rest are
    stock, never used up)."""
    cfg = config if config is not None else RunConfig()
    run = _Run(tree, foon, kitchen, motions, utensils, cfg, sinks, inputs, run_id)
    run.counts = dict(counts or {})
    return run.run()
