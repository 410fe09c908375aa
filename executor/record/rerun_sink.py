"""Rerun sink: one run as a headless ``.rrd`` file.

Timelines are ``step`` (physics steps) and ``sim_time`` (simulation duration); the log-time
timeline is disabled unless the run asks for wall clock, so two runs with the same seed compare
equal with ``rerun rrd compare --unordered``. Entity paths are :mod:`executor.record.layout`:

* ``task_tree/graph`` (GraphNodes + GraphEdges: objects and FUs) and ``task_tree/markdown``,
  re-logged for each replan;
* ``fu``: one row per executed FU (TextLog + AnyValues) at its FUFinished; ``fu_current``: a state
  lane with the FU running (``""`` between FUs); ``fu_attempts``: one TextLog line per attempt;
* ``state``: one TextLog line per state transition, ``state/<label>``: a state lane per object;
* ``timing/*``: Scalars per finished FU; ``log``: LogMessage lines;
* ``scene/<body>``: Boxes3D / Cylinders3D / Ellipsoids3D (static) moved by Transform3D columns
  holding the samples where the body moved (the viewer shows the latest transform);
  ``camera``: EncodedImage;
* ``run``: run header and summary (TextDocument + AnyValues).

The per-FU rows (FU rows, current FU, attempts, state lines and lanes, timings) and the poses
are buffered and sent when the FU finishes, one ``send_columns`` per entity (a ``log`` call
costs ~0.2 ms, several per FU), and flushed to the file: a killed run leaves a ``.rrd`` without
footer that still holds every finished FU. The scene, the task tree, log lines, camera frames
and the run header/summary are logged as they happen.
"""

from __future__ import annotations

import uuid
from datetime import timedelta
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from executor.events import (
    CameraFrame,
    FUAttempt,
    FUFinished,
    FUStarted,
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
from executor.record.base import Recorder, pose_changes

APP_ID = "foon"
TIMELINE_STEP = "step"
TIMELINE_SIM = "sim_time"
LEVELS = {"debug": "DEBUG", "info": "INFO", "warning": "WARN", "error": "ERROR", "fatal": "CRITICAL"}
FU_NODE_COLOR = (230, 160, 40, 255)
OBJ_NODE_COLOR = (90, 150, 220, 255)
GOAL_NODE_COLOR = (60, 180, 90, 255)


def recording_id_for(run_id: str) -> str:
    """A stable recording id for a run id (a UUID, as Rerun wants)."""
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"foon-run:{run_id}"))


def default_blueprint(*, camera: bool = False) -> rrb.Blueprint:
    """3D scene, task tree (graph + markdown), FU / state / log lines and timing series."""
    left: list[Any] = [rrb.Spatial3DView(origin=f"/{L.ENTITY_SCENE}", name="Scene")]
    if camera:
        left.append(rrb.Spatial2DView(origin=f"/{L.ENTITY_CAMERA}", name="Camera"))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(*left),
            rrb.Vertical(
                rrb.GraphView(origin=f"/{L.ENTITY_TREE_GRAPH}", name="Task tree"),
                rrb.TextDocumentView(origin=f"/{L.ENTITY_TREE_DOC}", name="Plan"),
            ),
            rrb.Vertical(
                rrb.TextLogView(
                    origin="/",
                    contents=[
                        f"/{L.ENTITY_FU}",
                        f"/{L.ENTITY_FU_ATTEMPTS}",
                        f"/{L.ENTITY_STATE}",
                        f"/{L.ENTITY_LOG}",
                    ],
                    name="Log",
                ),
                rrb.StateTimelineView(
                    origin="/", contents=[f"/{L.ENTITY_FU_CURRENT}", f"/{L.ENTITY_STATE}/**"], name="States"
                ),
                rrb.TimeSeriesView(origin=f"/{L.ENTITY_TIMING}", name="Timing"),
            ),
            column_shares=[2, 2, 2],
        ),
        collapse_panels=False,
    )


