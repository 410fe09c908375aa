"""``foon diff`` on recordings: none for two runs with the same seed, each kind of change in edited
copies, and mixed sides (MCAP vs .rrd vs task tree)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from test_audit import body, rewrite, with_body
from test_replay import fresh_run

from executor.offline.diff import Tolerance, diff
from executor.read import RawMessage
from executor.record import layout as L
from foon_cli.cli import main

GOLDEN = Path(__file__).resolve().parents[1] / "recordings" / "golden"


def kinds(res: object) -> list[str]:
    return [c.kind for c in res.changes]  # type: ignore[attr-defined]


def edit_fu(index: int, **changes: object):  # type: ignore[no-untyped-def]
    """An edit of every FU-topic message (fu events and timing) of FU ``index``."""

    def go(ms: list[RawMessage]) -> list[RawMessage]:
        out = []
        for m in ms:
            if m.topic in (L.TOPIC_FU, L.TOPIC_TIMING):
                d = body(m)
                if d.get("index") == index:
                    d.update({k: v for k, v in changes.items() if k in d or k == "motion"})
                    m = with_body(m, d)
            out.append(m)
        return out

    return go


@pytest.mark.slow
def test_two_runs_with_the_same_seed_are_the_same(tmp_path: Path) -> None:
    a = tmp_path / "a"
    b = tmp_path / "b"
    a.mkdir()
    b.mkdir()
    pa, _ = fresh_run(a)
    pb, _ = fresh_run(b)
    assert diff(pa, pb).same
    assert pa.read_bytes() == pb.read_bytes()


@pytest.mark.slow
def test_golden_mcap_rrd_and_its_tree_json_agree() -> None:
    assert diff(GOLDEN / L.RUN_MCAP, GOLDEN / L.RUN_RRD).same
    assert diff(GOLDEN, GOLDEN / L.RUN_MCAP).same
    # the first plan against what ran: the FUs run as planned align as equal
    res = diff(GOLDEN / L.RUN_TREE_JSON, GOLDEN / L.RUN_MCAP)
    assert res.rows[0].tag == "equal"
    assert set(kinds(res)) <= {"removed", "added", "reordered", "changed", "summary"}


def test_outcome_and_attempts_changes(tmp_path: Path) -> None:
    edited = rewrite(tmp_path / "e.mcap", edit_fu(0, outcome="failed", attempts=2))
    res = diff(GOLDEN / L.RUN_MCAP, edited)
    assert "outcome" in kinds(res) and "attempts" in kinds(res)
    assert all(c.a_index == 0 for c in res.changes if c.kind in ("outcome", "attempts"))


def test_timing_change_respects_the_tolerance(tmp_path: Path) -> None:
    from executor.read import read_mcap

    fin = next(e for e in read_mcap(GOLDEN / L.RUN_MCAP).events if e["type"] == "fu_finished")
    dur = fin["sim_duration_ns"]
    edited = rewrite(tmp_path / "t.mcap", edit_fu(0, sim_duration_ns=dur + 100_000_000))
    assert kinds(diff(GOLDEN / L.RUN_MCAP, edited)) == ["timing"]
    assert diff(GOLDEN / L.RUN_MCAP, edited, Tolerance.parse("0.2")).same
    assert not diff(GOLDEN / L.RUN_MCAP, edited, Tolerance.parse("0.05")).same


def test_motion_change_and_removed_fu(tmp_path: Path) -> None:
    edited = rewrite(tmp_path / "m.mcap", edit_fu(1, motion="toss"))
    res = diff(GOLDEN / L.RUN_MCAP, edited)
    assert kinds(res) == ["changed"] and res.changes[0].fields == ("motion",)

    def drop_last(ms: list[RawMessage]) -> list[RawMessage]:
        last = max(body(m)["index"] for m in ms if m.topic == L.TOPIC_FU)
        return [m for m in ms if not (m.topic in (L.TOPIC_FU, L.TOPIC_STATE) and body(m)["index"] == last)]

    res = diff(GOLDEN / L.RUN_MCAP, rewrite(tmp_path / "r.mcap", drop_last))
    assert kinds(res) == ["removed"]


def test_summary_change(tmp_path: Path) -> None:
    def flip(ms: list[RawMessage]) -> list[RawMessage]:
        out = []
        for m in ms:
            if m.topic == L.TOPIC_SUMMARY:
                d = body(m)
                d["status"] = "aborted"
                m = with_body(m, d)
            out.append(m)
        return out

    res = diff(GOLDEN / L.RUN_MCAP, rewrite(tmp_path / "s.mcap", flip))
    assert [(c.kind, c.fields) for c in res.changes] == [("summary", ("status",))]


@pytest.mark.slow
def test_cli_on_recordings(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["diff", str(GOLDEN / L.RUN_MCAP), str(GOLDEN / L.RUN_RRD)]) == 0
    capsys.readouterr()
    edited = rewrite(tmp_path / "e.mcap", edit_fu(0, outcome="failed"))
    assert main(["diff", str(GOLDEN / L.RUN_RRD), str(edited), "--json"]) == 1
    rep = json.loads(capsys.readouterr().out)
    assert rep["counts"].get("outcome") == 1
