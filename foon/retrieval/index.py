"""Integer-indexed view of a :class:`~foon.universal.Foon`, built once and shared by every search.

Retrieval runs many times over one network (25 goals × 3 methods in a few milliseconds), so the
graph is turned into plain tuples of ints once per ``(foon, utensils)`` and cached:

* every object node gets an id (``obj_id``), in order of first appearance;
* ``inputs[u]`` are the distinct input ids of FU ``u`` (a repeated input object is one node);
* ``explored[u]`` are the inputs the classic search explores: all of them except a *utensil*
  whose ingredients are exactly one item X when another input of the same FU is X inside that
  utensil (``docs/retrieval.md``, classic step 4);
* ``needs[u]`` are all the distinct inputs with such utensils last: the check needs every input,
  so strict and optimal search for all of them, but the item inside first (making it usually
  brings the utensil's state along, and then the utensil needs no search of its own);
* ``outputs[u]`` are the distinct non-bare outputs (a bare tool produces nothing);
* ``consumed[u]`` the inputs not handed back identically (the check uses them up), ``adds[u]`` the
  outputs that are not such inputs (the check makes them), bare ones included;
* ``producers[o]`` the FUs making object ``o`` in FU order.

Per-motion-table data (rates) lives in :class:`RateTable`, cached per index and table.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from foon.gc_pause import paused_gc
from foon.model import FoonObject, FunctionalUnit
from foon.universal import Foon


@dataclass(frozen=True, eq=False)
class SearchIndex:
    foon: Foon
    utensils: frozenset[str]
    units: tuple[FunctionalUnit, ...]  # the FUs indexed (all, or a few goals' cones), in FU order
    fu_index: tuple[int, ...] | None  # index in ``foon.units`` of each (None: the same, all FUs)
    closed: frozenset[int] | None  # objects whose every producer is indexed (None: every object)
    objects: tuple[FoonObject, ...]
    obj_id: dict[FoonObject, int]
    inputs: tuple[tuple[int, ...], ...]
    explored: tuple[tuple[int, ...], ...]
    needs: tuple[tuple[int, ...], ...]
    outputs: tuple[tuple[int, ...], ...]
    adds: tuple[tuple[int, ...], ...]  # outputs not handed back, bare ones too: what running the FU makes
    consumed: tuple[tuple[int, ...], ...]  # inputs not handed back identically: what running it uses up
    producers: tuple[tuple[int, ...], ...]
    steps: tuple[tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...]], ...]  # (inputs, consumed, adds)
    motion: tuple[str, ...]  # motion_base per FU
    n_inputs: tuple[int, ...]  # len(unit.inputs) as written (h2 counts input objects)
    _unit_id: dict[FunctionalUnit, int] = field(default_factory=dict, repr=False)
    _rates: dict[tuple[tuple[str, float], ...] | None, RateTable] = field(default_factory=dict, repr=False)

    @property
    def unit_id(self) -> dict[FunctionalUnit, int]:
        """FU → index (built on first use: only ``exclude`` and displays need it)."""
        if not self._unit_id:
            self._unit_id.update((u, i) for i, u in enumerate(self.units))
        return self._unit_id

    def global_unit(self, u: int) -> int:
        """The index in ``foon.units`` of indexed FU ``u``."""
        return u if self.fu_index is None else self.fu_index[u]

    def covers(self, obj: FoonObject) -> bool:
        """Can a search for ``obj`` run on this index (all its producers, recursively, indexed)?"""
        if self.closed is None:
            return True
        i = self.obj_id.get(obj)
        return i is not None and i in self.closed

    @property
    def n_units(self) -> int:
        return len(self.inputs)

    def rates(self, motions: Mapping[str, float] | None) -> RateTable:
        key = None if motions is None else tuple(sorted(motions.items()))
        table = self._rates.get(key)
        if table is None:
            table = RateTable.build(self, motions)
            if len(self._rates) > 8:
                self._rates.clear()
            self._rates[key] = table
        return table


@dataclass(frozen=True, eq=False)
class RateTable:
    """Success rate per FU and the motions absent from the table (rate 0, warned about once)."""

    given: bool
    rate: tuple[float, ...]
    absent: frozenset[str]  # motion bases of the FOON missing from the table
    neg_log: tuple[tuple[int, float], ...]  # (zero-rate count, -log rate) per FU, for ``optimal``
    rankings: dict[str, Any] = field(default_factory=dict, repr=False)  # per method, kitchen-free

    @classmethod
    def build(cls, index: SearchIndex, motions: Mapping[str, float] | None) -> RateTable:
        table = motions or {}
        rate = tuple(float(table.get(m, 0.0)) for m in index.motion)
        absent = frozenset(m for m in index.motion if m not in table)
        neg_log = tuple((1, 0.0) if r <= 0.0 else (0, -math.log(r)) for r in rate)
        return cls(motions is not None, rate, absent, neg_log)


# Indexes per FOON (by id), for the FOONs used last: an index refers to its FOON and so keeps it
# alive; the bound keeps a long process that loads many FOONs from keeping them all.
_CACHE: dict[int, dict[Any, SearchIndex]] = {}
CACHED_FOONS = 4


def search_index(
    foon: Foon,
    utensils: frozenset[str] = frozenset(),
    goals: Iterable[FoonObject] | None = None,
    stock: frozenset[FoonObject] = frozenset(),
) -> SearchIndex:
    """The cached index of ``foon`` for this utensil list (built in O(size of the FOON)); with
    ``goals``, of their cones only (:func:`goal_cone`, stopping at ``stock``: kitchen objects that
    are never used up, so never made; O(size of the cones), so the first answer from a huge FOON
    does not wait for an index of all of it)."""
    per_foon = _CACHE.pop(id(foon), None)
    if per_foon is None or not any(i.foon is foon for i in per_foon.values()):
        per_foon = {}  # new, or an id reused by another FOON after the first was freed
    _CACHE[id(foon)] = per_foon  # the last used at the end
    while len(_CACHE) > CACHED_FOONS:
        del _CACHE[next(iter(_CACHE))]
    full = per_foon.get((utensils, None))
    if full is not None:
        return full
    subset = None if goals is None else goal_cone(foon, goals, stock)
    if subset is not None and len(subset) * 2 > len(foon.units):
        subset = None  # most of the FOON: index all of it, once
    key = (utensils, None) if subset is None else (utensils, subset, stock)
    idx = per_foon.get(key)
    if idx is None:
        # millions of small tuples and no garbage: the cyclic GC would only rescan them
        with paused_gc():
            idx = _build(foon, utensils, None if subset is None else (sorted(subset), stock))
        if len(per_foon) > 8:
            per_foon.clear()
        per_foon[key] = idx
    return idx


def goal_cone(
    foon: Foon, goals: Iterable[FoonObject], stock: frozenset[FoonObject] = frozenset()
) -> frozenset[int]:
    """Indexes (in ``foon.units``) of the FUs that can matter for ``goals``: their producers, their
    inputs' producers, and so on, except through ``stock`` (never used up, never to be made)."""
    producers, units = foon.producers, foon.units
    seen = set(goals)
    stack = list(seen)
    out: set[int] = set()
    while stack:
        o = stack.pop()
        if o in stock:
            continue
        for u in producers.get(o, ()):
            if u in out:
                continue
            out.add(u)
            for i in units[u].inputs:
                if i not in seen:
                    seen.add(i)
                    stack.append(i)
    return frozenset(out)


