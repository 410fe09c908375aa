"""``optimal``: Knuth's generalised Dijkstra over the AND-OR graph.

The cost of an object is 0 in the kitchen, else the least ``w(u) + Σ cost(i)`` over its producers
``u`` and all their inputs ``i`` (each distinct input object once per FU; the check needs every
input, so the course's utensil shortcut is not taken here). A sub-plan used by two FUs counts
twice, as in AND-OR search; the returned tree lists each FU once.

* ``objective="rate"``: ``w(u) = (1, 0)`` for a motion with rate 0 (or absent), else
  ``(0, -log rate)``, compared lexicographically: the fewest zero-rate motions first, then the
  largest product of rates. (A plain ``-log 0 = ∞`` would make every plan through one such
  motion equally bad; this keeps them comparable.)
* ``objective="steps"``: ``w(u) = (0, 1)``: the fewest FU applications.

The sum is a superior function (monotone, never below any argument), so objects are finalised
in order of cost and an FU fires only once all its inputs are final: cycles can never
lower a cost, which makes the search cycle-safe. Ties are broken by the heap order
(cost, then object id, i.e. first appearance in the FOON).
"""

from __future__ import annotations

import heapq
from collections.abc import Collection

from foon.retrieval.index import RateTable, SearchIndex

Cost = tuple[int, float]
INF: Cost = (1 << 62, float("inf"))


def unit_weights(index: SearchIndex, rates: RateTable, objective: str) -> tuple[Cost, ...]:
    if objective == "steps":
        return ((0, 1.0),) * index.n_units
    return rates.neg_log


def knuth(
    index: SearchIndex,
    weights: tuple[Cost, ...],
    goal: int,
    kitchen: Collection[int],
    excluded: Collection[int],
) -> tuple[list[Cost], list[int]]:
    """Least costs and best producer per object (``-1``: kitchen or unreachable); stops at ``goal``."""
    n = len(index.objects)
    cost: list[Cost] = [INF] * n
    best = [-1] * n
    done = bytearray(n)
    heap: list[tuple[Cost, int]] = []
    for o in kitchen:
        cost[o] = (0, 0.0)
        heap.append(((0, 0.0), o))
    heapq.heapify(heap)
    outputs, users = index.outputs, index.users
    waiting = [len(ins) for ins in index.inputs]
    acc: list[Cost] = [(0, 0.0)] * index.n_units

    def fire(u: int) -> None:
        w = weights[u]
        a = acc[u]
        cu = (w[0] + a[0], w[1] + a[1])
        for out in outputs[u]:
            if not done[out] and cu < cost[out]:
                cost[out] = cu
                best[out] = u
                heapq.heappush(heap, (cu, out))

    for u, k in enumerate(waiting):
        if k == 0 and u not in excluded:
            fire(u)
    while heap:
        c, o = heapq.heappop(heap)
        if done[o] or c > cost[o]:
            continue
        done[o] = 1
        if o == goal:
            break
        for u in users[o]:
            waiting[u] -= 1
            a = acc[u]
            acc[u] = (a[0] + c[0], a[1] + c[1])
            if waiting[u] == 0 and u not in excluded:
                fire(u)
    return cost, best


def extract_tree(index: SearchIndex, best: list[int], goal: int) -> list[int]:
    """The best producers below ``goal`` in execution order (post-order), each FU once."""
    order: list[int] = []
    placed: set[int] = set()
    seen = {goal}
    # iterative post-order: (object, next input position)
    stack: list[tuple[int, int]] = [(goal, 0)]
    while stack:
        o, k = stack[-1]
        u = best[o]
        if u < 0:
            stack.pop()
            continue
        ex = index.needs[u]
        if k < len(ex):
            stack[-1] = (o, k + 1)
            i = ex[k]
            if i not in seen:
                seen.add(i)
                stack.append((i, 0))
            continue
        stack.pop()
        if u not in placed:
            placed.add(u)
            order.append(u)
    return order
