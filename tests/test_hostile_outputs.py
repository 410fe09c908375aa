"""Outputs only replace what we could have written; a run directory keeps its mode, owner and the
user's view of an interruption (issue 25 item 1, issue 21 item 6).

Every ``--out`` (and ``--to-rrd``, ``--baseline``) onto a character device or a FIFO is exit 2 with
one line, before any work, and the special file is still there afterwards. The character device is a
scratch one made with ``mknod`` (a copy of /dev/null's numbers: writing to it would be harmless, but
replacing it is what is tested), so these tests need root and skip otherwise.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from executor.record import layout as L
from executor.record.rundir import RunDirectory
from executor.record.session import RecordingSession
from foon_cli.cli import main

REPO = Path(__file__).resolve().parents[1]
GOLDEN = REPO / "recordings" / "golden"


def special(path: Path, kind: str) -> Path:
    if kind == "fifo":
        os.mkfifo(path)
    else:
        try:
            os.mknod(path, 0o600 | stat.S_IFCHR, os.makedev(1, 3))
        except PermissionError:
            pytest.skip("mknod needs root")
    return path


def is_kind(path: Path, kind: str) -> bool:
    mode = os.lstat(path).st_mode
    return stat.S_ISFIFO(mode) if kind == "fifo" else stat.S_ISCHR(mode)


def commands(t: str) -> dict[str, list[str]]:
    return {
        "retrieve": ["retrieve", "--goal", "smoothie", "--format", "json", "--out", t],
        "retrieve-pddl": ["retrieve", "--goal", "smoothie", "--format", "pddl", "--out", t],
        "run": ["run", "--goal", "salad", "--out", t],
        "demo": ["demo", "--out", t],
        "sweep": ["sweep", "--methods", "h1", "--seeds", "0", "--out", t],
        "sweep-report": ["sweep", "report", str(REPO / "no-such-sweep"), "--out", t],
        "replay-to-rrd": ["replay", str(GOLDEN), "--to-rrd", t],
        "regress-baseline": ["regress", "--baseline", t, "--methods", "h1", "--update"],
    }


@pytest.mark.parametrize("kind", ["chr", "fifo"])
@pytest.mark.parametrize("command", list(commands("")))
def test_out_onto_a_special_file_is_refused_and_it_stays(
    tmp_path: Path, kind: str, command: str, capsys: pytest.CaptureFixture[str], monkeypatch
) -> None:
    import executor.run_api

    def no_simulation(*a, **k):
        raise AssertionError("simulated before the output was checked")

    monkeypatch.setattr(executor.run_api, "execute_with", no_simulation)
    target = special(tmp_path / f"out.{kind}", kind)
    rc = main(commands(str(target))[command])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert len(err.strip().splitlines()) == 1 and err.strip().startswith("foon: error: "), err
    assert is_kind(target, kind), "the special file was replaced"
    assert sorted(p.name for p in tmp_path.iterdir()) == [target.name]  # nothing else written


# -- the run directory --
def publish_one(d: Path) -> None:
    rd = RunDirectory(d)
    rd.write_text(L.RUN_SUMMARY, "{}\n")
    rd.publish()


def test_a_private_directory_stays_private_and_keeps_its_owner(tmp_path: Path) -> None:
    d = tmp_path / "run"
    d.mkdir()
    (d / "README").write_text("mine")
    os.chmod(d, 0o700)
    if os.geteuid() == 0:
        os.chown(d, 4321, 4321)
    publish_one(d)
    st = os.stat(d)
    assert stat.S_IMODE(st.st_mode) == 0o700
    if os.geteuid() == 0:
        assert (st.st_uid, st.st_gid) == (4321, 4321)
    assert (d / "README").read_text() == "mine" and (d / L.RUN_SUMMARY).is_file()


def test_a_successful_run_removes_a_stale_partial(tmp_path: Path) -> None:
    d = tmp_path / "run"
    partial = tmp_path / "run.partial"
    partial.mkdir()
    (partial / f".{L.RUN_MCAP}.partial").write_bytes(b"half")
    publish_one(d)
    assert not partial.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_an_interruption_names_the_partial_directory(tmp_path: Path) -> None:
    s = RecordingSession(tmp_path / "run", run_id="x", rrd=False)
    err = s.abandon(KeyboardInterrupt())
    assert isinstance(err, KeyboardInterrupt)
    assert f"{tmp_path / 'run.partial'}/" in str(err) and f".{L.RUN_MCAP}.partial" in str(err)
    assert (tmp_path / "run.partial").is_dir()
