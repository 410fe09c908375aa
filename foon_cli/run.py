"""``foon run``: retrieve a task tree, execute it headless and record it into a run directory.

``foon run [FILES…] --goal G --method M --kitchen K [--motions R] [--utensils U] [--semantics S]
[--seed N] [--success MODEL] [--max-retries N] [--max-replans N] [--camera]
[--no-rrd|--no-mcap] [--wall-clock] [--out DIR] [--json]``

One FILE is a recipe run as it is written (:mod:`foon.recipe`): without ``--goal`` (and ``--goals``)
the goal is its final product, the output the file marks (else the last unit's); without
``--kitchen`` the kitchen is every input no earlier unit makes. Both are printed before the run.

Writes ``runs/<run-id>/`` (or ``--out DIR``): ``run.rrd``, ``run.mcap``,
``summary.json`` and the task tree as FOON text and JSON, each under a temporary name until it is
complete. With no FILES the bundled example is used, with its kitchen, motions, utensils and
goals as defaults. Exit 0: the run succeeded; 1: it failed, was aborted, or the goal is
unreachable; 2: bad input.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rich.markup import escape
from rich.table import Table

import executor
import foon
from executor.result import RunConfig, RunResult
from executor.run_api import make_run_id
from executor.success import MODES
from foon.errors import FoonError
from foon.recipe import RULE_TEXT
from foon.retrieval import DEFAULT_METHOD, METHODS, SEMANTICS
from foon_cli.common import add_retry_options, bounded_int, print_json
from foon_cli.reading import load_problem
from foon_cli.show import console

DEFAULT_ROOT = Path("runs")  # in the working directory, apart from the fixtures in recordings/


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "run",
        help="retrieve a task tree, execute it in headless MuJoCo and record it (.rrd, .mcap, summary)",
        description=(__doc__ or "").split("\n\n")[0],
    )
    p.add_argument("files", nargs="*", metavar="FILE", help="FOON files (default: the bundled example)")
    p.add_argument("--goal", "-g", help="goal: a label, a JSON object, or a label from --goals")
    p.add_argument("--goals", help="goals JSON to resolve --goal against (bundled example: its goals)")
    p.add_argument(
        "--kitchen", "-k", help="kitchen JSON (required with several FILES; one recipe FILE: its own inputs)"
    )
    add_run_options(p)
    p.add_argument("--out", "-o", help="run directory (default: runs/<run-id>)")
    p.set_defaults(func=main)


def add_run_options(p: argparse.ArgumentParser) -> None:
    """Options shared by ``foon run`` and ``foon demo`` (choices from the registries)."""
    p.add_argument("--method", "-m", choices=METHODS, default=DEFAULT_METHOD)
    p.add_argument("--semantics", "-s", choices=SEMANTICS, default="strict")
    p.add_argument(
        "--supply",
        choices=("stock", "once"),
        default="stock",
        help='kitchen objects are stock (never used up unless "count" says) or once (count 1 each)',
    )
    p.add_argument("--motions", help="motion success-rate table")
    p.add_argument("--utensils", help="utensil list")
    p.add_argument(
        "--seed", type=bounded_int("--seed", 0, 2**63 - 1), default=0, help="seed of the run (default 0)"
    )
    p.add_argument("--success", choices=MODES, default=MODES[0], help="success model")
    add_retry_options(p)
    p.add_argument("--camera", action="store_true", help="render camera frames into the recordings")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--no-rrd", action="store_true", help="do not write run.rrd")
    g.add_argument("--no-mcap", action="store_true", help="do not write run.mcap")
    p.add_argument(
        "--wall-clock", action="store_true", help="keep wall-clock fields (files no longer reproducible)"
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")


def run_config(args: argparse.Namespace) -> RunConfig:
    if args.max_retries < 0 or args.max_replans < 0:
        raise FoonError("--max-retries and --max-replans must be zero or more")
    return RunConfig(
        seed=args.seed,
        success=args.success,
        max_retries=args.max_retries,
        max_replans=args.max_replans,
        camera=args.camera,
    )


def recordings(args: argparse.Namespace) -> tuple[str, ...]:
    return tuple(f for f, off in (("rrd", args.no_rrd), ("mcap", args.no_mcap)) if not off)


def print_result(r: RunResult, console: Any) -> None:
    if r.status == "unreachable":
        console.print(f"[red]unreachable[/red]: {escape(r.reason)}")
        return
    t = Table(title=f"run {escape(r.run_id)}", show_lines=False)
    for col in ("#", "plan:step", "motion", "family", "outcome", "attempts", "sim s", "steps"):
        num = col in ("#", "attempts", "sim s", "steps")
        t.add_column(col, justify="right" if num else "left", no_wrap=num or col == "plan:step")
    for f in r.fus:
        color = "green" if f.outcome == "succeeded" else "yellow" if f.defect else "red"
        outcome = "plan defect" if f.defect else f.outcome
        t.add_row(
            str(f.index),
            f"{f.revision}:{f.plan_index}",
            escape(f.motion),
            f.family,
            f"[{color}]{outcome}[/{color}]",
            str(f.attempts),
            f"{(f.sim_ns_end - f.sim_ns_start) / 1e9:.2f}",
            str(f.steps),
        )
    console.print(t)
    color = "green" if r.status == "succeeded" else "red"
    console.print(
        f"[{color}]{r.status}[/{color}]: {escape(r.reason)} — {r.fus_executed} FUs, "
        f"{r.attempts} attempts, {r.replans} replans, {r.sim_s:.2f} s sim"
    )
    for name, path in r.summary.get("files", {}).items():
        console.print(f"  {escape(name):<18} {escape(path)}")


def print_recipe(problem: foon.Problem, console: Any) -> None:
    """What was derived from the recipe file: the goal and its rule, the kitchen."""
    r = problem.recipe
    assert r is not None
    if problem.goal is not None and problem.goal == r.goal:
        console.print(f"goal: {escape(r.goal.describe())} ({RULE_TEXT[r.rule]})")
    if problem.kitchen == r.kitchen:
        console.print(f"kitchen: {len(r.kitchen)} objects, every input no earlier unit makes")


def main(args: argparse.Namespace) -> int:
    problem = load_problem(args, goal=args.goal, goals=args.goals, supply=args.supply)
    if problem.recipe is not None and not args.json:
        print_recipe(problem, console)
    config = run_config(args)
    tree = foon.retrieve(problem, args.method, args.semantics)

    result = executor.run(
        tree,
        problem,
        config=config,
        out=args.out or DEFAULT_ROOT / make_run_id(tree, problem, config),
        record=recordings(args),
        progress=None if args.json else console,
        wall_clock=args.wall_clock,
    )
    if args.json:
        print_json(result.summary)
    else:
        print_result(result, console)
    return 0 if result.status == "succeeded" else 1
