"""Read a recording (.mcap or .rrd) back into one in-memory form, :class:`Recording`.

MCAP files are read in one sequential, non-seeking pass (``mcap.stream_reader.StreamReader``), in
file order, which is the order the executor emitted the events. A file that ends early (a killed
run) or breaks in the middle yields everything before the damage: the result says
``truncated``/``error`` and how many messages were recovered, instead of raising. Message bodies
of the ``foon.*`` channels are ``Event.to_dict()`` JSON (see :mod:`executor.record.layout`); the
``/tf`` pose messages are kept as raw bytes and decoded only when :meth:`Recording.poses` is asked
for, so a timeline replay does not pay for them.

A ``.rrd`` (:func:`read_rrd`) keeps less: the Rerun sink's FU rows (index, motion, outcome, attempts,
timing), attempt and state-transition lines and the run header/summary values, not the FUs'
objects or the poses as events. A file without footer (a killed run) is cut after its last complete
message and read with ``RrdReader(...).stream()``.

:func:`events_from_recording` turns a recording back into typed :mod:`executor.events` events
(poses regrouped into :class:`PoseBatch` runs, log lines into :class:`LogMessage`), which is what
``foon replay --to-rrd`` feeds to the Rerun sink.
"""

from __future__ import annotations

import base64
import dataclasses
import io
import json
import re
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import orjson

from executor import events as E
from executor.record import layout as L
from foon.errors import FoonError
from foon.model import FoonObject

_loads = orjson.loads  # the same values as json.loads (floats round-trip exactly), 2-4x faster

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
SUMMARY_KEYS = (
    "status",
    "reason",
    "fus_executed",
    "fus_succeeded",
    "attempts",
    "replans",
    "sim_ns",
    "steps",
    "goal_made",
)
LEVEL_NAMES = {1: "debug", 2: "info", 3: "warning", 4: "error", 5: "fatal"}


class RawMessage(NamedTuple):
    """One recorded message, undecoded (a named tuple: immutable, and cheap to make by the thousand)."""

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
    integrity: tuple[str, ...] = ()  # integrity problems found while reading (``validate_crcs``)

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
        """Fields ``foon diff`` compares between runs (no ids, paths or wall-clock); only the fields
        this recording has (a ``.rrd`` keeps fewer than an MCAP)."""
        out: dict[str, Any] = {}
        h = self.header
        if h is not None:
            for k in ("method", "semantics", "seed", "settings"):
                if k in h:
                    out[k] = h[k]
            g = h.get("goal")
            if g:
                out["goal"] = g if isinstance(g, str) else FoonObject.from_dict(g).describe()
            if "inputs" in h:
                out["inputs"] = sorted(f"{i['role']} {i['sha256']}" for i in h["inputs"])
        s = self.summary
        if s is not None:
            for k in SUMMARY_KEYS:
                if k in s:
                    out[k] = s[k]
            if "final_state" in s:
                out["final_state"] = sorted(FoonObject.from_dict(o).describe() for o in s["final_state"])
        out["truncated"] = self.truncated
        return out

    def poses(self) -> PoseTrack | None:
        """Decode the ``/tf`` messages into arrays (None when the recording has none).

        A message holds the bodies that moved (see ``McapSink.on_pose_batch``); a body missing
        from a sample keeps its pose from the sample before, and is NaN before its first message.
        Bodies are in order of first appearance (the scene's order, from the first key frame).
        """
        if not self.tf:
            return None
        index: dict[str, int] = {}
        times = np.empty(len(self.tf), dtype=np.int64)
        ks: list[int] = []
        bodies: list[int] = []
        vals: list[tuple[float, ...]] = []
        for k, m in enumerate(self.tf):
            times[k] = m.log_time
            try:
                for t in _loads(m.data)["transforms"]:
                    i = index.setdefault(t["child_frame_id"], len(index))
                    p, q = t["translation"], t["rotation"]
                    ks.append(k)
                    bodies.append(i)
                    vals.append((p["x"], p["y"], p["z"], q["x"], q["y"], q["z"], q["w"]))
            except (ValueError, KeyError, TypeError) as e:  # orjson.JSONDecodeError is a ValueError
                what = f"{type(e).__name__}: {e}"
                raise FoonError(
                    f"{L.TOPIC_TF} message {m.sequence} is not a FrameTransforms ({what})", self.path
                ) from None
        n_t, n_b = len(self.tf), len(index)
        fresh = np.full((n_t, n_b, 7), np.nan)
        written = np.zeros((n_t, n_b), dtype=bool)
        if vals:
            fresh[ks, bodies] = np.asarray(vals, dtype=np.float64)
            written[ks, bodies] = True
        # carry each body's last written pose forward: the sample each entry comes from
        src = np.maximum.accumulate(np.where(written, np.arange(n_t)[:, None], 0), axis=0)
        full = fresh[src, np.arange(n_b)[None, :]]
        return PoseTrack(tuple(index), times, full[..., :3].copy(), full[..., 3:].copy())


