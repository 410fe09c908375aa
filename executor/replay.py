"""Replay a recorded run offline: its timeline, a Rerun copy of an MCAP, and the determinism audit.

* :func:`timeline` turns a :class:`~executor.record.read.Recording` (.mcap or .rrd) into one row per
  executed FU: index, plan revision, motion, every attempt with its outcome and why, the FU's
  outcome, its state transitions, and its sim (and, when recorded, wall) time.
* :func:`to_rrd` feeds the recovered events to the recorder's Rerun sink, so an MCAP becomes the same
  ``.rrd`` a live run would have written (``foon replay run.mcap --to-rrd run.rrd``).
* :func:`resim` re-executes the run from its recorded inputs (paths checked against their SHA-256;
  a bundled-example file that moved resolves inside the package) and seed, records the new events
  through the MCAP sink, and compares every message with the recording: the run is deterministic
  when poses and events are bit-identical. Input paths (and so the input metadata) may differ, and
  wall-clock fields are ignored; anything else is named as the first divergence.

The golden recording under ``recordings/golden/`` is regenerated with one command, from the repository
root::

    foon run --goal salad --method h1 --seed 6 --max-retries 1 --max-replans 1 --out recordings/golden

(the bundled example; a retried FU, a replan, state transitions; about 0.5 MB).
"""

from __future__ import annotations

import hashlib
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import orjson

from executor.record import layout as L
from executor.record.read import RawMessage, Recording, events_from_recording, read_mcap
from foon.errors import FoonError
from foon.model import FoonObject

GOLDEN_COMMAND = (
    "foon run --goal salad --method h1 --seed 6 --max-retries 1 --max-replans 1 --out recordings/golden"
)


# -- the timeline -------------------------------------------------------------------------------
@dataclass(frozen=True)
class AttemptRow:
    attempt: int  # 0-based
    outcome: str
    why: str
    sim_ns_end: int
    steps: int | None = None
    draw: float | None = None
    rate: float | None = None


@dataclass(frozen=True)
class FURow:
    index: int
    revision: int  # which plan it came from (0: the first, k: the k-th replan)
    plan_index: int | None
    motion: str
    family: str | None
    outcome: str  # succeeded | failed | unfinished
    why: str
    attempts: tuple[AttemptRow, ...]
    transitions: tuple[str, ...]
    sim_ns_start: int
    sim_ns_end: int | None
    steps: int | None
    wall_s: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "revision": self.revision,
            "plan_index": self.plan_index,
            "motion": self.motion,
            "family": self.family,
            "outcome": self.outcome,
            "why": self.why,
            "attempts": [a.__dict__ for a in self.attempts],
            "transitions": list(self.transitions),
            "sim_ns_start": self.sim_ns_start,
            "sim_ns_end": self.sim_ns_end,
            "steps": self.steps,
            "wall_s": self.wall_s,
        }


@dataclass(frozen=True)
class Timeline:
    path: str
    format: str
    status: str  # the reader's status line: complete / truncated, N recovered
    truncated: bool
    header: dict[str, Any]
    rows: tuple[FURow, ...]
    replans: tuple[dict[str, Any], ...]
    summary: dict[str, Any] | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "path": self.path,
            "format": self.format,
            "status": self.status,
            "truncated": self.truncated,
            "header": self.header,
            "fus": [r.to_dict() for r in self.rows],
            "replans": list(self.replans),
            "summary": self.summary,
        }


def _describe(o: dict[str, Any] | None) -> str:
    return FoonObject.from_dict(o).describe() if o else "∅"


def _transition_text(t: dict[str, Any]) -> str:
    if "before_text" in t:  # .rrd: only the text was recorded
        return f"{t['label']}: {t['before_text']} → {t['after_text']}"
    after = _describe(t["after"]) if t["after"] else "consumed"
    return f"{t['label']}: {_describe(t['before'])} → {after}"


