"""Whole-process figures a user feels: ``foon retrieve`` from process start to exit.

1. **Course start-up** (needs ``FOON_DATA_DIR``, default ``../shared/foon-data``): ``foon retrieve``
   of the 25 course goals (h1, classic, ``--format json`` to /dev/null), run ``--repeats`` times
   as a fresh process; CPU (user + sys of the child, from ``wait4``) and wall time, min and
   median. ``python -c pass`` is measured the same way: the interpreter's own floor.
2. **Large FOON** (``--sizes N …``, default none): a synthetic FOON of N units
   (``benchmarks/synth.py``, generated untimed into a temporary directory), then one whole
   process ``foon retrieve FILE --kitchen K --goal G`` (h1, classic): load + index to the first
   answer. Wall, CPU and peak RSS of the child.

    python benchmarks/bench_startup.py                      # course start-up
    python benchmarks/bench_startup.py --sizes 1000000      # + load and first answer at 1M units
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


def child(cmd: list[str]) -> dict[str, float]:
    """Run ``cmd`` to completion; its wall time, CPU time and peak RSS (MB)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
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


def foon_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "foon_cli", *args]


def bench_course(repeats: int) -> dict[str, Any] | None:
    data = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data")) / "course"
    if not (data / "FOON.txt").is_file():
        print(f"course data not found under {data}: skipped", file=sys.stderr)
        return None
    cmd = foon_cmd(
        "retrieve",
        str(data / "FOON.txt"),
        "--kitchen",
        str(data / "kitchen.json"),
        "--goals",
        str(data / "goal_nodes.json"),
        "--motions",
        str(data / "motion.txt"),
        "--utensils",
        str(data / "utensils.txt"),
        "--method",
        "h1",
        "--semantics",
        "classic",
        "--format",
        "json",
    )
    child(cmd)  # warm the file cache and the bytecode
    floor = summary([child([sys.executable, "-c", "pass"]) for _ in range(repeats)])
    runs = summary([child(cmd) for _ in range(repeats)])
    return {"retrieve_25_goals": runs, "python_floor": floor, "repeats": repeats}


def bench_large(n: int) -> dict[str, Any]:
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
        cmd = foon_cmd(
            "retrieve",
            str(d / "foon.txt"),
            "--kitchen",
            str(d / "kitchen.json"),
            "--goals",
            str(d / "goal.json"),
            "--motions",
            str(d / "motions.txt"),
            "--utensils",
            str(d / "utensils.txt"),
            "--method",
            "h1",
            "--semantics",
            "classic",
            "--format",
            "json",
        )
        return {"units": n, **child(cmd)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--sizes", type=int, nargs="*", default=[])
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    out: dict[str, Any] = {"course": bench_course(args.repeats)}
    out["large"] = [bench_large(n) for n in args.sizes]
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    c = out["course"]
    if c:
        r, f = c["retrieve_25_goals"], c["python_floor"]
        print(f"course, 25 goals, whole process ({c['repeats']} runs): retrieve h1 classic --format json")
        print(f"  CPU  min {r['cpu_s_min'] * 1e3:7.1f} ms  median {r['cpu_s_median'] * 1e3:7.1f} ms")
        print(f"  wall min {r['wall_s_min'] * 1e3:7.1f} ms  median {r['wall_s_median'] * 1e3:7.1f} ms")
        floor = f"CPU min {f['cpu_s_min'] * 1e3:.1f} ms, wall min {f['wall_s_min'] * 1e3:.1f} ms"
        print(f"  python -c pass: {floor}")
    for big in out["large"]:
        print(
            f"{big['units']:,} synthetic units, load + index + first answer (whole process): "
            f"wall {big['wall_s']:.1f} s, CPU {big['cpu_s']:.1f} s, peak RSS {big['rss_mb']:.0f} MB"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
