"""Read an MCAP recording in one sequential, non-seeking pass (``mcap.stream_reader.StreamReader``).

Messages come in file order, which is the order the executor emitted the events. A file that ends
early (a killed run) or breaks in the middle yields everything before the damage: the result says
``truncated``/``error`` and how many messages were recovered, instead of raising. Message bodies of the
``foon.*`` channels are ``Event.to_dict()`` JSON (see :mod:`executor.record.layout`); ``/tf`` messages
are kept raw. With ``validate_crcs`` the checks of :mod:`executor.read.mcap_checks` run during the same pass.
"""

from __future__ import annotations

import io
import stat
import struct
import zlib
from pathlib import Path
from typing import Any

import orjson

from executor.read.mcap_checks import (
    _INDEX_HEAD,
    RawIndex,
    check_chunk,
    check_index,
    check_statistics,
    check_tail,
    data_section_crc,
)
from executor.read.recording import EVENT_TOPICS, RawMessage, Recording
from executor.record import layout as L
from executor.record.schemas import from_wire, message_error, wire_form
from foon.errors import FoonError

_loads = orjson.loads  # the same values as json.loads (floats round-trip exactly), 2-4x faster
_U64 = struct.Struct("<Q")
_MSG_HEAD = struct.Struct("<HIQQ")  # channel id, sequence, log time, publish time
_OP_MESSAGE = 0x05  # mcap.opcode.Opcode.MESSAGE, as a plain int for the chunk loop
_new_raw = tuple.__new__  # RawMessage without the named tuple's Python-level __new__
_TF, _TIMING, _LOG, _CAMERA = L.TOPIC_TF, L.TOPIC_TIMING, L.TOPIC_LOG, L.TOPIC_CAMERA
# Decompression bounds (a small file must not decompress to gigabytes): a chunk may decompress to
# 16 MiB, or beyond that to 200 times its compressed size, never past 256 MiB; the whole file to
# 64 MiB plus 200 times its size. foon's own chunks are about 1 MiB at ratios of 3-10.
CHUNK_FLOOR = 16 << 20
CHUNK_MAX = 256 << 20
MAX_RATIO = 200
COMPRESSIONS = ("", "zstd", "lz4")


def read_mcap(
    path: str | Path, *, validate_crcs: bool = False, keep_raw: bool = False, check_fields: bool = True
) -> Recording:
    """Read an MCAP recording in one non-seeking pass; damage ends the read, it does not raise.

    With ``validate_crcs`` every integrity record is checked: chunk CRCs and the data-section CRC
    (by ``mcap``), and here each chunk's message index against the chunk's messages, every
    attachment's CRC and the summary-section CRC of the footer; problems go to
    ``Recording.integrity``. ``keep_raw`` also keeps every message in file order
    (``Recording.order``), for the audit. Raises :class:`FoonError` only when the file is not an
    MCAP at all, or (``check_fields``, the default) when a ``foon.*`` message breaks the package's
    schema for its topic: every field is checked before anything uses it (the audit reads with
    ``check_fields=False`` and reports such messages in its schema check instead).
    """
    p = Path(path)
    name = str(path)
    if p.is_dir():
        raise FoonError("is a directory, not a recording", name)
    f = open_regular(p)
    with f:
        rp = McapPass(keep_raw, validate_crcs, check_fields)
        rp.size = f.seek(0, io.SEEK_END)
        f.seek(0)
        rp.run(f, name)
        if validate_crcs and rp.complete and rp.error is None:
            check_tail(rp, f)
            check_statistics(rp)
    return rp.recording(name)


# The mcap versions whose private StreamReader API (``_read_record(opcode, length)`` reading from
# ``self._stream``) _index_reader relies on; pyproject.toml pins mcap to them and
# tests/test_mcap_private_api.py fails on any other installed version.
MCAP_VERSIONS = ("1.6.0",)


def _index_reader(keep: bool) -> type:
    """A stream reader that hands message-index records over as :class:`RawIndex` (``keep``: only
    the audit checks them) or skips them; either way one read of the record's bytes, where the
    library parses every entry with two small reads.

    It overrides the private ``StreamReader._read_record`` (see :data:`MCAP_VERSIONS`): the library
    has no public hook for one record type, and its own ``MessageIndex.read`` reads as many entries
    as the record declares, past the record's end when that is damaged (the audit reports such an
    index as malformed instead)."""
    from mcap.opcode import Opcode
    from mcap.stream_reader import StreamReader

    if not callable(getattr(StreamReader, "_read_record", None)):
        raise FoonError(f"mcap {_mcap_version()}: no StreamReader._read_record (tested: {MCAP_VERSIONS})")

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


