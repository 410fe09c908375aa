"""Rerun's Viewer Control API, spoken to the web viewer in the page (test helper of ``rerun_web_helpers.py``).

The web viewer's page keeps its ``WebHandle`` as ``window._handle``; ``viewer_control(bytes)``
takes an encoded ``rerun.viewer_control.v1alpha1.ViewerControlRequest`` and resolves to the encoded
response, and ``viewer_state()`` returns an encoded ``GetStateResponse`` at once. This is the API
``rerun.Viewer.set_time`` / ``get_state`` drive over gRPC for the native viewer (rerun-sdk 0.47,
``rerun/v1alpha1/viewer_control.proto``); the page has no gRPC endpoint for it, so the few messages
used here are encoded by hand: a seek (``set_time_cursor``) and the state (recordings, their time
cursor and play state, what is still loading). Field numbers are those of the 0.47 proto.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

PLAY_STATES = {0: "unspecified", 1: "paused", 2: "playing", 3: "following"}

# ViewerControlRequest.set_time_cursor = 6; SetTimeCursorRequest: timeline = 2 (Timeline.name = 1),
# time = 3 (TimelineTime.time = 1, int64), play_state = 5
_SET_TIME_CURSOR, _TIMELINE, _TIME, _PLAY_STATE = 6, 2, 3, 5
# GetStateResponse: recordings = 3, loading = 7; ViewerRecording: store_id = 1, current_time = 3
# (TimeCursor.time = 3 -> TimelineTime.time = 1), play_state = 5
_RECORDINGS, _LOADING = 3, 7
_REC_STORE, _REC_TIMELINES, _REC_CURSOR, _REC_PLAY = 1, 2, 3, 5
_CURSOR_TIME, _TIME_VALUE = 3, 1
# ViewerTimeline: timeline = 1 (Timeline.name = 1), time_range = 3 (TimeRange: start = 1, end = 2)
_TL_TIMELINE, _TL_RANGE = 1, 3


def _varint(n: int) -> bytes:
    n &= (1 << 64) - 1  # int64 as protobuf puts it on the wire
    out = bytearray()
    while True:
        b, n = n & 0x7F, n >> 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def _len_field(num: int, payload: bytes) -> bytes:
    return _varint(num << 3 | 2) + _varint(len(payload)) + payload


def _int_field(num: int, value: int) -> bytes:
    return _varint(num << 3) + _varint(value)


def set_time_request(timeline: str, nanos: int, *, paused: bool = True) -> bytes:
    """``ViewerControlRequest{set_time_cursor{timeline, time, play_state}}``."""
    body = _len_field(_TIMELINE, _len_field(1, timeline.encode()))
    body += _len_field(_TIME, _int_field(_TIME_VALUE, nanos))
    body += _int_field(_PLAY_STATE, 1 if paused else 2)
    return _len_field(_SET_TIME_CURSOR, body)


def decode(buf: bytes) -> dict[int, list[Any]]:
    """One level of a protobuf message: field number -> values (ints, or bytes for length-delimited)."""
    out: dict[int, list[Any]] = {}
    i = 0
    while i < len(buf):
        tag, i = _read_varint(buf, i)
        num, wire = tag >> 3, tag & 7
        if wire == 0:
            value, i = _read_varint(buf, i)
        elif wire == 2:
            n, i = _read_varint(buf, i)
            value, i = buf[i : i + n], i + n
        elif wire in (1, 5):
            size = 8 if wire == 1 else 4
            value, i = int.from_bytes(buf[i : i + size], "little"), i + size
        else:
            raise ValueError(f"unexpected wire type {wire} in a viewer-control message")
        out.setdefault(num, []).append(value)
    return out


def _read_varint(buf: bytes, i: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        b = buf[i]
        i += 1
        value |= (b & 0x7F) << shift
        shift += 7
        if b < 0x80:
            return value, i


def _signed(v: int) -> int:
    return v - (1 << 64) if v >= 1 << 63 else v


@dataclass(frozen=True)
class RecordingState:
    store_id: str
    time_ns: int | None  # the time cursor on the active timeline, if there is one
    play_state: str
    ranges: dict[str, tuple[int, int]]  # timeline -> (first, last) time of the data arrived so far


@dataclass(frozen=True)
class ViewerState:
    recordings: list[RecordingState]
    loading: int  # sources still loading


def parse_state(buf: bytes) -> ViewerState:
    top = decode(buf)
    recs = []
    for raw in top.get(_RECORDINGS, []):
        rec = decode(raw)
        time_ns = None
        for cursor in rec.get(_REC_CURSOR, []):
            for t in decode(cursor).get(_CURSOR_TIME, []):
                time_ns = _signed(decode(t).get(_TIME_VALUE, [0])[0])
        store = rec.get(_REC_STORE, [b""])[0].decode(errors="replace")
        play = PLAY_STATES.get(rec.get(_REC_PLAY, [0])[0], "unspecified")
        recs.append(RecordingState(store, time_ns, play, _ranges(rec.get(_REC_TIMELINES, []))))
    return ViewerState(recs, len(top.get(_LOADING, [])))


def _ranges(timelines: list[bytes]) -> dict[str, tuple[int, int]]:
    out = {}
    for raw in timelines:
        tl = decode(raw)
        name = decode(tl.get(_TL_TIMELINE, [b""])[0]).get(1, [b""])[0].decode(errors="replace")
        rng = decode(tl.get(_TL_RANGE, [b""])[0])
        out[name] = (_signed(rng.get(1, [0])[0]), _signed(rng.get(2, [0])[0]))
    return out


def recording(state: ViewerState) -> RecordingState | None:
    """The recording (not a blueprint store) the viewer has open, if any."""
    return next((r for r in state.recordings if r.store_id.startswith("Recording:")), None)


STATE_JS = "window._handle ? Array.from(window._handle.viewer_state()) : null"


def control_js(request: bytes) -> str:
    """A page expression that sends ``request`` and resolves to the response's bytes."""
    return f"window._handle.viewer_control(new Uint8Array({list(request)})).then(r => Array.from(r))"
