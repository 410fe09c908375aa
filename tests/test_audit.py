"""Audit: the golden recording passes; each kind of damage is named by the check that catches it."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from executor.offline.audit import audit
from executor.read import RawMessage, read_mcap, rrd_frames
from executor.record import layout as L
from foon_cli.cli import main

GOLDEN = Path(__file__).resolve().parents[1] / "recordings" / "golden"
Edit = Callable[[list[RawMessage]], list[RawMessage]]


def failed(paths: list[Path]) -> dict[str, str]:
    rep = audit(paths)
    return {c.name: c.detail for c in rep.checks if not c.ok}


def rewrite(
    dst: Path,
    edit: Edit,
    src: Path | None = None,
    metadata: dict | None = None,
    schemas: dict[str, bytes] | None = None,
) -> Path:
    """A well-formed copy of an MCAP (the golden one by default) whose messages went through ``edit``
    (and metadata records and schemas replaced by ``metadata`` and ``schemas``, by name)."""
    rec = read_mcap(src or GOLDEN / L.RUN_MCAP, keep_raw=True)
    msgs = edit(list(rec.order))
    with dst.open("wb") as f:
        w = Writer(f, compression=CompressionType.ZSTD, enable_crcs=True)
        w.start(profile="", library="foon")
        sids = {
            n: w.register_schema(n, "jsonschema", d) for n, d in {**rec.schemas, **(schemas or {})}.items()
        }
        chans: dict[str, int] = {}
        seq: dict[str, int] = {}
        for name, md in {**rec.metadata, **(metadata or {})}.items():
            w.add_metadata(name, md)
        for name, data in rec.attachments.items():
            w.add_attachment(0, 0, name, "text/plain", data)
        for m in msgs:
            if m.topic not in chans:
                chans[m.topic] = w.register_channel(m.topic, "json", sids[m.schema])
            s = seq.get(m.topic, 0)
            seq[m.topic] = s + 1
            w.add_message(chans[m.topic], m.log_time, m.data, m.log_time, s)
        w.finish()
    return dst


def body(m: RawMessage) -> dict:
    return json.loads(m.data)


def with_body(m: RawMessage, d: dict) -> RawMessage:
    return RawMessage(m.topic, m.schema, m.log_time, m.sequence, json.dumps(d).encode(), m.pos)


@pytest.fixture(scope="module")
def golden() -> Path:
    if not (GOLDEN / L.RUN_MCAP).is_file():
        pytest.skip("no golden recording (see executor/replay.py for the command)")
    return GOLDEN


@pytest.mark.slow
def test_golden_passes_every_check(golden: Path) -> None:
    rep = audit([golden])
    assert rep.ok, rep.failed()
    names = [(c.name, Path(c.file).name) for c in rep.checks]
    for check in ("truncation", "integrity", "schema", "causal"):
        assert (check, L.RUN_MCAP) in names
    for check in ("truncation", "integrity", "causal"):
        assert (check, L.RUN_RRD) in names
    assert ("agreement", golden.name) in names


def test_identity_rewrite_passes(golden: Path, tmp_path: Path) -> None:
    assert failed([rewrite(tmp_path / "same.mcap", lambda ms: ms)]) == {}


def test_flipped_byte_fails_integrity(golden: Path, tmp_path: Path) -> None:
    src = golden / L.RUN_MCAP
    with src.open("rb") as f:
        chunks = make_reader(f).get_summary().chunk_indexes  # type: ignore[union-attr]
    big = max(chunks, key=lambda c: c.compressed_size)
    data = bytearray(src.read_bytes())
    data[big.chunk_start_offset + big.chunk_length // 2] ^= 0x40
    bad = tmp_path / "flip.mcap"
    bad.write_bytes(bytes(data))
    fails = failed([bad])
    assert "integrity" in fails and "truncation" not in fails


def test_truncated_tail_is_reported_with_the_count(golden: Path, tmp_path: Path) -> None:
    data = (golden / L.RUN_MCAP).read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    fails = failed([cut])
    n = read_mcap(cut).messages
    assert 0 < n < read_mcap(golden / L.RUN_MCAP).messages
    assert fails["truncation"].startswith(f"truncated, {n} recovered")
    assert "integrity" not in fails and "schema" not in fails


def test_removed_fu_fails_causal(golden: Path, tmp_path: Path) -> None:
    def drop(ms: list[RawMessage]) -> list[RawMessage]:
        topics = (L.TOPIC_FU, L.TOPIC_STATE, L.TOPIC_TIMING)
        return [m for m in ms if not (m.topic in topics and body(m).get("index") == 1)]

    fails = failed([rewrite(tmp_path / "removed.mcap", drop)])
    assert set(fails) == {"causal"}
    assert "FU 2 started where FU 1 was due" in fails["causal"]


def test_reordered_state_transition_fails_causal(golden: Path, tmp_path: Path) -> None:
    def swap(ms: list[RawMessage]) -> list[RawMessage]:
        k = [i for i, m in enumerate(ms) if m.topic == L.TOPIC_STATE]
        assert len(k) >= 2, "the golden run needs two state transitions"
        a, b = k[0], k[1]
        ms[a], ms[b] = ms[b], ms[a]
        return ms

    fails = failed([rewrite(tmp_path / "reordered.mcap", swap)])
    assert set(fails) == {"causal"}
    assert "state transition" in fails["causal"]


def test_message_violating_its_schema_fails_schema(golden: Path, tmp_path: Path) -> None:
    def corrupt(ms: list[RawMessage]) -> list[RawMessage]:
        k = next(i for i, m in enumerate(ms) if m.topic == L.TOPIC_FU and body(m)["type"] == "fu_finished")
        d = body(ms[k])
        d["outcome"] = "maybe"
        ms[k] = with_body(ms[k], d)
        return ms

    fails = failed([rewrite(tmp_path / "schema.mcap", corrupt)])
    assert "schema" in fails and "integrity" not in fails
    assert "1 of" in fails["schema"] and L.TOPIC_FU in fails["schema"]


@pytest.mark.slow
def test_rrd_without_footer_is_truncated_with_the_count(golden: Path, tmp_path: Path) -> None:
    src = golden / L.RUN_RRD
    frames = rrd_frames(src)
    data = src.read_bytes()
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(data[: frames.end // 2])
    fails = failed([cut])
    assert fails["truncation"].startswith("truncated, ")
    assert "recovered" in fails["truncation"]


@pytest.mark.slow
def test_mcap_and_rrd_disagreeing_fail_agreement(golden: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    shutil.copy(golden / L.RUN_RRD, run / L.RUN_RRD)

    def flip_outcome(ms: list[RawMessage]) -> list[RawMessage]:
        out = []
        for m in ms:
            d = body(m) if m.topic in (L.TOPIC_FU, L.TOPIC_TIMING) else None
            if d is not None and d.get("index") == 0 and "outcome" in d:
                d["outcome"] = "failed" if d["outcome"] == "succeeded" else "succeeded"
                m = with_body(m, d)
            out.append(m)
        return out

    rewrite(run / L.RUN_MCAP, flip_outcome)
    fails = failed([run])
    assert "agreement" in fails and "FU 0" in fails["agreement"]


@pytest.mark.slow
def test_cli_exit_codes_and_json(golden: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["audit", str(golden)]) == 0
    out = capsys.readouterr().out
    assert "PASS" in out and "FAIL" not in out
    data = (golden / L.RUN_MCAP).read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    assert main(["audit", str(cut), "--json"]) == 1
    rep = json.loads(capsys.readouterr().out)
    assert rep["ok"] is False
    assert [c["check"] for c in rep["checks"] if not c["ok"]] == ["truncation"]
    assert main(["audit", str(tmp_path / "missing.mcap")]) == 2


def test_killed_run_directory_is_audited_from_its_partial_files(golden: Path, tmp_path: Path) -> None:
    run = tmp_path / "killed"
    run.mkdir()
    data = (golden / L.RUN_MCAP).read_bytes()
    (run / f".{L.RUN_MCAP}.partial").write_bytes(data[: len(data) // 2])
    fails = failed([run])
    assert fails["truncation"].startswith("truncated, ")
    assert "integrity" not in fails and "schema" not in fails


def test_log_time_going_back_fails_causal(golden: Path, tmp_path: Path) -> None:
    def back(ms: list[RawMessage]) -> list[RawMessage]:
        k = [i for i, m in enumerate(ms) if m.topic == L.TOPIC_LOG][-1]
        m = ms[k]
        ms[k] = RawMessage(m.topic, m.schema, 0, m.sequence, m.data, m.pos)
        return ms

    fails = failed([rewrite(tmp_path / "back.mcap", back)])
    assert set(fails) == {"causal"} and "time goes back on /log" in fails["causal"]


def test_invalid_messages_are_all_counted_and_the_first_in_file_order_named(
    golden: Path, tmp_path: Path
) -> None:
    def corrupt(ms: list[RawMessage]) -> list[RawMessage]:
        tf = [i for i, m in enumerate(ms) if m.topic == L.TOPIC_TF]
        fu = [i for i, m in enumerate(ms) if m.topic == L.TOPIC_FU and i > tf[2]]
        d = body(ms[tf[2]])
        d["transforms"][0]["timestamp"]["nsec"] = -1  # below the schema's minimum
        ms[tf[2]] = with_body(ms[tf[2]], d)
        d = body(ms[fu[-1]])
        d["index"] = "one"
        ms[fu[-1]] = with_body(ms[fu[-1]], d)
        m = ms[tf[-1]]
        ms[tf[-1]] = RawMessage(m.topic, m.schema, m.log_time, m.sequence, b'{"transforms": [', m.pos)
        return ms

    rec = read_mcap(GOLDEN / L.RUN_MCAP)
    fails = failed([rewrite(tmp_path / "bad.mcap", corrupt)])
    assert fails["schema"].startswith(f"3 of {rec.messages} messages invalid; first: {L.TOPIC_TF} message 2 ")
    assert "nsec" in fails["schema"]


@pytest.mark.parametrize(
    ("field", "want"),
    [("entry", "does not match its messages"), ("length", "is malformed")],
)
def test_damaged_message_index_fails_integrity(golden: Path, tmp_path: Path, field: str, want: str) -> None:
    """An index entry moved, or the entries' length off by one (the data-section CRC made to agree,
    so only the index check can tell)."""
    import struct
    import zlib

    src = golden / L.RUN_MCAP
    with src.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    chunk = max(summary.chunk_indexes, key=lambda c: c.compressed_size)
    tf = next(c.id for c in summary.channels.values() if c.topic == L.TOPIC_TF)
    at = chunk.message_index_offsets[tf]
    data = bytearray(src.read_bytes())
    assert data[at] == 0x07  # a message index record: opcode, length, channel id, entries' length, entries
    if field == "entry":
        first = at + 1 + 8 + 2 + 4
        struct.pack_into("<Q", data, first, struct.unpack_from("<Q", data, first)[0] + 1)
    else:
        struct.pack_into("<I", data, at + 11, struct.unpack_from("<I", data, at + 11)[0] - 1)
    (summary_start,) = struct.unpack_from("<Q", data, len(data) - 8 - 4 - 8 - 8)
    data_end = summary_start - 13
    assert data[data_end] == 0x0F
    struct.pack_into("<I", data, data_end + 9, zlib.crc32(bytes(data[:data_end])))
    bad = tmp_path / "index.mcap"
    bad.write_bytes(bytes(data))
    fails = failed([bad])
    assert set(fails) == {"integrity"}
    assert f"message index of channel {tf} {want}" in fails["integrity"]


@pytest.mark.parametrize("text", [b'{"type": 5}', b"{not json", b"\xff"])
def test_schema_that_does_not_compile_fails_schema(golden: Path, tmp_path: Path, text: bytes) -> None:
    bad = rewrite(tmp_path / "schema.mcap", lambda ms: ms, schemas={"foxglove.Log": text})
    fails = failed([bad])
    assert set(fails) == {"schema"}
    # never compiled: a schema the file carries is compared with the package's
    assert fails["schema"] == "the recording's schema 'foxglove.Log' differs from the package's"


def test_a_broken_pose_message_is_a_one_line_error_for_replay(
    golden: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Audit names the bad /tf message; ``replay --to-rrd``, which needs the poses, exits 2 with one line."""

    def drop_rotation(ms: list[RawMessage]) -> list[RawMessage]:
        k = next(i for i, m in enumerate(ms) if m.topic == L.TOPIC_TF and body(m)["transforms"])
        d = body(ms[k])
        del d["transforms"][0]["rotation"]
        ms[k] = with_body(ms[k], d)
        return ms

    bad = rewrite(tmp_path / "bad.mcap", drop_rotation)
    assert "rotation" in failed([bad])["schema"]
    out = tmp_path / "out.rrd"
    assert main(["replay", str(bad), "--to-rrd", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "/tf message" in err[0] and "FrameTransforms" in err[0], err
    assert not out.exists() and list(tmp_path.glob(".out.rrd*")) == []
