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

from executor.record import layout as L
from foon.errors import FoonError
from foon.fs import atomic_write_text


def revision_name(name: str, revision: int) -> str:
    """``task_tree.json`` for revision 0, ``task_tree.rev<k>.json`` for the k-th replan."""
    if revision == 0:
        return name
    stem, dot, ext = name.rpartition(".")
    return f"{stem}.rev{revision}{dot}{ext}" if dot else f"{name}.rev{revision}"


def _is_run_file(name: str) -> bool:
    if name in (L.RUN_RRD, L.RUN_MCAP, L.RUN_SUMMARY):
        return True
    return any(
        name.startswith(stem + ".") and name.endswith("." + ext)
        for stem, _, ext in (b.rpartition(".") for b in (L.RUN_TREE_FOON, L.RUN_TREE_JSON))
    )


class RunDirectory:
    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise FoonError("run directory path exists and is not a directory", str(self.path))
        self.path.mkdir(parents=True, exist_ok=True)

    def clear(self) -> list[str]:
        """Remove the files a previous run left here (the layout's names only), before a new run.

        Otherwise a rerun into the same directory could leave, say, an old ``run.rrd`` beside a
        new ``--no-rrd`` run, or an old replan's tree, or an old ``summary.json`` while the new
        run is still going.
        """
        removed = []
        for p in self.path.iterdir():
            if p.is_file() and _is_run_file(p.name):
                p.unlink()
                removed.append(p.name)
        return sorted(removed)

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
        return p

    def write_json(self, name: str, data: Any) -> Path:
        return self.write_text(name, json.dumps(data, indent=2, ensure_ascii=False) + "\n")
