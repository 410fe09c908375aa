"""Many MCAP messages of one channel at once, with the bytes ``mcap.writer.Writer.add_message`` writes.

``/tf`` is nearly all of a recording's messages (one per pose sample). ``Writer.add_message`` costs
about 10 µs of Python a message (a ``Message`` record object, five ``struct.pack`` calls, a seek back
to patch the length, statistics through properties); :meth:`BatchWriter.add_messages` does the same
bookkeeping for a whole list in one loop and writes each record with one ``struct.pack``: the file is
byte-identical (tests/test_record_mcap.py compares it with the library's, chunk boundaries included).

It uses the writer's private state (name-mangled ``_Writer__…`` attributes: the statistics, the chunk
builder, the chunk size and ``__finalize_chunk``), as ``executor.read.mcap`` does for the reader: the
mcap versions it was checked against are ``executor.read.mcap.MCAP_VERSIONS`` (the pin in
pyproject.toml); on any other version :meth:`BatchWriter.add_messages` falls back to
``add_message``, and tests/test_mcap_private_api.py fails so that it gets checked.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from importlib.metadata import version

from mcap.records import MessageIndex
from mcap.writer import Writer

#: the mcap versions whose private Writer state :meth:`BatchWriter.add_messages` was checked against
CHECKED_VERSIONS = ("1.6.0",)
_MESSAGE = 0x05  # mcap.opcode.Opcode.MESSAGE
_HEADER = struct.Struct("<BQHIQQ")  # opcode, record length, channel id, sequence, log time, publish time
_HEADER_LEN = 22  # the record's length less its data: channel id, sequence and two times


class BatchWriter(Writer):
    """A chunked :class:`mcap.writer.Writer` that also takes many messages of a channel in one call."""

    fast = version("mcap") in CHECKED_VERSIONS

    def add_messages(
        self, channel_id: int, times: Sequence[int], datas: Sequence[bytes], sequence: int
    ) -> int:
        """Add ``datas[i]`` at log and publish time ``times[i]`` with sequence numbers from ``sequence``
        on: what ``add_message`` does for each, in order. Returns the next sequence number."""
        cb = self._Writer__chunk_builder  # type: ignore[attr-defined]
        if not self.fast or cb is None:
            for t, data in zip(times, datas, strict=True):
                self.add_message(channel_id, t, data, t, sequence)
                sequence += 1
            return sequence
        stats = self._Writer__statistics  # type: ignore[attr-defined]
        limit = self._Writer__chunk_size  # type: ignore[attr-defined]
        rw, pack = cb.record_writer, _HEADER.pack
        for t, data in zip(times, datas, strict=True):
            if stats.message_count == 0 or t < stats.message_start_time:
                stats.message_start_time = t
            if t > stats.message_end_time:
                stats.message_end_time = t
            stats.channel_message_counts[channel_id] += 1
            stats.message_count += 1
            if cb.num_messages == 0 or t < cb.message_start_time:
                cb.message_start_time = t
            if t > cb.message_end_time:
                cb.message_end_time = t
            index = cb.message_indices.get(channel_id)
            if not index:
                index = cb.message_indices[channel_id] = MessageIndex(channel_id=channel_id, records=[])
            index.records.append((t, rw.count))
            cb.num_messages += 1
            rw.write(pack(_MESSAGE, _HEADER_LEN + len(data), channel_id, sequence, t, t))
            rw.write(data)
            sequence += 1
            if rw.count > limit:
                self._Writer__finalize_chunk()  # type: ignore[attr-defined]
        return sequence
