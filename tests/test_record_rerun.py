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
from executor.record import tree_view as TV
from executor.record.rerun_sink import RerunSink, readable_part, recording_id_for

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
    shape = rows(path, "scene/obj02_knife/shape")
    assert len(poses) == n_samples
    assert poses[0]["Transform3D:translation"][0] == pytest.approx(
        batches[0].positions[0, 4].tolist(), abs=1e-6
    )
    drawn = [r for r in shape if r.get("Boxes3D:half_sizes")]
    assert drawn and drawn[0]["Boxes3D:half_sizes"][0] == pytest.approx([0.1, 0.01, 0.005])
    assert drawn[0]["sim_time"] == 0  # drawn from its first pose (it is on the table at t = 0)
    graph = rows(path, L.ENTITY_TREE_GRAPH)
    trees = [e for e in events if e.kind == "task_tree"]
    plan = TV.fu_plan(trees[0].tree)
    first = graph[0]
    assert first["GraphNodes:node_ids"] == [f"fu{k}" for k in TV.fu_window(len(plan.labels), 0)]
    assert len(first["GraphNodes:positions"]) == len(first["GraphNodes:node_ids"])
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
    ok = [e for e in fins if e.outcome == "succeeded"]
    bad = [e for e in fins if e.outcome != "succeeded"]
    assert bad and ok  # the fixture has a failed FU
    last = bars[-1]
    assert last["BarChart:values"][0]["buffer"] == pytest.approx([e.sim_duration_ns / 1e9 for e in ok])
    failed = rows(path, L.ENTITY_TIMING_FAILED)[-1]  # the failed FUs: a red chart of their own
    assert failed["BarChart:values"][0]["buffer"] == pytest.approx([e.sim_duration_ns / 1e9 for e in bad])
    assert failed["BarChart:color"] == [_rgba_u32(TV.STATUS_COLOR["failed"])]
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


def _rgba_u32(c: tuple[int, int, int, int]) -> int:
    return (c[0] << 24) | (c[1] << 16) | (c[2] << 8) | c[3]


def test_failed_fu_is_marked_in_the_graph_and_the_plan_on_sim_time(recorded) -> None:
    path, events = recorded
    fail = next(e for e in events if e.kind == "fu_finished" and e.outcome != "succeeded")
    started = next(e for e in events if e.kind == "fu_started" and e.index == fail.index)
    graph = rows(path, L.ENTITY_TREE_GRAPH)
    assert graph[0]["sim_time"] == 0
    red = _rgba_u32(TV.STATUS_COLOR["failed"])
    at_fail = [r for r in graph if r["sim_time"] == fail.sim_ns]
    node = at_fail[0]["GraphNodes:node_ids"].index(f"fu{started.plan_index}")
    assert at_fail[0]["GraphNodes:colors"][node] == red
    last = at_fail[-1]  # after the replan: the new plan, with the failed FU on top, red
    reds = [
        lab for lab, c in zip(last["GraphNodes:labels"], last["GraphNodes:colors"], strict=True) if c == red
    ]
    assert reds == [f"FAILED {fail.index}: {fail.motion}"]
    before = [r for r in graph if r["sim_time"] < started.sim_ns][-1]  # not yet run: not red
    assert _rgba_u32(TV.STATUS_COLOR["failed"]) not in before["GraphNodes:colors"]
    docs = [r["TextDocument:text"][0] for r in rows(path, L.ENTITY_TREE_DOC) if r["sim_time"] == fail.sim_ns]
    assert f"✗ **{started.plan_index}. {fail.motion} — FAILED**" in docs[0]
    assert f"✗ **FAILED {fail.index}: {fail.motion}** — replanned" in docs[-1]


def test_lanes_start_at_t0_with_every_kitchen_object_and_what_the_plan_makes(recorded) -> None:
    path, events = recorded
    scene = next(e for e in events if e.kind == "scene_built")
    tree = next(e for e in events if e.kind == "task_tree")
    made = {o["label"] for u in tree.tree["units"] for o in u["outputs"]}
    labels = ({o["label"] for o in scene.initial_state} & set(TV.plan_labels(tree.tree))) | made
    assert labels
    for label in labels:
        lane = rows(path, f"{L.ENTITY_STATE}/{readable_part(label)}")
        assert lane and lane[0]["sim_time"] == 0, label


