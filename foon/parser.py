"""Parse FOON text (course, seed and lab dialects) into functional units with diagnostics.

The format is fixed by ``shared/docs/foon-format.md``. A unit is the text between two ``//``
separator lines: object blocks (an ``O`` line and its ``S`` lines) as inputs, one ``M`` line,
object blocks as outputs.

Reading: the text is split at the separator lines, about a megabyte at a time (chunks cut at
separator lines, so that a large file is not held a second time as a list of unit texts). A unit
made only of plain ``O``/``S``/``M`` lines is read with C-level splits and cache lookups: an object
block is parsed once per distinct text (from the cached parses of its ``O`` line and of its ``S``
lines, names normalised through a per-file dict), an ``M`` line once per distinct line, so the
course universal FOON, where blocks repeat, needs one object construction per distinct block
(4,361 for 11,628 blocks). Any other unit (comments, blank lines, leading spaces, a defect) goes
to the line-by-line reader, the reference (:func:`parse_text_slow` runs it alone), which reports
every diagnostic with its line. Both share the parsers and caches of blocks and lines; the tests
check they give the same result. The caches live as long as the parse of one file.

Defects (see the spec) become :class:`~foon.errors.Diagnostic` records:

* ``severity="error"``: the unit is **dropped** (unrecognised line, ``S`` before any ``O``, no
  ``M`` or two ``M`` lines, no inputs, a bad flag, marker or rate, an empty label, a malformed
  argument);
* ``severity="warning"``: the unit is **kept** (no outputs, a timestamp that cannot be read
  unambiguously such as ``3:0s7`` — kept as written —, an unknown agent, an empty ``[]``
  argument or empty list items, a category marker on an input object).

Unambiguous variants are normalised silently: ``assumed``/``Assume`` → ``Assumed``, flag ``00`` →
``0``, spaces around list items, CRLF line ends, surrounding spaces of fields.
"""

from __future__ import annotations

import hashlib
import os
import re
import stat
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path

from foon.errors import Diagnostic, FoonError
from foon.examples import display_path
from foon.gc_pause import paused_gc
from foon.lines import (
    ERROR,
    NO_BODY,
    NO_PROBLEMS,
    WARNING,
    Body,
    Head,
    MotionHit,
    Problem,
    StateHit,
    parse_body,
    parse_head,
    parse_motion,
    parse_state,
)
from foon.model import (
    FoonObject,
    FunctionalUnit,
    Motion,
    SourceRef,
    State,
    build_object,
    build_unit,
    norm_text,
    source_ref,
    state_identity,
)

COURSE, SEED, LAB = "course", "seed", "lab"
_DIALECTS = (COURSE, SEED, LAB)

_FAST = frozenset("OSM#/")
_CHUNK = 1 << 20  # characters of text split into units at a time
# a line that starts with none of O, S, M, // (one search: 1.9 ms a 1 MB chunk, against 4.9 ms
# for the four counts it replaces, 0.45 s over a 1M-unit synthetic FOON)
_IRREGULAR_LINE = re.compile(r"\n(?![OSM]|//)").search


_BROKEN = Motion("?")
# A named tuple made by ``tuple.__new__`` directly: its generated ``__new__`` is a Python-level
# call, 4% of the parse of a large synthetic FOON (py-spy)
_new = tuple.__new__


# Told, after each chunk of a file's text is read: (file name, characters read, characters in all).
# A 1M-unit FOON takes seconds to read; the CLI shows a progress bar with it.
ReadProgress = Callable[[str, int, int], None]


@dataclass(frozen=True, slots=True)
class ParseResult:
    """What one file gave: the units kept (in file order), every diagnostic, and its dialect."""

    path: str
    units: tuple[FunctionalUnit, ...]
    diagnostics: tuple[Diagnostic, ...]
    dialect: str


