"""Parse + merge + index timings: the course universal FOON and synthetic FOONs of growing size.

Each figure is the median (and minimum) of repeated runs of ``foon.loading.load_foon`` on a file
(wall clock; "cpu" is the process CPU time, steadier when other jobs share the machine):
read, decode, parse, merge with duplicate removal, and build the producer index (``consumers``
and the vocabularies are built on first use, not timed here).
Synthetic FOONs come from ``benchmarks/synth.py``, generated once per size in a child process (not
timed, and the generator's own garbage does not sit in the heap the loader then works in). "max
RSS" is this process's peak resident memory so far, in MB.

    python benchmarks/bench_parse.py                  # course FOON + 10k, 100k, 1M units
    python benchmarks/bench_parse.py --sizes 10000 100000 --json
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from foon.loading import load_foon

REPO = Path(__file__).resolve().parents[1]
SYNTH = Path(__file__).resolve().parent / "synth.py"
DATA_DIR = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data"))


def time_load(path: Path, repeats: int) -> dict[str, Any]:
    times = []
    cpu = []
    foon = None
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        foon = load_foon([path])
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        if repeats > 1:
            del foon
            foon = None
    if foon is None:
        foon = load_foon([path])
    stats = foon.stats()
    return {
        "units": stats["units_read"],
        "objects": stats["objects"],
        "repeats": repeats,
        "median_ms": statistics.median(times) * 1e3,
        "min_ms": min(times) * 1e3,
        "cpu_median_ms": statistics.median(cpu) * 1e3,
        "cpu_min_ms": min(cpu) * 1e3,
        "us_per_unit": statistics.median(times) * 1e6 / max(1, stats["units_read"]),
        "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def default_repeats(n: int) -> int:
    return 21 if n <= 5_000 else 7 if n <= 20_000 else 3 if n <= 200_000 else 1


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="*", default=[10_000, 100_000, 1_000_000])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--repeats", type=int, default=0, help="runs per case (default: by size)")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)

    rows: list[dict[str, Any]] = []
    course = DATA_DIR / "course" / "FOON.txt"
    if course.is_file():
        rows.append({"case": "course FOON.txt", **time_load(course, args.repeats or 21)})
    else:
        print(f"(course FOON not found at {course}; set FOON_DATA_DIR)", file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            out = Path(tmp) / str(n)
            subprocess.run(
                [sys.executable, str(SYNTH), str(n), "--seed", str(args.seed), "--out", str(out)],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            path = out / "foon.txt"
            rows.append({"case": f"synthetic {n:,}", **time_load(path, args.repeats or default_repeats(n))})
            path.unlink()

    if args.json:
        print(json.dumps({"python": sys.version.split()[0], "cpus": os.cpu_count(), "rows": rows}, indent=2))
        return 0
    head = (
        "case",
        "units",
        "objects",
        "runs",
        "median ms",
        "min ms",
        "cpu med ms",
        "cpu min ms",
        "µs/unit",
        "max RSS",
    )
    print(f"{head[0]:<20} {head[1]:>10} {head[2]:>10} {head[3]:>5} " + " ".join(f"{h:>10}" for h in head[4:]))
    for r in rows:
        print(
            f"{r['case']:<20} {r['units']:>10,} {r['objects']:>10,} {r['repeats']:>5} "
            + " ".join(
                f"{r[k]:>10.{d}f}"
                for k, d in (("median_ms", 1), ("min_ms", 1), ("cpu_median_ms", 1), ("cpu_min_ms", 1))
            )
            + f" {r['us_per_unit']:>10.2f} {r['max_rss_mb']:>10.0f}"
        )
    print(
        f"load average while running: {' '.join(f'{x:.2f}' for x in os.getloadavg())} ({os.cpu_count()} CPUs)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
