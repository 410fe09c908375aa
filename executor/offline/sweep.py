"""Sweeps: every goal × method × semantics × seed, run on a local process pool or a Ray cluster.

A **case** is ``(goal, method, semantics, seed)``. Each ``(goal, method, semantics)`` is retrieved once,
here in the driver (its **plan**: the task tree, its digest and its predicted success, the product of
its motions' table rates); each case then runs that tree once with its seed. Unreachable plans and
retrieval errors become rows without running anything.

Workers (processes of the local pool, or Ray actors) load the problem once and keep their imports; they
receive the inputs' bytes with their SHA-256 and read the original paths when those hold the same bytes
(one machine), else a private copy (a cluster node without the files). Outcomes depend only on the
inputs, the tree, the seed and the settings, so the same case gives the same row on either backend and
any number of workers (wall-clock columns aside).

Results
-------
``DIR/journal.jsonl`` is the source of truth: one JSON line per finished case (its row and its attempt
rows), appended by the driver alone with ``O_APPEND`` and fsynced as each case finishes. Reading it
drops a torn last line (a SIGKILL mid-write) and keeps the first row of a case, so a sweep killed at any
point loses at most the cases in flight and never duplicates one. The same command on the same DIR skips
the cases the journal holds. ``runs.parquet`` (one row per case) and ``attempts.parquet`` (one row per
FU attempt) are compacted from the journal, each atomically (temporary file, then rename), when a sweep
ends, is interrupted or resumes. ``sweep.json`` holds the inputs' digests, the settings, the axes and the
plans; a DIR started with other inputs or settings is refused.
"""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import hashlib
import importlib.util
import json
import multiprocessing
import os
import platform
import re
import signal
import tempfile
import time
import traceback
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

import executor
import foon
from executor import success
from foon.errors import FoonError
from foon.fs import atomic_write_bytes, current_umask, slug
from foon.model import motion_base
from foon.problem import resolve_goals, resolve_inputs
from foon.tasktree import InputDigest, TaskTree

FORMAT = "foon-sweep"
FORMAT_VERSION = 1
MANIFEST = "sweep.json"
JOURNAL = "journal.jsonl"
LOCK = ".lock"
RUNS = "runs.parquet"
ATTEMPTS = "attempts.parquet"
RUN_DIRS = "runs"  # recorded runs (``record`` other than "none")

SUCCESS_MODES = ("physical", "sampled", "always")
RECORD_MODES = ("none", "mcap", "all")
BACKENDS = ("local", "ray")
STATUSES = ("succeeded", "failed", "aborted", "unreachable", "error")
MAX_SEEDS = 1_000_000  # bound on a seed list (and on each seed's value)
MAX_CASES = 10_000_000
MAX_JOURNAL_LINE = 64 << 20  # a journal line longer than this is not one of ours

KEY = ("goal", "method", "semantics", "seed")


# -- the specification ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Settings:
    """What every case of a sweep shares besides its inputs: changing any of these makes another sweep."""

    success: str = "sampled"
    max_retries: int = 2
    max_replans: int = 2
    record: str = "none"  # none | mcap | all

    def __post_init__(self) -> None:
        if self.success not in SUCCESS_MODES:
            raise FoonError(
                f"--success: unknown mode {self.success!r} (choose from {', '.join(SUCCESS_MODES)})"
            )
        if self.record not in RECORD_MODES:
            raise FoonError(f"--record: unknown {self.record!r} (choose from {', '.join(RECORD_MODES)})")
        if self.max_retries < 0 or self.max_replans < 0:
            raise FoonError("--max-retries and --max-replans must be zero or more")


@dataclass(frozen=True)
class Inputs:
    """Where the problem comes from (the bundled example when ``files`` is empty)."""

    files: tuple[str, ...] = ()
    kitchen: str | None = None
    motions: str | None = None
    utensils: str | None = None
    goals: str | None = None  # goals JSON: the sweep's goals (the bundled example's by default)
    only: tuple[str, ...] = ()  # goal labels (or JSON) selecting among them; empty: all


@dataclass(frozen=True)
class Case:
    goal: str  # the goal's key (its label; with a digest when two goals share a label)
    method: str
    semantics: str
    seed: int

    @property
    def key(self) -> tuple[str, str, str, int]:
        return (self.goal, self.method, self.semantics, self.seed)


@dataclass(frozen=True)
class Plan:
    """One retrieval: what every seed of ``(goal, method, semantics)`` runs."""

    goal: str
    method: str
    semantics: str
    status: str  # "ok" | "unreachable" | "error"
    reason: str = ""
    tree: dict[str, Any] | None = field(default=None, repr=False)  # TaskTree JSON
    digest: str = ""
    length: int = 0
    predicted: float | None = None  # product of the plan's motion rates
    predicted_retries: float | None = None  # the same, each FU given the run's retries
    motions: tuple[str, ...] = ()

    @property
    def cell(self) -> tuple[str, str, str]:
        return (self.goal, self.method, self.semantics)

    def to_manifest(self) -> dict[str, Any]:
        d = asdict(self)
        d.pop("tree")
        d["motions"] = list(self.motions)
        return d