# -- MCAP -----------------------------------------------------------------------------------------
def read_mcap(path: str | Path, *, validate_crcs: bool = False, keep_raw: bool = False) -> Recording:
    """Read an MCAP recording in one non-seeking pass; damage ends the read, it does not raise.

    With ``validate_crcs`` every integrity record is checked: chunk CRCs and the data-section CRC
    (by ``mcap``), and here each chunk's message index against the chunk's messages, every
    attachment's CRC and the summary-section CRC of the footer; problems go to
    ``Recording.integrity``. ``keep_raw`` also keeps every message in file order
    (``Recording.order``), for the audit. Raises :class:`FoonError` only when the file is not an
    MCAP at all.
    """
    p = Path(path)
    name = str(path)
    if p.is_dir():
        raise FoonError("is a directory, not a recording", name)
    try:
        f = p.open("rb")
    except FileNotFoundError:
        raise FoonError("no such file", name) from None
    with f:
        rp = _McapPass(keep_raw, validate_crcs)
        rp.run(f, name)
        if validate_crcs and rp.complete and rp.error is None:
            rp.check_tail(f)
            rp.check_statistics()
    return rp.recording(name)


class RawIndex(NamedTuple):
    """A message-index record as read: its channel and its entries still packed (``<QQ`` pairs)."""

    channel_id: int
    entries: bytes
    declared: int  # the entries' length the record declares


def _index_reader(keep: bool) -> type:
    """A stream reader that hands message-index records over as :class:`RawIndex` (``keep``: only
    the audit checks them) or skips them; either way one read of the record's bytes, where the
    library parses every entry with two small reads."""
    from mcap.opcode import Opcode
    from mcap.stream_reader import StreamReader

    class IndexStreamReader(StreamReader):
        def _read_record(self, opcode: int, length: int) -> Any:
            if opcode == Opcode.MESSAGE_INDEX:
                body = self._stream.read(length)
                if not keep:
                    return None
                if length < _INDEX_HEAD.size:
                    return RawIndex(-1, b"", -1)  # too short for its header: malformed
                cid, declared = _INDEX_HEAD.unpack_from(body)
                return RawIndex(cid, body[6 : 6 + declared], declared)
            return super()._read_record(opcode, length)

    return IndexStreamReader


