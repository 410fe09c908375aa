"""Open any recording by its name: a ``.mcap``, a ``.rrd``, or a run directory."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from executor.read.mcap import read_mcap
from executor.read.recording import Recording
from executor.read.rrd import read_rrd
from executor.record import layout as L
from foon.errors import FoonError

PARTIAL = ".partial"  # a run still being written, or killed: ``.run.mcap.partial`` (see rundir.py)


def recording_format(path: str | Path) -> str | None:
    """``"mcap"`` or ``"rrd"`` by the file name (a ``.partial`` one too), else None."""
    name = Path(path).name.lower()
    if name.endswith(PARTIAL):
        name = name[: -len(PARTIAL)]
    for fmt in ("mcap", "rrd"):
        if name.endswith(f".{fmt}"):
            return fmt
    return None


def run_recordings(directory: str | Path) -> list[Path]:
    """The recordings of a run directory: ``run.mcap`` and ``run.rrd``, or, for a run that did not
    finish, their ``.partial`` files."""
    d = Path(directory)
    out = []
    for fname in (L.RUN_MCAP, L.RUN_RRD):
        for cand in (d / fname, d / f".{fname}{PARTIAL}"):
            if cand.is_file():
                out.append(cand)
                break
    if not out:
        raise FoonError(f"no {L.RUN_MCAP} or {L.RUN_RRD} in this directory", str(d))
    return out


def read_recording(path: str | Path, **kw: Any) -> Recording:
    """A .mcap or .rrd file (by name), or a run directory (its MCAP, else its .rrd)."""
    p = Path(path)
    if p.is_dir():
        p = run_recordings(p)[0]
    fmt = recording_format(p)
    if fmt == "mcap":
        return read_mcap(p, **kw)
    if fmt == "rrd":
        return read_rrd(p)
    raise FoonError("not a recording (expected .mcap or .rrd)", str(p))
