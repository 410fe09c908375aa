"""The MuJoCo scene of a run: what each label is (:mod:`.kinds`), where it stands (:mod:`.layout`), how
its bodies are made (:mod:`.bodies`), the compiled scene (:mod:`.model`, built by :mod:`.builder`) and
objects that appear while the run goes on (:mod:`.appear`).

``MUJOCO_GL`` is defaulted once, in ``executor/__init__.py`` (which runs before any module here).
"""

from __future__ import annotations

from executor.scene.appear import appear, split
from executor.scene.builder import build_scene
from executor.scene.layout import scene_labels
from executor.scene.model import Scene, SceneObject, model_digest

__all__ = [
    "Scene",
    "SceneObject",
    "appear",
    "build_scene",
    "model_digest",
    "scene_labels",
    "split",
]
