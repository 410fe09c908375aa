"""Audit recordings offline: file integrity, truncation, schemas, causal consistency, agreement.

Every check is one :class:`AuditCheck` (name, pass/fail, one-line detail). For an MCAP file:

``integrity``
    One sequential read with CRC validation (chunk CRCs and the data-section CRC); the summary
    section's statistics must agree with the messages read (total and per channel); every channel's
    ``sequence`` counts 0, 1, 2, … with no gap.
``truncation``
    The file ends with a footer and the closing magic. A file that stops early is read up to the
    damage with the non-seeking reader and reported as ``truncated, N recovered``.
``schema``
    Every message is validated against the JSON Schema the file itself registers for its channel,
    with compiled draft 2020-12 validators (``jsonschema_rs``; ``fastjsonschema`` knows drafts 4-7
    only, and was 30 times slower on pose messages here). Decoding every body (``orjson``) and
    validating it are nearly all of an audit's time: ``benchmarks/bench_replay.py`` measures the
    audit against that floor.
``causal``
    Replays the recorded world state from :func:`initial_state`; every state transition must chain
    (its ``before`` present in the state, its ``after`` not yet, ``seq`` counting up by one, caused
    by the FU that is running) and end in the summary's final state; each FU's inputs must be
    present before it starts and, when it succeeded, its outputs after it finished; FU indexes
    count up without gaps, each FU is finished with as many attempts as it recorded, and the
    summary's counts match; times never go back (per channel ``log_time``, and the event times in
    file order). A ``.rrd`` keeps less (FU rows, not their objects): there the check covers the
    FU indexes, attempts, times and the summary's counts.
``agreement`` (a run directory, or a .mcap and a .rrd of the same run)
    The two recordings (and ``summary.json`` when present) give the same FU sequence and outcomes.

:func:`audit_paths` returns an :class:`AuditReport`; it passes only when every check passes.
"""

from __future__ import annotations

import functools
import json
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from executor.read import RawMessage, Recording, read_mcap, recording_format, run_recordings
from executor.record import layout as L
from foon.errors import FoonError
from foon.model import FoonObject

MAGIC = b"\x89MCAP0\r\n"


@dataclass(frozen=True)
class AuditCheck:
    name: str
    ok: bool
    detail: str
    file: str

    def to_dict(self) -> dict[str, Any]:
        return {"check": self.name, "ok": self.ok, "file": self.file, "detail": self.detail}


@dataclass(frozen=True)
class AuditReport:
    checks: tuple[AuditCheck, ...]

    @property
    def ok(self) -> bool:
        return bool(self.checks) and all(c.ok for c in self.checks)

    def failed(self) -> list[AuditCheck]:
        return [c for c in self.checks if not c.ok]

    def to_dict(self) -> dict[str, Any]:
        return {"ok": self.ok, "checks": [c.to_dict() for c in self.checks]}


# -- integrity and truncation -----------------------------------------------------------------
def _ends_with_magic(path: Path) -> bool:
    size = path.stat().st_size
    if size < 2 * len(MAGIC):
        return False
    with path.open("rb") as f:
        f.seek(size - len(MAGIC))
        return f.read(len(MAGIC)) == MAGIC


def check_integrity(rec: Recording, path: Path) -> list[AuditCheck]:
    name = str(path)
    tail = _ends_with_magic(path)
    out: list[AuditCheck] = []
    # truncation: the file ends properly
    if rec.complete:
        out.append(AuditCheck("truncation", True, "footer and closing magic present", name))
    elif tail:
        out.append(AuditCheck("truncation", True, "closing magic present (the read stopped earlier)", name))
    else:
        out.append(
            AuditCheck("truncation", False, f"truncated, {rec.messages} recovered ({rec.error})", name)
        )
    # integrity: what was read is intact
    problems: list[str] = []
    if rec.error is not None and (tail or "end of file" not in rec.error):
        problems.append(f"read stopped after {rec.messages} messages: {rec.error}")
    if rec.complete:
        st = rec.statistics
        if st is None:
            problems.append("no statistics in the summary section")
        else:
            if st["message_count"] != rec.messages:
                problems.append(f"statistics count {st['message_count']} messages, read {rec.messages}")
    problems.extend(rec.integrity)
    gaps = _sequence_gaps(rec)
    if gaps:
        problems.append(gaps)
    problems.extend(_metadata_problems(rec))
    if problems:
        out.append(AuditCheck("integrity", False, "; ".join(problems), name))
    else:
        what = "CRCs ok" if rec.complete else "CRCs ok up to the truncation"
        out.append(
            AuditCheck("integrity", True, f"{what}, {rec.messages} messages, sequences contiguous", name)
        )
    return out


