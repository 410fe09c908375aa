"""What a new user and a script read in the first minutes (issue 21): set-up lines, the demo's
account of each run, progress in a pipe and on a terminal, summary lines, errors that name the
real mistake, reprs and help texts."""

from __future__ import annotations

import inspect
import io
import itertools
import os
import pty
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

import executor
import foon
from foon_cli.cli import build_parser
from foon_cli.ticker import Ticker

REPO = Path(__file__).resolve().parents[1]
FOON_BIN = str(Path(sys.executable).parent / "foon")


def cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """``foon ARGS`` with stdout and stderr pipes (not terminals), 80 columns."""
    env = {**os.environ, "COLUMNS": "80"}
    return subprocess.run([FOON_BIN, *args], capture_output=True, text=True, timeout=300, cwd=cwd, env=env)


def course_args(course: Path) -> list[str]:
    return [
        str(course / "FOON.txt"),
        "-k",
        str(course / "kitchen.json"),
        "--motions",
        str(course / "motion.txt"),
        "--utensils",
        str(course / "utensils.txt"),
        "--goals",
        str(course / "goal_nodes.json"),
    ]


# -- set-up ---------------------------------------------------------------------------------------

FAKE_PYTHON = """#!/usr/bin/env bash
case "$1" in
  -V) echo "Python 3.11.7" ;;
  -m) echo "$*" >> "$CALLS" ;;
esac
exit 0
"""


def test_setup_says_each_step_skips_pip_when_nothing_changed_and_names_the_next_command(
    tmp_path: Path,
) -> None:
    if shutil.which("bash") is None or shutil.which("sha256sum") is None:
        pytest.skip("needs bash and sha256sum")
    (tmp_path / "scripts").mkdir()
    for name in ("setup.sh", "install.sh"):
        shutil.copy2(REPO / "scripts" / name, tmp_path / "scripts" / name)
    # the npm side (the Foxglove browser test's packages) has its own stamp; not under test here
    (tmp_path / "scripts" / "install_viewers.sh").write_text("exit 0\n")
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")
    python = tmp_path / ".venv" / "bin" / "python"
    python.parent.mkdir(parents=True)
    python.write_text(FAKE_PYTHON)
    python.chmod(0o755)
    calls = tmp_path / "calls"
    calls.touch()
    env = {**os.environ, "CALLS": str(calls), "PYTHON": str(python)}

    def setup() -> str:
        done = subprocess.run(
            ["bash", str(tmp_path / "scripts" / "setup.sh")],
            capture_output=True,
            text=True,
            env=env,
            timeout=120,
        )
        assert done.returncode == 0, done.stderr
        return done.stderr

    first = setup()
    assert "1/3" in first and "2/3" in first and "3/3" in first
    assert first.strip().splitlines()[-1].startswith("setup: done. Next: source .venv/bin/activate")
    assert len(calls.read_text().splitlines()) == 1  # pip ran
    again = setup()
    assert "pip skipped" in again and len(calls.read_text().splitlines()) == 1
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'y'\n")
    setup()
    assert len(calls.read_text().splitlines()) == 2  # a changed pyproject.toml installs again


# -- progress -------------------------------------------------------------------------------------


def test_ticker_prints_at_once_then_at_most_every_interval_and_the_last_state() -> None:
    now = [0.0]
    out = io.StringIO()
    t = Ticker(out, interval_s=10.0, clock=lambda: now[0])
    for i in range(30):  # one update a second for 30 s
        t.update(f"step {i}")
        now[0] += 1.0
    t.close()
    assert out.getvalue().splitlines() == ["step 0", "step 10", "step 20", "step 29"]


@pytest.mark.slow
def test_a_sweep_in_a_pipe_prints_plain_lines_resumes_and_reports(tmp_path: Path, course_dir: Path) -> None:
    """whipped cream is unreachable under strict h2 on the course: its cases run no simulation."""
    out = tmp_path / "sweep"
    args = ["sweep", *course_args(course_dir), "-g", "whipped cream", "--methods", "h2", "--seeds", "0-1"]
    first = cli(*args, "--out", str(out))
    assert first.returncode == 0, first.stderr
    lines = first.stderr.splitlines()
    assert lines[0].startswith("sweep: 0/2 cases") and lines[-1].startswith("sweep: 2/2 cases (100%)")
    assert "━" not in first.stderr  # no bar drawn into a pipe
    again = cli(*args, "--out", str(out))
    assert "nothing to run: all 2 cases were already in" in again.stdout
    assert "0 local workers" not in again.stdout
    rep = cli("sweep", "report", str(out))
    assert rep.returncode == 0, rep.stderr
    assert rep.stderr.startswith("sweep report: computing the statistics")
    row = next(line for line in rep.stdout.splitlines() if "whipped cream" in line)
    assert "unreachable" in row and "66%" not in row
    assert "1 of 1 cells unreachable" in rep.stdout
    with Image.open(out / "report" / "rates.png") as im:
        assert im.width < 1200 and im.height < 1200


