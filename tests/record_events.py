"""A realistic hand-built event stream for the recorder tests (no executor needed).

It follows the executor's contract: RunStarted, SceneBuilt, TaskTreeReady, then per FU
FUStarted, one or more FUAttempt each followed by a PoseBatch (and a CameraFrame when asked),
StateTransitions, FUFinished; a failed FU triggers a Replanned and a new TaskTreeReady; then
RunFinished. Deterministic for a given ``seed``.
"""

from __future__ import annotations

import io
import json
import struct
from dataclasses import dataclass

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader

from executor.events import (
    BodyInfo,
    CameraFrame,
    Event,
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
from executor.record import layout as L
from foon.model import FoonObject, FunctionalUnit, Motion
from foon.tasktree import TaskTree

TIMESTEP = 0.002
POSE_HZ = 30


@dataclass(frozen=True)
class Plan:
    units: tuple[FunctionalUnit, ...]
    goal: FoonObject


def smoothie_plan() -> Plan:
    o = FoonObject.make
    cut_banana = FunctionalUnit(
        (o("banana", ["whole"]), o("knife"), o("cutting board", ["empty"])),
        Motion("slice", rate=0.6),
        (o("banana", ["cut"]), o("knife"), o("cutting board", ["empty"])),
    )
    cut_straw = FunctionalUnit(
        (o("strawberry", ["whole"]), o("knife")),
        Motion("slice", rate=0.6),
        (o("strawberry", ["cut"]), o("knife")),
    )
    blend = FunctionalUnit(
        (
            o("blender", ["empty"]),
            o("milk", container="carton"),
            o("banana", ["cut"]),
            o("strawberry", ["cut"]),
        ),
        Motion("pour and blend", rate=0.7),
        (o("blender", ["blended"], ["banana", "milk", "strawberry"]),),
    )
    pour = FunctionalUnit(
        (o("blender", ["blended"], ["banana", "milk", "strawberry"]), o("glass", ["empty"])),
        Motion("pour", rate=0.9),
        (o("smoothie", ["blended"], ["banana", "milk", "strawberry"], "glass"), o("blender", ["empty"])),
    )
    goal = o("smoothie", ["blended"], ["banana", "milk", "strawberry"], "glass")
    return Plan((cut_banana, cut_straw, blend, pour), goal)


def foon_text(units: tuple[FunctionalUnit, ...]) -> str:
    lines = ["//"]
    for u in units:
        for side, objs in (("in", u.inputs), ("out", u.outputs)):
            if side == "out":
                lines.append(f"M\t{u.motion.name}")
            for ob in objs:
                lines.append(f"O\t{ob.label}")
                lines.extend(f"S\t{s.text()}" for s in ob.states)
        lines.append("//")
    return "\n".join(lines) + "\n"


BODIES = (
    BodyInfo("table", "", "table", "box", (0.6, 0.4, 0.02), (0.6, 0.5, 0.4, 1.0)),
    BodyInfo("gripper", "", "gripper", "sphere", (0.02,), (0.2, 0.2, 0.2, 1.0)),
    BodyInfo("obj00_banana", "banana", "ingredient", "cylinder", (0.02, 0.08), (0.9, 0.8, 0.2, 1.0)),
    BodyInfo("obj01_strawberry", "strawberry", "ingredient", "sphere", (0.02,), (0.8, 0.1, 0.1, 1.0)),
    BodyInfo("obj02_knife", "knife", "utensil", "box", (0.1, 0.01, 0.005), (0.7, 0.7, 0.7, 1.0)),
    BodyInfo("obj03_blender", "blender", "appliance", "cylinder", (0.06, 0.12), (0.3, 0.3, 0.8, 0.6)),
    BodyInfo("obj04_glass", "glass", "container", "cylinder", (0.035, 0.06), (0.8, 0.9, 1.0, 0.5)),
)


def _jpeg(rng: np.random.Generator, w: int = 64, h: int = 48) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(rng.integers(0, 255, (h, w, 3), dtype=np.uint8)).save(buf, format="JPEG", quality=80)
    return buf.getvalue()


def make_events(
    *, seed: int = 0, camera: bool = False, fail_index: int | None = None, wall: float = 0.0
) -> list[Event]:
    """The event stream of one smoothie run. ``fail_index``: that FU fails once, forcing a replan.

    ``wall`` seeds the wall-clock fields (two runs differing only in ``wall`` must record equal).
    """
    rng = np.random.default_rng(seed)
    plan = smoothie_plan()
    tree = TaskTree(plan.goal, plan.units, "h1", "classic")
    n = len(BODIES)
    evs: list[Event] = [
        RunStarted(
            run_id=f"smoothie-h1-s{seed}",
            goal=plan.goal.to_dict(),
            method="h1",
            semantics="classic",
            seed=seed,
            inputs=(InputFile("foon", "examples/kitchen_foon.txt", "a" * 64),),
            versions={"foon": "0.1.0", "mujoco": "4.0.1", "numpy": np.__version__, "python": "3.11"},
            settings={"success": "sampled", "max_retries": 2, "pose_rate_hz": POSE_HZ, "camera": camera},
            wall_time_start=1.7e9 + wall,
        ),
        SceneBuilt(BODIES, TIMESTEP, "b" * 64, ()),
        TaskTreeReady(0, tree.to_json(), foon_text(plan.units)),
    ]
    pos = rng.uniform(-0.3, 0.3, (n, 3))
    sim_ns = 0
    step = 0
    seq = 0
    index = 0
    failed_once = False
    queue = list(enumerate(plan.units))
    while queue:
        plan_index, u = queue.pop(0)
        start_ns, start_step = sim_ns, step
        evs.append(
            FUStarted(
                index,
                plan_index,
                u.motion.name,
                "cut" if u.motion.name == "slice" else "pour",
                tuple(o.to_dict() for o in u.inputs),
                tuple(o.to_dict() for o in u.outputs),
                sim_ns,
                step,
                wall_time=1.7e9 + wall + index,
            )
        )
        fails = index == fail_index and not failed_once
        attempts = 0
        outcome = "succeeded"
        for attempt in range(2 if fails else 1):
            attempts += 1
            steps = int(rng.integers(200, 400))
            t_samples = max(2, steps * POSE_HZ * TIMESTEP // 1 + 1)
            k = np.arange(int(t_samples))
            sample_steps = step + (k * steps) // (len(k) - 1)
            sample_ns = sample_steps.astype(np.int64) * int(TIMESTEP * 1e9)
            pos = pos + rng.normal(0, 0.002, pos.shape)
            positions = pos[None, :, :] + rng.normal(0, 0.001, (len(k), n, 3))
            quats = np.tile(np.array([0.0, 0.0, 0.0, 1.0]), (len(k), n, 1))
            draw = float(rng.uniform())
            ok = not (fails and attempt == 0)
            outcome = "succeeded" if ok else "failed"
            evs.append(
                FUAttempt(
                    index,
                    attempt,
                    u.motion.name,
                    u.motion.rate or 1.0,
                    draw,
                    ok,
                    True,
                    outcome,
                    f"draw {draw:.2f} {'<' if ok else '>='} rate",
                    sim_ns,
                    int(sample_ns[-1]),
                    steps,
                    wall_s=0.01 * (attempt + 1) + wall,
                )
            )
            evs.append(PoseBatch(sample_ns, sample_steps.astype(np.int64), positions, quats))
            if camera:
                evs.append(CameraFrame(int(sample_ns[-1]), int(sample_steps[-1]), 64, 48, _jpeg(rng)))
            step += steps
            sim_ns = int(sample_ns[-1])
            if fails:
                break
        if outcome == "succeeded":
            for before, after in zip(u.inputs, u.outputs, strict=False):
                evs.append(
                    StateTransition(index, seq, after.label, before.to_dict(), after.to_dict(), sim_ns, step)
                )
                seq += 1
        evs.append(
            FUFinished(
                index,
                u.motion.name,
                outcome,
                attempts,
                "ok" if outcome == "succeeded" else "draw above rate",
                sim_ns,
                sim_ns - start_ns,
                step - start_step,
                wall_s=0.5 + wall,
            )
        )
        if outcome == "failed":
            failed_once = True
            evs.append(LogMessage("warning", f"FU {index} failed; replanning", sim_ns, step))
            evs.append(
                Replanned(1, index, u.motion.name, ("slice banana",), True, "retry", sim_ns, len(queue) + 1)
            )
            rest = (u, *(x for _, x in queue))
            evs.append(
                TaskTreeReady(1, TaskTree(plan.goal, rest, "h1", "classic").to_json(), foon_text(rest))
            )
            queue = [(i, x) for i, x in enumerate(rest)]
        index += 1
    final = tuple(o.to_dict() for o in plan.units[-1].outputs)
    evs.append(
        RunFinished(
            "succeeded",
            "goal made",
            index,
            index - (1 if failed_once else 0),
            sum(1 for e in evs if isinstance(e, FUAttempt)),
            1 if failed_once else 0,
            sim_ns,
            step,
            final,
            True,
            wall_s=3.0 + wall,
        )
    )
    return evs


def finished_motions(events: list[Event]) -> list[tuple[int, str, str]]:
    return [(e.index, e.motion, e.outcome) for e in events if isinstance(e, FUFinished)]


def recover(path) -> tuple[list[dict], bool]:
    """Finished-FU bodies readable from a possibly truncated MCAP, and whether it was truncated."""
    out: list[dict] = []
    with open(path, "rb") as f:
        try:
            for _, ch, msg in NonSeekingReader(f).iter_messages(log_time_order=False):
                if ch.topic == L.TOPIC_FU and b'"fu_finished"' in msg.data:
                    out.append(json.loads(msg.data))
        except (McapError, struct.error):
            return out, True
    return out, False
