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
import math
import re
import uuid
from collections.abc import Sequence
from datetime import timedelta
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import rerun as rr
import rerun.blueprint as rrb
import rerun.blueprint.archetypes as rrba
import rerun.blueprint.encodings as rrbe

from executor.events import (
    EVENT_TYPES,
    BodyInfo,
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
from executor.record import tree_view as TV
from executor.record.base import Recorder, pose_changes, pose_values
from executor.record.tree_view import describe, state_text

APP_ID = "foon"
TIMELINE_SIM = "sim_time"
LEVELS = {"debug": "DEBUG", "info": "INFO", "warning": "WARN", "error": "ERROR", "fatal": "CRITICAL"}
LABEL_POINT_RADIUS = 0.002  # m: the (nearly invisible) point that carries a body's label
_BUILTIN: dict[str, Any] = {"TextLog": rr.TextLog, "StateChange": rr.StateChange}
EYE_DISTANCE_MIN = 0.3  # m: the camera's least distance from the middle of the table
EYE_LOOK_Z = 0.05  # m above the table top: the middle of what stands on it
EYE_DIRECTION = (0.0, -0.6, 0.8)  # from the look target to the camera: in front (-y) and above
EYE_FOV_Y = math.radians(55.0)  # the Rerun 0.47 3D view's vertical field of view (Eye::DEFAULT_FOV_Y)
# width / height of the Scene view in the default blueprint (the first of columns 4:4:6, above the
# time panel): 0.65 on the browser test's 1600 x 913 page, about 0.57 at 1600 x 1000
SCENE_ASPECT = 0.6
EYE_FIT = 0.95  # the table's corners within this share of the view's half width and half height
NOT_MADE = "not made yet"  # a lane's state before the FU that makes its object
SHAPE = "shape"  # scene/<body>/shape: the body's drawn geoms and label (cleared while it is parked)
STATIC = "static"  # scene/static/<geom>: geoms of bodies whose pose is not sampled


def recording_id_for(run_id: str) -> str:
    """A stable recording id for a run id (a UUID, as Rerun wants)."""
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"foon-run:{run_id}"))


def _whole_run() -> rrb.VisibleTimeRange:
    inf = rrb.TimeRangeBoundary.infinite()
    return rrb.VisibleTimeRange(TIMELINE_SIM, start=inf, end=inf)


Eye = tuple[tuple[float, float, float], tuple[float, float, float]]  # camera position, look target


def table_eye(centre: tuple[float, float, float], half: tuple[float, float]) -> Eye:
    """A camera in front of the table (-y) and above it, as near as it can be with the whole table
    and what stands on it in the Scene view: the corners of the table fall inside :data:`EYE_FIT`
    of the view (:func:`eye_ndc`: Rerun's field of view at the default layout's
    :data:`SCENE_ASPECT`, a portrait view in which the near corners are the widest), and no nearer
    than :data:`EYE_DISTANCE_MIN`."""
    look = (centre[0], centre[1], EYE_LOOK_Z)
    corners = [
        (centre[0] + sx * half[0], centre[1] + sy * half[1], centre[2]) for sx in (-1, 1) for sy in (-1, 1)
    ]
    dx, dy, dz = EYE_DIRECTION

    def at(d: float) -> tuple[float, float, float]:
        return (look[0] + d * dx, look[1] + d * dy, look[2] + d * dz)

    def fits(d: float) -> bool:
        ndc = eye_ndc((at(d), look), corners)
        return all(abs(x) <= EYE_FIT and abs(y) <= EYE_FIT for x, y in ndc)

    near, far = EYE_DISTANCE_MIN, EYE_DISTANCE_MIN
    while not fits(far) and far < 1e3:
        near, far = far, 2 * far
    for _ in range(40):  # the nearest distance that fits, to a few micrometres
        mid = (near + far) / 2
        near, far = (near, mid) if fits(mid) else (mid, far)
    return at(far), look


