"""Hostile files and faults never hurt: one test per item of issue 11 (the number in each name).

Every bad input gets exit 2 with one line on stderr (no traceback) and nothing written; no file
content makes foon open another file, a URL or a device; a run that fails, is killed, interrupted,
or races another run never costs the previous complete recording. Variants of MCAP are generated
with the ``mcap`` writer (and, for records the writer cannot make, byte by byte per the spec).
"""

from __future__ import annotations

import io
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path

import pytest
from cli_helpers import run_cli
from mcap.writer import CompressionType, IndexType, Writer
from test_audit import body, rewrite, with_body

from executor.offline.audit import audit
from executor.read import read_mcap
from executor.record import layout as L
from foon.errors import FoonError
from foon_cli.cli import main

REPO = Path(__file__).resolve().parents[1]
GOLDEN = REPO / "recordings" / "golden"
MAGIC = b"\x89MCAP0\r\n"
ENV = {**os.environ, "PYTHONPATH": str(REPO)}


def one_line_error(rc: int, err: str) -> None:
    assert rc == 2, err
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1 and lines[0].startswith("foon: error: "), err
    assert "Traceback" not in err


def cli(*args: str, timeout: float = 120, cwd: Path | None = None, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "foon_cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=ENV,
        cwd=cwd,
        **kw,
    )


def tree_of(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def mcap_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A complete run recorded as MCAP only (cheaper to audit: no .rrd child process)."""
    d = tmp_path_factory.mktemp("fresh") / "run"
    res = cli("run", "--goal", "salad", "--seed", "3", "--no-rrd", "--out", str(d))
    assert res.returncode in (0, 1), res.stderr
    return d


@pytest.fixture(scope="module")
def fresh_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One complete run recorded by this code (the golden one predates the data-section CRC)."""
    d = tmp_path_factory.mktemp("fresh") / "run"
    res = cli("run", "--goal", "salad", "--seed", "3", "--out", str(d))
    assert res.returncode in (0, 1), res.stderr
    return d


# -- 1: the audit validates against the package's schemas, follows no $ref --
@pytest.mark.parametrize("ref", ["file:///dev/zero", "file:///etc/passwd", "http://127.0.0.1:9/x.json"])
def test_1_audit_never_resolves_a_ref_in_an_embedded_schema(tmp_path: Path, ref: str) -> None:
    schema = json.dumps({"$ref": ref}).encode()
    bad = rewrite(tmp_path / "ref.mcap", lambda ms: ms, schemas={"foxglove.Log": schema})
    res = cli("audit", str(bad), timeout=240)  # a $ref followed to /dev/zero would never end
    assert res.returncode == 1, res.stderr
    assert "schema 'foxglove.Log' differs from the package's" in res.stdout


def test_1_a_permissive_embedded_schema_does_not_let_invalid_messages_pass(tmp_path: Path) -> None:
    def corrupt(ms: list) -> list:
        k = next(i for i, m in enumerate(ms) if m.topic == L.TOPIC_FU)
        d = body(ms[k])
        d["index"] = "not a number"
        ms[k] = with_body(ms[k], d)
        return ms

    everything = {n: b"true" for n in read_mcap(GOLDEN / L.RUN_MCAP).schemas}
    bad = rewrite(tmp_path / "true.mcap", corrupt, schemas=everything)
    fails = {c.name: c.detail for c in audit([bad]).checks if not c.ok}
    assert "messages invalid" in fails["schema"] and "differs from the package's" in fails["schema"]


# -- 2: a failed or killed second run keeps the first --
@pytest.mark.slow
def test_2_a_failing_second_run_keeps_the_previous_recording(fresh_run: Path, tmp_path: Path) -> None:
    d = tmp_path / "run"
    shutil.copytree(fresh_run, d)
    before = tree_of(d)
    res = cli("run", "--goal", "no-such-goal-anywhere", "--out", str(d))
    assert res.returncode == 2
    assert tree_of(d) == before
    # a run that fails once it has started (a bad seed, caught by the simulator)
    import executor
    import foon
    from executor.result import RunConfig

    problem = foon.load_problem(goal="salad")
    tree = foon.retrieve(problem, "h1")
    with pytest.raises(FoonError):
        executor.run(tree, problem, config=RunConfig(seed=-1), out=d)
    assert tree_of(d) == before
    assert [p.name for p in tmp_path.iterdir()] == ["run"]  # and no temporary directory left


@pytest.mark.slow
def test_2_killed_at_random_points_the_previous_complete_recording_survives(
    fresh_run: Path, tmp_path: Path
) -> None:
    import random

    d = tmp_path / "run"
    shutil.copytree(fresh_run, d)
    rng = random.Random(11)
    kills = 16 if os.environ.get("CI") else 6
    for _ in range(kills):
        before = tree_of(d)
        proc = subprocess.Popen(
            [sys.executable, "-m", "foon_cli", "run", "--goal", "salad", "--seed", "4", "--out", str(d)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            env=ENV,
        )
        time.sleep(rng.uniform(0.3, 6.0))
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        after = tree_of(d)
        # the old run whole, or (the run reached its end before the kill) the new one whole
        assert audit([d]).ok
        if after != before:
            new_id = json.loads(after["summary.json"])["run_id"]
            assert new_id != json.loads(before["summary.json"])["run_id"]
            assert set(after) == set(json.loads(after["summary.json"])["files"])  # no old file left
            shutil.rmtree(d)
            shutil.copytree(fresh_run, d)


# -- 3: no temporary name is predictable or followed --
@pytest.mark.slow
def test_3_symlinks_at_the_old_partial_names_are_not_followed(tmp_path: Path) -> None:
    victim = tmp_path / "victim"
    victim.write_bytes(b"precious")
    d = tmp_path / "run"
    d.mkdir()
    for name in (L.RUN_MCAP, L.RUN_RRD):
        (d / f".{name}.partial").symlink_to(victim)
    res = cli("run", "--goal", "salad", "--out", str(d))
    assert res.returncode in (0, 1), res.stderr
    assert victim.read_bytes() == b"precious"
    out = tmp_path / "out.rrd"
    (tmp_path / ".out.rrd.partial").symlink_to(victim)
    assert cli("replay", str(d), "--to-rrd", str(out)).returncode in (0, 1)
    assert victim.read_bytes() == b"precious" and out.is_file()


# -- 4: two runs into one directory --
def test_4_a_second_run_into_a_directory_being_written_fails_at_once(tmp_path: Path) -> None:
    from executor.record.session import RecordingSession

    first = RecordingSession(tmp_path / "run", run_id="a")
    with pytest.raises(FoonError, match="another run is writing into this directory"):
        RecordingSession(tmp_path / "run", run_id="b")
    first.abandon()
    RecordingSession(tmp_path / "run", run_id="c").abandon()  # the lock went with the first run


# -- 5: a full disk --
def _limit_file_size() -> None:
    import resource

    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails (EFBIG) instead
    resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, 100_000))


