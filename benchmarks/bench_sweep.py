"""Sweep throughput: per-case overhead, 1 vs 2 workers, local vs Ray, and ``foon run`` processes.

    .venv/bin/python benchmarks/bench_sweep.py [--seeds 0-4] [--no-ray] [--no-baseline]

On the bundled example (3 goals x h1,h2,optimal x the seeds). Prints, for each configuration, the wall
time, cases per minute, the cases' own time (wall and CPU, summed) and the overhead, two ways: wall,
``(workers x wall - the cases' own wall) / the cases' own wall`` (start-up, dispatch, journal and
Parquet included); CPU, ``(all CPU the sweep used - the cases' own CPU) / the cases' own CPU``, which
other work on the machine does not move. Then the in-worker overhead per case, and the same 9 cases as
``foon run`` processes. The host load average is printed with each line: on a shared machine it moves
every wall-clock figure.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from executor.sweep import Inputs, Settings, parse_seeds, run_sweep

METHODS = ("h1", "h2", "optimal")


def load() -> str:
    return f"load {os.getloadavg()[0]:.2f}"


def cpu() -> float:
    """CPU seconds of this process and of its reaped children (the pool's workers)."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def one(
    out: Path, seeds: tuple[int, ...], workers: int, backend: str, record: str = "none"
) -> dict[str, float]:
    shutil.rmtree(out, ignore_errors=True)
    c0 = cpu()
    r = run_sweep(
        Inputs(),
        out,
        methods=METHODS,
        seeds=seeds,
        workers=workers,
        backend=backend,
        settings=Settings(record=record),
    )
    total_cpu = cpu() - c0
    assert r.ran == r.total, r
    own = r.sim_wall_s
    overhead = (r.workers * r.wall_s - own) / own
    per_case = (r.case_wall_s - own) / r.ran
    # CPU: everything this sweep burnt (driver, worker start-up, IPC, journal, Parquet) against the
    # cases' own CPU; Ray's workers are not our children, so there is no such figure for Ray
    cpu_over = f"{100 * (total_cpu - r.case_cpu_s) / r.case_cpu_s:5.1f}%" if backend == "local" else "  n/a"
    print(
        f"{backend:5} x{r.workers}: {r.total} cases in {r.wall_s:6.1f} s = {60 * r.total / r.wall_s:5.0f} "
        f"cases/min; cases' own wall {own:6.1f} s, CPU {r.case_cpu_s:5.1f} s; overhead: wall "
        f"{100 * overhead:5.1f}% (setup {r.setup_s:.1f} s), CPU {cpu_over}; in-worker "
        f"{1000 * per_case:.1f} ms/case [{load()}]",
        flush=True,
    )
    return {"wall": r.wall_s, "own": own, "cpu": total_cpu}


def foon_runs(seed: int, tmp: Path) -> tuple[float, float]:
    """The 9 cases of one seed as separate ``foon run --no-rrd`` processes, as a shell loop would run
    them: (wall s, CPU s)."""
    t0, c0 = time.perf_counter(), cpu()
    for goal in ("smoothie", "salad", "whipped cream"):
        for m in METHODS:
            cmd = [sys.executable, "-m", "foon_cli", "run", "--goal", goal, "--method", m]
            cmd += ["--seed", str(seed), "--no-rrd", "--json", "--out", str(tmp / f"{goal}-{m}")]
            done = subprocess.run(cmd, capture_output=True, check=False)
            assert done.returncode in (0, 1), done.stderr.decode()
    return time.perf_counter() - t0, cpu() - c0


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
    if not args.no_baseline:  # the same 9 cases: one sweep vs 9 processes
        with tempfile.TemporaryDirectory() as tmp:
            s = one(Path(tmp) / "s", seeds[:1], 1, "local", record="mcap")
            wall, used = foon_runs(seeds[0], Path(tmp))
        print(
            f"baseline: the same 9 cases as 9 `foon run --no-rrd` processes: {wall:.1f} s, CPU {used:.1f} s "
            f"(the sweep --record mcap, 1 worker: {s['wall']:.1f} s, CPU {s['cpu']:.1f} s) [{load()}]"
        )


if __name__ == "__main__":
    main()
