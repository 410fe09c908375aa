"""From an AND-OR tree to a plan: its post-order unfolding under the check's counted world.

``ensure(node)`` makes one instance of ``node.obj`` available: when one is already present and not
set aside for a pending step it is used (a tool an FU handed back, or a by-product), else each
child is ensured in the tree's order and *reserved* for the node's FU, which then runs: it
consumes the inputs it does not give back and makes its outputs. A reserved instance is invisible
to the sub-plans of its siblings, so a sibling's sub-plan never takes what the pending step needs;
each FU consumes only instances it reserved, so ``count ≥ reserved`` always holds.

Hence with a stock kitchen (every kitchen object always present) the unfolding of any
well-founded tree is an executable plan, and the only failure left is a *counted* kitchen object
whose count is spent. A sub-tree whose result is consumed twice runs twice, one whose result is
handed back runs once: the plan is as long as that requires, bounded by ``max_steps``.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping

from foon.retrieval.andor import Node
from foon.retrieval.index import SearchIndex

MAX_STEPS = 200_000


class Unfolding:
    """The plan (FU ids, repeats allowed), or the counted kitchen object that ran out."""

    __slots__ = ("plan", "spent", "too_long")

    def __init__(self) -> None:
        self.plan: list[int] = []
        self.spent: int | None = None
        self.too_long = False


def unfold(
    index: SearchIndex,
    root: Node,
    kitchen_mask: bytearray,
    limited: Mapping[int, int],
    max_steps: int = MAX_STEPS,
) -> Unfolding:
    """Unfold ``root`` from the kitchen (``kitchen_mask``: stock unless ``limited`` gives a count)."""
    out = Unfolding()
    count: dict[int, int] = dict(limited)  # instances present of every non-stock object touched
    reserved: dict[int, int] = {}
    consumed, adds = index.consumed, index.adds
    plan = out.plan

    def stock(o: int) -> bool:
        return bool(kitchen_mask[o]) and o not in limited

    def ensure(n: Node) -> bool:
        o = n.obj
        if stock(o) or count.get(o, 0) - reserved.get(o, 0) > 0:
            return True
        if n.unit < 0:  # a counted kitchen object, used up
            out.spent = o
            return False
        taken: list[int] = []
        ok = True
        for c in n.children:
            if not ensure(c):
                ok = False
                break
            reserved[c.obj] = reserved.get(c.obj, 0) + 1
            taken.append(c.obj)
        for t in taken:
            reserved[t] -= 1
        if not ok:
            return False
        if len(plan) >= max_steps:
            out.too_long = True
            return False
        u = n.unit
        for i in consumed[u]:
            if not stock(i):
                count[i] = count.get(i, 0) - 1
        for a in adds[u]:
            if not stock(a):
                count[a] = count.get(a, 0) + 1
        plan.append(u)
        return True

    limit = sys.getrecursionlimit()
    need = 4 * len(kitchen_mask) + 200
    if need > limit:
        sys.setrecursionlimit(min(need, 1_000_000))
    try:
        ensure(root)
    finally:
        sys.setrecursionlimit(limit)
    return out
