"""Executor speed: headless runs of the bundled example, synthetic scenes of 10/50/200 objects, camera cost;
with ``--course``, every strict-reachable goal of the course data.

Usage: ``python benchmarks/bench_executor.py [--json] [--repeat N]`` and
``python benchmarks/bench_executor.py --course ../shared/foon-data/course [--methods h1,h2]
[--modes physical,always] [--json]``. Prints, for each run, physics steps per wall second and simulated
seconds per wall second (× real time; the wall time includes building the scene). The example and
synthetic runs use ``success="always"`` (physics only); course runs use each mode of ``--modes``
(``physical``, the default mode, stops at the first unrecoverable failure; ``always`` runs the physics
unperturbed and gets further). All runs use the run's fixed settings (timestep 3 ms, sleeping islands on).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import Progress

from executor.camera import open_camera
from executor.events import CameraFrame, ListSink
from executor.result import RunConfig, RunResult
from executor.run_loop import execute
from executor.scene import build_scene, scene_labels
from foon import examples as ex
from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
from foon.loading import load_foon
from foon.model import FoonObject, FunctionalUnit, Motion
from foon.retrieval import retrieve
from foon.tasktree import TaskTree
from foon.universal import Foon


def _row(name: str, res: RunResult, objects: int, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    return {
        "name": name,
        "objects": objects,
        "status": res.status,
        "fus": res.fus_executed,
        "steps": res.steps,
        "sim_s": round(res.sim_s, 3),
        "wall_s": round(res.wall_s, 3),
        "steps_per_s": round(res.steps / res.wall_s),
        "x_realtime": round(res.realtime_factor, 1),
        **(extra or {}),
    }


def synthetic(n: int) -> tuple[TaskTree, tuple[FoonObject, ...]]:
    """A kitchen of ``n`` labelled objects (a quarter vessels, a quarter tools, half pieces) and a tree
    of eight FUs over some of them: cut, add, add, mix, pour, switch on, rinse, add."""
    vessels = ["bowl", "pot", "mixing bowl", "cup", "plate"]
    tools = ["knife", "spoon", "whisk", "spatula"]
    pieces = ["tomato", "onion", "potato", "carrot", "apple", "egg"]
    kitchen: list[FoonObject] = [FoonObject.make("stove", ["off"]), FoonObject.make("milk", [], (), "jug")]
    labels = ["stove", "milk", "jug"]
    k = 0
    while len(labels) < n:
        pool = (vessels, tools, pieces, pieces)[k % 4]
        base = pool[(k // 4) % len(pool)]
        lab = f"item{k} {base}"
        labels.append(lab)
        kitchen.append(
            FoonObject.make(lab, ["empty"] if pool is vessels else ["whole"] if pool is pieces else [])
        )
        k += 1
    by = {o.label: o for o in kitchen}
    bowl = next(lab for lab in labels if lab.endswith(" bowl"))
    knife = next(lab for lab in labels if lab.endswith(" knife"))
    spoon = next(lab for lab in labels if lab.endswith(" spoon"))
    ps = [lab for lab in labels if lab.split(" ", 1)[-1] in pieces][:3]
    o = FoonObject.make
    b0 = by[bowl]
    b1 = o(bowl, [], (ps[0],))
    b2 = o(bowl, [], (ps[0], ps[1]))
    b3 = o(bowl, ["mixed"], (ps[0], ps[1]))
    b4 = o(bowl, ["mixed"], (ps[0], ps[1], "milk"))
    cut = o(ps[0], ["sliced"])
    units = [
        FunctionalUnit((by[ps[0]], by[knife]), Motion("slice"), (cut, by[knife])),
        FunctionalUnit((b0, cut), Motion("add"), (b1,)),
        FunctionalUnit((b1, by[ps[1]]), Motion("add"), (b2,)),
        FunctionalUnit((b2, by[spoon]), Motion("mix"), (b3, by[spoon])),
        FunctionalUnit((b3, by["milk"]), Motion("pour"), (b4,)),
        FunctionalUnit((by["stove"],), Motion("turn on"), (o("stove", ["on"]),)),
        FunctionalUnit((by[ps[2]],), Motion("rinse"), (o(ps[2], ["clean"]),)),
        FunctionalUnit((b4,), Motion("place"), (o(bowl, ["mixed", "placed"], (ps[0], ps[1], "milk")),)),
    ]
    # every kitchen object gets a body: a first "inspect" (generic) takes all the others as inputs
    used = {x for u in units for x in (*u.inputs, *u.outputs)}
    rest = tuple(x for x in kitchen if x not in used and x.label != "jug")
    units.insert(0, FunctionalUnit(rest, Motion("inspect"), rest))
    goal = units[-1].outputs[0]
    return TaskTree(goal=goal, units=tuple(units), method="h1", semantics="strict"), tuple(kitchen)


def course_rows(course: Path, methods: list[str], modes: list[str]) -> list[dict[str, Any]]:
    """One run (seed 0) per strict-reachable course goal, method and success mode."""
    foon = load_foon([course / "FOON.txt"])
    kitchen = load_kitchen(course / "kitchen.json")
    motions = load_motion_table(course / "motion.txt")
    utensils = load_utensils(course / "utensils.txt")
    goals = load_goals(course / "goal_nodes.json")
    rows: list[dict[str, Any]] = []
    with Progress(console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task("course goals", total=len(goals) * len(methods) * len(modes))
        for goal in goals:
            for method in methods:
                tree = retrieve(
                    foon, goal, kitchen, method=method, semantics="strict", motions=motions, utensils=utensils
                )
                for mode in modes:
                    progress.advance(task)
                    if not (tree.check.ok and tree.units):
                        continue
                    cfg = RunConfig(success=mode)
                    res = execute(
                        tree, foon=foon, kitchen=kitchen, motions=motions, utensils=utensils, config=cfg
                    )
                    name = f"{goal.label} ({method}, {len(tree.units)} FUs, {mode})"
                    rows.append(_row(name, res, len(scene_labels(tree.units))))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--course", type=Path, help="a course data directory: time its strict-reachable goals")
    ap.add_argument("--methods", default="h1,h2", help="retrieval methods for --course")
    ap.add_argument("--modes", default="physical,always", help="success modes for --course")
    args = ap.parse_args()
    rows: list[dict[str, Any]] = []
    if args.course is not None:
        rows = course_rows(args.course, args.methods.split(","), args.modes.split(","))
        _print(rows, args.json)
        return
    foon = load_foon()
    kitchen = load_kitchen(ex.KITCHEN)
    motions = load_motion_table(ex.MOTIONS)
    utensils = load_utensils(ex.UTENSILS)
    always = RunConfig(success="always")
    for goal in load_goals(ex.GOALS):
        tree = retrieve(foon, goal, kitchen, method="h1", motions=motions, utensils=utensils)
        best = None
        for _ in range(args.repeat):
            res = execute(tree, foon=foon, kitchen=kitchen, motions=motions, utensils=utensils, config=always)
            best = res if best is None or res.wall_s < best.wall_s else best
        assert best is not None
        rows.append(_row(f"example {goal.label} (h1)", best, len(scene_labels(tree.units))))

    for n in (10, 50, 200):
        tree, kit = synthetic(n)
        res = execute(tree, foon=Foon.from_units(tree.units), kitchen=kit, motions={}, config=always)
        rows.append(_row(f"synthetic {n} objects", res, len(scene_labels(tree.units))))

    goal = next(g for g in load_goals(ex.GOALS) if g.label == "whipped cream")
    tree = retrieve(foon, goal, kitchen, method="h1", motions=motions, utensils=utensils)
    scene = build_scene(tree.units, kitchen, utensils)
    cam, why = open_camera(scene, 320, 240)
    if cam is None:
        rows.append({"name": "camera", "status": why})
    else:
        cam.render(scene.data)
        n = 60
        t = time.perf_counter()
        for _ in range(n):
            cam.render(scene.data)
        per = (time.perf_counter() - t) / n
        cam.close()
        base = execute(tree, foon=foon, kitchen=kitchen, motions=motions, utensils=utensils, config=always)
        sink = ListSink()
        cam_cfg = RunConfig(success="always", camera=True, camera_size=(320, 240), camera_hz=10.0)
        res = execute(
            tree, foon=foon, kitchen=kitchen, motions=motions, utensils=utensils, config=cam_cfg, sinks=[sink]
        )
        frames = sum(isinstance(e, CameraFrame) for e in sink.events)
        in_run = (res.wall_s - base.wall_s) / max(1, frames)  # interleaved with physics: caches are cold
        rows.append(
            _row(
                "example whipped cream + camera 320x240 @10 Hz",
                res,
                len(scene_labels(tree.units)),
                {
                    "frames": frames,
                    "ms_per_frame": round(per * 1000, 2),
                    "frames_per_wall_s": round(1 / per, 1),
                    "ms_per_frame_in_run": round(in_run * 1000, 2),
                    "gl": os.environ.get("MUJOCO_GL", ""),
                },
            )
        )

    _print(rows, args.json)


def _print(rows: list[dict[str, Any]], as_json: bool) -> None:
    if as_json:
        print(json.dumps(rows, indent=2))
        return
    for r in rows:
        if "steps" not in r:
            print(f"{r['name']}: {r['status']}")
            continue
        line = (
            f"{r['name']:<52} {r['status']:<9} {r['fus']:>3} FUs {r['steps']:>7} steps "
            f"{r['sim_s']:>7.1f} s sim {r['wall_s']:>6.2f} s wall {r['steps_per_s']:>7} steps/s "
            f"{r['x_realtime']:>6.1f}x real time"
        )
        if "frames" in r:
            line += (
                f"  | {r['frames']} frames; render+JPEG {r['ms_per_frame']} ms/frame back to back "
                f"({r['frames_per_wall_s']} frames/s), {r['ms_per_frame_in_run']} ms/frame within the run "
                f"(MUJOCO_GL={r['gl']})"
            )
        print(line)


if __name__ == "__main__":
    main()
