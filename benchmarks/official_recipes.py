"""Every official subgraph run as the recipe it is, unperturbed: how many succeed, and why the rest fail.

Usage::

    python benchmarks/official_recipes.py [DIR] [--workers 2] [--method h1] [--only 0008,ACT-*]
        [--skip 0082] [--journal FILE.jsonl] [--json]

``DIR``: the lab's subgraphs (default ``$FOON_DATA_DIR/official``, else ``../shared/foon-data/official``).
Each file is loaded as a recipe (``foon.load_problem(file)``: goal its final product, kitchen every input
no earlier unit makes, :mod:`foon.recipe`), its plan retrieved (``--method``, strict), and run with
physics only: ``--success always``, no retries, no replans, seed 0, nothing recorded. The table counts
the runs by outcome and cause (:func:`executor.defects.cause_of`): success; physics failure by the
motion family of the failing step; plan defect by its code; not run (unreachable, aborted); error (an
exception: a bug, with its message). ``--json`` prints every run and the counts instead.
``--journal`` appends each run's record to a JSON-lines file as it finishes, so an interrupted
sweep keeps what it measured; ``--skip`` leaves out files matching its globs.

Runs are spread over ``--workers`` spawned processes (each case is one file: the slowest take about
two minutes of wall time on a busy 2-core machine); progress goes to stderr, one line a run.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import sys
import textwrap
import time
from collections import Counter
from collections.abc import Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
DATA_DIR = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data"))


def run_one(path: str, method: str) -> dict[str, Any]:
    """One recipe: its goal, plan and unperturbed run, as a JSON-ready record (never raises)."""
    t0 = time.perf_counter()
    rec: dict[str, Any] = {"file": Path(path).name}
    try:
        import executor
        import foon
        from executor.defects import cause_of

        problem = foon.load_problem(path)
        assert problem.recipe is not None
        rec.update(goal=problem.goal.label if problem.goal else "", rule=problem.recipe.rule)
        tree = foon.retrieve(problem, method, "strict")
        config = executor.RunConfig(seed=0, success="always", max_retries=0, max_replans=0)
        r = executor.run(tree, problem, config=config)
        outcome, cause = cause_of(r)
        failed = next((f for f in reversed(r.fus) if f.outcome != "succeeded"), None)
        rec.update(
            outcome=outcome,
            cause=cause,
            status=r.status,
            reason=r.reason,
            plan=len(tree.units),
            fus=r.fus_executed,
            sim_s=round(r.sim_s, 3),
            failed=None if failed is None else _fu(failed),
        )
    except Exception as e:  # a bug: counted, named, and the other runs go on
        rec.update(outcome="error", cause=type(e).__name__, reason=str(e)[:500])
    rec["wall_s"] = round(time.perf_counter() - t0, 2)
    return rec


def _fu(f: Any) -> dict[str, Any]:
    return {
        "index": f.index,
        "motion": f.motion,
        "family": f.family,
        "why": f.why,
        "defect": f.defect,
    }


def run_all(
    files: list[Path], method: str, workers: int, journal: Path | None = None
) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    ctx = multiprocessing.get_context("spawn")  # no state forked from this process
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        # the longest recipes first (by size), so that no long run is left alone at the end
        longest = sorted(files, key=lambda f: -f.stat().st_size)
        futures = [pool.submit(run_one, str(f), method) for f in longest]
        for n, fut in enumerate(as_completed(futures), 1):
            rec = fut.result()
            out.append(rec)
            if journal is not None:
                with journal.open("a", encoding="utf-8") as j:
                    j.write(json.dumps(rec) + "\n")
            cause = f" ({rec['cause']})" if rec.get("cause") else ""
            print(
                f"{n:>4}/{len(files)} {rec['file'][:44]:<44} {rec['outcome']}{cause} {rec['wall_s']:.0f} s",
                file=sys.stderr,
                flush=True,
            )
    return sorted(out, key=lambda r: r["file"])


def counts(records: Iterable[dict[str, Any]]) -> dict[str, Any]:
    """Runs per outcome, and per (outcome, cause)."""
    recs = list(records)
    by_outcome = Counter(r["outcome"] for r in recs)
    by_cause = Counter((r["outcome"], r.get("cause", "")) for r in recs)
    return {
        "runs": len(recs),
        "by_outcome": dict(sorted(by_outcome.items())),
        "by_cause": [{"outcome": o, "cause": c, "runs": n} for (o, c), n in sorted(by_cause.items())],
    }


def short(name: str) -> str:
    """A recipe's id: ``0008`` of ``0008-buckeye_candy…``, ``ACT-0003`` of ``ACT-0003-blueberry…``."""
    parts = name.split("-")
    return parts[0] if parts[0].isdigit() else "-".join(parts[:2])


def print_table(records: list[dict[str, Any]], wall_s: float, workers: int) -> None:
    """Runs by outcome and cause (80 columns), the ids of the failed recipes under each cause."""
    c = counts(records)
    total = c["runs"] or 1
    print(f"{'outcome':<14} {'cause':<28} {'runs':>5} {'share':>7}")
    print("-" * 57)
    for row in c["by_cause"]:
        key = (row["outcome"], row["cause"])
        print(f"{row['outcome']:<14} {row['cause'] or '-':<28} {row['runs']:>5} {row['runs'] / total:>7.1%}")
        if row["outcome"] != "success":
            ids = [short(r["file"]) for r in records if (r["outcome"], r.get("cause", "")) == key]
            for line in textwrap.wrap(" ".join(ids), 76):
                print(f"    {line}")
    print("-" * 57)
    for o, n in c["by_outcome"].items():
        print(f"{o:<43} {n:>5} {n / total:>7.1%}")
    print(f"{c['runs']} recipes, {wall_s:.0f} s wall on {workers} workers")


def _matching(folder: Path, globs: str) -> list[Path]:
    patterns = [p if p.endswith(".txt") else p.rstrip("*") + "*.txt" for p in globs.split(",") if p]
    return [f for p in patterns for f in folder.glob(p)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("dir", nargs="?", type=Path, default=DATA_DIR / "official", help="the subgraph files")
    ap.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    ap.add_argument("--method", default="h1", help="retrieval method (default h1, as foon run)")
    ap.add_argument("--only", default="*", help="globs of the files to run, comma-separated (default *)")
    ap.add_argument("--skip", default="", help="globs of files to leave out, comma-separated")
    ap.add_argument("--journal", type=Path, help="append each run's record to this JSON-lines file")
    ap.add_argument("--json", action="store_true", help="print every run and the counts as JSON")
    args = ap.parse_args(argv)
    files = sorted(set(_matching(args.dir, args.only)) - set(_matching(args.dir, args.skip)))
    if not files:
        print(f"official_recipes: no {args.only} files in {args.dir} (set FOON_DATA_DIR)", file=sys.stderr)
        return 2
    if args.workers < 1:
        print("official_recipes: --workers must be 1 or more", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    records = run_all(files, args.method, args.workers, args.journal)
    wall = time.perf_counter() - t0
    if args.json:
        doc = {"method": args.method, "workers": args.workers, "wall_s": round(wall, 1), **counts(records)}
        print(json.dumps({**doc, "recipes": records}, indent=1))
    else:
        print_table(records, wall, args.workers)
    return 0


if __name__ == "__main__":
    sys.exit(main())
