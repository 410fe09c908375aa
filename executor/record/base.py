"""The one recorder interface: sinks of the executor's event stream, and fan-out to several.

A sink implements :class:`executor.events.EventSink` (``handle``/``close``). :class:`Recorder`
is the common base of the file sinks: it dispatches each event to ``on_<kind>`` (unknown kinds
are ignored, so a new event type never breaks an old sink), turns an event into its message
body (wall-clock fields dropped unless asked) and tracks the latest simulation time for events
that carry none. :class:`FanOut` feeds the same events to every sink; adding a sink touches no
executor code.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from executor.events import Event, EventSink, deterministic_dict


def event_body(event: Event, wall_clock: bool) -> dict[str, Any]:
    """The recorded form of ``event``: ``to_dict()``, without ``wall*`` fields unless ``wall_clock``."""
    return event.to_dict() if wall_clock else deterministic_dict(event)


def foxglove_time(ns: int) -> dict[str, int]:
    """Integer nanoseconds as a Foxglove ``{sec, nsec}`` time."""
    sec, nsec = divmod(int(ns), 1_000_000_000)
    return {"sec": sec, "nsec": nsec}


def pose_changes(
    last: np.ndarray | None, positions: np.ndarray, quats_xyzw: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Which body poses of a :class:`PoseBatch` differ (bit for bit) from the sample before.

    Returns ``(changed, last)``: ``changed`` (T, N) bool — every body counts as changed in the first
    sample when ``last`` is None — and the bits of the batch's final sample ((N, 7) int64,
    translation + quaternion), to pass as ``last`` with the next batch. The values of the changed
    poses are :func:`pose_values`. Most bodies rest most of the time; the sinks format or send only
    what moved. The translation and the quaternion are compared apart (no (T, N, 7) copy), each as
    its 64-bit patterns, and a body's flags are or-ed by hand: numpy's ``any`` over an axis of 3 or
    4 costs six times more than the comparison itself.
    """
    pos = np.ascontiguousarray(positions, dtype=np.float64).view(np.int64)
    quat = np.ascontiguousarray(quats_xyzw, dtype=np.float64).view(np.int64)
    changed = np.empty(pos.shape[:2], dtype=bool)
    if last is None:
        changed[0] = True
    else:
        changed[0] = _any3(pos[0] != last[:, :3]) | _any4(quat[0] != last[:, 3:])
    changed[1:] = _any3(pos[1:] != pos[:-1]) | _any4(quat[1:] != quat[:-1])
    return changed, np.concatenate([pos[-1], quat[-1]], axis=1)


def pose_values(positions: np.ndarray, quats_xyzw: np.ndarray, rows: Any, bodies: Any) -> np.ndarray:
    """The poses at ``(rows, bodies)`` (index arrays, or a row array and one body) as (M, 7) float64
    translation + quaternion: the rows of ``concatenate([positions, quats_xyzw], axis=2)`` there."""
    pos = np.asarray(positions, dtype=np.float64)[rows, bodies]
    quat = np.asarray(quats_xyzw, dtype=np.float64)[rows, bodies]
    return np.concatenate([pos.reshape(-1, 3), quat.reshape(-1, 4)], axis=1)


def _any3(ne: np.ndarray) -> np.ndarray:
    """``ne.any(axis=-1)`` for a last axis of 3."""
    return ne[..., 0] | ne[..., 1] | ne[..., 2]


def _any4(ne: np.ndarray) -> np.ndarray:
    """``ne.any(axis=-1)`` for a last axis of 4 (bools: one byte each, 4 bytes as one 32-bit word)."""
    return np.ascontiguousarray(ne).view(np.uint32)[..., 0] != 0


class Recorder:
    """Base of the sinks: ``handle`` calls ``self.on_<event.kind>(event)`` when it exists."""

    def __init__(self, *, wall_clock: bool = False) -> None:
        self.wall_clock = wall_clock
        self.now_ns = 0  # latest simulation time seen
        self._handlers: dict[str, Callable[[Any], None] | None] = {}

    def body(self, event: Event) -> dict[str, Any]:
        return event_body(event, self.wall_clock)

    def handle(self, event: Event) -> None:
        kind = event.kind
        try:
            fn = self._handlers[kind]
        except KeyError:
            fn = self._handlers[kind] = getattr(self, f"on_{kind}", None)
        t = getattr(event, "sim_ns", None)
        if isinstance(t, int):
            self.now_ns = max(self.now_ns, t)
        if fn is not None:
            fn(event)

    def close(self) -> None:
        """Release what the sink holds (files, streams); nothing for an in-memory sink."""


class FanOut:
    """An :class:`EventSink` that forwards every event to each of ``sinks``, in order."""

    def __init__(self, sinks: Sequence[EventSink]) -> None:
        self.sinks = tuple(sinks)
        self._closed = False

    def handle(self, event: Event) -> None:
        for s in self.sinks:
            s.handle(event)

    def close(self) -> None:
        """Close every sink (each once), then re-raise the first error any of them raised."""
        if self._closed:
            return
        self._closed = True
        first: BaseException | None = None
        for s in self.sinks:
            try:
                s.close()
            except BaseException as e:
                first = first or e
        if first is not None:
            raise first
