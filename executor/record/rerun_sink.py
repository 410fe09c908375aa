"""Rerun sink: one run as a headless ``.rrd`` file, readable at first open.

The one timeline is ``sim_time`` (simulation duration; the physics step of each event is one of
its fields, ``step = sim_time / timestep``); the log-time timeline is disabled unless the run asks
for wall clock, so two runs with the same seed compare
equal with ``rerun rrd compare --unordered``. The stored blueprint opens on ``sim_time`` at 1×
playback speed, the state lanes and per-FU charts show the whole run. Entity paths are
:mod:`executor.record.layout`:

* every event except pose batches and camera frames is one row of the custom archetype
  ``foon.<EventClass>`` (:mod:`executor.record.event_columns`), on the entity that shows it
  (``run``, ``scene``, ``task_tree/markdown``, ``fu_current``, ``fu_attempts``, ``fu``, ``state``,
  ``log``); the readers use those components, the TextLog lines are for people;
* ``task_tree/graph`` (GraphNodes with layered positions + GraphEdges) and ``task_tree/markdown``,
  re-logged for each replan;
* ``fu_current``: a state lane with the FU running (``""`` between FUs); ``state/<label>``: a
  state lane per object that changes, starting at t = 0 with its state before its first change;
* ``timing/per_fu_s``: a bar chart of each finished FU's simulated seconds (x: FU index; the
  numbers are ``foon.FUFinished`` fields, with the attempts); ``log``: LogMessage and replan lines;
* ``scene/<body>``: Boxes3D / Cylinders3D / Ellipsoids3D (static; containers open and
  translucent, see :mod:`executor.record.drawing`) and a labelled point above each body, moved by
  Transform3D columns holding the samples where the body moved (the viewer shows the latest
  transform; the first sample is at t = 0); ``camera``: EncodedImage.

The per-FU rows and the poses are buffered and sent when the FU finishes, one ``send_columns``
per entity and row shape (a ``log`` call costs ~0.2 ms, several per FU), and flushed to the file:
a killed run leaves a ``.rrd`` without footer that still holds every finished FU. The scene, the
task tree, log lines, camera frames and the run header/summary are logged as they happen.
"""

from __future__ import annotations

import errno
import re
import uuid
from datetime import timedelta
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import rerun as rr
import rerun.blueprint as rrb
import rerun.blueprint.archetypes as rrba

from executor.events import (
    EVENT_TYPES,
    CameraFrame,
    Event,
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
from executor.record import drawing as D
from executor.record import event_columns as EC
from executor.record import layout as L
from executor.record.base import Recorder, pose_changes
from executor.record.tree_view import FU_NODE_COLOR, describe, state_text, tree_graph, tree_markdown

APP_ID = "foon"
TIMELINE_SIM = "sim_time"
LEVELS = {"debug": "DEBUG", "info": "INFO", "warning": "WARN", "error": "ERROR", "fatal": "CRITICAL"}
LABEL_POINT_RADIUS = 0.002  # m: the (nearly invisible) point that carries a body's label
_BUILTIN: dict[str, Any] = {"TextLog": rr.TextLog, "StateChange": rr.StateChange}


def recording_id_for(run_id: str) -> str:
    """A stable recording id for a run id (a UUID, as Rerun wants)."""
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"foon-run:{run_id}"))


def _whole_run() -> rrb.VisibleTimeRange:
    inf = rrb.TimeRangeBoundary.infinite()
    return rrb.VisibleTimeRange(TIMELINE_SIM, start=inf, end=inf)


def default_blueprint(*, camera: bool = False) -> rrb.Blueprint:
    """3D scene, task tree (laid-out graph + markdown), log lines, state lanes and per-FU timing;
    the time panel on ``sim_time`` at 1× playback, the lanes and charts over the whole run."""
    left: list[Any] = [rrb.Spatial3DView(origin=f"/{L.ENTITY_SCENE}", name="Scene")]
    if camera:
        left.append(rrb.Spatial2DView(origin=f"/{L.ENTITY_CAMERA}", name="Camera"))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(*left),
            rrb.Vertical(
                rrb.GraphView(
                    origin=f"/{L.ENTITY_TREE_GRAPH}",
                    name="Task tree",
                    # the nodes carry their positions: no force moves them
                    force_link=rrba.ForceLink(enabled=False),
                    force_many_body=rrba.ForceManyBody(enabled=False),
                    force_position=rrba.ForcePosition(enabled=False),
                    force_collision_radius=rrba.ForceCollisionRadius(enabled=False),
                    force_center=rrba.ForceCenter(enabled=False),
                ),
                rrb.TextDocumentView(origin=f"/{L.ENTITY_TREE_DOC}", name="Plan"),
                row_shares=[4, 1],
            ),
            rrb.Vertical(
                rrb.TextLogView(
                    origin="/",
                    contents=[
                        f"/{L.ENTITY_FU}",
                        f"/{L.ENTITY_FU_ATTEMPTS}",
                        f"/{L.ENTITY_STATE}",
                        f"/{L.ENTITY_LOG}",
                        f"/{L.ENTITY_OTHER_EVENTS}/**",
                    ],
                    name="Log",
                ),
                rrb.StateTimelineView(
                    origin="/",
                    contents=[f"/{L.ENTITY_FU_CURRENT}", f"/{L.ENTITY_STATE}/**"],
                    name="States",
                    time_ranges=_whole_run(),
                ),
                rrb.BarChartView(origin=f"/{L.ENTITY_TIMING_BARS}", name="Sim time per FU [s] (x: FU index)"),
                row_shares=[2, 3, 2],
            ),
            column_shares=[2, 2, 2],
        ),
        rrb.TimePanel(timeline=TIMELINE_SIM, playback_speed=1.0, state="expanded"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.BlueprintPanel(state="collapsed"),
        collapse_panels=False,
    )


