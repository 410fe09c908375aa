"""``foon regress``: the committed baselines of the bundled example hold; edits and gaps are caught."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from foon_cli.cli import main

BASELINES = Path(__file__).resolve().parents[1] / "recordings" / "baselines"


def run_json(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, dict]:
    code = main(["regress", *args, "--json"])
    return code, json.loads(capsys.readouterr().out)


def test_committed_baselines_match_the_bundled_example(capsys: pytest.CaptureFixture[str]) -> None:
    code, rep = run_json(["--baseline", str(BASELINES)], capsys)
    assert code == 0, [c for c in rep["cases"] if c["status"] != "same"]
    assert rep["counts"] == {"same": 3 * 4 * 2}  # 3 goals x 4 methods x 2 semantics


@pytest.fixture()
def copy(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> Path:
    """A copy of the committed baselines, brought up to date with the current retrieval."""
    dst = tmp_path / "baselines"
    shutil.copytree(BASELINES, dst)
    assert run_json(["--baseline", str(dst), "--update"], capsys)[0] == 0
    return dst


def test_an_edited_baseline_is_a_regression(copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = copy / "salad.h1.strict.json"
    tree = json.loads(p.read_text())
    assert len(tree["units"]) >= 2
    tree["units"][0], tree["units"][1] = tree["units"][1], tree["units"][0]
    tree["units"][-1]["motion"] = "stir vigorously"
    p.write_text(json.dumps(tree))
    code, rep = run_json(["--baseline", str(copy)], capsys)
    assert code == 1
    bad = [c for c in rep["cases"] if c["status"] != "same"]
    assert [c["baseline"] for c in bad] == ["salad.h1.strict.json"]
    assert {ch["kind"] for ch in bad[0]["changes"]} >= {"reordered", "changed"}


def test_missing_and_stale_baselines_then_update(copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (copy / "smoothie.ids.classic.json").unlink()
    (copy / "pancake.h1.strict.json").write_text("{}")
    code, rep = run_json(["--baseline", str(copy)], capsys)
    assert code == 1
    assert rep["counts"]["new"] == 1 and rep["stale"] == ["pancake.h1.strict.json"]
    code, rep = run_json(["--baseline", str(copy), "--update"], capsys)
    assert code == 0 and rep["counts"] == {"unchanged": 23, "updated": 1}
    assert not (copy / "pancake.h1.strict.json").exists()
    assert sorted(p.name for p in copy.iterdir()) == sorted(p.name for p in BASELINES.iterdir())
    assert not list(copy.glob(".*"))  # no temporary files left
    assert run_json(["--baseline", str(copy)], capsys)[0] == 0


def test_selected_methods_and_bad_input(
    copy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, rep = run_json(["--baseline", str(copy), "--methods", "h2", "--semantics", "classic"], capsys)
    assert code == 0  # baselines of other methods are not stale for this selection
    assert rep["counts"] == {"same": 3} and rep["stale"] == []
    assert main(["regress", "--methods", "best"]) == 2
    (tmp_path / "file").write_text("x")
    assert main(["regress", "--baseline", str(tmp_path / "file")]) == 2
    bad = tmp_path / "b"
    bad.mkdir()
    (bad / "salad.h1.strict.json").write_text("{not json")
    assert main(["regress", "--baseline", str(bad)]) == 2


@pytest.mark.slow
def test_runs_are_recorded_and_diffed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    goals = tmp_path / "goals.json"
    goals.write_text(
        json.dumps(
            [
                {
                    "label": "salad",
                    "states": ["mixed"],
                    "container": "salad bowl",
                    "ingredients": ["cucumber", "lettuce", "olive oil", "tomato"],
                }
            ]
        )
    )
    base = tmp_path / "b"
    args = ["--goals", str(goals), "--methods", "h1", "--semantics", "strict", "--runs", "--seed", "6"]
    code, rep = run_json([*args, "--baseline", str(base), "--update"], capsys)
    assert code == 0 and rep["run_counts"] == {"updated": 1}
    run_file = base / "runs" / "salad.h1.strict.json"
    assert run_file.stat().st_mode & 0o044  # readable by others, like any file written here
    code, rep = run_json([*args, "--baseline", str(base)], capsys)
    assert code == 0 and rep["run_counts"] == {"same": 1}
    data = json.loads(run_file.read_text())
    assert data["steps"], "the run executed FUs"
    data["steps"][0]["outcome"] = "failed" if data["steps"][0]["outcome"] == "succeeded" else "succeeded"
    run_file.write_text(json.dumps(data))
    code, rep = run_json([*args, "--baseline", str(base)], capsys)
    assert code == 1 and rep["counts"] == {"same": 1} and rep["run_counts"] == {"different": 1}
    assert [c["kind"] for c in rep["runs"][0]["changes"]] == ["outcome"]


def test_default_baselines_come_from_the_checkout_not_the_cwd(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    code, rep = run_json([], capsys)
    assert code == 0 and rep["counts"] == {"same": 24} and Path(rep["baseline_dir"]) == BASELINES


@pytest.mark.slow
@pytest.mark.dataset
def test_course_baselines_compare_canonically(
    course_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Goal, leaves and missing objects are compared by identity, not by the order their states and
    ingredients were written in: right after --update, 0 differences on the course data."""
    c = course_dir
    args = [str(c / "FOON.txt"), "--kitchen", str(c / "kitchen.json"), "--goals", str(c / "goal_nodes.json")]
    args += ["--motions", str(c / "motion.txt"), "--utensils", str(c / "utensils.txt")]
    args += ["--baseline", str(tmp_path)]
    code, rep = run_json([*args, "--update"], capsys)
    assert rep["counts"] == {"updated": 200}
    code, rep = run_json(args, capsys)
    assert code == 0 and rep["counts"] == {"same": 200}


