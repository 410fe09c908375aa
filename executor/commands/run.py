"""``foon run``: retrieve a task tree, execute it headless and record it into a run directory.

``foon run [FILES…] --goal G --method M --kitchen K [--motions R] [--utensils U] [--semantics S]
[--seed N] [--success sampled|always] [--max-retries N] [--max-replans N] [--camera]
[--no-rrd|--no-mcap] [--wall-clock] [--out DIR] [--json]``

Writes ``recordings/runs/<run-id>/`` (or ``--out DIR``): ``run.rrd``, ``run.mcap``,
``summary.json`` and the task tree as FOON text and JSON, each under a temporary name until it is
complete. With no FILES the bundled example is used, with its kitchen, motions, utensils and
goals as defaults. Exit 0: the run succeeded; 1: it failed, was aborted, or the goal is
unreachable; 2: bad input.
"""

from __future__ import annotations

import argparse
import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from foon.errors import FoonError

DEFAULT_ROOT = Path("recordings") / "runs"


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "run",
        help="retrieve a task tree, execute it in headless MuJoCo and record it (.rrd, .mcap, summary)",
        description=(__doc__ or "").split("\n\n")[0],
    )
    p.add_argument("files", nargs="*", metavar="FILE", help="FOON files (default: the bundled example)")
    p.add_argument("--goal", "-g", help="goal: a label, a JSON object, or a label from --goals")
    p.add_argument("--goals", help="goals JSON to resolve --goal against (bundled example: its goals)")
    p.add_argument("--kitchen", "-k", help="kitchen JSON (required with FILES)")
    add_run_options(p)
    p.add_argument("--out", "-o", help="run directory (default: recordings/runs/<run-id>)")
    p.set_defaults(func=main)


