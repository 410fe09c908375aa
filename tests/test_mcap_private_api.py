"""The MCAP reader overrides a private method of the ``mcap`` package (``StreamReader._read_record``,
executor/read/mcap.py): these fail when an mcap version it was not checked against is installed, or
when the private API it uses is not the one it expects."""

from __future__ import annotations

import inspect
import io
from importlib.metadata import version

from mcap.stream_reader import StreamReader
from mcap.writer import Writer

from executor.read import mcap as M
from executor.read.mcap_checks import RawIndex


def test_the_installed_mcap_is_a_checked_version() -> None:
    assert version("mcap") in M.MCAP_VERSIONS, (
        f"mcap {version('mcap')} is not among the versions whose private StreamReader API "
        f"executor/read/mcap.py was checked against ({M.MCAP_VERSIONS}): check _index_reader, then "
        "add it to MCAP_VERSIONS and the pin in pyproject.toml"
    )


def test_the_private_api_is_the_one_overridden() -> None:
    params = list(inspect.signature(StreamReader._read_record).parameters)
    assert params == ["self", "opcode", "length"]
    reader = StreamReader(io.BytesIO(b""))
    assert hasattr(reader, "_stream") and callable(reader._stream.read)


def _two_chunks() -> bytes:
    buf = io.BytesIO()
    w = Writer(buf, chunk_size=64)
    w.start()
    sid = w.register_schema("s", "jsonschema", b"{}")
    cid = w.register_channel("/t", "json", sid)
    for i in range(6):
        w.add_message(cid, log_time=i, data=b'{"i": %d}' % i, publish_time=i)
    w.finish()
    return buf.getvalue()


def test_the_override_hands_message_indexes_over_raw() -> None:
    """Through the override, every message-index record arrives as a RawIndex (kept) or not at all
    (skipped), and the other records as the library reads them."""
    data = _two_chunks()
    kept = list(M._index_reader(True)(io.BytesIO(data), emit_chunks=True).records)
    skipped = list(M._index_reader(False)(io.BytesIO(data), emit_chunks=True).records)
    plain = list(StreamReader(io.BytesIO(data), emit_chunks=True).records)
    raw = [r for r in kept if isinstance(r, RawIndex)]
    indexes = [r for r in plain if type(r).__name__ == "MessageIndex"]
    assert len(raw) == len(indexes) >= 2
    assert [(r.channel_id, r.declared) for r in raw] == [(r.channel_id, 16 * len(r.records)) for r in indexes]
    assert not any(isinstance(r, RawIndex) for r in skipped)
    others = [type(r).__name__ for r in plain if type(r).__name__ != "MessageIndex"]
    assert [type(r).__name__ for r in kept if not isinstance(r, RawIndex)] == others
    assert [type(r).__name__ for r in skipped] == others


def test_the_batch_writer_was_checked_against_the_installed_mcap() -> None:
    """``BatchWriter.add_messages`` writes through the Writer's private state (executor/record/
    mcap_batch.py); on an mcap version it was not checked against it falls back to ``add_message``,
    and this fails so that it gets checked (tests/test_record_fast_paths.py compares the bytes)."""
    from executor.record.mcap_batch import CHECKED_VERSIONS, BatchWriter

    assert version("mcap") in CHECKED_VERSIONS and BatchWriter.fast
    w = BatchWriter(io.BytesIO(), chunk_size=64)
    for name in ("chunk_builder", "statistics", "chunk_size"):
        assert hasattr(w, f"_Writer__{name}"), name
    assert callable(w._Writer__finalize_chunk)  # type: ignore[attr-defined]
    cb = w._Writer__chunk_builder  # type: ignore[attr-defined]
    assert {"num_messages", "message_start_time", "message_end_time", "message_indices"} <= set(vars(cb))
    assert hasattr(cb.record_writer, "count") and callable(cb.record_writer.write)
