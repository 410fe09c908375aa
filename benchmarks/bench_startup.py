"""Whole-process figures a user feels: ``foon retrieve`` from process start to exit.

1. **Course start-up** (needs ``FOON_DATA_DIR``, default ``../shared/foon-data``): ``foon retrieve``
   of the 25 course goals (h1, classic, ``--format json`` to /dev/null), run ``--repeats`` times
   as a fresh process; CPU (user + sys of the child, from ``wait4``) and wall time, min and
   median. Interleaved with it, the same work as a plain script (``benchmarks/plain_retrieve.py``,
   standard library only: the floor the tool is held to; both choose the same units for every
   goal, which is asserted first) and ``python -c pass`` (the interpreter's own floor).
2. **Large FOON** (``--sizes N …``, default none): a synthetic FOON of N units
   (``benchmarks/synth.py``, generated untimed into a temporary directory), then one whole
   process ``foon retrieve FILE --kitchen K --goal G`` (h1, classic): load + index to the first
   answer. Wall, CPU and peak RSS of the child, ``--large-repeats`` times. With ``--baseline
   CHECKOUT`` (another checkout, e.g. ``git worktree add ../old COMMIT``), that checkout's
   ``foon_cli`` (through ``PYTHONPATH``) is run after each run of this one, on the same files, and
   the CPU ratio is given pair by pair: a before/after that holds when the machine's speed drifts
   (on this shared 2-core host the same build's 1M figure ranged over 14-21 s within an hour).

Children run from the temporary directory, so that ``-m foon_cli`` is never taken from the
working directory.

    python benchmarks/bench_startup.py                      # course start-up
    python benchmarks/bench_startup.py --sizes 1000000      # + load and first answer at 1M units
    python benchmarks/bench_startup.py --skip-course --sizes 1000000 --large-repeats 3 --baseline ../old
    python benchmarks/bench_startup.py --json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

REPO = Path(__file__).resolve().parents[1]


# A user's Python caches bytecode; a shell with PYTHONDONTWRITEBYTECODE set would time the compiler
# (about 60 ms of the course start-up) instead of the tool.
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def child(cmd: list[str], env: dict[str, str] = ENV) -> dict[str, float]:
    """Run ``cmd`` to completion (from a neutral directory, so that ``-m foon_cli`` is not taken
    from the working directory); its wall time, CPU time and peak RSS (MB)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=tempfile.gettempdir()
    )
    _, status, ru = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode() if proc.stderr else ""
    if proc.returncode not in (0, 1):  # 1: some goal is not executable, which is a result
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}): {err}")
    return {"wall_s": wall, "cpu_s": ru.ru_utime + ru.ru_stime, "rss_mb": ru.ru_maxrss / 1024}


def summary(runs: list[dict[str, float]]) -> dict[str, float]:
    out: dict[str, float] = {}
    for key in ("cpu_s", "wall_s"):
        vals = [r[key] for r in runs]
        out[f"{key}_min"] = min(vals)
        out[f"{key}_median"] = statistics.median(vals)
    out["rss_mb_max"] = max(r["rss_mb"] for r in runs)
    return out


def retrieve_cmd(d: Path, foon: str, kitchen: str, goals: str, motions: str, utensils: str) -> list[str]:
    """``foon retrieve`` of the files in ``d``: h1, classic, ``--format json`` (its last two words)."""
    files = ["--kitchen", kitchen, "--goals", goals, "--motions", motions, "--utensils", utensils]
    args = [str(d / a) if i % 2 else a for i, a in enumerate(files)]
    return [sys.executable, "-m", "foon_cli", "retrieve", str(d / foon), *args,
            "--method", "h1", "--semantics", "classic", "--format", "json"]  # fmt: skip


def bench_course(repeats: int) -> dict[str, Any] | None:
    data = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data")) / "course"
    if not (data / "FOON.txt").is_file():
        print(f"course data not found under {data}: skipped", file=sys.stderr)
        return None
    cmd = retrieve_cmd(data, "FOON.txt", "kitchen.json", "goal_nodes.json", "motion.txt", "utensils.txt")
    plain = [sys.executable, str(REPO / "benchmarks" / "plain_retrieve.py"), str(data)]
    same_trees(cmd, plain)  # also warms the file cache and the bytecode
    cmds = {"retrieve_25_goals": cmd, "plain_script": plain, "python_floor": [sys.executable, "-c", "pass"]}
    runs: dict[str, list[dict[str, float]]] = {k: [] for k in cmds}
    for _ in range(repeats):  # interleaved, so that all three see the same machine
        for k, c in cmds.items():
            runs[k].append(child(c))
    return {**{k: summary(v) for k, v in runs.items()}, "repeats": repeats}


