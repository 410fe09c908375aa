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
    Every message is validated against the package's own JSON Schemas for its channel, the
    registered one and the strict one (:mod:`executor.record.schemas`; a schema the file carries must
    equal the package's byte for byte, or an older recording's; it is never compiled, no ``$ref`` followed),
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

:func:`audit` returns an :class:`AuditReport`; it passes only when every check passes.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from executor.offline.causal import causal_problems
from executor.read import RawMessage, Recording, read_mcap, recording_format, run_recordings
from executor.read.rrd_checks import rrd_tail_problems, rrd_verify_problems
from executor.record import layout as L
from executor.record.schemas import (
    known_schema,
    message_checker,
    message_error,
    package_schema_bytes,
    package_validator,
    wire_form,
)
from foon.errors import FoonError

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


def check_integrity(
    rec: Recording, path: Path, *, foon: bool = True, fields_ok: bool = True
) -> list[AuditCheck]:
    """Truncation and integrity. foon's own conventions (statistics present, sequences from 0, the
    metadata records) apply only to foon recordings (``foon``); the metadata is compared only when
    the messages it is compared with passed their schemas (``fields_ok``)."""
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
    if rec.complete and foon:
        st = rec.statistics
        if st is None:
            problems.append("no statistics in the summary section")
        else:
            if st["message_count"] != rec.messages:
                problems.append(f"statistics count {st['message_count']} messages, read {rec.messages}")
    problems.extend(rec.integrity)
    gaps = _sequence_gaps(rec) if foon else ""
    if gaps:
        problems.append(gaps)
    if foon and fields_ok:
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
def is_foon_recording(rec: Recording) -> bool:
    """A recording foon wrote (it has the run channel), as opposed to any other valid MCAP."""
    return L.TOPIC_RUN in rec.topics or L.SCHEMAS[L.TOPIC_RUN] in rec.schemas


def embedded_schema_problems(rec: Recording) -> list[str]:
    """Every schema the file carries must be the package's, byte for byte: the audit validates
    against the package's schemas only, so one that differs (``true``, a ``$ref`` to a file or a
    URL, a looser copy) is reported, never compiled or followed."""
    out = []
    for name, data in sorted(rec.schemas.items()):
        want = package_schema_bytes(name)
        if want is None:
            out.append(f"schema {name[:80]!r} is not one of the package's")
        elif not known_schema(name, data):
            out.append(f"the recording's schema {name!r} differs from the package's")
    return out


def check_schemas(rec: Recording, invalid: str | None = None) -> AuditCheck:
    """Every message against the package's schemas (:func:`invalid_messages`, unless already
    computed: ``invalid``), and the schemas the file carries against the package's."""
    if invalid is None:
        invalid = invalid_messages(rec)
    problems = embedded_schema_problems(rec)
    if invalid:
        problems.insert(0, invalid)
    if problems:
        return AuditCheck("schema", False, "; ".join(problems), rec.path)
    names = ", ".join(sorted({L.SCHEMAS.get(m.topic, m.schema) for m in rec.order}))
    return AuditCheck(
        "schema", True, f"{len(rec.order)} messages valid against the package's {names}", rec.path
    )


def invalid_messages(rec: Recording) -> str:
    """Every message against the package's schema for its channel, in one pass per schema.

    The pass decodes each message and validates it at once (no loop in Python: ``all`` over
    ``map``), so a valid recording costs one ``orjson.loads`` and one ``is_valid`` per message. A
    schema whose messages are not all valid is gone through again message by message, to count the
    invalid ones and name the first (in file order) with ``iter_errors``.
    """
    import orjson

    loads = orjson.loads
    groups: dict[str, list[RawMessage]] = defaultdict(list)
    for m in rec.order:
        groups[L.SCHEMAS.get(m.topic, m.schema)].append(m)
    bad = 0
    first: tuple[int, str] | None = None
    for schema, msgs in groups.items():
        wire = wire_form(schema, rec.schemas.get(schema))
        v = message_checker(schema, wire)
        if v is not None:
            try:
                if all(map(v, map(loads, [m.data for m in msgs]))):
                    continue
            except orjson.JSONDecodeError:
                pass
        for m in msgs:
            err = _schema_error(schema, wire, m, loads)
            if err is None and m.schema != schema:
                err = f"channel schema {m.schema[:80]!r} where {schema} is due"
            if err is not None:
                bad += 1
                if first is None or m.pos < first[0]:
                    first = (m.pos, f"{m.topic} message {m.sequence} ({schema}): {err}")
    if first is not None:
        return f"{bad} of {len(rec.order)} messages invalid; first: {first[1]}"
    return ""


