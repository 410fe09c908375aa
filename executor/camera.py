"""Optional offscreen camera frames (``RunConfig.camera``), JPEG-encoded with Pillow.

Rendering is headless: ``MUJOCO_GL`` defaults to ``egl`` (set in ``executor/__init__.py``, before any
module of the package imports MuJoCo; ``osmesa`` works too). Debian packages: ``libegl1 libegl-mesa0
libgl1-mesa-dri libgbm1`` for EGL, ``libosmesa6`` for OSMesa. When no GL context can be made,
:func:`open_camera` returns the reason instead of a camera and the run goes on without frames.
Shadows and MSAA are off (about 20× cheaper on a CPU).
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass

import mujoco
import numpy as np
from PIL import Image

from executor.scene import Scene

JPEG_QUALITY = 85


@dataclass(frozen=True)
class Frame:
    width: int
    height: int
    jpeg: bytes


class Camera:
    """A fixed free camera looking at the middle of the table."""

    def __init__(self, scene: Scene, width: int, height: int) -> None:
        m = scene.model
        m.vis.global_.offwidth = max(int(m.vis.global_.offwidth), width)
        m.vis.global_.offheight = max(int(m.vis.global_.offheight), height)
        self.renderer = mujoco.Renderer(m, height, width)
        self.width, self.height = width, height
        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        table = m.geom("table_top")
        centre = scene.data.xpos[scene.model.body("table").id]
        self.cam.lookat[:] = (centre[0], centre[1], 0.05)
        self.cam.distance = float(1.6 * max(table.size[0], table.size[1]) + 0.6)
        self.cam.azimuth = 90.0
        self.cam.elevation = -45.0
        self.opt = mujoco.MjvOption()

    def render(self, data: mujoco.MjData) -> Frame:
        self.renderer.update_scene(data, self.cam, self.opt)
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        pixels: np.ndarray = self.renderer.render()
        buf = io.BytesIO()
        Image.fromarray(pixels).save(buf, format="JPEG", quality=JPEG_QUALITY)
        return Frame(self.width, self.height, buf.getvalue())

    def close(self) -> None:
        self.renderer.close()


def open_camera(scene: Scene, width: int, height: int) -> tuple[Camera | None, str]:
    """A camera, or None and the reason no GL context could be made."""
    backend = os.environ.get("MUJOCO_GL", "")
    try:
        return Camera(scene, width, height), ""
    except Exception as e:  # no display / no EGL / no OSMesa: every GL failure means the same here
        return None, (
            f"camera frames disabled: no offscreen GL context (MUJOCO_GL={backend or 'unset'}: {e}); "
            "install libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1 (EGL) or libosmesa6 (MUJOCO_GL=osmesa)"
        )