def same_trees(cmd: list[str], plain: list[str]) -> None:
    """Both commands choose the same units (by source line) and executable flag for every goal."""
    where = tempfile.gettempdir()
    ours = json.loads(subprocess.run([*cmd[:-2], "--json"], capture_output=True, env=ENV, cwd=where).stdout)
    base = json.loads(subprocess.run(plain, capture_output=True, check=True, env=ENV, cwd=where).stdout)
    picked = [([int(u["source"].rsplit(":", 1)[1]) for u in t["units"]], t["executable"]) for t in ours]
    if picked != [([u["line"] for u in t["units"]], t["executable"]) for t in base]:
        raise SystemExit("plain_retrieve.py and foon retrieve chose different trees: fix one first")


def baseline_env(checkout: Path | None) -> dict[str, str] | None:
    """The environment that runs ``-m foon_cli`` from another checkout (``PYTHONPATH``), or None."""
    return None if checkout is None else {**ENV, "PYTHONPATH": str(checkout.resolve())}


def bench_large(n: int, repeats: int = 1, baseline: Path | None = None) -> dict[str, Any]:
    """Load + index + first answer at ``n`` synthetic units, ``repeats`` times; with ``baseline``
    (another checkout), that checkout's run after each of ours, and the ratio pair by pair."""
    from synth import generate, motion_rates, utensils

    with tempfile.TemporaryDirectory(prefix="foon-startup-") as tmp:
        d = Path(tmp)
        text, kitchen, goals = generate(n, seed=0)
        (d / "foon.txt").write_text(text)
        (d / "kitchen.json").write_text(json.dumps(kitchen))
        (d / "goal.json").write_text(json.dumps(goals[:1]))
        (d / "motions.txt").write_text("".join(f"{m}\t{r}\n" for m, r in motion_rates().items()))
        (d / "utensils.txt").write_text("".join(f"{u}\n" for u in utensils()))
        del text
        cmd = retrieve_cmd(d, "foon.txt", "kitchen.json", "goal.json", "motions.txt", "utensils.txt")
        base_env = baseline_env(baseline)
        runs, base = [], []
        for _ in range(repeats):  # alternated, so that both see the same machine
            runs.append(child(cmd))
            if base_env is not None:
                base.append(child(cmd, base_env))
        out: dict[str, Any] = {"units": n, **summary(runs), "runs": runs}
        if base:
            out["baseline"] = {"checkout": str(baseline), **summary(base), "runs": base}
            ratios = [a["cpu_s"] / b["cpu_s"] for a, b in zip(runs, base, strict=True)]
            out["cpu_ratio_pairs"] = ratios
        return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--sizes", type=int, nargs="*", default=[])
    p.add_argument("--large-repeats", type=int, default=1, help="runs of each --sizes N (default 1)")
    p.add_argument(
        "--baseline",
        type=Path,
        metavar="CHECKOUT",
        help="also time another checkout (e.g. a git worktree of an older commit) through PYTHONPATH, "
        "alternated with this one, for --sizes runs",
    )
    p.add_argument("--skip-course", action="store_true", help="only the --sizes runs")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    out: dict[str, Any] = {"course": None if args.skip_course else bench_course(args.repeats)}
    out["large"] = [bench_large(n, args.large_repeats, args.baseline) for n in args.sizes]
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    c = out["course"]
    if c:
        print(f"course, 25 goals, whole process, {c['repeats']} interleaved runs each (ms)")
        print(f"  {'':34} {'CPU min':>8} {'median':>8} {'wall min':>9} {'median':>8}")
        names = {
            "retrieve_25_goals": "foon retrieve h1 classic json",
            "plain_script": "plain_retrieve.py (same trees)",
            "python_floor": "python -c pass",
        }
        for k, name in names.items():
            r = c[k]
            print(
                f"  {name:34} {r['cpu_s_min'] * 1e3:8.1f} {r['cpu_s_median'] * 1e3:8.1f}"
                f" {r['wall_s_min'] * 1e3:9.1f} {r['wall_s_median'] * 1e3:8.1f}"
            )
        ratio = c["retrieve_25_goals"]["cpu_s_median"] / c["plain_script"]["cpu_s_median"]
        print(f"  foon retrieve / plain script, CPU median: {ratio:.2f}")
    for big in out["large"]:
        print(f"{big['units']:,} synthetic units, load + index + first answer (whole process):")
        rows = [("this checkout", big)]
        if "baseline" in big:
            rows.append((f"baseline {big['baseline']['checkout']}", big["baseline"]))
        for name, r in rows:
            cpu = ", ".join(f"{x['cpu_s']:.1f}" for x in r["runs"])
            med, rss = r["cpu_s_median"], r["rss_mb_max"]
            print(f"  {name}: CPU s {cpu} (median {med:.1f}); peak RSS {rss:.0f} MB")
        if "cpu_ratio_pairs" in big:
            print("  CPU ratio pair by pair: " + ", ".join(f"{x:.2f}" for x in big["cpu_ratio_pairs"]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
