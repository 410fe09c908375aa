"""Fuzzing every command with hostile files and flags (issue 11).

Each example writes generated or mutated files — FOON text, kitchen/goals/tree JSON, motion tables,
MCAP (damaged copies of a real recording), summary.json, .rrd — and runs a ``foon`` command on them
in this process. The properties: the exit code is 0, 1 or 2; no exception escapes (no traceback);
on exit 2 stderr is exactly one line and nothing was written; memory stays bounded (a command that
hung would hang the test: no wall-clock limit is asserted, which a busy host would break).

Issue 25 added damaged sweep directories (every command reading one: ``sweep report``, ``report
--json``, ``sweep diff`` and a resumed ``sweep``), lone surrogates in every JSON input and hostile
regression baselines.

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


def snapshot(d: Path) -> dict[str, int]:
    return {str(p.relative_to(d)): p.stat().st_size for p in d.rglob("*") if not p.is_symlink()}


def run_foon(args: list[str], workdir: Path, capsys: pytest.CaptureFixture[str]) -> int:
    """Run one command; check the exit code, the one-line error, nothing written on exit 2."""
    before = snapshot(workdir)
    try:
        rc = main(args)
    except SystemExit as e:  # argparse
        rc = int(e.code or 0)
    _, err = capsys.readouterr()
    assert rc in (0, 1, 2), (args, rc, err)
    assert "Traceback" not in err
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


@pytest.mark.slow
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
@pytest.mark.slow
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


@pytest.mark.slow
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


# -- sweep directories (issue 25): every file under one is input --
SWEEP_FUZZ = settings(FUZZ, max_examples=examples(200))  # 20 locally, 200 in CI
SWEEP_ARGS = ["--goal", "whipped cream", "--methods", "h1", "--seeds", "0-2"]
ROW_FIELDS = [
    "goal",
    "method",
    "semantics",
    "seed",
    "status",
    "steps",
    "attempts",
    "sim_s",
    "reason",
    "error",
]
HOSTILE = st.one_of(
    JSON,
    st.sampled_from(["1", True, 1.5, -1, 10**30, None, ["smoothie"], {"a": 1}, "\ud800", "", "nope"]),
)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sweep") / "s"
    assert main(["sweep", *SWEEP_ARGS, "--out", str(out), "--json"]) == 0
    return out


@st.composite
def sweep_damage(draw: st.DrawFn, n_lines: int) -> tuple[str, int, object]:
    kind = draw(st.sampled_from(["row", "attempt", "record", "line", "append", "parquet", "manifest"]))
    line = draw(st.integers(0, n_lines - 1))
    if kind in ("row", "attempt"):
        return kind, line, (draw(st.sampled_from(ROW_FIELDS)), draw(HOSTILE))
    if kind == "record":
        return kind, line, draw(HOSTILE)
    if kind == "append":
        deep = '{"row": ' + "[" * 100_000 + "]" * 100_000 + "}"
        big = '{"row": {"seed": ' + "9" * 5000 + "}}"
        sur = '{"row": {"goal": "\\ud800", "method": "h1", "semantics": "strict", "seed": 7}, "attempts": []}'
        return kind, line, draw(st.sampled_from([deep, big, sur, "garbage", "[]", "{}"]))
    if kind == "manifest":
        field = draw(st.sampled_from(["format", "version", "settings", "axes", "plans", "goals", "inputs"]))
        return kind, line, (field, draw(HOSTILE))
    return kind, line, draw(st.sampled_from(["garbage", "truncate", "empty"]))


def damage_sweep(d: Path, kind: str, line: int, what: object) -> int:
    """Damage the sweep directory ``d``; returns how many of its journal lines are still untouched."""
    jpath = d / "journal.jsonl"
    lines = jpath.read_text().splitlines()
    if kind in ("row", "attempt", "record"):
        rec = json.loads(lines[line])
        if kind == "record":
            rec = what
        elif kind == "row":
            rec["row"][what[0]] = what[1]
        elif rec["attempts"]:
            rec["attempts"][0]["motion" if what[0] == "goal" else "rate"] = what[1]
        lines[line] = json.dumps(rec)
        jpath.write_text("\n".join(lines) + "\n")
        return len(lines) - 1
    if kind == "line":
        lines[line] = lines[line][: len(lines[line]) // 2] + "\x00}"
        jpath.write_text("\n".join(lines) + "\n")
        return len(lines) - 1
    if kind == "append":
        jpath.write_text("\n".join([*lines, str(what)]) + "\n")
        return len(lines)
    if kind == "manifest":
        m = json.loads((d / "sweep.json").read_text())
        m[what[0]] = what[1]
        (d / "sweep.json").write_text(json.dumps(m))
        return len(lines)
    p = d / "runs.parquet"
    data = {"garbage": b"PAR1 not really" * 50, "truncate": p.read_bytes()[:200], "empty": b""}[str(what)]
    p.write_bytes(data)
    return len(lines)


@pytest.mark.slow
@SWEEP_FUZZ
@given(data=st.data(), cmd=st.sampled_from(["report", "report-json", "diff", "resume"]))
def test_damaged_sweep_directory(tmp_path: Path, capsys, sweep_dir: Path, data, cmd: str) -> None:
    work = tmp_path / "w"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    d = work / "s"
    shutil.copytree(sweep_dir, d)
    n = len((d / "journal.jsonl").read_text().splitlines())
    kind, line, what = data.draw(sweep_damage(n))
    good = damage_sweep(d, kind, line, what)
    args = {
        "report": ["sweep", "report", str(d), "--out", str(work / "rep")],
        "report-json": ["sweep", "report", str(d), "--json", "--out", str(work / "rep")],
        "diff": ["sweep", "diff", str(sweep_dir), str(d), "--json"],
        "resume": ["sweep", *SWEEP_ARGS, "--out", str(d), "--json"],
    }[cmd]
    rc = run_foon(args, work, capsys)
    if kind == "manifest":
        return  # a damaged manifest may be refused (exit 2, naming the field)
    assert rc in ((0, 2) if cmd == "resume" else (0, 1)), (kind, what)  # report and diff never refuse
    if cmd in ("report", "report-json") and kind != "manifest":
        rep = json.loads((work / "rep" / "report.json").read_text())
        cases = sum(c["n"] + c["errors"] for c in rep["cells"])
        assert good <= cases <= n + (kind == "append"), (kind, what, cases)  # no good row lost
    if cmd == "resume" and rc == 0:
        keys = [
            tuple(json.loads(x)["row"][k] for k in ("goal", "method", "semantics", "seed"))
            for x in (d / "journal.jsonl").read_text().splitlines()[n:]
        ]
        assert len(keys) == len(set(keys))  # the cases it ran, once each


# -- lone surrogates in every JSON input (issue 25) --
SURROGATE_GOALS = '[{"label": "smoothie\\udfff", "states": ["blended"]}]'


SURROGATE_CASES = ["goals-retrieve", "goals-regress", "goals-run", "goals-sweep", "flag-retrieve"]
SURROGATE_CASES += ["flag-run", "flag-check", "kitchen", "tree-check", "tree-diff", "argv-bytes"]


@pytest.mark.parametrize("case", SURROGATE_CASES)
def test_lone_surrogates_are_one_line(tmp_path: Path, capsys, case: str) -> None:
    work = tmp_path / "w"
    work.mkdir()
    goals = tmp_path / "goals.json"
    goals.write_text(SURROGATE_GOALS)
    kitchen = tmp_path / "kitchen.json"
    kitchen.write_text((EXAMPLES / "kitchen.json").read_text().rstrip()[:-1] + ', {"label": "x\\udc80"}]')
    tree = tmp_path / "tree.json"
    tree.write_text((GOLDEN / "task_tree.json").read_text().replace('"salad"', '"salad\\ud800"', 1))
    flag = '{"label": "\\ud800"}'
    foon_file = str(EXAMPLES / "kitchen_foon.txt")
    args = {
        "goals-retrieve": ["retrieve", "--goals", str(goals)],
        "goals-regress": ["regress", "--goals", str(goals), "--baseline", str(work / "b")],
        "goals-run": ["run", "--goals", str(goals), "--out", str(work / "r")],
        "goals-sweep": ["sweep", "--goals", str(goals), "--seeds", "0", "--out", str(work / "s")],
        "flag-retrieve": ["retrieve", "--goal", flag],
        "flag-run": ["run", "--goal", flag, "--out", str(work / "r")],
        "flag-check": ["check", str(GOLDEN / "task_tree.json"), "--goal", flag],
        "kitchen": ["retrieve", foon_file, "--kitchen", str(kitchen), "--goal", "salad"],
        "tree-check": ["check", str(tree)],
        "tree-diff": ["diff", str(tree), str(GOLDEN / "task_tree.json")],
        "argv-bytes": ["retrieve", "--goal", '{"label": "salad\udcff"}'],  # an undecodable argv byte
    }[case]
    assert run_foon(args, work, capsys) == 2


def test_lone_surrogates_in_the_api_are_a_foon_error(tmp_path: Path) -> None:
    import foon
    from foon.errors import FoonError

    goals = tmp_path / "goals.json"
    goals.write_text(SURROGATE_GOALS)
    with pytest.raises(FoonError, match=r"goals.json.*\[0\]\.label is not valid text"):
        foon.load_problem(goals=goals)
    with pytest.raises(FoonError, match="not valid text"):
        foon.load_problem(goal='{"label": "\\ud800"}')


# -- regression baselines (issue 25) --
@pytest.fixture(scope="module")
def baseline_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("baseline") / "b"
    assert (
        main(["regress", "--baseline", str(d), "--methods", "h1", "--semantics", "strict", "--update"]) == 0
    )
    return d


@pytest.mark.parametrize(
    "tail",
    [', "notes": ' + "[" * 100_000 + "]" * 100_000, ', "version": ' + "9" * 5000, ', "x": "\\udfff"'],
    ids=["deep-notes", "huge-version", "surrogate"],
)
def test_hostile_baselines_are_one_line(tmp_path: Path, capsys, baseline_dir: Path, tail: str) -> None:
    work = tmp_path / "w"
    shutil.copytree(baseline_dir, work)
    first = sorted(work.glob("*.json"))[0]
    first.write_text(first.read_text().rstrip()[:-1] + tail + "}")
    rc = run_foon(
        ["regress", "--baseline", str(work), "--methods", "h1", "--semantics", "strict"], work, capsys
    )
    assert rc == 2
