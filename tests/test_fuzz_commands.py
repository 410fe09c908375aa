"""Fuzzing every command with hostile files and flags (issue 11).

Each example writes generated or mutated files — FOON text, kitchen/goals/tree JSON, motion tables,
MCAP (damaged copies of a real recording), summary.json, .rrd — and runs a ``foon`` command on them
in this process. The properties: the exit code is 0, 1 or 2; no exception escapes (no traceback);
on exit 2 stderr is exactly one line and nothing was written; memory and time stay bounded.

Example counts follow ``tests/profiles.py``: a tenth locally (the module takes about a minute), the
full count in CI.
"""

from __future__ import annotations

import json
import resource
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import examples

from executor.record import layout as L
from foon_cli.cli import main

REPO = Path(__file__).resolve().parents[1]
GOLDEN = REPO / "recordings" / "golden"
EXAMPLES = REPO / "foon" / "examples"

FUZZ = settings(
    max_examples=examples(600),  # 60 locally (about a minute for the module), 600 in CI
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
FEW = settings(FUZZ, max_examples=examples(60) // 4)  # each .rrd read costs a child process: 5 / 15
MEMORY_GROWTH_MAX = 1 << 30  # bytes of peak RSS the whole module may add
TIME_MAX_S = 30.0  # per command


def snapshot(d: Path) -> dict[str, int]:
    return {str(p.relative_to(d)): p.stat().st_size for p in d.rglob("*") if not p.is_symlink()}


def run_foon(args: list[str], workdir: Path, capsys: pytest.CaptureFixture[str]) -> int:
    """Run one command; check the exit code, the one-line error, nothing written on exit 2."""
    import time

    before = snapshot(workdir)
    t0 = time.monotonic()
    try:
        rc = main(args)
    except SystemExit as e:  # argparse
        rc = int(e.code or 0)
    elapsed = time.monotonic() - t0
    _, err = capsys.readouterr()
    assert rc in (0, 1, 2), (args, rc, err)
    assert "Traceback" not in err
    assert elapsed < TIME_MAX_S, (args, elapsed)
    if rc == 2:
        lines = err.strip("\n").split("\n")
        assert len(lines) == 1 and lines[0].startswith("foon: error: "), (args, err)
        assert snapshot(workdir) == before, (args, "wrote files on exit 2")
    return rc


@pytest.fixture(scope="module")
def rss0() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


@pytest.fixture(autouse=True)
def memory_bounded(rss0: int):
    yield
    now = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    assert now - rss0 < MEMORY_GROWTH_MAX, f"peak memory grew by {(now - rss0) >> 20} MiB"


# -- damage strategies --
@st.composite
def damaged(draw: st.DrawFn, data: bytes) -> bytes:
    kind = draw(st.sampled_from(["flip", "truncate", "overwrite", "append", "insert", "random"]))
    d = bytearray(data)
    n = len(d)
    if kind == "flip":
        for pos in draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=4)):
            d[pos] ^= draw(st.integers(1, 255))
    elif kind == "truncate":
        d = d[: draw(st.integers(0, n - 1))]
    elif kind == "overwrite":
        at = draw(st.integers(0, n - 1))
        blob = draw(st.binary(min_size=1, max_size=256))
        d[at : at + len(blob)] = blob
    elif kind == "append":
        d += draw(st.binary(min_size=1, max_size=4096))
    elif kind == "insert":
        at = draw(st.integers(0, n))
        d[at:at] = draw(st.binary(min_size=1, max_size=64))
    else:
        d = bytearray(draw(st.binary(max_size=2048)))
    return bytes(d)


JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=20),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=10), kids, max_size=4),
    max_leaves=20,
)
OBJ = st.fixed_dictionaries(
    {"label": st.text(max_size=12)},
    optional={
        "states": st.lists(st.one_of(st.text(max_size=8), JSON), max_size=3),
        "ingredients": JSON,
        "container": JSON,
    },
)
JSON_DOC = st.one_of(JSON, st.lists(OBJ, max_size=4), st.lists(JSON, max_size=3))
MCAP_SRC = (GOLDEN / L.RUN_MCAP).read_bytes()
RRD_SRC = (GOLDEN / L.RUN_RRD).read_bytes()
FOON_SRC = (EXAMPLES / "kitchen_foon.txt").read_bytes()


# -- MCAP --
@FUZZ
@given(data=damaged(MCAP_SRC), cmd=st.sampled_from(["replay", "replay-json", "audit", "diff", "to-rrd"]))
def test_damaged_mcap_every_command(tmp_path: Path, capsys, data: bytes, cmd: str) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    p = work / "run.mcap"
    p.write_bytes(data)
    args = {
        "replay": ["replay", str(p)],
        "replay-json": ["replay", str(p), "--json"],
        "audit": ["audit", str(p)],
        "diff": ["diff", str(p), str(GOLDEN / L.RUN_MCAP)],
        "to-rrd": ["replay", str(p), "--to-rrd", str(work / "out.rrd")],
    }[cmd]
    run_foon(args, work, capsys)