class _McapPass:
    """The state of one sequential read (see :func:`read_mcap`)."""

    def __init__(self, keep_raw: bool, verify: bool) -> None:
        self.keep_raw = keep_raw
        self.verify = verify
        self.events: list[dict[str, Any]] = []
        self.times: list[int] = []
        self.positions: list[int] = []
        self.topics: list[str] = []
        self.logs: list[RawMessage] = []
        self.tf: list[RawMessage] = []
        self.camera: list[RawMessage] = []
        self.timings: list[dict[str, Any]] = []
        self.order: list[RawMessage] = []
        self.metadata: dict[str, dict[str, str]] = {}
        self.attachments: dict[str, bytes] = {}
        self.attachment_index: list[tuple[int, int, str]] = []
        self.schema_names: dict[int, str] = {}
        self.schema_data: dict[str, bytes] = {}
        self.channels: dict[int, tuple[str, str]] = {}
        self.stats: dict[str, Any] | None = None
        self.footer: Any = None
        self.complete = False
        self.error: str | None = None
        self.integrity: list[str] = []
        self.count = 0
        self.per_channel: dict[int, int] = {}
        self.chunk_index: dict[int, list[tuple[int, int]]] = {}
        self.chunk_no = 0

    def run(self, f: Any, name: str) -> None:
        from mcap.exceptions import InvalidMagic
        from mcap.records import (
            Attachment,
            AttachmentIndex,
            Channel,
            Chunk,
            Footer,
            Message,
            Metadata,
            Schema,
            Statistics,
        )

        # the library's running data-section CRC only pays off when the file has one (chunk CRCs
        # are checked here either way)
        data_crc = self.verify and _data_section_crc(f) != 0
        reader = _index_reader(self.verify)(f, emit_chunks=True, validate_crcs=data_crc)
        try:
            for rec in reader.records:
                t = type(rec)
                if t is Chunk:
                    self.chunk(rec)
                elif t is RawIndex:
                    self.check_index(rec)
                elif t is Message:
                    self.message(rec.channel_id, rec.sequence, rec.log_time, rec.data)
                elif t is Channel:
                    self.channels[rec.id] = (rec.topic, self.schema_names.get(rec.schema_id, ""))
                elif t is Schema:
                    self.schema_names[rec.id] = rec.name
                    self.schema_data.setdefault(rec.name, rec.data)
                elif t is Metadata:
                    self.metadata[rec.name] = dict(rec.metadata)
                elif t is Attachment:
                    self.attachments[rec.name] = rec.data
                elif t is AttachmentIndex:
                    self.attachment_index.append((rec.offset, rec.length, rec.name))
                elif t is Statistics:
                    self.stats = {
                        "message_count": rec.message_count,
                        "channel_message_counts": dict(rec.channel_message_counts),
                    }
                elif t is Footer:
                    self.footer = rec
                    self.complete = True
        except InvalidMagic as e:
            if self.count == 0 and not self.channels:
                raise FoonError(f"not an MCAP file ({e})", name) from None
            self.error = f"bad magic: {e}"
            self.complete = False
        except Exception as e:  # any decoding failure of a damaged file ends the read
            self.error = _describe_error(e)
            self.complete = False

    def message(self, cid: int, seq: int, log_time: int, data: bytes) -> None:
        """Take one message (the hot path: ``/tf`` first, records made with ``tuple.__new__``)."""
        topic, sname = self.channels[cid]
        pos = self.count
        self.count = pos + 1
        self.per_channel[cid] = self.per_channel.get(cid, 0) + 1
        self.topics.append(topic)
        raw = None
        if self.keep_raw:
            raw = _new_raw(RawMessage, (topic, sname, log_time, seq, data, pos))
            self.order.append(raw)
        if topic == _TF:
            self.tf.append(raw or _new_raw(RawMessage, (topic, sname, log_time, seq, data, pos)))
        elif topic in EVENT_TOPICS:
            self.events.append(_loads(data))
            self.times.append(log_time)
            self.positions.append(pos)
        elif topic == _TIMING:
            self.timings.append(_loads(data))
        else:
            raw = raw or _new_raw(RawMessage, (topic, sname, log_time, seq, data, pos))
            if topic == _LOG:
                self.logs.append(raw)
            elif topic == _CAMERA:
                self.camera.append(raw)

    def chunk(self, chunk: Any) -> None:
        """Decompress one chunk (CRC checked when verifying) and take its records in order."""
        from mcap.data_stream import ReadDataStream
        from mcap.opcode import Opcode
        from mcap.records import Channel, Schema
        from mcap.stream_reader import get_chunk_data_stream

        stream, size = get_chunk_data_stream(chunk, validate_crc=self.verify)
        data: bytes = stream.read(size)
        self.chunk_no += 1
        index: dict[int, list[tuple[int, int]]] = {}
        off = 0
        unpack, head, u64 = _MSG_HEAD.unpack_from, _MSG_HEAD.size, _U64.unpack_from
        message, verify, in_index = self.message, self.verify, index.get
        while off < size:
            op = data[off]
            (length,) = u64(data, off + 1)
            body = off + 9
            end = body + length
            if end > size:
                raise ValueError(f"record overruns chunk {self.chunk_no}")
            if op == _OP_MESSAGE:
                cid, seq, log_time, _publish = unpack(data, body)
                message(cid, seq, log_time, data[body + head : end])
                if verify:
                    entries = in_index(cid)
                    if entries is None:
                        index[cid] = [(log_time, off)]
                    else:
                        entries.append((log_time, off))
            elif op == Opcode.CHANNEL:
                ch = Channel.read(ReadDataStream(io.BytesIO(data[body:end])))
                self.channels[ch.id] = (ch.topic, self.schema_names.get(ch.schema_id, ""))
            elif op == Opcode.SCHEMA:
                sc = Schema.read(ReadDataStream(io.BytesIO(data[body:end])))
                self.schema_names[sc.id] = sc.name
                self.schema_data.setdefault(sc.name, sc.data)
            off = end
        if self.verify:
            if size != chunk.uncompressed_size:
                self.integrity.append(
                    f"chunk {self.chunk_no}: size {size}, header says {chunk.uncompressed_size}"
                )
            times = [t for entries in index.values() for t, _ in entries]
            if times and (min(times), max(times)) != (chunk.message_start_time, chunk.message_end_time):
                self.integrity.append(f"chunk {self.chunk_no}: message time range differs from its header")
            for cid, entries in self.chunk_index.items():
                if entries:
                    self.integrity.append(f"chunk {self.chunk_no - 1}: no message index for channel {cid}")
            self.chunk_index = index

    def check_index(self, rec: RawIndex) -> None:
        """One message-index record against the messages of the chunk before it."""
        cid = rec.channel_id
        if rec.declared != len(rec.entries) or rec.declared % _INDEX_ENTRY.size:
            self.integrity.append(f"chunk {self.chunk_no}: message index of channel {cid} is malformed")
            self.chunk_index[cid] = []
            return
        want = self.chunk_index.get(cid)
        if want is None:
            self.integrity.append(f"chunk {self.chunk_no}: message index for channel {cid} not in it")
        elif sorted(_INDEX_ENTRY.iter_unpack(rec.entries)) != sorted(want):
            self.integrity.append(
                f"chunk {self.chunk_no}: message index of channel {cid} does not match its messages"
            )
        self.chunk_index[cid] = []

    def check_statistics(self) -> None:
        """The summary's per-channel message counts against the messages read."""
        if self.stats is None:
            return
        want = {cid: n for cid, n in self.stats["channel_message_counts"].items() if n}
        if want != self.per_channel:
            ids = set(want) | set(self.per_channel)
            cid = min(c for c in ids if want.get(c, 0) != self.per_channel.get(c, 0))
            topic = self.channels.get(cid, (f"channel {cid}", ""))[0]
            have = self.per_channel.get(cid, 0)
            self.integrity.append(f"statistics: {want.get(cid, 0)} messages on {topic}, read {have}")

    def check_tail(self, f: Any) -> None:
        """Summary-section CRC (footer) and attachment CRCs, read back from the file."""
        foot = self.footer
        size = f.seek(0, io.SEEK_END)
        footer_pos = size - len(_MAGIC) - _FOOTER_LEN
        if foot.summary_crc and foot.summary_start:
            f.seek(foot.summary_start)
            covered = f.read(footer_pos + 1 + 8 + 8 + 8 - foot.summary_start)
            if zlib.crc32(covered) != foot.summary_crc:
                self.integrity.append("summary section CRC mismatch")
        for offset, length, aname in self.attachment_index:
            if not 0 <= offset <= size - length:
                self.integrity.append(f"attachment {aname!r}: index points past the file")
                continue
            f.seek(offset)
            raw = f.read(length)
            if len(raw) != length or len(raw) < 13:
                self.integrity.append(f"attachment {aname!r}: index points past the file")
                continue
            (crc,) = _U32.unpack_from(raw, length - 4)
            if crc and zlib.crc32(raw[9:-4]) != crc:
                self.integrity.append(f"attachment {aname!r}: CRC mismatch")

    def recording(self, name: str) -> Recording:
        return Recording(
            path=name,
            format="mcap",
            events=tuple(self.events),
            event_times=tuple(self.times),
            event_pos=tuple(self.positions),
            topics=tuple(self.topics),
            logs=tuple(self.logs),
            tf=tuple(self.tf),
            camera=tuple(self.camera),
            timings=tuple(self.timings),
            metadata=self.metadata,
            attachments=self.attachments,
            schemas=self.schema_data,
            order=tuple(self.order),
            messages=self.count,
            complete=self.complete and self.error is None,
            error=self.error,
            statistics=self.stats,
            integrity=tuple(self.integrity),
        )