@pytest.mark.slow
def test_5_a_full_disk_is_one_line_and_commits_nothing(fresh_run: Path, tmp_path: Path) -> None:
    d = tmp_path / "run"
    shutil.copytree(fresh_run, d)
    before = tree_of(d)
    res = cli(
        "run", "--goal", "salad", "--seed", "5", "--out", str(d), preexec_fn=_limit_file_size, timeout=240
    )
    assert res.returncode == 2, res.stderr[-2000:]
    assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr
    assert tree_of(d) == before
    assert [p.name for p in tmp_path.iterdir()] == ["run"]  # no temporary directory left


@pytest.mark.slow
def test_5_audit_fails_a_run_directory_without_its_summary(mcap_run: Path, tmp_path: Path) -> None:
    d = tmp_path / "run"
    shutil.copytree(mcap_run, d)
    (d / L.RUN_SUMMARY).unlink()
    fails = {c.name for c in audit([d]).checks if not c.ok}
    assert "summary" in fails


# -- 6: denial of service --
@pytest.mark.slow
@pytest.mark.parametrize("kind", ["fifo", "/dev/zero", "/dev/urandom"])
def test_6_special_files_as_inputs_are_refused_at_once(tmp_path: Path, kind: str) -> None:
    if kind == "fifo":
        path = tmp_path / "in.fifo"
        os.mkfifo(path)
    else:
        path = Path(kind)
    for args in (
        ["info", str(path)],
        ["run", str(path), "--kitchen", str(REPO / "foon/examples/kitchen.json"), "--goal", "x"],
        ["replay", str(path) + ".mcap" if kind == "fifo" else str(path)],
        ["audit", str(path)],
    ):
        if kind == "fifo" and args[0] == "replay":
            os.mkfifo(tmp_path / "in.fifo.mcap")
        res = cli(*args, timeout=30)
        assert res.returncode == 2, (args, res.stderr)
        assert len(res.stderr.strip().splitlines()) == 1


