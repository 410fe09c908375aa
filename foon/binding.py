"""Object instances: which physical object every input and output of every step of a plan stands for.

A plan names objects by identity (label, states, ingredients, container), but a kitchen holds several
bowls and onions: the bowl the salt was poured into is not the empty bowl a later step takes, and an
onion chopped twice by a repeated sub-plan is two onions. The binding follows the plan's object flow
exactly as the check counts it (``shared/docs/retrieval.md``: kitchen stock, consumed inputs, repeated
steps), walking the steps in order:

* An **input** is bound to an instance present with its identity, the one that got it last (the output
  of the nearest earlier step that made it, or a tool a step handed back); when none is present, to a
  fresh instance of the kitchen item (stock: a stock item used twice is two instances), except a filled
  vessel most of whose contents, inputs of the same step, lie in one present instance of its label: it
  is that instance (``bowl (contains {peanut butter}) in [mixer]`` where no step put the bowl in a mixer is
  the bowl the peanut butter was scooped into), an input that is a present instance but for a
  misspelt label (:func:`misspelling`), and one that is a present instance but for its holder as
  written, held now by an instance of that holder or by a vessel of the step that contains it (the
  flour a mix writes ``in [bowl]``, poured into the measuring cup it mixes). An input that is none of
  these (a plan the check rejects) gets a fresh instance too, so that every step has a binding.
* An **output** handed back identically (a knife) is its input's instance. Any other output continues a
  consumed input of the same label (the onion that is chopped, the bowl that gains the salt; an input
  bound to an instance of the output's label counts as of that label): of several
  (two bowls in one step), the one whose gained ingredients the step's other inputs explain, then the
  one sharing most ingredients, the same container, most states (ties: the first listed). An output
  that continues no input continues an instance of its label that one of the step's instances holds
  (the water in the pot that boils, which the step does not list as an input), else it is a new
  instance, made by the step. A consumed input no output continues
  ends there, except a vessel that still holds what the step took it as containing (the plate the
  shrimp was oiled on, which the step does not list again: it is the plate the next step takes) and a
  tool: a utensil taken from the kitchen empty and left as it was (a spatula the step does not list
  again) stays, and is the same spatula next time.
* A **holder** ``in [X]`` is resolved to an instance of ``X``: for an input, the holder it was last
  put in, else (a kitchen item taken the first time, ``X`` a label the plan never introduces: no
  step's, present or kitchen ``X``) the step's one other input that contains it (``salt (in
  [shaker])`` ground from the ``grinder (contains {salt})``; a vessel: a simulator passes which
  labels are), else one of the step's own instances of
  ``X`` that contains it, one present that contains it,
  a kitchen ``X`` that contains it, the step's own ``X``, one present, a kitchen ``X``, a new bare ``X``;
  for an output, the step's output ``X`` that contains it, its output ``X``, its input ``X``, the step's
  output whose head word is ``X`` that contains it (``meat mix (in [pan])`` made in the ``cooking pan``
  that now contains it), the holder it was in, then as for an input. What an object lies on,
  ``on [X]``, names the step's instance of ``X`` when the step takes or makes one.
* A **single** label (a simulator passes its appliances and fixtures: a kitchen has one stove) has one
  instance, whatever its states: every input, output and holder of that label is it; it starts as the
  kitchen object the plan first takes it as (the stove that is on), before any step changes it.
* **Names**: the first instance of a label is the label itself, the n-th is ``label #n`` (n ≥ 2),
  numbered in the order instances first appear.

The result is a pure function of the steps and the kitchen (the same plan always binds the same way).
:attr:`StepBinding.unit` is the step with every label, holder and ingredient that names one of its
instances written as that instance's name: what a simulator runs, one body per instance.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from foon.model import IN, FoonObject, FunctionalUnit, State
from foon.tasktree import given_back

KITCHEN = -1  # Instance.origin of a kitchen item
COVERED = "covered"  # the state of a vessel a lid is put on
ON = "on"  # what an object lies on: ``on [plate]``


@dataclass(frozen=True)
class Instance:
    """One physical object: ``name`` (``bowl``, ``bowl #2``), its label and ordinal, the step that makes
    it (:data:`KITCHEN` for a kitchen item) and the object it is when it first appears."""

    name: str
    label: str
    ordinal: int
    origin: int
    start: FoonObject

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "label": self.label, "origin": self.origin, "start": self.start.to_dict()}


@dataclass(frozen=True)
class StepBinding:
    """The instances of one step: per entry of ``unit.inputs`` / ``unit.outputs`` (in their order),
    and the step as it runs on them (:attr:`unit`: labels, holders and ingredients renamed)."""

    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    unit: FunctionalUnit

    def to_dict(self) -> dict[str, Any]:
        return {"inputs": list(self.inputs), "outputs": list(self.outputs)}


@dataclass(frozen=True)
class Binding:
    """A plan's binding: its instances (in order of first appearance) and one :class:`StepBinding`
    per step. ``kitchen``: every kitchen instance as the object it starts as, renamed (the scene's
    kitchen)."""

    instances: tuple[Instance, ...]
    steps: tuple[StepBinding, ...]
    kitchen: tuple[FoonObject, ...]

    def label_of(self) -> dict[str, str]:
        """Instance name → its label."""
        return {i.name: i.label for i in self.instances}

    def to_json(self) -> dict[str, Any]:
        return {
            "instances": [i.to_dict() for i in self.instances],
            "steps": [s.to_dict() for s in self.steps],
        }


class Binder:
    """Binds steps one at a time (:meth:`step`); :meth:`copy` keeps a state to go back to (a step that
    failed in a run changed nothing)."""

    def __init__(
        self,
        kitchen: Iterable[FoonObject],
        utensils: Iterable[str] = (),
        single: Iterable[str] = (),
        vessels: Iterable[str] = (),
    ) -> None:
        self._kitchen = tuple(dict.fromkeys(kitchen))
        self._utensils = frozenset(utensils)
        self._single = frozenset(single)
        self._vessels = frozenset(vessels)  # labels that can hold matter (a simulator's containers)
        self._one: dict[str, int] = {}  # single label -> its one instance
        self._first_in: dict[int, FoonObject] = {}  # a single instance as the plan first takes it
        self._changed: set[int] = set()  # single instances a step has changed
        self._adopted: list[int] = []
        self._kset = frozenset(self._kitchen)
        self._insts: list[Instance] = []
        self._pool: dict[FoonObject, list[int]] = {}  # present instances per identity, oldest first
        self._now: dict[int, FoonObject] = {}  # the object every present instance is now
        self._at: dict[int, int] = {}  # the instance holding an instance, when known
        self._start_at: dict[int, int] = {}  # a kitchen instance's holder when it first appears
        self._ordinal: dict[str, int] = {}
        self._steps: list[StepBinding] = []

    def copy(self) -> Binder:
        b = Binder.__new__(Binder)
        b._kitchen, b._kset, b._utensils = self._kitchen, self._kset, self._utensils
        b._vessels = self._vessels
        b._single, b._one = self._single, dict(self._one)
        b._first_in, b._changed, b._adopted = dict(self._first_in), set(self._changed), []
        b._insts = list(self._insts)
        b._pool = {o: list(v) for o, v in self._pool.items()}
        b._now, b._at, b._start_at = dict(self._now), dict(self._at), dict(self._start_at)
        b._ordinal, b._steps = dict(self._ordinal), list(self._steps)
        return b

    # -- instances -------------------------------------------------------------------------------
    def _new(self, obj: FoonObject, origin: int, pooled: bool = True) -> int:
        """A new instance that starts as ``obj``; ``pooled``: it is ``obj`` (a later input of that
        identity may take it), else only a body of its label (a holder the kitchen names otherwise)."""
        n = self._ordinal.get(obj.label, 0) + 1
        self._ordinal[obj.label] = n
        name = obj.label if n == 1 else f"{obj.label} #{n}"
        self._insts.append(Instance(name, obj.label, n, origin, obj))
        i = len(self._insts) - 1
        if pooled:
            self._pool.setdefault(obj, []).append(i)
            self._now[i] = obj
        else:
            self._now[i] = FoonObject(obj.label)
        return i

    def _only(self, obj: FoonObject) -> int:
        """The one instance of a single label (created as ``obj``, or the kitchen's, on first use)."""
        i = self._one.get(obj.label)
        if i is None:
            i = self._new(obj, KITCHEN, pooled=False)
            self._now[i] = obj
            self._one[obj.label] = i
        return i

    def _inside(self, label: str, step: set[int]) -> int | None:
        """A present instance of ``label`` that is not in the step but held by one of its instances."""
        for i in self._now:
            if i not in step and self._insts[i].label == label and self._at.get(i) in step:
                return i
        return None

    def _present(self, label: str, holding: str | None, avoid: str | None = None) -> int | None:
        """The latest present instance of ``label`` (that contains ``holding``, when given; that holds
        no instance of ``avoid`` now or from the start, when given)."""
        taken = set() if avoid is None else self._holders_of(avoid)
        for i in reversed(self._now):
            o = self._now[i]
            if o.label == label and _holds(o, holding) and i not in taken:
                return i
        return None

    def _misspelt(self, obj: FoonObject, taken: set[int]) -> int | None:
        """The latest present instance that is ``obj`` but for a misspelt label (:func:`misspelling`:
        every state, ingredient and container the same): cocktail's ``highball glas (contains {…})``
        is the ``highball glass`` the previous step filled, not a second glass from the kitchen."""
        for i in reversed(self._now):
            o = self._now[i]
            if i not in taken and o.key[1:] == obj.key[1:] and misspelling(o.label, obj.label):
                return i
        return None

    def _held_in(self, obj: FoonObject, taken: set[int], listing: Collection[int] = ()) -> int | None:
        """The latest present instance that is ``obj`` but for how its holder was written, held now by
        an instance of ``obj``'s container (the uncover's ``pot lid (in [pot])`` is the lid the cover
        put on the pot, which that step wrote ``in [pan]``), or by one of ``listing``, the step's
        vessels that it takes as containing ``obj`` (official 0034's mix of the measuring cup that
        ``contains {chicken broth,flour}`` writes the flour ``in [bowl]``, where it was before it was
        poured into the cup)."""
        if not obj.container:
            return None
        for i in reversed(self._now):
            o, h = self._now[i], self._at.get(i)
            if i in taken or h is None or o.key[:3] != obj.key[:3] or h not in self._now:
                continue
            if self._insts[h].label == obj.container or h in listing:
                return i
        return None

    def _lister(self, obj: FoonObject, local: Sequence[tuple[int, FoonObject]]) -> int | None:
        """For a kitchen item taken for the first time ``in [X]``, where ``X`` is nowhere (the step
        takes none, none is present, the kitchen has none): the step's one other input, a vessel
        (``vessels``), that lists it among its contents, which holds it (official 0047's ``grinder
        (contains {salt})`` with ``salt (in [shaker])``: the salt and the black pepper of the next
        grind both started in one new shaker, and the first grind poured both). A ``cooking spray
        (contains {vegetable oil})``, a tool, holds no matter: the oil stays in a spray bottle."""
        x = obj.container or ""
        if any(o.label == x for _, o in local) or self._present(x, None) is not None:
            return None
        if any(k.label == x for k in self._kitchen):
            return None
        listing = [
            i
            for i, o in local
            if o is not obj and obj.label in o.ingredients and self._insts[i].label in self._vessels
        ]
        return listing[0] if len(listing) == 1 else None

    def _listing(
        self, obj: FoonObject, ins: Sequence[FoonObject], bound: Mapping[FoonObject, int]
    ) -> set[int]:
        """The instances of the step's inputs that list ``obj`` among their contents (bound already,
        else the present one of their identity)."""
        out = set()
        for v in ins:
            if v is obj or obj.label not in v.ingredients:
                continue
            i = bound.get(v)
            if i is None and self._pool.get(v):
                i = self._pool[v][-1]
            if i is not None:
                out.add(i)
        return out

    def _covered(self, unit: FunctionalUnit, made: Mapping[FoonObject, int], p: FoonObject) -> int | None:
        """For an output held in a label that is nowhere (not in the step, not present, not in the
        kitchen): the step's output that becomes ``covered`` (a lid ``in [pan]`` when the step covers
        the pot: there is no pan), else None."""
        x = p.container or ""
        if any(o.label == x for o in (*unit.inputs, *unit.outputs)) or self._present(x, None) is not None:
            return None
        if any(k.label == x for k in self._kitchen):
            return None
        ins = {o.label: o for o in unit.inputs}
        for q in unit.outputs:
            if q is not p and COVERED in q.plain_states and COVERED not in ins.get(q.label, q).plain_states:
                return made[q]
        return None

    def _holders_of(self, label: str) -> set[int]:
        """Instances that hold an instance of ``label`` now, or held one when it first appeared."""
        out = {h for j, h in self._start_at.items() if self._insts[j].label == label}
        return out | {h for j, h in self._at.items() if j in self._now and self._insts[j].label == label}

    def _from_kitchen(self, label: str, holding: str | None) -> int | None:
        k = next(
            (k for k in self._kitchen if k.label == label and _holds(k, holding)),
            None,
        )
        # a kitchen ``X`` that does not hold it is a vessel of that kind, no longer that object
        return None if k is None else self._new(k, KITCHEN, pooled=holding is not None)

    def _holding(self, obj: FoonObject, ins: Sequence[FoonObject], taken: set[int]) -> int | None:
        """The present instance of ``obj.label`` that holds most of the step's inputs ``obj`` contains
        (the bowl the peanut butter is in, which the step names ``in [mixer]`` where no step put it),
        when it holds more than half of those that are present; else None. (Breakfast muffin FU 22
        mixes the muffin pan that FU 21 sprinkled bacon, potato and cheddar into; the plan's egg lies
        in the first muffin pan.)"""
        count: dict[int | None, int] = {}
        for c in ins:
            if c.container != obj.label or c.label not in obj.ingredients or not self._pool.get(c):
                continue
            h = self._at.get(self._pool[c][-1])
            count[h] = count.get(h, 0) + 1
        if not count:
            return None
        h = max(count, key=count.__getitem__)  # a strict majority is unique
        if 2 * count[h] <= sum(count.values()):
            return None
        if h is None or h in taken or h not in self._now or self._insts[h].label != obj.label:
            return None
        return h

    def _holder(
        self, obj: FoonObject, first: Sequence[tuple[int, FoonObject]], elsewhere: bool, fresh: bool = False
    ) -> int:
        """The instance of ``obj.container`` holding ``obj``: one of ``first`` (the step's instances and
        their objects) that contains it, else (``elsewhere``) one present or in the kitchen that does,
        then the same without "contains it", then a new bare one. ``fresh`` (a stock instance taken
        for the first time): a present holder that holds, or held from the start, another instance of
        its label is not it (the second olive oil of the kitchen comes in its own spray bottle: in the
        first one, the first spray emptied both)."""
        x, lab = obj.container or "", obj.label
        if x in self._single:
            k = next((i for i, o in first if o.label == x), None)
            return (
                k
                if k is not None
                else self._only(next((k for k in self._kitchen if k.label == x), FoonObject(x)))
            )
        for holding in (lab, None):
            i = next((i for i, o in first if o.label == x and _holds(o, holding)), None)
            if i is None and elsewhere:
                i = self._present(x, holding, lab if fresh else None)
                if i is None:
                    i = self._from_kitchen(x, holding)
            if i is not None:
                return i
        return self._new(FoonObject(x), KITCHEN, pooled=False)

    # -- a step ----------------------------------------------------------------------------------
    def step(self, unit: FunctionalUnit) -> StepBinding:
        """Bind ``unit`` (the next step) and advance: its consumed inputs are gone, its outputs present."""
        index = len(self._steps)
        self._adopted: list[int] = []  # instances an output continues without being an input
        ins = tuple(dict.fromkeys(unit.inputs))
        back = given_back(unit)
        bound: dict[FoonObject, int] = {}
        for o in ins:
            pool = self._pool.get(o)
            if o.label in self._single:
                bound[o] = self._only(o)
                if o in self._kset and bound[o] not in self._changed:
                    self._first_in.setdefault(bound[o], o)  # it starts as the plan first takes it
            elif pool:
                bound[o] = pool[-1]
            else:
                taken = set(bound.values())
                h = self._holding(o, ins, taken)
                if h is None:
                    h = self._misspelt(o, taken)
                if h is None:
                    h = self._held_in(o, taken, self._listing(o, ins, bound))
                bound[o] = h if h is not None else self._new(o, KITCHEN)
        local = [(bound[o], o) for o in ins]
        held: dict[FoonObject, int] = {}  # the holder of every input and output with ``in [X]``
        for o in ins:
            if not o.container or o.container == o.label:
                continue
            i = bound[o]
            h = self._at.get(i)
            if h is None or self._insts[h].label != o.container:
                fresh = self._insts[i].origin == KITCHEN and i not in self._start_at and h is None
                lister = self._lister(o, local) if fresh else None
                h = lister if lister is not None else self._holder(o, local, True, fresh)
                self._start_at.setdefault(i, h)
            held[o] = h
        made = self._continue(unit, ins, bound, back, index)
        out_local = [(made[p], p) for p in dict.fromkeys(unit.outputs)]
        for p in dict.fromkeys(unit.outputs):
            if not p.container or p.container == p.label or p in back:
                continue  # handed back: where its input was
            h = next((i for i, q in out_local if q.label == p.container and p.label in q.ingredients), None)
            if h is None:
                h = next((i for i, q in out_local + local if q.label == p.container), None)
            if h is None:  # ``in [pan]`` made in the step's ``cooking pan`` that contains it
                h = next(
                    (i for i, q in out_local if _head(q.label) == p.container and p.label in q.ingredients),
                    None,
                )
            if h is None:
                prev = self._at.get(made[p])
                h = prev if prev is not None and self._insts[prev].label == p.container else None
            if h is None:
                h = self._covered(unit, made, p)
            held[p] = h if h is not None else self._holder(p, (), True)
        sb = self._record(unit, bound, made, held)
        self._advance(ins, back, bound, made, held, unit)
        self._steps.append(sb)
        return sb

    def _continue(
        self,
        unit: FunctionalUnit,
        ins: Sequence[FoonObject],
        bound: Mapping[FoonObject, int],
        back: frozenset[FoonObject],
        index: int,
    ) -> dict[FoonObject, int]:
        """The instance of every output: its input's when handed back, a consumed input's of its label
        that it continues, one of its label held by the step's instances (the water in the pot that
        boils), else a new one."""
        free = [o for o in ins if o not in back]
        made: dict[FoonObject, int] = {}
        for p in dict.fromkeys(unit.outputs):
            if p in back:
                made[p] = bound[p]
                continue
            cands = [o for o in free if p.label in (o.label, self._insts[bound[o]].label)]
            if not cands:
                inside = self._inside(p.label, set(bound.values()) | set(made.values()))
                if inside is not None:
                    self._adopted.append(inside)
                    made[p] = inside
                    continue
                made[p] = self._only(p) if p.label in self._single else self._new(p, index)
                continue
            best = max(range(len(cands)), key=lambda k: (_fit(cands[k], p, ins), -k))
            o = cands[best]
            free.remove(o)
            made[p] = bound[o]
        return made

    def _record(
        self,
        unit: FunctionalUnit,
        bound: Mapping[FoonObject, int],
        made: Mapping[FoonObject, int],
        held: Mapping[FoonObject, int],
    ) -> StepBinding:
        name = [i.name for i in self._insts]
        step_names: dict[str, str] = {}  # label -> the step's instance of it (outputs first)
        for p, i in made.items():
            step_names.setdefault(p.label, name[i])
        for o, i in bound.items():
            step_names.setdefault(o.label, name[i])

        def rename(o: FoonObject, i: int) -> FoonObject:
            h = held.get(o)
            return _renamed(o, name[i], name[h] if h is not None else None, step_names)

        ins = tuple(name[bound[o]] for o in unit.inputs)
        outs = tuple(name[made[p]] for p in unit.outputs)
        u = FunctionalUnit(
            tuple(rename(o, bound[o]) for o in unit.inputs),
            unit.motion,
            tuple(rename(p, made[p]) for p in unit.outputs),
        )
        return StepBinding(ins, outs, u)

    def _advance(
        self,
        ins: Sequence[FoonObject],
        back: frozenset[FoonObject],
        bound: Mapping[FoonObject, int],
        made: Mapping[FoonObject, int],
        held: Mapping[FoonObject, int],
        unit: FunctionalUnit,
    ) -> None:
        continued = set(made.values())
        for i in self._adopted:
            was = self._now.pop(i)
            if i not in self._one.values():
                self._pool[was].remove(i)
        tools: list[tuple[FoonObject, int]] = []
        for o in ins:
            i = bound[o]
            if o in back or i in self._one.values():
                continue
            pooled = self._pool.get(self._now.get(i, o), [])  # its identity now (a holder it is taken as)
            if i in pooled:
                pooled.remove(i)
            self._now.pop(i, None)
            self._at.pop(i, None)
            if i not in continued and self._tool(o):
                tools.append((o, i))
        for p in dict.fromkeys(unit.outputs):
            i = made[p]
            if p not in back:
                self._changed.add(i)
                pool = self._pool.setdefault(p, [])
                if i not in self._one.values() and i not in pool:
                    # once: a new instance (:meth:`_new`) is pooled already; twice, the step that
                    # consumed it would leave it there, stale (official 0074: the second egg, beaten
                    # and poured away, was taken again as the first egg still unbeaten in its bowl)
                    pool.append(i)
                self._now[i] = p
            h = held.get(p)
            if h is not None:
                self._at[i] = h
            elif p not in back:
                self._at.pop(i, None)
        holding = {h for j, h in self._at.items() if j in self._now}
        for o, i in tools:  # a tool the step left as it was, holding nothing: the same tool next time
            if i not in holding:
                self._pool.setdefault(o, []).append(i)
                self._now[i] = o
        for o in ins:  # a vessel no output continues, still holding what it contains, stays as taken
            i = bound[o]
            if i not in self._now and i in holding and i not in continued and self._holds_as(o, i):
                self._pool.setdefault(o, []).append(i)
                self._now[i] = o

    def _holds_as(self, o: FoonObject, i: int) -> bool:
        """What instance ``i`` holds now is what ``o`` says it contains (a plate taken as ``contains
        {shrimp}`` that holds the shrimp; not an ``empty`` board an onion was put on)."""
        held = {self._insts[j].label for j, h in self._at.items() if h == i and j in self._now}
        return bool(held) and held <= set(o.ingredients)

    def _tool(self, o: FoonObject) -> bool:
        return o.label in self._utensils and o in self._kset and not o.ingredients

    # -- the result ------------------------------------------------------------------------------
    def binding(self) -> Binding:
        name = [i.name for i in self._insts]
        kitchen = []
        insts = [
            dataclasses.replace(inst, start=self._first_in.get(k, inst.start))
            for k, inst in enumerate(self._insts)
        ]
        for k, inst in enumerate(insts):
            if inst.origin != KITCHEN:
                continue
            h = self._start_at.get(k)
            kitchen.append(_renamed(inst.start, inst.name, name[h] if h is not None else None, {}))
        return Binding(tuple(insts), tuple(self._steps), tuple(kitchen))


MISSPELT_TAIL = 2  # ``glas``/``glass``: at most this many letters dropped from the end
MISSPELT_MIN = 5  # shorter labels are too close by chance (``pan``/``pot`` are one edit apart)


def misspelling(a: str, b: str) -> bool:
    """``a`` and ``b`` are one label, one of them misspelt: they differ, both have at least
    :data:`MISSPELT_MIN` letters, and one is the other with at most :data:`MISSPELT_TAIL` letters
    dropped from the end or one letter changed, dropped or added (``highball glas``, ``shot glas``)."""
    if a == b or min(len(a), len(b)) < MISSPELT_MIN:
        return False
    short, long_ = sorted((a, b), key=len)
    if long_.startswith(short) and len(long_) - len(short) <= MISSPELT_TAIL:
        return True
    return _one_edit(short, long_)


def _one_edit(short: str, long_: str) -> bool:
    """``long_`` is ``short`` with one letter changed (same length) or added (one longer)."""
    if len(long_) - len(short) > 1:
        return False
    i = next((k for k, (x, y) in enumerate(zip(short, long_, strict=False)) if x != y), len(short))
    tail = short[i + 1 :] if len(short) == len(long_) else short[i:]
    return long_[i + 1 :] == tail


def _holds(o: FoonObject, holding: str | None) -> bool:
    return holding is None or holding in o.ingredients


def _fit(o: FoonObject, p: FoonObject, ins: Sequence[FoonObject]) -> tuple[int, int, int, int]:
    """How well output ``p`` continues input ``o`` (higher is better, see the module docstring)."""
    others = {x.label for x in ins if x is not o} | {g for x in ins if x is not o for g in x.ingredients}
    gained = set(p.ingredients) - set(o.ingredients)
    unexplained = sum(1 for g in gained if g not in others)
    shared = len(set(p.ingredients) & set(o.ingredients))
    same_holder = int(p.container == o.container)
    states = len(set(p.plain_states) & set(o.plain_states))
    return (-unexplained, shared, same_holder, states)


def _renamed(o: FoonObject, name: str, holder: str | None, names: Mapping[str, str]) -> FoonObject:
    """``o`` as instance ``name``: its ``in [X]`` as ``holder``, what it lies on (``on [X]``, an object
    of the step) and the labels of its lists (``contains {…}``, ``stuffed {garlic}``, ``seasoned {…}``)
    as ``names`` say: the second steak of a repeated sub-plan, ``stuffed {garlic}``, gains the step's
    ``garlic #2`` (official 0046 cook beef steak, whose ``garlic #2 in [meat]`` otherwise went to the
    table, the steak gaining no instance of the unit)."""
    listed = (a for s in o.states if s.bracket == "{" for a in s.args)
    if (
        name == o.label
        and holder in (None, o.container)
        and not any(g in names for g in listed)
        and not any(_on(s) and s.args[0] in names for s in o.states)
    ):
        return o
    states = []
    for s in o.states:
        if s.name == IN and s.bracket == "[" and holder is not None and s.args and s.args[0] == o.container:
            s = State(IN, "[", (holder,), s.id)
        elif _on(s) and s.args[0] in names:
            # bread ``on [cooking pan]`` lies on the step's pan, not on the first pan of the kitchen
            # (official 0077: every slice went on the first pan, taken off the stove, and was stacked)
            s = State(ON, "[", (names[s.args[0]], *s.args[1:]), s.id)
        elif s.bracket == "{":
            s = State(s.name, "{", tuple(names.get(a, a) for a in s.args), s.id)
        states.append(s)
    return FoonObject(name, tuple(states), o.moving, o.id, o.marker, o.goal_mark)


def _head(label: str) -> str:
    """The head (last) word of a label: ``pan`` of ``cooking pan``."""
    return label.rsplit(" ", 1)[-1]


def _on(s: State) -> bool:
    return s.name == ON and s.bracket == "[" and bool(s.args)


def bind(
    units: Sequence[FunctionalUnit],
    kitchen: Iterable[FoonObject],
    utensils: Iterable[str] = (),
    single: Iterable[str] = (),
    vessels: Iterable[str] = (),
) -> Binding:
    """The binding of the plan ``units`` from ``kitchen`` (see the module docstring)."""
    b = Binder(kitchen, utensils, single, vessels)
    for u in units:
        b.step(u)
    return b.binding()
