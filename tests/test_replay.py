"""Replay: a recorded run reads back as the executor's own events; timeline, --to-rrd, --resim."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from executor.events import CameraFrame, Event, ListSink, LogMessage, PoseBatch, deterministic_dict
from executor.offline.replay import timeline, to_rrd
from executor.offline.resim import resim
from executor.read import events_from_recording, read_mcap, read_rrd
from executor.record import layout as L
from foon_cli.cli import main

GOLDEN = Path(__file__).resolve().parents[1] / "recordings" / "golden"
# the golden run's settings (see executor/replay.py): a retry, a replan, state transitions
GOAL, METHOD, SEED = "salad", "h1", 6


def fresh_run(out: Path, seed: int = SEED) -> tuple[Path, list[Event]]:
    """Execute the bundled example in-process into a ListSink and the MCAP sink."""
    import foon
    from executor.record.mcap_sink import McapSink
    from executor.run_loop import RunConfig, execute

    problem = foon.load_problem(goal=GOAL)
    tree = foon.retrieve(problem, METHOD, "strict")
    mem = ListSink()
    path = out / L.RUN_MCAP
    sink = McapSink(path)
    execute(
        tree,
        foon=problem.foon,
        kitchen=problem.kitchen,
        motions=problem.motions,
        utensils=problem.utensils,
        config=RunConfig(seed=seed, max_retries=1, max_replans=1),
        sinks=[mem, sink],
        inputs=problem.inputs,
        run_id=f"test-{seed}",
    )
    sink.close()
    return path, mem.events


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[Event]]:
    return fresh_run(tmp_path_factory.mktemp("run"))


def plain(evs: list[Event]) -> list[dict]:
    return [deterministic_dict(e) for e in evs if not isinstance(e, (PoseBatch, CameraFrame, LogMessage))]


def test_replay_matches_the_executors_events(run: tuple[Path, list[Event]]) -> None:
    path, evs = run
    rec = read_mcap(path)
    assert list(rec.events) == plain(evs)
    track = rec.poses()
    batches = [e for e in evs if isinstance(e, PoseBatch)]
    assert track is not None and batches
    assert np.array_equal(track.positions, np.concatenate([b.positions for b in batches]))
    assert np.array_equal(track.quats_xyzw, np.concatenate([b.quats_xyzw for b in batches]))
    assert np.array_equal(track.sim_ns, np.concatenate([b.sim_ns for b in batches]))
    back = list(events_from_recording(rec))
    assert plain(back) == plain(evs)
    steps = np.concatenate([b.steps for b in back if isinstance(b, PoseBatch)])
    assert np.array_equal(steps, np.concatenate([b.steps for b in batches]))
    logs = [(e.level, e.message, e.sim_ns, e.step) for e in evs if isinstance(e, LogMessage)]
    assert [(e.level, e.message, e.sim_ns, e.step) for e in back if isinstance(e, LogMessage)] == logs


def test_timeline_of_the_golden_run() -> None:
    tl = timeline(read_mcap(GOLDEN / L.RUN_MCAP))
    summary = json.loads((GOLDEN / L.RUN_SUMMARY).read_text())
    assert [(r.index, r.motion, r.outcome, len(r.attempts)) for r in tl.rows] == [
        (f["index"], f["motion"], f["outcome"], f["attempts"]) for f in summary["fus"]
    ]
    assert any(len(r.attempts) > 1 for r in tl.rows), "the golden run has a retried FU"
    assert tl.replans, "the golden run replans"
    assert sum(len(r.transitions) for r in tl.rows) >= 2
    # the .rrd gives the same timeline, minus what it does not keep
    tr = timeline(read_rrd(GOLDEN / L.RUN_RRD))
    assert [(r.index, r.motion, r.outcome, r.why, len(r.attempts), r.transitions) for r in tr.rows] == [
        (r.index, r.motion, r.outcome, r.why, len(r.attempts), r.transitions) for r in tl.rows
    ]


def test_to_rrd_goes_through_the_rerun_sink(tmp_path: Path) -> None:
    out = to_rrd(read_mcap(GOLDEN / L.RUN_MCAP), tmp_path / "copy.rrd")
    assert read_rrd(out).events == read_rrd(GOLDEN / L.RUN_RRD).events
    assert not list(tmp_path.glob(".*partial"))


def test_resim_of_a_fresh_run_is_bit_identical(run: tuple[Path, list[Event]]) -> None:
    res = resim(read_mcap(run[0], keep_raw=True))
    assert res.identical, res.first_divergence
    assert res.poses > 0 and res.messages == read_mcap(run[0]).messages


def test_resim_names_the_divergence_when_the_model_changes(
    run: tuple[Path, list[Event]], monkeypatch: pytest.MonkeyPatch
) -> None:
    import executor.scene.bodies

    monkeypatch.setattr(executor.scene.bodies, "PIECE_DENSITY", executor.scene.bodies.PIECE_DENSITY * 1.5)
    res = resim(read_mcap(run[0], keep_raw=True))
    assert not res.identical
    assert res.first_divergence and res.first_divergence.startswith("message ")
    assert L.TOPIC_SCENE in res.first_divergence or L.TOPIC_TF in res.first_divergence


@pytest.mark.slow
def test_cli_json_follow_and_truncated(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["replay", str(GOLDEN), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["format"] == "mcap" and data["truncated"] is False and data["fus"]
    assert main(["replay", str(GOLDEN / L.RUN_RRD), "--follow", "--speed", "1e6"]) == 0
    out = capsys.readouterr().out
    assert out.count("FU ") >= len(data["fus"])
    raw = (GOLDEN / L.RUN_MCAP).read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(raw[: len(raw) // 2])
    assert main(["replay", str(cut), "--json"]) == 1
    part = json.loads(capsys.readouterr().out)
    assert part["truncated"] is True and "recovered" in part["status"]
    assert len(part["fus"]) <= len(data["fus"])
    assert main(["replay", str(tmp_path / "none.mcap")]) == 2
    assert main(["replay", str(GOLDEN / L.RUN_RRD), "--resim"]) == 2


def test_resim_resolves_moved_bundled_inputs_inside_the_package(
    run: tuple[Path, list[Event]], tmp_path: Path
) -> None:
    from test_audit import body, rewrite, with_body

    def move(ms: list) -> list:
        out = []
        for m in ms:
            if m.topic == L.TOPIC_RUN:
                d = body(m)
                for i in d["inputs"]:
                    i["path"] = "/elsewhere/foon/examples/" + Path(i["path"]).name
                m = with_body(m, d)
            out.append(m)
        return out

    moved = rewrite(tmp_path / "moved.mcap", move, src=run[0])
    res = resim(read_mcap(moved, keep_raw=True))
    assert res.identical, res.first_divergence
    assert res.notes and all("resolved to" in n for n in res.notes)


def test_resim_refuses_an_input_whose_digest_changed(run: tuple[Path, list[Event]], tmp_path: Path) -> None:
    from test_audit import body, rewrite, with_body

    from foon.errors import FoonError

    def tamper(ms: list) -> list:
        out = []
        for m in ms:
            if m.topic == L.TOPIC_RUN:
                d = body(m)
                d["inputs"][0]["sha256"] = "0" * 64
                m = with_body(m, d)
            out.append(m)
        return out

    with pytest.raises(FoonError, match="with that SHA-256 not found"):
        resim(read_mcap(rewrite(tmp_path / "t.mcap", tamper, src=run[0]), keep_raw=True))
