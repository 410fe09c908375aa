"""Test helpers: open a ``.rrd`` in Rerun's web viewer, in headless Chromium driven over the DevTools
protocol, and take screenshots at given times (``test_viewer_browser.py``; by hand:
``python scripts/rerun_shots.py FILE.rrd OUTDIR``).

``rerun FILE --web-viewer`` serves the viewer over HTTP and the recording over gRPC, both bound to
127.0.0.1 on free ports; Chromium runs with software WebGL (SwiftShader) and talks DevTools over a
pipe (``--remote-debugging-pipe``: NUL-terminated JSON on fds 3 and 4, no websocket client needed).
The ``rerun`` script starts a child ``rerun_cli/rerun`` that outlives it, so both run in a session
of their own and the whole process group is stopped at the end. The time cursor is moved and read
through the viewer's own Viewer Control API (``rerun_control_helpers.py``), not by typing into the page.
"""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager, suppress
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import rerun_control_helpers as VC
from PIL import Image, ImageStat

RERUN = Path(sys.executable).parent / "rerun"
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")
WINDOW = (1600, 1000)
ATTACH_TRIES = 3


def chromium() -> str | None:
    return next((p for p in map(shutil.which, CHROMIUM_NAMES) if p), None)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _stop_group(proc: subprocess.Popen[Any]) -> None:
    """Stop the process group this helper started (``proc`` leads it), then reap ``proc``."""
    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline:  # the group's other members (rerun_cli/rerun) too
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.1)
    with suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)


