"""Candidate policies: the only thing that differs between ``ids``, ``h1`` and ``h2``.

A policy ranks the producers of an object (best first; the sort is stable, so ties keep FU
order) and says whether the strict engine deepens iteratively. The engine in
:mod:`foon.retrieval.engine` never looks at the method name: classic semantics takes the first
producer of the ranking, strict semantics tries them in ranking order.

* ``ids``: FU order; strict search is iterative deepening (shallowest plan first).
* ``h1``: highest motion success rate first (a motion absent from the table has rate 0).
* ``h2``: fewest input objects first (inputs as written in the unit, a repeat counts).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from foon.retrieval.index import RateTable, SearchIndex

SortKey = Callable[[int], float]


@dataclass(frozen=True)
class Policy:
    name: str
    deepening: bool  # strict: iterative deepening on the depth bound, else one unbounded greedy pass
    uses_rates: bool
    key: Callable[[SearchIndex, RateTable], SortKey | None]

    def rank(self, index: SearchIndex, rates: RateTable) -> Ranking:
        return Ranking(index, self.key(index, rates))


class Ranking:
    """Producers of each object in policy order, computed lazily and kept for the planner's life."""

    __slots__ = ("_first", "_index", "_key", "_ordered")

    def __init__(self, index: SearchIndex, key: SortKey | None) -> None:
        self._index = index
        self._key = key
        self._ordered: dict[int, tuple[int, ...]] = {}
        self._first: list[int] | None = None

    def ordered(self, obj: int) -> tuple[int, ...]:
        r = self._ordered.get(obj)
        if r is None:
            prods = self._index.producers[obj]
            r = prods if self._key is None or len(prods) < 2 else tuple(sorted(prods, key=self._key))
            self._ordered[obj] = r
        return r

    def firsts(self) -> list[int]:
        """The best producer of every object (-1: none), for the classic search's inner loop.

        ``min`` returns the first of equal keys, so ties keep FU order.
        """
        if self._first is None:
            key = self._key
            self._first = [
                (-1 if not prods else prods[0] if key is None or len(prods) < 2 else min(prods, key=key))
                for prods in self._index.producers
            ]
        return self._first


def _fu_order(index: SearchIndex, rates: RateTable) -> SortKey | None:
    return None


def _by_rate(index: SearchIndex, rates: RateTable) -> SortKey | None:
    r = rates.rate
    return lambda u: -r[u]


def _by_inputs(index: SearchIndex, rates: RateTable) -> SortKey | None:
    n = index.n_inputs
    return lambda u: n[u]


POLICIES: dict[str, Policy] = {
    "ids": Policy("ids", deepening=True, uses_rates=False, key=_fu_order),
    "h1": Policy("h1", deepening=False, uses_rates=True, key=_by_rate),
    "h2": Policy("h2", deepening=False, uses_rates=False, key=_by_inputs),
}