_MAGIC = b"\x89MCAP0\r\n"
_FOOTER_LEN = 1 + 8 + 8 + 8 + 4  # opcode, length, summary_start, summary_offset_start, summary_crc
_U64 = struct.Struct("<Q")
_U32 = struct.Struct("<I")
_MSG_HEAD = struct.Struct("<HIQQ")  # channel id, sequence, log time, publish time
_OP_MESSAGE = 0x05  # mcap.opcode.Opcode.MESSAGE, as a plain int for the chunk loop
_new_raw = tuple.__new__  # RawMessage without the named tuple's Python-level __new__
_TF, _TIMING, _LOG, _CAMERA = L.TOPIC_TF, L.TOPIC_TIMING, L.TOPIC_LOG, L.TOPIC_CAMERA
_INDEX_HEAD = struct.Struct("<HI")  # message index: channel id, entries' length in bytes
_INDEX_ENTRY = struct.Struct("<QQ")  # message index entry: log time, offset in the chunk's records


def _data_section_crc(f: Any) -> int | None:
    """The Data End record's CRC, found through the footer (None when the file has no footer: a
    truncated file, where the running CRC is kept on). Leaves ``f`` at the start."""
    try:
        size = f.seek(0, io.SEEK_END)
        if size < 2 * len(_MAGIC) + _FOOTER_LEN + 13:
            return None
        f.seek(size - len(_MAGIC) - _FOOTER_LEN)
        foot = f.read(_FOOTER_LEN)
        if foot[0] != 0x02 or f.read(len(_MAGIC)) != _MAGIC:
            return None
        (summary_start,) = _U64.unpack_from(foot, 9)
        (summary_offset_start,) = _U64.unpack_from(foot, 17)
        data_end = (summary_start or summary_offset_start or size - len(_MAGIC) - _FOOTER_LEN) - 13
        if data_end <= len(_MAGIC):
            return None
        f.seek(data_end)
        rec = f.read(13)
        if rec[0] != 0x0F:
            return None
        (crc,) = _U32.unpack_from(rec, 9)
        return crc
    finally:
        f.seek(0)