def eye_ndc(
    eye: Eye, points: Sequence[tuple[float, float, float]], aspect: float | None = None
) -> list[tuple[float, float]]:
    """Where ``points`` fall in the Scene view seen from ``eye`` (z up): (x, y), -1 to 1 at the
    view's edges, for Rerun's perspective (:data:`EYE_FOV_Y`) at ``aspect`` (width / height,
    :data:`SCENE_ASPECT` unless given)."""
    aspect = SCENE_ASPECT if aspect is None else aspect
    pos, look = np.asarray(eye[0], dtype=float), np.asarray(eye[1], dtype=float)
    fwd = (look - pos) / np.linalg.norm(look - pos)
    right = np.cross(fwd, (0.0, 0.0, 1.0))
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    t = math.tan(EYE_FOV_Y / 2)
    out = []
    for p in points:
        v = np.asarray(p, dtype=float) - pos
        depth = float(v @ fwd)
        out.append((float(v @ right) / depth / (t * aspect), float(v @ up) / depth / t))
    return out


def _log_view() -> rrb.TextLogView:
    """Every FU, attempt, state and log line: time and text only (the entity path and level columns
    would push the text off the view)."""
    return rrb.TextLogView(
        origin="/",
        contents=[
            f"/{L.ENTITY_FU}",
            f"/{L.ENTITY_FU_ATTEMPTS}",
            f"/{L.ENTITY_STATE}",
            f"/{L.ENTITY_LOG}",
            f"/{L.ENTITY_OTHER_EVENTS}/**",
        ],
        name="Log",
        # time and text only: the entity path and level columns would push the text off
        columns=rrba.TextLogColumns(
            timeline_columns=[rrbe.TimelineColumn(visible=True, timeline=TIMELINE_SIM)],
            text_log_columns=[
                rrbe.TextLogColumn(kind="entitypath", visible=False),
                rrbe.TextLogColumn(kind="loglevel", visible=False),
                rrbe.TextLogColumn(kind="body", visible=True),
            ],
        ),
    )


