"""Shared CLI helpers that do not need rich: terminal-safe text, JSON output and bounded numbers.

Everything shown comes from files (labels, run ids, paths, messages): :func:`plain` and
:func:`one_line` replace every control character in it (``ESC`` sequences, C1 codes,
bidirectional overrides) with U+FFFD. The rich consoles are in :mod:`foon_cli.show`, kept apart
because rich costs about 20 ms of start-up that the JSON and file outputs never need.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from collections.abc import Callable
from typing import Any

import orjson

from foon.errors import FoonError

CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u200e\u200f\u2028\u2029\u202a-\u202e\u2066-\u2069]")


def plain(text: object) -> str:
    """``text`` with every control character (but tab and newline) shown as U+FFFD."""
    return CONTROL.sub("\ufffd", str(text))


def one_line(text: object) -> str:
    """``text`` on one terminal line: control characters, newlines included, as U+FFFD."""
    return plain(text).replace("\n", "\ufffd").replace("\t", " ")


def print_json(data: Any) -> None:
    """Indented JSON on stdout (orjson: the course's 25 trees in a few ms, not tens)."""
    sys.stdout.write(orjson.dumps(data, option=orjson.OPT_INDENT_2).decode() + "\n")


def bounded_int(flag: str, lo: int, hi: int) -> Callable[[str], int]:
    """An argparse type: an integer in ``[lo, hi]``; out of range is a :class:`FoonError` naming
    ``flag`` (exit 2, one line), like any other bad input."""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text[:40]!r}") from None
        if not lo <= v <= hi:
            raise FoonError(f"{flag} must be from {lo} to {hi}, got {text[:40]}")
        return v

    return parse


def bounded_float(flag: str, lo: float, hi: float) -> Callable[[str], float]:
    """An argparse type: a finite number in ``[lo, hi]`` (no ``nan``, no ``inf``)."""

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text[:40]!r}") from None
        if not math.isfinite(v) or not lo <= v <= hi:
            raise FoonError(f"{flag} must be a number from {lo:g} to {hi:g}, got {text[:40]}")
        return v

    return parse


def add_retry_options(p: argparse.ArgumentParser) -> None:
    """``--max-retries`` and ``--max-replans`` (shared by run, demo and sweep)."""
    p.add_argument(
        "--max-retries",
        type=bounded_int("--max-retries", 0, 100),
        default=2,
        help="retries of a failed FU (default 2)",
    )
    p.add_argument(
        "--max-replans",
        type=bounded_int("--max-replans", 0, 100),
        default=2,
        help="replans after a failed FU (default 2)",
    )
