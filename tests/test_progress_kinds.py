"""``progress`` is the same kind of thing in the library's three long calls (issue 21 §8): True
writes progress on stderr, a callable is told, None/False is silent; the old values still work."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import pytest
from rich.console import Console

import executor
import foon
from executor.sweep import Inputs, run_sweep
from executor.sweep.engine import Progress


def test_load_problem_progress_true_writes_lines_and_a_callable_is_told(
    capsys: pytest.CaptureFixture[str],
) -> None:
    foon.load_problem(goal="salad", progress=True)
    err = capsys.readouterr().err.splitlines()
    assert err and all(line.startswith("reading ") for line in err)
    done, total = err[-1].split(": ")[1].split(" characters")[0].split(" of ")
    assert done == total  # the final report is always printed
    told: list[tuple[str, int, int]] = []
    foon.load_problem(goal="salad", progress=lambda f, n, t: told.append((f, n, t)))
    assert told and told[-1][1] == told[-1][2]
    foon.load_problem(goal="salad", progress=False)
    assert capsys.readouterr().err == ""


@pytest.mark.slow
def test_run_progress_callable_is_told_the_milestones(capsys: pytest.CaptureFixture[str]) -> None:
    p = foon.load_problem(goal="whipped cream")
    tree = foon.retrieve(p, method="h1")
    told: list[Any] = []
    r = executor.run(tree, p, seed=1, progress=told.append)
    kinds = [e.kind for e in told]
    assert kinds[0] == "task_tree" and kinds[-1] == "run_finished"
    assert kinds.count("fu_finished") == r.fus_executed > 0
    assert capsys.readouterr().err == ""
    executor.run(tree, p, seed=1, progress=Console(file=io.StringIO()))  # the old kind


@pytest.mark.slow
def test_run_sweep_progress_true_writes_lines(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    res = run_sweep(
        Inputs(only=("whipped cream",)), tmp_path / "s", methods=("h1",), seeds=(0,), workers=1, progress=True
    )
    err = capsys.readouterr().err.splitlines()
    assert res.ran == 1 and err and all(line.startswith("sweep: ") for line in err)
    assert err[-1].startswith("sweep: 1/1 cases")
    told: list[Progress] = []
    run_sweep(
        Inputs(only=("whipped cream",)), tmp_path / "s", methods=("h1",), seeds=(0,), progress=told.append
    )
    assert told and told[-1].done == told[-1].total == 1


def test_stderr_lines_are_throttled_but_the_final_report_is_always_written(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from foon.stderr_lines import stderr_lines

    tell = stderr_lines(lambda n: f"{n} of 3", lambda n: n == 3, interval_s=3600)
    for n in (1, 2, 3):
        tell(n)
    assert capsys.readouterr().err == "1 of 3\n3 of 3\n"
