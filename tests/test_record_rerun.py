"""Rerun sink: ``rerun rrd verify``, read-back with RrdReader, one FU row per FU, determinism."""

from __future__ import annotations

import dataclasses
import itertools
import subprocess
import sys
from pathlib import Path

import pyarrow as pa
import pytest
from record_events import finished_motions, make_events
from rerun.chunk import RrdReader

from executor.record import layout as L
from executor.record.rerun_sink import RerunSink, recording_id_for
from executor.record.tree_view import tree_graph

RERUN = Path(sys.executable).parent / "rerun"


def write(path: Path, events, run_id: str = "r", **kw) -> Path:
    sink = RerunSink(path, recording_id=recording_id_for(run_id), **kw)
    for e in events:
        sink.handle(e)
    sink.close()
    return path


def rows(path: Path, entity: str) -> list[dict]:
    """Every row logged at exactly ``entity`` (columns as Python values, durations as int ns)."""
    out: list[dict] = []
    for c in RrdReader(path).stream().filter(content=f"/{entity}").to_chunks():
        b = c.to_record_batch()
        cols = {}
        for name, col in zip(b.schema.names, b.columns, strict=True):
            if pa.types.is_duration(col.type):
                col = col.cast(pa.int64())
            cols[name] = col.to_pylist()
        out.extend(dict(zip(cols, vals, strict=True)) for vals in zip(*cols.values(), strict=True))
    return sorted(out, key=lambda r: r.get("sim_time") or 0)


def rerun_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(RERUN), *args], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> tuple[Path, list]:
    events = make_events(seed=4, camera=True, fail_index=2)
    return write(tmp_path_factory.mktemp("rrd") / "run.rrd", events, camera=True), events


def test_rrd_verifies(recorded) -> None:
    path, _ = recorded
    r = rerun_cli("rrd", "verify", str(path))
    assert r.returncode == 0, r.stderr


def test_one_fu_row_per_executed_fu_in_order(recorded) -> None:
    path, events = recorded
    fu = rows(path, L.ENTITY_FU)
    got = [
        (r["foon.FUFinished:index"][0], r["foon.FUFinished:motion"][0], r["foon.FUFinished:outcome"][0])
        for r in fu
    ]
    assert got == finished_motions(events)
    fins = [e for e in events if e.kind == "fu_finished"]
    assert [r["sim_time"] for r in fu] == [e.sim_ns for e in fins]
    assert all(r["TextLog:text"][0].startswith(f"FU {r['foon.FUFinished:index'][0]} ") for r in fu)
    assert "foon.FUFinished:wall_s" not in fu[0]


def test_timelines_and_no_log_time(recorded) -> None:
    path, _ = recorded
    fu = rows(path, L.ENTITY_FU)
    assert "sim_time" in fu[0] and "step" not in fu[0] and "log_time" not in fu[0]
    assert [r["foon.FUFinished:index"][0] for r in fu] == sorted(r["foon.FUFinished:index"][0] for r in fu)


def test_pose_columns_scene_shapes_graph_and_camera(recorded) -> None:
    path, events = recorded
    batches = [e for e in events if e.kind == "pose_batch"]
    n_samples = sum(len(b.sim_ns) for b in batches)
    body = rows(path, "scene/obj02_knife")
    poses = [r for r in body if r.get("Transform3D:translation")]
    assert len(poses) == n_samples
    assert poses[0]["Transform3D:translation"][0] == pytest.approx(
        batches[0].positions[0, 4].tolist(), abs=1e-6
    )
    static = [r for r in body if r.get("Boxes3D:half_sizes")]
    assert static and static[0]["Boxes3D:half_sizes"][0] == pytest.approx([0.1, 0.01, 0.005])
    graph = rows(path, L.ENTITY_TREE_GRAPH)
    trees = [e for e in events if e.kind == "task_tree"]
    assert len(graph) == len(trees)
    g = tree_graph(trees[0].tree)
    assert graph[0]["GraphNodes:node_ids"] == g.ids and len(graph[0]["GraphEdges:edges"]) == len(g.edges)
    assert len(graph[0]["GraphNodes:positions"]) == len(g.ids)
    doc = rows(path, L.ENTITY_TREE_DOC)
    assert "**pour and blend**" in doc[0]["TextDocument:text"][0]
    cam = rows(path, L.ENTITY_CAMERA)
    assert len(cam) == sum(1 for e in events if e.kind == "camera_frame")


