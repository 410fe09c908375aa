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
_STRINGS = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')  # what _BRACKETS matches as a string
_NOT_BRACKETS = bytes(c for c in range(256) if c not in b"[]{}")
_NOT_QUOTES = bytes(c for c in range(256) if c not in b'[]{}"')  # nor brackets
_ONE_KIND = bytes.maketrans(b"{}", b"[]")


def _shallow(text: str) -> bool:
    """True when the brackets outside strings are balanced and nest at most :data:`MAX_DEPTH`
    deep; False: not shown, :func:`_depth_error` decides.

    C-level passes instead of :func:`_depth_error`'s walk over every token (0.40 s for the 9 MB
    kitchen of a 1M-unit synthetic FOON, 0.02 s here). Without escapes, every byte but quotes
    and brackets is deleted: ``""`` is then an empty string or two strings side by side with
    nothing between, so dropping it moves no bracket in or out of a string; the strings left
    are cut out at their quotes. With escapes, strings are cut out by a regex. Then innermost
    bracket pairs are removed, one nesting level per pass."""
    if "\\" in text:
        s = _STRINGS.sub("", text).encode().translate(_ONE_KIND, _NOT_BRACKETS)
    else:
        s = text.encode().translate(_ONE_KIND, _NOT_QUOTES).replace(b'""', b"")
        if b'"' in s:
            parts = s.split(b'"')
            if not len(parts) % 2:
                return False  # a string without its closing quote
            s = b"".join(parts[::2])
    for _ in range(MAX_DEPTH):
        if not s:
            return True
        s = s.replace(b"[]", b"")
    return not s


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
    if ("[" in text or "{" in text) and not _shallow(text):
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
