"""``foon retrieve`` and ``foon check``: outputs and exit codes (0 ok, 1 not executable, 2 bad input)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_helpers import run_cli

from foon.examples import KITCHEN


def test_defaults_are_the_bundled_example(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "retrieve", "--json")
    trees = json.loads(out)
    assert code == 0 and [t["goal"]["label"] for t in trees] == ["smoothie", "salad", "whipped cream"]
    assert all(t["executable"] and t["method"] == "h1" and t["semantics"] == "strict" for t in trees)
    roles = {d["role"] for d in trees[0]["inputs"]}
    assert roles == {"foon", "kitchen", "motions", "utensils", "goals"}
    assert all(len(d["sha256"]) == 64 for d in trees[0]["inputs"])


def test_table_output_and_classic_exit_1(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(
        capsys, "retrieve", "--goal", "whipped cream", "--method", "ids", "--semantics", "classic"
    )
    assert code == 1
    assert "beat" in out and "NOT executable: FU 1 (beat) cannot run: input mixer (on)" in out
    code, out, _ = run_cli(capsys, "retrieve", "--goal", "whipped cream", "--method", "optimal")
    assert code == 0 and "whisk" in out and "executable (2 FUs)" in out


def test_formats_and_atomic_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "retrieve", "--goal", "smoothie", "--format", "text")
    assert code == 0 and out.startswith("//\nO\tbanana")
    code, out, _ = run_cli(capsys, "retrieve", "--goal", "smoothie", "--format", "dot")
    assert out.startswith("digraph task_tree {")
    target = tmp_path / "tree.json"
    code, _, _ = run_cli(capsys, "retrieve", "--goal", "smoothie", "--method", "ids", "--out", str(target))
    assert code == 0 and json.loads(target.read_text())["method"] == "ids"
    assert [p.name for p in tmp_path.iterdir()] == ["tree.json"]  # no temporary file left
    d = tmp_path / "all"
    d.mkdir()
    code, _, _ = run_cli(capsys, "retrieve", "--format", "dot", "--out", str(d))
    assert sorted(p.name for p in d.iterdir()) == ["00-smoothie.dot", "01-salad.dot", "02-whipped-cream.dot"]


def test_check_json_and_text_trees(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good, bad = tmp_path / "good.json", tmp_path / "bad.txt"
    run_cli(capsys, "retrieve", "--goal", "smoothie", "--out", str(good))
    run_cli(
        capsys,
        "retrieve",
        "--goal",
        "smoothie",
        "--method",
        "h1",
        "--semantics",
        "classic",
        "--out",
        str(bad),
    )
    code, out, _ = run_cli(capsys, "check", str(good), "--kitchen", str(KITCHEN))
    assert code == 0 and out.startswith("executable")
    code, out, _ = run_cli(capsys, "check", str(bad), "--json")
    res = json.loads(out)
    assert code == 1 and res["check"]["failed_index"] == 2
    assert res["check"]["missing_input"] == {
        "label": "cutting board",
        "states": [],
        "ingredients": ["banana"],
        "container": None,
    }
    code, out, _ = run_cli(capsys, "check", str(bad), "--goal", "smoothie")
    assert code == 1 and "FU 2 (scoop) cannot run" in out


def test_unreachable_goal_exit_1_with_reason(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    kitchen = tmp_path / "k.json"
    kitchen.write_text(json.dumps([{"label": "banana", "states": ["whole"]}]))
    code, out, _ = run_cli(capsys, "retrieve", "--goal", "smoothie", "--kitchen", str(kitchen))
    out = " ".join(out.split())  # undo the table's line wrapping
    assert code == 1 and "neither in the kitchen nor producible" in out and "milk (in [carton])" in out
    code, out, _ = run_cli(capsys, "retrieve", "--goal", "smoothie (frozen)", "--json")
    (t,) = json.loads(out)
    assert (
        code == 1
        and "not in the FOON" in t["check"]["message"]
        and "smoothie (blended" in t["check"]["message"]
    )


@pytest.mark.parametrize(
    "argv",
    [
        ["retrieve", "--goal", "smoothy"],
        ["retrieve", "--kitchen", "/nonexistent/k.json"],
        ["retrieve", "--method", "ids", "--max-depth", "-1"],
        ["retrieve", "no-such-foon.txt", "--kitchen", str(KITCHEN), "--goal", "x"],
        ["retrieve", *[str(KITCHEN.parent / "kitchen_foon.txt")] * 2, "--goal", "smoothie"],  # no --kitchen
        ["check", "/nonexistent/tree.json"],
        ["check", str(KITCHEN)],  # a kitchen is not a tree
    ],
)
def test_bad_input_exit_2(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and err.startswith("foon: error: ") and err.count("\n") == 1 and out == ""


def test_bad_input_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "t.json"
    code, _, _ = run_cli(capsys, "retrieve", "--goal", "smoothy", "--out", str(target))
    assert code == 2 and not target.exists()


@pytest.mark.slow
def test_the_quick_exit_keeps_output_and_exit_codes(course_dir: Path) -> None:
    """``foon retrieve`` ends its process without the interpreter's teardown (foon_cli.cli.QUICK_EXIT):
    what it printed still arrives whole through a pipe, the exit code is the command's, and a reader
    that goes away early is no error."""
    import os
    import subprocess
    import sys

    c = course_dir
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # stdout block-buffered
    argv = [
        sys.executable,
        "-m",
        "foon_cli",
        "retrieve",
        str(c / "FOON.txt"),
        "--kitchen",
        str(c / "kitchen.json"),
    ]
    argv += ["--goals", str(c / "goal_nodes.json"), "--motions", str(c / "motion.txt"), "--method", "h1"]
    classic = subprocess.run(
        [*argv, "--semantics", "classic", "--json"], capture_output=True, timeout=120, env=env
    )
    trees = json.loads(classic.stdout)  # whole: 25 trees, hundreds of KB through the pipe
    assert len(trees) == 25 and classic.stderr == b""
    assert classic.returncode == (0 if all(t["executable"] for t in trees) else 1) == 1
    small = subprocess.run(  # a few hundred bytes: all of it still in stdout's buffer at the end
        [sys.executable, "-m", "foon_cli", "retrieve", "--goal", "salad", "--format", "text"],
        capture_output=True,
        timeout=60,
        env=env,
    )
    assert small.returncode == 0 and small.stdout.rstrip().endswith(b"//"), small.stdout[-200:]
    bad = subprocess.run([*argv[:4], str(c / "nope.txt")], capture_output=True, timeout=60, env=env)
    assert bad.returncode == 2 and bad.stderr.count(b"\n") == 1
    head = subprocess.Popen([*argv, "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    assert head.stdout is not None and head.stdout.read(100)
    head.stdout.close()  # the reader goes away after 100 bytes
    assert head.wait(timeout=120) in (0, 1) and b"Traceback" not in head.stderr.read()
