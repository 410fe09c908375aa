"""The golden recording and a course run (40+ FUs) in Foxglove Studio 1.48, as a person opens them:
the web bundle of npm ``@foxglove/studio-base`` (``tests/foxglove/``, installed by
``scripts/install_viewers.sh``) in headless Debian Chromium, the ``.mcap`` as a remote file over a
local HTTP server (127.0.0.1), the run's own ``foxglove-layout.json``. No Problems, every channel in
Topics, and the 3D panel shows the bodies on the table at the start, the middle and the end.

The page screenshots are kept as ``build/artifacts/foxglove-{golden,course}-{start,middle,end}.png``.
Slow (each recording takes one to two minutes to load and render on a busy host).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from mcap.reader import make_reader
from PIL import Image

from executor.read import read_mcap
from executor.record.foxglove_layout import LAYOUT_NAME

# one Chromium at a time: both browser files run on the same xdist worker (--dist loadgroup)
pytestmark = pytest.mark.xdist_group("browser")

REPO = Path(__file__).resolve().parents[1]
VIEWER = REPO / "tests" / "foxglove"
GOLDEN = REPO / "recordings" / "golden"
ARTIFACTS = REPO / "build" / "artifacts"
BACKGROUND = np.array([18, 18, 23])  # the 3D panel's dark background
TABLE = np.array([148, 115, 85])  # the table (0.55, 0.42, 0.30) as the 3D panel lights it
# the recorder of this tree: `-m foon_cli` from the repository root (the venv's `foon` script runs
# the checkout the venv was installed from, another one when the tree is a git worktree)
FOON = [sys.executable, "-m", "foon_cli"]


def _need(ok: bool, reason: str) -> None:
    if not ok:
        if os.environ.get("FOON_REQUIRE_DATA") == "1":  # CI: setup.sh installs them
            pytest.fail(reason)
        pytest.skip(reason)


def _sec(ns: int) -> str:
    return f"{ns // 1_000_000_000}.{ns % 1_000_000_000:09d}"


def _time_range(mcap: Path) -> tuple[int, int]:
    with mcap.open("rb") as f:
        stats = make_reader(f).get_summary().statistics
    return stats.message_start_time, stats.message_end_time


def open_in_foxglove(run: Path, name: str) -> dict[str, Any]:
    """``tests/foxglove/open_mcap.mjs`` on ``run``: shots at the start, middle and end."""
    start, end = _time_range(run / "run.mcap")
    times = {"start": start, "middle": (start + end) // 2, "end": end}
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    job = {
        "run_dir": str(run),
        "mcap": "run.mcap",
        "layout": LAYOUT_NAME,
        "chromium": shutil.which("chromium"),
        "timeout_s": 300,
        "shots": [
            {"label": k, "sec": _sec(t), "png": str(ARTIFACTS / f"foxglove-{name}-{k}.png")}
            for k, t in times.items()
        ],
    }
    path = ARTIFACTS / f"foxglove-{name}-job.json"
    path.write_text(json.dumps(job))
    done = subprocess.run(
        ["nice", "-n", "10", "node", str(VIEWER / "open_mcap.mjs"), str(path)],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def bodies_on_table(png: str, box: dict[str, float]) -> tuple[float, int]:
    """Of the 3D panel in a page screenshot: the share of table pixels, and the coloured pixels
    (neither table, background, nor the grey and white of labels) inside the table's bounding box."""
    px = np.asarray(Image.open(png).convert("RGB")).astype(int)
    x, y = int(box["x"]) + 1, int(box["y"]) + 1
    panel = px[y : y + int(box["height"]) - 2, x : x + int(box["width"]) - 2]
    table = np.abs(panel - TABLE).max(axis=2) <= 12
    if not table.any():
        return 0.0, 0
    rows, cols = np.nonzero(table)
    region = panel[rows.min() : rows.max() + 1, cols.min() : cols.max() + 1]
    coloured = (region.max(axis=2) - region.min(axis=2)) > 40
    other = (np.abs(region - TABLE).max(axis=2) > 40) & (np.abs(region - BACKGROUND).max(axis=2) > 40)
    return float(table.mean()), int((coloured & other).sum())


@pytest.fixture(scope="module")
def viewer() -> None:
    _need(shutil.which("chromium") is not None, "no chromium on PATH (scripts/setup.sh installs it)")
    _need(shutil.which("node") is not None, "no node (scripts/install_viewers.sh installs it)")
    _need(
        (VIEWER / "node_modules" / "@foxglove" / "studio-base" / "assets" / "index.js").is_file(),
        "no Foxglove bundle in tests/foxglove/node_modules (scripts/install_viewers.sh)",
    )


@pytest.fixture(scope="module")
def course_run(course_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """carrot salad, h2, physics only: 40+ FUs (79, all succeeding, at 3a76a6e)."""
    out = tmp_path_factory.mktemp("foxglove") / "carrot-salad"
    c = course_dir
    files = ["--kitchen", c / "kitchen.json", "--motions", c / "motion.txt", "--utensils", c / "utensils.txt"]
    args = [*files, "--goals", c / "goal_nodes.json", "--goal", "carrot salad", "--method", "h2"]
    cmd = [*FOON, "run", c / "FOON.txt", *args, "--success", "always", "--seed", "1", "--out", out]
    done = subprocess.run([str(x) for x in cmd], capture_output=True, text=True, timeout=900, cwd=REPO)
    # exit 1: the run failed (its last FU), and was recorded
    assert done.returncode in (0, 1) and (out / "run.mcap").is_file(), done.stderr[-2000:]
    return out


def check_opens(run: Path, name: str) -> None:
    got = open_in_foxglove(run, name)
    assert got["problem_count"] == 0 and not got["errors"], (got["problem_count"], got["errors"])
    assert set(got["topics"]) == set(read_mcap(run / "run.mcap").topics)  # every channel in Topics
    for shot in got["shots"]:
        assert shot["settled"], f"{name} {shot['label']}: the 3D panel kept changing"
        table, bodies = bodies_on_table(shot["png"], shot["box"])
        assert table > 0.05, f"{name} {shot['label']}: no table in the 3D panel ({table:.1%})"
        assert bodies > 150, f"{name} {shot['label']}: {bodies} body pixels on the table"


@pytest.mark.slow
def test_golden_opens_in_foxglove(viewer: None) -> None:
    check_opens(GOLDEN, "golden")


@pytest.mark.slow
@pytest.mark.dataset
def test_course_run_opens_in_foxglove(viewer: None, course_run: Path) -> None:
    summary = json.loads((course_run / "summary.json").read_text())
    assert len(summary["fus"]) >= 40
    check_opens(course_run, "course")
