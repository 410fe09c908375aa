"""``foon retrieve``: task trees for one or more goals, as a table, FOON text, JSON or dot.

With no FOON files the bundled example is used, with its kitchen, motion table, utensils and
goals as defaults (``--goal``/``--goals`` absent: every example goal). With files, ``--kitchen``
and a goal are required. Exit 0 when every tree is executable, 1 when one is not (unreachable,
or a classic tree that fails the check: the reason is printed), 2 on bad input.

``--out PATH`` writes atomically: one goal → PATH is the file; several goals → PATH is a
directory with one ``NN-<label>.<ext>`` per goal. The format is ``--format``, else PATH's
extension (``.json``, ``.dot``, else FOON text). ``--format`` without ``--out`` prints that
format instead of the table; ``--json`` prints every tree's JSON (a list) for scripts.
"""

from __future__ import annotations

import argparse
import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from foon.errors import FoonError

if TYPE_CHECKING:
    from foon.goals import Goal
    from foon.model import FoonObject
    from foon.tasktree import InputDigest, TaskTree

FORMATS = ("text", "json", "dot")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "retrieve",
        help="retrieve task trees (ids, h1, h2, optimal; classic or strict semantics)",
        description=__doc__.split("\n\n", 1)[0] if __doc__ else None,
    )
    p.add_argument("files", nargs="*", metavar="FILE", help="FOON text files (default: bundled example)")
    p.add_argument("--kitchen", metavar="K", help="kitchen JSON (objects available at start)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--goal", action="append", metavar="G", help="label, full object or JSON (repeatable)")
    g.add_argument("--goals", metavar="GOALS", help="goals JSON: retrieve every goal in it")
    p.add_argument("--method", choices=("ids", "h1", "h2", "optimal"), default="h1")
    p.add_argument("--semantics", choices=("strict", "classic"), default="strict")
    p.add_argument("--objective", choices=("rate", "steps"), default="rate", help="optimal only")
    p.add_argument("--max-depth", type=int, metavar="N", help="ids bound (default: number of FUs)")
    p.add_argument("--motions", metavar="R", help="motion success-rate table (motion TAB rate)")
    p.add_argument("--utensils", metavar="U", help="utensil labels, one per line")
    p.add_argument("--format", choices=FORMATS, help="print or write the tree in this format")
    p.add_argument("--out", metavar="PATH", help="write the tree(s) here (atomically)")
    p.add_argument("--json", action="store_true", help="print the trees as JSON instead of tables")
    p.add_argument("--strict", action="store_true", help="any FOON diagnostic is an error (exit 2)")
    p.set_defaults(func=run)


@dataclass(frozen=True)
class Inputs:
    """Everything a retrieval reads, resolved from the arguments (defaults: the bundled example)."""

    files: tuple[Path, ...]
    kitchen: Path
    motions: Path | None
    utensils: Path | None
    goals: Path | None

    def digests(self) -> tuple[InputDigest, ...]:
        from foon.tasktree import InputDigest

        out = [InputDigest.of("foon", f) for f in self.files]
        for role, path in (
            ("kitchen", self.kitchen),
            ("motions", self.motions),
            ("utensils", self.utensils),
            ("goals", self.goals),
        ):
            if path is not None:
                out.append(InputDigest.of(role, path))
        return tuple(out)


def resolve_inputs(args: argparse.Namespace) -> Inputs:
    """Paths from the arguments; with no FOON files, the bundled example's companions as defaults."""
    from foon import examples

    bundled = not args.files
    kitchen = args.kitchen or (examples.KITCHEN if bundled else None)
    if kitchen is None:
        raise FoonError("--kitchen is required when FOON files are given")
    goals = args.goals or (examples.GOALS if bundled and not args.goal else None)
    if not bundled and not args.goal and not args.goals:
        raise FoonError("give --goal G or --goals FILE when FOON files are given")
    return Inputs(
        files=tuple(Path(f) for f in args.files) or (examples.FOON,),
        kitchen=Path(kitchen),
        motions=Path(args.motions) if args.motions else (examples.MOTIONS if bundled else None),
        utensils=Path(args.utensils) if args.utensils else (examples.UTENSILS if bundled else None),
        goals=Path(goals) if goals else None,
    )


