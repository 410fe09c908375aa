"""Read a ``.rrd`` written by the Rerun sink back into a :class:`~executor.read.recording.Recording`.

It keeps less than an MCAP: the sink's FU rows (index, motion, outcome, attempts, timing), attempt and
state-transition lines and the run header/summary values, not the FUs' objects or the poses as events.
A file without footer (a killed run) is cut after its last complete message and read with
``RrdReader(...).stream()``.
"""

from __future__ import annotations

import re
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from executor.read.recording import Recording
from executor.record import layout as L
from foon.errors import FoonError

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
