"""Read a recording (.mcap or .rrd) back into one in-memory form, :class:`Recording`.

MCAP files are read in one sequential, non-seeking pass (``mcap.stream_reader.StreamReader``), in
file order, which is the order the executor emitted the events. A file that ends early (a killed
run) or breaks in the middle yields everything before the damage: the result says
``truncated``/``error`` and how many messages were recovered, instead of raising. Message bodies
of the ``foon.*`` channels are ``Event.to_dict()`` JSON (see :mod:`executor.record.layout`); the
``/tf`` pose messages are kept as raw bytes and decoded only when :meth:`Recording.poses` is asked
for, so a timeline replay does not pay for them.

:func:`events_from_recording` turns a recording back into typed :mod:`executor.events` events
(poses regrouped into :class:`PoseBatch` runs, log lines into :class:`LogMessage`), which is what
``foon replay --to-rrd`` feeds to the Rerun sink.
"""

from __future__ import annotations

import base64
import json
import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from executor import events as E
from executor.record import layout as L
from foon.errors import FoonError
from foon.model import FoonObject

EVENT_TOPICS = frozenset(
    {
        L.TOPIC_RUN,
        L.TOPIC_SCENE,
        L.TOPIC_TASK_TREE,
        L.TOPIC_FU,
        L.TOPIC_STATE,
        L.TOPIC_REPLAN,
        L.TOPIC_SUMMARY,
    }
)
LEVEL_NAMES = {1: "debug", 2: "info", 3: "warning", 4: "error", 5: "fatal"}


@dataclass(frozen=True, slots=True)
class RawMessage:
    """One recorded message, undecoded."""

    topic: str
    schema: str
    log_time: int
    sequence: int
    data: bytes
    pos: int = 0  # position among all messages of the file (0-based, file order)


@dataclass(frozen=True)
class FURecord:
    """Everything recorded about one executed FU."""

    index: int
    started: dict[str, Any]
    attempts: tuple[dict[str, Any], ...]
    finished: dict[str, Any] | None
    transitions: tuple[dict[str, Any], ...]

    @property
    def outcome(self) -> str:
        return self.finished["outcome"] if self.finished else "unfinished"


@dataclass(frozen=True)
class PoseTrack:
    """All recorded pose samples: ``positions`` (T, N, 3), ``quats_xyzw`` (T, N, 4), ``sim_ns`` (T,)."""

    bodies: tuple[str, ...]
    sim_ns: np.ndarray
    positions: np.ndarray
    quats_xyzw: np.ndarray


