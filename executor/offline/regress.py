"""Retrieval regression: every goal × method × semantics against stored baseline task trees.

One **case** per goal of the goals file, method (``ids``, ``h1``, ``h2``, ``optimal``) and semantics
(``strict``, ``classic``). Its baseline is the task-tree JSON ``<goal>.<method>.<semantics>.json``
under the baseline directory (``recordings/baselines/`` by default); ``<goal>`` is the goal's label
as a slug, with a short digest of the whole goal when two goals share a label. A case passes when
:func:`executor.offline.diff.diff_sides` finds no semantic difference between the baseline and the tree
retrieved now (FUs, their order and objects, method, goal, executability, leaves, missing objects).

With ``--runs``, each case is also executed and recorded (seeded, so reproducible) and the run --
executed FUs, outcomes, attempts, timings, summary -- compared with ``runs/<name>`` in the same way
(:func:`executor.offline.diff.side_to_json` keeps it compact: no poses).

Baselines are machine-independent: input files (and FU sources) are recorded by file name, not by
path.
``update`` rewrites every baseline (each atomically: temporary file, then rename) and deletes the
ones of the selected methods and semantics that no case produces any more (stale).
"""

from __future__ import annotations

import hashlib
import json
import tempfile
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from executor.offline.diff import (
    DiffResult,
    Side,
    Tolerance,
    diff_sides,
    side_from_json,
    side_from_recording,
    side_from_tree,
    side_to_json,
)
from executor.read import read_mcap
from executor.record import layout as L
from executor.run_api import run
from foon.companions import load_json
from foon.errors import FoonError
from foon.fs import atomic_write_text, slug
from foon.model import FoonObject
from foon.problem import Problem, retrieve
from foon.retrieval import SEARCH_METHODS, SEMANTICS
from foon.tasktree import TaskTree

# the checkout's baselines, found from this file (not the working directory): <root>/recordings/baselines
DEFAULT_BASELINES = Path(__file__).resolve().parents[2] / "recordings" / "baselines"
SUFFIX = ".json"
RUNS_DIR = "runs"  # run baselines (``--runs``), same file names


@dataclass(frozen=True)
class Case:
    goal: FoonObject
    method: str
    semantics: str
    name: str  # baseline file name


Change = Literal[
    "same", "plan changed", "newly unreachable", "newly reachable", "new", "updated", "unchanged"
]
PLAN_KINDS = ("added", "removed", "reordered", "changed")  # the FU-level kinds of a diff


@dataclass(frozen=True)
class CaseResult:
    case: Case
    status: str  # same | different | new (no baseline) | updated | unchanged
    diff: DiffResult | None
    executable: bool

    @property
    def ok(self) -> bool:
        return self.status in ("same", "updated", "unchanged")

    @property
    def change(self) -> Change:
        """What a difference means for the goal: it became unreachable or reachable, its plan changed,
        or it stayed unreachable with other FUs or missing objects."""
        if self.status != "different" or self.diff is None:
            return self.status  # type: ignore[return-value]
        if self.diff.a.kind != "tree":
            return "run changed"
        was, now = self.diff.a.meta.get("executable"), self.diff.b.meta.get("executable")
        if was and not now:
            return "newly unreachable"
        if now and not was:
            return "newly reachable"
        return "plan changed" if now else "still unreachable"

    def plan_counts(self) -> dict[str, int]:
        """Added / removed / reordered / changed FUs (from :func:`diff_sides`; empty when the same)."""
        counts = self.diff.counts() if self.diff else {}
        return {k: counts.get(k, 0) for k in PLAN_KINDS}

    def to_dict(self) -> dict[str, Any]:
        return {
            "goal": self.case.goal.describe(),
            "method": self.case.method,
            "semantics": self.case.semantics,
            "baseline": self.case.name,
            "status": self.status,
            "change": self.change,
            "fus": self.plan_counts(),
            "executable": self.executable,
            "changes": [c.to_dict() for c in self.diff.changes] if self.diff else [],
        }


@dataclass(frozen=True)
class RegressReport:
    baseline_dir: str
    results: tuple[CaseResult, ...]
    stale: tuple[str, ...]  # baseline files no case produces (deleted when updating)
    updated: bool
    runs: tuple[CaseResult, ...] = ()  # the re-recorded runs against runs/<name> (``record``)

    @property
    def ok(self) -> bool:
        every = (*self.results, *self.runs)
        return all(r.ok for r in every) and (self.updated or not self.stale)

    def counts(self) -> dict[str, int]:
        return dict(Counter(r.status for r in self.results))

    def change_counts(self) -> dict[str, int]:
        """How many cases are the same, had their plan changed, became unreachable or reachable."""
        return dict(Counter(r.change for r in self.results))

    def run_counts(self) -> dict[str, int]:
        return dict(Counter(r.status for r in self.runs))

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "baseline_dir": self.baseline_dir,
            "ok": self.ok,
            "counts": self.counts(),
            "changes": self.change_counts(),
            "stale": list(self.stale),
            "cases": [r.to_dict() for r in self.results],
        }
        if self.runs:
            d["run_counts"] = self.run_counts()
            d["runs"] = [r.to_dict() for r in self.runs]
        return d


def cases(goals: Sequence[FoonObject], methods: Sequence[str], semantics: Sequence[str]) -> list[Case]:
    labels = Counter(g.label for g in goals)
    out = []
    for g in goals:
        stem = slug(g.label)
        if labels[g.label] > 1:
            stem += "-" + hashlib.sha256(g.describe().encode()).hexdigest()[:8]
        for m in methods:
            for s in semantics:
                out.append(Case(g, m, s, f"{stem}.{m}.{s}{SUFFIX}"))
    names = Counter(c.name for c in out)
    dup = [n for n, k in names.items() if k > 1]
    if dup:
        raise FoonError(f"the goals file lists the same goal twice ({dup[0]})")
    return out