@pytest.mark.slow
def test_a_sweep_on_a_terminal_draws_a_bar_not_lines(tmp_path: Path, course_dir: Path) -> None:
    args = ["sweep", *course_args(course_dir), "-g", "whipped cream", "--methods", "h2", "--seeds", "0"]
    master, slave = pty.openpty()
    env = {**os.environ, "COLUMNS": "100", "TERM": "xterm"}
    proc = subprocess.Popen(
        [FOON_BIN, *args, "--out", str(tmp_path / "s")], stdout=slave, stderr=slave, env=env
    )
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:  # the child closed its side
            break
        if not data:
            break
        chunks.append(data)
    os.close(master)
    assert proc.wait(timeout=120) == 0
    text = b"".join(chunks).decode(errors="replace")
    assert "━" in text and "1/1" in text
    assert not re.search(r"^sweep: \d+/\d+ cases", text, re.M)


# -- the demo and listings ------------------------------------------------------------------------


@pytest.mark.slow
def test_the_demo_says_what_happened_why_and_how_to_look(tmp_path: Path) -> None:
    done = cli("demo", "--out", str(tmp_path / "demo"))
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "What happened:" in out and "physical model predicts" in out
    assert re.search(r"FU \d+ \w[\w ]* failed \dx: ", out)  # the failing FU and its reason
    for goal in ("smoothie", "salad", "whipped-cream"):
        assert f"rerun {tmp_path / 'demo' / goal / 'run.rrd'}" in out
    assert f"foon view {tmp_path / 'demo' / 'smoothie'}" in out and "rerun --web-viewer" in out
    assert not re.search(r"\w+\.py:\d+", out + done.stderr)  # no source location in a log line


@pytest.mark.slow
def test_retrieve_over_many_goals_ends_with_a_summary_line(course_dir: Path) -> None:
    done = cli("retrieve", *course_args(course_dir), "-m", "h2", "-s", "classic")
    assert done.returncode == 1
    assert done.stdout.strip().splitlines()[-1] == "4 of 25 executable (21 fail the check)"


def test_replay_columns_keep_numbers_whole_and_plan_step_is_not_a_decimal() -> None:
    done = cli("replay", str(REPO / "recordings" / "golden"))
    assert "plan:step" in done.stdout
    assert re.search(r"\b\d+:\d+\b", done.stdout)
    assert re.search(r"\d+\.\d\d–\d+\.\d\d", done.stdout)  # a sim-time range on one line


# -- errors ---------------------------------------------------------------------------------------


def test_a_kitchen_file_given_as_foon_is_one_line_exit_2(course_dir: Path) -> None:
    done = cli("info", str(course_dir / "kitchen.json"))
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "not a FOON file" in done.stderr


@pytest.mark.slow
def test_a_wrong_path_is_reported_before_a_missing_kitchen(tmp_path: Path) -> None:
    wrong = str(tmp_path / "shared" / "FOON.txt")
    for command in ("run", "retrieve"):
        done = cli(command, wrong, "--goal", "salad")
        assert done.returncode == 2
        assert f"{wrong}: no such file" in done.stderr and "kitchen" not in done.stderr
    done = cli("replay", wrong)
    assert done.returncode == 2 and "no such file" in done.stderr


def test_json_and_format_dot_conflict() -> None:
    done = cli("retrieve", "--goal", "salad", "--json", "--format", "dot")
    assert done.returncode == 2 and "give one" in done.stderr and not done.stdout


def test_diff_of_a_run_and_a_tree_says_it_compares_plans_only() -> None:
    golden = REPO / "recordings" / "golden"
    done = cli("diff", str(golden), str(golden / "task_tree.json"))
    assert done.stdout.startswith("comparing plans only")


def test_library_errors_carry_the_field_and_the_cli_names_the_flag_once(tmp_path: Path) -> None:
    with pytest.raises(foon.FoonError) as e:
        foon.load_problem([foon.examples.FOON, foon.examples.FOON])  # several files, no kitchen
    assert e.value.field == "kitchen" and "--" not in str(e.value)
    with pytest.raises(foon.FoonError) as e:
        foon.load_problem(goal="no such dish")
    assert e.value.field == "goal" and "--goal" not in str(e.value)
    done = cli("sweep", "--seeds", "5-3", "--out", str(tmp_path / "s"))
    assert done.returncode == 2 and done.stderr.count("--seeds") == 1, done.stderr