def timeline(rec: Recording) -> Timeline:
    revision = -1
    rev_at: dict[int, int] = {}
    for e in rec.events:
        if e["type"] == "task_tree":
            revision = e.get("revision", revision + 1)
        elif e["type"] == "fu_started":
            rev_at[e["index"]] = max(revision, 0)
    rows = []
    for fu in rec.fus():
        s, fin = fu.started, fu.finished
        rows.append(
            FURow(
                index=fu.index,
                revision=rev_at.get(fu.index, 0),
                plan_index=s.get("plan_index"),
                motion=s["motion"],
                family=s.get("family"),
                outcome=fu.outcome,
                why=fin.get("why", "") if fin else "",
                attempts=tuple(
                    AttemptRow(
                        a["attempt"],
                        a["outcome"],
                        a["why"],
                        a["sim_ns_end"],
                        a.get("steps"),
                        a.get("draw"),
                        a.get("rate"),
                    )
                    for a in fu.attempts
                ),
                transitions=tuple(_transition_text(t) for t in fu.transitions),
                sim_ns_start=s.get("sim_ns", 0),
                sim_ns_end=fin["sim_ns"] if fin else None,
                steps=fin.get("steps") if fin else None,
                wall_s=fin.get("wall_s") if fin else None,
            )
        )
    h = rec.header or {}
    header = {k: h[k] for k in ("run_id", "method", "semantics", "seed") if k in h}
    if h.get("goal"):
        header["goal"] = h["goal"] if isinstance(h["goal"], str) else _describe(h["goal"])
    return Timeline(
        rec.path,
        rec.format,
        rec.status_line(),
        rec.truncated,
        header,
        tuple(rows),
        tuple(rec.replans),
        rec.summary,
    )


# -- MCAP -> .rrd -------------------------------------------------------------------------------
def to_rrd(rec: Recording, out: str | Path) -> Path:
    """Write ``rec`` as a ``.rrd`` through the Rerun sink (temporary name, renamed when complete)."""
    import os

    from executor.record.rerun_sink import RerunSink, recording_id_for

    if rec.format != "mcap":
        raise FoonError("--to-rrd reads an MCAP recording", rec.path)
    dst = Path(out)
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(f".{dst.name}.partial")
    run_id = (rec.header or {}).get("run_id")
    sink = RerunSink(tmp, recording_id=recording_id_for(run_id) if run_id else None, camera=bool(rec.camera))
    try:
        for ev in events_from_recording(rec):
            sink.handle(ev)
    except BaseException:
        sink.close()
        tmp.unlink(missing_ok=True)  # nothing half-written is left behind
        raise
    sink.close()
    os.replace(tmp, dst)
    return dst


# -- re-simulation ------------------------------------------------------------------------------
@dataclass(frozen=True)
class ResimResult:
    identical: bool
    messages: int  # messages compared
    poses: int  # pose samples compared
    first_divergence: str | None
    notes: tuple[str, ...] = ()
    status: str = ""  # the re-run's status

    def to_dict(self) -> dict[str, Any]:
        return {
            "identical": self.identical,
            "messages": self.messages,
            "poses": self.poses,
            "first_divergence": self.first_divergence,
            "notes": list(self.notes),
            "status": self.status,
        }


def _sha256(p: Path) -> str:
    return hashlib.sha256(p.read_bytes()).hexdigest()


def resolve_input(role: str, path: str, sha256: str) -> Path:
    """The recorded input file: the bundled example's when recorded as such (``foon/examples/<name>``,
    see ``InputDigest.of``) or when a moved bundled file matches the digest, else at its path."""
    from foon import examples

    p = Path(path)
    bundled = examples.EXAMPLE_DIR / p.name
    candidates = [bundled, p] if path == f"foon/examples/{p.name}" else [p, bundled]
    for c in candidates:
        if c.is_file() and _sha256(c) == sha256:
            return c
    why = "changed since the run (SHA-256 differs)" if p.is_file() else "not found"
    raise FoonError(f"recorded {role} input {why}", path)