def _describe_error(e: BaseException) -> str:
    from mcap.exceptions import EndOfFile

    if isinstance(e, (EndOfFile, struct.error, EOFError)):
        return "unexpected end of file"
    text = str(e) or type(e).__name__
    return f"{type(e).__name__}: {text}"


# -- Rerun ----------------------------------------------------------------------------------------
RRD_FILE_HEADER = 12  # "RRF2", version, options
_RRD_FRAME = struct.Struct("<QQ")  # message kind, payload length
RRD_KIND_END = 0  # the footer (manifest) frame
_FU_TEXT = re.compile(r"^FU (\d+) (.*): (\w+) after (\d+) attempts? \((.*)\)$", re.S)
_ATTEMPT_TEXT = re.compile(r"^FU (\d+) (.*) attempt (\d+): (\w+) \((.*)\)$", re.S)
_STATE_TEXT = re.compile(r"^\[FU (\d+)\] (.*?): (.*) → (.*)$", re.S)
RRD_ENTITIES = {f"/{L.ENTITY_RUN}", f"/{L.ENTITY_FU}", f"/{L.ENTITY_FU_ATTEMPTS}", f"/{L.ENTITY_STATE}"}


@dataclass(frozen=True)
class RrdFrames:
    """The framing of an .rrd file: complete messages, and whether the footer is there."""

    messages: int
    end: int  # bytes up to the end of the last complete non-footer message
    footer: bool
    size: int


