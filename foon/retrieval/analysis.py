"""Cheap graph facts: a goal's cone, the forward fixpoint, why a goal is unreachable, nearest objects."""

from __future__ import annotations

import difflib
from collections.abc import Collection, Iterable
from dataclasses import dataclass

from foon.model import FoonObject
from foon.retrieval.index import SearchIndex


def cone(index: SearchIndex, goal: int, kitchen: Collection[int], excluded: Collection[int]) -> set[int]:
    """The FUs that can matter for ``goal``: its producers, their inputs' producers, and so on.
    Every producer of an object of the cone is in it, so a search restricted to the cone sees
    exactly what it would see on the whole FOON. With ``kitchen`` given, kitchen objects stop
    the walk (right when a kitchen object costs nothing and is never used up, as in ``optimal``;
    the strict search passes an empty kitchen, since it may have to make a used-up object again).
    """
    units: set[int] = set()
    seen = {goal}
    stack = [goal]
    producers, inputs = index.producers, index.inputs
    while stack:
        o = stack.pop()
        if o in kitchen:
            continue
        for u in producers[o]:
            if u in units or u in excluded:
                continue
            units.add(u)
            for i in inputs[u]:
                if i not in seen:
                    seen.add(i)
                    stack.append(i)
    return units


def users_within(index: SearchIndex, units: set[int]) -> dict[int, list[int]]:
    """For each input object of ``units``, the FUs of ``units`` using it, in FU order: walking
    these keeps a search from paying for a tool (a knife) that thousands of FUs elsewhere use."""
    out: dict[int, list[int]] = {}
    inputs = index.inputs
    for u in sorted(units):
        for o in inputs[u]:
            out.setdefault(o, []).append(u)
    return out


def forward_rounds(index: SearchIndex, kitchen: Collection[int], units: set[int]) -> dict[int, int]:
    """Round in which each object first becomes present, ignoring consumption, using ``units``
    only (a :func:`cone`); an object never made is absent.

    Round 0 is the kitchen; an FU fires in round ``r + 1`` once all its inputs (explored or not:
    the check needs them all) are present by round ``r``, and makes its non-bare outputs. Without
    consumption this over-approximates what the strict search can make, so an absent object is a
    dead end.
    """
    inputs, outputs = index.inputs, index.outputs
    users = users_within(index, units)
    rounds: dict[int, int] = {}
    waiting = {u: len(inputs[u]) for u in units}
    frontier = []
    for u in units:
        for o in inputs[u]:
            if o in kitchen and o not in rounds:
                rounds[o] = 0
                frontier.append(o)

    def fire(u: int, r: int, into: list[int]) -> None:
        for o in outputs[u]:  # a bare output produces nothing (it is at most handed back)
            if o not in rounds:
                rounds[o] = r
                into.append(o)

    first: list[int] = []  # outputs of FUs without inputs: round 1
    for u in sorted(u for u, n in waiting.items() if n == 0):
        fire(u, 1, first)
    r = 0  # every object in the frontier has round r
    while frontier or first:
        nxt, first = first, []
        for o in frontier:
            for u in users.get(o, ()):
                k = waiting[u]
                waiting[u] = k - 1
                if k == 1:
                    fire(u, r + 1, nxt)
        frontier = nxt
        r += 1
    return rounds


@dataclass(frozen=True)
class Blockage:
    """Why a goal is unreachable: dead leaves, and cycles every way of making it runs into."""

    leaves: tuple[int, ...]  # neither in the kitchen nor made by any (non-excluded) FU
    cycles: tuple[tuple[int, ...], ...]  # unreachable objects that only cycle back into each other


def blockage(
    index: SearchIndex, goal: int, kitchen: Collection[int], rounds: dict[int, int], excluded: Collection[int]
) -> Blockage:
    """Walk back from the goal through the producers of every unreachable object (breadth first,
    FU order); collect the dead leaves, and the cycles (strongly connected groups, a self-loop
    included) of the unreachable objects met on the way, each listed from the goal's side.
    """
    import networkx as nx  # heavy and only for this report: not loaded by a plain retrieval

    seen = {goal}
    queue = [goal]
    leaves: list[int] = []
    graph = nx.DiGraph()
    for o in queue:
        prods = [u for u in index.producers[o] if u not in excluded]
        if not prods and o not in kitchen:
            leaves.append(o)
            continue
        graph.add_node(o)
        for u in prods:
            for i in index.inputs[u]:
                if i not in rounds:
                    graph.add_edge(o, i)
                    if i not in seen:
                        seen.add(i)
                        queue.append(i)
    rank = {o: k for k, o in enumerate(queue)}
    cycles = [
        tuple(sorted(c, key=rank.__getitem__))
        for c in nx.strongly_connected_components(graph)
        if len(c) > 1 or graph.has_edge(next(iter(c)), next(iter(c)))
    ]
    cycles.sort(key=lambda c: rank[c[0]])
    return Blockage(tuple(leaves), tuple(cycles))


def nearest_objects(goal: FoonObject, known: Iterable[FoonObject], n: int = 5) -> list[FoonObject]:
    """Known objects closest to ``goal``: label similarity first (difflib), then shared states/ingredients."""
    g_states = set(goal.plain_states)
    g_ingr = set(goal.ingredients)

    def score(o: FoonObject) -> float:
        label = difflib.SequenceMatcher(None, goal.label, o.label).ratio()
        shared = len(g_states & set(o.plain_states)) + len(g_ingr & set(o.ingredients))
        union = len(g_states | set(o.plain_states)) + len(g_ingr | set(o.ingredients))
        container = 1.0 if goal.container and goal.container == o.container else 0.0
        return 3.0 * label + (shared / union if union else 0.0) + 0.5 * container

    scored = sorted(((score(o), i, o) for i, o in enumerate(known)), key=lambda t: (-t[0], t[1]))
    return [o for _, _, o in scored[:n]]


def nearest_labels(label: str, labels: Iterable[str], n: int = 5) -> list[str]:
    return difflib.get_close_matches(label, sorted(set(labels)), n=n, cutoff=0.4)
