"""Parsers of single FOON lines: an ``O`` line, an ``S`` line, a block's ``S`` lines, an ``M`` line.

Each is a pure function of the line's text, so :class:`foon.parser.Parser` caches its results per
distinct text; the results are named tuples (:class:`Head`, :class:`StateHit`, :class:`Body`,
:class:`MotionHit`) carrying the problems found, each a :class:`Problem`. What is an error and what a
warning is fixed by ``shared/docs/foon-format.md`` (see :mod:`foon.parser`).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import NamedTuple

from foon.model import Motion, State, StatesIdentity, build_state, norm, state_identity

AGENTS = {"robot": "Robot", "human": "Human"}
ASSUMED = "Assumed"
_TIME = re.compile(r"\d+:[0-5]\d(?::[0-5]\d)?")


def _no_brackets(text: str) -> bool:
    """No ``{ } [ ]`` in ``text`` (four C-level scans: much cheaper than a set test per character)."""
    return not ("{" in text or "}" in text or "[" in text or "]" in text)


# A problem found inside a cached block or line: (line offset, message, text, severity).
class Problem(NamedTuple):
    """A problem found inside a cached block or line."""

    offset: int  # lines after the block's O line (0: the O line itself)
    message: str
    text: str
    severity: str


ERROR, WARNING = "error", "warning"
# The common results are made by ``tuple.__new__`` directly: a named tuple's generated ``__new__``
# is a Python-level call (4% of the parse of a large synthetic FOON, py-spy)
_new = tuple.__new__


def _node_id(head: str, letter: str) -> tuple[bool, int | None]:
    """``"O278"`` → (True, 278); ``"O"`` → (True, None); anything else → (False, None)."""
    if head == letter:
        return True, None
    rest = head[1:]
    if head[:1] == letter and rest.isascii() and rest.isdigit():
        return True, int(rest)
    return False, None


def _split(line: str) -> list[str]:
    return [f.strip() for f in line.split("\t")]


def _parse_flag(text: str) -> bool | None:
    if text.isascii() and text.isdigit() and int(text) in (0, 1):
        return text.lstrip("0") == "1"
    return None


class Head(NamedTuple):
    """The cached parse of one ``O`` line."""

    label: str  # normalised
    moving: bool
    id: int | None
    marker: int | None
    goal: bool
    problems: tuple[tuple[str, str], ...]  # (message, severity)
    level: int  # dialect level
    fatal: bool


class StateHit(NamedTuple):
    """The cached parse of one ``S`` line (raw text); a blank or comment line gives (None, (), 0)."""

    state: State | None
    problems: tuple[tuple[str, str], ...]  # (message, severity)
    level: int  # dialect level


def parse_head(head: str, norm: Callable[[str], str] = norm) -> Head:
    """Parse an ``O`` line (see the module docstring for what is an error)."""
    if head[:2] == "O\t" and "\t" not in head[2:] and "!" not in head:  # the course form
        label = head[2:].strip()
        if label:
            return _new(Head, (norm(label), False, None, None, False, (), 0, False))
    problems: list[tuple[str, str]] = []
    fields = _split(head)
    ok, oid = _node_id(fields[0], "O")
    if not ok:
        return Head(
            "",
            False,
            None,
            None,
            False,
            (("unrecognised line (expected 'O[ID] TAB label')", ERROR),),
            0,
            True,
        )
    level = 2 if oid is not None else 0
    goal = False
    if "!" in head:
        if "!" in fields[2:]:
            goal = True
            fields = [f for i, f in enumerate(fields) if i < 2 or f != "!"]
        if len(fields) > 1 and (fields[1].startswith("!") or fields[1].endswith("!")):
            goal = True
            fields[1] = fields[1].strip("!").strip()
        if goal:
            level = max(level, 1)
    label = fields[1] if len(fields) > 1 else ""
    moving = False
    marker: int | None = None
    fatal = False
    if not label:
        problems.append(("object line without a label", ERROR))
        fatal = True
    if len(fields) > 4:
        problems.append(
            ("object line has too many fields (expected 'O[ID] TAB label [TAB flag [TAB marker]]')", ERROR)
        )
        fatal = True
    if len(fields) >= 3:
        level = max(level, 1)
        flag = _parse_flag(fields[2])
        if flag is None:
            problems.append((f"bad motion flag {fields[2]!r} (expected 0 or 1)", ERROR))
            fatal = True
        else:
            moving = flag
    if len(fields) == 4:
        m = fields[3]
        if m.isascii() and m.isdigit():
            marker = int(m)
        else:
            problems.append((f"bad category marker {m!r} (expected a number)", ERROR))
            fatal = True
    return Head(norm(label), moving, oid, marker, goal, tuple(problems), level, fatal)


# Cached parse of the S lines of a block (their text): states, their identity part, problems
# (offset from the O line, message, text, severity), fatal. (The dialect level is noted when
# each S line is first parsed.)
class Body(NamedTuple):
    """The cached parse of the ``S`` lines of a block."""

    states: tuple[State, ...]
    identity: StatesIdentity
    problems: tuple[Problem, ...]
    fatal: bool


def parse_body(lines: list[str], state_of: Callable[[str], StateHit]) -> Body:
    """Parse the lines of a block after its ``O`` line (``state_of``: the cached line parse)."""
    problems: list[Problem] = []
    states: list[State] = []
    fatal = False
    for off, line in enumerate(lines, 1):
        st, found, _ = state_of(line)
        if found:
            for msg, sev in found:
                problems.append(Problem(off, msg, line.strip(), sev))
        if st is None:
            fatal = fatal or bool(found)
            continue
        states.append(st)
    sts = tuple(states)
    return Body(sts, state_identity(sts), tuple(problems), fatal)


NO_BODY = Body((), state_identity(()), (), False)
NO_PROBLEMS: tuple[Problem, ...] = ()


# The common S line forms in one match: "S TAB name", "S TAB name TAB {a,b}", "S TAB name TAB [x]"
# (spaces around the argument allowed, no brackets or extra tabs); anything else is read field by field.
_S_LINE = re.compile(
    r"S\t([^\t{}\[\]]*)"  # the name
    r"(?:\t[^\S\t]*(?:\{([^\t{}\[\]]*)\}|\[([^\t{}\[\]]*)\])[^\S\t]*)?"  # TAB {list} or TAB [object]
).fullmatch


def parse_state(line: str, norm: Callable[[str], str] = norm) -> StateHit:
    """One line of an object block → (state or None, problems, dialect level); cacheable.

    ``norm`` normalises names (a parser passes its per-file cache)."""
    m = _S_LINE(line)
    if m is not None:
        name, items, one = m.groups()
        name = name.strip()
        if name:
            if items is not None:
                args = items.split(",")
                if "" not in map(str.strip, args):
                    return _new(StateHit, (build_state(norm(name), "{", tuple(map(norm, args)), None), (), 0))
            elif one is None:
                return _new(StateHit, (build_state(norm(name), None, (), None), (), 0))
            elif one.strip():
                return _new(StateHit, (build_state(norm(name), "[", (norm(one),), None), (), 0))
    st, problems = parse_state_line(line.strip())
    return StateHit(st, problems, 2 if st is not None and st.id is not None else 0)


def parse_state_line(line: str) -> tuple[State | None, tuple[tuple[str, str], ...]]:
    problems: list[tuple[str, str]] = []
    if not line or line[0] == "#":
        return None, ()
    fields = _split(line)
    ok, sid = _node_id(fields[0], "S")
    if not ok:
        problems.append(("unrecognised line (expected 'S[ID] TAB state [TAB {a,b} | TAB [x]]')", ERROR))
        return None, tuple(problems)
    if len(fields) < 2 or not fields[1]:
        problems.append(("state line without a state", ERROR))
        return None, tuple(problems)
    name = fields[1]
    if len(fields) == 2 and name[-1:] in "}]" and ("{" in name or "[" in name):
        # ``S TAB under [pan]``: the argument written in the name's field, split it off
        cut = min(i for i in (name.find("{"), name.find("[")) if i >= 0)
        fields = [fields[0], name[:cut].strip(), name[cut:]]
        name = fields[1]
    if not name or not _no_brackets(name):
        problems.append(("brackets in a state name (the argument goes in its own TAB field)", ERROR))
        return None, tuple(problems)
    if len(fields) == 2:
        return State(name, None, (), sid), tuple(problems)
    if len(fields) > 3:
        problems.append(("state line has too many fields", ERROR))
        return None, tuple(problems)
    arg = fields[2]
    if len(arg) >= 2 and arg[0] == "{" and arg[-1] == "}":
        inner = arg[1:-1]
        if not _no_brackets(inner):
            problems.append(("malformed ingredient list", ERROR))
            return None, tuple(problems)
        items = list(map(str.strip, inner.split(","))) if inner.strip() else []
        if len(items) > 1 and not items[-1]:
            items.pop()  # a trailing comma: ``{a,b,}``
        if "" in items:
            problems.append(("empty item in an ingredient list (ignored)", WARNING))
            items = [a for a in items if a]
        return State(name, "{", tuple(items), sid), tuple(problems)
    if len(arg) >= 2 and arg[0] == "[" and arg[-1] == "]":
        inner = arg[1:-1].strip()
        if not _no_brackets(inner):
            problems.append(("malformed related object", ERROR))
            return None, tuple(problems)
        if not inner:
            problems.append(("empty related object '[]'", WARNING))
            return State(name, "[", (), sid), tuple(problems)
        return State(name, "[", (inner,), sid), tuple(problems)
    problems.append(("state argument must be '{a,b,...}' or '[x]'", ERROR))
    return None, tuple(problems)


class MotionHit(NamedTuple):
    """The cached parse of one ``M`` line."""

    motion: Motion | None
    problems: list[Problem]
    level: int  # dialect level


def _parse_time(text: str) -> tuple[str, bool]:
    """Normalise a timestamp. Returns (value, ok); a value that is not ok is kept as written."""
    low = text.lower()
    if low in ("assumed", "assume"):
        return ASSUMED, True
    if _TIME.fullmatch(text):
        return text, True
    return text, False


def parse_motion(line: str) -> MotionHit:
    """Parse an ``M`` line: ``M[ID] TAB name``, then optionally the times (``<start,end>``,
    ``<Assumed>`` or ``start TAB end``), then optionally ``agent TAB rate``."""
    fields = _split(line)
    ok, mid = _node_id(fields[0], "M")
    if not ok:
        return _motion_error("unrecognised line (expected 'M[ID] TAB motion ...')", line, 0)
    level = 2 if mid is not None else 0
    if len(fields) < 2 or not fields[1] or not fields[1].rstrip("*").strip():
        return _motion_error("motion line without a motion name", line, level)
    times = _motion_times(fields[2:])
    if isinstance(times, str):
        return _motion_error(times, line, level)
    start, end, rest = times
    problems: list[Problem] = []
    agent = rate = None
    if rest:
        tail = _motion_tail(rest, line, problems)
        if isinstance(tail, str):
            return _motion_error(tail, line, level)
        agent, rate = tail
    if start is not None and end is not None:
        level = max(level, 1)
        start = _checked_time(start, line, problems)
        end = _checked_time(end, line, problems)
    return MotionHit(Motion(fields[1], id=mid, start=start, end=end, agent=agent, rate=rate), problems, level)


def _motion_error(message: str, line: str, level: int) -> MotionHit:
    """An ``M`` line that gives no motion: one error."""
    return MotionHit(None, [Problem(0, message, line, ERROR)], level)


def _motion_times(rest: list[str]) -> tuple[str | None, str | None, list[str]] | str:
    """(start, end, the fields after them) of the fields after the motion name (no times: None,
    None), or the error message."""
    if rest and rest[0].startswith("<"):
        one = rest[0]
        if not one.endswith(">"):
            return "unclosed '<start,end>' field"
        parts = [p.strip() for p in one[1:-1].split(",")]
        if len(parts) == 1 and parts[0].lower() in ("assumed", "assume"):
            parts = [parts[0], parts[0]]
        if len(parts) != 2:
            return "expected '<start,end>' or '<Assumed>'"
        return parts[0], parts[1], rest[1:]
    if rest:
        if len(rest) < 2:
            return "motion line has a start time but no end time"
        return rest[0], rest[1], rest[2:]
    return None, None, rest


def _motion_tail(rest: list[str], line: str, problems: list[Problem]) -> tuple[str, float] | str:
    """(agent, rate) of the fields after the times, or the error message; an unknown agent is kept
    with a warning added to ``problems``."""
    if len(rest) != 2:
        return "motion tail must be 'agent TAB rate'"
    agent_text, rate_text = rest
    agent = AGENTS.get(agent_text.lower())
    if agent is None:
        problems.append(
            Problem(0, f"unknown agent {agent_text!r} (expected Robot or Human; kept)", line, WARNING)
        )
        agent = agent_text
    try:
        rate = float(rate_text)
    except ValueError:
        rate = None
    if rate is None or not 0.0 <= rate <= 1.0:
        return f"bad success rate {rate_text!r} (expected a number in [0, 1])"
    return agent, rate


def _checked_time(text: str, line: str, problems: list[Problem]) -> str:
    """A timestamp normalised (:func:`_parse_time`); one that cannot be read adds a warning."""
    value, good = _parse_time(text)
    if not good:
        problems.append(
            Problem(
                0,
                f"ambiguous timestamp {value!r} (expected m:ss, h:mm:ss or Assumed; kept as written)",
                line,
                WARNING,
            )
        )
    return value