def rrd_frames(path: Path) -> RrdFrames:
    data = path.read_bytes()
    size = len(data)
    if size < RRD_FILE_HEADER or data[:4] not in (b"RRF2", b"RRF1", b"RRIS"):
        raise FoonError("not a Rerun .rrd file", str(path))
    off = RRD_FILE_HEADER
    n = 0
    while off + _RRD_FRAME.size <= size:
        kind, length = _RRD_FRAME.unpack_from(data, off)
        nxt = off + _RRD_FRAME.size + length
        if nxt > size:
            break
        if kind == RRD_KIND_END:  # the manifest; a fixed-size stream footer follows it
            return RrdFrames(n, off, True, size)
        n += 1
        off = nxt
    return RrdFrames(n, off, False, size)


def read_rrd(path: str | Path) -> Recording:
    """Read a ``.rrd`` written by the Rerun sink: FU rows, attempts, state lines, run header/summary.

    A file without footer (a killed run) is cut after its last complete message and read with
    ``RrdReader(...).stream()``, which needs no footer. The result is *partial* compared with an MCAP:
    FU rows carry index, motion, outcome, attempts, why and timing, not the FU's objects.
    """
    import shutil
    import tempfile
    import warnings

    from rerun.chunk import RrdReader

    p = Path(path)
    name = str(path)
    if not p.is_file():
        raise FoonError("no such file" if not p.exists() else "not a file", name)
    frames = rrd_frames(p)
    rows: list[tuple[bytes, str, dict[str, Any]]] = []
    chunks = 0
    error = None if frames.footer else f"no footer; {frames.size - frames.end} bytes after the last message"
    with tempfile.TemporaryDirectory() as tmp:
        src = p
        if not frames.footer:
            src = Path(tmp) / "prefix.rrd"
            with p.open("rb") as f, src.open("wb") as out:
                shutil.copyfileobj(_Limited(f, frames.end), out)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                reader = RrdReader(src)
            for chunk in reader.stream().to_chunks():
                chunks += 1
                ent = chunk.entity_path
                if ent not in RRD_ENTITIES or chunk.is_static:
                    continue
                for r in _plain_batch(chunk.to_record_batch()).to_pylist():
                    rows.append((r.pop("rerun.controls.RowId"), ent, r))
        except (RuntimeError, OSError, ValueError) as e:
            error = f"{type(e).__name__}: {e}"
    rows.sort(key=lambda x: x[0])
    try:
        events, times = _rrd_events(rows)
    except (KeyError, TypeError, ValueError) as e:
        raise FoonError(f"not a recording of the Rerun sink (unexpected rows: {e!r})", name) from None
    return Recording(
        path=name,
        format="rrd",
        events=tuple(events),
        event_times=tuple(times),
        event_pos=tuple(range(len(events))),
        messages=chunks,
        complete=frames.footer and error is None,
        error=error,
    )


class _Limited:
    """A read-only view of the first ``n`` bytes of a binary file."""

    def __init__(self, f: Any, n: int) -> None:
        self.f, self.left = f, n

    def read(self, size: int = -1) -> bytes:
        if self.left <= 0:
            return b""
        want = self.left if size < 0 else min(size, self.left)
        data = self.f.read(want)
        self.left -= len(data)
        return data


def _one(v: Any) -> Any:
    return v[0] if isinstance(v, list) and v else v


def _plain_batch(rb: Any) -> Any:
    """Time columns as integer nanoseconds (exact; a wall-clock timeline would not even convert to
    Python datetimes)."""
    import pyarrow as pa

    cols = [
        c.cast(pa.int64()) if pa.types.is_duration(c.type) or pa.types.is_timestamp(c.type) else c
        for c in rb.columns
    ]
    return pa.RecordBatch.from_arrays(cols, names=rb.schema.names)


def _ns(v: Any) -> int:
    return 0 if v is None else int(v)