def add_run_options(p: argparse.ArgumentParser) -> None:
    """Options shared by ``foon run`` and ``foon demo``."""
    p.add_argument("--method", "-m", choices=("ids", "h1", "h2", "optimal"), default="h1")
    p.add_argument("--semantics", "-s", choices=("strict", "classic"), default="strict")
    p.add_argument("--motions", help="motion success-rate table")
    p.add_argument("--utensils", help="utensil list")
    p.add_argument("--seed", type=int, default=0, help="seed of the success draws (default 0)")
    p.add_argument("--success", choices=("sampled", "always"), default="sampled", help="success model")
    p.add_argument("--max-retries", type=int, default=2, help="retries of a failed FU (default 2)")
    p.add_argument("--max-replans", type=int, default=2, help="replans after a failed FU (default 2)")
    p.add_argument("--camera", action="store_true", help="render camera frames into the recordings")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--no-rrd", action="store_true", help="do not write run.rrd")
    g.add_argument("--no-mcap", action="store_true", help="do not write run.mcap")
    p.add_argument(
        "--wall-clock", action="store_true", help="keep wall-clock fields (files no longer reproducible)"
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")


@dataclass(frozen=True)
class Problem:
    """Everything a run is computed from, loaded and digested."""

    foon: Any  # foon.universal.Foon
    goal: Any  # FoonObject
    kitchen: tuple[Any, ...]
    motions: dict[str, float]
    utensils: frozenset[str]
    inputs: tuple[Any, ...]  # InputDigest

    def execute(self, tree: Any, config: Any, sinks: Sequence[Any], run_id: str) -> Any:
        """Run ``tree`` on this problem (``executor.runner.execute``) and return its ``RunResult``."""
        from executor.runner import execute

        return execute(
            tree,
            foon=self.foon,
            kitchen=self.kitchen,
            motions=self.motions,
            utensils=self.utensils,
            config=config,
            sinks=sinks,
            inputs=self.inputs,
            run_id=run_id,
        )


def load_problem(
    files: Sequence[str],
    goal: str | None,
    *,
    kitchen: str | None,
    motions: str | None,
    utensils: str | None,
    goals: str | None,
) -> Problem:
    """Load and digest the inputs (as ``foon retrieve`` resolves them) and resolve the goal.

    ``goal`` is a label, a full object or JSON (:func:`foon.goals.resolve_goal`, labels looked up
    in the goals file first); without one, the first goal of the goals file (the bundled
    example's when no FILES are given).
    """
    from foon.commands.retrieve import resolve_inputs
    from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
    from foon.goals import resolve_goal
    from foon.loading import load_foon

    if files and not goal and not goals:
        raise FoonError("give --goal G (or --goals FILE to take its first goal) when FOON files are given")
    ns = argparse.Namespace(
        files=list(files), kitchen=kitchen, motions=motions, utensils=utensils, goals=goals, goal=None
    )
    inp = resolve_inputs(ns)
    if inp.goals is None and not files:
        from foon import examples

        inp = dataclasses.replace(inp, goals=examples.GOALS)
    foon = load_foon([str(f) for f in inp.files])
    known = load_goals(inp.goals) if inp.goals else ()
    if goal is None:
        if not known:
            raise FoonError("no goals in the goals file", str(inp.goals))
        target = known[0]
    else:
        found = resolve_goal(goal, foon, known)
        if len(found) != 1:
            listed = "; ".join(g.obj.describe() for g in found)
            raise FoonError(f"--goal names {len(found)} goals ({listed}); a run needs exactly one", "--goal")
        target = found[0].obj
    return Problem(
        foon=foon,
        goal=target,
        kitchen=load_kitchen(inp.kitchen),
        motions=load_motion_table(inp.motions) if inp.motions else {},
        utensils=load_utensils(inp.utensils) if inp.utensils else frozenset(),
        inputs=inp.digests(),
    )


def slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "goal"


def make_run_id(tree: Any, problem: Problem, config: Any) -> str:
    """``<goal>-<method>-s<seed>-<digest>``: the same inputs, tree and settings give the same id."""
    from executor.runner import derive_run_id

    digest = derive_run_id(tree, problem.inputs, config)[:12]
    return f"{slug(problem.goal.label)}-{tree.method}-s{config.seed}-{digest}"


def run_config(args: argparse.Namespace) -> Any:
    from executor.runner import RunConfig

    if args.max_retries < 0 or args.max_replans < 0:
        raise FoonError("--max-retries and --max-replans must be zero or more")
    return RunConfig(
        seed=args.seed,
        success=args.success,
        max_retries=args.max_retries,
        max_replans=args.max_replans,
        camera=args.camera,
    )


@dataclass(frozen=True)
class Recorded:
    status: str  # succeeded | failed | aborted | unreachable
    summary: dict[str, Any]
    directory: Path | None


def record_run(
    problem: Problem,
    *,
    method: str,
    semantics: str,
    config: Any,
    out: str | Path | None = None,
    root: Path = DEFAULT_ROOT,
    rrd: bool = True,
    mcap: bool = True,
    wall_clock: bool = False,
    progress: Any = None,
) -> Recorded:
    """Retrieve, execute and record one run. ``progress``: a rich console for the FU bars (or None)."""
    from executor.record.session import RecordingSession
    from foon.retrieval import METHODS, SEMANTICS, retrieve

    if method not in METHODS:
        raise FoonError(f"unknown method {method!r} (expected one of {', '.join(METHODS)})")
    if semantics not in SEMANTICS:
        raise FoonError(f"unknown semantics {semantics!r} (expected one of {', '.join(SEMANTICS)})")
    tree = retrieve(
        problem.foon,
        problem.goal,
        problem.kitchen,
        method,
        semantics,
        problem.motions,
        problem.utensils,
        inputs=problem.inputs,
    )
    if not tree.executable or not tree.units:
        reason = tree.check.message if not tree.executable else "no FU makes the goal (already present?)"
        return Recorded(
            "unreachable", {"status": "unreachable", "reason": reason, "goal": problem.goal.to_dict()}, None
        )
    run_id = make_run_id(tree, problem, config)
    directory = Path(out) if out else root / run_id
    session = RecordingSession(
        directory, run_id=run_id, rrd=rrd, mcap=mcap, camera=config.camera, wall_clock=wall_clock
    )
    sinks = session.sinks
    if progress is not None:
        from executor.record.progress import ProgressSink

        sinks.append(ProgressSink(progress, max_attempts=config.max_retries + 1))
    try:
        result = problem.execute(tree, config, sinks, run_id)
    except BaseException:
        session.abandon()  # close what can be closed; the files keep their .partial names
        raise
    finally:
        for s in sinks[len(session.sinks) :]:
            s.close()
    summary = session.finish()
    return Recorded(result.status, summary, directory)


def print_summary(rec: Recorded, console: Any) -> None:
    from rich.markup import escape
    from rich.table import Table

    s = rec.summary
    if rec.directory is None:
        console.print(f"[red]unreachable[/red]: {escape(s['reason'])}")
        return
    t = Table(title=f"run {s['run_id']}", show_lines=False)
    for col in ("#", "plan", "motion", "family", "outcome", "attempts", "sim s", "steps"):
        t.add_column(col, justify="right" if col in ("#", "attempts", "sim s", "steps") else "left")
    for f in s["fus"]:
        color = "green" if f["outcome"] == "succeeded" else "red"
        t.add_row(
            str(f["index"]),
            f"{f['revision']}.{f['plan_index']}",
            escape(f["motion"]),
            f["family"],
            f"[{color}]{f['outcome']}[/{color}]",
            str(f["attempts"]),
            f"{f['sim_duration_ns'] / 1e9:.2f}",
            str(f["steps"]),
        )
    console.print(t)
    r = s["result"]
    color = "green" if s["status"] == "succeeded" else "red"
    console.print(
        f"[{color}]{s['status']}[/{color}]: {escape(s['reason'])} — {r.get('fus_executed', 0)} FUs, "
        f"{r.get('attempts', 0)} attempts, {r.get('replans', 0)} replans, "
        f"{r.get('sim_ns', 0) / 1e9:.2f} s sim"
    )
    for name, path in s["files"].items():
        console.print(f"  {name:<18} {escape(path)}")


def main(args: argparse.Namespace) -> int:
    from foon.commands.common import console, print_json

    problem = load_problem(
        args.files,
        args.goal,
        kitchen=args.kitchen,
        motions=args.motions,
        utensils=args.utensils,
        goals=args.goals,
    )
    rec = record_run(
        problem,
        method=args.method,
        semantics=args.semantics,
        config=run_config(args),
        out=args.out,
        rrd=not args.no_rrd,
        mcap=not args.no_mcap,
        wall_clock=args.wall_clock,
        progress=None if args.json else console,
    )
    if args.json:
        print_json(rec.summary)
    else:
        print_summary(rec, console)
    return 0 if rec.status == "succeeded" else 1
