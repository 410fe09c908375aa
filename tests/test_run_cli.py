"""``foon run`` / ``foon demo`` end to end on the bundled example: real runs, real files."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import jsonschema_rs
import pytest
from cli_helpers import cli_main
from jsonschema import Draft202012Validator
from record_events import recover
from recording_helpers import mcap_fu_sequence, mcap_messages, rrd_fu_sequence
from rerun.chunk import RrdReader

from executor.read import read_rrd
from executor.record import layout as L

BIN = Path(sys.executable).parent
REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    """Two runs of the same goal and seed (one with --camera twice is too slow: camera once)."""
    base = tmp_path_factory.mktemp("runs")
    out = {}
    for name, extra in (("a", []), ("b", []), ("cam", ["--camera"])):
        rc = cli_main("run", "--goal", "whipped cream", "--seed", "3", "--out", str(base / name), *extra)
        assert rc == 0
        out[name] = base / name
    return out


@pytest.mark.slow
def test_run_directory_has_every_file_and_nothing_partial(runs) -> None:
    d = runs["a"]
    names = {p.name for p in d.iterdir()}
    assert {L.RUN_RRD, L.RUN_MCAP, L.RUN_SUMMARY, L.RUN_TREE_FOON, L.RUN_TREE_JSON} <= names
    assert not [n for n in names if n.endswith((".partial", ".tmp"))]
    summary = json.loads((d / L.RUN_SUMMARY).read_text())
    assert summary["status"] == "succeeded" and summary["seed"] == 3
    assert summary["run_id"].startswith("whipped-cream-h1-s3-")
    tree = json.loads((d / L.RUN_TREE_JSON).read_text())
    assert tree["format"] == "foon-task-tree" and tree["goal"]["label"] == "whipped cream"
    assert (d / L.RUN_TREE_FOON).read_text().startswith("//")


@pytest.mark.slow
def test_fu_sequence_is_the_same_in_rrd_mcap_and_summary(runs) -> None:
    d = runs["a"]
    summary = json.loads((d / L.RUN_SUMMARY).read_text())
    seq = [(f["index"], f["motion"], f["outcome"]) for f in summary["fus"]]
    assert seq and len(seq) == summary["result"]["fus_executed"]
    assert mcap_fu_sequence(d / L.RUN_MCAP) == seq
    assert rrd_fu_sequence(d / L.RUN_RRD) == seq


@pytest.mark.slow
def test_every_mcap_message_of_a_real_run_validates(runs) -> None:
    """Every message against the schema registered in the file: a compiled draft 2020-12 validator
    (jsonschema_rs) for all, and jsonschema's draft 2020-12 validator (~8 ms a pose message) for all but the
    thousands of ``/tf`` messages after the first 50."""
    strict: dict[str, Draft202012Validator] = {}
    fast: dict[str, Callable[[Any], Any]] = {}
    counts: dict[str, int] = {}
    for name in ("a", "cam"):
        for sc, ch, msg in mcap_messages(runs[name] / L.RUN_MCAP):
            if sc.name not in strict:
                strict[sc.name] = Draft202012Validator(json.loads(sc.data))
                fast[sc.name] = jsonschema_rs.validator_for(json.loads(sc.data)).validate
            body = json.loads(msg.data)
            fast[sc.name](body)
            counts[ch.topic] = n = counts.get(ch.topic, 0) + 1
            if ch.topic != L.TOPIC_TF or n <= 50:
                errors = [e.message for e in strict[sc.name].iter_errors(body)]
                assert not errors, (ch.topic, errors[:3])
    assert {L.TOPIC_RUN, L.TOPIC_SCENE, L.TOPIC_TASK_TREE, L.TOPIC_FU, L.TOPIC_TF, L.TOPIC_SUMMARY} <= set(
        counts
    )
    assert counts[L.TOPIC_TF] > 100


@pytest.mark.slow
def test_rerun_tools_accept_the_files(runs) -> None:
    for name in ("a", "cam"):
        d = runs[name]
        r = subprocess.run(
            [str(BIN / "rerun"), "rrd", "verify", str(d / L.RUN_RRD)], capture_output=True, text=True
        )
        assert r.returncode == 0, r.stderr
        r = subprocess.run(
            [str(BIN / "rerun"), "mcap", "check", str(d / L.RUN_MCAP)], capture_output=True, text=True
        )
        assert r.returncode == 0, r.stderr
        rows = [ln.split() for ln in r.stdout.splitlines() if ln.startswith(("ok", "warn", "error", "fail"))]
        assert rows and all(row[0] == "ok" for row in rows), r.stdout


@pytest.mark.slow
def test_two_runs_with_the_same_seed_are_identical(runs) -> None:
    a, b = runs["a"], runs["b"]
    assert (a / L.RUN_MCAP).read_bytes() == (b / L.RUN_MCAP).read_bytes()
    r = subprocess.run(
        [str(BIN / "rerun"), "rrd", "compare", "--unordered", str(a / L.RUN_RRD), str(b / L.RUN_RRD)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout[-1500:] + r.stderr[-1500:]
    sa = json.loads((a / L.RUN_SUMMARY).read_text())
    sb = json.loads((b / L.RUN_SUMMARY).read_text())
    for s in (sa, sb):
        s.pop("directory")
        s.pop("files")
    assert sa == sb


@pytest.mark.slow
def test_camera_frames_reach_both_files(runs) -> None:
    d = runs["cam"]
    summary = json.loads((d / L.RUN_SUMMARY).read_text())
    assert summary["settings"]["camera"] is True
    frames = [m for _, ch, m in mcap_messages(d / L.RUN_MCAP) if ch.topic == L.TOPIC_CAMERA]
    if not frames:
        pytest.skip("no GL backend rendered camera frames on this machine")
    rows = RrdReader(d / L.RUN_RRD).stream().filter(content=f"/{L.ENTITY_CAMERA}").to_chunks()
    assert sum(c.to_record_batch().num_rows for c in rows) == len(frames)
    assert json.loads(frames[0].data)["format"] == "jpeg"


def test_json_output_and_no_rrd(tmp_path: Path, capsys) -> None:
    rc = cli_main(
        "run", "--goal", "whipped cream", "--seed", "3", "--no-rrd", "--json", "--out", str(tmp_path / "j")
    )
    assert rc == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["status"] == "succeeded" and L.RUN_RRD not in printed["files"]
    assert not (tmp_path / "j" / L.RUN_RRD).exists() and (tmp_path / "j" / L.RUN_MCAP).exists()


def test_default_directory_is_runs_run_id(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    rc = cli_main("run", "--goal", "whipped cream", "--success", "always", "--no-rrd", "--json")
    assert rc == 0
    s = json.loads(capsys.readouterr().out)
    assert Path(s["directory"]) == Path("runs") / s["run_id"]
    assert (tmp_path / s["directory"] / L.RUN_SUMMARY).is_file()


def test_exit_codes(tmp_path: Path, capsys) -> None:
    assert cli_main("run", "--goal", "salad (burnt)", "--out", str(tmp_path / "u")) == 1  # unreachable
    assert "unreachable" in capsys.readouterr().out
    assert not (tmp_path / "u").exists()
    assert cli_main("run", "--goal", "nonsense-dish", "--out", str(tmp_path / "x")) == 2
    assert cli_main("run", "--kitchen", str(tmp_path / "missing.json"), "--out", str(tmp_path / "y")) == 2
    assert cli_main("run", "--max-retries", "-1", "--out", str(tmp_path / "z")) == 2
    with pytest.raises(SystemExit) as e:
        cli_main("run", "--method", "bogus")
    assert e.value.code == 2
    with pytest.raises(SystemExit):
        cli_main("run", "--no-rrd", "--no-mcap")


@pytest.mark.slow
def test_demo_runs_the_bundled_example_with_no_arguments(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    assert cli_main("demo") == 0
    out = capsys.readouterr().out
    assert "rerun runs/demo/" in out and "run.mcap" in out
    dirs = sorted(p.name for p in (tmp_path / "runs" / "demo").iterdir())
    assert dirs == ["salad", "smoothie", "whipped-cream"]
    for d in dirs:
        summary = json.loads((tmp_path / "runs" / "demo" / d / L.RUN_SUMMARY).read_text())
        assert summary["status"] in ("succeeded", "failed", "aborted")
        assert (tmp_path / "runs" / "demo" / d / L.RUN_RRD).is_file()
    assert not (tmp_path / "recordings").exists()  # the fixtures' directory is no output


@pytest.mark.slow
def test_sigkill_mid_run_leaves_recordings_with_the_finished_fus(tmp_path: Path) -> None:
    """Kill ``foon run`` once its partial MCAP holds two finished FUs: the MCAP and the .rrd (no
    footer) still give every FU finished before the kill.

    The run is stopped (SIGSTOP) while the test reads the file, so it cannot finish in between.
    """
    out = tmp_path / "killed"
    proc = subprocess.Popen(
        [sys.executable, "-m", "foon_cli", "run", "--goal", "salad", "--camera", "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )
    finished: list[dict] = []
    try:
        deadline = time.monotonic() + 120
        while len(finished) < 2 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.02)
            proc.send_signal(signal.SIGSTOP)  # look at the file while the run stands still
            # the run is written into a temporary sibling directory until it is complete
            found = list(tmp_path.glob(f".killed.*.tmp/.{L.RUN_MCAP}.partial"))
            partial = found[0] if found else out / f".{L.RUN_MCAP}.partial"
            if partial.exists():
                finished, _ = recover(partial)
            if len(finished) < 2:
                proc.send_signal(signal.SIGCONT)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL, "the run finished before it could be killed"
    assert len(finished) >= 2, "no two finished FUs were readable while the run went on"
    got, truncated = recover(partial)
    assert truncated
    assert len(got) >= len(finished) and got[: len(finished)] == finished
    assert [d["index"] for d in got] == list(range(len(got)))
    assert not out.exists()
    # the .rrd is flushed at the end of each FU, after the MCAP sink has written it
    rrd = read_rrd(partial.with_name(f".{L.RUN_RRD}.partial"))
    assert rrd.error is not None and "no footer" in rrd.error
    rows = [(f.index, f.outcome) for f in rrd.fus()]
    assert len(rows) >= len(finished) - 1
    assert rows == [(d["index"], d["outcome"]) for d in got[: len(rows)]]


@pytest.mark.dataset
def test_a_course_goal_runs_and_records(course_dir: Path, tmp_path: Path) -> None:
    """The course universal FOON (2,376 FUs): a strict tree for a course goal, executed and recorded."""
    out = tmp_path / "course"
    rc = cli_main(
        "run",
        str(course_dir / "FOON.txt"),
        "--kitchen",
        str(course_dir / "kitchen.json"),
        "--motions",
        str(course_dir / "motion.txt"),
        "--utensils",
        str(course_dir / "utensils.txt"),
        "--goals",
        str(course_dir / "goal_nodes.json"),
        "--goal",
        "sweet potato",
        "--out",
        str(out),
    )
    summary = json.loads((out / L.RUN_SUMMARY).read_text())
    assert rc == (0 if summary["status"] == "succeeded" else 1)
    assert summary["goal"]["label"] == "sweet potato" and summary["fus"]
    assert [r["role"] for r in summary["inputs"]] == ["foon", "kitchen", "motions", "utensils", "goals"]
    seq = [(f["index"], f["motion"], f["outcome"]) for f in summary["fus"]]
    assert mcap_fu_sequence(out / L.RUN_MCAP) == seq == rrd_fu_sequence(out / L.RUN_RRD)
    fast: dict[str, Callable[[Any], Any]] = {}
    for sc, _, msg in mcap_messages(out / L.RUN_MCAP):
        if sc.name not in fast:
            fast[sc.name] = jsonschema_rs.validator_for(json.loads(sc.data)).validate
        fast[sc.name](json.loads(msg.data))


def test_wall_clock_fields_only_when_asked(tmp_path: Path) -> None:
    out = tmp_path / "w"
    assert (
        cli_main(
            "run",
            "--goal",
            "whipped cream",
            "--success",
            "always",
            "--wall-clock",
            "--no-rrd",
            "--out",
            str(out),
        )
        == 0
    )
    summary = json.loads((out / L.RUN_SUMMARY).read_text())
    assert summary["wall_time_start"] > 1e9 and all(f["wall_s"] > 0 for f in summary["fus"])
    fins = [
        json.loads(m.data)
        for _, ch, m in mcap_messages(out / L.RUN_MCAP)
        if ch.topic == L.TOPIC_FU and b'"fu_finished"' in m.data
    ]
    assert fins and all(f["wall_s"] > 0 for f in fins)