class _Names(dict[str, str]):
    """Normalised names read in one file: a plain dict lookup for a repeat (cheaper than the
    process-wide LRU cache of :func:`~foon.model.norm` at scale), dropped with the parser."""

    def __missing__(self, text: str) -> str:
        n = self[text] = norm_text(text)
        return n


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


class Parser:
    """One file's parse: caches, the units kept and the diagnostics.

    :meth:`text` reads a unit that has only ``O``/``S``/``M`` lines with C-level string
    splits; anything unusual (a comment, a blank line, a defect, a missing part) makes it hand the
    unit to :meth:`lines_slow`, the line-by-line reader that produces every diagnostic. Both use the
    same block and motion parsers and caches, so they build the same units.
    """

    def __init__(self, path: str) -> None:
        self.path = path
        self.units: list[FunctionalUnit] = []
        self.diags: list[Diagnostic] = []
        self.bad: dict[str, tuple[FoonObject | None, list[Problem]]] = {}  # blocks with problems
        self.motions: dict[str, MotionHit] = {}
        self.good_states: dict[str, State] = {}  # S lines without problems
        self.norm = _Names().__getitem__
        self.bad_states: dict[str, StateHit] = {}  # other lines inside blocks (problems, comments)
        self.heads: dict[str, Head] = {}
        self.bodies: dict[str, Body] = {}
        self.good: dict[str, FoonObject] = {}  # blocks without problems (the fast path's cache)
        self.marked: set[str] = set()  # keys of good blocks with a category marker (not for inputs)
        self.good_motions: dict[str, Motion] = {}  # M lines without problems, by text after "M"
        self.level = 0

    # -- cached pieces ------------------------------------------------------------------------
    def good_block(self, key: str) -> FoonObject | None:
        """The object of block ``key`` (its text without the leading ``O``) if it has no problems.

        Built on first sight from the cached parses of its ``O`` line and of its ``S`` lines: a
        clean block is cached in ``self.good``, one with problems in ``self.bad`` (with its object,
        if it has one despite warnings, and its problems).
        """
        obj = self.good.get(key)
        if obj is not None:
            return obj
        head, nl, body = key.partition("\n")
        h = self.heads.get(head) or self.head(head)
        if not nl:
            b = NO_BODY
        elif "\n" in body:
            b = self.bodies.get(body) or self.body(body)
        else:  # one S line, the usual block: its clean parse is not cached a second time as a body
            st = self.good_states.get(body)
            if st is None:
                st, found, _ = self.new_state(body)
                if found:
                    st = None
            if st is not None:
                sts = (st,)
                label, moving, oid, marker, goal, found, _, _ = h
                if not found:  # built here, without a Body tuple (~0.8M fewer at 1M units)
                    obj = self.good[key] = build_object(
                        label, sts, moving, oid, marker, goal, state_identity(sts)
                    )
                    if marker is not None:
                        self.marked.add(key)
                    return obj
                b = _new(Body, (sts, state_identity(sts), NO_PROBLEMS, False))
            else:
                b = self.bodies.get(body) or self.body(body)
        if not h.problems and not b.problems:  # neither part has a problem
            obj = self.good[key] = build_object(
                h.label, b.states, h.moving, h.id, h.marker, h.goal, b.identity
            )
            if h.marker is not None:
                self.marked.add(key)
            return obj
        if key not in self.bad:
            label, moving, oid, marker, goal, found, _, fatal = h
            states, identity, body_problems, body_fatal = b
            problems: list[Problem] = [Problem(0, msg, "O" + head, sev) for msg, sev in found]
            problems.extend(body_problems)
            kept = (
                None
                if fatal or body_fatal
                else FoonObject(label, states, moving, oid, marker, goal, identity)
            )
            self.bad[key] = (kept, problems)
        return None

    def head(self, head: str) -> Head:
        """Parse and cache an ``O`` line (given without its ``O``)."""
        h = self.heads[head] = parse_head("O" + head, self.norm)
        if h.level > self.level:
            self.level = h.level
        return h

    def body(self, body: str) -> Body:
        """Parse and cache the ``S`` lines of a block."""
        lines = body.split("\n")
        good = self.good_states.get
        states = tuple(map(good, lines))
        if not all(states):  # a line seen for the first time, or one with a problem
            for line in lines:
                self.state(line)
            states = tuple(map(good, lines))
        if all(states):
            b = self.bodies[body] = _new(Body, (states, state_identity(states), NO_PROBLEMS, False))
        else:
            b = self.bodies[body] = parse_body(lines, self.state)
        return b

    def state(self, line: str) -> StateHit:
        """Parse and cache an ``S`` line (or any line inside a block)."""
        st = self.good_states.get(line)
        if st is not None:
            return _new(StateHit, (st, (), 0))  # (its level was noted when it was parsed)
        return self.new_state(line)

    def new_state(self, line: str) -> StateHit:
        """:meth:`state` of a line the caller did not find among the clean ones."""
        hit = self.bad_states.get(line)
        if hit is None:
            hit = parse_state(line, self.norm)
            if hit.level > self.level:
                self.level = hit.level
            if hit.state is not None and not hit.problems:
                self.good_states[line] = hit.state
            else:
                self.bad_states[line] = hit
        return hit

    def block(self, key: str) -> tuple[FoonObject | None, Sequence[Problem]]:
        """(object or None, problems) of block ``key``."""
        obj = self.good_block(key)
        if obj is not None:
            return obj, NO_PROBLEMS
        return self.bad[key]

    def good_motion(self, tail: str) -> Motion | None:
        """The motion of ``"M" + tail`` if it has no problems, else None."""
        m = self.good_motions.get(tail)
        if m is None:
            m, problems, _ = self.motion("M" + tail)
            if m is None or problems:
                return None
            self.good_motions[tail] = m
        return m

    def motion(self, line: str) -> MotionHit:
        hit = self.motions.get(line)
        if hit is None:
            hit = self.motions[line] = parse_motion(line)
            if hit.level > self.level:
                self.level = hit.level
        return hit

    def report(self, lineno: int, problems: Sequence[Problem]) -> bool:
        """Emit problems at ``lineno`` + offset; True if one is an error (the unit is dropped)."""
        bad = False
        for off, msg, txt, sev in problems:
            self.diags.append(Diagnostic(self.path, lineno + off, msg, txt, sev))
            bad = bad or sev == ERROR
        return bad

    # -- whole text ---------------------------------------------------------------------------
    def text(self, text: str, chunk: int = _CHUNK, progress: ReadProgress | None = None) -> None:
        """Read a whole text, ``chunk`` characters at a time (cut at ``//`` separator lines).

        Cutting at a separator line changes nothing for either reader (a unit never spans it), and
        it keeps only one chunk's parts alive at a time instead of a copy of the whole text split
        into a million strings. ``progress`` is told after each chunk.
        """
        if "\r" in text:
            text = text.replace("\r\n", "\n").replace("\r", "\n")
        end = len(text)
        while end and text[end - 1] == "\n":  # trailing blank lines are ignorable
            end -= 1
        start = 0
        base = 0  # lines before the chunk
        while True:
            cut = text.find("\n//\n", start + chunk, end) if end - start > chunk else -1
            stop = end if cut < 0 else cut
            # every line of a chunk starts with "\n": the first chunk is given one, and a later one
            # starts with the newline that ends its separator line
            piece = "\n" + text[:stop] if start == 0 else text[start:stop]
            self.chunk(piece, base)
            if progress is not None:
                progress(self.path, stop, end)
            if cut < 0:
                return
            base += piece.count("\n") + 1  # the chunk's lines and the separator line
            start = cut + 3

    def chunk(self, text: str, base: int) -> None:
        """Read ``text`` (each line preceded by ``"\n"``) whose first line is line ``base + 1``."""
        parts = text.split("\n//")
        # every part after the first must start where its separator line ended
        if any(p and p[0] != "\n" for p in parts[1:]):
            self.lines_slow(text.split("\n")[1:], base + 1)
            return
        # Fast path, per unit: C-level splits and dict lookups. A part qualifies when every line
        # starts with O, S or M, its first line is an O line, it has one M line followed by an O
        # line, and every block and the M line parsed without a problem. Otherwise (comments,
        # blank lines, defects, no outputs...) it goes to the line-by-line reader. When all
        # lines after the first separator start with O, S, M or are "//" (one regex search over
        # the text), the per-part line check is skipped for those parts.
        plain_tail = _IRREGULAR_LINE(text, len(parts[0])) is None
        good = self.good.get
        good_block = self.good_block
        marked = self.marked
        motions = self.good_motions.get
        good_motion = self.good_motion
        units = self.units
        path = self.path
        unit = build_unit
        ref = source_ref
        for i, p in enumerate(parts):
            n = p.count("\n")
            if (
                n
                and p[1:2] == "O"
                and ((i and plain_tail) or p.count("\nO") + p.count("\nS") + p.count("\nM") == n)
            ):
                ins, _, rest = p.partition("\nM")
                # the M line, then the output blocks, in one split (no M line: rest is empty); as
                # the M line has no newline, a second M line is an "\nM" anywhere in rest
                out_keys = rest.split("\nO")
                mtail = out_keys[0]
                if len(out_keys) > 1 and "\n" not in mtail and "\nM" not in rest:
                    del out_keys[0]
                    motion = motions(mtail) or good_motion(mtail)
                    ok = motion is not None
                    in_keys = ins.split("\nO")
                    del in_keys[0]  # the empty text before the first O line
                    inputs = tuple(map(good, in_keys))
                    if not all(inputs):  # first sight of a block (or a defect): parse and cache it
                        inputs = tuple(map(good_block, in_keys))
                        ok = ok and all(inputs)
                    if marked and not marked.isdisjoint(in_keys):
                        ok = False  # a category marker on an input: diagnosed line by line
                    outputs = tuple(map(good, out_keys))
                    if not all(outputs):
                        outputs = tuple(map(good_block, out_keys))
                        ok = ok and all(outputs)
                    if ok:
                        units.append(unit(inputs, motion, outputs, ref(path, base + 1)))
                        base += n + 1
                        continue
            if len(p) > 1:
                self.lines_slow(p.split("\n")[1:], base + 1)
            base += n + 1

    def lines_slow(self, lines: list[str], first: int) -> None:
        """The reference reader: ``lines`` start at line number ``first``; reports every defect."""
        _LineReader(self, lines, first).run()


