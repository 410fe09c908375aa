"""A run directory: every file written under a temporary name and renamed when complete.

``foon run`` writes ``run.rrd``, ``run.mcap``, ``summary.json`` and the task tree (FOON text and
JSON) into one directory. The sinks write to ``.<name>.partial`` while the run goes on; only a
finished, closed file is renamed to its real name, and ``summary.json`` is written last, so a
crash never leaves a file that looks complete (a killed run's ``.run.mcap.partial`` is still a
readable MCAP prefix).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from foon.commands.common import atomic_write_text


def revision_name(name: str, revision: int) -> str:
    """``task_tree.json`` for revision 0, ``task_tree.rev<k>.json`` for the k-th replan."""
    if revision == 0:
        return name
    stem, dot, ext = name.rpartition(".")
    return f"{stem}.rev{revision}{dot}{ext}" if dot else f"{name}.rev{revision}"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class RunDirectory:
    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)

    def final(self, name: str) -> Path:
        return self.path / name

    def partial(self, name: str) -> Path:
        """Where a file is written while incomplete."""
        return self.path / f".{name}.partial"

    def commit(self, name: str) -> Path:
        """Rename the finished partial file to its real name (atomic on one file system)."""
        src, dst = self.partial(name), self.final(name)
        with open(src, "rb") as f:
            os.fsync(f.fileno())
        os.replace(src, dst)
        return dst

    def write_text(self, name: str, text: str) -> Path:
        p = self.final(name)
        atomic_write_text(p, text)
        os.chmod(p, 0o666 & ~_umask())  # the temporary file was private; give it the usual mode
        return p

    def write_json(self, name: str, data: Any) -> Path:
        return self.write_text(name, json.dumps(data, indent=2, ensure_ascii=False) + "\n")