def test_zero_second_fus_are_named_in_the_lane_of_the_next(tmp_path: Path) -> None:
    events = make_events(seed=4)
    starts = [k for k, e in enumerate(events) if e.kind == "fu_started"]
    a, b = starts[0], starts[1]
    t = events[a].sim_ns
    for k in range(a, b):  # the first FU takes no simulated time
        e = events[k]
        if e.kind == "fu_finished":
            events[k] = dataclasses.replace(e, sim_ns=t, sim_duration_ns=0)
    events[b] = dataclasses.replace(events[b], sim_ns=t)
    path = write(tmp_path / "zero.rrd", events)
    lane = [r for r in rows(path, L.ENTITY_FU_CURRENT) if r.get("StateChange:state")]
    at_t = [r["StateChange:state"][0] for r in lane if r["sim_time"] == t]
    first = events[a]
    assert any(f"0 s: {first.index} {first.motion}" in s for s in at_t), at_t


def viewer_blueprint(path: Path) -> list:
    """The chunks of the blueprint the viewer uses: the file holds two blueprint stores, the one
    given at save and the one sent last, which aims the Scene view (``EyeControls3D``).
    ``RrdReader.blueprints()`` lists them in no fixed order (by random store id)."""
    reader = RrdReader(path)
    stores = [list(reader.stream(store=bp).to_chunks()) for bp in reader.blueprints()]

    def aims(chunks: list) -> bool:
        return any(n.startswith("EyeControls3D:") for c in chunks for n in c.to_record_batch().schema.names)

    aiming = [c for c in stores if aims(c)]
    assert len(aiming) == 1, f"{len(aiming)} of {len(stores)} blueprints aim the Scene view"
    return aiming[0]


def blueprint_views(path: Path) -> dict[str, tuple[str, str]]:
    """The stored blueprint's views: display name -> (view class, space origin)."""
    views = {}
    for chunk in viewer_blueprint(path):
        rb = chunk.to_record_batch()
        if "ViewBlueprint:display_name" in rb.schema.names:
            (name,) = rb.column("ViewBlueprint:display_name").to_pylist()[0]
            (cls,) = rb.column("ViewBlueprint:class_identifier").to_pylist()[0]
            (origin,) = rb.column("ViewBlueprint:space_origin").to_pylist()[0]
            views[name] = (cls, origin)
    return views


def time_panel_and_eye(path: Path) -> tuple[dict, dict]:
    panel, eye = {}, {}
    for chunk in viewer_blueprint(path):
        rb = chunk.to_record_batch()
        for name in rb.schema.names:
            if name.startswith("TimePanelBlueprint:"):
                panel[name.split(":")[1]] = rb.column(name).to_pylist()[0][0]
            if name.startswith("EyeControls3D:"):
                eye[name.split(":")[1]] = rb.column(name).to_pylist()[0][0]
    return panel, eye


def test_the_viewer_starts_at_t0_on_sim_time_looking_at_the_table(recorded) -> None:
    path, events = recorded
    panel, eye = time_panel_and_eye(path)
    # loop mode "all" (3): the viewer starts at the first time instead of following the end
    assert panel["timeline"] == "sim_time" and panel["loop_mode"] == 3
    batch = next(e for e in events if e.kind == "pose_batch")
    table = batch.positions[0, 0]
    assert eye["look_target"][:2] == pytest.approx(table[:2].tolist(), abs=1e-6)
    assert eye["position"][2] > eye["look_target"][2] + 0.5  # above the table, looking down at it