@FUZZ
@given(summary=st.one_of(JSON, st.builds(lambda fus: {"fus": fus}, JSON)), raw=st.booleans())
def test_hostile_summary_json_audit(tmp_path: Path, capsys, summary, raw: bool) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    shutil.copy(GOLDEN / L.RUN_MCAP, work / L.RUN_MCAP)
    text = json.dumps(summary) if not raw else json.dumps(summary)[:-1]
    (work / L.RUN_SUMMARY).write_text(text)
    assert run_foon(["audit", str(work)], work, capsys) in (1, 2)


# -- .rrd --
@FEW
@given(data=damaged(RRD_SRC), cmd=st.sampled_from(["replay", "audit", "diff"]))
def test_damaged_rrd_every_command(tmp_path: Path, capsys, data: bytes, cmd: str) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    p = work / "run.rrd"
    p.write_bytes(data)
    args = {
        "replay": ["replay", str(p)],
        "audit": ["audit", str(p)],
        "diff": ["diff", str(p), str(GOLDEN / L.RUN_RRD)],
    }[cmd]
    run_foon(args, work, capsys)


# -- FOON text, companions, task trees --
@FUZZ
@given(data=damaged(FOON_SRC), cmd=st.sampled_from(["info", "retrieve", "check"]))
def test_damaged_foon_text(tmp_path: Path, capsys, data: bytes, cmd: str) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    p = work / "f.txt"
    p.write_bytes(data)
    args = {
        "info": ["info", str(p)],
        "retrieve": ["retrieve", str(p), "--kitchen", str(EXAMPLES / "kitchen.json"), "--goal", "salad"],
        "check": ["check", str(p)],
    }[cmd]
    run_foon(args, work, capsys)


@FUZZ
@given(doc=JSON_DOC, role=st.sampled_from(["kitchen", "goals", "tree", "goal-flag", "diff"]))
def test_hostile_json_inputs(tmp_path: Path, capsys, doc, role: str) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    p = work / "doc.json"
    p.write_text(json.dumps(doc))
    foon_file = str(EXAMPLES / "kitchen_foon.txt")
    kitchen = str(EXAMPLES / "kitchen.json")
    args = {
        "kitchen": ["retrieve", foon_file, "--kitchen", str(p), "--goal", "salad"],
        "goals": ["retrieve", foon_file, "--kitchen", kitchen, "--goals", str(p)],
        "tree": ["check", str(p)],
        "diff": ["diff", str(p), str(p)],
        "goal-flag": ["retrieve", foon_file, "--kitchen", kitchen, "--goal", json.dumps(doc)],
    }[role]
    run_foon(args, work, capsys)


@FUZZ
@given(
    text=st.text(alphabet=st.sampled_from("abc \t\n0123456789.-eE+nNaIf\r\x00é"), max_size=200),
    role=st.sampled_from(["motions", "utensils"]),
)
def test_hostile_motion_and_utensil_tables(tmp_path: Path, capsys, text: str, role: str) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    p = work / "table.txt"
    p.write_text(text)
    args = ["retrieve", str(EXAMPLES / "kitchen_foon.txt"), "--kitchen", str(EXAMPLES / "kitchen.json")]
    run_foon([*args, "--goal", "salad", f"--{role}", str(p)], work, capsys)


NUMBERS = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "1e400", "-1", "0", "1e-400", "0x10", "", " ", "1_000"]),
    st.integers().map(str),
    st.floats().map(str),
    st.text(max_size=8),
)


@FUZZ
@given(value=NUMBERS, flag=st.sampled_from(["speed", "top", "max-depth", "max-retries", "seed"]))
def test_hostile_flag_values(tmp_path: Path, capsys, value: str, flag: str) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    foon_file = str(EXAMPLES / "kitchen_foon.txt")
    args = {
        "speed": ["replay", str(GOLDEN / L.RUN_MCAP), f"--speed={value}"],
        "top": ["info", foon_file, f"--top={value}"],
        "max-depth": ["retrieve", "--goal", "salad", "--method", "ids", f"--max-depth={value}"],
        # a valid value would start a run: these two only check that a bad one is refused at once
        "max-retries": ["run", "--goal", "salad", "--out", str(work / "r"), f"--max-retries={value}"],
        "seed": ["run", "--goal", "salad", "--out", str(work / "r"), f"--seed={value}"],
    }[flag]
    if flag in ("max-retries", "seed"):
        try:
            ok = 0 <= int(value) <= (100 if flag == "max-retries" else 2**63 - 1)
        except ValueError:
            ok = False
        if ok:
            return
    run_foon(args, work, capsys)
