"""MCAP sink: every event as JSON on the ``foon.*`` channels, the scene as Foxglove messages.

Layout (topics, schema names, metadata and attachment names) is :mod:`executor.record.layout`.
Messages are JSON (``message_encoding="json"``), schemas are the files in ``schemas/``
(``jsonschema`` encoding), chunks are zstd-compressed with CRCs. ``log_time`` and
``publish_time`` are simulation nanoseconds and ``sequence`` counts messages per channel, so the
same events give a byte-identical file.

The open chunk is ended and the stream flushed after the run header, after each task tree and
after each finished FU, so a run killed at any point leaves a prefix from which every finished FU
can be read with ``mcap.reader.NonSeekingReader`` (``executor.read`` does that).
"""

from __future__ import annotations

import base64
import json
from collections.abc import Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np
import orjson
from mcap.writer import CompressionType

from executor.events import (
    BodyInfo,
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
from executor.record import drawing as D
from executor.record import layout as L
from executor.record.base import Recorder, foxglove_time, pose_changes, pose_values
from executor.record.foxglove_layout import LAYOUT_NAME, MEDIA_TYPE, foxglove_layout, layout_text
from executor.record.mcap_batch import BatchWriter
from executor.record.schemas import SCHEMA_ENCODING, schema_bytes, to_wire

LOG_LEVELS = {"debug": 1, "info": 2, "warning": 3, "error": 4, "fatal": 5}
WORLD_FRAME = "world"
DELETE_ALL = 1  # foxglove.SceneEntityDeletionType ALL: every entity of the topic
LOG_NAME = "foon"
PROFILE = ""  # no ROS profile: plain JSON channels

compact_json = json.JSONEncoder(ensure_ascii=False, separators=(",", ":"), check_circular=False).encode


def tree_attachment_name(revision: int) -> str:
    """``task_tree.foon`` for the first plan, ``task_tree.rev<k>.foon`` for the k-th replan."""
    if revision == 0:
        return L.ATTACHMENT_TREE
    stem, _, ext = L.ATTACHMENT_TREE.rpartition(".")
    return f"{stem}.rev{revision}.{ext}"


class McapSink(Recorder):
    """Writes one run to ``out`` (a path or a binary stream it does not close)."""

    def __init__(
        self,
        out: str | Path | IO[bytes],
        *,
        wall_clock: bool = False,
        chunk_size: int = 1 << 20,
        compression: CompressionType = CompressionType.ZSTD,
    ) -> None:
        super().__init__(wall_clock=wall_clock)
        if isinstance(out, (str, Path)):
            self._stream: IO[bytes] = open(out, "wb")  # noqa: SIM115 - closed in close()
            self._owns = True
        else:
            self._stream, self._owns = out, False
        self._writer = BatchWriter(
            self._stream,
            chunk_size=chunk_size,
            compression=compression,
            enable_crcs=True,
            enable_data_crcs=True,
        )
        self._writer.start(profile=PROFILE, library="foon")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._seq: dict[int, int] = {}
        self._bodies: tuple[str, ...] = ()
        self._scene: SceneBuilt | None = None
        self._first_pose: dict[str, list[float]] = {}
        self._park_z = -np.inf
        self._shown: np.ndarray | None = None  # per body: drawn by the last /scene message
        self._camera = False
        self._tf: TfEncoder | None = None
        self._entities: tuple[SceneBuilt, SceneEntities] | None = None  # the scene's, built once
        self._closed = False
        self.layout: dict[str, Any] | None = None  # the Foxglove layout, once the file is closed

    # -- low level --------------------------------------------------------------------------
    def _channel(self, topic: str) -> int:
        cid = self._channels.get(topic)
        if cid is None:
            name = L.SCHEMAS[topic]
            sid = self._schemas.get(name)
            if sid is None:
                sid = self._schemas[name] = self._writer.register_schema(
                    name, SCHEMA_ENCODING, schema_bytes(name)
                )
            cid = self._channels[topic] = self._writer.register_channel(topic, "json", sid)
            self._seq[cid] = 0
        return cid

    def write(self, topic: str, log_time: int, data: dict[str, Any]) -> None:
        """Add one JSON message on ``topic`` at simulation time ``log_time`` (ns), in its wire form
        (the nullable fields of its schema left out when null, :func:`to_wire`)."""
        self.write_encoded(topic, log_time, compact_json(to_wire(L.SCHEMAS[topic], data)).encode())

    def write_encoded(self, topic: str, log_time: int, data: bytes) -> None:
        cid = self._channel(topic)
        seq = self._seq[cid]
        self._seq[cid] = seq + 1
        self._writer.add_message(cid, int(log_time), data, int(log_time), seq)

    def write_encoded_many(self, topic: str, times: Sequence[int], datas: Sequence[bytes]) -> None:
        """:meth:`write_encoded` of each ``(times[i], datas[i])`` in order, in one call (none: the
        channel is not registered, as by no call)."""
        if not times:
            return
        cid = self._channel(topic)
        self._seq[cid] = self._writer.add_messages(cid, times, datas, self._seq[cid])

    def end_chunk(self) -> None:
        """End the open chunk and flush it to the file (a killed run keeps everything so far)."""
        self._writer.flush()

    def log_line(self, level: str, message: str, t_ns: int) -> None:
        self.write(
            L.TOPIC_LOG,
            t_ns,
            {
                "timestamp": foxglove_time(t_ns),
                "level": LOG_LEVELS.get(level, 0),
                "message": message,
                "name": LOG_NAME,
                "file": "",
                "line": 0,
            },
        )

    # -- events -----------------------------------------------------------------------------
    def on_run_started(self, ev: RunStarted) -> None:
        body = self.body(ev)
        self._writer.add_metadata(L.METADATA_RUN, run_metadata(body))
        self._writer.add_metadata(L.METADATA_INPUTS, {f"{i.role}:{i.path}": i.sha256 for i in ev.inputs})
        self.write(L.TOPIC_RUN, 0, body)
        self.end_chunk()

    def on_scene_built(self, ev: SceneBuilt) -> None:
        self._bodies = tuple(b.name for b in ev.bodies)
        self._scene = ev
        self._park_z = float(ev.park_z)
        self._shown = None
        self.write(L.TOPIC_SCENE, self.now_ns, self.body(ev))
        self.write(L.TOPIC_SCENE3D, self.now_ns, scene_update(ev, self.now_ns))  # every geom

    def on_task_tree(self, ev: TaskTreeReady) -> None:
        self.write(L.TOPIC_TASK_TREE, self.now_ns, self.body(ev))
        self._writer.add_attachment(
            0, self.now_ns, tree_attachment_name(ev.revision), "text/plain", ev.foon_text.encode()
        )
        self.end_chunk()

    def on_fu_started(self, ev: FUStarted) -> None:
        self.write(L.TOPIC_FU, ev.sim_ns, self.body(ev))
        if self._tf is not None:
            self._tf.key_frame()

    def on_fu_attempt(self, ev: FUAttempt) -> None:
        self.now_ns = max(self.now_ns, ev.sim_ns_end)
        self.write(L.TOPIC_FU, ev.sim_ns_end, self.body(ev))

    def on_fu_finished(self, ev: FUFinished) -> None:
        self.write(L.TOPIC_FU, ev.sim_ns, self.body(ev))
        self.write(L.TOPIC_TIMING, ev.sim_ns, timing(ev, self.wall_clock))
        tries = "attempt" if ev.attempts == 1 else "attempts"
        self.log_line(
            "info" if ev.outcome == "succeeded" else "warning",
            f"FU {ev.index} {ev.motion}: {ev.outcome} after {ev.attempts} {tries} ({ev.why})",
            ev.sim_ns,
        )
        self.end_chunk()

    def on_state_transition(self, ev: StateTransition) -> None:
        self.write(L.TOPIC_STATE, ev.sim_ns, self.body(ev))

    def on_replan(self, ev: Replanned) -> None:
        self.write(L.TOPIC_REPLAN, ev.sim_ns, self.body(ev))
        self.log_line("warning", f"replan {ev.number}: {ev.reason}", ev.sim_ns)

    def on_pose_batch(self, ev: PoseBatch) -> None:
        """One ``foxglove.FrameTransforms`` per pose sample, holding the bodies whose pose changed.

        Key frames hold every body: the run's first sample (t = 0), the first after each FU start,
        and then the first sample a simulated second (:data:`KEY_FRAME_NS`) or more after the last key
        frame, so a viewer that seeks anywhere without preloading has the whole scene within 1 s and
        one pose-sample period (a second is not a whole number of 3 ms steps). A body left out of a sample
        rests where the last message put it, which is how a transform tree reads ``/tf``. A sample
        where nothing moved is an empty message, so every sample keeps its time.

        At a sample where a body enters or leaves the scene (:meth:`_scene_changes`), a ``/scene``
        message comes first, so objects not made yet (or cut) are not drawn on the parking shelf.
        """
        if len(ev.sim_ns) == 0:
            return
        times = ev.sim_ns.tolist()
        if not self._first_pose and len(self._bodies) == ev.positions.shape[1]:
            self._first_pose = dict(zip(self._bodies, ev.positions[0].tolist(), strict=True))
        scenes = self._scene_changes(ev)
        if np.isfinite(ev.positions).all() and np.isfinite(ev.quats_xyzw).all():
            encoded = self._tf_encoder().encode(ev.sim_ns, ev.positions, ev.quats_xyzw)
            cuts = [*sorted(scenes), len(times)]
            start = 0
            for k in cuts:  # the /tf messages up to a /scene message, then the /scene message
                self.write_encoded_many(L.TOPIC_TF, times[start:k], encoded[start:k])
                if k < len(times):
                    self.write(L.TOPIC_SCENE3D, times[k], scenes[k])
                start = k
        else:  # not JSON numbers: let the encoder say so (NaN), every body, same shape
            self._tf = None
            for k, t in enumerate(times):
                if k in scenes:
                    self.write(L.TOPIC_SCENE3D, t, scenes[k])
                self.write(
                    L.TOPIC_TF, t, frame_transforms(self._bodies, t, ev.positions[k], ev.quats_xyzw[k])
                )
        self.now_ns = max(self.now_ns, times[-1])

    def _scene_changes(self, ev: PoseBatch) -> dict[int, dict[str, Any]]:
        """The ``/scene`` message of each sample of ``ev`` where the set of bodies in the scene
        (centre at or above ``park_z``, as the Rerun sink draws them) changes: every entity deleted,
        then the static geoms and the bodies in the scene drawn, so the message alone is the scene
        (Foxglove redraws a seek from the last message of the topic). The first message of the run
        draws every body; a scene with nothing parked adds none."""
        if self._scene is None or ev.positions.shape[1] != len(self._bodies):
            return {}
        inside = np.asarray(ev.positions)[:, :, 2] >= self._park_z
        prev = self._shown if self._shown is not None else np.ones(inside.shape[1], dtype=bool)
        col = np.vstack([prev, inside])
        rows = np.flatnonzero((col[1:] != col[:-1]).any(axis=1))
        self._shown = inside[-1].copy()
        t = ev.sim_ns
        if rows.size and (self._entities is None or self._entities[0] is not self._scene):
            self._entities = (self._scene, SceneEntities(self._scene))
        draw = self._entities[1].update if self._entities is not None else None
        return {int(r): draw(int(t[r]), shown=inside[r].tolist()) for r in rows} if draw else {}

    def _tf_encoder(self) -> TfEncoder:
        if self._tf is None or self._tf.names != self._bodies:
            self._tf = TfEncoder(self._bodies)
        return self._tf

    def on_camera_frame(self, ev: CameraFrame) -> None:
        self._camera = True
        self.write(
            L.TOPIC_CAMERA,
            ev.sim_ns,
            {
                "timestamp": foxglove_time(ev.sim_ns),
                "frame_id": "camera",
                "data": base64.b64encode(ev.jpeg).decode("ascii"),
                "format": "jpeg",
            },
        )

    def on_log(self, ev: LogMessage) -> None:
        self.log_line(ev.level, ev.message, ev.sim_ns)

    def on_run_finished(self, ev: RunFinished) -> None:
        self.write(L.TOPIC_SUMMARY, ev.sim_ns, self.body(ev))
        self.log_line(
            "info" if ev.status == "succeeded" else "error", f"run {ev.status}: {ev.reason}", ev.sim_ns
        )
        self.end_chunk()

    def close(self) -> None:
        """Attach the Foxglove layout (:mod:`executor.record.foxglove_layout`, when the run built its
        scene), write the summary section and footer; close the file if this sink opened it."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._scene is not None:
                self.layout = foxglove_layout(self._scene.bodies, self._first_pose, camera=self._camera)
                data = layout_text(self.layout).encode()
                self._writer.add_attachment(0, self.now_ns, LAYOUT_NAME, MEDIA_TYPE, data)
            self._writer.finish()
            self._stream.flush()
        finally:
            if self._owns:
                self._stream.close()


def frame_transforms(
    names: Sequence[str],
    t_ns: int,
    positions: Any,
    quats_xyzw: Any,
    only: Sequence[bool] | None = None,
) -> dict[str, Any]:
    """The ``foxglove.FrameTransforms`` message of one pose sample (the reference form): every
    body's transform from ``world``, or only those where ``only`` is true."""
    ts = foxglove_time(t_ns)
    return {
        "transforms": [
            {
                "timestamp": ts,
                "parent_frame_id": WORLD_FRAME,
                "child_frame_id": name,
                "translation": {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])},
                "rotation": {"x": float(q[0]), "y": float(q[1]), "z": float(q[2]), "w": float(q[3])},
            }
            for k, (name, p, q) in enumerate(zip(names, positions, quats_xyzw, strict=True))
            if only is None or only[k]
        ]
    }


