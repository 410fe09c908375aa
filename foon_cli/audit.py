"""``foon audit FILE…``: integrity, truncation, schemas, causal consistency and agreement of recordings.

One line per check; exit 0 only when every check passes, 1 when one fails, 2 on bad input.
"""

from __future__ import annotations

import argparse
from typing import Any

from rich.markup import escape

import executor
from foon_cli.common import print_json
from foon_cli.show import console


def register(sub: Any) -> None:
    p = sub.add_parser(
        "audit",
        help="check recordings offline (CRCs, truncation, JSON Schemas, causal consistency)",
        description="Audit .mcap/.rrd recordings or run directories. Exit 0 only when every check passes.",
    )
    p.add_argument("files", nargs="+", metavar="FILE", help=".mcap, .rrd or a run directory")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    rep = executor.audit(args.files)
    if args.json:
        print_json(rep.to_dict())
    else:
        for c in rep.checks:
            mark = "[green]PASS[/green]" if c.ok else "[red]FAIL[/red]"
            console.print(f"{mark} {c.name:<10} {escape(c.file)}: {escape(c.detail)}", soft_wrap=True)
        n_bad = len(rep.failed())
        if n_bad:
            console.print(f"[red]{n_bad} of {len(rep.checks)} checks failed[/red]")
        else:
            console.print(f"[green]all {len(rep.checks)} checks passed[/green]")
    return 0 if rep.ok else 1
