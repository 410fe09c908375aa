"""Retrieval timings: the course's 25 goals with every method, and synthetic FOONs of growing size.

Course (needs ``FOON_DATA_DIR``, default ``../shared/foon-data``): one :class:`Planner` is built
(kitchen mapped onto the FOON, indexes built: "prepare"), then each method retrieves all 25 goals.
"full" is ``Planner.retrieve`` (search, check, leaves, the :class:`TaskTree`); "search" is the
engine alone. Figures are the minimum and median of repeated runs, in milliseconds for all 25
goals. The course's target is classic ids + h1 + h2 (75 retrievals) ≤ 5 ms in total.

Synthetic FOONs (``benchmarks/synth.py``, generated and parsed untimed) of each size: the index
build ("prepare"), then per-goal times for classic h1, strict h1, strict ids and optimal over up
to ``--goals`` goals.

    python benchmarks/bench_retrieval.py                     # course + 10k, 100k, 1M units
    python benchmarks/bench_retrieval.py --sizes 10000 --json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from synth import generate, motion_rates, utensils

from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
from foon.loading import load_foon
from foon.model import FoonObject
from foon.retrieval import Planner
from foon.retrieval.engine import classic_search

REPO = Path(__file__).resolve().parents[1]
DATA_DIR = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data"))


def timed(fn: Callable[[], object], repeats: int) -> dict[str, float]:
    """min / median wall time of ``fn`` in ms (and min CPU time: steadier on a shared machine)."""
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append((time.perf_counter() - t0) * 1e3)
        cpu.append((time.process_time() - c0) * 1e3)
    return {"min_ms": min(wall), "median_ms": statistics.median(wall), "cpu_min_ms": min(cpu)}


def bench_course(repeats: int) -> dict[str, Any]:
    course = DATA_DIR / "course"
    foon = load_foon([course / "FOON.txt"])
    kitchen = load_kitchen(course / "kitchen.json")
    motions = load_motion_table(course / "motion.txt")
    tools = load_utensils(course / "utensils.txt")
    goals = load_goals(course / "goal_nodes.json")
    t0 = time.perf_counter()
    planner = Planner(foon, kitchen, motions, tools)
    prepare = (time.perf_counter() - t0) * 1e3
    for m in ("ids", "h1", "h2"):  # warm the lazy per-policy rankings
        planner.ranking(m).firsts()
    out: dict[str, Any] = {"units": len(foon.units), "goals": len(goals), "prepare_ms": prepare}
    index = planner.index
    ids = [index.obj_id[g] for g in goals]

    def classic_full() -> None:
        for m in ("ids", "h1", "h2"):
            for g in goals:
                planner.retrieve(g, m, "classic")

    def classic_search_only() -> None:
        for m in ("ids", "h1", "h2"):
            r = planner.ranking(m)
            for g in ids:
                classic_search(index, r, g, planner.kitchen_ids, frozenset())

    out["classic_ids_h1_h2_full"] = timed(classic_full, repeats)
    out["classic_ids_h1_h2_search"] = timed(classic_search_only, repeats)
    per: dict[str, Any] = {}
    for semantics in ("classic", "strict"):
        for method in ("ids", "h1", "h2"):
            trees = [planner.retrieve(g, method, semantics) for g in goals]
            per[f"{semantics} {method}"] = {
                **timed(lambda m=method, s=semantics: [planner.retrieve(g, m, s) for g in goals], repeats),
                "executable": sum(t.check.ok for t in trees),
            }
    for objective in ("rate", "steps"):
        trees = [planner.retrieve(g, "optimal", objective=objective) for g in goals]
        per[f"optimal {objective}"] = {
            **timed(
                lambda o=objective: [planner.retrieve(g, "optimal", objective=o) for g in goals],
                max(1, repeats // 10),
            ),
            "executable": sum(t.check.ok for t in trees),
        }
    out["per_method_25_goals"] = per
    return out


def bench_synthetic(n: int, n_goals: int, repeats: int) -> dict[str, Any]:
    text, kitchen_d, goals_d = generate(n, seed=1)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "foon.txt"
        path.write_text(text)
        del text
        foon = load_foon([path])
    kitchen = [FoonObject.from_dict(d) for d in kitchen_d]
    goals = [FoonObject.from_dict(d) for d in goals_d][:n_goals]
    t0 = time.perf_counter()
    planner = Planner(foon, kitchen, motion_rates(), utensils())
    prepare = (time.perf_counter() - t0) * 1e3
    out: dict[str, Any] = {"units": len(foon.units), "goals_timed": len(goals), "prepare_ms": prepare}
    for label, method, semantics in (
        ("classic h1", "h1", "classic"),
        ("strict h1", "h1", "strict"),
        ("strict ids", "ids", "strict"),
        ("optimal", "optimal", "strict"),
    ):
        reps = repeats if method != "optimal" else 1
        trees = [planner.retrieve(g, method, semantics) for g in goals]  # also warms lazy caches
        t = timed(lambda m=method, s=semantics: [planner.retrieve(g, m, s) for g in goals], reps)
        out[label] = {
            "per_goal_ms": t["min_ms"] / max(1, len(goals)),
            "executable": sum(tr.check.ok for tr in trees),
            "mean_tree_size": statistics.mean(len(tr.units) for tr in trees) if trees else 0,
        }
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n", 1)[0])
    p.add_argument("--sizes", type=int, nargs="*", default=[10_000, 100_000, 1_000_000])
    p.add_argument("--repeats", type=int, default=30)
    p.add_argument("--goals", type=int, default=25, help="goals timed per synthetic FOON")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    result: dict[str, Any] = {}
    if (DATA_DIR / "course" / "FOON.txt").is_file():
        result["course"] = bench_course(args.repeats)
    result["synthetic"] = {
        str(n): bench_synthetic(n, args.goals, max(1, args.repeats // 10)) for n in args.sizes
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    c = result.get("course")
    if c:
        full, search = c["classic_ids_h1_h2_full"], c["classic_ids_h1_h2_search"]
        print(f"course FOON: {c['units']} units, {c['goals']} goals, prepared in {c['prepare_ms']:.1f} ms")
        print(
            f"  classic ids+h1+h2, 75 retrievals: full {full['min_ms']:.2f} ms"
            f" (median {full['median_ms']:.2f}, cpu {full['cpu_min_ms']:.2f}),"
            f" search only {search['min_ms']:.2f} ms   [target <= 5 ms]"
        )
        for name, t in c["per_method_25_goals"].items():
            print(
                f"  {name:<14} 25 goals: {t['min_ms']:8.2f} ms (median {t['median_ms']:.2f})"
                f"  executable {t['executable']}/25"
            )
    for n, s in result["synthetic"].items():
        print(f"synthetic {int(n):>9,} units: prepare {s['prepare_ms']:9.1f} ms", end="")
        for name in ("classic h1", "strict h1", "strict ids", "optimal"):
            t = s[name]
            print(f" | {name} {t['per_goal_ms']:.2f} ms/goal", end="")
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
