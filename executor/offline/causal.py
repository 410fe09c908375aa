"""Causal consistency of a recorded run, from the recording alone: every FU's inputs present when it
starts, state transitions that follow from the FUs, a final state that the transitions explain, and
times that never go back on a channel."""

from __future__ import annotations

from collections import defaultdict
from typing import Any

from executor.read import Recording
from foon.model import FoonObject


def _obj(d: dict[str, Any] | None) -> FoonObject | None:
    return FoonObject.from_dict(d) if d else None


def initial_state(rec: Recording) -> set[FoonObject]:
    """The world before the first FU, from the recording alone.

    With a summary: its final state with every recorded transition undone, last first (the kitchen
    as the executor had it). Without one (a truncated file): the first plan's leaves, plus every
    later plan's leaves that no transition produces.
    """
    trans = rec.transitions
    s = rec.summary
    if s is not None:
        state = {FoonObject.from_dict(o) for o in s.get("final_state", ())}
        for t in reversed(trans):
            if t["after"]:
                state.discard(FoonObject.from_dict(t["after"]))
            if t["before"]:
                state.add(FoonObject.from_dict(t["before"]))
        return state
    made = {FoonObject.from_dict(t["after"]) for t in trans if t["after"]}
    state: set[FoonObject] = set()
    for k, tree in enumerate(rec.task_trees):
        leaves = {FoonObject.from_dict(o) for o in tree["tree"].get("leaves", ())}
        state |= leaves if k == 0 else leaves - made
    return state


def causal_problems(rec: Recording) -> list[str]:
    """Every causal inconsistency of a recording, in file order (empty: consistent)."""
    problems: list[str] = []
    state = initial_state(rec)
    running: int | None = None
    next_index = 0
    next_seq: int | None = None
    attempts: dict[int, int] = defaultdict(int)
    finished: dict[int, dict[str, Any]] = {}
    started: dict[int, dict[str, Any]] = {}
    last_t = 0
    last_name = "start"
    for ev, t in zip(rec.events, rec.event_times, strict=True):
        kind = ev["type"]
        where = f"{kind} (FU {ev['index']})" if "index" in ev else kind
        if t < last_t:
            problems.append(f"time goes back: {where} at {t} ns after {last_name} at {last_t} ns")
        last_t, last_name = max(last_t, t), where
        if kind == "fu_started":
            idx = ev["index"]
            if running is not None:
                problems.append(f"FU {idx} started while FU {running} was still running")
            if idx != next_index:
                problems.append(f"FU {idx} started where FU {next_index} was due")
            next_index = idx + 1
            running = idx
            started[idx] = ev
            missing = [o for o in map(FoonObject.from_dict, ev["inputs"]) if o not in state]
            if missing:
                problems.append(
                    f"FU {idx} ({ev['motion']}) started without input {missing[0].describe()} in the state"
                )
        elif kind == "fu_attempt":
            idx = ev["index"]
            if idx != running:
                problems.append(f"attempt of FU {idx} outside it (running: {running})")
            if ev["attempt"] != attempts[idx]:
                problems.append(f"FU {idx}: attempt {ev['attempt']} where {attempts[idx]} was due")
            attempts[idx] += 1
            if ev["sim_ns_end"] < ev["sim_ns_start"]:
                problems.append(f"FU {idx} attempt {ev['attempt']} ends before it starts")
        elif kind == "state_transition":
            idx = ev["index"]
            if next_seq is not None and ev["seq"] != next_seq:
                problems.append(f"state transition seq {ev['seq']} where {next_seq} was due")
            next_seq = ev["seq"] + 1
            if running is not None and idx != running:
                problems.append(f"state transition {ev['seq']} names FU {idx} while FU {running} runs")
            before, after = _obj(ev["before"]), _obj(ev["after"])
            if before is not None:
                if before not in state:
                    problems.append(
                        f"state transition {ev['seq']} ({ev['label']}) does not chain: "
                        f"{before.describe()} is not in the state"
                    )
                state.discard(before)
            if after is not None:
                if after in state:
                    problems.append(
                        f"state transition {ev['seq']} ({ev['label']}) adds an object already present"
                    )
                state.add(after)
        elif kind == "fu_finished":
            idx = ev["index"]
            if idx != running:
                problems.append(f"FU {idx} finished but FU {running} was running")
            running = None
            finished[idx] = ev
            if ev["attempts"] != attempts[idx]:
                problems.append(
                    f"FU {idx} finished after {ev['attempts']} attempts, {attempts[idx]} recorded"
                )
            if ev["outcome"] == "succeeded":
                outs = [FoonObject.from_dict(o) for o in started.get(idx, {}).get("outputs", ())]
                missing = [o for o in outs if o not in state]
                if missing:
                    problems.append(
                        f"FU {idx} ({ev['motion']}) succeeded but output {missing[0].describe()} "
                        "is not in the state"
                    )
        elif kind == "run_finished":
            if running is not None:
                problems.append(f"run finished while FU {running} was running")
            n = len(finished)
            ok = sum(1 for e in finished.values() if e["outcome"] == "succeeded")
            for key, have in (
                ("fus_executed", next_index),
                ("fus_succeeded", ok),
                ("attempts", sum(attempts.values())),
                ("replans", len(rec.replans)),
            ):
                if ev.get(key) != have:
                    problems.append(f"summary {key} = {ev.get(key)}, the recording has {have}")
            if n != next_index:
                problems.append(f"{next_index - n} FU(s) started but not finished")
            final = {FoonObject.from_dict(o) for o in ev.get("final_state", ())}
            if final != state:
                extra = sorted(o.describe() for o in state - final)
                lost = sorted(o.describe() for o in final - state)
                problems.append(f"final state differs from the recorded transitions: +{extra} -{lost}")
    problems.extend(channel_time_problems(rec))
    return problems


def channel_time_problems(rec: Recording) -> list[str]:
    """``log_time`` never goes back on a channel (every channel when the raw messages were kept)."""
    last: dict[str, int] = {}
    for m in rec.order or rec.tf:
        if m.log_time < last.get(m.topic, 0):
            return [f"time goes back on {m.topic}: message {m.sequence} at {m.log_time} ns"]
        last[m.topic] = m.log_time
    return []