def _rrd_events(rows: list[tuple[bytes, str, dict[str, Any]]]) -> tuple[list[dict[str, Any]], list[int]]:
    """Event dicts (the recoverable fields of each ``Event.to_dict()``) from the sink's rows."""
    header: dict[str, Any] | None = None
    summary: dict[str, Any] | None = None
    per_fu: dict[int, dict[str, Any]] = {}
    order: list[int] = []

    def fu(i: int) -> dict[str, Any]:
        if i not in per_fu:
            per_fu[i] = {"attempts": [], "transitions": [], "finished": None}
            order.append(i)
        return per_fu[i]

    for _, ent, r in rows:
        t_ns, step = _ns(r.get("sim_time")), int(r.get("step") or 0)
        text = str(_one(r.get("TextLog:text")) or "")
        if ent == f"/{L.ENTITY_RUN}":
            if r.get("run_id") is not None:
                header = {
                    "type": "run_started",
                    "run_id": _one(r["run_id"]),
                    "goal": _one(r.get("goal")),
                    "method": _one(r.get("method")),
                    "semantics": _one(r.get("semantics")),
                    "seed": _one(r.get("seed")),
                }
            elif r.get("status") is not None:
                summary = {
                    "type": "run_finished",
                    "status": _one(r["status"]),
                    "fus_executed": _one(r.get("fus_executed")),
                    "goal_made": _one(r.get("goal_made")),
                    "sim_ns": t_ns,
                    "steps": step,
                }
        elif ent == f"/{L.ENTITY_FU}":
            m = _FU_TEXT.match(text)
            idx = int(_one(r.get("index")))
            fu(idx)["finished"] = {
                "type": "fu_finished",
                "index": idx,
                "motion": _one(r.get("motion")),
                "outcome": _one(r.get("outcome")),
                "attempts": int(_one(r.get("attempts"))),
                "why": m.group(5) if m else "",
                "sim_ns": t_ns,
                "sim_duration_ns": int(_one(r.get("sim_duration_ns"))),
                "steps": int(_one(r.get("steps"))),
            }
        elif ent == f"/{L.ENTITY_FU_ATTEMPTS}":
            m = _ATTEMPT_TEXT.match(text)
            if m:
                idx = int(m.group(1))
                fu(idx)["attempts"].append(
                    {
                        "type": "fu_attempt",
                        "index": idx,
                        "attempt": int(m.group(3)) - 1,
                        "motion": m.group(2),
                        "outcome": m.group(4),
                        "why": m.group(5),
                        "sim_ns_end": t_ns,
                    }
                )
        elif ent == f"/{L.ENTITY_STATE}":
            m = _STATE_TEXT.match(text)
            if m:
                idx = int(m.group(1))
                fu(idx)["transitions"].append(
                    {
                        "type": "state_transition",
                        "index": idx,
                        "label": m.group(2),
                        "before_text": m.group(3),
                        "after_text": m.group(4),
                        "sim_ns": t_ns,
                        "step": step,
                    }
                )
    events: list[dict[str, Any]] = []
    times: list[int] = []
    if header is not None:
        events.append(header)
        times.append(0)
    for i in order:
        part = per_fu[i]
        fin = part["finished"]
        first = part["attempts"][0] if part["attempts"] else None
        motion = fin["motion"] if fin else first["motion"] if first else ""
        t0 = fin["sim_ns"] - fin["sim_duration_ns"] if fin else 0
        events.append({"type": "fu_started", "index": i, "motion": motion, "sim_ns": t0})
        times.append(t0)
        for e in part["attempts"] + part["transitions"]:
            events.append(e)
            times.append(e.get("sim_ns", e.get("sim_ns_end", t0)))
        if fin:
            events.append(fin)
            times.append(fin["sim_ns"])
    if summary is not None:
        events.append(summary)
        times.append(summary["sim_ns"])
    return events, times


# -- any recording ------------------------------------------------------------------------------
PARTIAL = ".partial"  # a run still being written, or killed: ``.run.mcap.partial`` (see rundir.py)


def recording_format(path: str | Path) -> str | None:
    """``"mcap"`` or ``"rrd"`` by the file name (a ``.partial`` one too), else None."""
    name = Path(path).name.lower()
    if name.endswith(PARTIAL):
        name = name[: -len(PARTIAL)]
    for fmt in ("mcap", "rrd"):
        if name.endswith(f".{fmt}"):
            return fmt
    return None


