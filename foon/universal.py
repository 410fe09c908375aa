"""The universal FOON: many files merged into one network, with duplicate removal and indexes.

Merging hashes every unit once (O(n)): a unit is a duplicate when its motion and its input and
output multisets are equal to an earlier unit's (see ``FunctionalUnit`` identity). The first
occurrence is kept; unit order is the order of first appearance across the files.

``producers`` is built with the merge; ``consumers`` and the vocabularies (``objects``, ``labels``,
``motions``) on first use, since retrieval does not need them (it builds its own integer index).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import cached_property
from operator import attrgetter

from foon.errors import Diagnostic
from foon.model import FoonObject, FunctionalUnit

_outputs = attrgetter("outputs")
_inputs = attrgetter("inputs")
_hash_of = attrgetter("_hash")


def _index(
    units: tuple[FunctionalUnit, ...],
    side: Callable[[FunctionalUnit], tuple[FoonObject, ...]],
    skip_bare: bool,
) -> dict[FoonObject, tuple[int, ...]]:
    """``object → indexes of the units listing it on ``side```` (each unit once, in unit order).

    One dict keyed by the objects (their hash is cached, so a lookup is cheap): a first producer
    is stored as a 1-tuple; an object with more producers collects them in a list on the side,
    made a tuple at the end (linear however many units list the same object).
    """
    out: dict[FoonObject, tuple[int, ...]] = {}
    more: dict[FoonObject, list[int]] = {}
    get = out.get
    for i, u in enumerate(units):
        for o in side(u):
            have = get(o)
            if have is None:
                if skip_bare and not o.states:  # a bare tool (no states) produces nothing
                    continue
                out[o] = (i,)
            elif have[-1] != i:  # an object listed twice is indexed once per unit
                lst = more.get(o)
                if lst is None:
                    more[o] = [have[0], i]
                elif lst[-1] != i:
                    lst.append(i)
    for o, lst in more.items():
        out[o] = tuple(lst)
    return out


@dataclass(frozen=True)
class Foon:
    """A merged FOON. ``producers[o]`` lists the indexes (into ``units``) of the FUs making ``o``."""

    units: tuple[FunctionalUnit, ...]
    producers: dict[FoonObject, tuple[int, ...]] = field(repr=False)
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
        # first occurrence wins, in order. Equal units have equal hashes, so when every cached hash
        # differs there is nothing to remove: a set of ints settles it without the Python-level
        # ``__hash__`` call per unit that ``dict.fromkeys`` makes (1M synthetic units: 0.42 s ->
        # 0.30 s)
        if len(set(map(_hash_of, all_units))) == len(all_units):
            kept = tuple(all_units)
        else:
            kept = tuple(dict.fromkeys(all_units))
        read = len(all_units)
        return cls(
            units=kept,
            producers=_index(kept, _outputs, skip_bare=True),
            duplicates_removed=read - len(kept),
            units_read=read,
            diagnostics=tuple(diagnostics),
            sources=tuple(sources),
        )

    @cached_property
    def consumers(self) -> dict[FoonObject, tuple[int, ...]]:
        """``consumers[o]``: the indexes of the FUs using ``o`` as an input (built on first use)."""
        return _index(self.units, _inputs, skip_bare=False)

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