class _LineReader:
    """One run of :meth:`Parser.lines_slow`: the lines, the unit being read and its open block.

    Each line goes to the handler of its first character (:data:`_LINE_KINDS`; a line of another
    kind is unrecognised unless it is inside a block, whose parser then reports it).
    """

    __slots__ = ("block_start", "diags", "first", "lines", "parser", "path", "u")

    def __init__(self, parser: Parser, lines: list[str], first: int) -> None:
        self.parser = parser
        self.path = parser.path
        self.diags = parser.diags
        self.lines = lines
        self.first = first
        self.u = _Unit()
        self.block_start = -1  # index of the current block's O line, -1 if none open

    def run(self) -> None:
        lines = self.lines
        kinds = _LINE_KINDS.get
        for i, line in enumerate(lines):
            c = line[:1]
            if c not in _FAST:  # blank, leading spaces or an unknown line: look at the trimmed text
                s = line.strip()
                if not s:
                    continue
                if s != line:
                    lines[i] = line = s
                c = s[0]
            kinds(c, _LineReader.other_line)(self, i, line)
        self.close_block(len(lines))
        self.finish_unit()

    # -- one handler per kind of line -------------------------------------------------------------
    def state_line(self, i: int, line: str) -> None:
        if self.block_start < 0:
            lineno = self.first + i
            self.open_unit(lineno)
            self.u.defective = True
            msg = "state line outside an object block"
            self.diags.append(Diagnostic(self.path, lineno, msg, line, ERROR))

    def object_line(self, i: int, line: str) -> None:
        self.close_block(i)
        self.open_unit(self.first + i)
        self.block_start = i

    def motion_line(self, i: int, line: str) -> None:
        lineno = self.first + i
        self.close_block(i)
        self.open_unit(lineno)
        u = self.u
        if u.motion is not None:
            u.defective = True
            self.diags.append(Diagnostic(self.path, lineno, "second motion line in one unit", line, ERROR))
            return
        motion, problems, _ = self.parser.motion(line)
        if problems and self.parser.report(lineno, problems):
            u.defective = True
        # a broken M line still ends the inputs: later blocks are outputs of the dropped unit
        u.motion = motion if motion is not None else _BROKEN
        if motion is None:
            u.defective = True

    def comment_line(self, i: int, line: str) -> None:
        pass

    def separator_line(self, i: int, line: str) -> None:
        if line.strip() != "//":
            self.other_line(i, line)
            return
        self.close_block(i)
        self.finish_unit()

    def other_line(self, i: int, line: str) -> None:
        if self.block_start >= 0:
            return  # inside a block: the block parser reports it with its line number
        lineno = self.first + i
        self.open_unit(lineno)
        self.u.defective = True
        self.diags.append(Diagnostic(self.path, lineno, "unrecognised line", line, ERROR))

    # -- blocks and units -------------------------------------------------------------------------
    def close_block(self, end: int) -> None:
        start = self.block_start
        if start < 0:
            return
        lines, u, lineno = self.lines, self.u, self.first + start
        obj, problems = self.parser.block("\n".join(lines[start:end])[1:])
        if problems and self.parser.report(lineno, problems):
            u.defective = True
        if obj is not None:
            if u.motion is None:
                if obj.marker is not None:
                    msg = "category marker on an input object (markers belong to outputs; kept)"
                    self.diags.append(Diagnostic(self.path, lineno, msg, lines[start], WARNING))
                u.inputs.append(obj)
            else:
                u.outputs.append(obj)
        self.block_start = -1

    def finish_unit(self) -> None:
        u, path, diags = self.u, self.path, self.diags
        if u.open and not u.defective:
            if u.motion is None:
                diags.append(Diagnostic(path, u.line, "unit has no motion ('M' line); dropped", "", ERROR))
            elif not u.inputs:
                diags.append(Diagnostic(path, u.line, "unit has no input objects; dropped", "", ERROR))
            else:
                if not u.outputs:
                    msg = "unit has no output objects (kept; it produces nothing)"
                    diags.append(Diagnostic(path, u.line, msg, "", WARNING))
                ref = SourceRef(path, u.line)
                self.parser.units.append(FunctionalUnit(tuple(u.inputs), u.motion, tuple(u.outputs), ref))
        self.u = _Unit()

    def open_unit(self, lineno: int) -> None:
        u = self.u
        if not u.open:
            u.open = True
            u.line = lineno