def _mcap_version() -> str:
    from importlib.metadata import version

    return version("mcap")


class McapPass:
    """The state of one sequential read (see :func:`read_mcap`)."""

    def __init__(self, keep_raw: bool, verify: bool, check_fields: bool = False) -> None:
        self.keep_raw = keep_raw
        self.verify = verify
        self.check_fields = check_fields
        self.name = ""
        self.size = 0
        self.decompressed = 0
        self.indexed_chunk = False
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
        self.wire: dict[str, bool] = {}  # schema name -> its messages are the wire form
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
        self.name = name
        data_crc = self.verify and data_section_crc(f) != 0
        reader = _index_reader(self.verify)(
            f, emit_chunks=True, validate_crcs=data_crc, record_size_limit=max(self.size, 1)
        )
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
        except FoonError:
            raise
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
            self.events.append(self.body(topic, sname, seq, data))
            self.times.append(log_time)
            self.positions.append(pos)
        elif topic == _TIMING:
            self.timings.append(self.body(topic, sname, seq, data))
        else:
            raw = raw or _new_raw(RawMessage, (topic, sname, log_time, seq, data, pos))
            if topic == _LOG:
                self.logs.append(raw)
            elif topic == _CAMERA:
                self.camera.append(raw)

    def body(self, topic: str, sname: str, seq: int, data: bytes) -> Any:
        """One ``foon.*`` body in the dict shape (``Event.to_dict()``): decoded, checked against the
        package's schemas for its topic (``check_fields``; never the file's), its nulls put back
        when the file writes the wire form (:mod:`executor.record.schemas`)."""
        wire = self.wire.get(sname)
        if wire is None:
            wire = self.wire[sname] = wire_form(sname, self.schema_data.get(sname))
        doc = _loads(data)
        name = L.SCHEMAS[topic]
        if self.check_fields:
            err = message_error(name, doc, wire)
            if err is not None:
                raise FoonError(f"{topic} message {seq}: {err}", self.name)
        return from_wire(name, doc) if wire else doc

    def chunk(self, chunk: Any) -> None:
        """Decompress one chunk (bounded; CRC checked when verifying) and take its records in order."""
        from mcap.data_stream import ReadDataStream
        from mcap.opcode import Opcode
        from mcap.records import Channel, Schema

        self.chunk_no += 1
        data = decompress_chunk(
            chunk, self.chunk_no, 4 * CHUNK_FLOOR + MAX_RATIO * self.size - self.decompressed
        )
        size = len(data)
        self.decompressed += size
        if self.verify and chunk.uncompressed_crc != 0 and zlib.crc32(data) != chunk.uncompressed_crc:
            raise ValueError(f"chunk {self.chunk_no}: CRC mismatch")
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


def open_regular(p: Path) -> Any:
    """Open a regular file for reading without blocking (a FIFO, a device or a socket is refused)."""
    import os

    name = str(p)
    try:
        fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise FoonError("no such file", name) from None
    except OSError as e:
        raise FoonError(f"cannot open: {e.strerror}", name) from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise FoonError("not a regular file", name)
    os.set_blocking(fd, True)
    return os.fdopen(fd, "rb")


def decompress_chunk(chunk: Any, no: int, budget: int) -> bytes:
    """A chunk's records, decompressed to at most its declared size and the bounds above."""
    comp = chunk.compression
    if comp not in COMPRESSIONS:
        raise ValueError(f"chunk {no}: unknown compression {comp[:40]!r}")
    declared = chunk.uncompressed_size
    limit = min(CHUNK_MAX, max(CHUNK_FLOOR, MAX_RATIO * len(chunk.data)), max(budget, 0))
    if declared > limit:
        raise ValueError(f"chunk {no}: declared size {declared} bytes is over the limit ({limit})")
    if comp == "":
        return bytes(chunk.data)
    if comp == "zstd":
        import zstandard

        parts, got = [], 0
        with zstandard.ZstdDecompressor().stream_reader(chunk.data, read_across_frames=True) as r:
            while got <= declared:
                part = r.read(declared + 1 - got)
                if not part:
                    break
                parts.append(part)
                got += len(part)
        out = b"".join(parts)
    else:
        import lz4.frame

        out = lz4.frame.LZ4FrameDecompressor().decompress(chunk.data, max_length=declared + 1)
    if len(out) != declared:
        raise ValueError(f"chunk {no}: decompresses to more or less than its declared {declared} bytes")
    return out


def _describe_error(e: BaseException) -> str:
    from mcap.exceptions import EndOfFile

    if isinstance(e, (EndOfFile, struct.error, EOFError)):
        return "unexpected end of file"
    text = str(e) or type(e).__name__
    return f"{type(e).__name__}: {text}"