@dataclass(frozen=True)
class Recording:
    path: str
    format: str  # "mcap" | "rrd"
    events: tuple[dict[str, Any], ...]  # foon.* event bodies in recorded order (each has "type")
    event_times: tuple[int, ...]  # log_time of each of ``events`` (MCAP); sim_ns for .rrd
    event_pos: tuple[int, ...] = ()  # file position of each of ``events``
    topics: tuple[str, ...] = ()  # the topic of every message, in file order
    logs: tuple[RawMessage, ...] = ()
    tf: tuple[RawMessage, ...] = ()
    camera: tuple[RawMessage, ...] = ()
    timings: tuple[dict[str, Any], ...] = ()
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    attachments: dict[str, bytes] = field(default_factory=dict)
    schemas: dict[str, bytes] = field(default_factory=dict)  # schema name -> schema data
    order: tuple[RawMessage, ...] = ()  # every message in file order (``keep_raw=True`` only)
    messages: int = 0  # messages read
    complete: bool = True  # the file ended properly (MCAP footer / .rrd footer)
    error: str | None = None  # what stopped the read, when it stopped early
    statistics: dict[str, Any] | None = None  # MCAP summary statistics, when present

    # -- typed views ------------------------------------------------------------------------
    @property
    def truncated(self) -> bool:
        return not self.complete

    def of_type(self, kind: str) -> list[dict[str, Any]]:
        return [e for e in self.events if e["type"] == kind]

    @property
    def header(self) -> dict[str, Any] | None:
        return next((e for e in self.events if e["type"] == E.RunStarted.kind), None)

    @property
    def scene(self) -> dict[str, Any] | None:
        return next((e for e in self.events if e["type"] == E.SceneBuilt.kind), None)

    @property
    def summary(self) -> dict[str, Any] | None:
        return next((e for e in self.events if e["type"] == E.RunFinished.kind), None)

    @property
    def task_trees(self) -> list[dict[str, Any]]:
        return self.of_type(E.TaskTreeReady.kind)

    @property
    def transitions(self) -> list[dict[str, Any]]:
        return self.of_type(E.StateTransition.kind)

    @property
    def replans(self) -> list[dict[str, Any]]:
        return self.of_type(E.Replanned.kind)

    def fus(self) -> list[FURecord]:
        """One record per ``fu_started``, with its attempts, finish and state transitions."""
        order: list[int] = []
        parts: dict[int, dict[str, Any]] = {}
        for e in self.events:
            t = e["type"]
            if t == E.FUStarted.kind:
                idx = e["index"]
                order.append(idx)
                parts[idx] = {"started": e, "attempts": [], "finished": None, "transitions": []}
            elif t in (E.FUAttempt.kind, E.FUFinished.kind, E.StateTransition.kind):
                p = parts.get(e["index"])
                if p is None:
                    continue
                if t == E.FUAttempt.kind:
                    p["attempts"].append(e)
                elif t == E.FUFinished.kind:
                    p["finished"] = e
                else:
                    p["transitions"].append(e)
        return [
            FURecord(i, p["started"], tuple(p["attempts"]), p["finished"], tuple(p["transitions"]))
            for i, p in ((i, parts[i]) for i in order)
        ]

    def status_line(self) -> str:
        if self.complete and self.error is None:
            return f"complete, {self.messages} messages"
        what = "truncated" if not self.complete else "damaged"
        return f"{what}, {self.messages} recovered ({self.error})"

    def comparable_meta(self) -> dict[str, Any]:
        """Fields ``foon diff`` compares between runs (no ids, paths or wall-clock)."""
        out: dict[str, Any] = {}
        h = self.header
        if h is not None:
            out["method"] = h.get("method")
            out["semantics"] = h.get("semantics")
            out["goal"] = FoonObject.from_dict(h["goal"]).describe() if h.get("goal") else None
            out["seed"] = h.get("seed")
            out["settings"] = h.get("settings")
            out["inputs"] = sorted(f"{i['role']} {i['sha256']}" for i in h.get("inputs", ()))
        s = self.summary
        if s is not None:
            for k in (
                "status",
                "reason",
                "fus_executed",
                "fus_succeeded",
                "attempts",
                "replans",
                "sim_ns",
                "steps",
                "goal_made",
            ):
                out[k] = s.get(k)
            out["final_state"] = sorted(FoonObject.from_dict(o).describe() for o in s.get("final_state", ()))
        out["truncated"] = self.truncated
        return out

    def poses(self) -> PoseTrack | None:
        """Decode the ``/tf`` messages into arrays (None when the recording has none)."""
        if not self.tf:
            return None
        names: tuple[str, ...] | None = None
        times = np.empty(len(self.tf), dtype=np.int64)
        pos: list[list[tuple[float, float, float]]] = []
        quat: list[list[tuple[float, float, float, float]]] = []
        for k, m in enumerate(self.tf):
            tfs = json.loads(m.data)["transforms"]
            if names is None:
                names = tuple(t["child_frame_id"] for t in tfs)
            times[k] = m.log_time
            pos.append([(t["translation"]["x"], t["translation"]["y"], t["translation"]["z"]) for t in tfs])
            quat.append(
                [
                    (t["rotation"]["x"], t["rotation"]["y"], t["rotation"]["z"], t["rotation"]["w"])
                    for t in tfs
                ]
            )
        return PoseTrack(
            names or (), times, np.asarray(pos, dtype=np.float64), np.asarray(quat, dtype=np.float64)
        )


