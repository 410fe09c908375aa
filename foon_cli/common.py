"""Shared CLI helpers: the rich consoles and JSON output."""

from __future__ import annotations

import sys
from typing import Any

import orjson
from rich.console import Console

console = Console(stderr=False, highlight=False)
err_console = Console(stderr=True, highlight=False)


def print_json(data: Any) -> None:
    """Indented JSON on stdout (orjson: the course's 25 trees in a few ms, not tens)."""
    sys.stdout.write(orjson.dumps(data, option=orjson.OPT_INDENT_2).decode() + "\n")
