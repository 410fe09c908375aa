"""Which instance (``bowl``, ``bowl #2``: :mod:`foon.binding`) each object of a run's units is, step by step.

A tree names objects by identity, and a kitchen holds several of one label: the bowl of pepper is not
the bowl the salt was poured into, and a repeated sub-plan takes a second onion. The scene gives every
instance bodies of its own (it is built from :func:`scene_plan`); this map follows the run: a unit runs
on its instances (:meth:`InstanceMap.unit`: its objects, their ``in [X]`` and the ingredients that name
one of them relabelled) and, when it succeeds, the map advances past it (:meth:`InstanceMap.advance`);
a failed unit changed nothing, so the next unit (a replan's) is bound from the same state. The events
keep the unit as the tree wrote it, with the instance names beside it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from executor.scene.kinds import APPLIANCE, CONTAINER, FIXTURE, classify
from foon.binding import Binder, Binding, StepBinding, bind
from foon.model import FoonObject, FunctionalUnit


def _labels(units: Iterable[FunctionalUnit], kitchen: Iterable[FoonObject]) -> dict[str, None]:
    labels: dict[str, None] = {}
    for o in (*kitchen, *(o for u in units for o in (*u.inputs, *u.outputs))):
        labels.setdefault(o.label)
        if o.container:
            labels.setdefault(o.container)
    return labels


def single_labels(
    units: Iterable[FunctionalUnit], kitchen: Iterable[FoonObject], utensils: Iterable[str]
) -> frozenset[str]:
    """Labels of one instance each: appliances and fixtures (a kitchen has one stove, one sink)."""
    tools = frozenset(utensils)
    return frozenset(
        lab for lab in _labels(units, kitchen) if classify(lab, tools).kind in (APPLIANCE, FIXTURE)
    )


def vessel_labels(
    units: Iterable[FunctionalUnit], kitchen: Iterable[FoonObject], utensils: Iterable[str]
) -> frozenset[str]:
    """Labels whose bodies hold matter: containers (a grinder, not a cooking spray, which is a tool)."""
    tools = frozenset(utensils)
    return frozenset(lab for lab in _labels(units, kitchen) if classify(lab, tools).kind == CONTAINER)


def scene_plan(
    units: Sequence[FunctionalUnit], kitchen: Sequence[FoonObject], utensils: Iterable[str]
) -> Binding:
    """The binding the scene is built from: the plan as it runs when every step succeeds."""
    tools = tuple(utensils)
    return bind(
        units, kitchen, tools, single_labels(units, kitchen, tools), vessel_labels(units, kitchen, tools)
    )


class InstanceMap:
    def __init__(
        self,
        kitchen: Iterable[FoonObject],
        utensils: Iterable[str] = (),
        single: Iterable[str] = (),
        vessels: Iterable[str] = (),
    ) -> None:
        self._binder = Binder(kitchen, utensils, single, vessels)
        self._pending: Binder | None = None

    def unit(self, u: FunctionalUnit) -> StepBinding:
        """``u`` (the next unit to run) bound to its instances; the map is unchanged until :meth:`advance`."""
        trial = self._binder.copy()
        sb = trial.step(u)
        self._pending = trial
        return sb

    def advance(self) -> None:
        """The unit last given to :meth:`unit` succeeded: its outputs are present, its inputs used."""
        if self._pending is not None:
            self._binder = self._pending
            self._pending = None

    def probe(self, units: Sequence[FunctionalUnit]) -> list[FunctionalUnit]:
        """``units`` as they would run from here, if each succeeded (the map is unchanged)."""
        b = self._binder.copy()
        return [b.step(u).unit for u in units]