def _dedup(ids: list[int]) -> tuple[int, ...]:
    return tuple(ids) if len(set(ids)) == len(ids) else tuple(dict.fromkeys(ids))


def _build(
    foon: Foon, utensils: frozenset[str], part: tuple[list[int], frozenset[FoonObject]] | None = None
) -> SearchIndex:
    """One pass over the units; every object is hashed once per occurrence, the rest is ints.

    The index build of a large FOON (``benchmarks/bench_retrieval.py``, "prepare"): the pass is
    :func:`_unit_rows`, objects get their ids from :class:`_Interner`; what the pass asks of an
    object (whether it has states, whether it is a utensil holding one item) is looked up once per
    distinct object, in lists indexed by object id.
    """
    subset = None if part is None else part[0]
    units = foon.units if subset is None else tuple(foon.units[i] for i in subset)
    objs = _Interner(utensils)
    rows = _unit_rows(units, utensils, objs)
    objects = objs.objects
    n = len(objects)
    empty: tuple[int, ...] = ()
    producers = [empty] * n
    for o, us in rows.prod.items():
        producers[o] = tuple(us)
    closed = None
    if part is not None:  # the objects a search may start from: stock, or every producer indexed
        stop, fp, prod = part[1], foon.producers, rows.prod
        closed = frozenset(
            o for o, obj in enumerate(objects) if obj in stop or len(prod.get(o, ())) == len(fp.get(obj, ()))
        )
    return SearchIndex(
        foon=foon,
        utensils=utensils,
        units=units,
        fu_index=None if subset is None else tuple(subset),
        closed=closed,
        objects=tuple(objects),
        obj_id=objs.obj_id,
        inputs=tuple(rows.inputs),
        explored=tuple(rows.explored),
        needs=tuple(rows.needs),
        outputs=tuple(rows.outputs),
        adds=tuple(rows.adds),
        consumed=tuple(rows.consumed),
        producers=tuple(producers),
        steps=tuple(zip(rows.inputs, rows.consumed, rows.adds, strict=True)),
        motion=tuple(u.motion.base for u in units),
        n_inputs=tuple(len(u.inputs) for u in units),
    )