def test_runs_update_is_all_or_nothing(
    copy: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A run that fails half-way through ``--runs --update`` leaves every baseline as it was."""
    from executor.offline import regress as mod

    (copy / "salad.h1.strict.json").write_text("{}")  # would be rewritten by a successful update
    before = {p: p.read_bytes() for p in copy.rglob("*") if p.is_file()}
    calls = []

    def failing(*a, **k):  # type: ignore[no-untyped-def]
        calls.append(a)
        if len(calls) == 2:
            raise mod.FoonError("simulated failure of the second run")
        return mod.Side("x", "recording", (), {})

    monkeypatch.setattr(mod, "record_case", failing)
    assert main(["regress", "--baseline", str(copy), "--runs", "--update"]) == 2
    capsys.readouterr()
    assert {p: p.read_bytes() for p in copy.rglob("*") if p.is_file()} == before


def test_a_data_change_is_reported_per_goal_and_method(
    copy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A kitchen without bananas: against the committed baselines the smoothie is newly unreachable;
    against baselines made from that kitchen, the bundled one makes it newly reachable. A plan with
    two FUs swapped reads as reordered."""
    ex = Path(__file__).resolve().parents[1] / "foon" / "examples"
    kitchen = [o for o in json.loads((ex / "kitchen.json").read_text()) if o["label"] != "banana"]
    (tmp_path / "kitchen.json").write_text(json.dumps(kitchen))
    p = copy / "salad.h1.strict.json"
    tree = json.loads(p.read_text())
    tree["units"][0], tree["units"][1] = tree["units"][1], tree["units"][0]
    p.write_text(json.dumps(tree))
    files = [
        str(ex / "kitchen_foon.txt"),
        "--goals",
        str(ex / "goals.json"),
        "--motions",
        str(ex / "motions.txt"),
    ]
    files += ["--utensils", str(ex / "utensils.txt"), "--semantics", "strict"]
    no_banana = [*files, "--kitchen", str(tmp_path / "kitchen.json")]
    code, rep = run_json([*no_banana, "--baseline", str(copy)], capsys)
    assert code == 1
    by = {(c["goal"].split(" (")[0], c["method"]): c for c in rep["cases"]}
    methods = ("ids", "h1", "h2", "optimal")
    assert {by[("smoothie", m)]["change"] for m in methods} == {"newly unreachable"}
    salad = by[("salad", "h1")]
    assert salad["change"] == "plan changed" and salad["fus"]["reordered"] >= 1
    assert salad["fus"]["added"] == salad["fus"]["removed"] == 0
    assert rep["changes"] == {"same": 12 - 4 - 1, "newly unreachable": 4, "plan changed": 1}
    code, rep = run_json([*no_banana, "--baseline", str(copy), "--allow-changes"], capsys)
    assert code == 0 and rep["allow_changes"] and not rep["ok"]
    assert main(["regress", *no_banana, "--baseline", str(copy)]) == 1
    out = capsys.readouterr().out
    assert "newly unreachable" in out and "plan changed: " in out and "reordered" in out
    other = tmp_path / "no-banana"
    assert run_json([*no_banana, "--baseline", str(other), "--update"], capsys)[0] == 0
    code, rep = run_json([*files, "--kitchen", str(ex / "kitchen.json"), "--baseline", str(other)], capsys)
    assert code == 1 and rep["changes"] == {"same": 8, "newly reachable": 4}


@pytest.mark.dataset
@pytest.mark.slow
def test_course_data_change_without_onions(
    course_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The course kitchen without its onions, against baselines from the whole kitchen: goals that
    need an onion become unreachable, those already unreachable miss more, the rest stay the same."""
    c = course_dir
    kitchen = [o for o in json.loads((c / "kitchen.json").read_text()) if o["label"] != "onion"]
    (tmp_path / "kitchen.json").write_text(json.dumps(kitchen))
    args = [str(c / "FOON.txt"), "--goals", str(c / "goal_nodes.json"), "--motions", str(c / "motion.txt")]
    args += [
        "--utensils",
        str(c / "utensils.txt"),
        "--baseline",
        str(tmp_path / "b"),
        "--semantics",
        "strict",
    ]
    assert run_json([*args, "--kitchen", str(c / "kitchen.json"), "--update"], capsys)[0] == 0
    code, rep = run_json([*args, "--kitchen", str(tmp_path / "kitchen.json")], capsys)
    assert code == 1
    assert rep["changes"] == {"same": 88, "newly unreachable": 8, "still unreachable": 4}
    lost = {c["goal"].split(" (")[0] for c in rep["cases"] if c["change"] == "newly unreachable"}
    assert len(lost) == 2 and all(c["executable"] is False for c in rep["cases"] if c["change"] != "same")