def _zstd_bomb(dst: Path, size: int) -> Path:
    """A foon-looking MCAP whose one chunk decompresses to ``size`` zero bytes (a few KB on disk)."""
    import zstandard

    cobj = zstandard.ZstdCompressor(level=3).compressobj()
    block = bytes(1 << 20)
    parts = [cobj.compress(block) for _ in range(size >> 20)]
    parts.append(cobj.flush())
    comp = b"".join(parts)
    f = io.BytesIO()
    f.write(MAGIC)
    _record(f, 0x01, _s(b"") + _s(b"foon"))
    body_ = struct.pack("<QQQI", 0, 0, size, 0) + _s(b"zstd") + struct.pack("<Q", len(comp)) + comp
    _record(f, 0x06, body_)
    _record(f, 0x0F, struct.pack("<I", 0))
    _record(f, 0x02, struct.pack("<QQI", 0, 0, 0))
    f.write(MAGIC)
    dst.write_bytes(f.getvalue())
    return dst


def _s(b: bytes) -> bytes:
    return struct.pack("<I", len(b)) + b


def _record(f: io.BytesIO, op: int, body_: bytes) -> None:
    f.write(struct.pack("<BQ", op, len(body_)) + body_)


def _limit_memory() -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))


@pytest.mark.slow
def test_6_a_decompression_bomb_is_refused_within_bounded_memory(tmp_path: Path) -> None:
    bomb = _zstd_bomb(tmp_path / "bomb.mcap", 2100 << 20)
    assert bomb.stat().st_size < 200_000
    for cmd in ("replay", "audit"):
        res = cli(cmd, str(bomb), timeout=60, preexec_fn=_limit_memory)
        assert res.returncode in (1, 2) and "Traceback" not in res.stderr, res.stderr[-500:]


@pytest.mark.slow
def test_6_resim_refuses_a_recorded_timestep_that_would_never_end(fresh_run: Path, tmp_path: Path) -> None:
    def tiny_step(ms: list) -> list:
        out = []
        for m in ms:
            if m.topic == L.TOPIC_RUN:
                d = body(m)
                d["settings"]["timestep"] = 1e-9
                m = with_body(m, d)
            out.append(m)
        return out

    bad = rewrite(tmp_path / "run.mcap", tiny_step, src=fresh_run / L.RUN_MCAP)
    res = cli("replay", str(bad), "--resim", timeout=60)
    assert res.returncode == 2 and "settings.timestep" in res.stderr, res.stderr[-500:]


def test_6_follow_never_sleeps_for_longer_than_a_few_seconds(monkeypatch: pytest.MonkeyPatch) -> None:
    from executor.offline.replay import FURow, Timeline
    from foon_cli import replay as cmd

    slept: list[float] = []
    monkeypatch.setattr(cmd.time, "sleep", slept.append)
    row = FURow(0, 0, 0, "mix", None, "succeeded", "", (), (), 0, 10**18, 1)
    cmd.render(Timeline("x", "mcap", "complete", False, None, {}, (row,), (), None), follow=True, speed=1e-3)
    assert slept and max(slept) <= 5.0


@pytest.mark.parametrize(
    "text",
    ["[" * 1000 + "]" * 1000, "[" + "9" * 5000 + "]", '[{"label": "x", "states": [], "n": 1e400}]', "[NaN]"],
    ids=["deep", "huge-int", "1e400", "nan"],
)
def test_6_hostile_json_is_one_line(tmp_path: Path, text: str, capsys: pytest.CaptureFixture[str]) -> None:
    k = tmp_path / "kitchen.json"
    k.write_text(text)
    ex = REPO / "foon" / "examples"
    rc, _, err = run_cli(capsys, "run", str(ex / "kitchen_foon.txt"), "--kitchen", str(k), "--goal", "salad")
    one_line_error(rc, err)
    assert "kitchen.json" in err