# -- the API --------------------------------------------------------------------------------------


def test_one_default_method_for_the_cli_and_the_api() -> None:
    api = inspect.signature(foon.retrieve).parameters["method"].default
    for command in ("retrieve", "run"):
        args = build_parser(command).parse_args([command])
        assert args.method == api == foon.DEFAULT_METHOD


def test_run_with_progress_true_draws_on_stderr(capfd) -> None:
    p = foon.load_problem(goal="whipped cream")
    r = executor.run(foon.retrieve(p), p, seed=0, progress=True)
    assert r.status in ("succeeded", "failed")
    assert "FU 0" in capfd.readouterr().err


def test_reprs_are_short_and_str_reads_as_the_plan(course_dir: Path) -> None:
    c = course_dir
    p = foon.load_problem(
        c / "FOON.txt", kitchen=c / "kitchen.json", motions=c / "motion.txt", goals=c / "goal_nodes.json"
    )
    assert len(repr(p)) < 300 and "2376 units" in repr(p)
    t = foon.retrieve(p, "h2", goal=p.goals[4])
    assert len(repr(t)) < 300 and str(t) != repr(t)
    assert str(t).count("\n") >= len(t.units) and "<table>" in t._repr_html_()
    unreachable = foon.retrieve(p, "h2", goal=p.goals[0])  # whipped cream: a cycle
    assert not unreachable.executable and unreachable.missing and unreachable.notes


def test_run_result_repr_is_one_short_line() -> None:
    p = foon.load_problem(goal="salad")
    r = executor.run(foon.retrieve(p), p, seed=0)
    assert "\n" not in repr(r) and len(repr(r)) < 200
    assert str(r).count("\n") == len(r.fus) + 1 and "<table>" in r._repr_html_()


# -- help -----------------------------------------------------------------------------------------


def test_help_is_plain_with_one_metavar_and_short_flag_scheme() -> None:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, p in sub.choices.items():
        text = p.format_help()
        assert "``" not in text, name
        if "--kitchen" in text:
            assert "-k FILE, --kitchen FILE" in text, name
        if "--method " in text:
            assert "-m {" in text and "default: h1" in text, name
    follow = sub.choices["replay"].format_help()
    assert "at most 5 s" in " ".join(follow.split())


def test_info_ends_with_a_summary_line_and_does_not_cut_file_names(data_dir: Path) -> None:
    files = sorted(str(p) for p in (data_dir / "official").glob("*.txt"))
    done = cli("info", *files)
    assert done.returncode == 0, done.stderr
    last = done.stdout.strip().splitlines()[-1]
    assert re.fullmatch(
        r"111 file\(s\): \d+ units after merging \(\d+ duplicates removed\), \d+ diagnostic\(s\)", last
    )
    assert "…" not in done.stdout


def test_view_serves_the_web_viewer_and_prints_its_url() -> None:
    import socket
    import urllib.request

    def free_port() -> int:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            return int(s.getsockname()[1])

    http, grpc = free_port(), free_port()
    golden = str(REPO / "recordings" / "golden")
    proc = subprocess.Popen(
        [FOON_BIN, "view", golden, "--port", str(http), "--grpc-port", str(grpc)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        first = proc.stdout.readline() if proc.stdout else ""
        assert first.startswith("serving ") and f"open http://127.0.0.1:{http}/?url=" in first, first
        with urllib.request.urlopen(f"http://127.0.0.1:{http}/", timeout=10) as r:
            assert r.status == 200
    finally:
        proc.terminate()  # SIGTERM: foon view stops its viewer
        assert proc.wait(timeout=30) == 0
    done = cli("view", golden + "/run.mcap")
    assert done.returncode == 2 and "--to-rrd" in done.stderr


@pytest.mark.slow
def test_report_plots_keep_the_legend_off_the_axes_with_many_goals() -> None:
    from executor.sweep import report

    cells = [
        {
            "goal": f"goal number {i}",
            "method": m,
            "semantics": "strict",
            "n": 2,
            "rate": 0.5,
            "ci_low": 0.1,
            "ci_high": 0.9,
            "predicted": 0.3,
            "predicted_retries": 0.6,
            "unreachable": 0,
        }
        for i in range(25)
        for m in ("h1", "h2")
    ]
    fig = report._plot_calibration(cells)
    fig.canvas.draw()
    legend = fig.legends[0].get_window_extent()
    assert all(not legend.overlaps(ax.get_window_extent()) for ax in fig.axes)
    fig = report._plot_rates(cells)
    fig.canvas.draw()
    labels = [t.get_window_extent() for t in fig.axes[0].get_yticklabels()]
    assert len(labels) == 25 and all(not a.overlaps(b) for a, b in itertools.pairwise(labels))
