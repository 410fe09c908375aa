"""The public API as a new user meets it: flat names on ``foon`` and ``executor``, the README's script."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import executor
import foon

REPO = Path(__file__).resolve().parents[1]


def readme_script() -> str:
    """The README's first Python block: the script a new user copies."""
    text = (REPO / "README.md").read_text(encoding="utf-8")
    return text.split("```python\n", 1)[1].split("```", 1)[0]


@pytest.mark.slow
def test_the_readme_script_runs_in_a_fresh_directory(tmp_path: Path) -> None:
    script = readme_script()
    for step in ('foon.load_problem(goal="salad")', 'foon.retrieve(p, method="h2")', "executor.run(t, p,"):
        assert step in script
    r = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip() == "succeeded"
    names = {p.name for p in (tmp_path / "runs" / "salad").iterdir()}
    assert {"run.rrd", "run.mcap", "summary.json", "task_tree.json", "task_tree.foon"} <= names


def test_every_public_name_resolves() -> None:
    for name in foon.__all__:
        assert getattr(foon, name) is not None, name
    for name in executor.__all__:
        assert getattr(executor, name) is not None, name
    with pytest.raises(AttributeError):
        executor.no_such_name  # noqa: B018


def test_load_problem_defaults_to_the_bundled_example() -> None:
    p = foon.load_problem()
    assert [g.label for g in p.goals] == ["smoothie", "salad", "whipped cream"]
    assert p.goal == p.goals[0]
    assert {d.role for d in p.inputs} == {"foon", "kitchen", "motions", "utensils", "goals"}
    assert p.motions and p.kitchen and p.utensils


def test_retrieve_and_check_agree_and_share_the_index() -> None:
    p = foon.load_problem(goal="salad")
    tree = foon.retrieve(p, method="h2")
    assert tree.goal == p.goal and tree.method == "h2" and tree.semantics == "strict"
    assert foon.check(tree, p).ok
    other = p.with_goal(p.goals[0])
    assert other.planner is p.planner  # another goal, the same retrieval index
    assert foon.retrieve(other, method="ids").goal.label == "smoothie"


def test_a_bare_run_writes_nothing_and_still_summarises(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    p = foon.load_problem(goal="smoothie")
    r = executor.run(foon.retrieve(p, method="h1"), p, seed=1)
    assert r.directory is None and list(tmp_path.iterdir()) == []
    assert r.status in ("succeeded", "failed") and r.fus_executed == len(r.fus) > 0
    assert r.summary["status"] == r.status and len(r.summary["fus"]) == r.fus_executed


def test_an_unexecutable_tree_is_not_simulated(tmp_path: Path) -> None:
    p = foon.load_problem(goal="salad")
    tree = foon.retrieve(p, method="h1", semantics="classic")
    bare = foon.Problem(p.foon, p.goal, (), p.motions, p.utensils, p.inputs)  # an empty kitchen
    assert not foon.check(tree, bare).ok
    import dataclasses

    broken = dataclasses.replace(tree, check=foon.check(tree, bare))
    r = executor.run(broken, p, out=tmp_path / "never")
    assert r.status == "unreachable" and r.reason == broken.check.message
    assert not (tmp_path / "never").exists()


def test_an_unknown_recording_format_is_bad_input() -> None:
    p = foon.load_problem(goal="salad")
    with pytest.raises(foon.FoonError, match="unknown recording format"):
        executor.run(foon.retrieve(p), p, record=("avi",))


# -- the API's types and names --------------------------------------------------------------------


def test_each_closed_choice_is_one_literal_and_its_registry() -> None:
    from typing import get_args

    from executor import success
    from executor.result import Success
    from executor.sweep import spec
    from foon.problem import SUPPLIES, Supply
    from foon.retrieval import planner, policies

    methods = tuple(a for part in get_args(foon.Method) for a in get_args(part))
    assert methods == foon.METHODS
    assert set(get_args(planner.SearchMethod)) == set(policies.POLICIES) | {"optimal"}
    assert get_args(foon.Semantics) == foon.SEMANTICS and get_args(foon.Objective) == foon.OBJECTIVES
    assert get_args(Supply) == SUPPLIES
    assert get_args(Success) == success.MODES
    assert get_args(spec.RecordMode) == spec.RECORD_MODES and get_args(spec.Backend) == spec.BACKENDS


def test_retrieve_takes_named_parameters_only() -> None:
    import inspect

    params = inspect.signature(foon.retrieve).parameters
    assert all(q.kind is not q.VAR_KEYWORD for q in params.values())  # help() lists every option
    assert {"goal", "objective", "max_depth", "exclude"} <= set(params)
    p = foon.load_problem(goal="salad")
    first = foon.retrieve(p, method="h2")
    other = foon.retrieve(p, method="h2", exclude=first.units[:1])
    assert first.units[0] not in other.units


def test_a_seed_that_conflicts_with_the_config_is_an_error() -> None:
    p = foon.load_problem(goal="salad")
    t = foon.retrieve(p, method="h2")
    with pytest.raises(foon.FoonError, match="conflicts") as e:
        executor.run(t, p, seed=3, config=executor.RunConfig(seed=4))
    assert e.value.field == "seed"


def test_the_public_functions_show_their_own_names() -> None:
    for name in ("diff", "audit", "run", "replay", "resim", "regress", "run_sweep", "build_report"):
        f = getattr(executor, name)
        assert f.__name__ == name and f.__doc__, name


def test_the_sweep_is_in_the_executor_api() -> None:
    from executor import sweep

    for name in ("run_sweep", "plan_sweep", "build_report", "diff_sweeps", "load_tables", "SweepResult"):
        assert getattr(executor, name) is getattr(sweep, name)


def test_executor_names_its_public_api_once() -> None:
    import ast

    src = (REPO / "executor" / "__init__.py").read_text(encoding="utf-8")
    tree = ast.parse(src)
    typed = {
        a.asname or a.name
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING"
        for imp in node.body
        if isinstance(imp, ast.ImportFrom)
        for a in imp.names
    }
    assert typed == set(executor._API) and executor.__all__ == sorted(executor._API)
    assert all(attr == name for name, (_, attr) in executor._API.items())  # help() shows the name


def test_the_version_is_written_once_and_the_packages_are_typed() -> None:
    import tomllib
    from importlib import metadata

    project = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" not in project["project"] and "version" in project["project"]["dynamic"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "foon.__version__"}
    assert metadata.version("foon") == foon.__version__
    data = project["tool"]["setuptools"]["package-data"]
    for pkg in ("foon", "executor"):
        assert "py.typed" in data[pkg] and (REPO / pkg / "py.typed").is_file()
