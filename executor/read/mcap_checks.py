"""Integrity checks of an MCAP file, made during the one sequential read of :mod:`executor.read.mcap`.

With ``validate_crcs`` the reader calls these: each chunk against its header and its message indexes,
the summary's statistics against the messages read, the footer's summary-section CRC and every
attachment's CRC. Problems are appended to the pass's ``integrity`` list (they do not stop the read).
"""

from __future__ import annotations

import io
import struct
import zlib
from typing import Any, NamedTuple, Protocol

_MAGIC = b"\x89MCAP0\r\n"
_FOOTER_LEN = 1 + 8 + 8 + 8 + 4  # opcode, length, summary_start, summary_offset_start, summary_crc
_U64 = struct.Struct("<Q")
_U32 = struct.Struct("<I")
_INDEX_HEAD = struct.Struct("<HI")  # message index: channel id, entries' length in bytes
_INDEX_ENTRY = struct.Struct("<QQ")  # message index entry: log time, offset in the chunk's records


class RawIndex(NamedTuple):
    """A message-index record as read: its channel and its entries still packed (``<QQ`` pairs)."""

    channel_id: int
    entries: bytes
    declared: int  # the entries' length the record declares


class McapPass(Protocol):
    """What the checks read and write of the reader's pass (:class:`executor.read.mcap.McapPass`):
    declared here so that this module does not import the reader that calls it."""

    integrity: list[str]  # the problems found (appended to)
    chunk_no: int  # the chunk being read (1-based)
    chunk_index: dict[int, list[tuple[int, int]]]  # channel -> (log time, offset) of the last chunk
    indexed_chunk: bool  # the last chunk has had a message index
    per_channel: dict[int, int]  # messages read per channel
    channels: dict[int, tuple[str, str]]  # channel id -> (topic, schema name)
    stats: dict[str, Any] | None  # the Statistics record, if read
    footer: Any  # the Footer record
    attachment_index: list[tuple[int, int, str]]  # (offset, length, name) per attachment index


def data_section_crc(f: Any) -> int | None:
    """The Data End record's CRC, found through the footer (None when the file has no footer: a
    truncated file, where the running CRC is kept on; or when the footer points outside the file).
    Leaves ``f`` at the start."""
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
        footer_pos = size - len(_MAGIC) - _FOOTER_LEN
        data_end = (summary_start or summary_offset_start or footer_pos) - 13
        if not len(_MAGIC) < data_end <= footer_pos - 13:
            return None  # a damaged footer: the sequential read finds the Data End record itself
        f.seek(data_end)
        rec = f.read(13)
        if len(rec) != 13 or rec[0] != 0x0F:
            return None
        (crc,) = _U32.unpack_from(rec, 9)
        return crc
    finally:
        f.seek(0)


def check_chunk(p: McapPass, chunk: Any, size: int, index: dict[int, list[tuple[int, int]]]) -> None:
    """One decompressed chunk against its header, and the chunk before it against its message indexes."""
    if size != chunk.uncompressed_size:
        p.integrity.append(f"chunk {p.chunk_no}: size {size}, header says {chunk.uncompressed_size}")
    times = [t for entries in index.values() for t, _ in entries]
    if times and (min(times), max(times)) != (chunk.message_start_time, chunk.message_end_time):
        p.integrity.append(f"chunk {p.chunk_no}: message time range differs from its header")
    # the message index is optional (MCAP specification): a chunk may have none; but one that has
    # indexes must index every channel it holds
    if p.indexed_chunk:
        for cid, entries in p.chunk_index.items():
            if entries:
                p.integrity.append(f"chunk {p.chunk_no - 1}: no message index for channel {cid}")
    p.chunk_index = index
    p.indexed_chunk = False


def check_index(p: McapPass, rec: RawIndex) -> None:
    """One message-index record against the messages of the chunk before it."""
    cid = rec.channel_id
    p.indexed_chunk = True
    if rec.declared != len(rec.entries) or rec.declared % _INDEX_ENTRY.size:
        p.integrity.append(f"chunk {p.chunk_no}: message index of channel {cid} is malformed")
        p.chunk_index[cid] = []
        return
    want = p.chunk_index.get(cid)
    if want is None:
        p.integrity.append(f"chunk {p.chunk_no}: message index for channel {cid} not in it")
    elif sorted(_INDEX_ENTRY.iter_unpack(rec.entries)) != sorted(want):
        p.integrity.append(f"chunk {p.chunk_no}: message index of channel {cid} does not match its messages")
    p.chunk_index[cid] = []


def check_statistics(p: McapPass) -> None:
    """The summary's per-channel message counts against the messages read."""
    if p.stats is None:
        return
    want = {cid: n for cid, n in p.stats["channel_message_counts"].items() if n}
    if want != p.per_channel:
        ids = set(want) | set(p.per_channel)
        cid = min(c for c in ids if want.get(c, 0) != p.per_channel.get(c, 0))
        topic = p.channels.get(cid, (f"channel {cid}", ""))[0]
        have = p.per_channel.get(cid, 0)
        p.integrity.append(f"statistics: {want.get(cid, 0)} messages on {topic}, read {have}")


def check_tail(p: McapPass, f: Any) -> None:
    """Summary-section CRC (footer) and attachment CRCs, read back from the file."""
    foot = p.footer
    size = f.seek(0, io.SEEK_END)
    footer_pos = size - len(_MAGIC) - _FOOTER_LEN
    if foot.summary_start and not len(_MAGIC) <= foot.summary_start <= footer_pos:
        p.integrity.append(f"footer: summary_start {foot.summary_start} is outside the file")
    elif foot.summary_crc and foot.summary_start:
        f.seek(foot.summary_start)
        covered = f.read(footer_pos + 1 + 8 + 8 + 8 - foot.summary_start)
        if zlib.crc32(covered) != foot.summary_crc:
            p.integrity.append("summary section CRC mismatch")
    for offset, length, aname in p.attachment_index:
        if not 0 <= offset <= size - length:
            p.integrity.append(f"attachment {aname!r}: index points past the file")
            continue
        f.seek(offset)
        raw = f.read(length)
        if len(raw) != length or len(raw) < 13:
            p.integrity.append(f"attachment {aname!r}: index points past the file")
            continue
        covered = _attachment_crc_span(raw)
        if covered is None:
            p.integrity.append(f"attachment {aname!r}: malformed record")
            continue
        (crc,) = _U32.unpack_from(raw, covered)
        if crc and zlib.crc32(raw[9:covered]) != crc:
            p.integrity.append(f"attachment {aname!r}: CRC mismatch")


def _attachment_crc_span(raw: bytes) -> int | None:
    """Where an attachment record's CRC sits (the end of the fields it covers), None when malformed.

    The record is opcode, length, log time, create time, name, media type, data, CRC, and then
    possibly padding up to its declared length (valid MCAP: readers skip what follows the fields)."""
    off = 9 + 16
    for _ in range(2):  # name, media type: u32 length-prefixed strings
        if off + 4 > len(raw):
            return None
        (n,) = _U32.unpack_from(raw, off)
        off += 4 + n
    if off + 8 > len(raw):
        return None
    (n,) = _U64.unpack_from(raw, off)
    off += 8 + n
    return off if off + 4 <= len(raw) else None
