"""The universal FOON as a bipartite :mod:`networkx` digraph (for analysis and drawing)."""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING

import networkx as nx

if TYPE_CHECKING:
    from foon.universal import Foon

OBJECT, UNIT = 0, 1


def unit_node(index: int) -> tuple[str, int]:
    """The node of the FU ``foon.units[index]``."""
    return ("fu", index)


def to_networkx(foon: Foon) -> nx.DiGraph:
    """Bipartite DiGraph: object nodes (the :class:`FoonObject` itself, ``bipartite=0``) and
    FU nodes (``("fu", i)``, ``bipartite=1``); edges object → FU for inputs and FU → object
    for outputs. An object listed twice in a unit gives one edge with ``count=2``.

    Object nodes carry ``label`` and ``text`` (:meth:`FoonObject.describe`); FU nodes carry
    ``index``, ``motion`` (the name as written) and ``label`` (the motion base name).
    """
    g = nx.DiGraph()
    for i, u in enumerate(foon.units):
        fu = unit_node(i)
        g.add_node(fu, bipartite=UNIT, index=i, motion=u.motion.name, label=u.motion.base)
        for o, n in Counter(u.inputs).items():
            if o not in g:
                g.add_node(o, bipartite=OBJECT, label=o.label, text=o.describe())
            g.add_edge(o, fu, count=n, role="input")
        for o, n in Counter(u.outputs).items():
            if o not in g:
                g.add_node(o, bipartite=OBJECT, label=o.label, text=o.describe())
            g.add_edge(fu, o, count=n, role="output")
    return g
