"""Task trees: the ordered FUs that make a goal, their check, and their JSON form.

The check (``shared/docs/retrieval.md``) walks the tree from the kitchen: an FU may run when all
its inputs are present; its outputs then become present, and input objects whose label reappears
among the outputs are replaced by them. The first FU that cannot run is named, with its first
missing input.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Container, Hashable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TypeVar

from foon.errors import FoonError
from foon.examples import display_path
from foon.model import FoonObject, FunctionalUnit, Motion
from foon.writer import dumps_units

TREE_FORMAT = "foon-task-tree"
TREE_VERSION = 1


@dataclass(frozen=True)
class InputDigest:
    role: str  # foon | kitchen | motions | utensils | goals
    path: str
    sha256: str

    @classmethod
    def of(cls, role: str, path: str | Path) -> InputDigest:
        """Digest of ``path``. A bundled-example file is recorded as ``foon/examples/<name>``, so
        that trees and recordings of the example are the same bytes in every checkout."""

        return cls(role, display_path(path), hashlib.sha256(Path(path).read_bytes()).hexdigest())

    def to_dict(self) -> dict[str, str]:
        return {"role": self.role, "path": self.path, "sha256": self.sha256}


@dataclass(frozen=True)
class CheckResult:
    ok: bool
    failed_index: int | None = None  # index into the tree's units
    missing_input: FoonObject | None = None
    goal_made: bool = True
    message: str = "executable"

    def to_dict(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "failed_index": self.failed_index,
            "missing_input": self.missing_input.to_dict() if self.missing_input else None,
            "goal_made": self.goal_made,
            "message": self.message,
        }


def consumed_inputs(unit: FunctionalUnit) -> tuple[FoonObject, ...]:
    """The check's replacement rule: the inputs whose label reappears among the outputs."""
    out_labels = {o.label for o in unit.outputs}
    return tuple(o for o in unit.inputs if o.label in out_labels)


def apply_unit(present: set[FoonObject], unit: FunctionalUnit) -> None:
    """Run ``unit`` on ``present`` in place: inputs whose label reappears among outputs are replaced."""
    present.difference_update(consumed_inputs(unit))
    present.update(unit.outputs)


N = TypeVar("N", bound=Hashable)


@dataclass(frozen=True)
class Walk(Generic[N]):
    """The check's walk over a tree: the first FU that cannot run, and what the tree takes."""

    failed_index: int | None  # first FU with an input not present
    missing_input: N | None
    leaves: tuple[N, ...]  # inputs taken from the kitchen, in order of first use
    goal_present: bool  # after the last FU (False when an FU failed)


def walk(
    steps: Iterable[tuple[Iterable[N], Iterable[N], Iterable[N]]], kitchen: Container[N], goal: N | None
) -> Walk[N]:
    """The check, for any node type: ``steps`` are ``(inputs, consumed inputs, outputs)`` per FU.

    The kitchen is not copied: ``state`` records only what the tree touches (True present,
    False used up; absent means "as in the kitchen"), so checking a short tree against a large
    kitchen costs only the tree. After the first FU that cannot run the walk goes on (treating
    its missing inputs as borrowed) only to list every kitchen item the tree uses.
    """
    state: dict[N, bool] = {}
    leaves: list[N] = []
    failed: int | None = None
    missing: N | None = None
    for i, (ins, consumed, outs) in enumerate(steps):
        for o in ins:
            s = state.get(o)
            if s is None:
                if o in kitchen:
                    state[o] = True
                    leaves.append(o)
                elif failed is None:
                    failed, missing = i, o
            elif not s and failed is None:
                failed, missing = i, o
        for o in consumed:
            state[o] = False
        for o in outs:
            state[o] = True
    if goal is None or failed is not None:
        ok = failed is None
    else:
        g = state.get(goal)
        ok = g if g is not None else goal in kitchen
    return Walk(failed, missing, tuple(leaves), ok)


def check_result(units: Sequence[FunctionalUnit], w: Walk[Any], goal: FoonObject | None) -> CheckResult:
    """The :class:`CheckResult` of a walk over ``units`` (nodes mapped back to objects by the caller)."""
    if w.failed_index is not None:
        u = units[w.failed_index]
        o = w.missing_input
        return CheckResult(
            False,
            w.failed_index,
            o,
            False,
            f"FU {w.failed_index} ({u.motion.name}) cannot run: input {o.describe()} is not present",
        )
    if goal is not None and not w.goal_present:
        return CheckResult(False, None, goal, False, f"goal {goal.describe()} is not made by the tree")
    return CheckResult(True)


def walk_units(
    units: Sequence[FunctionalUnit], kitchen: Iterable[FoonObject], goal: FoonObject | None = None
) -> Walk[FoonObject]:
    base = kitchen if isinstance(kitchen, (set, frozenset)) else frozenset(kitchen)
    return walk(((u.inputs, consumed_inputs(u), u.outputs) for u in units), base, goal)


def check_units(
    units: Sequence[FunctionalUnit], kitchen: Iterable[FoonObject], goal: FoonObject | None = None
) -> CheckResult:
    """Walk ``units`` from ``kitchen`` (see the module docstring); a set kitchen is not copied."""
    return check_result(units, walk_units(units, kitchen, goal), goal)


