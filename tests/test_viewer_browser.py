"""The Rerun web viewer (headless Chromium, software WebGL) on the golden recording and on a course run
of 67 FUs: it opens at the start (not at the end), the run unfolds (the task-tree window and the plan
change between start, middle and end), and the golden run's failed FU is marked in red in the graph,
and the timing chart at the end and nowhere at the start. Each picture is taken paused at its time,
set and checked through the viewer's Viewer Control API (``tests/rerun_control_helpers.py``).

Screenshots at start, middle and end are kept in ``build/artifacts/rerun-<name>-<k>.png`` (CI keeps
them as artifacts; ``FOON_SHOTS_DIR`` puts them elsewhere). Slow (the viewer takes 40-170 s to load
here) and skipped only when no Chromium is installed (``scripts/setup.sh`` installs Debian
``chromium``).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rerun_web_helpers import Opening, Phase, chromium, shots_over_time

from executor.read import read_rrd
from executor.record import tree_view as TV

# one Chromium at a time: both browser files run on the same xdist worker (--dist loadgroup)
pytestmark = pytest.mark.xdist_group("browser")

REPO = Path(__file__).resolve().parents[1]
GOLDEN_RRD = REPO / "recordings" / "golden" / "run.rrd"
SHOTS = Path(os.environ.get("FOON_SHOTS_DIR", REPO / "build" / "artifacts"))
TABLE_RGB = (140, 107, 77)  # the table's colour (0.55, 0.42, 0.30), lit
RED = TV.STATUS_COLOR["failed"][:3]

# panels of the default blueprint, as shares of the page (columns 4:4:6, the time panel below)
SCENE = (0.0, 0.28, 0.05, 0.75)  # x0, x1, y0, y1
GRAPH = (0.29, 0.56, 0.05, 0.50)
CHART = (0.58, 1.0, 0.62, 0.83)


def need_chromium() -> None:
    if chromium() is None:
        if os.environ.get("FOON_REQUIRE_DATA") == "1":  # CI: setup.sh installs it
            pytest.fail("no chromium on PATH (scripts/setup.sh installs Debian chromium)")
        pytest.skip("no chromium on PATH (scripts/setup.sh installs Debian chromium)")


def region(img, box: tuple[float, float, float, float]) -> np.ndarray:
    px = np.asarray(img.convert("RGB")).astype(int)
    h, w = px.shape[:2]
    x0, x1, y0, y1 = box
    return px[int(y0 * h) : int(y1 * h), int(x0 * w) : int(x1 * w)]


def share(px: np.ndarray, rgb: tuple[int, ...], tol: int = 40) -> float:
    return float((np.abs(px - np.array(rgb)).max(axis=2) <= tol).mean())


def coloured(px: np.ndarray) -> float:
    """The share of saturated pixels (bars, coloured text): not white, grey or black."""
    return float(((px.max(axis=2) - px.min(axis=2)) > 60).mean())


def table_in_scene_view(img) -> tuple[int, int, int]:
    """The first and last column of table pixels in the Scene view and the view's width (to the
    grey line that ends it): a table cut by the view's edge reaches column 0 or the last one."""
    px = np.asarray(img.convert("RGB")).astype(int)
    h, w = px.shape[:2]
    rows = px[int(SCENE[2] * h) : int(SCENE[3] * h), : int(0.35 * w)]
    line = np.flatnonzero((np.abs(rows[0] - 223) <= 8).all(axis=1) & (np.arange(rows.shape[1]) > 0.2 * w))
    width = int(line[0])
    table = (np.abs(rows[:, :width] - np.array(TABLE_RGB)).max(axis=2) <= 16).any(axis=0)
    cols = np.flatnonzero(table)
    return int(cols[0]), int(cols[-1]), width


def assert_frames_the_table(img) -> None:
    first, last, width = table_in_scene_view(img)
    assert first >= 3 and last <= width - 4, (first, last, width)  # neither edge cuts the table
    assert last - first >= 0.8 * width, (first, last, width)  # and it fills the view's width


def end_s(rrd: Path) -> float:
    return read_rrd(rrd).event_times[-1] / 1e9


def unfold(rrd: Path, name: str) -> tuple[Opening, list[Phase]]:
    t_end = end_s(rrd)
    opening, phases = shots_over_time(rrd, SHOTS, f"rerun-{name}", [0.0, t_end / 2, t_end])
    # it opens at the start and plays (Rerun 0.47 cannot open paused): by the time the page first
    # reports a time cursor it may have played a few seconds, never from the end
    assert opening.time_ns < t_end * 1e9 / 2, opening
    return opening, phases


@pytest.mark.slow
def test_golden_run_unfolds_from_t0_and_marks_its_failed_fu() -> None:
    need_chromium()
    _, (start, middle, end) = unfold(GOLDEN_RRD, "golden")
    for p in (start, middle, end):
        assert p.path.is_file()
    assert share(region(start.image, SCENE), TABLE_RGB, tol=16) > 0.02  # the table fills the Scene view
    assert_frames_the_table(start.image)
    assert share(region(start.image, GRAPH), RED) == 0.0
    # at the end the failed FU is red in the graph and the timing chart (the plan's mark: test_record_rerun)
    for box in (GRAPH, CHART):
        assert share(region(end.image, box), RED) > 0.0, box
    assert not np.array_equal(region(start.image, GRAPH), region(middle.image, GRAPH))


@pytest.fixture(scope="module")
def course_run(course_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("course") / "run"
    c = course_dir
    cmd = [sys.executable, "-m", "foon_cli", "run", str(c / "FOON.txt"), "--kitchen", str(c / "kitchen.json")]
    cmd += ["--goals", str(c / "goal_nodes.json"), "--motions", str(c / "motion.txt")]
    cmd += ["--utensils", str(c / "utensils.txt"), "--goal", "greek salad", "--method", "h1"]
    cmd += ["--semantics", "strict", "--seed", "1", "--success", "always", "--no-mcap", "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True, timeout=900)
    return out / "run.rrd"


@pytest.mark.slow
@pytest.mark.dataset
def test_a_67_fu_course_run_unfolds_in_the_web_viewer(course_run: Path) -> None:
    need_chromium()
    rec = read_rrd(course_run)
    assert sum(1 for e in rec.events if e["type"] == "fu_finished") >= 40
    _, (start, middle, end) = unfold(course_run, "course")
    graphs = [region(p.image, GRAPH) for p in (start, middle, end)]
    assert not np.array_equal(graphs[0], graphs[1]) and not np.array_equal(graphs[1], graphs[2])
    # the timing chart fills with a bar per finished FU: empty at the start, not later
    bars = [coloured(region(p.image, CHART)) for p in (start, middle, end)]
    assert bars[0] < 0.01 < min(bars[1:]), bars
    assert share(region(start.image, SCENE), TABLE_RGB, tol=16) > 0.02
    assert_frames_the_table(start.image)
