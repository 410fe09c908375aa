"""Recording benchmark: cost of both sinks over a bare run, MCAP sink vs raw ``mcap.Writer``, file sizes.

    python benchmarks/bench_record.py [--goal salad] [--repeat 5] [--camera]

1. The same plan and seed executed in this process with recording off (no sinks) and with the
   Rerun + MCAP + summary sinks writing a run directory; best of ``--repeat`` each, interleaved.
2. The events of that run replayed into :class:`McapSink` (to memory) against a raw
   ``mcap.Writer`` given the very messages the sink wrote: (a) the message dicts encoded with
   ``json.dumps`` on the way in, (b) already-encoded bytes; and the sink's own write path
   (``write_encoded`` + its chunk ends) on those bytes against (b). All CPU time.
3. File sizes per minute of simulated time, without and (when a GL backend renders) with camera.
"""

from __future__ import annotations

import argparse
import dataclasses
import io
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from mcap.writer import CompressionType, Writer

from executor.events import ListSink
from executor.record import layout as L
from executor.record.mcap_sink import McapSink
from executor.record.schemas import SCHEMA_ENCODING, schema_bytes
from executor.record.session import RecordingSession
from executor.result import RunConfig


def load(goal_label: str):
    import foon

    base = foon.load_problem()
    goal = next((g for g in base.goals if g.label == goal_label), None)
    if goal is None:
        sys.exit(f"no bundled goal {goal_label!r}")
    problem = base.with_goal(goal)
    return problem, foon.retrieve(problem, "h1", "strict")


def run(problem, tree, config, sinks):
    from executor.run_api import execute_with

    return execute_with(tree, problem, config, sinks, "bench")


def timed(fn):
    """(wall s, CPU s of this process — all its threads, Rerun's writer included, result)."""
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w, time.process_time() - c, out


def recorded(problem, tree, config, directory: Path):
    def go():
        session = RecordingSession(directory, run_id="bench", camera=config.camera)
        result = run(problem, tree, config, session.sinks)
        session.finish()
        return result

    return timed(go)


def overhead(problem, tree, config, repeat: int) -> dict:
    bare: list[tuple[float, float]] = []
    rec: list[tuple[float, float]] = []
    with tempfile.TemporaryDirectory() as tmp:
        run(problem, tree, config, [])  # warm-up (imports, first compile)
        recorded(problem, tree, config, Path(tmp) / "warm")
        for k in range(repeat):  # interleaved, so load changes hit both alike
            w, c, result = timed(lambda: run(problem, tree, config, []))
            bare.append((w, c))
            w, c, _ = recorded(problem, tree, config, Path(tmp) / f"r{k}")
            rec.append((w, c))
    out = {"fus": result.fus_executed, "sim_s": result.sim_s}
    for i, clock in enumerate(("wall", "cpu")):
        b = min(x[i] for x in bare)
        r = min(x[i] for x in rec)
        out[clock] = {
            "bare_s": b,
            "recorded_s": r,
            "overhead": r / b - 1,
            "bare_median_s": statistics.median(x[i] for x in bare),
            "recorded_median_s": statistics.median(x[i] for x in rec),
            # each recorded run against the bare run just before it: robust to load that changes
            "overhead_paired_median": statistics.median(
                y[i] / x[i] - 1 for x, y in zip(bare, rec, strict=True)
            ),
        }
    return out


def sinks_only(events, repeat: int) -> dict:
    """CPU of the recording session alone (create, feed the run's events, finish), best of ``repeat``."""
    best = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeat):
            t = time.process_time()
            session = RecordingSession(Path(tmp) / f"s{k}", run_id="bench")
            for e in events:
                session.recorders.handle(e)
            session.finish()
            best = min(best, time.process_time() - t)
    return {"cpu_s": best}


class CapturingSink(McapSink):
    """An McapSink that also keeps every (topic, log_time, bytes) it writes."""

    def __init__(self) -> None:
        super().__init__(io.BytesIO())
        self.messages: list[tuple[str, int, bytes]] = []
        self.ops: list[tuple[str, int, bytes] | None] = []  # messages and chunk ends, in order

    def write_encoded(self, topic: str, log_time: int, data: bytes) -> None:
        self.messages.append((topic, log_time, data))
        self.ops.append((topic, log_time, data))
        super().write_encoded(topic, log_time, data)

    def end_chunk(self) -> None:
        self.ops.append(None)
        super().end_chunk()


def raw_writer(messages, encode) -> int:
    buf = io.BytesIO()
    w = Writer(buf, compression=CompressionType.ZSTD, enable_crcs=True)
    w.start(profile="", library="foon")
    channels = {}
    for topic, name in L.SCHEMAS.items():
        sid = w.register_schema(name, SCHEMA_ENCODING, schema_bytes(name))
        channels[topic] = w.register_channel(topic, "json", sid)
    seq = dict.fromkeys(channels, 0)
    for topic, t, data in messages:
        w.add_message(channels[topic], t, encode(data), t, seq[topic])
        seq[topic] += 1
    w.finish()
    return buf.tell()


