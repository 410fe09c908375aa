"""Open any recording by its name: a ``.mcap``, a ``.rrd``, or a run directory."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from executor.read.mcap import open_regular, read_mcap
from executor.read.recording import Recording
from executor.read.rrd_safe import read_rrd_isolated
from executor.record import layout as L
from foon.errors import FoonError

MAGIC = b"\x89MCAP0\r\n"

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


def read_limited(path: str | Path, limit: int) -> bytes:
    """A regular file's bytes, refused (one-line :class:`FoonError`) past ``limit`` bytes."""
    with open_regular(Path(path)) as f:
        data = f.read(limit + 1)
    if len(data) > limit:
        raise FoonError(f"file is over the {limit >> 20} MiB limit", str(path))
    return data


def is_foon(rec: Recording) -> bool:
    """The recording was written by foon: it has the run channel (or, for a file cut short, at
    least registered a ``foon.*`` schema), or for a .rrd, foon's run entity."""
    if rec.format == "rrd":
        return bool(rec.events)
    return L.TOPIC_RUN in rec.topics or any(n.startswith("foon.") for n in rec.schemas)


def damage(rec: Recording) -> str | None:
    """Why an MCAP read with CRC checks is damaged (not merely cut short), None when it is not."""
    if rec.integrity:
        return rec.integrity[0]
    if rec.error is None:
        return None
    with open(rec.path, "rb") as f:
        size = f.seek(0, 2)
        f.seek(max(size - len(MAGIC), 0))
        tail = size >= 2 * len(MAGIC) and f.read() == MAGIC
    if tail or "end of file" not in rec.error:
        return rec.error
    return None


def read_recording(path: str | Path, **kw: Any) -> Recording:
    """A .mcap or .rrd file (by name), or a run directory (its MCAP, else its .rrd).

    Every field is checked before use and the CRCs are verified: a damaged file (a flipped byte,
    not just a file cut short), a message breaking its schema, or a file that is not a foon
    recording is a one-line :class:`FoonError` naming the file. A .rrd is read in a child process
    (:mod:`executor.read.rrd_safe`)."""
    p = Path(path)
    if p.is_dir():
        p = run_recordings(p)[0]
    fmt = recording_format(p)
    if fmt == "mcap":
        rec = read_mcap(p, validate_crcs=True, **kw)
        why = damage(rec)
        if why is not None:
            raise FoonError(f"damaged recording: {why}", str(p))
    elif fmt == "rrd":
        rec = read_rrd_isolated(p)
    else:
        raise FoonError("not a recording (expected .mcap or .rrd)", str(p))
    if not is_foon(rec):
        raise FoonError("not a foon recording (no run recorded in it)", str(p))
    return rec
