"""Replay and audit read rates against the raw ``mcap`` reader on the same file.

    python benchmarks/bench_replay.py [FILE.mcap] [--repeat N]

Default file: the golden recording (``recordings/golden/run.mcap``). The measures run round robin N
times; rates are the best round (messages per second over the whole file), ratios the median over
rounds of the per-round ratio (robust to a shared, loaded machine):

* ``raw mcap``          ``make_reader(f).iter_messages()``: records only, no decoding;
* ``raw mcap + json``   the same, each message body decoded with ``json.loads`` (the package
                        ships no JSON decoder; this is what reading the file's content costs);
* ``replay``            ``read_mcap`` + ``timeline``: what ``foon replay`` does (pose bodies are kept
                        raw, decoded only on demand);
* ``replay + poses``    the same with every pose message decoded into arrays;
* ``audit``             ``audit_mcap``: CRCs, message indexes, every message validated against its
                        JSON Schema, causal consistency.

The targets (issue 5): replay ≥ 0.7× and audit ≥ 0.5× the raw reader's rate.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

from mcap.reader import make_reader

from executor.audit import audit_mcap
from executor.record.read import read_mcap
from executor.replay import timeline

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("file", nargs="?", default=str(REPO / "recordings" / "golden" / "run.mcap"))
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    path = Path(args.file)

    def raw() -> int:
        with path.open("rb") as f:
            return sum(1 for _ in make_reader(f).iter_messages(log_time_order=False))

    def raw_json() -> int:
        with path.open("rb") as f:
            return sum(
                1 for _, _, m in make_reader(f).iter_messages(log_time_order=False) if json.loads(m.data)
            )

    def replay() -> int:
        rec = read_mcap(path)
        timeline(rec)
        return rec.messages

    def replay_poses() -> int:
        rec = read_mcap(path)
        timeline(rec)
        rec.poses()
        return rec.messages

    def audit() -> int:
        rec, checks = audit_mcap(path)
        assert rec is not None and all(c.ok for c in checks), [c for c in checks if not c.ok]
        return rec.messages

    size = path.stat().st_size / 1e6
    print(f"file: {path} ({size:.2f} MB), {args.repeat} rounds, load average {os.getloadavg()[0]:.1f}")
    rows = [
        ("raw mcap", raw),
        ("raw mcap + json", raw_json),
        ("replay", replay),
        ("replay + poses", replay_poses),
        ("audit", audit),
    ]
    for _, fn in rows:
        fn()  # warm up (imports, page cache)
    # round robin, so that every measure sees the same machine load; ratios are per round
    times: dict[str, list[float]] = {name: [] for name, _ in rows}
    counts: dict[str, int] = {}
    for _ in range(args.repeat):
        for name, fn in rows:
            t = time.perf_counter()
            counts[name] = fn()
            times[name].append(time.perf_counter() - t)
    for name, _ in rows:
        t = min(times[name])
        n = counts[name]
        print(f"{name:<18} {n:>7} msgs  best {t * 1e3:7.1f} ms  {n / t:>10,.0f} msg/s")
    for name in ("replay", "replay + poses", "audit"):
        vs_raw = statistics.median(r / x for r, x in zip(times["raw mcap"], times[name], strict=True))
        vs_json = statistics.median(r / x for r, x in zip(times["raw mcap + json"], times[name], strict=True))
        print(f"{name:<18} {vs_raw:5.2f}x raw mcap   {vs_json:5.2f}x raw mcap + json   (median of rounds)")


if __name__ == "__main__":
    main()
