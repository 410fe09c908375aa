"""Where a run's CPU goes: MuJoCo's step against the Python around it, per run, recording off and on.

Usage::

    python benchmarks/bench_cpu.py [--part course,official] [--method h1] [--limit N] [--only GLOBS]
        [--record off,on] [--no-profile] [--json]

Cases: the strict-reachable course goals (``$FOON_DATA_DIR/course``, every goal of its goals file whose
plan by ``--method`` is executable) and the official subgraphs run as recipes (``official/*.txt``,
``foon.load_problem(FILE)``: goal and kitchen derived from the file, :mod:`foon.recipe`; on code
without ``foon.recipe`` the same derivation is loaded from this checkout's ``foon/recipe.py``). Each
run: seed 0, ``success="always"``, no retries, no replans. ``--limit N`` keeps N cases of each part,
evenly spread over the sorted list; ``--only`` keeps cases whose name matches a glob (comma-separated).

How attribution works. Each case runs once per ``--record`` mode with timing shims installed by this
script (the simulator is not modified): ``mujoco.mj_step`` and ``mujoco.mj_forward`` are replaced by
wrappers that add the main thread's CPU time (``time.thread_time_ns``) spent inside the call; with
recording on, each sink's ``handle`` and ``close`` are wrapped likewise (Rerun, MCAP, summary). The
whole run (``execute_with`` plus the session's ``finish``) is timed in main-thread CPU and in process
CPU; process minus main thread is the CPU of other threads (Rerun's writer), counted as a sink cost
(``bg``). ``mj%`` is MuJoCo's share of the process CPU; the remainder, less the sinks, is split over
the run loop's parts in proportion to one more run, recording off, under :mod:`cProfile`: each
function's self time goes to its module's part (``loop``: the run loop and the driver's ``advance``;
``ctrl``: the driver's moves (``move_to``: the per-step minimum-jerk set-point, and its own
stepping loop), the primitives and motion families; ``chk``: checks, the per-step monitors
(``watch``, ``integrate``), success model and world state; ``evt``: events and pose sampling;
``scn``: scene building and lookup; ``mjo``: MuJoCo's other calls, compiling the scene among them;
``oth``: anything else of the project); time in a
library function (numpy, the standard library) goes to the parts of its callers, in proportion to
their cumulative time through it. The profiled run also gives the top non-MuJoCo functions by self
time. cProfile slows the Python part, so only its proportions are used, never its totals; its
per-call cost lands on the caller, so a function making many small calls (``move_to``) is
somewhat overstated against one making few.

The shims' own cost: each wrapped call costs two CPU-clock reads (a system call each) and a Python
call. Before the runs it is measured on a no-op C function (``mujoco.mju_zero3``), wrapped against
bare: ``shim_ns_per_call`` is what a call costs more, ``shim_ns_inside`` the part of it the shim
counts as the call's own. Every share is corrected: the run's CPU less ``calls × cost``, MuJoCo's
and the sinks' less ``calls × inside``. ``shim_share`` (JSON; its median is printed) is the cost
before correction, as a share of the shimmed run's CPU (2-3 µs a call on the busy project machine,
1.6 µs of it inside: 5-8 % of a run).
"""

from __future__ import annotations

import argparse
import cProfile
import dataclasses
import fnmatch
import importlib.util
import json
import os
import pstats
import statistics
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

REPO = Path(__file__).resolve().parents[1]
DATA_DIR = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data"))

Part = Literal["course", "official"]
Mode = Literal["off", "on"]
PARTS = ("loop", "ctrl", "chk", "evt", "scn", "mjo", "oth")
#: module path prefixes (relative to the repository, "/"-separated) -> part; first match wins
MODULE_PARTS: tuple[tuple[str, str], ...] = (
    ("executor/run_loop.py", "loop"),
    ("executor/run_api.py", "loop"),
    ("executor/motion/checks.py", "chk"),
    ("executor/motion/calibration", "chk"),
    ("executor/success.py", "chk"),
    ("executor/world.py", "chk"),
    ("executor/defects.py", "chk"),
    ("executor/motion/", "ctrl"),
    ("executor/events.py", "evt"),
    ("executor/sampling.py", "evt"),
    ("executor/record/", "evt"),
    ("executor/scene/", "scn"),
    ("executor/", "oth"),
    ("foon/", "oth"),
)
MUJOCO = "mj"
#: functions whose part is not their module's: the driver's stepping loop, the per-step monitors
FUNC_PARTS: dict[tuple[str, str], str] = {
    ("executor/motion/driver.py", "advance"): "loop",
    ("executor/motion/driver.py", "dwell"): "loop",
    ("executor/motion/tooling.py", "watch"): "chk",
    ("executor/motion/appliance.py", "integrate"): "chk",
}