# the handler of a line by its first character (after trimming); any other line: _LineReader.other_line
_LINE_KINDS: dict[str, Callable[[_LineReader, int, str], None]] = {
    "S": _LineReader.state_line,
    "O": _LineReader.object_line,
    "M": _LineReader.motion_line,
    "#": _LineReader.comment_line,
    "/": _LineReader.separator_line,
}


def parse_text(text: str, path: str = "<string>", progress: ReadProgress | None = None) -> ParseResult:
    """Parse FOON text. Never raises for bad content: every defect is a diagnostic."""
    p = Parser(path)
    with paused_gc():
        p.text(text, progress=progress)
    diags = sorted(p.diags, key=lambda d: d.line)
    return ParseResult(path, tuple(p.units), tuple(diags), _DIALECTS[p.level])


def parse_text_slow(text: str, path: str = "<string>") -> ParseResult:
    """The line-by-line reader alone (the reference the fast path is tested against)."""
    p = Parser(path)
    p.lines_slow(text.replace("\r\n", "\n").replace("\r", "\n").split("\n"), 1)
    diags = sorted(p.diags, key=lambda d: d.line)
    return ParseResult(path, tuple(p.units), tuple(diags), _DIALECTS[p.level])


def decode_text(data: bytes, name: str) -> str:
    """Bytes of a text file → str; ``FoonError`` naming the file and line for empty or binary data."""
    if not data or data.isspace():
        raise FoonError("empty file", name)
    if b"\x00" in data:
        line = data[: data.index(b"\x00")].count(b"\n") + 1
        raise FoonError("binary data (NUL byte), not a text file", name, line)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise FoonError(f"invalid UTF-8 at byte {e.start}: not a text file", name, line) from None
    if text.startswith("\ufeff"):
        text = text[1:]
    return text


