"""The symbolic world state of a run: which FOON objects are present, and how many of each.

It starts from the kitchen, whose objects are stock (always present, never used up) unless the
kitchen gives them a count. Before a unit runs, every input must be present (:meth:`World.missing`);
a unit then consumes every input it does not give back identically and makes its outputs — the
rule of the task-tree check (:func:`foon.tasktree.walk`), so a plan that passes the check runs here
step for step, repeated steps included. Objects are listed in a stable order (kitchen order, then
made objects in order of first making) so that the state reads the same way in every run.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from foon.model import FoonObject, FunctionalUnit
from foon.tasktree import consumed_inputs, made_outputs


@dataclass(frozen=True)
class ObjectChange:
    """One object changes: ``before`` None means it appears, ``after`` None means it is consumed."""

    label: str
    before: FoonObject | None
    after: FoonObject | None


class World:
    def __init__(self, kitchen: Iterable[FoonObject], counts: Mapping[FoonObject, int] | None = None) -> None:
        kitchen = tuple(dict.fromkeys(kitchen))
        limited = counts or {}
        self._stock = frozenset(o for o in kitchen if o not in limited)
        # count of every non-stock object ever present (0: used up), in order of appearance
        self._count: dict[FoonObject, int] = {o: int(limited[o]) for o in kitchen if o in limited}
        self._order: dict[FoonObject, None] = dict.fromkeys(kitchen)

    @property
    def objects(self) -> tuple[FoonObject, ...]:
        """Every object present now, once each."""
        return tuple(o for o in self._order if o in self)

    def count(self, obj: FoonObject) -> int | None:
        """Instances of ``obj`` present (None: stock, unlimited)."""
        return None if obj in self._stock else self._count.get(obj, 0)

    def counts(self) -> dict[FoonObject, int]:
        """The counted objects present now (what a replan from here must not overspend)."""
        return {o: n for o, n in self._count.items() if n > 0}

    def __contains__(self, obj: object) -> bool:
        return obj in self._stock or self._count.get(obj, 0) > 0  # type: ignore[call-overload]

    def missing(self, unit: FunctionalUnit) -> FoonObject | None:
        """The first input of ``unit`` that is not present, or None when it can run."""
        return next((o for o in unit.inputs if o not in self), None)

    def apply(self, unit: FunctionalUnit) -> tuple[ObjectChange, ...]:
        """Run ``unit`` symbolically; return the changes of what is present (an object whose last
        instance is used up, an object that was absent and is now made), paired by label in the
        unit's order: the set of present objects the recorded transitions chain through."""
        removed: list[FoonObject] = []
        added: list[FoonObject] = []
        count = self._count
        for o in consumed_inputs(unit):
            if o not in self._stock:
                n = count.get(o, 0)
                count[o] = max(0, n - 1)
                if n == 1:
                    removed.append(o)
        for o in made_outputs(unit):
            if o not in self._stock:
                n = count.get(o, 0)
                count[o] = n + 1
                self._order.setdefault(o)
                if n == 0:
                    added.append(o)
        changes: list[ObjectChange] = []
        pending = list(removed)
        for new in added:
            old = next((o for o in pending if o.label == new.label), None)
            if old is not None:
                pending.remove(old)
            changes.append(ObjectChange(new.label, old, new))
        changes.extend(ObjectChange(o.label, o, None) for o in pending)
        return tuple(changes)
