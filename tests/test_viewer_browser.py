"""The golden ``.rrd`` in Rerun's web viewer (headless Chromium, software WebGL): it loads, renders
and shows the recording. The screenshot is kept at ``build/artifacts/rerun-web-viewer-golden.png``
(the README names it; CI keeps it as an artifact) so people can look at what a first open shows.

Slow (the viewer takes ~40-100 s to load and render here) and skipped only when no Chromium is
installed (``scripts/setup.sh`` installs Debian ``chromium``).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from web_viewer import chromium, open_in_viewer

REPO = Path(__file__).resolve().parents[1]
GOLDEN_RRD = REPO / "recordings" / "golden" / "run.rrd"
SCREENSHOT = REPO / "build" / "artifacts" / "rerun-web-viewer-golden.png"
TABLE_RGB = (140, 107, 77)  # the table's colour (0.55, 0.42, 0.30), lit


@pytest.mark.slow
def test_golden_rrd_renders_in_the_web_viewer() -> None:
    if chromium() is None:
        if os.environ.get("FOON_REQUIRE_DATA") == "1":  # CI: setup.sh installs it
            pytest.fail("no chromium on PATH (scripts/setup.sh installs Debian chromium)")
        pytest.skip("no chromium on PATH (scripts/setup.sh installs Debian chromium)")
    shot = open_in_viewer(GOLDEN_RRD, SCREENSHOT)
    assert SCREENSHOT.is_file()
    assert shot.canvas, "no full-page canvas: the viewer did not start"
    text = shot.page_text.lower()
    assert not any(w in text for w in ("error", "panic", "failed")), shot.page_text[:500]
    assert shot.colours > 1000 and shot.spread > 20, (shot.colours, shot.spread)  # not a blank page
    px = np.asarray(shot.image.convert("RGB")).astype(int)
    scene = px[:, : px.shape[1] // 3]  # the Scene view is the left column of the blueprint
    table = (np.abs(scene - np.array(TABLE_RGB)).max(axis=2) <= 16).mean()
    assert table > 0.02, f"the 3D scene shows no table ({table:.1%} of its pixels)"