class _Interner:
    """Object ids in order of first appearance, and per id whether the object has states and whether
    it is a utensil with exactly one ingredient (the utensil rule's case).

    :attr:`ids_of` is a closure, not a method: it runs twice per unit of the index build, and reads
    its dicts and lists from cells rather than from ``self``.
    """

    __slots__ = ("has_states", "holds_one", "ids_of", "obj_id", "objects")

    def __init__(self, utensils: frozenset[str]) -> None:
        obj_id: dict[FoonObject, int] = {}
        objects: list[FoonObject] = []
        has_states: list[bool] = []
        holds_one: list[bool] = []
        get = obj_id.get
        # The parser shares one instance per distinct object, so most lookups go by identity (an
        # int) and only the first sighting of each instance pays for the object's own hash.
        by_identity: dict[int, int] = {}
        seen_instance = by_identity.get

        def ids_of(objs: tuple[FoonObject, ...]) -> list[int]:
            out = []
            for o in objs:
                i = seen_instance(id(o))
                if i is None:
                    i = get(o)
                    if i is None:
                        i = obj_id[o] = len(objects)
                        objects.append(o)
                        has_states.append(bool(o.states))
                        holds_one.append(o.label in utensils and len(o.ingredients) == 1)
                    by_identity[id(o)] = i
                out.append(i)
            return out

        self.obj_id, self.objects, self.has_states, self.holds_one = obj_id, objects, has_states, holds_one
        self.ids_of = ids_of


@dataclass
class _Rows:
    """The per-FU rows of the index (see the module docstring) and the producers of each object."""

    inputs: list[tuple[int, ...]] = field(default_factory=list)
    explored: list[tuple[int, ...]] = field(default_factory=list)
    needs: list[tuple[int, ...]] = field(default_factory=list)
    outputs: list[tuple[int, ...]] = field(default_factory=list)
    adds: list[tuple[int, ...]] = field(default_factory=list)
    consumed: list[tuple[int, ...]] = field(default_factory=list)
    prod: dict[int, list[int]] = field(default_factory=dict)


def _unit_rows(units: tuple[FunctionalUnit, ...], utensils: frozenset[str], objs: _Interner) -> _Rows:
    """The pass over the units of :func:`_build` (its hot loop: locals only, no call per unit but
    the two :attr:`_Interner.ids_of` and the tuple builds)."""
    rows = _Rows()
    inputs, explored, needs, outputs = rows.inputs, rows.explored, rows.needs, rows.outputs
    adds, consumed, prod = rows.adds, rows.consumed, rows.prod
    ids_of, has_states, holds_one = objs.ids_of, objs.has_states, objs.holds_one
    for ui, u in enumerate(units):
        ins_o, outs_o = u.inputs, u.outputs
        in_ids = ids_of(ins_o)
        out_ids = ids_of(outs_o)
        ins = _dedup(in_ids)
        inputs.append(ins)
        if utensils and any(holds_one[i] for i in in_ids):
            skip = {i for i, o in zip(in_ids, ins_o, strict=True) if _utensil_skipped(o, ins_o, utensils)}
            ex = tuple(i for i in ins if i not in skip)
            explored.append(ex)
            needs.append(ex + tuple(i for i in ins if i in skip))
        else:
            explored.append(ins)
            needs.append(ins)
        made = _dedup([i for i in out_ids if has_states[i]])  # a bare tool produces nothing
        outputs.append(made)
        outs = _dedup(out_ids)
        back = set(ins).intersection(outs)
        if back:
            adds.append(tuple(i for i in outs if i not in back))
            consumed.append(tuple(i for i in ins if i not in back))
        else:
            adds.append(outs)
            consumed.append(ins)
        for o in made:
            prod.setdefault(o, []).append(ui)
    return rows


def _utensil_skipped(node: FoonObject, inputs: tuple[FoonObject, ...], utensils: frozenset[str]) -> bool:
    """The utensil rule: ``bowl (contains {onion})`` is not explored when ``onion (in [bowl])`` is."""
    if node.label not in utensils or len(node.ingredients) != 1:
        return False
    x = node.ingredients[0]
    return any(o is not node and o.label == x and o.container == node.label for o in inputs)