def run_recordings(directory: str | Path) -> list[Path]:
    """The recordings of a run directory: ``run.mcap`` and ``run.rrd``, or, for a run that did not
    finish, their ``.partial`` files."""
    d = Path(directory)
    out = []
    for fname in (L.RUN_MCAP, L.RUN_RRD):
        for cand in (d / fname, d / f".{fname}{PARTIAL}"):
            if cand.is_file():
                out.append(cand)
                break
    if not out:
        raise FoonError(f"no {L.RUN_MCAP} or {L.RUN_RRD} in this directory", str(d))
    return out


def read_recording(path: str | Path, **kw: Any) -> Recording:
    """A .mcap or .rrd file (by name), or a run directory (its MCAP, else its .rrd)."""
    p = Path(path)
    if p.is_dir():
        p = run_recordings(p)[0]
    fmt = recording_format(p)
    if fmt == "mcap":
        return read_mcap(p, **kw)
    if fmt == "rrd":
        return read_rrd(p)
    raise FoonError("not a recording (expected .mcap or .rrd)", str(p))


# -- back to typed events ---------------------------------------------------------------------
def _field(cls: type, name: str, v: Any) -> Any:
    if name == "inputs" and cls is E.RunStarted:
        return tuple(E.InputFile(**x) for x in v)
    if name == "bodies":
        return tuple(E.BodyInfo(**{**b, "size": tuple(b["size"]), "rgba": tuple(b["rgba"])}) for b in v)
    return tuple(v) if isinstance(v, list) else v


def event_from_dict(d: dict[str, Any]) -> E.Event:
    """The typed event of one recorded body (wall-clock fields left out take their defaults)."""
    kind = d.get("type")
    cls = E.EVENT_TYPES.get(kind)  # type: ignore[arg-type]
    if cls is None or cls in (E.PoseBatch, E.CameraFrame):
        raise FoonError(f"not a recorded event type: {kind!r}")
    try:
        return cls(**{f.name: _field(cls, f.name, d[f.name]) for f in dataclasses.fields(cls) if f.name in d})
    except (TypeError, KeyError) as e:
        raise FoonError(f"recorded {kind} event does not fit the event type: {e}") from None


DERIVED_LOG_AFTER = frozenset({L.TOPIC_TIMING, L.TOPIC_REPLAN, L.TOPIC_SUMMARY})


def executor_logs(rec: Recording) -> list[RawMessage]:
    """The ``/log`` lines that were executor :class:`LogMessage` events: the MCAP sink adds its own
    line right after each FU's timing, each replan and the summary; those are left out."""
    t = rec.topics
    return [m for m in rec.logs if not (m.pos > 0 and t[m.pos - 1] in DERIVED_LOG_AFTER)]


def events_from_recording(rec: Recording) -> Iterator[E.Event]:
    """The run's events in recorded (file) order: consecutive pose samples regrouped into one
    :class:`PoseBatch`, camera frames and executor log lines where they were recorded.

    MCAP keeps no step for a pose sample, a frame or a log line; it is recomputed from the sim
    time (the executor's clock is ``step × timestep``, the timestep being the scene's).
    """
    poses = rec.poses()
    scene = rec.scene
    dt_ns = round(scene["timestep"] * 1e9) if scene and scene.get("timestep") else 0

    def step_at(t_ns: int, fallback: int) -> int:
        return t_ns // dt_ns if dt_ns else fallback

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
            t = poses.sim_ns[sl]
            yield E.PoseBatch(
                sim_ns=t,
                steps=t // dt_ns if dt_ns else np.full(len(sl), step, dtype=np.int64),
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
            yield _camera(x, step_at(x.log_time, step))
        else:
            d = _loads(x.data)
            yield E.LogMessage(
                level=LEVEL_NAMES.get(d.get("level", 0), "info"),
                message=d.get("message", ""),
                sim_ns=x.log_time,
                step=step_at(x.log_time, step),
            )
    yield from flush()


def _camera(m: RawMessage, step: int) -> E.CameraFrame:
    d = json.loads(m.data)
    jpeg = base64.b64decode(d["data"])
    width = height = 0
    try:
        from PIL import Image

        with Image.open(io.BytesIO(jpeg)) as im:
            width, height = im.size
    except Exception:  # a damaged frame keeps size 0
        pass
    return E.CameraFrame(sim_ns=m.log_time, step=step, width=width, height=height, jpeg=jpeg)