@pytest.mark.parametrize(
    "args",
    [
        ["run", "--max-retries", "1000000000"],
        ["run", "--max-replans", "-1"],
        ["replay", str(GOLDEN), "--speed", "nan"],
        ["replay", str(GOLDEN), "--speed", "inf"],
        ["info", "--top", "99999999999"],
    ],
)
def test_6_flags_are_bounded(args: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    rc, _, err = run_cli(capsys, *args)
    one_line_error(rc, err)


# -- 7: every field of a recording is checked before use --
def test_7_a_crc_valid_mcap_with_a_bare_run_header_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def bare(ms: list) -> list:
        return [with_body(m, {"run_id": "x"}) if m.topic == L.TOPIC_RUN else m for m in ms]

    bad = rewrite(tmp_path / "bare.mcap", bare)
    for cmd in (["replay", str(bad)], ["diff", str(bad), str(GOLDEN / L.RUN_MCAP)]):
        rc, _, err = run_cli(capsys, *cmd)
        one_line_error(rc, err)
        assert "bare.mcap" in err and "/foon/run message 0" in err
    assert main(["audit", str(bad)]) == 1


@pytest.mark.slow
@pytest.mark.parametrize("fus", [[{}], "a string", [{"index": float("nan")}], [{"index": 1e300}]])
def test_7_a_broken_summary_json_fails_the_audit_naming_the_field(
    mcap_run: Path, tmp_path: Path, fus
) -> None:
    d = tmp_path / "run"
    shutil.copytree(mcap_run, d)
    s = json.loads((d / L.RUN_SUMMARY).read_text())
    s["fus"] = fus
    (d / L.RUN_SUMMARY).write_text(json.dumps(s))
    rep = audit([d])
    bad = [c for c in rep.checks if not c.ok]
    assert [c.name for c in bad] == ["agreement"] and "summary" in bad[0].detail


@pytest.mark.slow
def test_7_a_footer_pointing_past_the_end_is_reported(fresh_run: Path, tmp_path: Path) -> None:
    data = bytearray((fresh_run / L.RUN_MCAP).read_bytes())
    foot = len(data) - len(MAGIC) - 29
    struct.pack_into("<Q", data, foot + 9, len(data) * 4)  # summary_start
    bad = tmp_path / "run.mcap"
    bad.write_bytes(bytes(data))
    rep = audit([bad])
    assert not rep.ok
    res = cli("replay", str(bad))
    assert res.returncode in (1, 2) and "Traceback" not in res.stderr


# -- 8: replay, diff and --to-rrd check CRCs; the data-section CRC is written --
@pytest.mark.slow
def test_8_the_data_section_crc_is_written(fresh_run: Path) -> None:
    from executor.read.mcap_checks import data_section_crc

    with (fresh_run / L.RUN_MCAP).open("rb") as f:
        assert data_section_crc(f) not in (0, None)


@pytest.mark.slow
def test_8_no_flipped_byte_reads_back_as_complete_altered_data(fresh_run: Path, tmp_path: Path) -> None:
    """What replay, diff and --to-rrd read (``read_recording``): a flipped byte is an error, or
    reported damage, or the messages come back exactly as written (poses included)."""
    from executor.read import read_recording

    src = (fresh_run / L.RUN_MCAP).read_bytes()
    want = [(m.topic, m.log_time, m.data) for m in read_mcap(fresh_run / L.RUN_MCAP, keep_raw=True).order]
    n = 200 if os.environ.get("CI") else 60
    bad = tmp_path / "flip.mcap"
    altered = []
    for k in range(n):
        pos = len(MAGIC) + (k * 7919) % (len(src) - 2 * len(MAGIC))
        d = bytearray(src)
        d[pos] ^= 0x5A
        bad.write_bytes(bytes(d))
        try:
            rec = read_recording(bad, keep_raw=True)
        except FoonError:
            continue
        got = [(m.topic, m.log_time, m.data) for m in rec.order]
        if rec.complete and rec.error is None and got != want:
            altered.append(pos)
    assert not altered, f"flipped bytes at {altered[:10]} read back as complete, altered data"


# -- 9: recordings from elsewhere --
def _foreign(dst: Path, **kw) -> Path:
    with dst.open("wb") as f:
        w = Writer(f, compression=CompressionType.ZSTD, **kw)
        w.start(profile="ros2", library="elsewhere")
        sid = w.register_schema("pkg/Msg", "jsonschema", b'{"type": "object"}')
        cid = w.register_channel("/chatter", "json", sid)
        for i in range(50):
            w.add_message(cid, i * 1000, b'{"n": %d}' % i, i * 1000, i + 7)  # sequences from 7
        w.add_attachment(0, 0, "notes.txt", "text/plain", b"hello")
        w.finish()
    return dst


def _handmade(
    dst: Path, *, pad_attachment: int = 0, unknown_op: bool = False, compression: bytes = b""
) -> Path:
    """A small MCAP written record by record: an attachment (optionally padded after its CRC, with
    an attachment index in the summary), a chunk, an unknown opcode between records."""
    f = io.BytesIO()
    f.write(MAGIC)
    _record(f, 0x01, _s(b"") + _s(b"handmade"))
    if unknown_op:
        _record(f, 0x80, b"future record, skip me")
    schema = struct.pack("<H", 1) + _s(b"pkg/Msg") + _s(b"jsonschema") + _s(b'{"type":"object"}')
    channel = struct.pack("<HH", 1, 1) + _s(b"/chatter") + _s(b"json") + struct.pack("<I", 0)
    msg = struct.pack("<HIQQ", 1, 0, 5, 5) + b'{"n": 1}'
    inner = b"".join(struct.pack("<BQ", op, len(b)) + b for op, b in ((3, schema), (4, channel), (5, msg)))
    _record(
        f,
        0x06,
        struct.pack("<QQQI", 5, 5, len(inner), zlib.crc32(inner))
        + _s(compression)
        + struct.pack("<Q", len(inner))
        + inner,
    )
    att_at = f.tell()
    fields = struct.pack("<QQ", 0, 0) + _s(b"notes.txt") + _s(b"text/plain") + struct.pack("<Q", 5) + b"hello"
    att = fields + struct.pack("<I", zlib.crc32(fields)) + b"\0" * pad_attachment
    _record(f, 0x09, att)
    att_len = f.tell() - att_at
    _record(f, 0x0F, struct.pack("<I", 0))
    summary_start = f.tell()
    _record(
        f,
        0x0A,
        struct.pack("<QQQQ", att_at, att_len, 0, 0)
        + struct.pack("<Q", 5)
        + _s(b"notes.txt")
        + _s(b"text/plain"),
    )
    _record(f, 0x02, struct.pack("<QQI", summary_start, 0, 0))
    f.write(MAGIC)
    dst.write_bytes(f.getvalue())
    return dst


def _integrity(path: Path) -> dict[str, bool]:
    return {c.name: c.ok for c in audit([path]).checks}


@pytest.mark.parametrize(
    "make",
    [
        lambda p: _foreign(p),
        lambda p: _foreign(p, index_types=IndexType.NONE),  # the message index is optional
        lambda p: _foreign(p, enable_crcs=False),  # chunk CRC 0: none
        lambda p: _foreign(p, use_chunking=False),
        lambda p: _handmade(p, pad_attachment=16),  # padding after an attachment's CRC
        lambda p: _handmade(p, unknown_op=True),  # unknown opcodes are skipped
    ],
    ids=["plain", "no-message-index", "chunk-crc-0", "unchunked", "attachment-padding", "unknown-opcode"],
)
def test_9_spec_valid_mcap_never_fails_integrity(
    tmp_path: Path, make, capsys: pytest.CaptureFixture[str]
) -> None:
    p = make(tmp_path / "other.mcap")
    checks = _integrity(p)
    assert checks["integrity"] and checks["truncation"], audit([p]).to_dict()
    assert checks["foon"] is False  # but it is not a foon recording
    for cmd in (["replay", str(p)], ["diff", str(p), str(GOLDEN / L.RUN_MCAP)]):
        rc, _, err = run_cli(capsys, *cmd)
        one_line_error(rc, err)
        assert "not a foon recording" in err


def test_9_an_unknown_compression_is_an_error_not_raw_data(tmp_path: Path) -> None:
    p = _handmade(tmp_path / "brotli.mcap", compression=b"brotli")
    checks = _integrity(p)
    assert not checks["integrity"]
    assert "unknown compression 'brotli'" in {c.name: c.detail for c in audit([p]).checks}["integrity"]


@pytest.mark.slow
def test_9_a_non_foon_rrd_is_not_a_foon_recording(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import rerun as rr

    p = tmp_path / "other.rrd"
    rec = rr.RecordingStream("elsewhere")
    rec.save(p)
    rec.log("points", rr.Points3D([[0, 0, 0]]))
    rec.flush()
    rec.disconnect()
    rc, _, err = run_cli(capsys, "replay", str(p))
    one_line_error(rc, err)
    assert "not a foon recording" in err


# -- 10: .rrd --
@pytest.mark.slow
def test_10_a_damaged_rrd_never_takes_the_process_down(tmp_path: Path) -> None:
    """rerun-sdk panics (exit 134) on some damaged files; replay and audit must stay in 0/1/2."""
    src = (GOLDEN / L.RUN_RRD).read_bytes()
    bad = tmp_path / "-flip.rrd"  # a name that looks like an option, too
    flips = [(166395, 0x10), (40, 0xFF), (len(src) // 2, 0xFF), (len(src) - 20, 0xFF)]
    if os.environ.get("CI"):
        flips += [(16, 0xFF), (300, 0xFF), (len(src) // 3, 0xFF), (len(src) - 200, 0xFF)]
    for pos, mask in flips:
        d = bytearray(src)
        d[pos] ^= mask
        bad.write_bytes(bytes(d))
        res = cli("replay", "./" + bad.name, cwd=tmp_path, timeout=120)
        assert res.returncode in (0, 1, 2), (pos, res.returncode, res.stderr[-300:])
        assert "Traceback" not in res.stderr and "panicked" not in res.stderr
        assert audit([bad]).checks  # in this process: the .rrd is decoded in a child


# a recording from the repository's history with one bit flipped that makes rerun-sdk 0.46 abort
# (SIGABRT, exit 134) when the file is read in-process
PANIC_COMMIT, PANIC_POS, PANIC_MASK = "1070f2e", 166395, 0x10


@pytest.mark.slow
def test_10_an_rrd_that_aborts_the_rerun_reader_is_one_line(tmp_path: Path) -> None:
    got = subprocess.run(
        ["git", "-C", str(REPO), "show", f"{PANIC_COMMIT}:recordings/golden/run.rrd"],
        capture_output=True,
        check=False,
    )
    if got.returncode != 0:
        pytest.skip("no git history to take the aborting .rrd from")
    d = bytearray(got.stdout)
    d[PANIC_POS] ^= PANIC_MASK
    bad = tmp_path / "abort.rrd"
    bad.write_bytes(bytes(d))
    probe = subprocess.run(
        [sys.executable, "-c", f"from executor.read.rrd import read_rrd; read_rrd({str(bad)!r})"],
        capture_output=True,
        env=ENV,
        check=False,
    )
    assert probe.returncode == -signal.SIGABRT  # what reading it in-process does
    res = cli("replay", str(bad))
    assert res.returncode == 2 and res.stderr.count("\n") == 1, res.stderr
    assert "the .rrd cannot be decoded" in res.stderr
    fails = {c.name: c.detail for c in audit([bad]).checks if not c.ok}
    assert "cannot be decoded" in fails["integrity"]


@pytest.mark.slow
@pytest.mark.parametrize("damage", ["append", "overwrite"])
def test_10_garbage_appended_or_overwritten_does_not_audit_clean(tmp_path: Path, damage: str) -> None:
    d = bytearray((GOLDEN / L.RUN_RRD).read_bytes())
    if damage == "append":
        d += os.urandom(3000)
    else:
        d[len(d) // 2 : len(d) // 2 + 64] = b"\xff" * 64
    p = tmp_path / "run.rrd"
    p.write_bytes(bytes(d))
    assert not audit([p]).ok


# -- 11: paths from file contents --
@pytest.mark.slow
def test_11_resim_opens_no_path_the_recording_names(fresh_run: Path, tmp_path: Path) -> None:
    from executor.offline.resim import resim

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    renamed = {}
    for name in ("kitchen_foon.txt", "kitchen.json", "motions.txt", "utensils.txt", "goals.json"):
        src = REPO / "foon" / "examples" / name
        if src.is_file():
            renamed[name] = elsewhere / f"moved-{name}"
            shutil.copy(src, renamed[name])

    def point_elsewhere(ms: list) -> list:
        out = []
        for m in ms:
            if m.topic == L.TOPIC_RUN:
                d = body(m)
                for i in d["inputs"]:
                    i["path"] = str(renamed[Path(i["path"]).name])
                m = with_body(m, d)
            out.append(m)
        return out

    rec_dir = tmp_path / "rec"
    rec_dir.mkdir()
    bad = rewrite(rec_dir / "run.mcap", point_elsewhere, src=fresh_run / L.RUN_MCAP)
    with pytest.raises(FoonError, match="not found in"):
        resim(read_mcap(bad, keep_raw=True))
    res = resim(read_mcap(bad, keep_raw=True), inputs=elsewhere)  # the user says where
    assert res.messages > 0 and res.status  # re-run (tree sources name the files' new names)


# -- 12: output to the terminal --
def test_12_markup_and_escape_sequences_from_files_are_shown_not_obeyed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    p = tmp_path / "evil.txt"
    p.write_text(
        "//\nO\tred [red]x[/red] \x1b[31mevil [/b]\t1\nS\tmixed\n"
        "M\tmix\t<Assumed>\nO\tbowl\t1\nS\tempty\n//\n"
    )
    rc, out, err = run_cli(capsys, "info", str(p))
    assert rc == 0, err
    assert "[red]x[/red]" in out and "[/b]" in out
    assert "\x1b" not in out + err


# -- 13: every output path checked before the work starts; SIGINT --
def test_13_a_directory_named_run_mcap_is_found_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import executor.run_api

    def no_simulation(*a: object, **k: object) -> None:
        raise AssertionError("the run started before its directory was checked")

    monkeypatch.setattr(executor.run_api, "execute_with", no_simulation)
    d = tmp_path / "run"
    (d / L.RUN_MCAP).mkdir(parents=True)
    rc, _, err = run_cli(capsys, "run", "--goal", "salad", "--out", str(d))
    one_line_error(rc, err)  # refused before simulating anything


def test_13_to_rrd_never_replaces_a_special_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fifo = tmp_path / "out.rrd"
    os.mkfifo(fifo)
    rc, _, err = run_cli(capsys, "replay", str(GOLDEN), "--to-rrd", str(fifo))
    one_line_error(rc, err)
    assert fifo.is_fifo()


# the CLI with Ctrl-C as at a terminal: a test run started in the background of a non-interactive
# shell (nohup, `&`, some CI runners) inherits SIGINT ignored, and Python keeps it ignored
INTERRUPTIBLE_CLI = (
    "import runpy, signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
    "sys.argv[0] = 'foon'; runpy.run_module('foon_cli', run_name='__main__', alter_sys=True)"
)


def _run_under_way(cli: list[str], d: Path) -> subprocess.Popen[bytes]:
    """``foon run`` of the example into ``d``, returned once a few FUs are in its partial MCAP."""
    args = ["run", "--goal", "salad", "--seed", "8", "--camera", "--out", str(d)]
    proc = subprocess.Popen([*cli, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        found = list(d.parent.glob(f".{d.name}.*.tmp/.{L.RUN_MCAP}.partial"))
        if found and found[0].stat().st_size > 20_000:  # under way: a few FUs in the file
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be stopped"
    return proc


@pytest.mark.slow
def test_13_sigint_exits_130_with_an_audit_failing_partial(fresh_run: Path, tmp_path: Path) -> None:
    d = tmp_path / "run"
    shutil.copytree(fresh_run, d)
    before = tree_of(d)
    proc = _run_under_way([sys.executable, "-c", INTERRUPTIBLE_CLI], d)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert tree_of(d) == before
    partial = tmp_path / "run.partial"
    last = err.decode(errors="replace").strip().splitlines()[-1]
    assert last.startswith("foon: interrupted") and f"{partial}/" in last, err  # it says where
    assert (partial / f".{L.RUN_MCAP}.partial").is_file()
    assert audit([partial]).ok is False
    assert cli("replay", str(partial)).returncode in (0, 1)  # usable: the FUs before the interrupt


@pytest.mark.slow
def test_13_sigterm_keeps_the_partial_and_leaves_no_lock(fresh_run: Path, tmp_path: Path) -> None:
    """`timeout`, `kill` or a scheduler ending a run: as Ctrl-C, not a death that leaves the lock
    and the temporary directory beside the output."""
    d = tmp_path / "run"
    shutil.copytree(fresh_run, d)
    before = tree_of(d)
    proc = _run_under_way([sys.executable, "-m", "foon_cli"], d)
    proc.terminate()
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert tree_of(d) == before
    last = err.decode(errors="replace").strip().splitlines()[-1]
    assert last.startswith("foon: terminated") and f"{tmp_path / 'run.partial'}/" in last, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run", "run.partial"]  # no lock, no .tmp


# -- issue 25: nothing written outside the inputs and outputs; sweep directories; bounds --
@pytest.mark.slow
def test_25_reading_recordings_writes_nothing_in_home(tmp_path: Path) -> None:
    """rerun-sdk's analytics wrote ~/.config/rerun and ~/.local/share/rerun/analytics/<uuid>.json
    from the `rerun rrd verify` child of every audit of a .rrd."""
    home = tmp_path / "home"
    home.mkdir()
    env = {k: v for k, v in ENV.items() if not k.startswith("XDG_") and k != "CI"}
    env["HOME"] = str(home)
    for args in (
        ["audit", str(GOLDEN)],
        ["replay", str(GOLDEN / L.RUN_RRD)],
        ["diff", str(GOLDEN / L.RUN_RRD), str(GOLDEN / L.RUN_MCAP)],
    ):
        res = subprocess.run(
            [sys.executable, "-m", "foon_cli", *args], capture_output=True, text=True, env=env, timeout=300
        )
        assert res.returncode in (0, 1), res.stderr
        assert list(home.rglob("*")) == [], (args, list(home.rglob("*")))


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sweep") / "s"
    res = cli(
        "sweep", "--goal", "whipped cream", "--methods", "h1", "--seeds", "0-1", "--out", str(out), "--json"
    )
    assert res.returncode == 0, res.stderr
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", ["journal.jsonl", "runs.parquet", "sweep.json", ".lock"])
@pytest.mark.parametrize("cmd", ["report", "diff", "resume"])
def test_25_a_fifo_in_a_sweep_directory_is_refused_at_once(
    tiny_sweep: Path, tmp_path: Path, name: str, cmd: str
) -> None:
    d = tmp_path / "s"
    shutil.copytree(tiny_sweep, d)
    (d / name).unlink()
    os.mkfifo(d / name)
    args = {
        "report": ["sweep", "report", str(d), "--json", "--out", str(tmp_path / "rep")],
        "diff": ["sweep", "diff", str(tiny_sweep), str(d)],
        "resume": ["sweep", "--goal", "whipped cream", "--methods", "h1", "--seeds", "0-1", "--out", str(d)],
    }[cmd]
    if name == ".lock" and cmd != "resume":
        return  # only a writer takes the lock
    res = cli(*args, timeout=120)  # the FIFO was opened and read: a hang, caught by the timeout
    assert res.returncode == 2, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "not a regular file" in res.stderr, res.stderr
    assert (d / name).is_fifo()


@pytest.mark.slow
def test_25_a_resumed_sweep_never_records_a_case_twice(tiny_sweep: Path, tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    d = tmp_path / "s"
    shutil.copytree(tiny_sweep, d)
    journal = d / "journal.jsonl"
    journal.write_text(journal.read_text() * 2)  # every case twice (a journal merged by hand)
    (d / "runs.parquet").write_bytes(b"not parquet")
    res = cli(
        "sweep", "--goal", "whipped cream", "--methods", "h1", "--seeds", "0-2", "--out", str(d), "--json"
    )
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["ran"] == 1
    keys = [
        tuple(r[k] for k in ("goal", "method", "semantics", "seed"))
        for r in pq.read_table(d / "runs.parquet").to_pylist()
    ]
    assert sorted(keys) == sorted(set(keys)) and len(keys) == 3


def test_25_a_goals_file_over_the_limit_stops_at_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from foon.companions import MAX_GOALS

    goals = tmp_path / "goals.json"
    goals.write_text(json.dumps([{"label": "salad"}] * (MAX_GOALS + 1)))
    rc, _, err = run_cli(capsys, "retrieve", "--goals", str(goals), "--json")
    one_line_error(rc, err)
    assert f"at most {MAX_GOALS:,}" in err


def test_25_diff_refuses_a_whole_foon_before_parsing_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from executor.offline.diff import MAX_UNITS

    unit = "O\tbowl\t1\nS\tempty\nM\tpick-up\nO\tbowl\t1\nS\tin hand\n//\n"
    big = tmp_path / "big.txt"
    big.write_text("//\n" + unit * (MAX_UNITS + 1))
    rc, _, err = run_cli(capsys, "diff", str(big), str(big))
    one_line_error(rc, err)
    assert f"at most {MAX_UNITS:,} FUs" in err


@pytest.mark.slow
def test_25_pairing_changed_fus_is_linear_in_the_block(monkeypatch: pytest.MonkeyPatch) -> None:
    """Step 2 of the diff compared every A-FU of a replaced block with every B-FU (160,000 units:
    2.6e10 comparisons); now with at most 2 * PAIR_WINDOW + 1 of them."""
    from executor.offline import diff as D
    from foon.model import FoonObject, FunctionalUnit, Motion

    calls = 0
    real = D._similarity

    def counted(x: FunctionalUnit, y: FunctionalUnit) -> float:
        nonlocal calls
        calls += 1
        return real(x, y)

    monkeypatch.setattr(D, "_similarity", counted)
    n = 3000

    def units(tag: str) -> list[D.Step]:
        return [
            D.Step(
                FunctionalUnit((FoonObject.make(f"{tag}{i}"),), Motion("mix"), (FoonObject.make(f"o{i}"),))
            )
            for i in range(n)
        ]

    res = D.diff_sides(D.Side("a", "tree", tuple(units("a"))), D.Side("b", "tree", tuple(units("b"))))
    assert res.counts()["changed"] == n  # every FU paired with its counterpart (same output)
    assert calls <= 2 * n * (2 * D.PAIR_WINDOW + 1)


@pytest.mark.slow
def test_25_a_script_whose_run_fails_on_a_full_disk_exits(tmp_path: Path) -> None:
    """`executor.run` from a script onto a full file system: the FoonError, then the interpreter
    exits (it could hang for ever in rerun-sdk's stream clean-up after its writer died)."""
    script = tmp_path / "script.py"
    script.write_text(
        "import sys, executor, foon\n"
        "problem = foon.load_problem(goal='salad')\n"
        "tree = foon.retrieve(problem, 'h1')\n"
        "for seed in (5, 6):\n"
        "    try:\n"
        "        executor.run(tree, problem, seed=seed, out=sys.argv[1] + str(seed))\n"
        "    except foon.FoonError as e:\n"
        "        print('error:', e)\n"
    )
    res = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "run")],
        capture_output=True,
        text=True,
        env=ENV,
        timeout=400,  # two runs of a few seconds each; only a hang at exit reaches this
        preexec_fn=_limit_file_size,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.count("error:") == 2 and "nothing was committed" in res.stdout