def default_blueprint(*, camera: bool = False, eye: Eye | None = None) -> rrb.Blueprint:
    """3D scene, the FUs around the current one, the plan with each FU's mark, log lines, state lanes
    and per-FU timing; the time panel on ``sim_time``, paused at t = 0."""
    eye_controls = None
    if eye is not None:
        eye_controls = rrb.EyeControls3D(position=eye[0], look_target=eye[1], eye_up=(0.0, 0.0, 1.0))
    left: list[Any] = [
        rrb.Spatial3DView(origin=f"/{L.ENTITY_SCENE}", name="Scene", eye_controls=eye_controls)
    ]
    if camera:
        left.append(rrb.Spatial2DView(origin=f"/{L.ENTITY_CAMERA}", name="Camera"))
    w, h = TV.WINDOW_HALF_W, TV.WINDOW_HALF_H
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(*left),
            rrb.Vertical(
                rrb.GraphView(
                    origin=f"/{L.ENTITY_TREE_GRAPH}",
                    name="Task tree: the FUs around the current one",
                    visual_bounds=rrb.VisualBounds2D(x_range=[-w, w], y_range=[-h, h]),
                    # the nodes carry their positions: no force moves them
                    force_link=rrba.ForceLink(enabled=False),
                    force_many_body=rrba.ForceManyBody(enabled=False),
                    force_position=rrba.ForcePosition(enabled=False),
                    force_collision_radius=rrba.ForceCollisionRadius(enabled=False),
                    force_center=rrba.ForceCenter(enabled=False),
                ),
                rrb.TextDocumentView(origin=f"/{L.ENTITY_TREE_DOC}", name="Plan"),
                row_shares=[3, 2],
            ),
            rrb.Vertical(
                _log_view(),
                rrb.StateTimelineView(
                    origin="/",
                    contents=[f"/{L.ENTITY_FU_CURRENT}", f"/{L.ENTITY_STATE}/**"],
                    name="States",
                    time_ranges=_whole_run(),
                ),
                rrb.BarChartView(
                    origin=f"/{L.ENTITY_TIMING}", name="Sim time per FU [s] (x: FU index; red: failed)"
                ),
                row_shares=[2, 3, 2],
            ),
            column_shares=[4, 4, 6],
        ),
        # loop "all": the viewer starts at t = 0 instead of following the end. It cannot start paused:
        # the 0.47 SDK's TimePanel has no play_state, and the 0.47 viewer drops a logged
        # "TimePanelBlueprint:play_state" (a store migration removes it; tried in the web viewer)
        rrb.TimePanel(timeline=TIMELINE_SIM, playback_speed=1.0, state="expanded", loop_mode="all"),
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
        self._fu_failed: list[bool] = []
        self._closed = False
        self._camera = camera
        self._prims: dict[str, list[D.Prim]] = {}  # body name -> its drawn geoms
        self._drawn: dict[str, list[Any]] = {}  # body name -> the archetypes that draw it (_show)
        self._labels: dict[str, BodyInfo] = {}  # body name -> the body, when it carries the label
        self._park_z = -np.inf
        self._shown: np.ndarray | None = None  # per body: drawn now (not parked)
        self._eye_sent = False
        self._initial: dict[str, dict[str, Any]] = {}  # label -> the kitchen object at t = 0
        self._table: BodyInfo | None = None
        self._fu_plan_index = -1  # plan position of the FU running
        self._tree: TaskTreeReady | None = None
        self._plan: TV.FuPlan | None = None
        self._status: list[str] = []
        self._notes: dict[int, str] = {}
        self._current = 0
        self._failed = ""  # the last failed FU, shown with the plan that replaced its plan
        self._zero: list[str] = []  # FUs that took 0 s, shown in the lane of the FU after them
        self._zero_at = -1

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
        """Every geom of the model (static ones now; a body's when its first pose puts it in the
        scene) and a state lane per kitchen object from t = 0."""
        self._bodies = tuple(b.name for b in ev.bodies)
        self._park_z = float(ev.park_z)
        self._prims, self._drawn = {}, {}
        for p in D.scene_prims(ev.bodies, ev.geoms):
            self._prims.setdefault(p.body, []).append(p)
        self._labels = {b.name: b for b, on in zip(ev.bodies, D.labelled(ev.bodies), strict=True) if on}
        self._table = next((b for b in ev.bodies if b.kind == "table"), None)
        for k, p in enumerate(self._prims.pop("", [])):
            name = readable_part(p.name) if p.name else f"geom{k}"
            self.rec.log(f"{L.ENTITY_SCENE}/{STATIC}/{name}", *_shapes([p]), static=True)
        self.rec.log(L.ENTITY_SCENE, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.at(self.now_ns)
        self.rec.log(L.ENTITY_SCENE, self.event_row(ev))
        self._initial = {o["label"]: o for o in ev.initial_state}

    def _show(self, i: int, sim_ns: int, shown: bool) -> None:
        """Draw body ``i`` from ``sim_ns`` on, or clear it (parked: not made yet, or cut)."""
        name = self._bodies[i]
        path = f"{self._body_path(name)}/{SHAPE}"
        self.at(sim_ns)
        if not shown:
            self.rec.log(path, rr.Clear(recursive=False))
            return
        parts = self._drawn.get(name)
        if parts is None:  # built once a body: a body shown again is logged the same archetypes
            parts = self._drawn[name] = self._drawing(name)
        self.rec.log(path, *parts)

    def _drawing(self, name: str) -> list[Any]:
        """The archetypes that draw body ``name``: its geoms and, when it carries one, its label."""
        parts: list[Any] = _shapes(self._prims.get(name, []))
        b = self._labels.get(name)
        if b is not None:
            parts.append(
                rr.Points3D(
                    [D.label_anchor(b)],
                    radii=[LABEL_POINT_RADIUS],
                    colors=[[round(c * 255) for c in D.label_rgb(b.rgba)]],
                    labels=[D.body_label(b)],
                    show_labels=True,
                )
            )
        return parts

    def _body_path(self, name: str) -> str:
        return f"{L.ENTITY_SCENE}/{entity_part(name)}"

    def on_task_tree(self, ev: TaskTreeReady) -> None:
        """A new plan: every FU to come, the window at its first FU, lanes for what it makes."""
        self._tree, self._plan = ev, TV.fu_plan(ev.tree)
        self._status = ["pending"] * len(ev.tree["units"])
        self._notes, self._current = {}, 0
        if ev.revision == 0:
            self._failed = ""
        made = TV.made_labels(ev.tree)
        for label in TV.plan_labels(ev.tree):  # the plan's objects: their state at t = 0
            o = self._initial.get(label)
            if label not in self._lanes and (o is not None or label in made):
                state = state_text(o) if o is not None else NOT_MADE
                self.later(self._lane_path(label), 0, {"StateChange": {"state": state}})
        self.at(self.now_ns)
        self._log_plan(with_row=ev)

    def _log_plan(self, with_row: TaskTreeReady | None = None) -> None:
        """The window of FUs around the current one and the marked plan, at the current time."""
        if self._tree is None or self._plan is None:
            return
        if self._plan.labels:
            failed = self._failed if self._tree.revision else ""
            g = TV.window_graph(self._plan, self._current, self._status, failed)
            self.rec.log(
                L.ENTITY_TREE_GRAPH,
                rr.GraphNodes(
                    g.ids, labels=g.labels, colors=g.colors, positions=g.positions, show_labels=True
                ),
                rr.GraphEdges(g.edges, graph_type="directed"),
            )
        doc = rr.TextDocument(
            TV.plan_markdown(
                self._tree, self._status, self._notes, self._failed if self._tree.revision else ""
            ),
            media_type=rr.MediaType.MARKDOWN,
        )
        if with_row is not None:
            self.rec.log(L.ENTITY_TREE_DOC, doc, self.event_row(with_row))
        else:
            self.rec.log(L.ENTITY_TREE_DOC, doc)

    def _set_status(self, plan_index: int, status: str, sim_ns: int) -> None:
        if 0 <= plan_index < len(self._status):
            self._status[plan_index] = status
            self._current = plan_index
            self.at(sim_ns)
            self._log_plan()

    def on_fu_started(self, ev: FUStarted) -> None:
        name, fields = self.event_fields(ev)
        state = f"{ev.index}: {ev.motion}"
        if self._zero and self._zero_at == ev.sim_ns:  # the 0-second FUs just before: named here
            state += f"  (before it, 0 s: {', '.join(self._zero)})"
        self._zero = []
        self.later(L.ENTITY_FU_CURRENT, ev.sim_ns, {"StateChange": {"state": state}, name: fields})
        self._fu_plan_index = ev.plan_index
        self._set_status(ev.plan_index, "running", ev.sim_ns)

    def on_fu_attempt(self, ev: FUAttempt) -> None:
        self.now_ns = max(self.now_ns, ev.sim_ns_end)
        text = f"FU {ev.index} {ev.motion} #{ev.attempt + 1} {ev.outcome}: {ev.why}"
        level = "INFO" if ev.outcome == "succeeded" else "WARN"
        name, fields = self.event_fields(ev)
        self.later(
            L.ENTITY_FU_ATTEMPTS,
            ev.sim_ns_end,
            {"TextLog": {"text": text, "level": level}, name: fields},
        )

    def on_fu_finished(self, ev: FUFinished) -> None:
        tries = "attempt" if ev.attempts == 1 else "attempts"
        ok = ev.outcome == "succeeded"
        line = {
            "text": f"FU {ev.index} {ev.motion}: {ev.outcome} after {ev.attempts} {tries}",  # why: attempts
            "level": "INFO" if ok else "WARN",
        }
        name, fields = self.event_fields(ev)
        self.later(L.ENTITY_FU, ev.sim_ns, {"TextLog": line, name: fields})
        mark = "✓" if ok else "✗"
        if ev.sim_duration_ns == 0:  # no segment of its own: the next FU's lane names it
            self._zero.append(f"{ev.index} {ev.motion} {mark}")
            self._zero_at = ev.sim_ns
        else:
            self._zero = []
            self.later(L.ENTITY_FU_CURRENT, ev.sim_ns, {"StateChange": {"state": ""}})  # "" = no FU
        self._fu_indexes.append(ev.index)
        self._fu_seconds.append(ev.sim_duration_ns / 1e9)
        self._fu_failed.append(not ok)
        self.at(ev.sim_ns)
        self._log_bars()
        k = self._fu_plan_index
        if not ok:
            self._notes[k] = ev.why
            self._failed = f"FAILED {ev.index}: {ev.motion}"
        self._set_status(k, "succeeded" if ok else "failed", ev.sim_ns)
        self._send_buffered()
        self.flush_bounded()  # the FU is in the file: a killed run keeps every finished FU

    def _log_bars(self) -> None:
        """Simulated seconds per finished FU: succeeded ones in one chart, failed ones (red) in another
        on the same axes."""
        secs = np.asarray(self._fu_seconds, dtype=np.float64)
        idx = np.asarray(self._fu_indexes, dtype=np.int64)
        failed = np.asarray(self._fu_failed, dtype=bool)
        for entity, rows, color in (
            (L.ENTITY_TIMING_BARS, ~failed, TV.STATUS_COLOR["succeeded"]),
            (L.ENTITY_TIMING_FAILED, failed, TV.STATUS_COLOR["failed"]),
        ):
            if rows.any():
                self.rec.log(entity, rr.BarChart(secs[rows], abscissa=idx[rows], color=color))

    def on_state_transition(self, ev: StateTransition) -> None:
        before = state_text(ev.before) if ev.before else "∅"
        after = state_text(ev.after) if ev.after else "consumed"
        line = f"FU {ev.index} {ev.label}: {before} → {after}"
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

    def _visibility(self, ev: PoseBatch) -> None:
        """Each body drawn from the sample where it is in the scene (centre above ``park_z``) and
        cleared from the sample where it is parked; the first batch also aims the Scene view."""
        inside = np.asarray(ev.positions)[:, :, 2] >= self._park_z
        first = self._shown is None
        prev = self._shown if self._shown is not None else np.zeros(inside.shape[1], dtype=bool)
        flips = np.vstack([prev, inside])
        flips = flips[1:] != flips[:-1]  # (T, N): body i enters or leaves the scene at sample r
        if first:
            flips[0] &= inside[0]  # a body parked at the first sample: nothing to clear
        sim = ev.sim_ns.tolist()
        for i, r in zip(*np.nonzero(flips.T), strict=True):  # body by body, each in time order
            self._show(int(i), int(sim[r]), bool(inside[r, i]))
        self._shown = inside[-1].copy()
        if not self._eye_sent and self._table is not None and self._table.name in self._bodies:
            c = np.asarray(ev.positions)[0, self._bodies.index(self._table.name)]
            eye = table_eye(
                (float(c[0]), float(c[1]), float(c[2])), (self._table.size[0], self._table.size[1])
            )
            self.rec.send_blueprint(default_blueprint(camera=self._camera, eye=eye), make_active=True)
            self._eye_sent = True

    def on_pose_batch(self, ev: PoseBatch) -> None:
        """Buffer, per body, the samples where it moved; sent as columns when the FU finishes.

        Rerun shows the latest transform at any time, so a resting body's repeated poses add
        nothing. One ``send_columns`` per body and FU (instead of one per body and batch, or a
        ``log`` per sample) keeps the sink's cost small next to the simulation.
        """
        if len(ev.sim_ns) == 0:
            return
        self._visibility(ev)
        changed, self._last_pose = pose_changes(self._last_pose, ev.positions, ev.quats_xyzw)
        sim = np.asarray(ev.sim_ns, dtype=np.int64)
        for i in np.flatnonzero(changed.any(axis=0)).tolist():
            rows = np.flatnonzero(changed[:, i])
            vals = pose_values(ev.positions, ev.quats_xyzw, rows, i).astype(np.float32)
            self._poses.setdefault(i, []).append((sim[rows], vals))
        self.now_ns = max(self.now_ns, int(sim[-1]))

    def later(self, entity: str, sim_ns: int, row: Rows) -> None:
        """Buffer one row at ``entity`` — ``{archetype name: fields}`` — to be sent with the others
        when the FU finishes (one ``send_columns`` per entity and set of archetypes)."""
        self._later.setdefault(entity, []).append((int(sim_ns), row))

    def _send_buffered(self) -> None:
        """The buffered rows, one ``send_columns`` per entity and row shape."""
        self._send_poses()
        self._send_later()

    def _send_poses(self) -> None:
        """Each moved body's buffered poses, one ``send_columns`` per body. The Transform3D columns
        of every body are built by one ``Transform3D.columns`` call and each body is sent its rows of
        them (:class:`_RowsOf`, a zero-copy Arrow slice): the same columns as one call per body."""
        if not self._poses:
            return
        bodies = sorted(self._poses)
        sims, vals = [], []
        for i in bodies:
            sim, val = (np.concatenate(x) for x in zip(*self._poses[i], strict=True))
            sims.append(sim)
            vals.append(val)
        every = np.concatenate(vals)
        columns = [
            (c.component_descriptor(), c.as_arrow_array())
            for c in rr.Transform3D.columns(translation=every[:, :3], quaternion=every[:, 3:])
        ]
        start = 0
        for i, sim in zip(bodies, sims, strict=True):
            n = len(sim)
            self.rec.send_columns(
                self._body_path(self._bodies[i]),
                indexes=_time_columns(sim),
                columns=[_RowsOf(d, a.slice(start, n)) for d, a in columns],
            )
            start += n
        self._poses.clear()

    def _send_later(self) -> None:
        """The buffered event rows and state changes, one ``send_columns`` per entity and row shape."""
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
        if self._zero:  # 0-second FUs at the end: the lane's last state names them
            self.later(
                L.ENTITY_FU_CURRENT,
                self._zero_at,
                {"StateChange": {"state": "0 s: " + ", ".join(self._zero)}},
            )
            self._zero = []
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


def _shapes(prims: list[D.Prim]) -> list[Any]:
    """Rerun archetypes for drawn geoms: one batch per shape (sizes as MuJoCo's, solid fill)."""
    out: list[Any] = []
    style: dict[str, Any] = {"fill_mode": "solid", "show_labels": False}
    for shape in ("box", "ellipsoid", "cylinder", "capsule"):
        ps = [p for p in prims if p.shape == shape]
        if not ps:
            continue
        centers = [p.center for p in ps]
        quats = [rr.Quaternion(xyzw=p.quat_xyzw) for p in ps]
        colors = [[round(c * 255) for c in p.rgba] for p in ps]
        if shape in ("box", "ellipsoid"):  # the same fields: half sizes along the geom's axes
            kind = rr.Boxes3D if shape == "box" else rr.Ellipsoids3D
            halves = [p.half for p in ps]
            out.append(kind(half_sizes=halves, centers=centers, quaternions=quats, colors=colors, **style))
        elif shape == "cylinder":
            out.append(
                rr.Cylinders3D(
                    lengths=[2 * p.half[2] for p in ps],
                    radii=[p.half[0] for p in ps],
                    centers=centers,
                    quaternions=quats,
                    colors=colors,
                    **style,
                )
            )
        else:  # Rerun's capsule starts at its translation and runs along +z: from MuJoCo's centre
            out.append(
                rr.Capsules3D(
                    lengths=[2 * p.half[2] for p in ps],
                    radii=[p.half[0] for p in ps],
                    translations=[_capsule_base(p) for p in ps],
                    quaternions=quats,
                    colors=colors,
                )
            )
    return out


def _capsule_base(p: D.Prim) -> tuple[float, float, float]:
    x, y, z, w = p.quat_xyzw
    h = p.half[2]
    axis = (2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y))  # the rotated +z
    return (p.center[0] - h * axis[0], p.center[1] - h * axis[1], p.center[2] - h * axis[2])


class _RowsOf:
    """A component column given as its descriptor and Arrow array (the ``ComponentBatchLike`` pair
    ``send_columns`` reads): some rows of a column built for several entities at once."""

    __slots__ = ("array", "descriptor")

    def __init__(self, descriptor: Any, array: Any) -> None:
        self.descriptor, self.array = descriptor, array

    def component_descriptor(self) -> Any:
        return self.descriptor

    def as_arrow_array(self) -> Any:
        return self.array


def _time_columns(sim_ns: np.ndarray) -> list[rr.TimeColumn]:
    return [rr.TimeColumn(TIMELINE_SIM, duration=sim_ns.astype("timedelta64[ns]"))]
