"""Parse FOON text (course, seed and lab dialects) into functional units with diagnostics.

The format is fixed by ``shared/docs/foon-format.md``. The parser is one pass over the lines of
the whole text (split once). A unit is the text between two ``//`` separators: object blocks (an
``O`` line and its ``S`` lines) as inputs, one ``M`` line, object blocks as outputs.

Speed comes from caching: an object block is parsed once per distinct raw text (the block's lines
as a tuple) and an ``M`` line once per distinct line, so the course universal FOON, where most
blocks repeat, is parsed with few object constructions.

Defects (see the spec) become :class:`~foon.errors.Diagnostic` records:

* ``severity="error"``: the unit is **dropped** (unrecognised line, ``S`` before any ``O``, no
  ``M`` or two ``M`` lines, no inputs, a bad flag, marker or rate, an empty label, a malformed
  argument);
* ``severity="warning"``: the unit is **kept** (no outputs, a timestamp that cannot be read
  unambiguously such as ``3:0s7`` — kept as written —, an unknown agent, an empty ``[]``
  argument or empty list items).

Unambiguous variants are normalised silently: ``assumed``/``Assume`` → ``Assumed``, flag ``00`` →
``0``, spaces around list items, CRLF line ends, surrounding spaces of fields.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from foon.errors import Diagnostic, FoonError
from foon.model import FoonObject, FunctionalUnit, Motion, SourceRef, State

COURSE, SEED, LAB = "course", "seed", "lab"
_DIALECTS = (COURSE, SEED, LAB)

AGENTS = {"robot": "Robot", "human": "Human"}
ASSUMED = "Assumed"
_FAST = frozenset("OSM#/")
_BROKEN = Motion("?")
_TIME = re.compile(r"\d+:[0-5]\d(?::[0-5]\d)?")


@dataclass(frozen=True, slots=True)
class ParseResult:
    """What one file gave: the units kept (in file order), every diagnostic, and its dialect."""

    path: str
    units: tuple[FunctionalUnit, ...]
    diagnostics: tuple[Diagnostic, ...]
    dialect: str


# A problem found inside a cached block or line: (line offset, message, text, severity).
_Problem = tuple[int, str, str, str]
_ERROR, _WARNING = "error", "warning"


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


def _parse_object_block(
    lines: tuple[str, ...], state_cache: dict[str, tuple[State | None, tuple[tuple[str, str], ...]]]
) -> tuple[FoonObject | None, list[_Problem], int]:
    """Parse an ``O`` line and its ``S`` lines. Returns (object or None, problems, dialect level).

    The dialect level is 0 (course), 1 (flags/markers/goal marks: seed) or 2 (IDs: lab).
    """
    problems: list[_Problem] = []
    level = 0
    head = lines[0]
    fields = _split(head)
    ok, oid = _node_id(fields[0], "O")
    if not ok:  # the main loop only hands over lines starting with "O"
        return None, [(0, "unrecognised line (expected 'O[ID] TAB label')", head, _ERROR)], 0
    if oid is not None:
        level = 2
    goal = False
    if any(f == "!" for f in fields[2:]):
        goal = True
        fields = [f for i, f in enumerate(fields) if i < 2 or f != "!"]
    label = fields[1] if len(fields) > 1 else ""
    if label.startswith("!") or label.endswith("!"):
        goal = True
        label = label.strip("!").strip()
    if goal:
        level = max(level, 1)
    moving = False
    marker: int | None = None
    fatal = False
    if not label:
        problems.append((0, "object line without a label", head, _ERROR))
        fatal = True
    if len(fields) > 4:
        problems.append(
            (
                0,
                "object line has too many fields (expected 'O[ID] TAB label [TAB flag [TAB marker]]')",
                head,
                _ERROR,
            )
        )
        fatal = True
    if len(fields) >= 3:
        level = max(level, 1)
        flag = _parse_flag(fields[2])
        if flag is None:
            problems.append((0, f"bad motion flag {fields[2]!r} (expected 0 or 1)", head, _ERROR))
            fatal = True
        else:
            moving = flag
    if len(fields) == 4:
        m = fields[3]
        if m.isascii() and m.isdigit():
            marker = int(m)
        else:
            problems.append((0, f"bad category marker {m!r} (expected a number)", head, _ERROR))
            fatal = True
    states: list[State] = []
    for off in range(1, len(lines)):
        line = lines[off]
        s = line.strip()
        if not s or s[0] == "#":
            continue
        hit = state_cache.get(s)
        if hit is None:
            hit = state_cache[s] = _parse_state(s)
        st, found = hit
        for msg, sev in found:
            problems.append((off, msg, s, sev))
        if st is None:
            fatal = True
            continue
        if st.id is not None:
            level = 2
        states.append(st)
    if fatal:
        return None, problems, level
    obj = FoonObject(label, tuple(states), moving=moving, id=oid, marker=marker, goal_mark=goal)
    return obj, problems, level


def _parse_state(line: str) -> tuple[State | None, tuple[tuple[str, str], ...]]:
    """One (trimmed) ``S`` line → (state or None, problems as (message, severity)); cacheable."""
    problems: list[tuple[str, str]] = []
    fields = _split(line)
    ok, sid = _node_id(fields[0], "S")
    if not ok:
        problems.append(("unrecognised line (expected 'S[ID] TAB state [TAB {a,b} | TAB [x]]')", _ERROR))
        return None, tuple(problems)
    if len(fields) < 2 or not fields[1]:
        problems.append(("state line without a state", _ERROR))
        return None, tuple(problems)
    name = fields[1]
    if len(fields) == 2 and name[-1:] in "}]" and ("{" in name or "[" in name):
        # ``S TAB under [pan]``: the argument written in the name's field, split it off
        cut = min(i for i in (name.find("{"), name.find("[")) if i >= 0)
        fields = [fields[0], name[:cut].strip(), name[cut:]]
        name = fields[1]
    if not name or any(c in name for c in "{}[]"):
        problems.append(("brackets in a state name (the argument goes in its own TAB field)", _ERROR))
        return None, tuple(problems)
    if len(fields) == 2:
        return State(name, None, (), sid), tuple(problems)
    if len(fields) > 3:
        problems.append(("state line has too many fields", _ERROR))
        return None, tuple(problems)
    arg = fields[2]
    if len(arg) >= 2 and arg[0] == "{" and arg[-1] == "}":
        inner = arg[1:-1]
        if any(c in inner for c in "{}[]"):
            problems.append(("malformed ingredient list", _ERROR))
            return None, tuple(problems)
        items = [a.strip() for a in inner.split(",")] if inner.strip() else []
        if len(items) > 1 and not items[-1]:
            items.pop()  # a trailing comma: ``{a,b,}``
        if any(not a for a in items):
            problems.append(("empty item in an ingredient list (ignored)", _WARNING))
            items = [a for a in items if a]
        return State(name, "{", tuple(items), sid), tuple(problems)
    if len(arg) >= 2 and arg[0] == "[" and arg[-1] == "]":
        inner = arg[1:-1].strip()
        if any(c in inner for c in "{}[]"):
            problems.append(("malformed related object", _ERROR))
            return None, tuple(problems)
        if not inner:
            problems.append(("empty related object '[]'", _WARNING))
            return State(name, "[", (), sid), tuple(problems)
        return State(name, "[", (inner,), sid), tuple(problems)
    problems.append(("state argument must be '{a,b,...}' or '[x]'", _ERROR))
    return None, tuple(problems)


def _parse_time(text: str) -> tuple[str, bool]:
    """Normalise a timestamp. Returns (value, ok); a value that is not ok is kept as written."""
    low = text.lower()
    if low in ("assumed", "assume"):
        return ASSUMED, True
    if _TIME.fullmatch(text):
        return text, True
    return text, False


def _parse_motion(line: str) -> tuple[Motion | None, list[_Problem], int]:
    problems: list[_Problem] = []
    fields = _split(line)
    ok, mid = _node_id(fields[0], "M")
    if not ok:
        return None, [(0, "unrecognised line (expected 'M[ID] TAB motion ...')", line, _ERROR)], 0
    level = 2 if mid is not None else 0
    if len(fields) < 2 or not fields[1] or not fields[1].rstrip("*").strip():
        return None, [(0, "motion line without a motion name", line, _ERROR)], level
    name = fields[1]
    rest = fields[2:]
    start = end = None
    if rest and rest[0].startswith("<"):
        one = rest.pop(0)
        if not one.endswith(">"):
            return None, [(0, "unclosed '<start,end>' field", line, _ERROR)], level
        parts = [p.strip() for p in one[1:-1].split(",")]
        if len(parts) == 1 and parts[0].lower() in ("assumed", "assume"):
            parts = [parts[0], parts[0]]
        if len(parts) != 2:
            return None, [(0, "expected '<start,end>' or '<Assumed>'", line, _ERROR)], level
        start, end = parts
    elif rest:
        if len(rest) < 2:
            return None, [(0, "motion line has a start time but no end time", line, _ERROR)], level
        start, end = rest[0], rest[1]
        rest = rest[2:]
    agent = None
    rate = None
    if rest:
        if len(rest) != 2:
            return None, [(0, "motion tail must be 'agent TAB rate'", line, _ERROR)], level
        agent_text, rate_text = rest
        agent = AGENTS.get(agent_text.lower())
        if agent is None:
            problems.append(
                (0, f"unknown agent {agent_text!r} (expected Robot or Human; kept)", line, _WARNING)
            )
            agent = agent_text
        try:
            rate = float(rate_text)
        except ValueError:
            rate = None
        if rate is None or not 0.0 <= rate <= 1.0:
            return (
                None,
                [(0, f"bad success rate {rate_text!r} (expected a number in [0, 1])", line, _ERROR)],
                level,
            )
    if start is not None and end is not None:
        level = max(level, 1)
        start, ok_s = _parse_time(start)
        end, ok_e = _parse_time(end)
        for value, good in ((start, ok_s), (end, ok_e)):
            if not good:
                problems.append(
                    (
                        0,
                        f"ambiguous timestamp {value!r} (expected m:ss, h:mm:ss or Assumed; kept as written)",
                        line,
                        _WARNING,
                    )
                )
    return Motion(name, id=mid, start=start, end=end, agent=agent, rate=rate), problems, level


class _Unit:
    """The unit being read on the line-by-line path: its blocks, motion, and whether it is dropped."""

    __slots__ = ("defective", "inputs", "line", "motion", "open", "outputs")

    def __init__(self) -> None:
        self.open = False
        self.defective = False
        self.line = 0
        self.inputs: list[FoonObject] = []
        self.motion: Motion | None = None
        self.outputs: list[FoonObject] = []


class _Parser:
    """One file's parse: caches, the units kept and the diagnostics.

    :meth:`unit_fast` reads a unit that has only ``O``/``S``/``M`` lines with C-level string
    splits; anything unusual (a comment, a blank line, a defect, a missing part) makes it hand the
    unit to :meth:`lines_slow`, the line-by-line reader that produces every diagnostic. Both use the
    same block and motion parsers and caches, so they build the same units.
    """

    def __init__(self, path: str) -> None:
        self.path = path
        self.units: list[FunctionalUnit] = []
        self.diags: list[Diagnostic] = []
        self.blocks: dict[str, tuple[FoonObject | None, list[_Problem], int]] = {}
        self.motions: dict[str, tuple[Motion | None, list[_Problem], int]] = {}
        self.states: dict[str, tuple[State | None, tuple[tuple[str, str], ...]]] = {}
        self.level = 0

    # -- cached pieces ------------------------------------------------------------------------
    def block(self, key: str) -> tuple[FoonObject | None, list[_Problem], int]:
        """``key`` is a block's text without its leading ``O``."""
        hit = self.blocks.get(key)
        if hit is None:
            hit = self.blocks[key] = _parse_object_block(tuple(("O" + key).split("\n")), self.states)
            if hit[2] > self.level:
                self.level = hit[2]
        return hit

    def motion(self, line: str) -> tuple[Motion | None, list[_Problem], int]:
        hit = self.motions.get(line)
        if hit is None:
            hit = self.motions[line] = _parse_motion(line)
            if hit[2] > self.level:
                self.level = hit[2]
        return hit

    def report(self, lineno: int, problems: list[_Problem]) -> bool:
        """Emit problems at ``lineno`` + offset; True if one is an error (the unit is dropped)."""
        bad = False
        for off, msg, txt, sev in problems:
            self.diags.append(Diagnostic(self.path, lineno + off, msg, txt, sev))
            bad = bad or sev == _ERROR
        return bad

    # -- whole text ---------------------------------------------------------------------------
    def text(self, text: str) -> None:
        if "\r" in text:
            text = text.replace("\r\n", "\n").replace("\r", "\n")
        parts = ("\n" + text).split("\n//")
        # every part after the first must start where its separator line ended
        if any(p and p[0] != "\n" for p in parts[1:]):
            self.lines_slow(text.split("\n"), 1)
            return
        base = 0  # newlines of "\n" + text before the current part
        fast = self.unit_fast
        for p in parts:
            if not fast(p, base):
                self.lines_slow(p.split("\n")[1:], base + 1)
            base += p.count("\n") + 1

    def unit_fast(self, p: str, base: int) -> bool:
        """Read part ``p`` (one unit, starting with a newline) if it is plain; False to read it slowly."""
        if len(p) < 2:
            return True  # nothing between two separators (or after the last)
        if p[1] != "O" or p.count("\nM") != 1:
            return False
        n = p.count("\n")
        if p.count("\nO") + p.count("\nS") + 1 != n:
            return False
        ins, _, rest = p.partition("\nM")
        mtail, _, outs = rest.partition("\n")
        if outs[:1] != "O":
            return False
        motion, problems, _ = self.motion("M" + mtail)
        if motion is None or problems:
            return False
        block = self.block
        inputs = []
        for b in ins[2:].split("\nO"):
            obj, problems, _ = block(b)
            if obj is None or problems:
                return False
            inputs.append(obj)
        outputs = []
        for b in outs[1:].split("\nO"):
            obj, problems, _ = block(b)
            if obj is None or problems:
                return False
            outputs.append(obj)
        self.units.append(
            FunctionalUnit(tuple(inputs), motion, tuple(outputs), SourceRef(self.path, base + 1))
        )
        return True

    def lines_slow(self, lines: list[str], first: int) -> None:
        """The reference reader: ``lines`` start at line number ``first``; reports every defect."""
        path = self.path
        diags = self.diags
        u = _Unit()
        block_start = -1  # index of the current block's O line, -1 if none open

        def close_block(end: int) -> None:
            nonlocal block_start
            if block_start < 0:
                return
            obj, problems, _ = self.block("\n".join(lines[block_start:end])[1:])
            if problems and self.report(first + block_start, problems):
                u.defective = True
            if obj is not None:
                (u.inputs if u.motion is None else u.outputs).append(obj)
            block_start = -1

        def finish_unit() -> None:
            nonlocal u
            if u.open and not u.defective:
                if u.motion is None:
                    diags.append(
                        Diagnostic(path, u.line, "unit has no motion ('M' line); dropped", "", _ERROR)
                    )
                elif not u.inputs:
                    diags.append(Diagnostic(path, u.line, "unit has no input objects; dropped", "", _ERROR))
                else:
                    if not u.outputs:
                        msg = "unit has no output objects (kept; it produces nothing)"
                        diags.append(Diagnostic(path, u.line, msg, "", _WARNING))
                    ref = SourceRef(path, u.line)
                    self.units.append(FunctionalUnit(tuple(u.inputs), u.motion, tuple(u.outputs), ref))
            u = _Unit()

        def open_unit(lineno: int) -> None:
            if not u.open:
                u.open = True
                u.line = lineno

        for i, line in enumerate(lines):
            lineno = first + i
            c = line[:1]
            if c not in _FAST:  # blank, leading spaces or an unknown line: look at the trimmed text
                s = line.strip()
                if not s:
                    continue
                if s != line:
                    lines[i] = line = s
                c = s[0]
            if c == "S":
                if block_start < 0:
                    open_unit(lineno)
                    u.defective = True
                    diags.append(Diagnostic(path, lineno, "state line outside an object block", line, _ERROR))
                continue
            if c == "O":
                close_block(i)
                open_unit(lineno)
                block_start = i
                continue
            if c == "M":
                close_block(i)
                open_unit(lineno)
                if u.motion is not None:
                    u.defective = True
                    diags.append(Diagnostic(path, lineno, "second motion line in one unit", line, _ERROR))
                    continue
                motion, problems, _ = self.motion(line)
                if problems and self.report(lineno, problems):
                    u.defective = True
                # a broken M line still ends the inputs: later blocks are outputs of the dropped unit
                u.motion = motion if motion is not None else _BROKEN
                if motion is None:
                    u.defective = True
                continue
            if c == "#":
                continue
            if c == "/" and line.strip() == "//":
                close_block(i)
                finish_unit()
                continue
            if block_start >= 0:
                continue  # inside a block: the block parser reports it with its line number
            open_unit(lineno)
            u.defective = True
            diags.append(Diagnostic(path, lineno, "unrecognised line", line, _ERROR))
        close_block(len(lines))
        finish_unit()