def resim(rec: Recording) -> ResimResult:
    """Re-execute ``rec`` from its recorded inputs and seed; compare every message bit for bit."""
    from executor.commands.run import load_problem
    from executor.record.mcap_sink import McapSink
    from executor.runner import RunConfig
    from foon.retrieval import retrieve

    if rec.format != "mcap":
        raise FoonError("--resim needs the MCAP recording (the .rrd does not keep the inputs)", rec.path)
    h = rec.header
    if h is None:
        raise FoonError("no run header in the recording", rec.path)
    paths: dict[str, str] = {}
    notes: list[str] = []
    for i in h["inputs"]:
        p = resolve_input(i["role"], i["path"], i["sha256"])
        if str(p) != i["path"]:
            notes.append(f"{i['role']}: {i['path']} resolved to {p}")
        paths[i["role"]] = str(p)
    problem = load_problem(
        [paths["foon"]] if "foon" in paths else [],
        orjson.dumps(h["goal"]).decode(),
        kitchen=paths.get("kitchen"),
        motions=paths.get("motions"),
        utensils=paths.get("utensils"),
        goals=paths.get("goals"),
    )
    fields = set(RunConfig.__dataclass_fields__)
    settings = {k: v for k, v in h.get("settings", {}).items() if k in fields}
    if "camera_size" in settings:
        settings["camera_size"] = tuple(settings["camera_size"])
    config = RunConfig(**settings)
    tree = retrieve(
        problem.foon,
        problem.goal,
        problem.kitchen,
        h["method"],
        h["semantics"],
        problem.motions,
        problem.utensils,
        inputs=problem.inputs,
    )
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / L.RUN_MCAP
        sink = McapSink(out)
        try:
            result = problem.execute(tree, config, [sink], h["run_id"])
        finally:
            sink.close()
        fresh = read_mcap(out, keep_raw=True)
    old = rec if rec.order else read_mcap(rec.path, keep_raw=True)
    div, n, poses = compare_messages(old.order, fresh.order, paths_may_differ=bool(notes))
    return ResimResult(div is None, n, poses, div, tuple(notes), getattr(result, "status", ""))


def _strip(v: Any, *, paths: bool) -> Any:
    if isinstance(v, dict):
        out = {k: _strip(x, paths=paths) for k, x in v.items() if not k.startswith("wall")}
        if paths and "role" in out and "sha256" in out:
            out.pop("path", None)
        return out
    if isinstance(v, list):
        return [_strip(x, paths=paths) for x in v]
    return v


def _first_difference(a: Any, b: Any, where: str = "") -> str:
    if type(a) is not type(b):
        return f"{where or '(root)'}: {a!r} vs {b!r}"
    if isinstance(a, dict):
        for k in list(a) + [k for k in b if k not in a]:
            if a.get(k, _MISSING) != b.get(k, _MISSING):
                return _first_difference(
                    a.get(k, _MISSING), b.get(k, _MISSING), f"{where}.{k}" if where else k
                )
    if isinstance(a, list):
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            if x != y:
                return _first_difference(x, y, f"{where}[{i}]")
        if len(a) != len(b):
            return f"{where}: {len(a)} vs {len(b)} items"
    shown_a, shown_b = repr(a), repr(b)
    if len(shown_a) > 80:
        shown_a, shown_b = shown_a[:77] + "...", shown_b[:77] + "..."
    return f"{where or '(root)'}: {shown_a} vs {shown_b}"


_MISSING = object()


def compare_messages(
    old: tuple[RawMessage, ...], new: tuple[RawMessage, ...], *, paths_may_differ: bool = False
) -> tuple[str | None, int, int]:
    """The first divergence between two recordings' messages (None: bit-identical), the number of
    messages compared and of pose samples among them. Bodies equal byte for byte are equal; others
    are compared without their wall-clock fields (and input paths, when they were re-resolved)."""
    poses = 0
    for k, (a, b) in enumerate(zip(old, new, strict=False)):
        if a.topic == L.TOPIC_TF:
            poses += 1
        if a.topic != b.topic or a.log_time != b.log_time:
            return (
                f"message {k}: recorded {a.topic} at {a.log_time} ns, re-run {b.topic} at {b.log_time} ns",
                k,
                poses,
            )
        if a.data == b.data:
            continue
        da, db = orjson.loads(a.data), orjson.loads(b.data)
        sa = _strip(da, paths=paths_may_differ)
        sb = _strip(db, paths=paths_may_differ)
        if sa == sb:
            continue
        what = f"{a.topic} ({da.get('type')})" if isinstance(da, dict) and "type" in da else a.topic
        return f"message {k}, {what} #{a.sequence}: {_first_difference(sa, sb)}", k, poses
    if len(old) != len(new):
        k = min(len(old), len(new))
        longer = old if len(old) > len(new) else new
        who = "recording" if longer is old else "re-run"
        return f"message {k}: the {who} goes on ({longer[k].topic}), the other ends", k, poses
    return None, len(old), poses
