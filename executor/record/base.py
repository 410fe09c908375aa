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
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which body poses of a :class:`PoseBatch` differ (bit for bit) from the sample before.

    Returns ``(values, changed, last)``: ``values`` (T, N, 7) float64 translation + quaternion,
    ``changed`` (T, N) bool — every body counts as changed in the first sample when ``last`` is
    None — and the bits of the batch's final sample, to pass as ``last`` with the next batch.
    Most bodies rest most of the time; the sinks format or send only what moved.
    """
    values = np.concatenate([positions, quats_xyzw], axis=2).astype(np.float64, copy=False)
    bits = values.view(np.int64)
    changed = np.empty(bits.shape[:2], dtype=bool)
    changed[0] = True if last is None else (bits[0] != last).any(axis=1)
    changed[1:] = (bits[1:] != bits[:-1]).any(axis=2)
    return values, changed, bits[-1].copy()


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
