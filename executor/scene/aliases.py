"""Which second vessel of a label (``bowl #2``, see :func:`executor.scene.layout.separate_vessels`) an
object of the run is.

A tree names its vessels by label, and a kitchen holds several of one label: the bowl of pepper is not
the bowl the salt was poured into. The scene gives such a kitchen vessel a body of its own; this map
follows it through the run. A unit that takes the kitchen object (or what an earlier unit made of it)
runs on that body: its objects of that label, and the ``in [bowl]`` of the others, are relabelled
before its roles are resolved. The events keep the unit as the tree wrote it.
"""

from __future__ import annotations

from collections.abc import Mapping

from foon.model import IN, FoonObject, FunctionalUnit, State


class VesselAliases:
    def __init__(self, twins: Mapping[str, FoonObject]) -> None:
        """``twins``: second-vessel label → the kitchen object it stands for."""
        self._of: dict[FoonObject, str] = {o: t for t, o in twins.items()}

    def unit(self, u: FunctionalUnit) -> FunctionalUnit:
        """``u`` as it runs in the scene: relabelled where it takes a second vessel (else ``u`` itself)."""
        ren = self._renames(u)
        if not ren:
            return u
        return FunctionalUnit(
            tuple(_relabel(o, ren) for o in u.inputs), u.motion, tuple(_relabel(o, ren) for o in u.outputs)
        )

    def advance(self, u: FunctionalUnit) -> None:
        """``u`` (as the tree wrote it) succeeded: its outputs of a second vessel's label are that vessel."""
        ren = self._renames(u)
        for o in u.outputs:
            t = ren.get(o.label)
            if t is not None:
                self._of[o] = t

    def _renames(self, u: FunctionalUnit) -> dict[str, str]:
        return {o.label: t for o in u.inputs if (t := self._of.get(o)) is not None}


def _relabel(o: FoonObject, ren: Mapping[str, str]) -> FoonObject:
    label = ren.get(o.label, o.label)
    if label == o.label and (o.container is None or o.container not in ren):
        return o
    states = tuple(
        State(s.name, s.bracket, tuple(ren.get(a, a) for a in s.args), s.id)
        if s.name == IN and s.bracket == "["
        else s
        for s in o.states
    )
    return FoonObject(label, states, o.moving, o.id, o.marker, o.goal_mark)
