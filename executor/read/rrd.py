"""Read a ``.rrd`` written by the Rerun sink back into a :class:`~executor.read.recording.Recording`.

Events are read from their structured components (one row of the archetype ``foon.<EventClass>``
per event, see :mod:`executor.record.event_columns`), never from the TextLog lines, so they are the
same dicts as an MCAP's event messages: run header, scene, task trees, FU start/attempt/finish, state
transitions, replans and summary. Poses and camera frames are not read back as events.
A file without footer (a killed run) is cut after its last complete message and read with
``RrdReader(...).stream()``.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from executor.events import LogMessage
from executor.read.recording import Recording
from executor.record import event_columns as EC
from executor.record import layout as L
from foon.errors import FoonError

RRD_FILE_HEADER = 12  # "RRF2", version, options
_RRD_FRAME = struct.Struct("<QQ")  # message kind, payload length
RRD_KIND_END = 0  # the footer (manifest) frame
TIME_INDEX = "sim_time"  # the timeline whose value is each event's time
# the entities where the Rerun sink records events (executor.record.rerun_sink)
RRD_ENTITIES = frozenset(
    f"/{e}"
    for e in (
        L.ENTITY_RUN,
        L.ENTITY_SCENE,
        L.ENTITY_TREE_DOC,
        L.ENTITY_FU_CURRENT,
        L.ENTITY_FU_ATTEMPTS,
        L.ENTITY_FU,
        L.ENTITY_STATE,
        L.ENTITY_LOG,
    )
)
RRD_OTHER_EVENTS = f"/{L.ENTITY_OTHER_EVENTS}/"  # event types the sink has no handler for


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
    """Read a ``.rrd`` written by the Rerun sink: its events, in recorded order, each at its sim time.

    A file without footer (a killed run) is cut after its last complete message and read with
    ``RrdReader(...).stream()``, which needs no footer. Compared with an MCAP it has no ``/tf``,
    log or camera messages.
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
    rows: list[tuple[int, int, dict[str, Any]]] = []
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
                if chunk.is_static or not (ent in RRD_ENTITIES or ent.startswith(RRD_OTHER_EVENTS)):
                    continue
                rows.extend(_chunk_events(chunk.to_record_batch()))
        except (RuntimeError, OSError, ValueError, TypeError, KeyError) as e:  # a damaged chunk or row
            error = f"{type(e).__name__}: {e}"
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


def _plain_batch(rb: Any) -> Any:
    """Time columns as integer nanoseconds (exact; a wall-clock timeline would not even convert to
    Python datetimes)."""
    import pyarrow as pa

    cols = [
        c.cast(pa.int64()) if pa.types.is_duration(c.type) or pa.types.is_timestamp(c.type) else c
        for c in rb.columns
    ]
    return pa.RecordBatch.from_arrays(cols, names=rb.schema.names)


def _event_columns(rb: Any) -> dict[str, list[tuple[str, int]]]:
    """``{archetype: [(field name, column index)]}`` for the event archetypes of a record batch."""
    out: dict[str, list[tuple[str, int]]] = {}
    for k, f in enumerate(rb.schema):
        meta = f.metadata or {}
        arch = meta.get(b"rerun:archetype", b"").decode()
        if EC.kind_of(arch) is None:
            continue
        comp = meta.get(b"rerun:component", f.name.encode()).decode()
        out.setdefault(arch, []).append((comp[len(arch) + 1 :] if comp.startswith(arch + ":") else comp, k))
    return out


def _chunk_events(rb: Any) -> list[tuple[int, int, dict[str, Any]]]:
    """``(event_number, sim_ns, event)`` for each event row of one chunk."""
    groups = _event_columns(rb)
    if not groups:
        return []
    rb = _plain_batch(rb)
    names = rb.schema.names
    times = rb.column(names.index(TIME_INDEX)).to_pylist() if TIME_INDEX in names else None
    out = []
    for arch, cols in groups.items():
        values = {name: rb.column(k).to_pylist() for name, k in cols}
        for row in range(rb.num_rows):
            comps = {}
            for name, col in values.items():
                v = col[row]
                if v is None:  # this archetype has no value in this row
                    continue
                if not isinstance(v, list) or len(v) != 1:
                    raise ValueError(f"{arch}:{name} holds {len(v) if isinstance(v, list) else v!r} values")
                comps[name] = v[0]
            if not comps:
                continue
            decoded = EC.decode(arch, comps)
            if decoded is None:
                continue
            number, body = decoded
            if number < 0:
                raise ValueError(f"{arch} row without {EC.ORDER}")
            t = times[row] if times is not None and times[row] is not None else 0
            out.append((number, int(t), body))
    return out


def _rrd_events(rows: list[tuple[int, int, dict[str, Any]]]) -> tuple[list[dict[str, Any]], list[int]]:
    """The recorded events in recording order (by ``event_number``), and the time of each."""
    rows.sort(key=lambda r: r[0])
    numbers = [r[0] for r in rows]
    if len(set(numbers)) != len(numbers):
        raise ValueError("two events share one event_number")
    events = [r[2] for r in rows if r[2]["type"] != LogMessage.kind]
    times = [r[1] for r in rows if r[2]["type"] != LogMessage.kind]
    return events, times