def deterministic_batcher() -> rr.ChunkBatcherConfig:
    """Chunks cut by size and row count only (no time tick), so the same calls give the same chunks.

    With the default 200 ms tick, how rows were grouped into chunks depended on timing and
    ``rerun rrd compare --unordered`` could fail on two identical runs.
    """
    return rr.ChunkBatcherConfig(
        flush_tick=timedelta(days=365), flush_num_bytes=1 << 20, flush_num_rows=1 << 16
    )


def entity_part(text: str) -> str:
    return rr.escape_entity_path_part(text)


class RerunSink(Recorder):
    """Writes one run to ``path`` (a headless file sink; the footer is written on :meth:`close`)."""

    def __init__(
        self,
        path: str | Path,
        *,
        recording_id: str | None = None,
        camera: bool = False,
        wall_clock: bool = False,
        application_id: str = APP_ID,
    ) -> None:
        super().__init__(wall_clock=wall_clock)
        self.rec = rr.RecordingStream(
            application_id,
            recording_id=recording_id or str(uuid.uuid4()),
            batcher_config=deterministic_batcher(),
        )
        self.rec.set_log_time_enabled(wall_clock)
        self.rec.save(str(path), default_blueprint=default_blueprint(camera=camera))
        self.step = 0
        self._bodies: tuple[str, ...] = ()
        self._started_step: dict[int, int] = {}
        self._attempt_steps: dict[int, int] = {}
        self._last_pose: np.ndarray | None = None
        self._poses: dict[int, list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = {}
        self._later: dict[str, list[tuple[int, int, tuple[tuple[Any, dict[str, Any]], ...]]]] = {}
        self._closed = False

    # -- helpers ----------------------------------------------------------------------------
    def at(self, sim_ns: int, step: int | None = None) -> None:
        """Set both timelines (``step`` defaults to the latest step seen)."""
        if step is not None:
            self.step = max(self.step, int(step))
        self.rec.set_time(TIMELINE_STEP, sequence=self.step if step is None else int(step))
        self.rec.set_time(TIMELINE_SIM, duration=np.timedelta64(int(sim_ns), "ns"))

    # -- events -----------------------------------------------------------------------------
    def on_run_started(self, ev: RunStarted) -> None:
        self.at(0, 0)
        goal = _describe(ev.goal)
        lines = [
            f"# Run `{ev.run_id}`",
            "",
            f"* goal: **{goal}**",
            f"* method: `{ev.method}`, semantics: `{ev.semantics}`, seed: {ev.seed}",
            *(f"* {i.role}: `{i.path}` (sha256 {i.sha256[:12]}…)" for i in ev.inputs),
            "* versions: " + ", ".join(f"{k} {v}" for k, v in sorted(ev.versions.items())),
        ]
        self.rec.log(
            L.ENTITY_RUN,
            rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN),
            rr.AnyValues(run_id=ev.run_id, goal=goal, method=ev.method, semantics=ev.semantics, seed=ev.seed),
        )

    def on_scene_built(self, ev: SceneBuilt) -> None:
        """Each body's shape, static, labelled with its FOON label (kind for table and gripper)."""
        self._bodies = tuple(b.name for b in ev.bodies)
        for b in ev.bodies:
            style: dict[str, Any] = {"colors": [[round(c * 255) for c in b.rgba]], "fill_mode": "solid"}
            style["labels"] = [b.label or b.kind]
            if b.shape == "box":
                shape: Any = rr.Boxes3D(half_sizes=[b.size], **style)
            elif b.shape == "cylinder":
                shape = rr.Cylinders3D(lengths=[2 * b.size[1]], radii=[b.size[0]], **style)
            else:
                r = b.size[0]
                shape = rr.Ellipsoids3D(half_sizes=[[r, r, r]], **style)
            self.rec.log(self._body_path(b.name), shape, static=True)
        self.rec.log(L.ENTITY_SCENE, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)

    def _body_path(self, name: str) -> str:
        return f"{L.ENTITY_SCENE}/{entity_part(name)}"

    def on_task_tree(self, ev: TaskTreeReady) -> None:
        self.at(self.now_ns)
        ids, labels, colors, edges = tree_graph(ev.tree)
        self.rec.log(
            L.ENTITY_TREE_GRAPH,
            rr.GraphNodes(ids, labels=labels, colors=colors),
            rr.GraphEdges(edges, graph_type="directed"),
        )
        self.rec.log(L.ENTITY_TREE_DOC, rr.TextDocument(tree_markdown(ev), media_type=rr.MediaType.MARKDOWN))

    def on_fu_started(self, ev: FUStarted) -> None:
        self._started_step[ev.index] = ev.step
        self.step = max(self.step, ev.step)
        self.later(
            L.ENTITY_FU_CURRENT, ev.step, ev.sim_ns, (rr.StateChange, {"state": f"{ev.index}: {ev.motion}"})
        )

    def on_fu_attempt(self, ev: FUAttempt) -> None:
        self.now_ns = max(self.now_ns, ev.sim_ns_end)
        self._attempt_steps[ev.index] = self._attempt_steps.get(ev.index, 0) + ev.steps
        step = self._started_step.get(ev.index, self.step) + self._attempt_steps[ev.index]
        text = f"FU {ev.index} {ev.motion} attempt {ev.attempt + 1}: {ev.outcome} ({ev.why})"
        level = "INFO" if ev.outcome == "succeeded" else "WARN"
        self.later(L.ENTITY_FU_ATTEMPTS, step, ev.sim_ns_end, (rr.TextLog, {"text": text, "level": level}))

    def on_fu_finished(self, ev: FUFinished) -> None:
        step = self._started_step.get(ev.index, self.step) + ev.steps
        self.step = max(self.step, step)
        tries = "attempt" if ev.attempts == 1 else "attempts"
        values: dict[str, Any] = {
            "index": ev.index,
            "motion": ev.motion,
            "outcome": ev.outcome,
            "attempts": ev.attempts,
            "sim_duration_ns": ev.sim_duration_ns,
            "steps": ev.steps,
        }
        if self.wall_clock:
            values["wall_s"] = ev.wall_s
        line = {
            "text": f"FU {ev.index} {ev.motion}: {ev.outcome} after {ev.attempts} {tries} ({ev.why})",
            "level": "INFO" if ev.outcome == "succeeded" else "WARN",
        }
        self.later(L.ENTITY_FU, step, ev.sim_ns, (rr.TextLog, line), (rr.AnyValues, values))
        self.later(L.ENTITY_FU_CURRENT, step, ev.sim_ns, (rr.StateChange, {"state": ""}))  # "" = no FU
        timing = {"sim_duration_s": ev.sim_duration_ns / 1e9, "steps": ev.steps, "attempts": ev.attempts}
        if self.wall_clock:
            timing["wall_s"] = ev.wall_s
        for key, value in timing.items():
            self.later(f"{L.ENTITY_TIMING}/{key}", step, ev.sim_ns, (rr.Scalars, {"scalars": float(value)}))
        self._send_buffered()
        self.rec.flush()  # the FU is in the file: a killed run keeps every finished FU

    def on_state_transition(self, ev: StateTransition) -> None:
        self.step = max(self.step, ev.step)
        before = _describe(ev.before) if ev.before else "∅"
        after = _describe(ev.after) if ev.after else "consumed"
        line = f"[FU {ev.index}] {ev.label}: {before} → {after}"
        self.later(L.ENTITY_STATE, ev.step, ev.sim_ns, (rr.TextLog, {"text": line, "level": "INFO"}))
        lane = f"{L.ENTITY_STATE}/{entity_part(ev.label)}"
        state = _state_text(ev.after) if ev.after else "consumed"
        self.later(lane, ev.step, ev.sim_ns, (rr.StateChange, {"state": state}))

    def on_replan(self, ev: Replanned) -> None:
        self.at(ev.sim_ns)
        verdict = f"new plan of {ev.new_length} FUs" if ev.succeeded else "no new plan"
        self.rec.log(
            L.ENTITY_LOG,
            rr.TextLog(
                f"replan {ev.number} after FU {ev.failed_index} {ev.failed_motion}: {verdict} ({ev.reason})",
                level="WARN",
            ),
        )

    def on_pose_batch(self, ev: PoseBatch) -> None:
        """Buffer, per body, the samples where it moved; sent as columns when the FU finishes.

        Rerun shows the latest transform at any time, so a resting body's repeated poses add
        nothing. One ``send_columns`` per body and FU (instead of one per body and batch, or a
        ``log`` per sample) keeps the sink's cost small next to the simulation.
        """
        if len(ev.sim_ns) == 0:
            return
        vals, changed, self._last_pose = pose_changes(self._last_pose, ev.positions, ev.quats_xyzw)
        steps = np.asarray(ev.steps, dtype=np.int64)
        sim = np.asarray(ev.sim_ns, dtype=np.int64)
        for i in np.flatnonzero(changed.any(axis=0)).tolist():
            rows = np.flatnonzero(changed[:, i])
            self._poses.setdefault(i, []).append((steps[rows], sim[rows], vals[rows, i].astype(np.float32)))
        self.step = max(self.step, int(steps[-1]))
        self.now_ns = max(self.now_ns, int(sim[-1]))

    def later(self, entity: str, step: int, sim_ns: int, *parts: tuple[Any, dict[str, Any]]) -> None:
        """Buffer one row at ``entity`` — ``(archetype, fields)`` parts, the same archetypes for
        every row of an entity — to be sent with the others when the FU finishes."""
        self._later.setdefault(entity, []).append((int(step), int(sim_ns), parts))

    def _send_buffered(self) -> None:
        """The buffered rows, one ``send_columns`` per entity."""
        for i, parts in sorted(self._poses.items()):
            steps, sim, vals = (np.concatenate(x) for x in zip(*parts, strict=True))
            self.rec.send_columns(
                self._body_path(self._bodies[i]),
                indexes=_time_columns(steps, sim),
                columns=rr.Transform3D.columns(translation=vals[:, :3], quaternion=vals[:, 3:]),
            )
        self._poses.clear()
        for entity, rows in self._later.items():
            steps = np.array([r[0] for r in rows], dtype=np.int64)
            sim = np.array([r[1] for r in rows], dtype=np.int64)
            columns: list[Any] = []
            for k, (archetype, fields) in enumerate(rows[0][2]):
                values = {f: [r[2][k][1][f] for r in rows] for f in fields}
                columns.extend(archetype.columns(**values))
            self.rec.send_columns(entity, indexes=_time_columns(steps, sim), columns=columns)
        self._later.clear()

    def on_camera_frame(self, ev: CameraFrame) -> None:
        self.at(ev.sim_ns, ev.step)
        self.rec.log(L.ENTITY_CAMERA, rr.EncodedImage(contents=ev.jpeg, media_type="image/jpeg"))

    def on_log(self, ev: LogMessage) -> None:
        self.at(ev.sim_ns, ev.step)
        self.rec.log(L.ENTITY_LOG, rr.TextLog(ev.message, level=LEVELS.get(ev.level, "INFO")))

    def on_run_finished(self, ev: RunFinished) -> None:
        self.at(ev.sim_ns, ev.steps)
        lines = [
            f"# Run {ev.status}",
            "",
            f"{ev.reason}",
            "",
            f"* FUs executed: {ev.fus_executed} ({ev.fus_succeeded} succeeded), attempts: {ev.attempts}, "
            f"replans: {ev.replans}",
            f"* sim time: {ev.sim_ns / 1e9:.3f} s, steps: {ev.steps}, goal made: {ev.goal_made}",
            "",
            "## Final state",
            *(f"* {_describe(o)}" for o in ev.final_state),
        ]
        self.rec.log(
            L.ENTITY_RUN,
            rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN),
            rr.AnyValues(status=ev.status, fus_executed=ev.fus_executed, goal_made=ev.goal_made),
        )
        self.rec.log(
            L.ENTITY_LOG,
            rr.TextLog(
                f"run {ev.status}: {ev.reason}", level="INFO" if ev.status == "succeeded" else "ERROR"
            ),
        )

    def close(self) -> None:
        """Send the buffered columns, flush and disconnect: writes the footer, after which
        ``rerun rrd verify`` accepts the file."""
        if self._closed:
            return
        self._closed = True
        self._send_buffered()
        self.rec.flush()
        self.rec.disconnect()