# -- MCAP -----------------------------------------------------------------------------------------
def read_mcap(path: str | Path, *, validate_crcs: bool = False, keep_raw: bool = False) -> Recording:
    """Read an MCAP recording in one non-seeking pass; damage ends the read, it does not raise.

    ``keep_raw`` also keeps every message in file order (``Recording.order``), for the audit.
    Raises :class:`FoonError` only when the file is not an MCAP at all.
    """
    from mcap.exceptions import InvalidMagic
    from mcap.records import Attachment, Channel, Footer, Message, Metadata, Schema, Statistics
    from mcap.stream_reader import StreamReader

    p = Path(path)
    name = str(path)
    if p.is_dir():
        raise FoonError("is a directory, not a recording", name)
    try:
        f = p.open("rb")
    except FileNotFoundError:
        raise FoonError("no such file", name) from None
    events: list[dict[str, Any]] = []
    times: list[int] = []
    positions: list[int] = []
    topics: list[str] = []
    logs: list[RawMessage] = []
    tf: list[RawMessage] = []
    camera: list[RawMessage] = []
    timings: list[dict[str, Any]] = []
    order: list[RawMessage] = []
    metadata: dict[str, dict[str, str]] = {}
    attachments: dict[str, bytes] = {}
    schema_names: dict[int, str] = {}
    schema_data: dict[str, bytes] = {}
    channels: dict[int, tuple[str, str]] = {}
    stats: dict[str, Any] | None = None
    complete = False
    error: str | None = None
    count = 0
    loads = json.loads
    with f:
        reader = StreamReader(f, validate_crcs=validate_crcs)
        try:
            for rec in reader.records:
                if type(rec) is Message:
                    topic, sname = channels[rec.channel_id]
                    pos = count
                    count += 1
                    topics.append(topic)
                    raw = None
                    if keep_raw:
                        raw = RawMessage(topic, sname, rec.log_time, rec.sequence, rec.data, pos)
                        order.append(raw)
                    if topic in EVENT_TOPICS:
                        events.append(loads(rec.data))
                        times.append(rec.log_time)
                        positions.append(pos)
                    elif topic == L.TOPIC_TIMING:
                        timings.append(loads(rec.data))
                    else:
                        raw = raw or RawMessage(topic, sname, rec.log_time, rec.sequence, rec.data, pos)
                        if topic == L.TOPIC_TF:
                            tf.append(raw)
                        elif topic == L.TOPIC_LOG:
                            logs.append(raw)
                        elif topic == L.TOPIC_CAMERA:
                            camera.append(raw)
                elif isinstance(rec, Channel):
                    channels[rec.id] = (rec.topic, schema_names.get(rec.schema_id, ""))
                elif isinstance(rec, Schema):
                    schema_names[rec.id] = rec.name
                    schema_data.setdefault(rec.name, rec.data)
                elif isinstance(rec, Metadata):
                    metadata[rec.name] = dict(rec.metadata)
                elif isinstance(rec, Attachment):
                    attachments[rec.name] = rec.data
                elif isinstance(rec, Statistics):
                    stats = {
                        "message_count": rec.message_count,
                        "channel_message_counts": dict(rec.channel_message_counts),
                    }
                elif isinstance(rec, Footer):
                    complete = True
        except InvalidMagic as e:
            if count == 0 and not channels:
                raise FoonError(f"not an MCAP file ({e})", name) from None
            error = f"bad magic: {e}"
        except Exception as e:  # any decoding failure of a damaged file ends the read
            error = _describe_error(e)
    return Recording(
        path=name,
        format="mcap",
        events=tuple(events),
        event_times=tuple(times),
        event_pos=tuple(positions),
        topics=tuple(topics),
        logs=tuple(logs),
        tf=tuple(tf),
        camera=tuple(camera),
        timings=tuple(timings),
        metadata=metadata,
        attachments=attachments,
        schemas=schema_data,
        order=tuple(order),
        messages=count,
        complete=complete and error is None,
        error=error,
        statistics=stats,
    )


def _describe_error(e: BaseException) -> str:
    from mcap.exceptions import EndOfFile

    if isinstance(e, (EndOfFile, struct.error, EOFError)):
        return "unexpected end of file"
    text = str(e) or type(e).__name__
    return f"{type(e).__name__}: {text}"


# -- any recording ------------------------------------------------------------------------------
def read_recording(path: str | Path, **kw: Any) -> Recording:
    """A .mcap or .rrd file (by suffix), or a run directory (its ``run.mcap``, else ``run.rrd``)."""
    p = Path(path)
    if p.is_dir():
        for fname in (L.RUN_MCAP, L.RUN_RRD):
            if (p / fname).is_file():
                return read_recording(p / fname, **kw)
        raise FoonError(f"no {L.RUN_MCAP} or {L.RUN_RRD} in this directory", str(p))
    suffix = p.suffix.lower()
    if suffix == ".mcap":
        return read_mcap(p, **kw)
    if suffix == ".rrd":
        from executor.record.read_rrd import read_rrd

        return read_rrd(p)
    raise FoonError("not a recording (expected .mcap or .rrd)", str(p))


