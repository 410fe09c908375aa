"""The universal FOON: many files merged into one network, with duplicate removal and indexes.

Merging hashes every unit once (O(n)): a unit is a duplicate when its motion and its input and
output multisets are equal to an earlier unit's (see ``FunctionalUnit`` identity). The first
occurrence is kept; unit order is the order of first appearance across the files.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field

from foon.errors import Diagnostic
from foon.model import FoonObject, FunctionalUnit


@dataclass(frozen=True)
class Foon:
    """A merged FOON. ``producers[o]`` lists the indexes (into ``units``) of the FUs making ``o``."""

    units: tuple[FunctionalUnit, ...]
    producers: dict[FoonObject, tuple[int, ...]] = field(repr=False)
    consumers: dict[FoonObject, tuple[int, ...]] = field(repr=False)
    duplicates_removed: int = 0
    units_read: int = 0
    diagnostics: tuple[Diagnostic, ...] = ()
    sources: tuple[str, ...] = ()

    @classmethod
    def from_units(
        cls,
        units: Iterable[FunctionalUnit],
        diagnostics: Iterable[Diagnostic] = (),
        sources: Iterable[str] = (),
    ) -> Foon:
        all_units = units if isinstance(units, (list, tuple)) else list(units)
        kept = list(dict.fromkeys(all_units))  # first occurrence wins, in order (one hash each)
        read = len(all_units)
        producers: dict[FoonObject, list[int]] = {}
        consumers: dict[FoonObject, list[int]] = {}
        pset = producers.setdefault
        cset = consumers.setdefault
        for i, u in enumerate(kept):
            for o in u.outputs:
                if o.states:  # a bare tool (no states) produces nothing
                    lst = pset(o, [])
                    if not lst or lst[-1] != i:  # an object listed twice is produced once
                        lst.append(i)
            for o in u.inputs:
                lst = cset(o, [])
                if not lst or lst[-1] != i:
                    lst.append(i)
        return cls(
            units=tuple(kept),
            producers={k: tuple(v) for k, v in producers.items()},
            consumers={k: tuple(v) for k, v in consumers.items()},
            duplicates_removed=read - len(kept),
            units_read=read,
            diagnostics=tuple(diagnostics),
            sources=tuple(sources),
        )

    # -- vocabularies -----------------------------------------------------------------------
    def objects(self) -> set[FoonObject]:
        out: set[FoonObject] = set()
        for u in self.units:
            out.update(u.inputs)
            out.update(u.outputs)
        return out

    def labels(self) -> Counter[str]:
        return Counter(o.label for o in self.objects())

    def motions(self) -> Counter[str]:
        return Counter(u.motion.base for u in self.units)

    def stats(self) -> dict[str, int]:
        objs = self.objects()
        return {
            "units": len(self.units),
            "units_read": self.units_read,
            "duplicates_removed": self.duplicates_removed,
            "objects": len(objs),
            "labels": len({o.label for o in objs}),
            "motions": len({u.motion.base for u in self.units}),
            "diagnostics": len(self.diagnostics),
        }