KEY_FRAME_NS = 1_000_000_000  # the longest stretch of simulated time between two /tf key frames


class TfEncoder:
    """Encodes pose samples as ``/tf`` JSON bytes: per sample, the bodies whose pose changed.

    ``/tf`` is nearly all of a recording's messages, and most bodies rest during most samples.
    A body is written when its pose bits differ from its previous sample's, and every body in
    a key frame: the first sample after construction or :meth:`key_frame`, and the first sample
    at least ``key_every_ns`` after the previous key frame. The floats of a whole batch are
    formatted by one ``orjson.dumps`` of the array (shortest round-trip form) and put into fixed
    templates (names JSON-escaped once); a key frame's resting bodies reuse the piece written at
    their latest move. The output is byte-identical to
    ``orjson.dumps(frame_transforms(..., only=changed))`` (tested). Poses must be finite.
    """

    _POSE = b'"translation":{"x":%b,"y":%b,"z":%b},"rotation":{"x":%b,"y":%b,"z":%b,"w":%b}}'

    def __init__(self, names: Sequence[str], key_every_ns: int = KEY_FRAME_NS) -> None:
        self.names = tuple(names)
        self.key_every_ns = int(key_every_ns)
        self._key_due: int | None = None  # sim time of the next key frame (None: the next sample)
        self._names_json = [orjson.dumps(n) + b"," for n in self.names]
        self._prefix = (
            b'{"timestamp":{"sec":%d,"nsec":%d},"parent_frame_id":'
            + orjson.dumps(WORLD_FRAME).replace(b"%", b"%%")
            + b',"child_frame_id":'
        )
        self._last: np.ndarray | None = None  # (N, 7) bits of the last sample
        self._pieces: list[bytes] = [b""] * len(self.names)  # per body: its piece at its latest move

    def key_frame(self) -> None:
        """Write every body in the next sample."""
        self._last = None
        self._key_due = None

    def encode(self, sim_ns: np.ndarray, positions: np.ndarray, quats_xyzw: np.ndarray) -> list[bytes]:
        """One message per sample of a batch (``positions`` (T, N, 3), ``quats_xyzw`` (T, N, 4))."""
        moved, self._last = pose_changes(self._last, positions, quats_xyzw)
        changed = moved.copy()
        due = self._key_due
        for k, t in enumerate(sim_ns.tolist()):
            if due is None or t >= due:
                changed[k] = True
                due = t + self.key_every_ns
        self._key_due = due
        ks_arr, bodies_arr = np.nonzero(changed)  # (sample, body) pairs written, sample-major
        pieces = self._pieces_of(ks_arr, bodies_arr, moved, positions, quats_xyzw)
        # the pieces of sample k are pieces[ends[k - 1] : ends[k]]
        ends = np.searchsorted(ks_arr, np.arange(1, len(sim_ns) + 1)).tolist()
        head, out, j = self._prefix, [], 0
        for t, e in zip(sim_ns.tolist(), ends, strict=True):
            if e == j:
                out.append(b'{"transforms":[]}')
                continue
            prefix = head % divmod(t, 1_000_000_000)
            out.append(b'{"transforms":[' + prefix + (b"," + prefix).join(pieces[j:e]) + b"]}")
            j = e
        return out

    def _pieces_of(
        self, ks: np.ndarray, bodies: np.ndarray, moved: np.ndarray, positions: np.ndarray, quats: np.ndarray
    ) -> list[bytes]:
        """Each written pair's name and pose (``"name",`` and :data:`_POSE` filled). Only the poses that
        moved are formatted: a key frame writes mostly resting bodies, and a resting body's piece is
        the one of its latest move (in this batch, or kept from an earlier one), the same bytes."""
        mk, mb = np.nonzero(moved)
        names_json = self._names_json
        formatted = pose_tails(pose_values(positions, quats, mk, mb))
        pieces = [names_json[b] + tail for b, tail in zip(mb.tolist(), formatted, strict=True)]
        fresh = np.array(pieces, dtype=object)
        span = len(moved) + 1
        order = np.argsort(mb * span + mk, kind="stable")  # the moves body by body, each in time order
        keys = (mb * span + mk)[order]
        latest = np.searchsorted(keys, bodies * span + ks, side="right") - 1  # each pair's body's last move
        mine = latest >= 0
        mine[mine] = keys[latest[mine]] // span == bodies[mine]
        out = np.empty(len(ks), dtype=object)
        out[mine] = fresh[order[latest[mine]]]
        out[~mine] = [self._pieces[b] for b in bodies[~mine].tolist()]
        if len(keys):
            last = np.flatnonzero(np.append(keys[1:] // span != keys[:-1] // span, True))  # a body's last
            for b, piece in zip((keys[last] // span).tolist(), fresh[order[last]].tolist(), strict=True):
                self._pieces[b] = piece
        return out.tolist()


def pose_tails(values: np.ndarray) -> list[bytes]:
    """The /tf form of each pose row of ``values`` ((M, 7) float64, translation + quaternion xyzw):
    :data:`TfEncoder._POSE` filled with the numbers as ``orjson.dumps`` writes them (the whole
    array formatted by one call, shortest round-trip form)."""
    if not len(values):
        return []
    nums = orjson.dumps(values.ravel(), option=orjson.OPT_SERIALIZE_NUMPY)[1:-1].split(b",")
    pose = TfEncoder._POSE
    return [pose % tuple(nums[i : i + 7]) for i in range(0, len(nums), 7)]


def run_metadata(header: dict[str, Any]) -> dict[str, str]:
    """The ``foon.run`` metadata record: scalar header fields as text, structured ones as JSON."""
    out: dict[str, str] = {}
    for k in ("run_id", "method", "semantics", "seed", "goal", "versions", "settings", "wall_time_start"):
        if k in header:
            v = header[k]
            out[k] = v if isinstance(v, str) else compact_json(v)
    return out


def timing(ev: FUFinished, wall_clock: bool) -> dict[str, Any]:
    d: dict[str, Any] = {
        "type": "timing",
        "index": ev.index,
        "motion": ev.motion,
        "outcome": ev.outcome,
        "attempts": ev.attempts,
        "sim_ns": ev.sim_ns,
        "sim_duration_ns": ev.sim_duration_ns,
        "steps": ev.steps,
    }
    if wall_clock:
        d["wall_s"] = ev.wall_s
    return d


_IDENTITY_ORIENTATION = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
LABEL_FONT_PX = 14.0  # scale-invariant text primitives: pixels


def _pose(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> dict[str, Any]:
    return {"position": {"x": x, "y": y, "z": z}, "orientation": _IDENTITY_ORIENTATION}


def _color(rgba: Sequence[float]) -> dict[str, float]:
    return {"r": float(rgba[0]), "g": float(rgba[1]), "b": float(rgba[2]), "a": float(rgba[3])}


def _prim_pose(p: D.Prim) -> dict[str, Any]:
    x, y, z, w = p.quat_xyzw
    return {
        "position": dict(zip("xyz", p.center, strict=True)),
        "orientation": {"x": x, "y": y, "z": z, "w": w},
    }


def _prim_entries(prims: Sequence[D.Prim]) -> dict[str, list[dict[str, Any]]]:
    """Cubes, spheres and cylinders of drawn geoms (:func:`executor.record.drawing.scene_prims`)."""
    out: dict[str, list[dict[str, Any]]] = {"cubes": [], "spheres": [], "cylinders": []}
    for p in prims:
        hx, hy, hz = p.half
        entry = {
            "pose": _prim_pose(p),
            "size": {"x": 2 * hx, "y": 2 * hy, "z": 2 * hz},
            "color": _color(p.rgba),
        }
        if p.shape == "box":
            out["cubes"].append(entry)
        elif p.shape == "ellipsoid":
            out["spheres"].append(entry)
        else:  # a capsule is drawn as its cylinder part (Foxglove has no capsule primitive)
            out["cylinders"].append({**entry, "bottom_scale": 1.0, "top_scale": 1.0})
    return out


def scene_update(ev: SceneBuilt, t_ns: int, shown: Sequence[bool] | None = None) -> dict[str, Any]:
    """One Foxglove entity per body, drawn in the body's frame (``/tf`` moves it) from the model's
    geoms when the scene lists them (else rebuilt from the body: containers open and translucent),
    one entity in the world frame for static geoms, and a text primitive with the body's label above
    it (the particles of one label are labelled once), see :mod:`executor.record.drawing`.

    With ``shown`` (one flag per body): every entity drawn before is deleted first and only the
    bodies flagged are drawn, so the message replaces the scene."""
    return SceneEntities(ev).update(t_ns, shown)


class SceneEntities:
    """The entities of :func:`scene_update` for one scene, built once: a sink writes a ``/scene``
    message each time a body enters or leaves the scene, and only the time stamps differ."""

    def __init__(self, ev: SceneBuilt) -> None:
        ts = foxglove_time(0)
        prims: dict[str, list[D.Prim]] = {}
        for p in D.scene_prims(ev.bodies, ev.geoms):
            prims.setdefault(p.body, []).append(p)
        self.bodies: list[dict[str, Any]] = []  # per body: its entity less the time stamp
        for b, with_label in zip(ev.bodies, D.labelled(ev.bodies), strict=True):
            label = D.body_label(b)
            metadata = [{"key": "label", "value": label}, {"key": "kind", "value": b.kind}]
            texts = [_label_text(b, label)] if with_label else []
            shapes = _prim_entries(prims.get(b.name, []))
            self.bodies.append(_unstamped(_entity(ts, b.name, b.name, metadata, shapes, texts)))
        static = prims.get("", [])
        self.static = None
        if static:
            metadata = [{"key": "kind", "value": "static"}]
            self.static = _unstamped(_entity(ts, WORLD_FRAME, "static", metadata, _prim_entries(static), []))

    def update(self, t_ns: int, shown: Sequence[bool] | None = None) -> dict[str, Any]:
        """The ``foxglove.SceneUpdate`` at ``t_ns`` (see :func:`scene_update`)."""
        ts = foxglove_time(t_ns)
        flags = [True] * len(self.bodies) if shown is None else list(shown)
        entities = [{"timestamp": ts, **e} for e, on in zip(self.bodies, flags, strict=True) if on]
        if self.static is not None:
            entities.append({"timestamp": ts, **self.static})
        deletions = [] if shown is None else [{"timestamp": ts, "type": DELETE_ALL, "id": ""}]
        return {"deletions": deletions, "entities": entities}


def _unstamped(entity: dict[str, Any]) -> dict[str, Any]:
    """An entity of :func:`_entity` without its leading time stamp (the other keys in their order)."""
    return {k: v for k, v in entity.items() if k != "timestamp"}


def _label_text(b: BodyInfo, label: str) -> dict[str, Any]:
    """The text primitive of a body's label, above it, facing the camera."""
    return {
        "pose": _pose(*D.label_anchor(b)),
        "billboard": True,
        "font_size": LABEL_FONT_PX,
        "scale_invariant": True,
        "color": _color((*D.label_rgb(b.rgba), 1.0)),
        "text": label,
    }


def _entity(
    ts: dict[str, int],
    frame_id: str,
    entity_id: str,
    metadata: list[dict[str, str]],
    shapes: dict[str, list[dict[str, Any]]],
    texts: list[dict[str, Any]],
) -> dict[str, Any]:
    """A ``foxglove.SceneEntity`` locked to ``frame_id``: the cubes, spheres and cylinders of
    :func:`_prim_entries` and ``texts``, no other primitive."""
    return {
        "timestamp": ts,
        "frame_id": frame_id,
        "id": entity_id,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": True,
        "metadata": metadata,
        "arrows": [],
        **shapes,
        "lines": [],
        "triangles": [],
        "texts": texts,
        "models": [],
    }


__all__ = [
    "KEY_FRAME_NS",
    "McapSink",
    "SceneEntities",
    "TfEncoder",
    "frame_transforms",
    "run_metadata",
    "scene_update",
    "timing",
    "tree_attachment_name",
]