def _schema_error(schema: str, wire: bool, m: RawMessage, loads: Callable[[bytes], Any]) -> str | None:
    """What is wrong with one message (None: valid against the package's schema ``schema``)."""
    import orjson

    if package_validator(schema) is None:
        return f"the package has no schema {m.schema[:80]!r} for {m.topic[:80]}"
    try:
        doc = loads(m.data)
    except orjson.JSONDecodeError as e:
        return f"not JSON: {e}"
    return message_error(schema, doc, wire)


# -- causal consistency -------------------------------------------------------------------------
def check_causal(rec: Recording) -> AuditCheck:
    if rec.header is None:
        return AuditCheck("causal", False, "no run header recorded", rec.path)
    try:
        problems = causal_problems(rec)
    except (KeyError, TypeError, ValueError, IndexError, FoonError) as e:  # fields the schemas allow
        return AuditCheck("causal", False, f"inconsistent fields: {type(e).__name__}: {e}", rec.path)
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
    import orjson

    from executor.read.files import read_limited

    try:
        data = orjson.loads(read_limited(path, SUMMARY_MAX))
    except orjson.JSONDecodeError as e:
        raise FoonError(f"unreadable summary: {e}", str(path)) from None
    fus = data.get("fus") if isinstance(data, dict) else None
    if not isinstance(fus, list):
        raise FoonError("summary field 'fus' is not a list", str(path))
    out = []
    for k, f in enumerate(fus):
        if not isinstance(f, dict):
            raise FoonError(f"summary field 'fus[{k}]' is not an object", str(path))
        for key, typ in (("index", int), ("motion", str), ("outcome", str)):
            if type(f.get(key)) is not typ:
                raise FoonError(f"summary field 'fus[{k}].{key}' is not a {typ.__name__}", str(path))
        out.append((f["index"], f["motion"], f["outcome"]))
    return out


SUMMARY_MAX = 64 << 20  # bytes of a summary.json read at most


def check_agreement(recs: Sequence[Recording], summary: Path | None, where: str) -> AuditCheck:
    names = [Path(r.path).name for r in recs]
    seqs = [(Path(r.path).name, fu_sequence(r)) for r in recs]
    if summary is not None:
        try:
            s = summary_sequence(summary)
        except FoonError as e:
            return AuditCheck("agreement", False, str(e), where)
        seqs.append((summary.name, s))
        names.append(summary.name)
    if not seqs:
        return AuditCheck("agreement", False, "no readable recording to compare", where)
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
        rec = read_mcap(path, validate_crcs=True, keep_raw=True, check_fields=False)
    except FoonError as e:
        return None, [AuditCheck("integrity", False, e.message, str(path))]
    if not is_foon_recording(rec):  # integrity per the MCAP specification only
        checks = check_integrity(rec, path, foon=False)
        checks.append(AuditCheck("foon", False, "not a foon recording (no /foon/run channel)", str(path)))
        return None, checks
    invalid = invalid_messages(rec)
    checks = check_integrity(rec, path, fields_ok=not invalid)
    checks.append(check_schemas(rec, invalid))
    if invalid:
        checks.append(AuditCheck("causal", False, "not checked: messages break their schemas", str(path)))
        return None, checks
    checks.append(check_causal(rec))
    return rec, checks


def audit_rrd(path: Path) -> tuple[Recording | None, list[AuditCheck]]:
    from executor.read import rrd_frames
    from executor.read.rrd_safe import check_regular, read_rrd_isolated

    name = str(path)
    try:
        frames = rrd_frames(check_regular(path))
        rec = read_rrd_isolated(path)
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
        problems.extend(rrd_tail_problems(path, frames.end, frames.size))
        problems.extend(rrd_verify_problems(path))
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


def audit(paths: str | Path | Iterable[str | Path]) -> AuditReport:
    """Audit recordings: files, run directories, or a list of them (one report, a line per check)."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    paths = list(paths)
    checks: list[AuditCheck] = []
    by_dir: dict[Path, list[Recording]] = defaultdict(list)
    for p in expand(paths):
        rec, cs = audit_rrd(p) if recording_format(p) == "rrd" else audit_mcap(p)
        checks.extend(cs)
        if rec is not None:
            by_dir[p.resolve().parent].append(rec)
    for d in map(Path, paths):  # a run directory is complete only with its summary, written last
        if d.is_dir() and not (d / L.RUN_SUMMARY).is_file():
            checks.append(AuditCheck("summary", False, f"no {L.RUN_SUMMARY}: the run did not finish", str(d)))
    for d, recs in by_dir.items():
        fmts = {r.format for r in recs}
        summary = d / L.RUN_SUMMARY
        if len(fmts) > 1 or (summary.is_file() and recs):
            checks.append(check_agreement(recs, summary if summary.is_file() else None, str(d)))
    return AuditReport(tuple(checks))