MAX_INPUT_BYTES = 512 << 20  # an input file larger than this is refused (the course FOON: ~1 MB)
_read_digests: ContextVar[dict[str, str] | None] = ContextVar("foon_read_digests", default=None)


@contextmanager
def digests_of_reads() -> Iterator[dict[str, str]]:
    """Within it, :func:`read_bytes` records the SHA-256 of the bytes it read, by ``os.fspath(path)``.

    The digests a problem records are then those of the bytes that were parsed, not of a second
    read (which could see a file changed or replaced in between, and doubled the reading of a
    large FOON)."""
    memo: dict[str, str] = {}
    token = _read_digests.set(memo)
    try:
        yield memo
    finally:
        _read_digests.reset(token)


def read_bytes(path: str | Path, limit: int = MAX_INPUT_BYTES) -> bytes:
    """A regular file's bytes; ``FoonError`` naming it for a directory, a FIFO or device (never
    read: they could block or never end), a missing/unreadable file, or one over ``limit`` bytes."""
    name = str(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise FoonError("no such file", name) from None
    except IsADirectoryError:
        raise FoonError("is a directory, not a file", name) from None
    except OSError as e:
        raise FoonError(f"cannot read file ({e.strerror or e})", name) from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise FoonError("is a directory, not a file", name)
        if not stat.S_ISREG(st.st_mode):
            raise FoonError("not a regular file", name)
        if st.st_size > limit:
            raise FoonError(f"file of {st.st_size} bytes is over the {limit >> 20} MiB limit", name)
        os.set_blocking(fd, True)
        with os.fdopen(fd, "rb") as f:
            fd = -1
            data = f.read(limit + 1)
    except OSError as e:
        raise FoonError(f"cannot read file ({e.strerror or e})", name) from None
    finally:
        if fd >= 0:
            os.close(fd)
    if len(data) > limit:
        raise FoonError(f"file is over the {limit >> 20} MiB limit", name)
    memo = _read_digests.get()
    if memo is not None:
        memo[os.fspath(path)] = hashlib.sha256(data).hexdigest()
    return data


def read_text(path: str | Path) -> str:
    """Read a FOON or companion file as UTF-8 text; ``FoonError`` naming the file (and line) otherwise."""
    return decode_text(read_bytes(path), str(path))


def parse_bytes(data: bytes, path: str = "<bytes>") -> ParseResult:
    """Parse the bytes of a FOON file (what :func:`parse_file` does after reading it)."""
    return _nonempty(parse_text(decode_text(data, path), path))


def _nonempty(res: ParseResult) -> ParseResult:
    if not res.units and not res.diagnostics:
        raise FoonError("no functional units in file", res.path)
    return res


def parse_file(path: str | Path, progress: ReadProgress | None = None) -> ParseResult:
    """Parse one FOON file. ``FoonError`` for a directory, a missing/unreadable or empty file, binary data.

    ``progress``: told after each chunk of the text (see :data:`ReadProgress`)."""

    name = display_path(path)
    # the file's bytes are freed once decoded (a large file is not held twice while parsing)
    return _nonempty(parse_text(decode_text(read_bytes(path), name), name, progress))
