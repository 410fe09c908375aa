"""The symbolic world state of a run: which FOON objects are present.

It starts from the kitchen. Before a unit runs, every input must be present (:meth:`World.missing`);
after a unit succeeds its outputs replace the inputs they transform, by the same rule as the task-tree
check (:func:`foon.tasktree.apply_unit`: an input whose label reappears among the outputs is replaced).
Insertion order is kept (kitchen order, new objects appended) so that the state is listed the same way
in every run.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from foon.model import FoonObject, FunctionalUnit
from foon.tasktree import apply_unit


@dataclass(frozen=True)
class ObjectChange:
    """One object changes: ``before`` None means it appears, ``after`` None means it is consumed."""

    label: str
    before: FoonObject | None
    after: FoonObject | None


class World:
    def __init__(self, kitchen: Iterable[FoonObject]) -> None:
        self._present: dict[FoonObject, None] = dict.fromkeys(kitchen)

    @property
    def objects(self) -> tuple[FoonObject, ...]:
        return tuple(self._present)

    def __contains__(self, obj: object) -> bool:
        return obj in self._present

    def missing(self, unit: FunctionalUnit) -> FoonObject | None:
        """The first input of ``unit`` that is not present, or None when it can run."""
        return next((o for o in unit.inputs if o not in self._present), None)

    def apply(self, unit: FunctionalUnit) -> tuple[ObjectChange, ...]:
        """Run ``unit`` symbolically; return the changes, paired by label in the unit's order."""
        before = set(self._present)
        after = set(before)
        apply_unit(after, unit)
        removed = [o for o in self._present if o not in after]
        added = [o for o in dict.fromkeys(unit.outputs) if o not in before]
        for o in removed:
            del self._present[o]
        for o in added:
            self._present[o] = None
        changes: list[ObjectChange] = []
        pending = list(removed)
        for new in added:
            old = next((o for o in pending if o.label == new.label), None)
            if old is not None:
                pending.remove(old)
            changes.append(ObjectChange(new.label, old, new))
        changes.extend(ObjectChange(o.label, o, None) for o in pending)
        return tuple(changes)