def test_state_lines_lanes_timing_and_run_summary(recorded) -> None:
    path, events = recorded
    trans = [e for e in events if e.kind == "state_transition"]
    assert len(rows(path, L.ENTITY_STATE)) == len(trans)
    lane = rows(path, f"{L.ENTITY_STATE}/banana")
    assert next((r["sim_time"], r["StateChange:state"][0]) for r in lane) == (0, "whole")  # from t = 0
    assert [r["StateChange:state"][0] for r in lane] == ["whole", "cut"]
    bars = rows(path, L.ENTITY_TIMING_BARS)
    fins = [e for e in events if e.kind == "fu_finished"]
    assert len(bars) == len(fins)  # re-logged at each FU finish with every finished FU so far
    last = bars[-1]
    assert last["BarChart:values"][0]["buffer"] == pytest.approx([e.sim_duration_ns / 1e9 for e in fins])
    run = rows(path, L.ENTITY_RUN)
    assert (
        run[-1]["foon.RunFinished:status"] == ["succeeded"]
        and "# Run succeeded" in run[-1]["TextDocument:text"][0]
    )
    current = [
        r["StateChange:state"][0] for r in rows(path, L.ENTITY_FU_CURRENT) if r.get("StateChange:state")
    ]
    starts = [e for e in events if e.kind == "fu_started"]
    assert current == [x for e in starts for x in (f"{e.index}: {e.motion}", "")]  # "" resets the lane


def blueprint_views(path: Path) -> dict[str, tuple[str, str]]:
    """The stored blueprint's views: display name -> (view class, space origin)."""
    reader = RrdReader(path)
    (bp,) = reader.blueprints()
    views = {}
    for chunk in reader.stream(store=bp).to_chunks():
        rb = chunk.to_record_batch()
        if "ViewBlueprint:display_name" in rb.schema.names:
            (name,) = rb.column("ViewBlueprint:display_name").to_pylist()[0]
            (cls,) = rb.column("ViewBlueprint:class_identifier").to_pylist()[0]
            (origin,) = rb.column("ViewBlueprint:space_origin").to_pylist()[0]
            views[name] = (cls, origin)
    return views


def test_blueprint_is_stored_with_every_view(recorded) -> None:
    path, _ = recorded
    views = blueprint_views(path)
    assert views["Scene"] == ("3D", "/scene")
    assert views["Task tree"] == ("Graph", "/task_tree/graph")
    assert views["Plan"][0] == "TextDocument" and views["Log"][0] == "TextLog"
    assert views["States"][0] == "StateTimeline"
    assert sum(cls == "BarChart" for cls, _ in views.values()) == 1  # sim seconds per FU


def test_same_seed_compares_equal_unordered(tmp_path: Path) -> None:
    a = write(tmp_path / "a.rrd", make_events(seed=8, fail_index=1), run_id="a")
    b = write(tmp_path / "b.rrd", make_events(seed=8, fail_index=1, wall=42.0), run_id="b")
    r = rerun_cli("rrd", "compare", "--unordered", str(a), str(b))
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    c = write(tmp_path / "c.rrd", make_events(seed=9, fail_index=1), run_id="c")
    assert rerun_cli("rrd", "compare", "--unordered", str(a), str(c)).returncode != 0


def test_resting_bodies_send_only_the_samples_where_they_moved(tmp_path: Path) -> None:
    events = make_events(seed=1)
    for k, e in enumerate(events):
        if e.kind == "pose_batch":
            pos = e.positions.copy()
            pos[:, 0] = pos[0, 0]  # the table rests through the batch
            events[k] = dataclasses.replace(e, positions=pos)
    batches = [e for e in events if e.kind == "pose_batch"]
    path = write(tmp_path / "rest.rrd", events)
    table = [r for r in rows(path, "scene/table") if r.get("Transform3D:translation")]
    moved = 1 + sum(
        int((b.positions[0, 0] != a.positions[-1, 0]).any()) for a, b in itertools.pairwise(batches)
    )
    assert len(table) == moved < len(batches) + 1
    knife = [r for r in rows(path, "scene/obj02_knife") if r.get("Transform3D:translation")]
    assert len(knife) == sum(len(b.sim_ns) for b in batches)