def parse_seeds(text: str) -> tuple[int, ...]:
    """``0-49``, ``3``, ``0-9,20,30-31``: distinct non-negative seeds, in the order given."""
    out: list[int] = []
    for part in (p.strip() for p in text.split(",")):
        m = re.fullmatch(r"(\d+)(?:\s*-\s*(\d+))?", part)
        if not m:
            raise FoonError(f"--seeds: {part!r} is not a seed or a range like 0-49", "--seeds")
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) is not None else lo
        if hi < lo:
            raise FoonError(f"--seeds: empty range {part!r}", "--seeds")
        if hi >= MAX_SEEDS or len(out) + hi - lo + 1 > MAX_SEEDS:
            raise FoonError(f"--seeds: at most {MAX_SEEDS} seeds, each below {MAX_SEEDS}", "--seeds")
        out.extend(range(lo, hi + 1))
    if len(set(out)) != len(out):
        raise FoonError("--seeds: a seed is listed twice", "--seeds")
    return tuple(out)


def parse_list(text: str, allowed: Sequence[str], flag: str) -> tuple[str, ...]:
    items = tuple(x.strip() for x in text.split(",") if x.strip())
    bad = [x for x in items if x not in allowed]
    if bad or not items:
        what = repr(bad[0]) if bad else "an empty list"
        raise FoonError(f"{flag}: unknown {what} (choose from {', '.join(allowed)})", flag)
    if len(set(items)) != len(items):
        raise FoonError(f"{flag}: an item is listed twice", flag)
    return items


# -- the adapter to the public API (the one place that knows how a problem is loaded and a tree run) ---


def _resolved_paths(inp: Inputs) -> dict[str, Any]:
    """The input paths as the ``foon`` commands resolve them: role -> path (``foon`` -> paths)."""

    if inp.files and not inp.goals:
        raise FoonError("give --goals FILE (the goals to sweep) when FOON files are given", "--goals")
    r = resolve_inputs(
        inp.files, kitchen=inp.kitchen, motions=inp.motions, utensils=inp.utensils, goals=inp.goals
    )
    return {
        "foon": [str(p) for p in r.files],
        "kitchen": str(r.kitchen),
        "motions": str(r.motions) if r.motions else None,
        "utensils": str(r.utensils) if r.utensils else None,
        "goals": str(r.goals) if r.goals else None,
    }


def _load_problem(paths: dict[str, Any]) -> Any:
    return foon.load_problem(
        paths["foon"],
        goals=paths.get("goals"),
        kitchen=paths["kitchen"],
        motions=paths.get("motions"),
        utensils=paths.get("utensils"),
    )


def _retrieve(problem: Any, goal: Any, method: str, semantics: str) -> Any:
    return foon.retrieve(problem, method, semantics, goal=goal)


def _run_config(settings: Settings, seed: int) -> Any:
    return executor.RunConfig(
        seed=seed,
        success=settings.success,
        max_retries=settings.max_retries,
        max_replans=settings.max_replans,
    )


def _run_id(tree: Any, problem: Any, config: Any) -> str:
    from executor.runs import make_run_id  # the simulator: imported by workers, not by report/diff

    return make_run_id(tree, problem, config)


def _execute(problem: Any, tree: Any, config: Any, sinks: Sequence[Any], run_id: str) -> Any:
    """``executor.run`` into our own sinks as well (the per-attempt rows come from the event stream)."""
    from executor.runs import execute_with  # the simulator: imported by workers, not by report/diff

    return execute_with(tree, problem, config, sinks, run_id)