FLUSH_TIMEOUT_S = 10.0  # a flush of one FU's rows takes milliseconds; far longer: the writer died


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


def readable_part(text: str) -> str:
    """An entity path part that needs no escaping (the viewer titles lanes with the raw path):
    runs of other characters become ``_``."""
    return re.sub(r"[^A-Za-z0-9_\-]+", "_", text).strip("_") or "object"


Rows = dict[str, dict[str, Any]]  # archetype name -> fields of one row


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
        self._events = 0
        self._bodies: tuple[str, ...] = ()
        self._last_pose: np.ndarray | None = None
        self._poses: dict[int, list[tuple[np.ndarray, np.ndarray]]] = {}
        self._later: dict[str, list[tuple[int, Rows]]] = {}
        self._lanes: dict[str, str] = {}  # object label -> its lane's entity path
        self._fu_seconds: list[float] = []
        self._fu_indexes: list[int] = []
        self._closed = False

    # -- helpers ----------------------------------------------------------------------------
    def at(self, sim_ns: int) -> None:
        """Set the timeline."""
        self.rec.set_time(TIMELINE_SIM, duration=np.timedelta64(int(sim_ns), "ns"))

    def event_fields(self, ev: Event) -> tuple[str, dict[str, Any]]:
        """The event's archetype name and components (numbered in recording order)."""
        n = self._events
        self._events += 1
        return EC.archetype(ev.kind), EC.encode(ev.kind, self.body(ev), n)

    def event_row(self, ev: Event) -> rr.DynamicArchetype:
        """The event as a custom archetype, for ``rec.log``."""
        name, fields = self.event_fields(ev)
        return rr.DynamicArchetype(archetype=name, components={k: [v] for k, v in fields.items()})

    # -- events -----------------------------------------------------------------------------
    def handle(self, event: Event) -> None:
        super().handle(event)
        if self._handlers.get(event.kind) is None and event.kind not in EC.NOT_RECORDED:
            self.on_other_event(event)

    def on_other_event(self, ev: Event) -> None:
        """An event type this sink has no handler for (a newer executor's): its row at
        ``events/<kind>`` and a log line with its fields, so nothing recorded is lost."""
        if ev.kind not in EVENT_TYPES:
            return
        self.at(self.now_ns)
        row = self.event_row(ev)
        text = f"{ev.kind}: " + orjson.dumps(self.body(ev)).decode()[:500]
        self.rec.log(f"{L.ENTITY_OTHER_EVENTS}/{ev.kind}", rr.TextLog(text, level="INFO"), row)

    def on_run_started(self, ev: RunStarted) -> None:
        self.at(0)
        goal = describe(ev.goal)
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
            self.event_row(ev),
        )

    def on_scene_built(self, ev: SceneBuilt) -> None:
        """Each body's shape (static; containers open and translucent) and a labelled point above it."""
        self._bodies = tuple(b.name for b in ev.bodies)
        for b, with_label in zip(ev.bodies, D.labelled(ev.bodies), strict=True):
            color = [round(c * 255) for c in D.body_rgba(b)]
            style: dict[str, Any] = {"fill_mode": "solid", "show_labels": False}
            if D.is_open(b):
                parts = D.open_box(b.size)
                shape: Any = rr.Boxes3D(
                    centers=[p.center for p in parts],
                    half_sizes=[p.half for p in parts],
                    colors=[color] * len(parts),
                    **style,
                )
            elif b.shape == "box":
                shape = rr.Boxes3D(half_sizes=[b.size], colors=[color], **style)
            elif b.shape == "cylinder":
                shape = rr.Cylinders3D(lengths=[2 * b.size[1]], radii=[b.size[0]], colors=[color], **style)
            else:
                r = b.size[0]
                shape = rr.Ellipsoids3D(half_sizes=[[r, r, r]], colors=[color], **style)
            parts_: list[Any] = [shape]
            if with_label:
                parts_.append(
                    rr.Points3D(
                        [D.label_anchor(b)],
                        radii=[LABEL_POINT_RADIUS],
                        colors=[[round(c * 255) for c in D.label_rgb(b.rgba)]],
                        labels=[D.body_label(b)],
                        show_labels=True,
                    )
                )
            self.rec.log(self._body_path(b.name), *parts_, static=True)
        self.rec.log(L.ENTITY_SCENE, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.at(self.now_ns)
        self.rec.log(L.ENTITY_SCENE, self.event_row(ev))

    def _body_path(self, name: str) -> str:
        return f"{L.ENTITY_SCENE}/{entity_part(name)}"

    def on_task_tree(self, ev: TaskTreeReady) -> None:
        self.at(self.now_ns)
        g = tree_graph(ev.tree)
        positions = D.layered_positions(g.ids, g.labels, g.layers, g.edges)
        self.rec.log(
            L.ENTITY_TREE_GRAPH,
            rr.GraphNodes(g.ids, labels=g.labels, colors=g.colors, positions=positions, show_labels=True),
            rr.GraphEdges(g.edges, graph_type="directed"),
        )
        self.rec.log(
            L.ENTITY_TREE_DOC,
            rr.TextDocument(tree_markdown(ev), media_type=rr.MediaType.MARKDOWN),
            self.event_row(ev),
        )

    def on_fu_started(self, ev: FUStarted) -> None:
        name, fields = self.event_fields(ev)
        self.later(
            L.ENTITY_FU_CURRENT,
            ev.sim_ns,
            {"StateChange": {"state": f"{ev.index}: {ev.motion}"}, name: fields},
        )

    def on_fu_attempt(self, ev: FUAttempt) -> None:
        self.now_ns = max(self.now_ns, ev.sim_ns_end)
        text = f"FU {ev.index} {ev.motion} attempt {ev.attempt + 1}: {ev.outcome} ({ev.why})"
        level = "INFO" if ev.outcome == "succeeded" else "WARN"
        name, fields = self.event_fields(ev)
        self.later(
            L.ENTITY_FU_ATTEMPTS,
            ev.sim_ns_end,
            {"TextLog": {"text": text, "level": level}, name: fields},
        )

    def on_fu_finished(self, ev: FUFinished) -> None:
        tries = "attempt" if ev.attempts == 1 else "attempts"
        line = {
            "text": f"FU {ev.index} {ev.motion}: {ev.outcome} after {ev.attempts} {tries} ({ev.why})",
            "level": "INFO" if ev.outcome == "succeeded" else "WARN",
        }
        name, fields = self.event_fields(ev)
        self.later(L.ENTITY_FU, ev.sim_ns, {"TextLog": line, name: fields})
        self.later(L.ENTITY_FU_CURRENT, ev.sim_ns, {"StateChange": {"state": ""}})  # "" = no FU
        self._fu_indexes.append(ev.index)
        self._fu_seconds.append(ev.sim_duration_ns / 1e9)
        self.at(ev.sim_ns)
        bars = rr.BarChart(
            np.asarray(self._fu_seconds, dtype=np.float64),
            abscissa=np.asarray(self._fu_indexes, dtype=np.int64),
            color=FU_NODE_COLOR,
        )
        self.rec.log(L.ENTITY_TIMING_BARS, bars)
        self._send_buffered()
        self.flush_bounded()  # the FU is in the file: a killed run keeps every finished FU

    def on_state_transition(self, ev: StateTransition) -> None:
        before = describe(ev.before) if ev.before else "∅"
        after = describe(ev.after) if ev.after else "consumed"
        line = f"[FU {ev.index}] {ev.label}: {before} → {after}"
        name, fields = self.event_fields(ev)
        self.later(L.ENTITY_STATE, ev.sim_ns, {"TextLog": {"text": line, "level": "INFO"}, name: fields})
        lane = self._lanes.get(ev.label)
        if lane is None:
            lane = self._lane_path(ev.label)
            if ev.before:  # the state it had from the start: the lane begins at t = 0
                self.later(lane, 0, {"StateChange": {"state": state_text(ev.before)}})
        state = state_text(ev.after) if ev.after else "consumed"
        self.later(lane, ev.sim_ns, {"StateChange": {"state": state}})

    def _lane_path(self, label: str) -> str:
        """``state/<label>`` with a readable, unique part (``salad bowl`` -> ``state/salad_bowl``)."""
        base = f"{L.ENTITY_STATE}/{readable_part(label)}"
        path, k = base, 2
        taken = set(self._lanes.values())
        while path in taken:
            path, k = f"{base}_{k}", k + 1
        self._lanes[label] = path
        return path

    def on_replan(self, ev: Replanned) -> None:
        self.at(ev.sim_ns)
        verdict = f"new plan of {ev.new_length} FUs" if ev.succeeded else "no new plan"
        self.rec.log(
            L.ENTITY_LOG,
            rr.TextLog(
                f"replan {ev.number} after FU {ev.failed_index} {ev.failed_motion}: {verdict} ({ev.reason})",
                level="WARN",
            ),
            self.event_row(ev),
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
        sim = np.asarray(ev.sim_ns, dtype=np.int64)
        for i in np.flatnonzero(changed.any(axis=0)).tolist():
            rows = np.flatnonzero(changed[:, i])
            self._poses.setdefault(i, []).append((sim[rows], vals[rows, i].astype(np.float32)))
        self.now_ns = max(self.now_ns, int(sim[-1]))

    def later(self, entity: str, sim_ns: int, row: Rows) -> None:
        """Buffer one row at ``entity`` — ``{archetype name: fields}`` — to be sent with the others
        when the FU finishes (one ``send_columns`` per entity and set of archetypes)."""
        self._later.setdefault(entity, []).append((int(sim_ns), row))

    def _send_buffered(self) -> None:
        """The buffered rows, one ``send_columns`` per entity and row shape."""
        for i, parts in sorted(self._poses.items()):
            sim, vals = (np.concatenate(x) for x in zip(*parts, strict=True))
            self.rec.send_columns(
                self._body_path(self._bodies[i]),
                indexes=_time_columns(sim),
                columns=rr.Transform3D.columns(translation=vals[:, :3], quaternion=vals[:, 3:]),
            )
        self._poses.clear()
        for entity, rows in self._later.items():
            shapes: dict[tuple[tuple[str, tuple[str, ...]], ...], list[tuple[int, Rows]]] = {}
            for r in rows:
                shape = tuple((a, tuple(f)) for a, f in r[1].items())
                shapes.setdefault(shape, []).append(r)
            for shape, group in shapes.items():
                sim = np.array([r[0] for r in group], dtype=np.int64)
                columns: list[Any] = []
                for arch, fields in shape:
                    values = {f: [r[1][arch][f] for r in group] for f in fields}
                    if arch in _BUILTIN:
                        columns.extend(_BUILTIN[arch].columns(**values))
                    else:
                        columns.extend(rr.DynamicArchetype.columns(archetype=arch, components=values))
                self.rec.send_columns(entity, indexes=_time_columns(sim), columns=columns)
        self._later.clear()

    def on_camera_frame(self, ev: CameraFrame) -> None:
        self.at(ev.sim_ns)
        self.rec.log(L.ENTITY_CAMERA, rr.EncodedImage(contents=ev.jpeg, media_type="image/jpeg"))

    def on_log(self, ev: LogMessage) -> None:
        self.at(ev.sim_ns)
        self.rec.log(
            L.ENTITY_LOG, rr.TextLog(ev.message, level=LEVELS.get(ev.level, "INFO")), self.event_row(ev)
        )

    def on_run_finished(self, ev: RunFinished) -> None:
        self.at(ev.sim_ns)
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
            *(f"* {describe(o)}" for o in ev.final_state),
        ]
        self.rec.log(
            L.ENTITY_RUN,
            rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN),
            self.event_row(ev),
        )
        self.rec.log(
            L.ENTITY_LOG,
            rr.TextLog(
                f"run {ev.status}: {ev.reason}", level="INFO" if ev.status == "succeeded" else "ERROR"
            ),
        )

    def flush_bounded(self) -> None:
        """Flush, waiting at most :data:`FLUSH_TIMEOUT_S`. When rerun-sdk's file writer dies (a full
        disk, a file-size limit) its flush either raises ("File-writer …") or, now and then, waits
        for ever; the wait becomes an ``OSError``, a write error like the other, and rerun-sdk's
        flush at exit is called off (it would wait for ever too)."""
        try:
            self.rec.flush(timeout_sec=FLUSH_TIMEOUT_S)
        except RuntimeError as e:
            # the writer is dead: rerun-sdk's own flush at interpreter exit would wait for it for ever
            rr.unregister_shutdown()
            self._closed = True  # and so would a flush in close()
            if "File-writer" in str(e):
                raise
            why = f"the .rrd writer stopped taking data: disk full or file too large? ({e})"
            raise OSError(errno.EIO, why) from e

    def close(self) -> None:
        """Send the buffered columns, flush and disconnect: writes the footer, after which
        ``rerun rrd verify`` accepts the file."""
        if self._closed:
            return
        self._closed = True
        self._send_buffered()
        self.rec.flush()
        self.rec.disconnect()


def _time_columns(sim_ns: np.ndarray) -> list[rr.TimeColumn]:
    return [rr.TimeColumn(TIMELINE_SIM, duration=sim_ns.astype("timedelta64[ns]"))]