def portable(tree: TaskTree) -> dict[str, Any]:
    """The tree's JSON with each input file (and each FU's source) named by its file name, not its
    path: the same baseline on every machine."""
    d = tree.to_json()
    d["inputs"] = [{**i, "path": Path(i["path"]).name} for i in d["inputs"]]
    for u in d["units"]:
        if "source" in u:
            path, _, line = u["source"].rpartition(":")
            u["source"] = f"{Path(path).name}:{line}"
    return d


def baseline_text(tree: TaskTree) -> str:
    return json.dumps(portable(tree), indent=2) + "\n"


def load_baseline(path: Path) -> TaskTree:
    data = load_json(path)  # a regular file, within size and nesting bounds, valid text
    return TaskTree.from_json(data, str(path))


def _selected(name: str, methods: Sequence[str], semantics: Sequence[str]) -> bool:
    """A baseline file of a method and semantics this run covers (others are left alone)."""
    parts = name[: -len(SUFFIX)].split(".")
    return len(parts) >= 3 and parts[-2] in methods and parts[-1] in semantics


def _compare(
    path: Path, text: str, now: Side, load: Callable[[Path], Side], update: bool, tol: Any
) -> tuple[str, DiffResult | None]:
    """One case against its baseline file (or the file rewritten, with ``update``)."""
    if update:
        old = path.read_text(encoding="utf-8") if path.is_file() else None
        if old == text:
            return "unchanged", None
        atomic_write_text(path, text)
        return "updated", None
    if not path.is_file():
        return "new", None
    d = diff_sides(load(path), now, tol)
    return ("same" if d.same else "different"), d


def _stale(
    root: Path, wanted: set[str], methods: Sequence[str], semantics: Sequence[str], update: bool
) -> list[str]:
    stale = sorted(
        p.name
        for p in (root.glob(f"*{SUFFIX}") if root.is_dir() else ())
        if p.name not in wanted and _selected(p.name, methods, semantics)
    )
    if update:
        for name in stale:
            (root / name).unlink()
    return stale


def _load_tree_side(path: Path) -> Side:
    return side_from_tree(load_baseline(path), str(path))


def _load_run_side(path: Path) -> Side:
    return side_from_json(load_json(path), str(path))


def regress(
    problem: Problem,
    baseline_dir: str | Path | None = None,
    *,
    methods: Sequence[str] = SEARCH_METHODS,
    semantics: Sequence[str] = SEMANTICS,
    update: bool = False,
    runs: bool = False,
    seed: int = 0,
    tolerance: Tolerance | None = None,
) -> RegressReport:
    """Retrieve every goal of ``problem.goals`` × method × semantics and compare with (or, with
    ``update``, rewrite) the baseline trees in ``baseline_dir`` (default :data:`DEFAULT_BASELINES`).

    With ``runs``, each case is also executed and recorded (MCAP, seed ``seed``) and its executed FUs,
    outcomes, attempts, timings and summary compared with ``runs/<name>`` (timings within
    ``tolerance``).
    """
    if not problem.goals:
        raise FoonError("the problem has no goals to regress (load it with a goals file)", field="goals")
    root = Path(baseline_dir) if baseline_dir is not None else DEFAULT_BASELINES
    if baseline_dir is None and not root.parent.is_dir():
        raise FoonError(
            "no checkout baselines here (an installed package): give a baseline directory",
            field="baseline_dir",
        )
    if root.exists() and not root.is_dir():
        raise FoonError("the baseline must be a directory", str(root))
    all_cases = cases(problem.goals, methods, semantics)
    # everything is computed (and every run recorded) before any baseline is compared or
    # rewritten, so an update is all or nothing: a run that fails half-way rewrites no file
    trees = [(c, retrieve(problem, c.method, c.semantics, goal=c.goal)) for c in all_cases]
    run_sides = [(c, tree, record_case(problem, tree, c.name, seed)) for c, tree in trees] if runs else []
    results: list[CaseResult] = []
    for c, tree in trees:
        status, d = _compare(
            root / c.name, baseline_text(tree), side_from_tree(tree, "now"), _load_tree_side, update, None
        )
        results.append(CaseResult(c, status, d, tree.executable))
    wanted = {c.name for c in all_cases}
    stale = _stale(root, wanted, methods, semantics, update)
    run_results: list[CaseResult] = []
    if runs:
        run_dir = root / RUNS_DIR
        for c, tree, side in run_sides:
            text = json.dumps(side_to_json(side), indent=2) + "\n"
            status, d = _compare(run_dir / c.name, text, side, _load_run_side, update, tolerance)
            run_results.append(CaseResult(c, status, d, tree.executable))
        stale += [f"{RUNS_DIR}/{n}" for n in _stale(run_dir, wanted, methods, semantics, update)]
    return RegressReport(str(root), tuple(results), tuple(stale), update, tuple(run_results))


def record_case(problem: Problem, tree: TaskTree, name: str, seed: int) -> Side:
    """The side of a fresh recorded run of ``tree`` (MCAP only, in a temporary directory)."""
    with tempfile.TemporaryDirectory() as tmp:
        result = run(tree, problem.with_goal(tree.goal), seed=seed, out=tmp, record=("mcap",))
        if result.directory is None:
            return Side(name, "recording", (), {"status": result.status, "reason": result.reason})
        return side_from_recording(read_mcap(Path(tmp) / L.RUN_MCAP), name)
