"""File-level checks of a ``.rrd``: it ends exactly with its stream footer, and ``rerun rrd verify``
(the SDK's own structural check, run as a child process) finds nothing. The MCAP file's checks are
beside it, in :mod:`executor.read.mcap_checks`."""

from __future__ import annotations

import re
import struct
import subprocess
from pathlib import Path

RRD_STREAM_FOOTER = 32  # after the manifest frame: offsets, a CRC, b"RRF2FOOT" and a version
RRD_FOOTER_MAGIC = b"RRF2FOOT"


def rrd_tail_problems(path: Path, manifest_at: int, size: int) -> list[str]:
    """The file must end exactly with the manifest frame and the stream footer (nothing appended)."""
    with path.open("rb") as f:
        f.seek(manifest_at)
        head = f.read(16)
        if len(head) != 16:
            return ["footer frame cut short"]
        (length,) = struct.unpack_from("<Q", head, 8)
        end = manifest_at + 16 + length
        f.seek(max(size - 12, 0))
        magic = f.read(8)
    if size - end != RRD_STREAM_FOOTER or magic != RRD_FOOTER_MAGIC:
        return [f"{size - end - RRD_STREAM_FOOTER} bytes after the stream footer (or no stream footer)"]
    return []


def rrd_verify_problems(path: Path) -> list[str]:
    """``rerun rrd verify`` (the SDK's own structural check), when its CLI is installed."""
    from executor.read.rrd_safe import TIMEOUT_S, child_env, rrd_verify_command

    cmd = rrd_verify_command(path)
    if cmd is None:
        return []
    try:
        with child_env(RUST_LOG="warn", NO_COLOR="1") as env:  # analytics off, nothing in $HOME
            res = subprocess.run(
                cmd,
                capture_output=True,
                text=True,
                check=False,
                timeout=TIMEOUT_S,
                stdin=subprocess.DEVNULL,
                env=env,
            )
    except subprocess.TimeoutExpired:
        return [f"rerun rrd verify took over {TIMEOUT_S:.0f} s"]
    errors = [ln for ln in res.stderr.splitlines() if "ERROR" in ln or ln.startswith("Error")]
    if res.returncode != 0 or errors:
        last = (errors or (res.stderr.strip() or res.stdout.strip()).splitlines())[-1:] or ["failed"]
        return [f"rerun rrd verify: {_plain(last[0])[:300]}"]
    return []


def _plain(text: str) -> str:
    """Terminal colour codes out of a line of the rerun CLI's log."""
    return re.sub(r"\x1b\[[0-9;]*m", "", text)