@dataclass(frozen=True)
class TaskTree:
    goal: FoonObject
    units: tuple[FunctionalUnit, ...]  # execution order
    method: str
    semantics: str
    leaves: tuple[FoonObject, ...] = ()  # kitchen items the tree uses
    missing: tuple[FoonObject, ...] = ()  # objects it could not make
    objective: str | None = None  # optimal only: "rate" | "steps"
    check: CheckResult = field(default_factory=lambda: CheckResult(True))
    inputs: tuple[InputDigest, ...] = ()
    notes: tuple[str, ...] = ()
    score: float | None = None  # optimal only: product of rates, or FU applications for "steps"

    @property
    def executable(self) -> bool:
        return self.check.ok

    # -- JSON ---------------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        return {
            "format": TREE_FORMAT,
            "version": TREE_VERSION,
            "goal": self.goal.to_dict(),
            "method": self.method,
            "semantics": self.semantics,
            "objective": self.objective,
            "executable": self.executable,
            "check": self.check.to_dict(),
            "units": [unit_to_json(u) for u in self.units],
            "leaves": [o.to_dict() for o in self.leaves],
            "missing": [o.to_dict() for o in self.missing],
            "inputs": [d.to_dict() for d in self.inputs],
            "notes": list(self.notes),
            "score": self.score,
        }

    def to_foon_text(self, dialect: str = "course") -> str:
        """The tree's FUs, in execution order, as FOON text (:func:`foon.writer.dumps_units`)."""

        return dumps_units(self.units, dialect)

    def to_dot(self) -> str:
        """Graphviz: objects as ellipses (kitchen leaves green, goal bold, missing red), FUs as boxes."""
        leaves, missing = set(self.leaves), set(self.missing)
        ids: dict[FoonObject, str] = {}
        lines = [
            "digraph task_tree {",
            "  rankdir=LR;",
            f'  label="{_dot_escape(self.goal.describe())} [{self.method}, {self.semantics}]";',
            "  node [fontname=Helvetica, fontsize=10];",
        ]

        def node(o: FoonObject) -> str:
            if o not in ids:
                ids[o] = f"o{len(ids)}"
                style = ["shape=ellipse"]
                if o == self.goal:
                    style.append("penwidth=2.5")
                if o in leaves:
                    style.append('style=filled, fillcolor="#d9f2d9"')
                if o in missing:
                    style.append('style=filled, fillcolor="#f7d4d4"')
                lines.append(f'  {ids[o]} [label="{_dot_escape(o.describe())}", {", ".join(style)}];')
            return ids[o]

        for i, u in enumerate(self.units):
            bad = not self.check.ok and self.check.failed_index == i
            color = ', color="#c0392b", penwidth=2' if bad else ""
            lines.append(f'  u{i} [shape=box, label="{i}: {_dot_escape(u.motion.name)}"{color}];')
            for o in dict.fromkeys(u.inputs):
                lines.append(f"  {node(o)} -> u{i};")
            for o in dict.fromkeys(u.outputs):
                lines.append(f"  u{i} -> {node(o)};")
        if not self.units:
            node(self.goal)
        lines.append("}")
        return "\n".join(lines) + "\n"

    def dumps(self) -> str:
        return json.dumps(self.to_json(), indent=2, sort_keys=False) + "\n"

    @classmethod
    def from_json(cls, d: dict[str, Any], path: str = "<json>") -> TaskTree:
        if not isinstance(d, dict) or d.get("format") != TREE_FORMAT:
            raise FoonError(f'not a task tree (expected "format": "{TREE_FORMAT}")', path, 1)
        try:
            chk = d.get("check") or {}
            mi = chk.get("missing_input")
            return cls(
                goal=FoonObject.from_dict(d["goal"]),
                units=tuple(unit_from_json(u) for u in d["units"]),
                method=str(d["method"]),
                semantics=str(d["semantics"]),
                leaves=tuple(FoonObject.from_dict(o) for o in d.get("leaves", ())),
                missing=tuple(FoonObject.from_dict(o) for o in d.get("missing", ())),
                objective=d.get("objective"),
                check=CheckResult(
                    bool(chk.get("ok", True)),
                    chk.get("failed_index"),
                    FoonObject.from_dict(mi) if mi else None,
                    bool(chk.get("goal_made", True)),
                    str(chk.get("message", "executable")),
                ),
                inputs=tuple(InputDigest(**x) for x in d.get("inputs", ())),
                notes=tuple(d.get("notes", ())),
                score=d.get("score"),
            )
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise FoonError(f"malformed task tree: {e!r}", path, 1) from None


def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


def unit_to_json(u: FunctionalUnit) -> dict[str, Any]:
    m = u.motion
    return {
        "motion": m.name,
        "inputs": [_obj_json(o) for o in u.inputs],
        "outputs": [_obj_json(o) for o in u.outputs],
        **({"rate": m.rate} if m.rate is not None else {}),
        **({"source": f"{u.source.path}:{u.source.line}"} if u.source else {}),
    }


def _obj_json(o: FoonObject) -> dict[str, Any]:
    d = o.to_dict()
    if o.moving:
        d["moving"] = True
    return d


def unit_from_json(d: dict[str, Any]) -> FunctionalUnit:
    def obj(x: dict[str, Any]) -> FoonObject:
        return FoonObject.make(
            x["label"],
            x.get("states") or (),
            x.get("ingredients") or (),
            x.get("container"),
            moving=bool(x.get("moving", False)),
        )

    return FunctionalUnit(
        tuple(obj(x) for x in d["inputs"]),
        Motion(d["motion"], rate=d.get("rate")),
        tuple(obj(x) for x in d["outputs"]),
    )