# -- back to typed events ---------------------------------------------------------------------
def event_from_dict(d: dict[str, Any]) -> E.Event:
    """The typed event of one recorded body (wall-clock fields left out take their defaults)."""
    kind = d.get("type")
    cls = E.EVENT_TYPES.get(kind)  # type: ignore[arg-type]
    if cls is None or cls in (E.PoseBatch, E.CameraFrame):
        raise FoonError(f"not a recorded event type: {kind!r}")
    kw: dict[str, Any] = {}
    for f in E.dataclasses.fields(cls):
        if f.name not in d:
            continue
        v = d[f.name]
        if f.name == "inputs" and cls is E.RunStarted:
            v = tuple(E.InputFile(**x) for x in v)
        elif f.name == "bodies":
            v = tuple(
                E.BodyInfo(**{**b, "size": tuple(b["size"]), "rgba": tuple(b["rgba"])})  # type: ignore[arg-type]
                for b in v
            )
        elif isinstance(v, list):
            v = tuple(v)
        kw[f.name] = v
    return cls(**kw)


DERIVED_LOG_AFTER = frozenset({L.TOPIC_TIMING, L.TOPIC_REPLAN, L.TOPIC_SUMMARY})


def executor_logs(rec: Recording) -> list[RawMessage]:
    """The ``/log`` lines that were executor :class:`LogMessage` events: the MCAP sink adds its own
    line right after each FU's timing, each replan and the summary; those are left out."""
    t = rec.topics
    return [m for m in rec.logs if not (m.pos > 0 and t[m.pos - 1] in DERIVED_LOG_AFTER)]


def events_from_recording(rec: Recording) -> Iterator[E.Event]:
    """The run's events in recorded (file) order: consecutive pose samples regrouped into one
    :class:`PoseBatch`, camera frames and executor log lines where they were recorded.

    What MCAP does not keep is filled in: a pose batch's ``steps`` and a log line's or frame's
    ``step`` are the step of the latest event before them.
    """
    poses = rec.poses()
    tf_index = {m.pos: k for k, m in enumerate(rec.tf)}
    items: list[tuple[int, str, Any]] = [(p, "ev", d) for p, d in zip(rec.event_pos, rec.events, strict=True)]
    items += [(m.pos, "tf", m) for m in rec.tf]
    items += [(m.pos, "cam", m) for m in rec.camera]
    items += [(m.pos, "log", m) for m in executor_logs(rec)]
    items.sort(key=lambda x: x[0])
    step = 0
    pending: list[int] = []

    def flush() -> Iterator[E.Event]:
        if pending and poses is not None:
            sl = np.asarray(pending)
            yield E.PoseBatch(
                sim_ns=poses.sim_ns[sl],
                steps=np.full(len(sl), step, dtype=np.int64),
                positions=poses.positions[sl],
                quats_xyzw=poses.quats_xyzw[sl],
            )
        pending.clear()

    for pos, what, x in items:
        if what == "tf":
            pending.append(tf_index[pos])
            continue
        yield from flush()
        if what == "ev":
            ev = event_from_dict(x)
            step = getattr(ev, "step", step)
            yield ev
        elif what == "cam":
            yield _camera(x, step)
        else:
            d = json.loads(x.data)
            yield E.LogMessage(
                level=LEVEL_NAMES.get(d.get("level", 0), "info"),
                message=d.get("message", ""),
                sim_ns=x.log_time,
                step=step,
            )
    yield from flush()


def _camera(m: RawMessage, step: int) -> E.CameraFrame:
    d = json.loads(m.data)
    jpeg = base64.b64decode(d["data"])
    width = height = 0
    try:
        import io

        from PIL import Image

        with Image.open(io.BytesIO(jpeg)) as im:
            width, height = im.size
    except Exception:  # a damaged frame keeps size 0
        pass
    return E.CameraFrame(sim_ns=m.log_time, step=step, width=width, height=height, jpeg=jpeg)