def mcap_rate(events, repeat: int) -> dict:
    cap = CapturingSink()
    for e in events:
        cap.handle(e)
    cap.close()
    msgs = cap.messages
    dicts = [(t, lt, json.loads(d)) for t, lt, d in msgs]
    compact = json.JSONEncoder(separators=(",", ":")).encode

    def best(fn) -> float:  # CPU time, best of ``repeat``
        times = []
        for _ in range(repeat):
            t = time.process_time()
            fn()
            times.append(time.process_time() - t)
        return min(times)

    def sink() -> None:
        s = McapSink(io.BytesIO())
        for e in events:
            s.handle(e)
        s.close()

    def sink_writing() -> None:  # the sink's write path alone: same bytes, same chunk ends
        s = McapSink(io.BytesIO())
        for op in cap.ops:
            if op is None:
                s.end_chunk()
            else:
                s.write_encoded(*op)
        s.close()

    t_sink = best(sink)
    t_write = best(sink_writing)
    t_raw = best(lambda: raw_writer(msgs, lambda d: d))
    t_json = best(lambda: raw_writer(dicts, lambda d: compact(d).encode()))
    n = len(msgs)
    return {
        "messages": n,
        "tf_messages": sum(1 for t, _, _ in msgs if t == L.TOPIC_TF),
        "sink_msgs_per_s": n / t_sink,
        "sink_write_path_msgs_per_s": n / t_write,
        "ratio_write_path_vs_raw_encoded": t_raw / t_write,
        "raw_encoded_msgs_per_s": n / t_raw,
        "raw_json_msgs_per_s": n / t_json,
        "ratio_vs_raw_json": t_json / t_sink,
        "ratio_vs_raw_encoded": t_raw / t_sink,
    }


def sizes(problem, tree, config) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        _, _, result = recorded(problem, tree, config, Path(tmp))
        minutes = result.sim_s / 60
        rrd = (Path(tmp) / L.RUN_RRD).stat().st_size
        mcap = (Path(tmp) / L.RUN_MCAP).stat().st_size
        frames = sum(1 for e in json.loads((Path(tmp) / L.RUN_SUMMARY).read_text())["fus"])
    return {
        "fus": frames,
        "camera": config.camera,
        "sim_min": minutes,
        "rrd_bytes": rrd,
        "mcap_bytes": mcap,
        "rrd_MB_per_sim_min": rrd / 1e6 / minutes,
        "mcap_MB_per_sim_min": mcap / 1e6 / minutes,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--goal", default="salad")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--camera", action="store_true", help="also measure sizes with camera frames")
    args = ap.parse_args()
    problem, tree = load(args.goal)
    config = RunConfig(seed=args.seed)
    print(f"goal {args.goal}: {len(tree.units)} FUs planned, seed {args.seed}")

    o = overhead(problem, tree, config, args.repeat)
    for clock in ("wall", "cpu"):
        c = o[clock]
        print(
            f"[overhead {clock}] {o['fus']} FUs, {o['sim_s']:.1f} s sim: bare {c['bare_s'] * 1e3:.0f} ms, "
            f"recorded {c['recorded_s'] * 1e3:.0f} ms (best of {args.repeat}) -> {c['overhead'] * 100:+.1f}% "
            f"(medians {c['bare_median_s'] * 1e3:.0f} / {c['recorded_median_s'] * 1e3:.0f} ms; "
            f"paired median {c['overhead_paired_median'] * 100:+.1f}%)"
        )

    ls = ListSink()
    run(problem, tree, config, [ls])
    so = sinks_only(ls.events, args.repeat)
    bare_cpu = o["cpu"]["bare_s"]
    print(
        f"[sinks only] the run's {len(ls.events)} events into rrd + mcap + summary: "
        f"{so['cpu_s'] * 1e3:.0f} ms CPU = {so['cpu_s'] / bare_cpu * 100:.1f}% of the bare run's CPU"
    )
    m = mcap_rate(ls.events, max(args.repeat, 5))
    print(
        f"[mcap] {m['messages']} messages ({m['tf_messages']} /tf): sink {m['sink_msgs_per_s']:.0f} msg/s; "
        f"raw Writer + json.dumps {m['raw_json_msgs_per_s']:.0f} msg/s (ratio {m['ratio_vs_raw_json']:.2f}); "
        f"raw Writer on pre-encoded bytes {m['raw_encoded_msgs_per_s']:.0f} msg/s "
        f"(ratio {m['ratio_vs_raw_encoded']:.2f}); the sink's write path on those bytes "
        f"{m['sink_write_path_msgs_per_s']:.0f} msg/s (ratio {m['ratio_write_path_vs_raw_encoded']:.2f})"
    )

    for cfg in [config] + ([dataclasses.replace(config, camera=True)] if args.camera else []):
        s = sizes(problem, tree, cfg)
        print(
            f"[size] camera={'on' if cfg.camera else 'off'}: {s['sim_min']:.2f} sim min, "
            f"rrd {s['rrd_bytes'] / 1e3:.0f} kB ({s['rrd_MB_per_sim_min']:.2f} MB/sim-min), "
            f"mcap {s['mcap_bytes'] / 1e3:.0f} kB ({s['mcap_MB_per_sim_min']:.2f} MB/sim-min)"
        )


if __name__ == "__main__":
    main()
