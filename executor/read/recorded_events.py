"""Back from a recording to typed :mod:`executor.events` events (what ``foon replay --to-rrd`` feeds
to the Rerun sink): poses regrouped into :class:`PoseBatch` runs, log lines into :class:`LogMessage`."""

from __future__ import annotations

import base64
import dataclasses
import io
import json
from collections.abc import Iterator
from typing import Any

import numpy as np
import orjson
from PIL import Image

from executor import events as E
from executor.read.recording import LEVEL_NAMES, RawMessage, Recording
from executor.record import layout as L
from foon.errors import FoonError

_loads = orjson.loads


def _field(cls: type, name: str, v: Any) -> Any:
    if name == "inputs" and cls is E.RunStarted:
        return tuple(E.InputFile(**x) for x in v)
    if name == "bodies":
        return tuple(E.BodyInfo(**{**b, "size": tuple(b["size"]), "rgba": tuple(b["rgba"])}) for b in v)
    if name == "geoms":
        return tuple(
            E.GeomInfo(**{k: tuple(x) if isinstance(x, list) else x for k, x in g.items()}) for g in v
        )
    return tuple(v) if isinstance(v, list) else v


def event_from_dict(d: dict[str, Any]) -> E.Event:
    """The typed event of one recorded body (wall-clock fields left out take their defaults)."""
    kind = d.get("type")
    cls = E.EVENT_TYPES.get(kind)  # type: ignore[arg-type]
    if cls is None or cls in (E.PoseBatch, E.CameraFrame):
        raise FoonError(f"not a recorded event type: {kind!r}")
    try:
        return cls(**{f.name: _field(cls, f.name, d[f.name]) for f in dataclasses.fields(cls) if f.name in d})
    except (TypeError, KeyError) as e:
        raise FoonError(f"recorded {kind} event does not fit the event type: {e}") from None


DERIVED_LOG_AFTER = frozenset({L.TOPIC_TIMING, L.TOPIC_REPLAN, L.TOPIC_SUMMARY})


def executor_logs(rec: Recording) -> list[RawMessage]:
    """The ``/log`` lines that were executor :class:`LogMessage` events: the MCAP sink adds its own
    line right after each FU's timing, each replan and the summary; those are left out."""
    t = rec.topics
    return [m for m in rec.logs if not (m.pos > 0 and t[m.pos - 1] in DERIVED_LOG_AFTER)]


def events_from_recording(rec: Recording) -> Iterator[E.Event]:
    """The run's events in recorded (file) order: consecutive pose samples regrouped into one
    :class:`PoseBatch`, camera frames and executor log lines where they were recorded.

    MCAP keeps no step for a pose sample, a frame or a log line; it is recomputed from the sim
    time (the executor's clock is ``step × timestep``, the timestep being the scene's).
    """
    poses = rec.poses()
    scene = rec.scene
    dt_ns = round(scene["timestep"] * 1e9) if scene and scene.get("timestep") else 0

    def step_at(t_ns: int, fallback: int) -> int:
        return t_ns // dt_ns if dt_ns else fallback

    tf_index = {m.pos: k for k, m in enumerate(rec.tf)}
    items: list[tuple[int, str, Any]] = [(p, "ev", d) for p, d in zip(rec.event_pos, rec.events, strict=True)]
    items += [(m.pos, "tf", m) for m in rec.tf]
    items += [(m.pos, "cam", m) for m in rec.camera]
    items += [(m.pos, "log", m) for m in executor_logs(rec)]
    items.sort(key=lambda x: x[0])
    step = 0
    pending: list[int] = []

    def flush() -> Iterator[E.Event]:
        if pending and poses is not None:
            sl = np.asarray(pending)
            t = poses.sim_ns[sl]
            yield E.PoseBatch(
                sim_ns=t,
                steps=t // dt_ns if dt_ns else np.full(len(sl), step, dtype=np.int64),
                positions=poses.positions[sl],
                quats_xyzw=poses.quats_xyzw[sl],
            )
        pending.clear()

    for pos, what, x in items:
        if what == "tf":
            pending.append(tf_index[pos])
            continue
        yield from flush()
        if what == "ev":
            ev = event_from_dict(x)
            step = getattr(ev, "step", step)
            yield ev
        elif what == "cam":
            yield _camera(x, step_at(x.log_time, step))
        else:
            d = _loads(x.data)
            yield E.LogMessage(
                level=LEVEL_NAMES.get(d.get("level", 0), "info"),
                message=d.get("message", ""),
                sim_ns=x.log_time,
                step=step_at(x.log_time, step),
            )
    yield from flush()


def _camera(m: RawMessage, step: int) -> E.CameraFrame:
    d = json.loads(m.data)
    jpeg = base64.b64decode(d["data"])
    width = height = 0
    try:
        with Image.open(io.BytesIO(jpeg)) as im:
            width, height = im.size
    except Exception:  # a damaged frame keeps size 0
        pass
    return E.CameraFrame(sim_ns=m.log_time, step=step, width=width, height=height, jpeg=jpeg)