def _metadata_problems(rec: Recording) -> list[str]:
    """The metadata records and task-tree attachments must say what the messages say."""
    from executor.record.mcap_sink import run_metadata, tree_attachment_name

    out = []
    h = rec.header
    if h is not None:
        want_inputs = {f"{i['role']}:{i['path']}": i["sha256"] for i in h.get("inputs", ())}
        for mname, want in ((L.METADATA_RUN, run_metadata(h)), (L.METADATA_INPUTS, want_inputs)):
            have = rec.metadata.get(mname)
            if have is None:
                out.append(f"metadata record {mname!r} missing")
            elif have != want:
                out.append(f"metadata {mname!r} differs from the run header message")
    for t in rec.task_trees:
        aname = tree_attachment_name(t["revision"])
        att = rec.attachments.get(aname)
        if att is None:
            out.append(f"attachment {aname!r} missing")
        elif att != t["foon_text"].encode():
            out.append(f"attachment {aname!r} differs from its task tree message")
    return out


def _sequence_gaps(rec: Recording) -> str:
    nxt: dict[str, int] = {}
    for m in rec.order:
        want = nxt.get(m.topic, 0)
        if m.sequence != want:
            return f"{m.topic}: sequence {m.sequence} where {want} was due (message {m.pos})"
        nxt[m.topic] = want + 1
    return ""


# -- schemas ----------------------------------------------------------------------------------
def compiled_validators(rec: Recording) -> dict[str, Any]:
    """One compiled validator per schema the recording registers (``jsonschema_rs``, draft 2020-12)."""
    out: dict[str, Any] = {}
    for name, data in rec.schemas.items():
        try:
            out[name] = _compiled(data)
        except ValueError as e:  # not UTF-8, not JSON, or not a schema (jsonschema_rs.ValidationError)
            raise FoonError(f"the recording's schema {name!r} does not compile: {e}", rec.path) from None
    return out


@functools.lru_cache(maxsize=64)
def _compiled(data: bytes) -> Any:
    """The validator of one schema document, compiled once per process (recordings of one version
    register the same schemas; the text is parsed by ``jsonschema_rs`` itself)."""
    import jsonschema_rs

    return jsonschema_rs.validator_for(data.decode("utf-8"))


def check_schemas(rec: Recording) -> AuditCheck:
    """Every message against its channel's schema, in one pass over each schema's messages.

    The pass decodes each message and validates it at once (no loop in Python: ``all`` over
    ``map``), so a valid recording costs one ``orjson.loads`` and one ``is_valid`` per message. A
    schema whose messages are not all valid is gone through again message by message, to count the
    invalid ones and name the first (in file order) with ``iter_errors``.
    """
    import orjson

    try:
        validators = compiled_validators(rec)
    except FoonError as e:
        return AuditCheck("schema", False, e.message, rec.path)
    loads = orjson.loads
    groups: dict[str, list[RawMessage]] = defaultdict(list)
    for m in rec.order:
        groups[m.schema].append(m)
    bad = 0
    first: tuple[int, str] | None = None
    for schema, msgs in groups.items():
        v = validators.get(schema)
        if v is not None:
            try:
                if all(map(v.is_valid, map(loads, [m.data for m in msgs]))):
                    continue
            except orjson.JSONDecodeError:
                pass
        for m in msgs:
            err = _schema_error(v, m, loads)
            if err is not None:
                bad += 1
                if first is None or m.pos < first[0]:
                    first = (m.pos, f"{m.topic} message {m.sequence} ({m.schema}): {err}")
    if first is not None:
        return AuditCheck(
            "schema", False, f"{bad} of {len(rec.order)} messages invalid; first: {first[1]}", rec.path
        )
    names = ", ".join(sorted(groups))
    return AuditCheck("schema", True, f"{len(rec.order)} messages valid against {names}", rec.path)