def run(args: argparse.Namespace) -> int:
    from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
    from foon.goals import goals_from_file, resolve_goal
    from foon.loading import load_foon
    from foon.retrieval import Planner

    if args.max_depth is not None and args.max_depth < 0:
        raise FoonError("--max-depth must be zero or more")
    inp = resolve_inputs(args)
    fmt = args.format or (_format_of(args.out) if args.out else None)
    foon = load_foon(list(inp.files), strict=args.strict)
    kitchen = load_kitchen(inp.kitchen)
    motions = load_motion_table(inp.motions) if inp.motions else None
    utensils = load_utensils(inp.utensils) if inp.utensils else frozenset()
    if args.goal:
        from foon import examples

        known = load_goals(examples.GOALS) if not args.files else ()
        goals = [g for spec in args.goal for g in resolve_goal(spec, foon, known)]
    else:
        assert inp.goals is not None
        goals = list(goals_from_file(inp.goals))
    planner = Planner(foon, kitchen, motions, utensils, inp.digests())
    trees = [
        planner.retrieve(g.obj, args.method, args.semantics, args.objective, args.max_depth) for g in goals
    ]
    if args.out:
        _write(Path(args.out), trees, fmt or "text")
    if args.json:
        from foon.commands.common import print_json

        print_json([t.to_json() for t in trees])
    elif fmt and not args.out:
        import sys

        for t in trees:
            sys.stdout.write(render(t, fmt))
    else:
        for g, t in zip(goals, trees, strict=True):
            print_tree(t, g, planner.rates.rate, planner.index.unit_id)
        if args.out:
            from rich.text import Text

            from foon.commands.common import console

            console.print(Text(f"wrote {args.out}"))
    return 0 if all(t.check.ok for t in trees) else 1


def _format_of(path: str) -> str:
    suffix = Path(path).suffix.lower()
    return {".json": "json", ".dot": "dot", ".gv": "dot"}.get(suffix, "text")


def render(tree: TaskTree, fmt: str) -> str:
    if fmt == "json":
        return tree.dumps()
    if fmt == "dot":
        return tree.to_dot()
    return tree.to_foon_text()


def _slug(obj: FoonObject) -> str:
    return re.sub(r"[^a-z0-9]+", "-", obj.label).strip("-") or "goal"


def _write(out: Path, trees: list[TaskTree], fmt: str) -> None:
    from foon.commands.common import atomic_write_text

    texts = [render(t, fmt) for t in trees]  # render everything before writing anything
    if len(trees) == 1 and not out.is_dir():
        atomic_write_text(out, texts[0])
        return
    if out.exists() and not out.is_dir():
        raise FoonError("several goals: --out must be a directory", str(out))
    ext = {"json": "json", "dot": "dot", "text": "txt"}[fmt]
    for i, (t, text) in enumerate(zip(trees, texts, strict=True)):
        atomic_write_text(out / f"{i:02d}-{_slug(t.goal)}.{ext}", text)


def print_tree(tree: TaskTree, goal: Goal | None, rates: tuple[float, ...], unit_id: dict) -> None:  # type: ignore[type-arg]
    """The terminal view: a table of the steps, then leaves, missing objects and the verdict."""
    from rich.table import Table
    from rich.text import Text

    from foon.commands.common import console

    title = f"{tree.goal.describe()}  [{tree.method}, {tree.semantics}"
    title += f", {tree.objective}]" if tree.objective else "]"
    table = Table(title=Text(title, style="bold"), title_justify="left", show_lines=False)
    table.add_column("step", justify="right")
    table.add_column("motion")
    table.add_column("rate", justify="right")
    table.add_column("inputs → outputs")
    for i, u in enumerate(tree.units):
        uid = unit_id.get(u)
        rate = f"{rates[uid]:.2f}" if uid is not None else "-"
        bad = not tree.check.ok and tree.check.failed_index == i
        flow = Text(", ".join(o.describe() for o in u.inputs))
        flow.append(" → ", style="bold")
        flow.append(", ".join(o.describe() for o in u.outputs))
        table.add_row(str(i), Text(u.motion.name, style="bold red" if bad else ""), rate, flow)
    if goal is not None:
        console.print(Text(f"goal: {goal.how}", style="dim"))
    console.print(table)
    if tree.leaves:
        console.print(
            Text("leaves (from the kitchen): ", style="bold")
            + Text("; ".join(o.describe() for o in tree.leaves))
        )
    if tree.missing:
        console.print(
            Text("missing: ", style="bold red") + Text("; ".join(o.describe() for o in tree.missing))
        )
    for n in tree.notes:
        console.print(Text(f"note: {n}", style="dim"))
    if tree.check.ok:
        console.print(Text(f"executable ({len(tree.units)} FUs)", style="bold green"))
    else:
        console.print(Text(f"NOT executable: {tree.check.message}", style="bold red"))
    console.print()
