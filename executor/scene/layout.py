"""Where every label of a tree starts: which labels get bodies, which are made later, who holds whom.

* Labels with a body: every input of a unit, every container named by an input or output
  (``in [X]``), and every output label that a later unit uses (first appearance order).
* A label is **made** when it first appears as the output of a unit, is not in the kitchen and is not
  an input of that unit: its bodies are parked until the unit that makes it succeeds.
* The **holder** of a label is the container it starts in (``in [X]`` of the kitchen object the tree
  first uses, else of its first appearance; for a made label, of the output that makes it), when ``X``
  has a body and can hold things: a vessel (container or fixture), or an appliance (it holds things on
  its top: the pot on the stove, the jar on the blender). Appliances and fixtures are never held, a
  body (a vessel, a piece of food, a utensil) is held by a vessel only if it fits inside it (else it
  stands beside it: a 5.6 cm bacon in a packet 4.8 cm wide inside would be wedged between its walls
  and lift the packet with it), and a holder chain
  that would loop (``plate in [napkin]``, ``napkin in [plate]``) is cut where it would close. An
  appliance holds only the bodies that stand side by side on its top (:func:`side_by_side`): the nine
  pots a recipe takes "in [stove]" are one on the stove and eight beside it, carried on when heated.

A "label" here is a scene label: the run loop builds the scene from the plan with every object written as
its instance (``bowl #2``, :mod:`foon.binding`), so every instance gets bodies of its own.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from executor.scene.kinds import APPLIANCE, CONTAINER, FIXTURE, PARTICLE, KindSpec
from foon.model import FoonObject, FunctionalUnit

FIT_MARGIN = 0.002  # m: a vessel fits in another when it is this much narrower than its inside


def scene_labels(units: Iterable[FunctionalUnit]) -> list[str]:
    """Labels that get a body: inputs, and the containers named by inputs and outputs (first appearance).

    Output labels that a later unit uses are inputs of that unit, so they are included."""
    seen: dict[str, None] = {}
    for u in units:
        for o in u.inputs:
            seen.setdefault(o.label, None)
            if o.container:
                seen.setdefault(o.container, None)
        for o in u.outputs:
            if o.container:
                seen.setdefault(o.container, None)
    return list(seen)


def made_labels(
    names: Sequence[str], kitchen: Sequence[FoonObject], units: Sequence[FunctionalUnit]
) -> dict[str, FoonObject]:
    """Label → the output object that first makes it, for labels that a unit of the tree makes."""
    in_kitchen = {o.label for o in kitchen}
    wanted = set(names)
    seen: set[str] = set()
    made: dict[str, FoonObject] = {}
    for u in units:
        ins = {o.label for o in u.inputs}
        for o in u.inputs:
            seen.add(o.label)
            if o.container:
                seen.add(o.container)
        for o in u.outputs:
            lab = o.label
            if lab in wanted and lab not in seen and lab not in in_kitchen and lab not in ins:
                made.setdefault(lab, o)
            seen.add(lab)
            if o.container:
                seen.add(o.container)
    return made


def first_objects(
    names: Sequence[str], kitchen: Sequence[FoonObject], units: Sequence[FunctionalUnit]
) -> Mapping[str, FoonObject]:
    """The object each label starts as: the kitchen object the tree first uses (a label whose first
    appearance in the tree is as an input), else the label's first kitchen entry, else its first input."""
    in_kitchen = set(kitchen)
    first: dict[str, FoonObject] = {}
    made: set[str] = set()
    for u in units:
        for o in u.inputs:
            if o.label not in made and o in in_kitchen:
                first.setdefault(o.label, o)
        made.update(o.label for o in u.outputs)
    for o in kitchen:
        first.setdefault(o.label, o)
    for u in units:
        for o in u.inputs:
            first.setdefault(o.label, o)
    return {lab: first[lab] for lab in names if lab in first}


def fits_inside(inner: KindSpec, outer: KindSpec) -> bool:
    """Can ``inner`` stand on the floor of the vessel ``outer``?"""
    if outer.flat:
        return True  # a sheet: things stand on it, whatever their size
    ix, iy = outer.size[0] - outer.wall, outer.size[1] - outer.wall
    return inner.size[0] + FIT_MARGIN <= ix and inner.size[1] + FIT_MARGIN <= iy


def can_hold(holder: KindSpec, child: KindSpec) -> bool:
    if child.kind in (APPLIANCE, FIXTURE):
        return False
    if holder.kind == APPLIANCE:
        return child.kind != PARTICLE
    if holder.kind not in (CONTAINER, FIXTURE):
        return False
    if child.kind == PARTICLE:
        return not holder.flat  # a liquid on a sheet is drawn as a piece
    # a body wider than the vessel's inside would be laid across its walls, pressed into them: wedged
    # there, it lifts the vessel (and whatever else is wedged in it) when it is picked up
    return fits_inside(child, holder)


def holders(
    names: Sequence[str],
    specs: Mapping[str, KindSpec],
    starts: Mapping[str, FoonObject],
    made: Mapping[str, FoonObject],
) -> dict[str, str]:
    """Label → the label that holds it at the start (see the module docstring); loops are cut."""
    out: dict[str, str] = {}
    for lab in names:
        o = made.get(lab) or starts.get(lab)
        c = o.container if o is not None else None
        if not c or c == lab or c not in specs or not can_hold(specs[c], specs[lab]):
            continue
        if (c in made) != (lab in made):
            continue  # a parked holder cannot hold a present body, nor the reverse
        h: str | None = c
        while h is not None and h != lab:
            h = out.get(h)
        if h == lab:
            continue  # would close a loop
        out[lab] = c
    return _within_room(out, names, specs)


def side_by_side(holder: KindSpec, child: KindSpec) -> int:
    """How many bodies of ``child``'s size stand side by side on ``holder``'s top (the 3 × 3 grid the
    builder lays them on: three along an axis whose free width takes three, else one)."""
    per_axis = []
    for k in (0, 1):
        free = holder.size[k] - child.size[k] - FIT_MARGIN
        per_axis.append(3 if free >= 2.05 * child.size[k] else 1)
    return per_axis[0] * per_axis[1]


def _within_room(out: dict[str, str], names: Sequence[str], specs: Mapping[str, KindSpec]) -> dict[str, str]:
    """An appliance holds, in ``names`` order, only the bodies that stand side by side on it; the rest
    start beside it on the table (course cilantro-lime rice takes the kitchen's ``pot (heated; in
    [stove])`` nine times: nine pots were stacked on one burner, and a lid put on the top one fell)."""
    taken: dict[str, int] = {}
    for lab in names:
        c = out.get(lab)
        if c is None or specs[c].kind != APPLIANCE or specs[lab].kind == PARTICLE:
            continue
        taken[c] = taken.get(c, 0) + 1
        if taken[c] > side_by_side(specs[c], specs[lab]):
            del out[lab]
    return out


def depth_order(names: Sequence[str], holder: Mapping[str, str]) -> list[str]:
    """``names`` with every holder before what it holds (stable otherwise)."""
    done: dict[str, None] = {}

    def visit(lab: str) -> None:
        if lab in done:
            return
        h = holder.get(lab)
        if h is not None:
            visit(h)
        done[lab] = None

    for lab in names:
        visit(lab)
    return list(done)
