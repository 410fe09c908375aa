"""``foon info [FILES…] [--strict] [--json]``: what a set of FOON files holds once merged."""

from __future__ import annotations

import argparse
from typing import Any

from rich.table import Table

from foon.errors import FoonError
from foon.gc_pause import paused_gc
from foon.loading import default_paths, merge_results, parse_all
from foon_cli.common import bounded_int, print_json
from foon_cli.reading import read_progress
from foon_cli.show import console, err_console, escape


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "info",
        help="summarise FOON files: units, objects, labels, motions, duplicates, diagnostics",
        description="Parse and merge FOON files (the bundled example when none are given); summarise them.",
    )
    p.add_argument("files", nargs="*", metavar="FILE", help="FOON text files, merged in order")
    p.add_argument("--strict", action="store_true", help="any diagnostic is an error (exit 2)")
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    p.add_argument(
        "--top",
        type=bounded_int("--top", 0, 1_000_000),
        default=10,
        help="how many most frequent labels/motions to list",
    )
    p.set_defaults(func=run)


def summary(files: list[str], strict: bool, top: int = 10) -> dict[str, Any]:
    """The facts ``foon info`` prints, as JSON-ready data."""
    with read_progress(files) as progress, paused_gc():
        results = parse_all(files, strict=strict, progress=progress)
        foon = merge_results(results)
    stats = foon.stats()
    paths = [str(p) for p in (files or default_paths())]
    return {
        "files": [
            {
                "path": r.path,
                "dialect": r.dialect,
                "units": len(r.units),
                "diagnostics": len(r.diagnostics),
            }
            for r in results
        ],
        "sources": paths,
        **stats,
        "dialects": sorted({r.dialect for r in results}),
        "top_labels": foon.labels().most_common(top),
        "top_motions": foon.motions().most_common(top),
        "diagnostic_list": [d.to_dict() for d in foon.diagnostics],
    }


MAX_LISTED = 100  # diagnostics listed on the terminal; --json has them all


def run(args: argparse.Namespace) -> int:
    if args.top < 0:
        raise FoonError("--top must be zero or more")
    data = summary(args.files, args.strict, args.top)
    if args.json:
        print_json(data)
        return 0
    _print_tables(data)
    return 0


def _print_tables(data: dict[str, Any]) -> None:
    files = Table(title="FOON files", show_lines=False)
    files.add_column("file", overflow="fold")  # a path is folded, never cut
    files.add_column("dialect")
    files.add_column("units", justify="right")
    files.add_column("diagnostics", justify="right")
    for f in data["files"]:
        files.add_row(escape(f["path"]), escape(f["dialect"]), str(f["units"]), str(f["diagnostics"]))
    console.print(files)

    merged = Table(title="Merged universal FOON")
    merged.add_column("measure")
    merged.add_column("value", justify="right")
    for key in ("units_read", "duplicates_removed", "units", "objects", "labels", "motions", "diagnostics"):
        merged.add_row(key.replace("_", " "), str(data[key]))
    merged.add_row("dialects", escape(", ".join(data["dialects"])))
    console.print(merged)

    for title, rows in (
        ("Most frequent labels", data["top_labels"]),
        ("Most frequent motions", data["top_motions"]),
    ):
        if not rows:
            continue
        t = Table(title=title)
        t.add_column("name")
        t.add_column("count", justify="right")
        for name, n in rows:
            t.add_row(escape(name), str(n))
        console.print(t)

    diags = data["diagnostic_list"]
    if diags:
        err_console.print(f"[yellow]{len(diags)} diagnostic(s):[/yellow]")
        for d in diags[:MAX_LISTED]:
            where = f"{d['path']}:{d['line']}" if d["line"] else d["path"]
            shown = d["text"] if len(d["text"]) <= 80 else d["text"][:77] + "..."
            err_console.print(
                f"  {d['severity']}: {where}: {d['message']}" + (f": {shown!r}" if shown else ""),
                markup=False,
                soft_wrap=True,  # one line per diagnostic, as editors and grep read file:line
            )
        if len(diags) > MAX_LISTED:
            err_console.print(f"  … and {len(diags) - MAX_LISTED} more (--json lists every one)")
    console.print(
        f"{len(data['files'])} file(s): {data['units']} units after merging "
        f"({data['duplicates_removed']} duplicates removed), {data['diagnostics']} diagnostic(s)"
    )
