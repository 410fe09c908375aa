"""Cheap whole-graph facts: the forward fixpoint, why a goal is unreachable, nearest known objects."""

from __future__ import annotations

import difflib
from collections.abc import Collection, Iterable
from dataclasses import dataclass

from foon.model import FoonObject
from foon.retrieval.index import SearchIndex

UNREACHED = -1


def forward_rounds(index: SearchIndex, kitchen: Iterable[int], excluded: Collection[int]) -> list[int]:
    """Round in which each object first becomes present, ignoring consumption; -1 = never.

    Round 0 is the kitchen; an FU fires in round ``r + 1`` once all its inputs (explored or not:
    the check needs them all) are present by round ``r``, and makes its non-bare outputs. Without
    consumption this over-approximates what the strict search can make, so an object with round
    -1 is a dead end.
    """
    rounds = [UNREACHED] * len(index.objects)
    waiting = [len(ins) for ins in index.inputs]
    frontier: list[int] = []
    for o in kitchen:
        if rounds[o] == UNREACHED:
            rounds[o] = 0
            frontier.append(o)
    for u, n in enumerate(waiting):  # FUs without inputs fire in round 1
        if n == 0 and u not in excluded:
            frontier.extend(_fire(index, u, rounds, 1))
    consumers = index.users
    r = 0
    while frontier:
        r += 1
        nxt: list[int] = []
        for o in frontier:
            for u in consumers[o]:
                waiting[u] -= 1
                if waiting[u] == 0 and u not in excluded:
                    nxt.extend(_fire(index, u, rounds, r + 1))
        frontier = nxt
    return rounds


def _fire(index: SearchIndex, u: int, rounds: list[int], r: int) -> list[int]:
    made = []
    for o in index.outputs[u]:  # a bare output produces nothing (it is at most handed back)
        if rounds[o] == UNREACHED:
            rounds[o] = r
            made.append(o)
    return made


@dataclass(frozen=True)
class Blockage:
    """Why a goal is unreachable: dead leaves, and cycles every way of making it runs into."""

    leaves: tuple[int, ...]  # neither in the kitchen nor made by any (non-excluded) FU
    cycles: tuple[tuple[int, ...], ...]  # unreachable objects that only cycle back into each other


def blockage(
    index: SearchIndex, goal: int, kitchen: Collection[int], rounds: list[int], excluded: Collection[int]
) -> Blockage:
    """Walk back from the goal through the producers of every unreachable object (breadth first,
    FU order); collect the dead leaves, and the cycles (strongly connected groups, a self-loop
    included) of the unreachable objects met on the way, each listed from the goal's side.
    """
    import networkx as nx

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
                if rounds[i] == UNREACHED:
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