@dataclass(frozen=True)
class Case:
    part: Part
    name: str
    problem: Any
    tree: Any


# -- cases -------------------------------------------------------------------------------------------
def spread(items: list[Any], limit: int | None) -> list[Any]:
    """``limit`` items evenly spread over ``items`` (all of them without a limit)."""
    if limit is None or limit >= len(items):
        return items
    if limit <= 0:
        return []
    step = len(items) / limit
    return [items[int(i * step)] for i in range(limit)]


def matches(name: str, only: list[str]) -> bool:
    return not only or any(fnmatch.fnmatch(name, p) for p in only)


def course_cases(course: Path, method: str, limit: int | None, only: list[str]) -> list[Case]:
    import foon

    problem = foon.load_problem(
        course / "FOON.txt",
        goals=course / "goal_nodes.json",
        kitchen=course / "kitchen.json",
        motions=course / "motion.txt",
        utensils=course / "utensils.txt",
    )
    cases = []
    for g in problem.goals:
        p = problem.with_goal(g)
        tree = foon.retrieve(p, method, "strict")
        if tree.executable and tree.units and matches(g.label, only):
            cases.append(Case("course", g.label, p, tree))
    return spread(cases, limit)


def _recipe_module() -> Any:
    """This checkout's ``foon/recipe.py``, loaded by path on the model of the code under test."""
    spec = importlib.util.spec_from_file_location("bench_cpu_recipe", REPO / "foon" / "recipe.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


def recipe_problem(path: Path) -> Any:
    """``foon.load_problem(path)`` where that derives a recipe's goal and kitchen (a Problem with a
    ``recipe``); on older code, the same derivation by hand (this checkout's :mod:`foon.recipe`)."""
    import foon
    from foon.problem import Problem

    if "recipe" in {f.name for f in dataclasses.fields(Problem)}:
        return foon.load_problem(path)
    universal = foon.load(path)
    r = _recipe_module().recipe_of(universal)
    return Problem(universal, r.goal, r.kitchen, None, frozenset(), ())


def official_cases(official: Path, method: str, limit: int | None, only: list[str]) -> list[Case]:
    import foon

    files = [f for f in sorted(official.glob("*.txt")) if matches(f.stem, only)]
    cases = []
    for f in spread(files, limit):
        problem = recipe_problem(f)
        tree = foon.retrieve(problem, method, "strict")
        if tree.executable and tree.units:
            cases.append(Case("official", f.stem, problem, tree))
    return cases


# -- timing shims -------------------------------------------------------------------------------------
class Shim:
    """Adds the main thread's CPU time spent inside ``fn`` to ``ns`` and counts its calls."""

    def __init__(self, fn: Callable[..., Any]) -> None:
        self.fn = fn
        self.ns = 0
        self.calls = 0

    def wrapper(self) -> Callable[..., Any]:
        fn, clock = self.fn, time.thread_time_ns

        def timed(*args: Any, **kwargs: Any) -> Any:
            t = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                self.ns += clock() - t
                self.calls += 1

        return timed


@contextmanager
def mujoco_shims() -> Iterator[dict[str, Shim]]:
    import mujoco

    shims = {name: Shim(getattr(mujoco, name)) for name in ("mj_step", "mj_forward")}
    for name, s in shims.items():
        setattr(mujoco, name, s.wrapper())
    try:
        yield shims
    finally:
        for name, s in shims.items():
            setattr(mujoco, name, s.fn)


def shim_sinks(sinks: list[Any]) -> dict[str, Shim]:
    """Wrap each sink's ``handle`` and ``close`` (on the instance); one shim per sink class."""
    out: dict[str, Shim] = {}
    for sink in sinks:
        name = type(sink).__name__
        for method in ("handle", "close"):
            s = Shim(getattr(sink, method))
            out[f"{name}.{method}"] = s
            setattr(sink, method, s.wrapper())
    return out


def shim_cost_ns(n: int = 100_000) -> tuple[float, float]:
    """(CPU ns a shim adds to one call, CPU ns of it that the shim counts as the call's own), on a
    no-op C function, best of 5: the second is what leaks into a wrapped function's share."""
    import mujoco
    import numpy as np

    fn, v = mujoco.mju_zero3, np.zeros(3)

    def per(f: Callable[..., Any]) -> float:
        t = time.thread_time_ns()
        for _ in range(n):
            f(v)
        return (time.thread_time_ns() - t) / n

    costs, inside = [], []
    for _ in range(5):
        shim = Shim(fn)
        costs.append(per(shim.wrapper()) - per(fn))
        inside.append(shim.ns / n)
    return max(0.0, min(costs)), min(inside)


# -- one run ------------------------------------------------------------------------------------------
def config() -> Any:
    from executor.result import RunConfig

    return RunConfig(seed=0, success="always", max_retries=0, max_replans=0)


def measure(case: Case, mode: Mode, tmp: Path) -> dict[str, Any]:
    """One run with the shims: CPU (process, main thread), MuJoCo's and each sink's CPU, steps."""
    from executor.record.session import RecordingSession
    from executor.run_api import execute_with

    cfg = config()
    session = RecordingSession(tmp / f"{case.part}-{mode}", run_id="bench") if mode == "on" else None
    sinks = shim_sinks(session.sinks) if session is not None else {}
    with mujoco_shims() as mj:
        w, p, t = time.perf_counter_ns(), time.process_time_ns(), time.thread_time_ns()
        result = execute_with(case.tree, case.problem, cfg, session.sinks if session else [], "bench")
        if session is not None:
            session.finish()
        thread_ns = time.thread_time_ns() - t
        proc_ns, wall_ns = time.process_time_ns() - p, time.perf_counter_ns() - w
    return {
        "case": case.name,
        "part": case.part,
        "record": mode,
        "status": result.status,
        "steps": result.steps,
        "sim_s": round(result.sim_s, 3),
        "wall_ns": wall_ns,
        "cpu_ns": proc_ns,
        "thread_ns": thread_ns,
        "mj_step_ns": mj["mj_step"].ns,
        "mj_forward_ns": mj["mj_forward"].ns,
        "mj_calls": sum(s.calls for s in mj.values()),
        "sink_calls": sum(s.calls for s in sinks.values()),
        "sinks_ns": {k: s.ns for k, s in sinks.items()},
    }


# -- attribution by cProfile ------------------------------------------------------------------------
FuncKey = tuple[str, int, str]


def part_of(key: FuncKey) -> str | None:
    """The part a function belongs to, ``mj`` for MuJoCo, None for a library function; a function of
    :data:`FUNC_PARTS` is its own part, anything else its module's (:data:`MODULE_PARTS`)."""
    filename, _, func = key
    for (module, name), part in FUNC_PARTS.items():
        if func == name and filename.replace("\\", "/").endswith(module):
            return part
    if "mujoco" in func or filename.replace("\\", "/").split("/site-packages/")[-1].startswith("mujoco"):
        return MUJOCO if func.endswith(("mj_step>", "mj_forward>")) else "mjo"
    path = filename.replace("\\", "/")
    for prefix, part in MODULE_PARTS:
        if f"/{prefix}" in path or path.startswith(prefix):
            return part
    return None


def attribute(stats: dict[FuncKey, Any]) -> dict[str, float]:
    """Self time (s) per part; a library function's self time goes to its callers' parts, split by
    their cumulative time through it (recursively, cycles to ``oth``)."""
    memo: dict[FuncKey, dict[str, float]] = {}

    def shares(key: FuncKey, seen: frozenset[FuncKey]) -> dict[str, float]:
        if key in memo:
            return memo[key]
        part = part_of(key)
        if part is not None:
            return {part: 1.0}
        callers = stats.get(key, (0, 0, 0.0, 0.0, {}))[4]
        weights = {c: v[3] for c, v in callers.items() if c not in seen}
        total = sum(weights.values())
        if total <= 0:
            out = {"oth": 1.0}
        else:
            out = defaultdict(float)
            for c, wt in weights.items():
                for p, f in shares(c, seen | {key}).items():
                    out[p] += f * wt / total
            out = dict(out)
        memo[key] = out
        return out

    parts: dict[str, float] = defaultdict(float)
    for key, (_, _, tt, _, _) in stats.items():
        for p, f in shares(key, frozenset()).items():
            parts[p] += tt * f
    return dict(parts)


def top_functions(stats: dict[FuncKey, Any], n: int) -> list[tuple[str, float]]:
    """The ``n`` non-MuJoCo functions of most self time (s), named ``file:line(func)``."""
    rows = []
    for key, (_, _, tt, _, _) in stats.items():
        if part_of(key) != MUJOCO:
            rows.append((_short(key), tt))
    return sorted(rows, key=lambda r: -r[1])[:n]


def _short(key: FuncKey) -> str:
    filename, line, func = key
    path = filename.replace("\\", "/")
    for root in ("/executor/", "/foon/", "/site-packages/", "/lib/python"):
        if root in path:
            path = root.strip("/") + "/" + path.split(root, 1)[1]
            break
    return f"{path}:{line}({func})" if line else func


def profile(case: Case) -> dict[FuncKey, Any]:
    from executor.run_api import execute_with

    prof = cProfile.Profile()
    prof.enable()
    try:
        execute_with(case.tree, case.problem, config(), [], "bench")
    finally:
        prof.disable()
    return pstats.Stats(prof).stats  # type: ignore[attr-defined]


# -- the table ----------------------------------------------------------------------------------------
def build_row(m: dict[str, Any], parts_s: dict[str, float], shim: tuple[float, float]) -> dict[str, Any]:
    """One table row from a shimmed run ``m``, its profile's self time per part ``parts_s`` (empty:
    not profiled) and the shim's cost ``(added, counted inside)`` ns per call: the share of the run's
    process CPU in MuJoCo, in each part of the rest, in the sinks, with the shims' cost taken out."""
    cost, inside = shim
    calls = m["mj_calls"] + m["sink_calls"]
    cpu = max(1.0, m["cpu_ns"] - cost * calls)  # the run without its shims
    mj = max(0.0, m["mj_step_ns"] + m["mj_forward_ns"] - inside * m["mj_calls"])
    bg = max(0, m["cpu_ns"] - m["thread_ns"])  # other threads: Rerun's writer
    sinks = max(0.0, sum(m["sinks_ns"].values()) - inside * m["sink_calls"])
    sinks += bg if m["record"] == "on" else 0
    rest = max(0.0, cpu - mj - sinks)
    total = sum(parts_s.get(p, 0.0) for p in PARTS)
    split = {p: parts_s.get(p, 0.0) / total * rest / cpu for p in PARTS} if total > 0 else {}
    return {
        "case": m["case"],
        "part": m["part"],
        "record": m["record"],
        "status": m["status"],
        "steps": m["steps"],
        "sim_s": m["sim_s"],
        "cpu_s": round(cpu / 1e9, 3),
        "wall_s": round(m["wall_ns"] / 1e9, 3),
        "steps_per_cpu_s": round(m["steps"] / (cpu / 1e9)),
        "x_realtime_cpu": round(m["sim_s"] / (cpu / 1e9), 1),
        "mj_share": mj / cpu,
        "mj_step_share": max(0.0, m["mj_step_ns"] - inside * m["mj_calls"]) / cpu,
        "rest_share": rest / cpu,
        "parts": split,
        "sink_share": sinks / cpu,
        "sinks": {**{k: v / cpu for k, v in m["sinks_ns"].items()}, **({"bg": bg / cpu} if sinks else {})},
        "shim_share": cost * calls / m["cpu_ns"] if m["cpu_ns"] else 0.0,
    }


HEADER = f"{'case':<16} {'rec':<3} {'kst/s':>5} {'cpu s':>6} {'mj%':>5}" + "".join(
    f" {p:>4}" for p in (*PARTS, "sink")
)


def table_lines(rows: list[dict[str, Any]]) -> list[str]:
    """The per-run table (80 columns): thousand steps per CPU second, CPU, shares in percent."""
    lines = [HEADER, "-" * len(HEADER)]
    for r in rows:
        parts = [_pct(r["parts"][p]) if r["parts"] else "-" for p in PARTS]
        cells = [*parts, _pct(r["sink_share"])]
        lines.append(
            f"{r['case'][:16]:<16} {r['record']:<3} {r['steps_per_cpu_s'] / 1e3:>5.1f} {r['cpu_s']:>6.1f} "
            f"{r['mj_share'] * 100:>5.1f}" + "".join(f" {c:>4}" for c in cells)
        )
    return lines


def _pct(x: float) -> str:
    return f"{x * 100:.0f}"


def summary_lines(rows: list[dict[str, Any]]) -> list[str]:
    """Per part and recording mode: median MuJoCo share, steps per CPU second; recording's cost."""
    out = []
    for part in ("course", "official"):
        for mode in ("off", "on"):
            rs = [r for r in rows if r["part"] == part and r["record"] == mode]
            if rs:
                mj = statistics.median(r["mj_share"] for r in rs)
                sps = statistics.median(r["steps_per_cpu_s"] for r in rs)
                lo = min(r["mj_share"] for r in rs)
                out.append(
                    f"{part:<8} {mode:<3} {len(rs):>3} runs: MuJoCo {mj:.1%} median, {lo:.1%} lowest; "
                    f"{sps / 1e3:.1f}k steps/CPU s"
                )
        off = {r["case"]: r for r in rows if r["part"] == part and r["record"] == "off"}
        pairs = [
            r["cpu_s"] / off[r["case"]]["cpu_s"] - 1
            for r in rows
            if r["part"] == part and r["record"] == "on" and r["case"] in off
        ]
        if pairs:
            out.append(f"{part:<8} recording on vs off: CPU {statistics.median(pairs):+.1%} (paired median)")
    if rows:
        shim = statistics.median(r["shim_share"] for r in rows)
        out.append(f"shims' own cost (taken out above): median {shim:.1%} of a shimmed run's CPU")
    return out


def top_lines(top: dict[str, float], n: int = 10) -> list[str]:
    """The functions of most self time outside MuJoCo, summed over the profiled runs."""
    total = sum(top.values()) or 1.0
    best = sorted(top.items(), key=lambda kv: -kv[1])[:n]
    lines = [f"top {n} non-MuJoCo functions (self time under cProfile, share of non-MuJoCo):"]
    lines += [f"{v / total:>6.1%} {v:>7.2f} s  {name[-62:]}" for name, v in best]
    return lines


# -- main ---------------------------------------------------------------------------------------------
def run_cases(
    cases: list[Case], modes: list[Mode], profiled: bool
) -> tuple[list[dict[str, Any]], dict[str, float]]:
    shim_ns = shim_cost_ns()
    rows: list[dict[str, Any]] = []
    top: dict[str, float] = defaultdict(float)
    with tempfile.TemporaryDirectory() as tmp:
        for k, case in enumerate(cases, 1):
            parts: dict[str, float] = {}
            if profiled:
                stats = profile(case)
                parts = attribute(stats)
                for name, tt in top_functions(stats, 40):
                    top[name] += tt
            for mode in modes:
                m = measure(case, mode, Path(tmp) / str(k))
                rows.append(build_row(m, parts, shim_ns))
                r = rows[-1]
                print(
                    f"{k:>3}/{len(cases)} {case.part} {case.name[:32]:<32} rec {mode}: "
                    f"{r['cpu_s']:.1f} s CPU, MuJoCo {r['mj_share']:.1%}",
                    file=sys.stderr,
                    flush=True,
                )
    return rows, {
        "shim_ns_per_call": shim_ns[0],
        "shim_ns_inside": shim_ns[1],
        **{f"top:{k}": v for k, v in top.items()},
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("--data", type=Path, default=DATA_DIR, help="the data directory (course/, official/)")
    ap.add_argument("--part", default="course,official", help="course, official or both (default)")
    ap.add_argument("--method", default="h1", help="retrieval method (default h1)")
    ap.add_argument("--limit", type=int, help="N cases of each part, evenly spread")
    ap.add_argument("--only", default="", help="globs of case names (goal labels, recipe files)")
    ap.add_argument("--record", default="off,on", help="recording modes: off, on or both (default)")
    ap.add_argument("--no-profile", action="store_true", help="no cProfile run: MuJoCo and sinks only")
    ap.add_argument("--json", action="store_true", help="print every run as JSON")
    ap.add_argument("--out", type=Path, help="also write the JSON to this file")
    args = ap.parse_args(argv)
    parts = [p for p in args.part.split(",") if p]
    modes = [m for m in args.record.split(",") if m]
    if not set(parts) <= {"course", "official"} or not set(modes) <= {"off", "on"} or not modes:
        print("bench_cpu: --part takes course,official and --record off,on", file=sys.stderr)
        return 2
    only = [p for p in args.only.split(",") if p]
    cases: list[Case] = []
    if "course" in parts:
        cases += course_cases(args.data / "course", args.method, args.limit, only)
    if "official" in parts:
        cases += official_cases(args.data / "official", args.method, args.limit, only)
    if not cases:
        print(f"bench_cpu: no cases in {args.data} (set FOON_DATA_DIR or --data)", file=sys.stderr)
        return 2
    rows, extra = run_cases(cases, modes, not args.no_profile)  # type: ignore[arg-type]
    top = {k[4:]: v for k, v in extra.items() if k.startswith("top:")}
    keys = ("shim_ns_per_call", "shim_ns_inside")
    doc = {"method": args.method, **{k: extra[k] for k in keys}, "runs": rows}
    text = json.dumps({**doc, "top": sorted(top.items(), key=lambda kv: -kv[1])[:20]}, indent=1)
    if args.out is not None:
        args.out.write_text(text + "\n")
    if args.json:
        print(text)
        return 0
    print("\n".join(table_lines(rows)))
    print("\n".join(summary_lines(rows)))
    print(
        f"shim: {extra['shim_ns_per_call']:.0f} ns CPU a call, {extra['shim_ns_inside']:.0f} ns of it "
        "inside the timed call"
    )
    if top:
        print("\n".join(top_lines(top)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
