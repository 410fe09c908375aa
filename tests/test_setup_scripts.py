"""scripts/install.sh: a failed pip install is retried without pip's cache; the last failure stands.

Run against a stand-in ``.venv/bin/python`` that logs its arguments and fails a set number of
times, in a copy of the script, so nothing is installed."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

FAKE_PYTHON = """#!/usr/bin/env bash
echo "$*" >> "$CALLS"
n=$(wc -l < "$CALLS")
echo "WARNING: Location 'file:///opt/pypi-more/simple/idna/' is ignored."
if [ "$n" -le "$FAILS" ]; then
  echo "json.decoder.JSONDecodeError: Unterminated string starting at: line 1 column 65528" >&2
  exit 2
fi
"""


def install(tmp_path: Path, fails: int) -> tuple[subprocess.CompletedProcess[str], list[str]]:
    (tmp_path / "scripts").mkdir()
    shutil.copy2(REPO / "scripts" / "install.sh", tmp_path / "scripts" / "install.sh")
    python = tmp_path / ".venv" / "bin" / "python"
    python.parent.mkdir(parents=True)
    python.write_text(FAKE_PYTHON)
    python.chmod(0o755)
    calls = tmp_path / "calls"
    calls.touch()
    env = {**os.environ, "CALLS": str(calls), "FAILS": str(fails), "SETUP_RETRY_SECONDS": "0"}
    done = subprocess.run(
        ["bash", str(tmp_path / "scripts" / "install.sh")],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    return done, calls.read_text().splitlines()


@pytest.fixture(autouse=True)
def needs_bash() -> None:
    if shutil.which("bash") is None:
        pytest.skip("no bash")


def test_a_first_success_installs_once(tmp_path: Path) -> None:
    done, calls = install(tmp_path, fails=0)
    assert done.returncode == 0, done.stderr
    assert len(calls) == 1
    assert "-m pip install" in calls[0] and "-e .[dev]" in calls[0]
    assert "--no-cache-dir" not in calls[0]
    assert "retrying" not in done.stderr
    assert "WARNING: Location" not in done.stderr  # the machine's index warnings are dropped


def test_a_bad_index_answer_is_retried_without_the_cache(tmp_path: Path) -> None:
    done, calls = install(tmp_path, fails=2)
    assert done.returncode == 0, done.stderr
    assert len(calls) == 3
    assert "--no-cache-dir" not in calls[0]
    assert all("--no-cache-dir" in c for c in calls[1:])
    assert "attempt 1 of 3" in done.stderr and "attempt 2 of 3" in done.stderr
    assert done.stderr.count("JSONDecodeError") == 2  # pip's own error is shown each time


def test_the_last_failure_stands_with_pips_exit_code(tmp_path: Path) -> None:
    done, calls = install(tmp_path, fails=5)
    assert done.returncode == 2
    assert len(calls) == 3
    assert "pip install failed 3 times (exit 2)" in done.stderr
