"""Write functional units as FOON text in one of the three dialects of ``foon-format.md``.

* ``course``: labels, states and motions only (identity; no IDs, flags, times, markers, goal marks);
* ``seed``: adds the motion flag, category marker, goal mark ``!``, motion times and the
  weighted-FOON tail (agent, success rate);
* ``lab``: the seed form plus the lab's node IDs (``O278``, ``S41``, ``M54``).

:func:`foon.parser.parse_text` reads the result back to the same units: equal at identity
level in every dialect, and with the same IDs, flags, markers, goal marks, times, agents and
rates where the dialect writes them. Text that cannot be written unambiguously (a ``,`` inside
an ingredient, brackets in a state name, a TAB anywhere) raises :class:`~foon.errors.FoonError`
rather than writing a file that reads back differently.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from foon.errors import FoonError
from foon.fs import atomic_write_text
from foon.model import FoonObject, FunctionalUnit, Motion, State

DIALECTS = ("course", "seed", "lab")
_TEXT_BAD = set("\t\n\r")  # labels, motion names, times, agents: one TAB field each
_NAME_BAD = _TEXT_BAD | set("{}[]")  # state names: a bracket would start the argument
_ARG_BAD = _NAME_BAD | {","}  # items of an ingredient list


def _check(text: str, bad: set[str], what: str) -> str:
    if not text or bad.intersection(text):
        raise FoonError(f"cannot write {what} {text!r} in FOON text")
    return text


def _state_line(s: State, ids: bool) -> str:
    head = f"S{s.id}" if ids and s.id is not None else "S"
    name = _check(s.name, _NAME_BAD, "state")
    if s.bracket == "{":
        args = ",".join(_check(a, _ARG_BAD, "ingredient") for a in s.args)
        return f"{head}\t{name}\t{{{args}}}"
    if s.bracket == "[":
        arg = _check(s.args[0], _ARG_BAD - {","}, "related object") if s.args else ""
        return f"{head}\t{name}\t[{arg}]"
    return f"{head}\t{name}"


def _object_lines(o: FoonObject, dialect: str, out: list[str]) -> None:
    label = _check(o.label, _TEXT_BAD, "label")
    if label.startswith("!") or label.endswith("!"):
        raise FoonError(f"cannot write label {label!r}: a leading or trailing '!' is the goal mark")
    if dialect == "course":
        out.append(f"O\t{label}")
    else:
        head = f"O{o.id}" if dialect == "lab" and o.id is not None else "O"
        line = f"{head}\t{label}\t{1 if o.moving else 0}"
        if o.marker is not None:
            line += f"\t{o.marker}"
        if o.goal_mark:
            line += "\t!"
        out.append(line)
    ids = dialect == "lab"
    out.extend(_state_line(s, ids) for s in o.states)


def _motion_line(m: Motion, dialect: str) -> str:
    name = _check(m.name, _TEXT_BAD, "motion")
    if dialect == "course":
        return f"M\t{name}"
    head = f"M{m.id}" if dialect == "lab" and m.id is not None else "M"
    line = f"{head}\t{name}"
    tail = m.agent is not None or m.rate is not None
    if tail and (m.agent is None or m.rate is None):
        raise FoonError(f"motion {name!r}: the weighted-FOON tail needs both an agent and a rate")
    if m.start is not None or m.end is not None or tail:
        start = m.start if m.start is not None else "Assumed"
        end = m.end if m.end is not None else "Assumed"
        for t in (start, end):
            if t.startswith("<") or "," in t:
                raise FoonError(f"cannot write time {t!r} in FOON text")
        line += f"\t{_check(start, _TEXT_BAD, 'time')}\t{_check(end, _TEXT_BAD, 'time')}"
    if tail:
        line += f"\t{_check(str(m.agent), _TEXT_BAD, 'agent')}\t{m.rate!r}"
    return line


def dumps_units(units: Iterable[FunctionalUnit], dialect: str = "course") -> str:
    """FOON text for ``units`` in ``dialect`` (``course``, ``seed`` or ``lab``)."""
    if dialect not in DIALECTS:
        raise FoonError(f"unknown FOON dialect {dialect!r} (expected one of {', '.join(DIALECTS)})")
    out = ["//"]
    for u in units:
        for o in u.inputs:
            _object_lines(o, dialect, out)
        out.append(_motion_line(u.motion, dialect))
        for o in u.outputs:
            _object_lines(o, dialect, out)
        out.append("//")
    return "\n".join(out) + "\n"


def write_units(path: str | Path, units: Iterable[FunctionalUnit], dialect: str = "course") -> None:
    """Write ``units`` to ``path`` atomically (nothing is written if a unit cannot be written)."""

    atomic_write_text(path, dumps_units(units, dialect))