@contextmanager
def serve(rrd: Path) -> Iterator[str]:
    """``rerun rrd --web-viewer`` on 127.0.0.1; yields the URL that opens the recording."""
    http_port, grpc_port = free_port(), free_port()
    cmd = [
        str(RERUN),
        str(rrd),
        "--web-viewer",
        "--bind",
        "127.0.0.1",
        "--web-viewer-port",
        str(http_port),
        "--port",
        str(grpc_port),
    ]
    env = {**os.environ, "BROWSER": "/bin/true"}
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True
    )
    try:
        base = f"http://127.0.0.1:{http_port}/"
        deadline = time.monotonic() + 60
        while True:
            if proc.poll() is not None:
                err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
                raise RuntimeError(f"rerun exited with {proc.returncode}: {err[-2000:]}")
            try:
                with urllib.request.urlopen(base, timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise TimeoutError("the rerun web viewer did not answer within 60 s")
            time.sleep(0.5)
        proxy = urllib.parse.quote(f"rerun+http://127.0.0.1:{grpc_port}/proxy", safe="")
        yield f"{base}?url={proxy}"
    finally:
        _stop_group(proc)


class DevTools:
    """The DevTools protocol over Chromium's pipe: one page target, commands answered in order."""

    def __init__(self, browser: str, profile: Path) -> None:
        r_ours, w_chrome = os.pipe()  # chrome writes fd 4 -> we read
        r_chrome, w_ours = os.pipe()  # we write -> chrome reads fd 3
        w, h = WINDOW
        args = [
            browser,
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu-sandbox",
            "--enable-unsafe-swiftshader",
            "--use-angle=swiftshader",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            f"--user-data-dir={profile}",
            f"--window-size={w},{h}",
            "--remote-debugging-pipe",
            "about:blank",
        ]

        if min(r_chrome, w_chrome) <= 4:
            raise RuntimeError("pipe fds collide with DevTools' fds 3 and 4")
        # bash (dash takes one-digit fds only) puts the pipe ends on fds 3 (chrome reads) and 4
        # (chrome writes), then execs chromium
        wrapper = [shutil.which("bash") or "/bin/bash", "-c", f'exec "$0" "$@" 3<&{r_chrome} 4>&{w_chrome}']
        self.proc = subprocess.Popen(
            [*wrapper, *args],
            pass_fds=(r_chrome, w_chrome),
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        os.close(r_chrome)
        os.close(w_chrome)
        self._r = os.fdopen(r_ours, "rb", buffering=0)
        self._w = os.fdopen(w_ours, "wb", buffering=0)
        self._buf = b""
        self._id = 0
        self.console: list[str] = []
        self.url = "about:blank"
        self.attach()

    def attach(self) -> None:
        """A page target and a session on it (again after Chromium dropped the page)."""
        target = self.call("Target.createTarget", url=self.url)["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        self.call("Page.enable", session=True)
        self.call("Runtime.enable", session=True)

    def page_call(self, method: str, **params: Any) -> dict[str, Any]:
        """A command to the page; when Chromium answers that no page is attached (it happened once:
        ``Page.captureScreenshot: Not attached to an active page``), attach again and retry."""
        for attempt in range(ATTACH_TRIES):
            try:
                return self.call(method, session=True, **params)
            except RuntimeError as e:
                if "attached" not in str(e).lower() or attempt == ATTACH_TRIES - 1:
                    raise
                self.attach()
        raise AssertionError("unreachable")

    def viewport(self, size: tuple[int, int] | None) -> None:
        """Render the page at ``size`` (CSS pixels), or at the window's own size again with None."""
        if size is None:
            self.page_call("Emulation.clearDeviceMetricsOverride")
            return
        w, h = size
        metrics = {"width": w, "height": h, "deviceScaleFactor": 1, "mobile": False}
        self.page_call("Emulation.setDeviceMetricsOverride", **metrics)

    def navigate(self, url: str) -> None:
        self.url = url
        self.page_call("Page.navigate", url=url)

    def _read(self) -> dict[str, Any]:
        while b"\0" not in self._buf:
            data = self._r.read(1 << 16)
            if not data:
                raise RuntimeError("chromium closed the DevTools pipe")
            self._buf += data
        msg, _, self._buf = self._buf.partition(b"\0")
        return json.loads(msg)

    def call(self, method: str, session: bool = False, **params: Any) -> dict[str, Any]:
        self._id += 1
        msg: dict[str, Any] = {"id": self._id, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        self._w.write(json.dumps(msg).encode() + b"\0")
        while True:
            m = self._read()
            if m.get("method") == "Runtime.consoleAPICalled":
                args = m["params"].get("args", [])
                self.console.append(" ".join(str(a.get("value", a.get("description", ""))) for a in args))
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})

    def evaluate(self, js: str) -> Any:
        res = self.page_call("Runtime.evaluate", expression=js, returnByValue=True)
        return res["result"].get("value")

    def screenshot(self) -> Image.Image:
        data = self.page_call("Page.captureScreenshot", format="png")["data"]
        return Image.open(io.BytesIO(base64.b64decode(data))).convert("RGB")

    def close(self) -> None:
        with suppress(RuntimeError, OSError):
            self.call("Browser.close")
        self._w.close()
        self._r.close()
        _stop_group(self.proc)


def detail(img: Image.Image) -> tuple[int, float]:
    small = img.resize((img.width // 2, img.height // 2))
    colours = len(small.getcolors(maxcolors=1 << 20) or ())
    return colours, sum(ImageStat.Stat(img).stddev) / 3


def settle(dt: DevTools, *, wait_s: float, settle_s: float, min_colours: int = 200) -> Image.Image:
    """Screenshots every second until the picture shows detail and stops changing for ``settle_s``
    (the page's state, not a fixed sleep), or ``wait_s`` has passed."""
    t0 = time.monotonic()
    last: Image.Image | None = None
    stable_since: float | None = None
    while True:
        time.sleep(1.0)
        img = dt.screenshot()
        now = time.monotonic()
        if detail(img)[0] > min_colours and last is not None and _close(img, last):
            stable_since = stable_since or now
            if now - stable_since >= settle_s:
                return img
        else:
            stable_since = None
        last = img
        if now - t0 > wait_s:
            return img


def viewer_state(dt: DevTools) -> VC.ViewerState | None:
    """The viewer's state through its Viewer Control API (None before the viewer has started)."""
    raw = dt.evaluate(VC.STATE_JS)
    return None if raw is None else VC.parse_state(bytes(raw))


def wait_until(
    dt: DevTools, ready: Callable[[VC.RecordingState], bool], *, wait_s: float, what: str
) -> VC.RecordingState:
    """Poll the viewer's state every half second until its recording satisfies ``ready``."""
    deadline = time.monotonic() + wait_s
    while True:
        state = viewer_state(dt)
        rec = VC.recording(state) if state else None
        if rec is not None and ready(rec):
            return rec
        if time.monotonic() > deadline:
            raise TimeoutError(f"the web viewer did not get to {what} within {wait_s:.0f} s (last: {rec})")
        time.sleep(0.5)


def seek(dt: DevTools, timeline: str, nanos: int, *, wait_s: float) -> VC.RecordingState:
    """Pause at ``nanos`` on ``timeline`` and wait until the viewer's own state says it is there."""
    request = VC.set_time_request(timeline, nanos, paused=True)
    dt.page_call("Runtime.evaluate", expression=VC.control_js(request), returnByValue=True, awaitPromise=True)
    return wait_until(
        dt,
        lambda r: r.time_ns == nanos and r.play_state == "paused",
        wait_s=wait_s,
        what=f"{nanos / 1e9:.3f} s, paused",
    )


@dataclass(frozen=True)
class Phase:
    name: str
    image: Image.Image
    path: Path


# the page's size while the recording streams in: every arriving chunk repaints the viewer, which
# SwiftShader does on the CPU in time proportional to the pixels (a 9 MB course run took over 7 min
# to arrive at 1600 x 1000 on 2 busy cores)
LOADING_VIEWPORT = (320, 200)


@dataclass(frozen=True)
class Opening:
    """How the viewer opened the recording: its time cursor and play state when it first had one."""

    time_ns: int
    play_state: str


def shots_over_time(
    rrd: Path,
    out_dir: Path,
    stem: str,
    times_s: Sequence[float],
    *,
    timeline: str = "sim_time",
    wait_s: float = 240.0,
    settle_s: float = 4.0,
) -> tuple[Opening, list[Phase]]:
    """Open ``rrd`` once; how it opened, then one screenshot per time in ``times_s``, each paused
    there through the Viewer Control API (checked in the viewer's state, not in the picture) once
    every event up to the last of ``times_s`` has arrived; saved as ``<stem>-<k>.png``."""
    browser = chromium()
    if browser is None:
        raise FileNotFoundError("no chromium on PATH")
    out_dir.mkdir(parents=True, exist_ok=True)
    last_ns = round(max(times_s) * 1e9)
    with serve(rrd) as url, tempfile.TemporaryDirectory() as profile:
        dt = DevTools(browser, Path(profile))
        try:
            dt.viewport(LOADING_VIEWPORT)  # software GL repaints the page as data arrives: keep it small
            dt.navigate(url)
            opened = wait_until(dt, lambda r: r.time_ns is not None, wait_s=wait_s, what="a time cursor")
            opening = Opening(opened.time_ns or 0, opened.play_state)
            seek(dt, timeline, 0, wait_s=wait_s)
            wait_until(
                dt,
                lambda r: r.ranges.get(timeline, (0, -1))[1] >= last_ns,
                wait_s=4 * wait_s,
                what=f"data up to {max(times_s):.3f} s",
            )
            dt.viewport(None)
            phases = []
            for k, t in enumerate(times_s):
                seek(dt, timeline, round(t * 1e9), wait_s=wait_s)
                img = settle(dt, wait_s=wait_s, settle_s=settle_s)
                path = out_dir / f"{stem}-{k}.png"
                img.save(path)
                phases.append(Phase(f"{t:.1f} s", img, path))
            return opening, phases
        finally:
            dt.close()


def _close(a: Image.Image, b: Image.Image, frac: float = 0.005) -> bool:
    """The two screenshots differ in under ``frac`` of their pixels (0.5 %: a blinking cursor, a clock)."""
    from PIL import ImageChops

    diff = ImageChops.difference(a, b).convert("L").point(lambda v: 255 if v > 16 else 0)
    changed = sum(diff.histogram()[255:])
    return changed < frac * a.width * a.height
