"""Read an MCAP recording in one sequential, non-seeking pass (``mcap.stream_reader.StreamReader``).

Messages come in file order, which is the order the executor emitted the events. A file that ends
early (a killed run) or breaks in the middle yields everything before the damage: the result says
``truncated``/``error`` and how many messages were recovered, instead of raising. Message bodies of the
``foon.*`` channels are ``Event.to_dict()`` JSON (see :mod:`executor.record.layout`); ``/tf`` messages
are kept raw. With ``validate_crcs`` the checks of :mod:`executor.read.verify` run during the same pass.
"""

from __future__ import annotations

import io
import struct
from pathlib import Path
from typing import Any

import orjson

from executor.read.recording import EVENT_TOPICS, RawMessage, Recording
from executor.read.verify import (
    _INDEX_HEAD,
    RawIndex,
    check_chunk,
    check_index,
    check_statistics,
    check_tail,
    data_section_crc,
)
from executor.record import layout as L
from foon.errors import FoonError

_loads = orjson.loads  # the same values as json.loads (floats round-trip exactly), 2-4x faster
_U64 = struct.Struct("<Q")
_MSG_HEAD = struct.Struct("<HIQQ")  # channel id, sequence, log time, publish time
_OP_MESSAGE = 0x05  # mcap.opcode.Opcode.MESSAGE, as a plain int for the chunk loop
_new_raw = tuple.__new__  # RawMessage without the named tuple's Python-level __new__
_TF, _TIMING, _LOG, _CAMERA = L.TOPIC_TF, L.TOPIC_TIMING, L.TOPIC_LOG, L.TOPIC_CAMERA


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
        rp = McapPass(keep_raw, validate_crcs)
        rp.run(f, name)
        if validate_crcs and rp.complete and rp.error is None:
            check_tail(rp, f)
            check_statistics(rp)
    return rp.recording(name)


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


class McapPass:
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
        data_crc = self.verify and data_section_crc(f) != 0
        reader = _index_reader(self.verify)(f, emit_chunks=True, validate_crcs=data_crc)
        try:
            for rec in reader.records:
                t = type(rec)
                if t is Chunk:
                    self.chunk(rec)
                elif t is RawIndex:
                    check_index(self, rec)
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
            check_chunk(self, chunk, size, index)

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


def _describe_error(e: BaseException) -> str:
    from mcap.exceptions import EndOfFile

    if isinstance(e, (EndOfFile, struct.error, EOFError)):
        return "unexpected end of file"
    text = str(e) or type(e).__name__
    return f"{type(e).__name__}: {text}"
