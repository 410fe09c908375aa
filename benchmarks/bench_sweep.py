"""Sweep throughput: per-case overhead, 1 vs 2 workers, local vs Ray, and ``foon run`` processes.

    .venv/bin/python benchmarks/bench_sweep.py [--seeds 0-4] [--no-ray] [--no-baseline]

On the bundled example (3 goals x h1,h2,optimal x the seeds). Prints, for each configuration, the wall
time, cases per minute, the summed simulation wall time of the cases (their own work) and the overhead:
``(workers x wall - sum of the cases' own time) / sum of the cases' own time`` (start-up, dispatch,
journal and Parquet included), plus the in-worker overhead per case (row building, sinks). The host
load average is printed with each, since other work on the machine moves every figure.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from executor.offline.sweep import Inputs, parse_seeds, run_sweep

METHODS = ("h1", "h2", "optimal")


def load() -> str:
    return f"load {os.getloadavg()[0]:.2f}"


def one(out: Path, seeds: tuple[int, ...], workers: int, backend: str) -> dict[str, float]:
    shutil.rmtree(out, ignore_errors=True)
    r = run_sweep(Inputs(), out, methods=METHODS, seeds=seeds, workers=workers, backend=backend)
    assert r.ran == r.total, r
    own = r.sim_wall_s
    overhead = (r.workers * r.wall_s - own) / own
    per_case = (r.case_wall_s - own) / r.ran
    print(
        f"{backend:5} x{r.workers}: {r.total} cases in {r.wall_s:6.1f} s = {60 * r.total / r.wall_s:5.0f} "
        f"cases/min; cases' own time {own:6.1f} s (CPU {r.case_cpu_s:6.1f} s); overhead "
        f"{100 * overhead:5.1f}% (setup {r.setup_s:.1f} s); in-worker {1000 * per_case:.2f} ms/case "
        f"[{load()}]",
        flush=True,
    )
    return {"wall": r.wall_s, "own": own}


def foon_runs(seed: int) -> float:
    """The 9 cases of one seed as separate ``foon run`` processes (no recording), as a shell loop."""
    t0 = time.perf_counter()
    for goal in ("smoothie", "salad", "whipped cream"):
        for m in METHODS:
            cmd = [
                sys.executable,
                "-m",
                "foon_cli",
                "run",
                "--goal",
                goal,
                "--method",
                m,
                "--seed",
                str(seed),
            ]
            subprocess.run([*cmd, "--no-rrd", "--no-mcap", "--json"], capture_output=True, check=False)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", default="0-4")
    ap.add_argument("--no-ray", action="store_true")
    ap.add_argument("--no-baseline", action="store_true", help="skip the foon run processes")
    args = ap.parse_args()
    seeds = parse_seeds(args.seeds)
    print(f"bundled example, 3 goals x {','.join(METHODS)} x {len(seeds)} seeds, {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        j1 = one(t / "j1", seeds, 1, "local")
        j2 = one(t / "j2", seeds, 2, "local")
        print(f"speed-up 2 workers / 1: {j1['wall'] / j2['wall']:.2f}x")
        if not args.no_ray:
            ray = one(t / "ray", seeds, 2, "ray")
            print(f"ray / local (2 workers): {ray['wall'] / j2['wall']:.2f}x the wall time")
    if not args.no_baseline:
        with tempfile.TemporaryDirectory() as tmp:
            one_seed = one(Path(tmp) / "s", seeds[:1], 1, "local")
        wall = foon_runs(seeds[0])
        print(
            f"baseline: the same 9 cases as 9 `foon run` processes: {wall:.1f} s = {540 / wall:.0f} runs/min "
            f"(the sweep, 1 worker: {one_seed['wall']:.1f} s)  [{load()}]"
        )


if __name__ == "__main__":
    main()
