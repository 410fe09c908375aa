"""The task tree as people read it: a layered graph (objects and FUs) and a markdown plan.

Built from a task tree's JSON (``TaskTree.to_json``), for the Rerun sink's ``task_tree/graph`` and
``task_tree/markdown`` entities; positions come from :func:`executor.record.drawing` layouts.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from executor.events import TaskTreeReady
from executor.record import drawing as D

FU_NODE_COLOR = (230, 160, 40, 255)
OBJ_NODE_COLOR = (90, 150, 220, 255)
GOAL_NODE_COLOR = (60, 180, 90, 255)


def describe(o: dict[str, Any]) -> str:
    parts = list(o.get("states") or ())
    if o.get("ingredients"):
        parts.append("contains {" + ",".join(o["ingredients"]) + "}")
    if o.get("container"):
        parts.append(f"in [{o['container']}]")
    return f"{o['label']} ({'; '.join(parts)})" if parts else o["label"]


def state_text(o: dict[str, Any]) -> str:
    d = describe(o)
    return d[len(o["label"]) :].strip(" ()") or "present"


class TreeGraph(NamedTuple):
    """The task-tree graph: nodes (objects and FUs), their layers and directed edges."""

    ids: list[str]
    labels: list[str]
    colors: list[tuple[int, ...]]
    edges: list[tuple[str, str]]
    layers: list[int]  # row of each node, top to bottom: objects even, FUs odd


def node_label(o: dict[str, Any]) -> str:
    """A graph node's label: the object's label, then its states, contents and container on lines
    of their own (the full description is the node id and the plan's text)."""
    parts = []
    if o.get("states"):
        parts.append(", ".join(o["states"]))
    if o.get("ingredients"):
        parts.append("contains " + ", ".join(o["ingredients"]))
    if o.get("container"):
        parts.append(f"in {o['container']}")
    return D.wrap_label(o["label"], parts)


def tree_graph(tree: dict[str, Any]) -> TreeGraph:
    """Nodes and directed edges (input → FU → output) of a task tree JSON, layered by dependency
    depth: an FU one layer (odd) after its deepest input made by an earlier FU (layer 1 when
    none is), an object it makes in the layer after it, and an object from the kitchen in the
    layer just above the first FU that uses it; objects and FUs alternate."""
    ids: list[str] = []
    labels: list[str] = []
    colors: list[tuple[int, ...]] = []
    layer_of: dict[str, int] = {}
    goal = describe(tree["goal"])

    def node(nid: str, label: str, color: tuple[int, ...], layer: int) -> None:
        if nid not in layer_of:
            layer_of[nid] = layer
            ids.append(nid)
            labels.append(label)
            colors.append(color)

    edges: list[tuple[str, str]] = []
    for k, u in enumerate(tree["units"]):
        fu = f"fu{k}"
        ins = [(describe(o), o) for o in u["inputs"]]
        depth = max((layer_of[d] for d, _ in ins if d in layer_of), default=0)
        fu_layer = depth + 1 if depth % 2 == 0 else depth + 2
        for d, o in ins:
            node(d, node_label(o), GOAL_NODE_COLOR if d == goal else OBJ_NODE_COLOR, fu_layer - 1)
        node(fu, f"{k}: {u['motion']}", FU_NODE_COLOR, fu_layer)
        edges.extend((d, fu) for d, _ in ins)
        for o in u["outputs"]:
            d = describe(o)
            node(d, node_label(o), GOAL_NODE_COLOR if d == goal else OBJ_NODE_COLOR, fu_layer + 1)
            edges.append((fu, d))
    return TreeGraph(ids, labels, colors, edges, [layer_of[i] for i in ids])


def tree_markdown(ev: TaskTreeReady) -> str:
    t = ev.tree
    head = "Task tree" if ev.revision == 0 else f"Task tree (replan {ev.revision})"
    lines = [
        f"# {head}",
        "",
        f"goal: **{describe(t['goal'])}** — method `{t.get('method')}`, semantics `{t.get('semantics')}`, "
        f"{len(t['units'])} FUs",
        "",
    ]
    for k, u in enumerate(t["units"]):
        ins = ", ".join(describe(o) for o in u["inputs"])
        outs = ", ".join(describe(o) for o in u["outputs"])
        lines.append(f"{k}. **{u['motion']}**: {ins} → {outs}")
    lines += ["", "```", ev.foon_text.rstrip("\n"), "```"]
    return "\n".join(lines)
