"""What runs one case: the adapter to the public API, plans' digests and predictions, the worker.

See :mod:`executor.sweep` for what a sweep is and how its results are kept."""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import tempfile
import time
import traceback
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import executor
import foon
from executor.defects import cause_of
from executor.result import versions
from executor.sweep.spec import RUN_DIRS, Inputs, Settings
from foon.errors import FoonError
from foon.fs import slug
from foon.model import motion_base
from foon.problem import resolve_inputs
from foon.tasktree import InputDigest, TaskTree

# -- the adapter to the public API (the one place that knows how a problem is loaded and a tree run) ---


def resolved_paths(inp: Inputs) -> dict[str, Any]:
    """The input paths as the ``foon`` commands resolve them: role -> path (``foon`` -> paths)."""

    if inp.files and not inp.goals:
        raise FoonError("give a goals file (the goals to sweep) when FOON files are given", field="goals")
    r = resolve_inputs(
        inp.files, kitchen=inp.kitchen, motions=inp.motions, utensils=inp.utensils, goals=inp.goals
    )
    return {
        "foon": [str(p) for p in r.files],
        "kitchen": str(r.kitchen) if r.kitchen else None,  # None: one recipe file's own
        "motions": str(r.motions) if r.motions else None,
        "utensils": str(r.utensils) if r.utensils else None,
        "goals": str(r.goals) if r.goals else None,
    }


def load_problem(paths: dict[str, Any]) -> Any:
    return foon.load_problem(
        paths["foon"],
        goals=paths.get("goals"),
        kitchen=paths.get("kitchen"),  # None: one recipe file's own (foon.recipe)
        motions=paths.get("motions"),
        utensils=paths.get("utensils"),
    )


def retrieve(problem: Any, goal: Any, method: str, semantics: str) -> Any:
    return foon.retrieve(problem, method, semantics, goal=goal)


def _run_config(settings: Settings, seed: int) -> Any:
    return executor.RunConfig(
        seed=seed,
        success=settings.success,
        max_retries=settings.max_retries,
        max_replans=settings.max_replans,
    )


def _run_id(tree: Any, problem: Any, config: Any) -> str:
    from executor.run_api import make_run_id  # the simulator: imported by workers, not by report/diff

    return make_run_id(tree, problem, config)


def _execute(problem: Any, tree: Any, config: Any, sinks: Sequence[Any], run_id: str) -> Any:
    """``executor.run`` into our own sinks as well (the per-attempt rows come from the event stream)."""
    from executor.run_api import execute_with  # the simulator: imported by workers, not by report/diff

    return execute_with(tree, problem, config, sinks, run_id)


# -- plans ------------------------------------------------------------------------------------------


def plan_digest(tree_json: dict[str, Any]) -> str:
    """SHA-256 (16 hex digits) of what a plan does: its FUs in order, method and goal — not the paths or
    line numbers it was read from, so the same plan on another machine or version has the same digest."""
    units = [{k: v for k, v in u.items() if k != "source"} for u in tree_json.get("units", [])]
    blob = json.dumps(
        {"goal": tree_json.get("goal"), "method": tree_json.get("method"), "units": units}, sort_keys=True
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def keys_digest(units: Iterable[Any]) -> str:
    """SHA-256 (16 hex digits) of the plan's perturbation keys (each unit's key, sorted): two plans
    with the same digest give each FU the same seeded draws at a seed, whatever the order."""
    from executor.motion.perturb import unit_key  # numpy: imported by workers, not by report/diff

    keys = sorted(unit_key(u) for u in units)
    return hashlib.sha256(json.dumps(keys).encode()).hexdigest()[:16]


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
        raise FoonError("the goals file lists the same goal twice", field="goals")
    return out


# -- the worker (one per process or Ray actor) --------------------------------------------------------


class _AttemptSink:
    """Collects one row per FU attempt from the event stream (the family comes from ``FUStarted``)."""

    KNOWN = frozenset(
        {"index", "attempt", "motion", "rate", "draw", "sampled_ok", "physical_ok", "outcome", "why"}
        | {"sim_ns_start", "sim_ns_end", "steps", "wall_s", "defect"}
    )

    def __init__(self) -> None:
        self.rows: list[dict[str, Any]] = []
        self.family: dict[int, str] = {}
        self.plan_index: dict[int, int] = {}

    def handle(self, ev: Any) -> None:
        kind = getattr(ev, "kind", "")
        if kind == "fu_started":
            self.family[ev.index] = ev.family
            self.plan_index[ev.index] = ev.plan_index
        elif kind == "fu_attempt":
            d = ev.to_dict()
            measures = {k: v for k, v in d.items() if k not in self.KNOWN and k != "type"}
            self.rows.append(
                {
                    "step": ev.index,
                    "plan_index": self.plan_index.get(ev.index),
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
                    "defect": getattr(ev, "defect", ""),
                }
            )

    def close(self) -> None:
        pass


def file_bytes(paths: dict[str, Any]) -> list[dict[str, Any]]:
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
        self.problem = dataclasses.replace(load_problem(paths), inputs=inputs)
        self.settings = Settings(**payload["settings"])
        self.out = Path(payload["out"])
        self.trees = {tuple(k): TaskTree.from_json(t) for k, t in payload["trees"]}
        self.keys = {k: keys_digest(t.units) for k, t in self.trees.items()}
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
            row["keys_digest"] = self.keys[(goal, method, semantics)]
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
            row["outcome"], row["cause"] = cause_of(result)  # plan defects apart from physics
        except Exception as e:  # a failing case is a row with its error, never the end of the sweep
            row.update(status="error", reason="", error=describe_error(e), outcome="error", cause="")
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