def _time_columns(steps: np.ndarray, sim_ns: np.ndarray) -> list[rr.TimeColumn]:
    return [
        rr.TimeColumn(TIMELINE_STEP, sequence=steps),
        rr.TimeColumn(TIMELINE_SIM, duration=sim_ns.astype("timedelta64[ns]")),
    ]


def _describe(o: dict[str, Any]) -> str:
    parts = list(o.get("states") or ())
    if o.get("ingredients"):
        parts.append("contains {" + ",".join(o["ingredients"]) + "}")
    if o.get("container"):
        parts.append(f"in [{o['container']}]")
    return f"{o['label']} ({'; '.join(parts)})" if parts else o["label"]


def _state_text(o: dict[str, Any]) -> str:
    d = _describe(o)
    return d[len(o["label"]) :].strip(" ()") or "present"


def tree_graph(
    tree: dict[str, Any],
) -> tuple[list[str], list[str], list[tuple[int, ...]], list[tuple[str, str]]]:
    """Nodes (objects and FUs) and directed edges (input → FU → output) of a task tree JSON."""
    ids: list[str] = []
    labels: list[str] = []
    colors: list[tuple[int, ...]] = []
    seen: set[str] = set()
    goal = _describe(tree["goal"])

    def node(nid: str, label: str, color: tuple[int, ...]) -> None:
        if nid not in seen:
            seen.add(nid)
            ids.append(nid)
            labels.append(label)
            colors.append(color)

    edges: list[tuple[str, str]] = []
    for k, u in enumerate(tree["units"]):
        fu = f"fu{k}"
        node(fu, f"{k}: {u['motion']}", FU_NODE_COLOR)
        for o in u["inputs"]:
            d = _describe(o)
            node(d, d, GOAL_NODE_COLOR if d == goal else OBJ_NODE_COLOR)
            edges.append((d, fu))
        for o in u["outputs"]:
            d = _describe(o)
            node(d, d, GOAL_NODE_COLOR if d == goal else OBJ_NODE_COLOR)
            edges.append((fu, d))
    return ids, labels, colors, edges


def tree_markdown(ev: TaskTreeReady) -> str:
    t = ev.tree
    head = "Task tree" if ev.revision == 0 else f"Task tree (replan {ev.revision})"
    lines = [
        f"# {head}",
        "",
        f"goal: **{_describe(t['goal'])}** — method `{t.get('method')}`, semantics `{t.get('semantics')}`, "
        f"{len(t['units'])} FUs",
        "",
    ]
    for k, u in enumerate(t["units"]):
        ins = ", ".join(_describe(o) for o in u["inputs"])
        outs = ", ".join(_describe(o) for o in u["outputs"])
        lines.append(f"{k}. **{u['motion']}**: {ins} → {outs}")
    lines += ["", "```", ev.foon_text.rstrip("\n"), "```"]
    return "\n".join(lines)