def versions() -> dict[str, str]:
    """The versions a row was computed with (read from the installed distributions)."""

    out = {}
    for dist in ("foon", "mujoco", "numpy"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "unknown"
    out["python"] = platform.python_version()
    return out


# -- plans ------------------------------------------------------------------------------------------


def plan_digest(tree_json: dict[str, Any]) -> str:
    """SHA-256 (16 hex digits) of what a plan does: its FUs in order, method and goal — not the paths or
    line numbers it was read from, so the same plan on another machine or version has the same digest."""
    units = [{k: v for k, v in u.items() if k != "source"} for u in tree_json.get("units", [])]
    blob = json.dumps(
        {"goal": tree_json.get("goal"), "method": tree_json.get("method"), "units": units}, sort_keys=True
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def predicted_success(
    motions: Iterable[str], table: dict[str, float], default_rate: float, attempts: int = 1
) -> float:
    """The product of the motions' table rates (``default_rate`` for a motion not in the table); with
    ``attempts`` > 1, of each motion's chance to succeed within that many attempts."""
    p = 1.0
    for m in motions:
        r = float(table.get(motion_base(m), default_rate))
        p *= 1.0 - (1.0 - r) ** attempts
    return p


def goal_keys(goals: Sequence[Any]) -> list[str]:
    """Each goal's key: its label, with a short digest of the whole goal when two goals share it."""
    labels = Counter(g.label for g in goals)
    out = []
    for g in goals:
        k = g.label
        if labels[g.label] > 1:
            k += "#" + hashlib.sha256(g.describe().encode()).hexdigest()[:8]
        out.append(k)
    if len(set(out)) != len(out):
        raise FoonError("the goals file lists the same goal twice", "--goals")
    return out


# -- the worker (one per process or Ray actor) --------------------------------------------------------


class _AttemptSink:
    """Collects one row per FU attempt from the event stream (the family comes from ``FUStarted``)."""

    KNOWN = frozenset(
        {"index", "attempt", "motion", "rate", "draw", "sampled_ok", "physical_ok", "outcome", "why"}
        | {"sim_ns_start", "sim_ns_end", "steps", "wall_s"}
    )

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []
        self.family: dict[int, str] = {}

    def handle(self, ev: Any) -> None:
        kind = getattr(ev, "kind", "")
        if kind == "fu_started":
            self.family[ev.index] = ev.family
        elif kind == "fu_attempt":
            d = ev.to_dict()
            measures = {k: v for k, v in d.items() if k not in self.KNOWN and k != "type"}
            self.rows.append(
                {
                    "step": ev.index,
                    "attempt": ev.attempt,
                    "motion": ev.motion,
                    "family": self.family.get(ev.index, ""),
                    "outcome": ev.outcome,
                    "reason": ev.why,
                    "rate": float(ev.rate),
                    "draw": None if ev.draw is None else float(ev.draw),
                    "sampled_ok": bool(ev.sampled_ok),
                    "physical_ok": bool(ev.physical_ok),
                    "sim_s": (ev.sim_ns_end - ev.sim_ns_start) / 1e9,
                    "measures": json.dumps(measures, sort_keys=True) if measures else "",
                }
            )

    def close(self) -> None:
        pass


def _file_bytes(paths: dict[str, Any]) -> list[dict[str, Any]]:
    out = []
    for role, value in paths.items():
        for p in value if isinstance(value, list) else [value]:
            if p:
                data = Path(p).read_bytes()
                out.append(
                    {"role": role, "path": p, "sha256": hashlib.sha256(data).hexdigest(), "data": data}
                )
    return out


def _local_paths(files: list[dict[str, Any]], tmp: Path) -> dict[str, Any]:
    """The original paths when they hold the digested bytes, else copies under ``tmp``."""
    paths: dict[str, Any] = {"foon": []}
    for i, f in enumerate(files):
        p = Path(f["path"])
        same = False
        with contextlib.suppress(OSError):
            same = p.is_file() and hashlib.sha256(p.read_bytes()).hexdigest() == f["sha256"]
        if not same:
            p = tmp / f"{i}-{p.name}"
            p.write_bytes(f["data"])
        if f["role"] == "foon":
            paths["foon"].append(str(p))
        else:
            paths[f["role"]] = str(p)
    return paths


class Worker:
    """Runs cases of one sweep: loads the problem once, keeps it and the plans (a pool process or a Ray
    actor holds one)."""

    def __init__(self, payload: dict[str, Any]) -> None:
        t0 = time.perf_counter()
        self._tmp = tempfile.TemporaryDirectory(prefix="foon-sweep-")
        paths = _local_paths(payload["files"], Path(self._tmp.name))
        # the driver's digests (and paths): a copy read here must not change the runs' ids
        inputs = tuple(_input_digest(d) for d in payload["inputs"])
        self.problem = dataclasses.replace(_load_problem(paths), inputs=inputs)
        self.settings = Settings(**payload["settings"])
        self.out = Path(payload["out"])
        self.trees = {tuple(k): TaskTree.from_json(t) for k, t in payload["trees"]}
        self.versions = json.dumps(versions(), sort_keys=True)
        self.setup_s = time.perf_counter() - t0

    def ping(self) -> float:
        return self.setup_s

    def run(self, case: tuple[str, str, str, int]) -> dict[str, Any]:
        """One case -> its journal record (a run row and its attempt rows). Never raises for the case's
        own errors: they become a row with status ``error``."""
        t0, c0 = time.perf_counter(), time.process_time()
        goal, method, semantics, seed = case
        row: dict[str, Any] = {"goal": goal, "method": method, "semantics": semantics, "seed": seed}
        sink = _AttemptSink()
        try:
            tree = self.trees[(goal, method, semantics)]
            config = _run_config(self.settings, seed)
            if self.settings.record == "none":
                result = _execute(self.problem, tree, config, [sink], _run_id(tree, self.problem, config))
                run_dir = ""
            else:
                result, run_dir = self._recorded(tree, config, sink, case)
            row.update(
                status=result.status,
                reason=result.reason,
                steps=result.steps,
                fus=result.fus_executed,
                attempts=result.attempts,
                replans=result.replans,
                sim_s=result.sim_s,
                wall_s=result.wall_s,
                run_id=result.run_id,
                run_dir=run_dir,
                error="",
            )
        except Exception as e:  # a failing case is a row with its error, never the end of the sweep
            row.update(status="error", reason="", error=describe_error(e))
        row["versions"] = self.versions
        row["case_wall_s"] = time.perf_counter() - t0
        row["cpu_s"] = time.process_time() - c0  # below case_wall_s when the host is busy
        row["worker"] = f"{os.uname().nodename}:{os.getpid()}"
        return {"row": row, "attempts": sink.rows}

    def _recorded(self, tree: Any, config: Any, sink: _AttemptSink, case: tuple[Any, ...]) -> tuple[Any, str]:
        from executor.record.session import RecordingSession  # only with --record (Rerun, MCAP sinks)

        goal, method, semantics, seed = case
        run_id = _run_id(tree, self.problem, config)
        name = f"{slug(goal)}-{method}-{semantics}-s{seed}"
        directory = self.out / RUN_DIRS / name
        session = RecordingSession(
            directory, run_id=run_id, rrd=self.settings.record == "all", mcap=True, camera=False
        )
        try:
            result = _execute(self.problem, tree, config, [*session.sinks, sink], run_id)
        except BaseException:
            session.abandon()
            raise
        session.finish()
        return result, f"{RUN_DIRS}/{name}"


def describe_error(e: BaseException) -> str:
    """``Type: message (file:line in function)`` of the innermost frame, bounded to 2,000 characters."""
    where = ""
    frames = traceback.extract_tb(e.__traceback__)
    if frames:
        f = frames[-1]
        parts = Path(f.filename).parts
        where = f" ({'/'.join(parts[-2:])}:{f.lineno} in {f.name})"
    return f"{type(e).__name__}: {e}{where}"[:2000]


def _input_digest(d: dict[str, str]) -> Any:
    return InputDigest(d["role"], d["path"], d["sha256"])


# -- the journal ------------------------------------------------------------------------------------


class Journal:
    """Append-only JSON lines: one record per finished case, fsynced; the driver is the only writer."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.fd: int | None = None

    def read(self, repair: bool = False) -> list[dict[str, Any]]:
        """Every complete record, the first of each case only. A torn last line (the writer was killed
        mid-write) is ignored; with ``repair`` (the writer, holding the lock) it is cut off the file so
        the next append starts on a fresh line."""
        if not self.path.exists():
            return []
        data = self.path.read_bytes()
        end = data.rfind(b"\n") + 1
        if end < len(data) and not repair:
            data = data[:end]
        elif end < len(data):
            with open(self.path, "r+b") as f:
                f.truncate(end)
                os.fsync(f.fileno())
            data = data[:end]
        seen: set[tuple[Any, ...]] = set()
        out = []
        for n, line in enumerate(data.splitlines(), 1):
            if not line.strip():
                continue
            if len(line) > MAX_JOURNAL_LINE:
                raise FoonError(f"line {n} is longer than {MAX_JOURNAL_LINE} bytes", str(self.path))
            try:
                rec = json.loads(line)
                key = tuple(rec["row"][k] for k in KEY)
            except (ValueError, KeyError, TypeError) as e:
                raise FoonError(f"line {n} is not a sweep record ({e})", str(self.path)) from None
            if key in seen:
                continue
            seen.add(key)
            out.append(rec)
        return out

    def append(self, rec: dict[str, Any]) -> None:
        if self.fd is None:
            self.fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        line = (json.dumps(rec, sort_keys=True, separators=(",", ":")) + "\n").encode()
        os.write(self.fd, line)
        os.fsync(self.fd)

    def close(self) -> None:
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None


# -- Parquet ----------------------------------------------------------------------------------------


def _schemas() -> tuple[Any, Any]:
    keys = [
        pa.field("goal", pa.string()),
        pa.field("method", pa.string()),
        pa.field("semantics", pa.string()),
        pa.field("seed", pa.int64()),
    ]
    runs = pa.schema(
        [
            *keys,
            pa.field("status", pa.string()),
            pa.field("reason", pa.string()),
            pa.field("steps", pa.int64()),
            pa.field("fus", pa.int64()),
            pa.field("attempts", pa.int64()),
            pa.field("replans", pa.int64()),
            pa.field("sim_s", pa.float64()),
            pa.field("wall_s", pa.float64()),
            pa.field("case_wall_s", pa.float64()),
            pa.field("cpu_s", pa.float64()),
            pa.field("predicted", pa.float64()),
            pa.field("predicted_retries", pa.float64()),
            pa.field("plan_digest", pa.string()),
            pa.field("plan_length", pa.int64()),
            pa.field("run_id", pa.string()),
            pa.field("run_dir", pa.string()),
            pa.field("versions", pa.string()),
            pa.field("worker", pa.string()),
            pa.field("error", pa.string()),
        ]
    )
    attempts = pa.schema(
        [
            *keys,
            pa.field("step", pa.int64()),
            pa.field("attempt", pa.int64()),
            pa.field("motion", pa.string()),
            pa.field("family", pa.string()),
            pa.field("outcome", pa.string()),
            pa.field("reason", pa.string()),
            pa.field("rate", pa.float64()),
            pa.field("draw", pa.float64()),
            pa.field("sampled_ok", pa.bool_()),
            pa.field("physical_ok", pa.bool_()),
            pa.field("sim_s", pa.float64()),
            pa.field("measures", pa.string()),
        ]
    )
    return runs, attempts


def compact(out: Path, records: Sequence[dict[str, Any]]) -> None:
    """Write ``runs.parquet`` and ``attempts.parquet`` from the journal records (each atomically)."""
    runs_schema, att_schema = _schemas()
    order = sorted(records, key=lambda r: tuple(r["row"][k] for k in KEY))
    run_rows = [{f.name: r["row"].get(f.name) for f in runs_schema} for r in order]
    att_rows = [
        {**{k: r["row"][k] for k in KEY}, **{f.name: a.get(f.name) for f in att_schema if f.name not in KEY}}
        for r in order
        for a in r["attempts"]
    ]
    for name, schema, rows in ((RUNS, runs_schema, run_rows), (ATTEMPTS, att_schema, att_rows)):
        table = pa.Table.from_pylist(rows, schema=schema)
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=out)
        os.close(fd)
        try:
            pq.write_table(table, tmp)
            with open(tmp, "rb") as f:
                os.fsync(f.fileno())
            os.chmod(tmp, 0o666 & ~current_umask())
            os.replace(tmp, out / name)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise


def _atomic_json(path: Path, data: Any) -> None:
    atomic_write_bytes(path, (json.dumps(data, indent=2) + "\n").encode())


# -- backends ---------------------------------------------------------------------------------------

_WORKER: Worker | None = None


def _pool_init(payload: dict[str, Any]) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the driver handles Ctrl-C and drains the pool
    global _WORKER
    _WORKER = Worker(payload)


def _pool_run(case: tuple[str, str, str, int]) -> dict[str, Any]:
    assert _WORKER is not None
    return _WORKER.run(case)


class LocalBackend:
    """A pool of ``workers`` spawned processes (spawn: no state forked from a threaded driver)."""

    name = "local"

    def __init__(self, payload: dict[str, Any], workers: int) -> None:
        self.workers = workers
        self.window = workers  # cases submitted at once: one each, so Ctrl-C waits for one case a worker
        self.pool = ProcessPoolExecutor(
            max_workers=workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=_pool_init,
            initargs=(payload,),
        )
        self.inflight: dict[Any, tuple[Any, ...]] = {}

    def submit(self, case: tuple[Any, ...]) -> None:
        self.inflight[self.pool.submit(_pool_run, case)] = case

    def next_done(self) -> list[dict[str, Any]]:
        done, _ = wait(list(self.inflight), return_when=FIRST_COMPLETED)
        out = []
        for f in done:
            case = self.inflight.pop(f)
            try:
                out.append(f.result())
            except BrokenProcessPool:
                raise FoonError(
                    f"a worker process died (cases in flight included {case}); the finished cases are "
                    "kept: run the same command to resume"
                ) from None
        return out

    def cancel_queued(self) -> None:
        for f in list(self.inflight):
            if f.cancel():
                del self.inflight[f]

    def abandon(self) -> None:
        """Stop the workers now (a second Ctrl-C): the cases in flight are lost."""
        for proc in list(getattr(self.pool, "_processes", {}).values()):  # no public call before 3.14
            proc.terminate()
        self.inflight.clear()

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)


class RayBackend:
    """The same cases as calls on ``workers`` Ray actors (each holds a :class:`Worker`)."""

    name = "ray"

    def __init__(self, payload: dict[str, Any], workers: int | None, address: str | None, most: int) -> None:
        try:
            import ray  # optional extra: pip install 'foon[ray]'
        except ImportError:
            raise FoonError("--backend ray needs Ray: pip install 'foon[ray]'") from None
        self.ray = ray
        self.started = not ray.is_initialized()
        if self.started:
            ray.init(
                address=address or os.environ.get("RAY_ADDRESS") or None,
                include_dashboard=False,
                log_to_driver=False,
                configure_logging=False,
            )
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.workers = min(workers or max(1, cpus), most)
        self.window = 2 * self.workers  # one running and one queued on each actor: no idle round trip
        actor = ray.remote(num_cpus=1)(Worker)
        ref = ray.put(payload)
        self.actors = [actor.remote(ref) for _ in range(self.workers)]
        self.load = [0] * self.workers  # calls queued on each actor (an actor runs one at a time)
        self.inflight: dict[Any, int] = {}  # object ref -> actor index

    def submit(self, case: tuple[Any, ...]) -> None:
        i = min(range(self.workers), key=self.load.__getitem__)
        self.load[i] += 1
        self.inflight[self.actors[i].run.remote(case)] = i

    def next_done(self) -> list[dict[str, Any]]:
        done, _ = self.ray.wait(list(self.inflight), num_returns=1)
        out = []
        for ref in done:
            self.load[self.inflight.pop(ref)] -= 1
            try:
                out.append(self.ray.get(ref))
            except self.ray.exceptions.RayError as e:
                raise FoonError(
                    f"a Ray worker failed: {str(e).splitlines()[0]}; run again to resume"
                ) from None
        return out

    def cancel_queued(self) -> None:
        pass  # a queued actor call finishes in about a case's time: waiting is simpler than cancelling

    def abandon(self) -> None:
        self.inflight.clear()

    def close(self) -> None:
        for a in self.actors:
            with contextlib.suppress(Exception):
                self.ray.kill(a)
        if self.started:
            self.ray.shutdown()


# -- the sweep --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Progress:
    """What the driver reports after each finished case (and once at the start)."""

    done: int  # cases finished, this run and earlier ones
    total: int
    skipped: int  # finished before this run (resumed)
    failures: int  # finished cases that did not succeed (errors included)
    errors: int
    elapsed_s: float
    last: dict[str, Any] | None = None  # the row just finished
    stopping: int = 0  # after Ctrl-C: the cases in flight being waited for


@dataclass(frozen=True)
class SweepResult:
    out: Path
    total: int
    ran: int  # cases run by this call
    skipped: int
    interrupted: bool
    wall_s: float
    workers: int
    backend: str
    setup_s: float  # from the call to the first dispatched case (loading, retrieval, worker start)
    case_wall_s: float  # summed over the cases this call ran, inside the workers
    case_cpu_s: float  # the CPU time of those, summed
    sim_wall_s: float  # summed executor wall time of those cases (their own simulation)
    counts: dict[str, int]

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["out"] = str(self.out)
        return d


def plan_sweep(
    inputs: Inputs,
    methods: Sequence[str],
    semantics: Sequence[str],
    seeds: Sequence[int],
    default_rate: float,
    retries: int = 2,
) -> tuple[dict[str, Any], list[Plan], list[Case], dict[str, Any]]:
    """Load the inputs, retrieve every plan once and list the cases.

    Returns (paths, plans, cases, the manifest's inputs and goals)."""
    paths = _resolved_paths(inputs)
    problem = _load_problem(paths)
    if not problem.goals and not inputs.only:
        raise FoonError("no goals in the goals file", paths.get("goals") or "--goals")
    found = resolve_goals(problem, inputs.only)
    for spec in inputs.only:
        if not resolve_goals(problem, [spec]):
            raise FoonError(f"no goal matches {spec!r}", "--goal")
    goals = list(dict.fromkeys(g.obj for g in found))
    keys = goal_keys(goals)
    if len(keys) * len(methods) * len(semantics) * len(seeds) > MAX_CASES:
        raise FoonError(f"more than {MAX_CASES} cases")
    table = problem.motions or {}
    plans: list[Plan] = []
    for key, goal in zip(keys, goals, strict=True):
        for m in methods:
            for s in semantics:
                plans.append(_plan(problem, table, key, goal, m, s, default_rate, retries))
    cases = [Case(p.goal, p.method, p.semantics, seed) for p in plans for seed in seeds]
    part = {
        "inputs": [d.to_dict() for d in problem.inputs],
        "goals": {k: g.to_dict() for k, g in zip(keys, goals, strict=True)},
    }
    return paths, plans, cases, part


def _plan(
    problem: Any,
    table: dict[str, float],
    key: str,
    goal: Any,
    method: str,
    semantics: str,
    default_rate: float,
    retries: int,
) -> Plan:
    try:
        tree = _retrieve(problem, goal, method, semantics)
    except FoonError:
        raise
    except Exception as e:  # a retrieval bug is a row per seed, not the end of the sweep
        return Plan(key, method, semantics, "error", reason=describe_error(e))
    if not tree.executable or not tree.units:
        reason = tree.check.message if not tree.executable else "no FU makes the goal (already present?)"
        return Plan(key, method, semantics, "unreachable", reason=reason)
    tj = tree.to_json()
    motions = tuple(u.motion.name for u in tree.units)
    return Plan(
        key,
        method,
        semantics,
        "ok",
        tree=tj,
        digest=plan_digest(tj),
        length=len(tree.units),
        predicted=predicted_success(motions, table, default_rate),
        predicted_retries=predicted_success(motions, table, default_rate, retries + 1),
        motions=motions,
    )


def _check_manifest(old: dict[str, Any], new: dict[str, Any], out: Path) -> None:
    if old.get("format") != FORMAT:
        raise FoonError(f"not a sweep manifest (format {old.get('format')!r})", str(out / MANIFEST))
    for part in ("inputs", "settings"):
        if old.get(part) != new[part]:
            raise FoonError(
                f"{out} holds a sweep with other {part} ({_first_difference(old.get(part), new[part])}); "
                "give another --out",
                str(out / MANIFEST),
            )
    before = {(p["goal"], p["method"], p["semantics"]): p["digest"] for p in old.get("plans", [])}
    for p in new["plans"]:
        k = (p["goal"], p["method"], p["semantics"])
        if k in before and before[k] != p["digest"]:
            raise FoonError(
                f"the plan of {' / '.join(k)} changed since {out} was started (digest {before[k]} -> "
                f"{p['digest']}); give another --out",
                str(out / MANIFEST),
            )


def _first_difference(a: Any, b: Any) -> str:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if a.get(k) != b.get(k):
                return f"{k}: {a.get(k)!r} then, {b.get(k)!r} now"
    if isinstance(a, list) and isinstance(b, list):
        for x, y in zip(a, b, strict=False):
            if x != y:
                return f"{x} then, {y} now"
        return f"{len(a)} entries then, {len(b)} now"
    return f"{a!r} then, {b!r} now"


def _lock(out: Path) -> int:
    """An exclusive lock on ``DIR/.lock`` for the sweep's lifetime: one writer per journal."""
    fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise FoonError("another foon sweep is running into this directory", str(out)) from None
    return fd


def check_success_mode(mode: str) -> None:
    """A success mode this version's run loop knows (checked before anything runs)."""
    known = getattr(success, "MODES", SUCCESS_MODES)
    if mode not in known:
        raise FoonError(
            f"--success {mode}: this version's success model does not have it (it has {', '.join(known)})",
            "--success",
        )


def read_manifest(out: Path) -> dict[str, Any]:
    path = out / MANIFEST
    if not path.is_file():
        raise FoonError(f"not a sweep directory (no {MANIFEST})", str(out))
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, ValueError) as e:
        raise FoonError(f"not JSON: {e}", str(path)) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise FoonError(f"not a sweep manifest (format {FORMAT!r} expected)", str(path))
    return data


def run_sweep(
    inputs: Inputs,
    out: str | Path,
    *,
    methods: Sequence[str] = ("h1", "h2", "optimal"),
    semantics: Sequence[str] = ("strict",),
    seeds: Sequence[int] = tuple(range(50)),
    settings: Settings = Settings(),
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    progress: Callable[[Progress], None] | None = None,
) -> SweepResult:
    """Run (or resume) a sweep into ``out``; see the module docstring. ``progress`` is called once at the
    start and after each finished case. Ctrl-C (``KeyboardInterrupt``) stops dispatching and waits for
    the cases in flight (a second one drops them); the journal is compacted and the result says
    ``interrupted``. Bad input raises :class:`FoonError` before anything is written."""
    t0 = time.perf_counter()
    if backend not in BACKENDS:
        raise FoonError(f"--backend: unknown {backend!r} (choose from {', '.join(BACKENDS)})")
    if backend == "ray" and importlib.util.find_spec("ray") is None:
        raise FoonError("--backend ray needs Ray: pip install 'foon[ray]'", "--backend")
    if workers is not None and workers < 1:
        raise FoonError("--workers must be 1 or more")
    if not seeds:
        raise FoonError("--seeds: no seeds", "--seeds")
    for s in seeds:
        if not 0 <= s < MAX_SEEDS:
            raise FoonError(f"--seeds: {s} is not in [0, {MAX_SEEDS})", "--seeds")
    check_success_mode(settings.success)
    default_rate = executor.RunConfig().default_rate
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise FoonError("--out must be a directory", str(out))
    paths, plans, cases, part = plan_sweep(
        inputs, methods, semantics, seeds, default_rate, settings.max_retries
    )
    manifest = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "inputs": part["inputs"],
        "settings": {**asdict(settings), "default_rate": default_rate},
        "axes": {
            "goals": list(part["goals"]),
            "methods": list(methods),
            "semantics": list(semantics),
            "seeds": _ranges(seeds),
        },
        "goals": part["goals"],
        "plans": [p.to_manifest() for p in plans],
        "cases": len(cases),
        "versions": versions(),
    }
    if (out / MANIFEST).exists():
        _check_manifest(read_manifest(out), manifest, out)
    out.mkdir(parents=True, exist_ok=True)
    lock = _lock(out)
    journal = Journal(out / JOURNAL)
    records = journal.read(repair=True)
    finished = {tuple(r["row"][k] for k in KEY) for r in records}
    _atomic_json(out / MANIFEST, manifest)

    by_cell = {p.cell: p for p in plans}
    todo = [c for c in cases if c.key not in finished]
    skipped = len(cases) - len(todo)
    wanted = {c.key for c in cases}
    prior = [r for r in records if tuple(r["row"][k] for k in KEY) in wanted]
    counts: Counter[str] = Counter(r["row"]["status"] for r in prior)
    state = {"done": skipped, "errors": counts["error"], "fail": skipped - counts["succeeded"]}
    ran = 0
    case_wall = sim_wall = case_cpu = 0.0
    t_dispatch = time.perf_counter()

    def finish(rec: dict[str, Any]) -> None:
        nonlocal ran, case_wall, sim_wall, case_cpu
        row = rec["row"]
        p = by_cell[(row["goal"], row["method"], row["semantics"])]
        row.update(
            predicted=p.predicted,
            predicted_retries=p.predicted_retries,
            plan_digest=p.digest,
            plan_length=p.length,
        )
        journal.append(rec)
        records.append(rec)
        ran += 1
        counts[row["status"]] += 1
        case_wall += row.get("case_wall_s") or 0.0
        sim_wall += row.get("wall_s") or 0.0
        case_cpu += row.get("cpu_s") or 0.0
        state["done"] += 1
        state["fail"] += row["status"] != "succeeded"
        state["errors"] += row["status"] == "error"
        if progress:
            progress(_progress(state, len(cases), skipped, t0, row))

    if progress:
        progress(_progress(state, len(cases), skipped, t0, None))
    interrupted = False
    pool: Any = None
    n_workers = 0
    try:
        runnable = []
        for c in todo:
            p = by_cell[(c.goal, c.method, c.semantics)]
            if p.status == "ok":
                runnable.append(c)
            else:  # nothing to run: the row says why
                row = {
                    **asdict(c),
                    "status": p.status,
                    "reason": p.reason if p.status == "unreachable" else "",
                    "error": p.reason if p.status == "error" else "",
                    "versions": json.dumps(manifest["versions"], sort_keys=True),
                }
                finish({"row": row, "attempts": []})
        if runnable:
            payload = {
                "files": _file_bytes({**paths, "goals": None}),  # workers get the trees, not goals
                "inputs": part["inputs"],
                "settings": asdict(settings),
                "out": str(out.resolve()),
                "trees": [[list(p.cell), p.tree] for p in plans if p.status == "ok"],
            }
            want = workers or os.cpu_count() or 1
            if backend == "local":
                pool = LocalBackend(payload, min(want, len(runnable)))
            else:
                pool = RayBackend(payload, workers, address, most=len(runnable))
            n_workers = pool.workers
            t_dispatch = time.perf_counter()
            queue = iter(runnable)
            for c in queue:
                pool.submit(c.key)
                if len(pool.inflight) >= pool.window:
                    break
            while pool.inflight:
                try:
                    for rec in pool.next_done():
                        finish(rec)
                        nxt = next(queue, None)
                        if nxt is not None and not interrupted:
                            pool.submit(nxt.key)
                except KeyboardInterrupt:
                    if interrupted:  # a second Ctrl-C: stop waiting for the cases in flight
                        raise
                    interrupted = True  # stop dispatching; let the cases in flight finish and be kept
                    pool.cancel_queued()
                    if progress:
                        progress(_progress(state, len(cases), skipped, t0, None, len(pool.inflight)))
    except KeyboardInterrupt:
        interrupted = True
        if pool is not None:
            with contextlib.suppress(Exception):
                pool.abandon()  # a second Ctrl-C: the cases in flight are lost, nothing else
    finally:
        if pool is not None:
            with contextlib.suppress(Exception):
                pool.close()
        journal.close()
        try:
            compact(out, records)  # every case the journal holds, this command's and earlier ones'
        finally:
            os.close(lock)  # releases the lock
    return SweepResult(
        out=out,
        total=len(cases),
        ran=ran,
        skipped=skipped,
        interrupted=interrupted,
        wall_s=time.perf_counter() - t0,
        workers=n_workers,
        backend=backend,
        setup_s=t_dispatch - t0,
        case_wall_s=case_wall,
        case_cpu_s=case_cpu,
        sim_wall_s=sim_wall,
        counts=dict(counts),
    )


def _progress(
    state: dict[str, int], total: int, skipped: int, t0: float, row: Any, stopping: int = 0
) -> Progress:
    return Progress(
        stopping=stopping,
        done=state["done"],
        total=total,
        skipped=skipped,
        failures=state["fail"],
        errors=state["errors"],
        elapsed_s=time.perf_counter() - t0,
        last=row,
    )


def _ranges(seeds: Sequence[int]) -> str:
    """``0-49,60``: the seed list as the ``--seeds`` syntax."""
    parts: list[str] = []
    i = 0
    s = list(seeds)
    while i < len(s):
        j = i
        while j + 1 < len(s) and s[j + 1] == s[j] + 1:
            j += 1
        parts.append(str(s[i]) if i == j else f"{s[i]}-{s[j]}")
        i = j + 1
    return ",".join(parts)


def load_tables(out: str | Path) -> tuple[Any, Any, dict[str, Any]]:
    """``(runs, attempts, manifest)`` of a sweep directory as pyarrow tables. When the journal holds
    more cases than ``runs.parquet`` (a sweep killed before compacting), the tables are rebuilt from it
    first."""
    out = Path(out)
    manifest = read_manifest(out)
    runs_path = out / RUNS
    records = Journal(out / JOURNAL).read()
    if not runs_path.is_file() or pq.read_metadata(runs_path).num_rows != len(records):
        compact(out, records)  # killed before compacting: the journal has more cases
    try:
        return pq.read_table(runs_path), pq.read_table(out / ATTEMPTS), manifest
    except (OSError, ValueError) as e:
        raise FoonError(f"cannot read the sweep's Parquet files: {e}", str(out)) from None


def iter_rows(table: Any) -> Iterator[dict[str, Any]]:
    yield from table.to_pylist()
