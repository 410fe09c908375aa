"""``foon demo``: run the bundled example end to end, record every goal, say how to open the files.

Each goal of the bundled ``goals.json`` is retrieved, executed and recorded into
``recordings/demo/<goal>/`` (or ``--out DIR``). Exit 0 when every run was recorded — a goal whose
run fails is part of the demonstration and shows in the table — 2 on bad input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.markup import escape
from rich.table import Table

import executor
import foon
from foon.fs import slug
from foon_cli.common import print_json
from foon_cli.run import add_run_options, recordings, run_config
from foon_cli.show import console

DEFAULT_OUT = Path("recordings") / "demo"


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "demo",
        help="run the bundled example end to end and record it (.rrd for Rerun, .mcap for Foxglove)",
        description=(__doc__ or "").split("\n\n")[0],
    )

    add_run_options(p)
    p.add_argument("--out", "-o", default=str(DEFAULT_OUT), help="where the run directories go")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    config = run_config(args)
    base = foon.load_problem(motions=args.motions, utensils=args.utensils)
    out = Path(args.out)
    targets = [out / slug(goal.label) for goal in base.goals]
    from executor.record.rundir import check_target

    for d in targets:  # every output path checked before any work starts
        check_target(d)
    results = []
    for goal, directory in zip(base.goals, targets, strict=True):
        if not args.json:
            console.rule(f"[bold]{escape(goal.describe())}")
        problem = base.with_goal(goal)
        tree = foon.retrieve(problem, args.method, args.semantics)
        rec = executor.run(
            tree,
            problem,
            config=config,
            out=directory,
            record=recordings(args),
            progress=None if args.json else console,
            wall_clock=args.wall_clock,
        )
        results.append((goal, rec))
    if args.json:
        print_json([{"goal": g.to_dict(), **r.summary} for g, r in results])
        return 0
    t = Table(title="foon demo: the bundled example")
    for col in ("goal", "status", "FUs", "replans", "sim s"):
        t.add_column(col)
    t.add_column("directory", overflow="fold")
    for goal, rec in results:
        color = "green" if rec.status == "succeeded" else "red"
        t.add_row(
            escape(goal.label),
            f"[{color}]{rec.status}[/{color}]",
            str(rec.fus_executed),
            str(rec.replans),
            f"{rec.sim_s:.1f}",
            escape(str(rec.directory or "-")),
        )
    console.print(t)
    recorded = [rec for _, rec in results if rec.directory is not None]
    recorded.sort(key=lambda rec: rec.status != "succeeded")  # show a run that worked, if any
    if recorded and recorded[0].directory is not None:
        d = recorded[0].directory
        console.print("\nOpen a run:")
        if not args.no_rrd:
            console.print(f"  Rerun:    [bold]rerun {escape(str(d / 'run.rrd'))}[/bold]")
        if not args.no_mcap:
            mcap = escape(str(d / "run.mcap"))
            console.print(f"  Foxglove: open [bold]{mcap}[/bold] (Open local file; 3D panel, frame world)")
        console.print(f"  Summary:  {escape(str(d / 'summary.json'))}; the task tree: task_tree.foon / .json")
        console.print("  Compare two runs: rerun rrd compare --unordered A/run.rrd B/run.rrd")
    return 0
