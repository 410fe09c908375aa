"""The in-memory form of a recording (.mcap or .rrd): :class:`Recording` and its parts.

Readers (:mod:`executor.read.mcap`, :mod:`executor.read.rrd`) build it; replay, diff and audit read it.
Event bodies are ``Event.to_dict()`` dicts in recorded order; the ``/tf`` pose messages stay raw bytes
until :meth:`Recording.poses` decodes them, so a timeline replay does not pay for them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import orjson

from executor import events as E
from executor.record import layout as L
from foon.errors import FoonError
from foon.model import FoonObject

_loads = orjson.loads  # the same values as json.loads (floats round-trip exactly), 2-4x faster

EVENT_TOPICS = frozenset(
    {
        L.TOPIC_RUN,
        L.TOPIC_SCENE,
        L.TOPIC_TASK_TREE,
        L.TOPIC_FU,
        L.TOPIC_STATE,
        L.TOPIC_REPLAN,
        L.TOPIC_SUMMARY,
    }
)
SUMMARY_KEYS = (
    "status",
    "reason",
    "fus_executed",
    "fus_succeeded",
    "attempts",
    "replans",
    "sim_ns",
    "steps",
    "goal_made",
)
LEVEL_NAMES = {1: "debug", 2: "info", 3: "warning", 4: "error", 5: "fatal"}


class RawMessage(NamedTuple):
    """One recorded message, undecoded (a named tuple: immutable, and cheap to make by the thousand)."""

    topic: str
    schema: str
    log_time: int
    sequence: int
    data: bytes
    pos: int = 0  # position among all messages of the file (0-based, file order)


@dataclass(frozen=True)
class RecordedFU:
    """Everything recorded about one executed FU."""

    index: int
    started: dict[str, Any]
    attempts: tuple[dict[str, Any], ...]
    finished: dict[str, Any] | None
    transitions: tuple[dict[str, Any], ...]

    @property
    def outcome(self) -> str:
        return self.finished["outcome"] if self.finished else "unfinished"


@dataclass(frozen=True)
class PoseTrack:
    """All recorded pose samples: ``positions`` (T, N, 3), ``quats_xyzw`` (T, N, 4), ``sim_ns`` (T,)."""

    bodies: tuple[str, ...]
    sim_ns: np.ndarray
    positions: np.ndarray
    quats_xyzw: np.ndarray


@dataclass(frozen=True)
class Recording:
    path: str
    format: str  # "mcap" | "rrd"
    events: tuple[dict[str, Any], ...]  # foon.* event bodies in recorded order (each has "type")
    event_times: tuple[int, ...]  # log_time of each of ``events`` (MCAP); sim_ns for .rrd
    event_pos: tuple[int, ...] = ()  # file position of each of ``events``
    topics: tuple[str, ...] = ()  # the topic of every message, in file order
    logs: tuple[RawMessage, ...] = ()
    tf: tuple[RawMessage, ...] = ()
    camera: tuple[RawMessage, ...] = ()
    timings: tuple[dict[str, Any], ...] = ()
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    attachments: dict[str, bytes] = field(default_factory=dict)
    schemas: dict[str, bytes] = field(default_factory=dict)  # schema name -> schema data
    order: tuple[RawMessage, ...] = ()  # every message in file order (``keep_raw=True`` only)
    messages: int = 0  # messages read
    complete: bool = True  # the file ended properly (MCAP footer / .rrd footer)
    error: str | None = None  # what stopped the read, when it stopped early
    statistics: dict[str, Any] | None = None  # MCAP summary statistics, when present
    integrity: tuple[str, ...] = ()  # integrity problems found while reading (``validate_crcs``)

    # -- typed views ------------------------------------------------------------------------
    @property
    def truncated(self) -> bool:
        return not self.complete

    def of_type(self, kind: str) -> list[dict[str, Any]]:
        return [e for e in self.events if e["type"] == kind]

    @property
    def header(self) -> dict[str, Any] | None:
        return next((e for e in self.events if e["type"] == E.RunStarted.kind), None)

    @property
    def scene(self) -> dict[str, Any] | None:
        return next((e for e in self.events if e["type"] == E.SceneBuilt.kind), None)

    @property
    def summary(self) -> dict[str, Any] | None:
        return next((e for e in self.events if e["type"] == E.RunFinished.kind), None)

    @property
    def task_trees(self) -> list[dict[str, Any]]:
        return self.of_type(E.TaskTreeReady.kind)

    @property
    def transitions(self) -> list[dict[str, Any]]:
        return self.of_type(E.StateTransition.kind)

    @property
    def replans(self) -> list[dict[str, Any]]:
        return self.of_type(E.Replanned.kind)

    def fus(self) -> list[RecordedFU]:
        """One record per ``fu_started``, with its attempts, finish and state transitions."""
        order: list[int] = []
        parts: dict[int, dict[str, Any]] = {}
        for e in self.events:
            t = e["type"]
            if t == E.FUStarted.kind:
                idx = e["index"]
                order.append(idx)
                parts[idx] = {"started": e, "attempts": [], "finished": None, "transitions": []}
            elif t in (E.FUAttempt.kind, E.FUFinished.kind, E.StateTransition.kind):
                p = parts.get(e["index"])
                if p is None:
                    continue
                if t == E.FUAttempt.kind:
                    p["attempts"].append(e)
                elif t == E.FUFinished.kind:
                    p["finished"] = e
                else:
                    p["transitions"].append(e)
        return [
            RecordedFU(i, p["started"], tuple(p["attempts"]), p["finished"], tuple(p["transitions"]))
            for i, p in ((i, parts[i]) for i in order)
        ]

    def status_line(self) -> str:
        if self.complete and self.error is None:
            return f"complete, {self.messages} messages"
        what = "truncated" if not self.complete else "damaged"
        return f"{what}, {self.messages} recovered ({self.error})"

    def comparable_meta(self) -> dict[str, Any]:
        """Fields ``foon diff`` compares between runs (no ids, paths or wall-clock); only the fields
        this recording has (a ``.rrd`` keeps fewer than an MCAP)."""
        out: dict[str, Any] = {}
        h = self.header
        if h is not None:
            for k in ("method", "semantics", "seed", "settings"):
                if k in h:
                    out[k] = h[k]
            g = h.get("goal")
            if g:
                out["goal"] = g if isinstance(g, str) else FoonObject.from_dict(g).describe()
            if "inputs" in h:
                out["inputs"] = sorted(f"{i['role']} {i['sha256']}" for i in h["inputs"])
        s = self.summary
        if s is not None:
            for k in SUMMARY_KEYS:
                if k in s:
                    out[k] = s[k]
            if "final_state" in s:
                out["final_state"] = sorted(FoonObject.from_dict(o).describe() for o in s["final_state"])
        out["truncated"] = self.truncated
        return out

    def poses(self) -> PoseTrack | None:
        """Decode the ``/tf`` messages into arrays (None when the recording has none).

        A message holds the bodies that moved (see ``McapSink.on_pose_batch``); a body missing
        from a sample keeps its pose from the sample before, and is NaN before its first message.
        Bodies are in order of first appearance (the scene's order, from the first key frame).
        """
        if not self.tf:
            return None
        index: dict[str, int] = {}
        times = np.empty(len(self.tf), dtype=np.int64)
        ks: list[int] = []
        bodies: list[int] = []
        vals: list[tuple[float, ...]] = []
        for k, m in enumerate(self.tf):
            times[k] = m.log_time
            try:
                for t in _loads(m.data)["transforms"]:
                    i = index.setdefault(t["child_frame_id"], len(index))
                    p, q = t["translation"], t["rotation"]
                    ks.append(k)
                    bodies.append(i)
                    vals.append((p["x"], p["y"], p["z"], q["x"], q["y"], q["z"], q["w"]))
            except (ValueError, KeyError, TypeError) as e:  # orjson.JSONDecodeError is a ValueError
                what = f"{type(e).__name__}: {e}"
                raise FoonError(
                    f"{L.TOPIC_TF} message {m.sequence} is not a FrameTransforms ({what})", self.path
                ) from None
        n_t, n_b = len(self.tf), len(index)
        fresh = np.full((n_t, n_b, 7), np.nan)
        written = np.zeros((n_t, n_b), dtype=bool)
        if vals:
            fresh[ks, bodies] = np.asarray(vals, dtype=np.float64)
            written[ks, bodies] = True
        # carry each body's last written pose forward: the sample each entry comes from
        src = np.maximum.accumulate(np.where(written, np.arange(n_t)[:, None], 0), axis=0)
        full = fresh[src, np.arange(n_b)[None, :]]
        return PoseTrack(tuple(index), times, full[..., :3].copy(), full[..., 3:].copy())
