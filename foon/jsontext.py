"""JSON text from input files, decoded within bounds: one :class:`FoonError` for anything else.

``json.loads`` alone raises ``RecursionError`` on deep nesting, ``ValueError`` on an integer of more
than 4,300 digits, and accepts ``NaN``, ``Infinity`` and ``1e400`` (an infinite float). Here nesting
is limited to :data:`MAX_DEPTH`, integers to :data:`MAX_INT_DIGITS` digits, and non-finite numbers
are refused, each with the file and line.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

from foon.errors import FoonError

MAX_DEPTH = 64  # no foon input nests deeper than about 6
MAX_INT_DIGITS = 30
_BRACKETS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


def _depth_error(text: str) -> tuple[int, int] | None:
    """(line, depth) where nesting first passes :data:`MAX_DEPTH` (strings skipped), else None."""
    depth = 0
    for m in _BRACKETS.finditer(text):
        tok = m.group()
        if tok in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                return text.count("\n", 0, m.start()) + 1, depth
        elif tok in "]}":
            depth -= 1
    return None


def _int(s: str) -> int:
    if len(s.lstrip("-")) > MAX_INT_DIGITS:
        raise ValueError(f"integer of {len(s)} digits (at most {MAX_INT_DIGITS})")
    return int(s)


def _float(s: str) -> float:
    v = float(s)
    if not math.isfinite(v):
        raise ValueError(f"number {s[:20]} is out of range")
    return v


def _constant(s: str) -> Any:
    raise ValueError(f"{s} is not a JSON number")


def check_depth(text: str, where: str, what: str = "JSON") -> None:
    """:class:`FoonError` when ``text`` nests deeper than :data:`MAX_DEPTH` (before any decoder
    recurses into it)."""
    if "[" in text or "{" in text:
        deep = _depth_error(text)
        if deep is not None:
            raise FoonError(f"malformed {what}: nested more than {MAX_DEPTH} deep", where, deep[0])


def loads(text: str, where: str, what: str = "JSON") -> Any:
    """Decode ``text`` (from ``where``) within the bounds above."""
    check_depth(text, where, what)
    try:
        return json.loads(text, parse_int=_int, parse_float=_float, parse_constant=_constant)
    except json.JSONDecodeError as e:
        raise FoonError(f"malformed {what}: {e.msg} (column {e.colno})", where, e.lineno) from None
    except (ValueError, RecursionError) as e:
        raise FoonError(f"malformed {what}: {e}", where) from None