def parse_text(text: str, path: str = "<string>") -> ParseResult:
    """Parse FOON text. Never raises for bad content: every defect is a diagnostic."""
    p = _Parser(path)
    p.text(text)
    diags = sorted(p.diags, key=lambda d: d.line)
    return ParseResult(path, tuple(p.units), tuple(diags), _DIALECTS[p.level])


def parse_text_slow(text: str, path: str = "<string>") -> ParseResult:
    """The line-by-line reader alone (the reference the fast path is tested against)."""
    p = _Parser(path)
    p.lines_slow(text.replace("\r\n", "\n").replace("\r", "\n").split("\n"), 1)
    diags = sorted(p.diags, key=lambda d: d.line)
    return ParseResult(path, tuple(p.units), tuple(diags), _DIALECTS[p.level])


def read_text(path: str | Path) -> str:
    """Read a FOON or companion file as UTF-8 text; ``FoonError`` naming the file (and line) otherwise."""
    p = Path(path)
    name = str(path)
    if p.is_dir():
        raise FoonError("is a directory, not a file", name)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise FoonError("no such file", name) from None
    except OSError as e:
        raise FoonError(f"cannot read file ({e.strerror or e})", name) from None
    if not data.strip():
        raise FoonError("empty file", name)
    if b"\x00" in data:
        line = data[: data.index(b"\x00")].count(b"\n") + 1
        raise FoonError("binary data (NUL byte), not a text file", name, line)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise FoonError(f"invalid UTF-8 at byte {e.start}", name, line) from None
    if text.startswith("\ufeff"):
        text = text[1:]
    return text


def parse_file(path: str | Path) -> ParseResult:
    """Parse one FOON file. ``FoonError`` for a directory, a missing/unreadable or empty file, binary data."""
    text = read_text(path)
    res = parse_text(text, str(path))
    if not res.units and not res.diagnostics:
        raise FoonError("no functional units in file", str(path))
    return res
