"""``executor.run``: execute a task tree on a problem, bare or recorded into a run directory.

>>> import foon, executor
>>> p = foon.load_problem(goal="salad")
>>> t = foon.retrieve(p, method="h2")
>>> r = executor.run(t, p, seed=3, out="runs/salad")   # run.rrd, run.mcap, summary.json, task trees
>>> r.status
'succeeded'

Without ``out`` nothing is written (the summary document is still computed). A tree that is not
executable from the kitchen is not simulated: the result is ``unreachable`` with the check's reason.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Collection, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from executor.events import Event, EventSink
from executor.record.base import Recorder
from executor.record.session import RecordingSession
from executor.record.summary_sink import SummarySink
from executor.result import RunConfig, RunResult, derive_run_id
from executor.run_loop import execute
from foon.errors import FoonError
from foon.fs import slug
from foon.problem import Problem
from foon.tasktree import TaskTree

if TYPE_CHECKING:
    from rich.console import Console

RECORD_FORMATS = ("rrd", "mcap")


def make_run_id(tree: TaskTree, problem: Problem, config: RunConfig) -> str:
    """``<goal>-<method>-s<seed>-<digest>``: the same inputs, tree and settings give the same id."""
    digest = derive_run_id(tree, problem.inputs, config)[:12]
    return f"{slug(tree.goal.label)}-{tree.method}-s{config.seed}-{digest}"


def unreachable(tree: TaskTree, run_id: str) -> RunResult:
    """The result of a tree that cannot run (nothing simulated)."""
    reason = tree.check.message if not tree.executable else "no FU makes the goal (already present?)"
    return RunResult(
        run_id=run_id,
        status="unreachable",
        reason=reason,
        fus=(),
        fus_executed=0,
        fus_succeeded=0,
        attempts=0,
        replans=0,
        final_state=(),
        goal_made=False,
        sim_ns=0,
        steps=0,
        wall_s=0.0,
        trees=(tree,),
        summary={"status": "unreachable", "reason": reason, "goal": tree.goal.to_dict()},
    )


def execute_with(
    tree: TaskTree, problem: Problem, config: RunConfig, sinks: Sequence[EventSink], run_id: str
) -> RunResult:
    """Execute ``tree`` on ``problem`` into your own event sinks (the sinks are not closed)."""
    return execute(
        tree,
        foon=problem.foon,
        kitchen=problem.kitchen,
        motions=problem.motions or {},
        utensils=problem.utensils,
        config=config,
        sinks=sinks,
        inputs=problem.inputs,
        run_id=run_id,
        counts=problem.counts,
    )


def _config(seed: int | None, config: RunConfig | None) -> RunConfig:
    if config is None:
        return RunConfig(seed=0 if seed is None else seed)
    if seed is not None and seed != config.seed:
        raise FoonError(
            f"seed={seed} conflicts with the config's seed {config.seed} (give one of them)", field="seed"
        )
    return config


class _Told(Recorder):
    """``executor.run(progress=callable)``: the callable is told the run's milestones."""

    def __init__(self, tell: Callable[[Event], None]) -> None:
        super().__init__()
        self.on_task_tree = self.on_fu_started = self.on_fu_attempt = tell
        self.on_fu_finished = self.on_run_finished = tell


def _progress_sinks(
    progress: bool | Callable[[Event], None] | Console | None, cfg: RunConfig
) -> list[EventSink]:
    """True: per-FU bars on stderr; a rich console: bars there; a callable: told each milestone."""
    if progress is None or progress is False:
        return []
    if callable(progress) and not isinstance(progress, bool):
        return [_Told(progress)]
    from executor.record.progress import ProgressSink, stderr_console  # rich: only when asked for

    shown = stderr_console() if progress is True else progress
    return [ProgressSink(shown, max_attempts=cfg.max_retries + 1)]


def run(
    tree: TaskTree,
    problem: Problem,
    *,
    seed: int | None = None,
    config: RunConfig | None = None,
    out: str | Path | None = None,
    record: Collection[str] = RECORD_FORMATS,
    progress: bool | Callable[[Event], None] | Console | None = None,
    wall_clock: bool = False,
    run_id: str | None = None,
) -> RunResult:
    """Execute ``tree`` headless on ``problem``; with ``out``, record it into that run directory.

    ``seed`` (default 0) or ``config``, which holds every run setting (a ``seed`` other than the
    config's is an error); ``record`` names the recordings to write (``"rrd"``, ``"mcap"``;
    ``summary.json`` and the task trees are always written); ``progress``: True draws per-FU progress
    bars on stderr (or on the rich console given); a callable is told each plan, FU start, attempt and
    finish and the run's end (the :mod:`executor.events` event); ``wall_clock`` keeps wall-clock
    fields (the files are then no longer reproducible).
    """
    cfg = _config(seed, config)
    unknown = set(record) - set(RECORD_FORMATS)
    if unknown:
        raise FoonError(
            f"unknown recording format {sorted(unknown)[0]!r} (expected rrd or mcap)", field="record"
        )
    rid = run_id or make_run_id(tree, problem, cfg)
    if not tree.executable or not tree.units:
        return unreachable(tree, rid)
    extra = _progress_sinks(progress, cfg)
    if out is None:
        summary_sink = SummarySink(wall_clock=wall_clock)
        try:
            result = execute_with(tree, problem, cfg, [summary_sink, *extra], rid)
        finally:
            for s in extra:
                s.close()
        return dataclasses.replace(result, summary=summary_sink.summary())
    session = RecordingSession(
        Path(out),
        run_id=rid,
        rrd="rrd" in record,
        mcap="mcap" in record,
        camera=cfg.camera,
        wall_clock=wall_clock,
    )
    try:
        result = execute_with(tree, problem, cfg, [*session.sinks, *extra], rid)
    except BaseException as e:
        err = session.abandon(e)  # close what can be closed; nothing is committed
        if err is e:
            raise
        raise err from None
    finally:
        for s in extra:
            s.close()
    summary = session.finish()
    return dataclasses.replace(result, directory=Path(out), summary=summary)
