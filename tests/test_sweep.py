"""``foon sweep`` on the bundled example: row counts, resume after a kill, the same outcomes on any
number of workers and on Ray, the report's intervals, diff exit codes. A few seeds only: the whole file
runs about a minute on two busy cores."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest
from test_sweep_stats import hand_wilson

from executor.sweep import JOURNAL, Inputs, Journal, Settings, load_tables, run_sweep
from foon_cli.cli import main as cli

GOALS = ("smoothie", "whipped cream")
METHODS = ("h1", "optimal")
SEEDS = tuple(range(6))
# what must not depend on where or how a case ran (wall-clock columns and the worker's name may)
SAME = ("goal", "method", "semantics", "seed", "status", "reason", "steps", "fus", "attempts", "replans")
SAME += ("sim_s", "predicted", "plan_digest", "run_id", "error")


def rows(d: Path, cols: tuple[str, ...] = SAME) -> list[dict[str, Any]]:
    return pq.read_table(d / "runs.parquet").select(list(cols)).to_pylist()


def attempts(d: Path) -> list[dict[str, Any]]:
    return pq.read_table(d / "attempts.parquet").to_pylist()


def small(goals: tuple[str, ...] = GOALS) -> Inputs:
    return Inputs(only=goals)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sweep") / "a"
    res = run_sweep(small(), out, methods=METHODS, seeds=SEEDS, workers=2)
    assert res.ran == res.total == 24 and not res.interrupted
    return out


@pytest.mark.slow
def test_one_row_per_case_and_one_per_attempt(sweep: Path) -> None:
    runs = rows(sweep)
    assert len(runs) == len(GOALS) * len(METHODS) * len(SEEDS)
    assert len({(r["goal"], r["method"], r["semantics"], r["seed"]) for r in runs}) == len(runs)
    assert {r["goal"] for r in runs} == set(GOALS)
    assert {r["status"] for r in runs} <= {"succeeded", "failed", "aborted"}
    assert "failed" in {r["status"] for r in runs}  # seed 0 fails the smoothie: not a trivial sweep
    att = attempts(sweep)
    assert len(att) == sum(r["attempts"] for r in runs)
    per_plan = {(r["goal"], r["method"]): r["plan_digest"] for r in runs}
    assert len(set(per_plan.values())) == len(per_plan)  # one retrieval per goal x method, distinct
    assert all(0 < r["predicted"] < 1 for r in runs)
    manifest = json.loads((sweep / "sweep.json").read_text())
    assert manifest["cases"] == len(runs) and manifest["settings"]["success"] == "physical"
    assert {i["role"] for i in manifest["inputs"]} == {"foon", "kitchen", "motions", "utensils", "goals"}


@pytest.mark.slow
def test_the_same_command_skips_finished_cases(sweep: Path, tmp_path: Path) -> None:
    copy = tmp_path / "copy"
    shutil.copytree(sweep, copy)
    res = run_sweep(small(), copy, methods=METHODS, seeds=SEEDS, workers=2)
    assert (res.ran, res.skipped) == (0, 24)
    assert rows(copy) == rows(sweep)


@pytest.mark.slow
def test_one_worker_gives_the_same_rows(sweep: Path, tmp_path: Path) -> None:
    out = tmp_path / "j1"
    run_sweep(small(GOALS[:1]), out, methods=METHODS, seeds=SEEDS[:3], workers=1)
    mine = rows(out)
    assert len(mine) == 6
    assert mine == [r for r in rows(sweep) if r["goal"] == GOALS[0] and r["seed"] < 3]


@pytest.mark.slow
def test_ray_gives_the_same_rows(sweep: Path, tmp_path: Path) -> None:
    pytest.importorskip("ray")
    out = tmp_path / "ray"
    res = run_sweep(small(GOALS[:1]), out, methods=METHODS, seeds=SEEDS[:3], workers=2, backend="ray")
    assert res.backend == "ray" and res.ran == 6
    assert rows(out) == [r for r in rows(sweep) if r["goal"] == GOALS[0] and r["seed"] < 3]
    want = [a for a in attempts(sweep) if a["goal"] == GOALS[0] and a["seed"] < 3]
    assert attempts(out) == want


def _foon(*args: str) -> list[str]:
    return [sys.executable, "-c", "import sys; from foon_cli.cli import main; sys.exit(main())", *args]


@pytest.mark.slow
def test_resume_after_sigkill_loses_nothing_finished_and_duplicates_nothing(
    sweep: Path, tmp_path: Path
) -> None:
    out = tmp_path / "killed"
    cmd = _foon("sweep", "--goal", GOALS[0], "--methods", ",".join(METHODS), "--seeds", "0-5", "-j", "2")
    cmd += ["--out", str(out), "--json"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    journal = out / JOURNAL
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if journal.is_file() and journal.read_bytes().count(b"\n") >= 3:
                break
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the driver and its workers, mid-sweep
        proc.wait()
    kept = len(Journal(journal).read())
    assert 3 <= kept < 12, "the kill came too late to test anything"
    with journal.open("ab") as f:  # and a torn last line, as if killed in the middle of a write
        f.write(b'{"row": {"goal": "smoo')
    assert subprocess.run(cmd, capture_output=True, timeout=300).returncode == 0
    again = rows(out)
    assert len(again) == 12
    assert again == [r for r in rows(sweep) if r["goal"] == GOALS[0]]
    assert len(Journal(journal).read()) == 12
    assert journal.read_bytes().count(b"\n") == 12  # the torn line was cut, nothing written twice


@pytest.mark.slow
def test_report_intervals_are_wilson(sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    report_dir = tmp_path / "report"
    assert cli(["sweep", "report", str(sweep), "--json", "--out", str(report_dir)]) == 0
    rep = json.loads(capsys.readouterr().out)
    runs = rows(sweep)
    assert len(rep["cells"]) == len(GOALS) * len(METHODS)
    for c in rep["cells"]:
        mine = [r for r in runs if (r["goal"], r["method"]) == (c["goal"], c["method"])]
        k = sum(r["status"] == "succeeded" for r in mine)
        assert (c["n"], c["successes"]) == (len(mine), k)
        lo, hi = hand_wilson(k, len(mine))
        assert c["ci_low"] == pytest.approx(max(0.0, lo), abs=1e-9)
        assert c["ci_high"] == pytest.approx(min(1.0, hi), abs=1e-9)
    pairs = {(p["goal"], p["method_a"], p["method_b"]) for p in rep["paired"]}
    assert pairs == {(g, "h1", "optimal") for g in GOALS}
    assert {m["motion"] for m in rep["motions"]} == {a["motion"] for a in attempts(sweep)}
    for name in ("rates.png", "calibration.png", "motions.png", "report.md"):
        assert (report_dir / name).stat().st_size > 1000
    md = (report_dir / "report.md").read_text()
    assert "](rates.png)" in md and "](calibration.png)" in md


def _modified_copy(src: Path, dst: Path, change: Any) -> Path:
    """A copy of sweep ``src`` whose journal records pass through ``change`` (Parquet rebuilt)."""
    shutil.copytree(src, dst)
    recs = Journal(dst / JOURNAL).read()
    for r in recs:
        change(r["row"])
    (dst / JOURNAL).write_text("".join(json.dumps(r) + "\n" for r in recs))
    (dst / "runs.parquet").unlink()
    load_tables(dst)  # compacts
    return dst


@pytest.mark.slow
def test_diff_exit_codes(sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli(["sweep", "diff", str(sweep), str(sweep), "--plans-fixed"]) == 0

    def worse(row: dict[str, Any]) -> None:
        if (row["goal"], row["method"]) == ("whipped cream", "optimal"):
            row["status"] = "failed"

    worse_dir = _modified_copy(sweep, tmp_path / "worse", worse)
    capsys.readouterr()
    # paired on the same 6 seeds, every one lost: p = 2 / 2^6, below 0.05 but not after Holm over 4 cells
    assert cli(["sweep", "diff", str(sweep), str(worse_dir), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    (cell,) = [c for c in d["cells"] if c["verdict"] != "underpowered"]
    assert (cell["goal"], cell["method"], cell["verdict"], cell["design"]) == (
        "whipped cream",
        "optimal",
        "suspect",
        "paired",
    )
    assert cell["rate_b"] == 0.0 and cell["p_value"] == pytest.approx(2 / 2**6)
    assert cli(["sweep", "diff", str(sweep), str(worse_dir), "--correction", "none", "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    drops = [c for c in d["cells"] if c["verdict"] == "regressed"]
    assert [(c["goal"], c["method"]) for c in drops] == [("whipped cream", "optimal")]
    assert drops[0]["origin"]["lost_seeds"] == 6  # the journal's statuses changed, not its attempts
    # the other direction is an improvement, not a regression
    assert cli(["sweep", "diff", str(worse_dir), str(sweep), "--correction", "none"]) == 0

    def replanned(row: dict[str, Any]) -> None:
        if row["method"] == "h1":
            row["plan_digest"] = "0" * 16

    plan_dir = _modified_copy(sweep, tmp_path / "plan", replanned)
    assert cli(["sweep", "diff", str(sweep), str(plan_dir)]) == 0
    assert cli(["sweep", "diff", str(sweep), str(plan_dir), "--plans-fixed"]) == 1
    assert cli(["sweep", "diff", str(sweep), str(tmp_path / "nothing")]) == 2


def test_bad_input_is_one_line_and_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "never"
    for args in (
        ["--methods", "h9"],
        ["--seeds", "5-1"],
        ["--goal", "no such goal"],
        ["--success", "telepathy"],
        ["--workers", "0"],
    ):
        capsys.readouterr()
        assert cli(["sweep", *args, "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("foon: error:") and "\n" not in err, err
        assert not out.exists()


def test_an_unknown_success_mode_is_refused_before_running(tmp_path: Path) -> None:
    from foon.errors import FoonError

    with pytest.raises(FoonError, match="telepathy"):
        run_sweep(
            small(), tmp_path / "x", methods=("h1",), seeds=(0,), settings=Settings(success="telepathy")
        )
    assert not (tmp_path / "x").exists()
    assert Settings().success == "physical"  # the run loop's default


@pytest.mark.slow
def test_a_dir_of_another_sweep_is_refused(sweep: Path, tmp_path: Path) -> None:
    from foon.errors import FoonError

    copy = tmp_path / "copy"
    shutil.copytree(sweep, copy)
    with pytest.raises(FoonError, match="other settings"):
        run_sweep(small(), copy, methods=METHODS, seeds=SEEDS, settings=Settings(success="always"))


@pytest.mark.slow
@pytest.mark.dataset
def test_course_sweep(course_dir: Path, tmp_path: Path) -> None:
    """The course FOON: two of its goals, one method, two seeds, one worker."""
    goals = json.loads((course_dir / "goal_nodes.json").read_text())
    assert goals
    inputs = Inputs(
        files=(str(course_dir / "FOON.txt"),),
        kitchen=str(course_dir / "kitchen.json"),
        motions=str(course_dir / "motion.txt"),
        utensils=str(course_dir / "utensils.txt"),
        goals=str(course_dir / "goal_nodes.json"),
    )
    from executor.sweep import plan_sweep

    _, plans, _, _ = plan_sweep(inputs, ("h2",), ("strict",), (0,), 0.5)
    assert len(plans) == len(goals)
    ok = [p.goal for p in plans if p.status == "ok"]
    assert ok, "no course goal is reachable"
    labels = [p.goal.split("#")[0] for p in plans]
    pick = tuple(
        dict.fromkeys(
            [ok[0].split("#")[0], *(lab for lab, p in zip(labels, plans, strict=True) if p.status != "ok")]
        )
    )[:2]
    res = run_sweep(
        Inputs(**{**inputs.__dict__, "only": pick}), tmp_path / "c", methods=("h2",), seeds=(0, 1), workers=1
    )
    runs = rows(tmp_path / "c")
    assert len(runs) == res.total >= 2 * len(pick)
    for r in runs:  # every case is a row; an error (a bug the sweep found) is a row with its error
        assert r["status"] in ("succeeded", "failed", "aborted", "unreachable", "error")
        assert bool(r["error"]) == (r["status"] == "error")
        assert r["status"] != "unreachable" or r["reason"]


@pytest.mark.slow
def test_recorded_cases_have_their_run_directory(sweep: Path, tmp_path: Path) -> None:
    out = tmp_path / "rec"
    run_sweep(small(GOALS[:1]), out, methods=("h1",), seeds=(1,), workers=1, settings=Settings(record="mcap"))
    (row,) = pq.read_table(out / "runs.parquet").to_pylist()
    run_dir = out / row["run_dir"]
    assert {p.name for p in run_dir.iterdir()} >= {"run.mcap", "summary.json", "task_tree.json"}
    summary = json.loads((run_dir / "summary.json").read_text())
    assert (summary["run_id"], summary["status"]) == (row["run_id"], row["status"])
    want = [r for r in rows(sweep) if (r["goal"], r["method"], r["seed"]) == (GOALS[0], "h1", 1)]
    assert [{k: row[k] for k in SAME}] == want  # recording changes nothing in the outcome


@pytest.mark.slow
def test_one_sweep_at_a_time_per_directory(sweep: Path, tmp_path: Path) -> None:
    from executor.sweep.engine import lock_directory
    from foon.errors import FoonError

    copy = tmp_path / "copy"
    shutil.copytree(sweep, copy)
    fd = lock_directory(copy)  # as a running sweep holds it
    try:
        with pytest.raises(FoonError, match="another foon sweep"):
            run_sweep(small(), copy, methods=METHODS, seeds=SEEDS)
    finally:
        os.close(fd)
    assert run_sweep(small(), copy, methods=METHODS, seeds=SEEDS).skipped == 24