@pytest.mark.parametrize("half", [(0.9, 0.9), (1.3, 1.1), (1.3, 1.3), (2.0, 0.6), (0.3, 0.2)])
def test_the_scene_view_holds_the_whole_table_and_is_filled_by_it(half: tuple[float, float]) -> None:
    """The golden table (0.9 m half sizes), the course's (1.3 x 1.1, 1.3 x 1.3) and others: seen
    through Rerun's 55-degree eye in the default layout's portrait Scene view, every corner of the
    table is inside the view, and the widest ones are near its edge (the table is not small)."""
    from executor.record.rerun_sink import SCENE_ASPECT, eye_ndc, table_eye

    centre = (0.8, 0.6, -0.02)
    eye = table_eye(centre, half)
    corners = [
        (centre[0] + sx * half[0], centre[1] + sy * half[1], centre[2]) for sx in (-1, 1) for sy in (-1, 1)
    ]
    for aspect in (SCENE_ASPECT, 0.65):  # 0.65: the browser test's page
        ndc = eye_ndc(eye, corners, aspect)
        assert all(abs(x) < 0.96 and abs(y) < 0.96 for x, y in ndc), (aspect, ndc)
    assert max(abs(x) for x, _ in eye_ndc(eye, corners)) > 0.9
    assert eye[1][:2] == centre[:2] and eye[0][2] > eye[1][2]  # looking down at the middle of the table


def test_blueprint_is_stored_with_every_view(recorded) -> None:
    path, _ = recorded
    views = blueprint_views(path)
    assert views["Scene"] == ("3D", "/scene")
    assert views["Task tree: the FUs around the current one"] == ("Graph", "/task_tree/graph")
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


@pytest.mark.dataset
def test_the_fu_window_of_a_67_fu_plan_fits_the_graph_views_bounds(greek_salad) -> None:
    tree = greek_salad[0].to_json()
    plan = TV.fu_plan(tree)
    assert len(plan.labels) >= 60
    from executor.record import drawing as D

    for cur in range(len(plan.labels)):
        for failed in ("", "FAILED 12: pick-and-place"):
            g = TV.window_graph(plan, cur, ["pending"] * len(plan.labels), failed)
            assert D.overlaps(g.labels, g.positions) == []
            for (x, y), label in zip(g.positions, g.labels, strict=True):
                w, h = D.label_size(label)
                assert abs(x) + w / 2 <= TV.WINDOW_HALF_W and abs(y) + h / 2 <= TV.WINDOW_HALF_H, (cur, label)


