"""Writing event streams into recordings and reading the FU sequence back, shared by the recorder tests."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from mcap.reader import make_reader
from rerun.chunk import RrdReader

from executor.events import Event, EventSink
from executor.record import layout as L
from executor.record.mcap_sink import McapSink


def feed(sink: EventSink, events: Iterable[Event]) -> None:
    """Hand every event to ``sink``, then close it, as the run loop does."""
    for e in events:
        sink.handle(e)
    sink.close()


def write_mcap(path: Path, events: Iterable[Event], **kw: Any) -> Path:
    """``events`` recorded into the MCAP file ``path`` (``kw``: :class:`McapSink`'s options)."""
    feed(McapSink(path, **kw), events)
    return path


def mcap_messages(path: Path) -> list[tuple[Any, Any, Any]]:
    """Every (schema, channel, message) of an MCAP file in file order, CRCs checked."""
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        return [(sc, ch, msg) for sc, ch, msg in reader.iter_messages(log_time_order=False)]


def mcap_fu_sequence(path: Path) -> list[tuple[int, str, str]]:
    """(index, motion, outcome) of each finished FU, as the MCAP file records them."""
    out = []
    for _, ch, msg in mcap_messages(path):
        if ch.topic == L.TOPIC_FU:
            d = json.loads(msg.data)
            if d["type"] == "fu_finished":
                out.append((d["index"], d["motion"], d["outcome"]))
    return out


def rrd_fu_sequence(path: Path) -> list[tuple[int, str, str]]:
    """(index, motion, outcome) of each finished FU, as the .rrd file records them, by index."""
    out = []
    for c in RrdReader(path).stream().filter(content=f"/{L.ENTITY_FU}").to_chunks():
        d = c.to_record_batch().to_pydict()
        cols = (d[f"foon.FUFinished:{k}"] for k in ("index", "motion", "outcome"))
        out += [(i[0], m[0], o[0]) for i, m, o in zip(*cols, strict=True)]
    return sorted(out)


def scene_built(scene: Any) -> Any:
    """The SceneBuilt event the run loop sends for ``scene`` (timestep 2 ms, nothing unplaced)."""
    from executor.events import SceneBuilt
    from executor.scene.model import park_height, scene_geoms

    return SceneBuilt(
        scene.bodies,
        0.002,
        scene.model_sha256,
        scene.unknown_labels,
        (),
        scene_geoms(scene),
        park_height(scene),
    )