def _schema_error(v: Any, m: RawMessage, loads: Callable[[bytes], Any]) -> str | None:
    """What is wrong with one message (None: valid against ``v``)."""
    import orjson

    if v is None:
        return f"no schema registered for {m.topic}"
    try:
        doc = loads(m.data)
    except orjson.JSONDecodeError as e:
        return f"not JSON: {e}"
    if v.is_valid(doc):
        return None
    e0 = next(iter(v.iter_errors(doc)))
    where = "/".join(str(x) for x in e0.instance_path) or "(root)"
    return f"{where}: {e0.message}"


# -- causal consistency -------------------------------------------------------------------------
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
    problems.extend(_channel_time_problems(rec))
    return problems


def _channel_time_problems(rec: Recording) -> list[str]:
    """``log_time`` never goes back on a channel (every channel when the raw messages were kept)."""
    last: dict[str, int] = {}
    for m in rec.order or rec.tf:
        if m.log_time < last.get(m.topic, 0):
            return [f"time goes back on {m.topic}: message {m.sequence} at {m.log_time} ns"]
        last[m.topic] = m.log_time
    return []


def check_causal(rec: Recording) -> AuditCheck:
    if rec.header is None:
        return AuditCheck("causal", False, "no run header recorded", rec.path)
    problems = causal_problems(rec)
    if rec.summary is None and not rec.truncated:
        problems.append("no run summary recorded")
    if problems:
        more = f" (+{len(problems) - 1} more)" if len(problems) > 1 else ""
        return AuditCheck("causal", False, problems[0] + more, rec.path)
    n = len(rec.fus())
    return AuditCheck(
        "causal",
        True,
        f"{n} FUs, {len(rec.transitions)} state transitions chain; inputs before, outputs after; "
        "times never go back",
        rec.path,
    )


# -- agreement between the files of one run ---------------------------------------------------
def fu_sequence(rec: Recording) -> list[tuple[int, str, str]]:
    return [(f.index, f.started["motion"], f.outcome) for f in rec.fus()]