@pytest.mark.dataset
def test_every_geom_of_a_course_scene_is_drawn_with_the_models_size_pose_and_colour(
    greek_salad, tmp_path: Path
) -> None:
    import numpy as np
    from recording_helpers import scene_built

    from executor.events import PoseBatch
    from executor.read import read_rrd
    from executor.run_loop import cut_labels
    from executor.scene import build_scene

    tree, kitchen, utensils = greek_salad
    scene = build_scene(tree.units, kitchen, utensils, cut_labels=cut_labels(tree.units))
    m, d = scene.model, scene.data
    ev = scene_built(scene)
    ids = scene.pose_bodies
    pos0 = d.xpos[ids].copy()
    lifted = pos0.copy()
    lifted[:, 2] = np.maximum(lifted[:, 2], 0.5)  # a second sample where every parked body is in the scene
    quats = d.xquat[ids][:, [1, 2, 3, 0]]
    batch = PoseBatch(
        np.array([0, 10**6]), np.array([0, 500]), np.stack([pos0, lifted]), np.stack([quats, quats])
    )
    sink = RerunSink(tmp_path / "geoms.rrd")
    sink.handle(ev)
    sink.handle(batch)
    sink.close()
    parked = [b for b, p in zip(scene.bodies, pos0, strict=True) if p[2] < ev.park_z]
    assert parked  # the scene has bodies that are not there at the start
    knife = rows(tmp_path / "geoms.rrd", f"scene/{parked[0].name}/shape")
    assert knife and min(r["sim_time"] for r in knife) == 10**6  # drawn only once in the scene
    drawn: dict[str, list] = {}
    from rerun.chunk import RrdReader

    for c in RrdReader(tmp_path / "geoms.rrd").stream().to_chunks():
        b = c.to_record_batch()
        for kind, col in (("box", "Boxes3D:half_sizes"), ("ellipsoid", "Ellipsoids3D:half_sizes")):
            if col in b.schema.names:
                for vals, centers, colors in zip(
                    b.column(col).to_pylist(),
                    b.column(col.split(":")[0] + ":centers").to_pylist(),
                    b.column(col.split(":")[0] + ":colors").to_pylist(),
                    strict=True,
                ):
                    drawn.setdefault(c.entity_path, []).extend(
                        (kind, tuple(v), tuple(p), k)
                        for v, p, k in zip(vals or [], centers or [], colors or [], strict=True)
                    )
        if "Cylinders3D:lengths" in b.schema.names:
            for ls, rs, centers, colors in zip(
                b.column("Cylinders3D:lengths").to_pylist(),
                b.column("Cylinders3D:radii").to_pylist(),
                b.column("Cylinders3D:centers").to_pylist(),
                b.column("Cylinders3D:colors").to_pylist(),
                strict=True,
            ):
                drawn.setdefault(c.entity_path, []).extend(
                    ("cylinder", (r, r, ln / 2), tuple(p), k)
                    for ln, r, p, k in zip(ls or [], rs or [], centers or [], colors or [], strict=True)
                )
    names = {int(b): info.name for b, info in zip(ids, scene.bodies, strict=True)}
    want: dict[str, list] = {}
    for g in range(m.ngeom):
        t, size = int(m.geom_type[g]), m.geom_size[g]
        rgba = [round(float(v) * 255) for v in m.geom_rgba[g]]
        kind, half = {
            6: ("box", size),
            2: ("ellipsoid", (size[0],) * 3),
            5: ("cylinder", (size[0], size[0], size[1])),
        }[t]
        body = int(m.geom_bodyid[g])
        if body in names:
            path, center = f"/scene/{names[body]}/shape", m.geom_pos[g]
        else:
            path, center = f"/scene/static/{m.geom(g).name}", d.geom_xpos[g]
        color = (rgba[0] << 24) | (rgba[1] << 16) | (rgba[2] << 8) | rgba[3]
        want.setdefault(path, []).append((kind, tuple(half), tuple(center), color))
    assert sum(len(v) for v in want.values()) == m.ngeom
    assert set(drawn) == set(want)
    for path, geoms in want.items():
        got = drawn[path][: len(geoms)]  # the first drawing of the body (later ones repeat it)
        key = lambda x: (x[0], x[1], x[2])  # noqa: E731
        for (k1, h1, c1, col1), (k2, h2, c2, col2) in zip(
            sorted(got, key=key), sorted(geoms, key=key), strict=True
        ):
            assert k1 == k2 and col1 == col2, path
            assert h1 == pytest.approx(h2, abs=1e-7) and c1 == pytest.approx(c2, abs=1e-6), path
    rec = read_rrd(tmp_path / "geoms.rrd")
    sizes = [tuple(g["size"]) for g in rec.scene["geoms"]]
    assert sizes == [tuple(float(v) for v in m.geom_size[g]) for g in range(m.ngeom)]  # exactly MuJoCo's


def test_golden_has_a_lane_from_t0_for_every_object_of_its_plan() -> None:
    import json

    golden = Path(__file__).resolve().parents[1] / "recordings" / "golden"
    tree = json.loads((golden / L.RUN_TREE_JSON).read_text())
    kitchen = json.loads(
        (Path(__file__).resolve().parents[1] / "foon" / "examples" / "kitchen.json").read_text()
    )
    objects = kitchen["objects"] if isinstance(kitchen, dict) else kitchen
    used = set(TV.plan_labels(tree))
    labels = ({o["label"] for o in objects} & used) | set(TV.made_labels(tree))
    assert "lettuce" in labels and "salad" in labels
    first: dict[str, int] = {}
    for c in RrdReader(golden / L.RUN_RRD).stream().to_chunks():
        if c.entity_path.startswith(f"/{L.ENTITY_STATE}/"):
            rb = c.to_record_batch()
            t = rb.column(rb.schema.names.index("sim_time")).cast(pa.int64()).to_pylist()
            first[c.entity_path] = min(first.get(c.entity_path, t[0]), *t)
    for label in labels:
        assert first.get(f"/{L.ENTITY_STATE}/{readable_part(label)}") == 0, label
