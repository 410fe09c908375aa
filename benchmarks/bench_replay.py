"""Replay and audit read rates against the raw ``mcap`` reader on the same file.

    python benchmarks/bench_replay.py [FILE.mcap] [--repeat N]

Default file: the golden recording (``recordings/golden/run.mcap``). The measures run round robin N
times; rates are the best round (messages per second over the whole file), ratios the median over
rounds of the per-round ratio (robust to a shared, loaded machine):

* ``raw mcap``          ``make_reader(f).iter_messages()``: records only, no decoding;
* ``raw mcap + json``   the same, each message body decoded with ``json.loads`` (the package
                        ships no JSON decoder; this is what reading the file's content costs);
* ``raw + orjson``      the same with ``orjson.loads``, the fastest decoder here;
* ``raw + validate``    the same, each decoded body then ``is_valid`` against its channel's
                        compiled schema (``jsonschema_rs``): the least any audit that validates
                        every message as Python objects pays, without CRCs or the other checks;
* ``replay``            ``read_mcap`` + ``timeline``: what ``foon replay`` does (pose bodies are kept
                        raw, decoded only on demand);
* ``replay + poses``    the same with every pose message decoded into arrays;
* ``audit``             ``audit_mcap``: CRCs, message indexes, every message validated against its
                        JSON Schema, causal consistency.

The targets (issue 5): replay ≥ 0.7× and audit ≥ 0.5× the raw reader's rate. The audit's ratio
to ``raw + validate`` says how close it is to that floor.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

import orjson
from mcap.reader import make_reader

from executor.offline.audit import audit_mcap
from executor.offline.replay import timeline
from executor.read import read_mcap
from executor.record.schemas import package_validator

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

    def raw_orjson() -> int:
        with path.open("rb") as f:
            return sum(
                1 for _, _, m in make_reader(f).iter_messages(log_time_order=False) if orjson.loads(m.data)
            )

    validators = {name: package_validator(name) for name in read_mcap(path).schemas}

    def raw_validate() -> int:
        n = 0
        with path.open("rb") as f:
            for sc, _, m in make_reader(f).iter_messages(log_time_order=False):
                assert validators[sc.name].is_valid(orjson.loads(m.data))
                n += 1
        return n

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
        ("raw + orjson", raw_orjson),
        ("raw + validate", raw_validate),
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

    def ratio(base: str, name: str) -> float:
        return statistics.median(r / x for r, x in zip(times[base], times[name], strict=True))

    for name in ("raw + validate", "replay", "replay + poses", "audit"):
        print(
            f"{name:<18} {ratio('raw mcap', name):5.2f}x raw mcap   "
            f"{ratio('raw mcap + json', name):5.2f}x raw mcap + json   "
            f"{ratio('raw + validate', name):5.2f}x raw + validate   (median of rounds)"
        )


if __name__ == "__main__":
    main()
