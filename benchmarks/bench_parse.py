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
    python benchmarks/bench_parse.py --floor          # where the course FOON's load time goes
    python benchmarks/bench_parse.py --floor --sizes 1000000 --repeats 1   # the same at 1M units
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

from foon.gc_pause import paused_gc
from foon.loading import load_foon
from foon.model import SourceRef, build_object, build_state, build_unit
from foon.parser import Parser, parse_text, read_text
from foon.universal import Foon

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


def best_cpu_ms(fn: Any, repeats: int) -> float:
    """Minimum process CPU time of ``fn()`` over ``repeats`` runs, GC paused (as while loading)."""
    times = []
    for _ in range(repeats):
        with paused_gc():
            c0 = time.process_time()
            out = fn()
            times.append(time.process_time() - c0)
        del out
    return min(times) * 1e3


def floor(path: Path, repeats: int) -> list[tuple[str, float]]:
    """Where a load's time goes: the constructions alone (from fields pre-extracted from a parse,
    through the same builders the parser calls), the string work alone (splits and cache lookups
    on warm caches, no construction), the full parse, and merge + index."""
    text = read_text(path)
    name = str(path)
    warm = Parser(name)
    warm.text(text)
    states = [(s.name, s.bracket, s.args, s.id) for s in warm.good_states.values()]
    objects = [
        (o.label, o.states, o.moving, o.id, o.marker, o.goal_mark, o.key[1:]) for o in warm.good.values()
    ]
    units = [(u.inputs, u.motion, u.outputs, u.source.line if u.source else 0) for u in warm.units]

    def construct() -> tuple[Any, ...]:
        return (
            [build_state(*a) for a in states],
            [build_object(*a) for a in objects],
            [build_unit(i, m, o, SourceRef(name, line)) for i, m, o, line in units],
        )

    good = warm.good.get
    motions = warm.good_motions.get

    def strings() -> int:  # the fast path's splits and lookups, results discarded
        n = 0
        for start in range(0, len(text), 1 << 20):
            for p in ("\n" + text[start : start + (1 << 20)]).split("\n//"):
                ins, _, rest = p.partition("\nM")
                mtail, _, outs = rest.partition("\nO")
                keys = ins.split("\nO")
                del keys[0]
                n += all(map(good, keys)) + all(map(good, outs.split("\nO"))) + (motions(mtail) is None)
        return n

    def parse() -> Any:
        return parse_text(text, name)

    res = parse_text(text, name)
    return [
        (
            f"construct {len(states):,} states, {len(objects):,} objects, {len(units):,} units",
            best_cpu_ms(construct, repeats),
        ),
        ("splits and cache lookups (warm caches)", best_cpu_ms(strings, repeats)),
        ("parse (cold caches, all of the above)", best_cpu_ms(parse, repeats)),
        ("merge + producers index", best_cpu_ms(lambda: Foon.from_units(res.units), repeats)),
        ("load_foon (read, parse, merge, index)", best_cpu_ms(lambda: load_foon([path]), repeats)),
    ]


def synthetic(n: int, seed: int, tmp: Path) -> Path:
    """A synthetic FOON of ``n`` units in ``tmp``, made in a child process (see the docstring)."""
    out = tmp / str(n)
    cmd = [sys.executable, str(SYNTH), str(n), "--seed", str(seed), "--out", str(out)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return out / "foon.txt"


def print_floor(rows: list[tuple[str, float]]) -> int:
    for what, ms in rows:
        print(f"{what:<60} {ms:8.1f} ms (best CPU time)")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--sizes", type=int, nargs="*", help="synthetic sizes (default 10k 100k 1M; with --floor: one size)"
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--repeats", type=int, default=0, help="runs per case (default: by size)")
    p.add_argument("--json", action="store_true")
    p.add_argument("--floor", action="store_true", help="break the course FOON's load down (CPU ms)")
    args = p.parse_args(argv)

    course = DATA_DIR / "course" / "FOON.txt"
    if args.floor:
        if not args.sizes:
            return print_floor(floor(course, args.repeats or 31))
        with tempfile.TemporaryDirectory() as tmp:
            path = synthetic(args.sizes[0], args.seed, Path(tmp))
            return print_floor(floor(path, args.repeats or default_repeats(args.sizes[0])))
    args.sizes = [10_000, 100_000, 1_000_000] if args.sizes is None else args.sizes

    rows: list[dict[str, Any]] = []
    if course.is_file():
        rows.append({"case": "course FOON.txt", **time_load(course, args.repeats or 21)})
    else:
        print(f"(course FOON not found at {course}; set FOON_DATA_DIR)", file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sizes:
            path = synthetic(n, args.seed, Path(tmp))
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