def summary_sequence(path: Path) -> list[tuple[int, str, str]] | None:
    """The FU sequence of a ``summary.json`` (``fus``: list of {index, motion, outcome})."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise FoonError(f"unreadable summary: {e}", str(path)) from None
    fus = data.get("fus") if isinstance(data, dict) else None
    if not isinstance(fus, list):
        return None
    return [(int(f["index"]), str(f["motion"]), str(f["outcome"])) for f in fus]


def check_agreement(recs: Sequence[Recording], summary: Path | None) -> AuditCheck:
    names = [Path(r.path).name for r in recs]
    seqs = [(Path(r.path).name, fu_sequence(r)) for r in recs]
    if summary is not None:
        s = summary_sequence(summary)
        if s is not None:
            seqs.append((summary.name, s))
            names.append(summary.name)
    where = str(Path(recs[0].path).parent)
    ref_name, ref = seqs[0]
    for other_name, other in seqs[1:]:
        if other != ref:
            k = next((i for i, (x, y) in enumerate(zip(ref, other, strict=False)) if x != y), None)
            if k is None:
                detail = f"{ref_name} has {len(ref)} FUs, {other_name} {len(other)}"
            else:
                detail = (
                    f"FU {k}: {ref_name} {ref[k][1]}/{ref[k][2]}, {other_name} {other[k][1]}/{other[k][2]}"
                )
            return AuditCheck("agreement", False, detail, where)
    return AuditCheck(
        "agreement", True, f"{' = '.join(names)}: {len(ref)} FUs, same sequence and outcomes", where
    )


# -- entry points ---------------------------------------------------------------------------------
def audit_mcap(path: Path) -> tuple[Recording | None, list[AuditCheck]]:
    try:
        rec = read_mcap(path, validate_crcs=True, keep_raw=True)
    except FoonError as e:
        return None, [AuditCheck("integrity", False, e.message, str(path))]
    checks = check_integrity(rec, path)
    checks.append(check_schemas(rec))
    checks.append(check_causal(rec))
    return rec, checks


def audit_rrd(path: Path) -> tuple[Recording | None, list[AuditCheck]]:
    from executor.read import read_rrd, rrd_frames

    name = str(path)
    try:
        frames = rrd_frames(path)
        rec = read_rrd(path)
    except FoonError as e:
        return None, [AuditCheck("integrity", False, e.message, name)]
    checks: list[AuditCheck] = []
    if frames.footer:
        checks.append(AuditCheck("truncation", True, "footer present", name))
    else:
        n = len(rec.fus())
        checks.append(
            AuditCheck(
                "truncation", False, f"truncated, {rec.messages} recovered ({n} FU rows; no footer)", name
            )
        )
    problems: list[str] = []
    if rec.error and frames.footer:
        problems.append(rec.error)
    if frames.footer:
        problems.extend(_rrd_verify(path))
    if problems:
        checks.append(AuditCheck("integrity", False, "; ".join(problems), name))
    else:
        what = "" if frames.footer else " up to the truncation"
        checks.append(
            AuditCheck(
                "integrity", True, f"{frames.messages} messages{what} decode ({rec.messages} chunks)", name
            )
        )
    checks.append(check_rrd_sequence(rec))
    return rec, checks


def _rrd_verify(path: Path) -> list[str]:
    """``rerun rrd verify`` (the SDK's own structural check), when its CLI is installed."""
    import shutil
    import subprocess
    import sys

    exe = Path(sys.executable).parent / "rerun"
    cmd = str(exe) if exe.is_file() else shutil.which("rerun")
    if cmd is None:
        return []
    res = subprocess.run([cmd, "rrd", "verify", str(path)], capture_output=True, text=True, check=False)
    if res.returncode != 0:
        last = (res.stderr.strip() or res.stdout.strip()).splitlines()[-1:] or ["failed"]
        return [f"rerun rrd verify: {last[0]}"]
    return []


def check_rrd_sequence(rec: Recording) -> AuditCheck:
    """What a ``.rrd`` keeps of causality: FU indexes, attempts, times, the summary's count."""
    problems: list[str] = []
    fus = rec.fus()
    for k, f in enumerate(fus):
        if f.index != k:
            problems.append(f"FU {f.index} where FU {k} was due")
            break
        if f.finished is not None and f.finished["attempts"] != len(f.attempts):
            problems.append(f"FU {f.index}: {f.finished['attempts']} attempts, {len(f.attempts)} recorded")
    last = 0
    for ev, t in zip(rec.events, rec.event_times, strict=True):
        if t < last:
            problems.append(f"time goes back at {ev['type']} ({t} ns after {last} ns)")
            break
        last = t
    s = rec.summary
    if s is not None and s.get("fus_executed") != len(fus):
        problems.append(f"summary fus_executed = {s.get('fus_executed')}, the recording has {len(fus)}")
    if rec.header is None:
        problems.append("no run header recorded")
    if problems:
        return AuditCheck("causal", False, "; ".join(problems), rec.path)
    return AuditCheck("causal", True, f"{len(fus)} FU rows in order; attempts and times consistent", rec.path)


def expand(paths: Iterable[str | Path]) -> list[Path]:
    """Files to audit: each file as given, each run directory as its recordings."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(run_recordings(p))
        elif not p.exists():
            raise FoonError("no such file", str(p))
        elif recording_format(p) is None:
            raise FoonError("not a recording (expected .mcap or .rrd)", str(p))
        else:
            out.append(p)
    return list(dict.fromkeys(out))


def audit_paths(paths: str | Path | Iterable[str | Path]) -> AuditReport:
    """Audit recordings: files, run directories, or a list of them (one report, a line per check)."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    checks: list[AuditCheck] = []
    by_dir: dict[Path, list[Recording]] = defaultdict(list)
    for p in expand(paths):
        rec, cs = audit_rrd(p) if recording_format(p) == "rrd" else audit_mcap(p)
        checks.extend(cs)
        if rec is not None:
            by_dir[p.resolve().parent].append(rec)
    for d, recs in by_dir.items():
        fmts = {r.format for r in recs}
        summary = d / L.RUN_SUMMARY
        if len(fmts) > 1 or (summary.is_file() and recs):
            checks.append(check_agreement(recs, summary if summary.is_file() else None))
    return AuditReport(tuple(checks))
