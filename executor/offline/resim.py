"""The determinism audit: re-execute a recorded run and compare it with the recording bit for bit.

:func:`resim` re-executes the run from its recorded inputs (paths checked against their SHA-256; a
bundled-example file that moved resolves inside the package) and seed through the public API
(:func:`foon.retrieve`, :func:`executor.run`), records the new events as MCAP, and compares every
message with the recording: the run is deterministic when poses and events are bit-identical. Input
paths (and so the input metadata) may differ, and wall-clock fields are ignored; anything else is
named as the first divergence.
"""

from __future__ import annotations

import hashlib
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import orjson

from executor.read import RawMessage, Recording, read_mcap, read_recording
from executor.record import layout as L
from executor.result import RunConfig
from executor.run_api import run
from foon.errors import FoonError
from foon.problem import load_problem, retrieve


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


def _sha256(p: Path) -> str | None:
    """The digest of a regular file within the input size limit (None for anything else)."""
    from foon.parser import read_bytes

    try:
        return hashlib.sha256(read_bytes(p)).hexdigest()
    except FoonError:
        return None


# Bounds on the run settings a recording header gives (a hostile header must not make the re-run
# endless: a timestep of 1e-9 s, a pose rate of 1e12 Hz, a million retries).
SETTING_BOUNDS: dict[str, tuple[float, float]] = {
    "seed": (0, 2**63 - 1),
    "max_retries": (0, 100),
    "max_replans": (0, 100),
    "camera_hz": (0.1, 120.0),
    "pose_hz": (0.1, 1000.0),
    "timestep": (1e-4, 0.05),
    "default_rate": (0.0, 1.0),
}


def bounded_settings(settings: Any, where: str) -> dict[str, Any]:
    """The header's settings that :class:`RunConfig` has, each checked against its bounds."""
    import math

    if not isinstance(settings, dict):
        raise FoonError("header field 'settings' is not an object", where)
    fields = RunConfig.__dataclass_fields__
    out: dict[str, Any] = {}
    for k, v in settings.items():
        if k not in fields:
            continue
        default = getattr(RunConfig(), k)
        if k == "camera_size":
            ok = isinstance(v, list) and len(v) == 2 and all(type(x) is int and 16 <= x <= 4096 for x in v)
            v = tuple(v) if ok else v
        elif isinstance(default, bool):
            ok = type(v) is bool
        elif isinstance(default, str):
            ok = isinstance(v, str) and len(v) <= 64
        else:
            lo, hi = SETTING_BOUNDS.get(k, (-math.inf, math.inf))
            num = type(v) in (int, float) and (type(v) is int or isinstance(default, float))
            ok = num and math.isfinite(v) and lo <= v <= hi
        if not ok:
            raise FoonError(f"header field 'settings.{k}' is out of range: {str(v)[:40]}", where)
        out[k] = v
    return out


def resolve_input(
    role: str, path: str, sha256: str, *, recording_dir: Path | None = None, inputs: Path | None = None
) -> Path:
    """The recorded input file, looked for only where the user said: the bundled example's
    (``foon/examples/<name>``), the recording's own directory, or ``inputs`` (``--inputs DIR``),
    each by the recorded file's name and matched by its SHA-256. The path the recording names is
    never opened: a recording could name ``/etc/shadow`` or ``../../``."""
    from foon import examples

    base = Path(path.replace("\\", "/")).name
    if not base or base in (".", ".."):
        raise FoonError(f"recorded {role} input has no file name", path)
    candidates = [examples.EXAMPLE_DIR / base]
    for d in (inputs, recording_dir):
        if d is not None:
            candidates.append(d / base)
    for c in candidates:
        if c.is_file() and _sha256(c) == sha256:
            return c
    looked = ", ".join(str(d) for d in (inputs, recording_dir) if d is not None) or "the bundled example"
    raise FoonError(
        f"recorded {role} input {base!r} with that SHA-256 not found in {looked}"
        " (give its directory as inputs)",
        path,
        field="inputs",
    )


def resim(recording: Recording | str | Path, *, inputs: str | Path | None = None) -> ResimResult:
    """Re-execute a recording (an MCAP, or a run directory) from its recorded inputs and seed; compare
    every message bit for bit. Inputs are found by name and digest in the bundled example, the
    recording's directory and ``inputs`` (see :func:`resolve_input`)."""
    rec = recording if isinstance(recording, Recording) else read_recording(recording, keep_raw=True)
    if rec.format != "mcap":
        raise FoonError(
            "re-simulation needs the MCAP recording (the .rrd does not keep the inputs)", rec.path
        )
    h = rec.header
    if h is None:
        raise FoonError("no run header in the recording", rec.path)
    paths: dict[str, str] = {}
    notes: list[str] = []
    rec_dir = Path(rec.path).parent
    inputs_dir = Path(inputs) if inputs is not None else None
    if inputs_dir is not None and not inputs_dir.is_dir():
        raise FoonError(f"{inputs_dir} is not a directory", field="inputs")
    for i in h["inputs"]:
        p = resolve_input(i["role"], i["path"], i["sha256"], recording_dir=rec_dir, inputs=inputs_dir)
        if str(p) != i["path"]:
            notes.append(f"{i['role']}: {i['path']} resolved to {p}")
        paths[i["role"]] = str(p)
    problem = load_problem(
        [paths["foon"]] if "foon" in paths else [],
        goal=orjson.dumps(h["goal"]).decode(),
        kitchen=paths.get("kitchen"),
        motions=paths.get("motions"),
        utensils=paths.get("utensils"),
        goals=paths.get("goals"),
    )
    config = RunConfig(**bounded_settings(h.get("settings", {}), rec.path))
    tree = retrieve(problem, h["method"], h["semantics"])
    with tempfile.TemporaryDirectory() as tmp:
        result = run(tree, problem, config=config, out=tmp, record=("mcap",), run_id=h["run_id"])
        fresh = read_mcap(Path(tmp) / L.RUN_MCAP, keep_raw=True)
    old = rec if rec.order else read_mcap(rec.path, keep_raw=True)
    div, n, poses = compare_messages(old.order, fresh.order, paths_may_differ=bool(notes))
    return ResimResult(div is None, n, poses, div, tuple(notes), result.status)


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
