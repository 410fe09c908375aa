"""MCAP sink: schemas, read-back with CRCs, ``rerun mcap check``, determinism, killed-run prefix."""

from __future__ import annotations

import base64
import json
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import orjson
import pytest
from jsonschema import Draft202012Validator
from mcap.exceptions import McapError
from mcap.reader import make_reader
from record_events import finished_motions, make_events, recover
from recording_helpers import write_mcap

from executor.events import FUFinished
from executor.record import layout as L
from executor.record.mcap_sink import McapSink, TfEncoder, frame_transforms
from executor.record.schemas import SCHEMA_DIR, from_wire, load_schema, load_strict, schema_bytes, to_wire

RERUN = Path(sys.executable).parent / "rerun"
TESTS = Path(__file__).resolve().parent


def read_all(path: Path):
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        out = [(ch.topic, sc.name, sc, msg) for sc, ch, msg in reader.iter_messages(log_time_order=False)]
        return out, reader.get_summary(), list(reader.iter_metadata()), list(reader.iter_attachments())


# -- schemas ----------------------------------------------------------------------------------


def test_every_layout_schema_has_a_valid_versioned_file() -> None:
    names = set(L.SCHEMAS.values())
    files = {p.name.removesuffix(".schema.json") for p in SCHEMA_DIR.glob("*.schema.json")}
    strict = {p.name.removesuffix(".schema.json") for p in (SCHEMA_DIR / "strict").glob("*.schema.json")}
    assert names == files == strict
    for name in names:
        reg, s = load_schema(name), load_strict(name)
        Draft202012Validator.check_schema(reg)
        Draft202012Validator.check_schema(s)
        assert reg["title"] == s["title"] == name
        assert s["$schema"] == "https://json-schema.org/draft/2020-12/schema"
        assert s["$id"].endswith("/v1.json") and name in s["$id"]
        if name.startswith("foon."):  # the wire form (nulls left out) is version 2
            assert reg["$id"] == s["$id"].replace("/v1.json", "/v2.json")


def test_shared_object_definition_is_identical_in_every_schema() -> None:
    defs = [
        load_strict(n)["$defs"]["object"]
        for n in L.SCHEMAS.values()
        if "object" in load_strict(n).get("$defs", {})
    ]
    assert len(defs) >= 5
    assert all(d == defs[0] for d in defs)


def test_schemas_reject_drift() -> None:
    """additionalProperties false: a renamed event field fails validation, registered and strict."""
    ev = make_events()[-1].to_dict()
    ev.pop("wall_s")
    strict = Draft202012Validator(load_strict("foon.RunSummary"))  # the dict shape
    registered = Draft202012Validator(load_schema("foon.RunSummary"))  # the wire form
    for v, doc in ((strict, ev), (registered, to_wire("foon.RunSummary", ev))):
        assert not list(v.iter_errors(doc))
        assert list(v.iter_errors({**doc, "extra": 1}))


# -- file contents ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> tuple[Path, list]:
    events = make_events(seed=3, camera=True, fail_index=1)
    return write_mcap(tmp_path_factory.mktemp("mcap") / "run.mcap", events), events


def test_every_message_validates_against_its_registered_schema(recorded) -> None:
    path, _ = recorded
    msgs, summary, _, _ = read_all(path)
    validators: dict[str, Draft202012Validator] = {}
    for topic, name, sc, msg in msgs:
        assert L.SCHEMAS[topic] == name
        assert sc.encoding == "jsonschema" and sc.data == schema_bytes(name)
        if name not in validators:
            validators[name] = Draft202012Validator(json.loads(sc.data))
        v = validators[name]
        body = json.loads(msg.data)
        errors = [e.message for e in v.iter_errors(body)]
        assert not errors, (topic, errors)
    assert {c.message_encoding for c in summary.channels.values()} == {"json"}
    assert summary.statistics.message_count == len(msgs)
    assert {t for t, *_ in msgs} == set(L.SCHEMAS)  # every channel used (camera on, one replan)


def test_bodies_are_the_event_dicts_without_wall_clock(recorded) -> None:
    path, events = recorded
    msgs, *_ = read_all(path)
    fu = [json.loads(m.data) for t, _, _, m in msgs if t == L.TOPIC_FU]
    want = [e.to_dict() for e in events if e.kind.startswith("fu_")]
    for w in want:
        for k in [k for k in w if k.startswith("wall")]:
            del w[k]
    assert fu == [to_wire("foon.FUEvent", w) for w in want]  # nulls left out
    assert any(w.get("value", 0) is None for w in want) and all(d.get("value", 0) is not None for d in fu)
    back = [from_wire("foon.FUEvent", d) for d in fu]
    assert [list(d.items()) for d in back] == [list(w.items()) for w in want]  # key order too
    for _, _, _, m in msgs:
        assert m.log_time == m.publish_time
        assert "wall" not in m.data.decode()


def test_fu_sequence_timing_log_and_sequence_numbers(recorded) -> None:
    path, events = recorded
    msgs, *_ = read_all(path)
    fin = [json.loads(m.data) for t, _, _, m in msgs if t == L.TOPIC_FU and b'"fu_finished"' in m.data]
    assert [(d["index"], d["motion"], d["outcome"]) for d in fin] == finished_motions(events)
    timing = [json.loads(m.data) for t, _, _, m in msgs if t == L.TOPIC_TIMING]
    assert [(d["index"], d["sim_duration_ns"]) for d in timing] == [
        (e.index, e.sim_duration_ns) for e in events if isinstance(e, FUFinished)
    ]
    per_channel: dict[int, list[int]] = {}
    for _, _, _, m in msgs:
        per_channel.setdefault(m.channel_id, []).append(m.sequence)
    assert all(s == list(range(len(s))) for s in per_channel.values())


def test_scene_tf_and_camera_are_foxglove_shaped(recorded) -> None:
    path, events = recorded
    msgs, *_ = read_all(path)
    scene = next(json.loads(m.data) for t, _, _, m in msgs if t == L.TOPIC_SCENE3D)
    bodies = next(e for e in events if e.kind == "scene_built").bodies
    assert [e["id"] for e in scene["entities"]] == [b.name for b in bodies]
    table = scene["entities"][0]
    assert table["cubes"][0]["size"] == pytest.approx({"x": 1.2, "y": 0.8, "z": 0.04})
    tf = [(m.log_time, json.loads(m.data)) for t, _, _, m in msgs if t == L.TOPIC_TF]
    batches = [e for e in events if e.kind == "pose_batch"]
    assert len(tf) == sum(len(b.sim_ns) for b in batches)
    t0, first = tf[0]
    assert t0 == int(batches[0].sim_ns[0])
    tr = first["transforms"][2]
    assert tr["child_frame_id"] == bodies[2].name and tr["parent_frame_id"] == "world"
    assert tr["translation"]["x"] == pytest.approx(float(batches[0].positions[0, 2, 0]))
    assert tr["timestamp"] == {"sec": t0 // 10**9, "nsec": t0 % 10**9}
    cam = [json.loads(m.data) for t, _, _, m in msgs if t == L.TOPIC_CAMERA]
    frames = [e for e in events if e.kind == "camera_frame"]
    assert [base64.b64decode(c["data"]) for c in cam] == [f.jpeg for f in frames]


def test_metadata_and_task_tree_attachments(recorded) -> None:
    path, events = recorded
    _, _, metadata, attachments = read_all(path)
    md = {m.name: m.metadata for m in metadata}
    assert md[L.METADATA_RUN]["seed"] == "3" and md[L.METADATA_RUN]["method"] == "h1"
    assert json.loads(md[L.METADATA_RUN]["versions"])["mujoco"] == "4.0.1"
    assert md[L.METADATA_INPUTS] == {"foon:examples/kitchen_foon.txt": "a" * 64}
    trees = [e for e in events if e.kind == "task_tree"]
    assert [(a.name, a.media_type, a.data.decode()) for a in attachments[:2]] == [
        (L.ATTACHMENT_TREE, "text/plain", trees[0].foon_text),
        ("task_tree.rev1.foon", "text/plain", trees[1].foon_text),
    ]
    assert [(a.name, a.media_type) for a in attachments[2:]] == [(L.RUN_FOXGLOVE_LAYOUT, "application/json")]


def test_rerun_mcap_check_passes(recorded) -> None:
    path, _ = recorded
    r = subprocess.run([str(RERUN), "mcap", "check", str(path)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    rows = [
        ln.split() for ln in r.stdout.splitlines() if ln.strip().startswith(("ok", "warn", "error", "fail"))
    ]
    assert len(rows) == len(L.SCHEMAS) and all(row[0] == "ok" for row in rows), r.stdout


# -- determinism ------------------------------------------------------------------------------


def test_same_seed_gives_byte_identical_files_whatever_the_wall_clock(tmp_path: Path) -> None:
    a = write_mcap(tmp_path / "a.mcap", make_events(seed=5, wall=0.0))
    b = write_mcap(tmp_path / "b.mcap", make_events(seed=5, wall=123.4))
    assert a.read_bytes() == b.read_bytes()
    c = write_mcap(tmp_path / "c.mcap", make_events(seed=6))
    assert a.read_bytes() != c.read_bytes()


def test_wall_clock_fields_are_kept_when_asked(tmp_path: Path) -> None:
    p = write_mcap(tmp_path / "w.mcap", make_events(seed=5, wall=1.0), wall_clock=True)
    msgs, *_ = read_all(p)
    fin = next(json.loads(m.data) for t, _, _, m in msgs if t == L.TOPIC_SUMMARY)
    assert fin["wall_s"] == 4.0
    strict = Draft202012Validator(load_strict("foon.RunSummary"))
    errors = list(strict.iter_errors(from_wire("foon.RunSummary", fin)))
    assert not errors


# -- killed runs ------------------------------------------------------------------------------


def test_prefix_after_each_finished_fu_is_recoverable(tmp_path: Path) -> None:
    """What a SIGKILL leaves: the bytes on disk right after a FUFinished was handled."""
    events = make_events(seed=2, camera=True)
    path = tmp_path / "partial.mcap"
    sink = McapSink(path)
    done = 0
    for e in events[:-1]:
        sink.handle(e)
        if isinstance(e, FUFinished):
            done += 1
            snap = tmp_path / f"snap{done}.mcap"
            snap.write_bytes(path.read_bytes())
            got, truncated = recover(snap)
            assert truncated
            assert [d["index"] for d in got] == list(range(done))
            with open(snap, "rb") as f, pytest.raises((McapError, struct.error)):
                list(make_reader(f).iter_messages())
    assert done == 4


SLOW_WRITER = """
import sys, time
sys.path.insert(0, {tests!r})
from record_events import make_events
from executor.record.mcap_sink import McapSink, TfEncoder, compact_json, frame_transforms
sink = McapSink(sys.argv[1])
for e in make_events(seed=1):
    sink.handle(e)
    if e.kind == "fu_finished":
        print(e.index, flush=True)
        time.sleep(0.3 if e.index < 1 else 60)
sink.close()
"""


def test_sigkill_mid_run_leaves_the_finished_fus(tmp_path: Path) -> None:
    path = tmp_path / "killed.mcap"
    proc = subprocess.Popen(
        [sys.executable, "-c", SLOW_WRITER.format(tests=str(TESTS)), str(path)],
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(TESTS.parent)},
    )
    try:
        assert proc.stdout is not None
        lines = [proc.stdout.readline(), proc.stdout.readline()]
        assert [ln.strip() for ln in lines] == ["0", "1"]
        time.sleep(0.05)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    got, truncated = recover(path)
    assert truncated
    assert [(d["index"], d["outcome"]) for d in got] == [(0, "succeeded"), (1, "succeeded")]


def test_tf_encoder_is_byte_identical_to_the_json_form() -> None:
    """Fast path == reference path: resting bodies left out, -0.0 vs 0.0, across batches and key frames."""
    rng = np.random.default_rng(0)
    names = ("table", 'we"ird %s name', "gripper")
    enc = TfEncoder(names)
    last = None
    for batch in range(4):
        if batch == 2:
            enc.key_frame()
            last = None
        pos = np.repeat(rng.normal(size=(1, 3, 3)), 5, axis=0)
        pos[2:, 2] += rng.normal(size=(3, 3))  # only the gripper moves after sample 2
        pos[3, 0, 0] = -0.0 if batch else 0.0  # and the table at sample 3, back at sample 4
        quat = np.tile([0.0, 0.0, 0.0, 1.0], (5, 3, 1))
        t = np.arange(5, dtype=np.int64) * 20_000_000 + batch * 10**9 + 7
        got = enc.encode(t, pos, quat)
        want = []
        for k in range(5):
            bits = np.concatenate([pos[k], quat[k]], axis=1).view(np.int64)
            only = [True] * 3 if last is None else list((bits != last).any(axis=1))
            last = bits
            want.append(orjson.dumps(frame_transforms(names, int(t[k]), pos[k], quat[k], only)))
        assert got == want
        assert [len(json.loads(g)["transforms"]) for g in got] == [3, 0, 1, 2, 2]
        assert json.loads(got[0])["transforms"][1]["child_frame_id"] == names[1]


@pytest.mark.dataset
def test_scene_update_draws_every_geom_of_a_course_scene_as_the_model_has_it(greek_salad) -> None:
    """The /scene message of the greek-salad scene (67 FUs): one Foxglove primitive per geom of the
    compiled model, its size ``2 * model.geom_size`` (a capsule as its cylinder part), its pose
    ``model.geom_pos``/``geom_quat`` in its body's /tf frame (a static geom's in the world frame)
    and its colour ``model.geom_rgba``. The .rrd's twin: test_record_rerun's every-geom test."""
    import mujoco
    from recording_helpers import scene_built

    from executor.record.mcap_sink import WORLD_FRAME, scene_update
    from executor.run_loop import cut_labels
    from executor.scene import build_scene

    tree, kitchen, utensils = greek_salad
    scene = build_scene(tree.units, kitchen, utensils, cut_labels=cut_labels(tree.units))
    m, d = scene.model, scene.data
    mujoco.mj_kinematics(m, d)
    ev = scene_built(scene)
    upd = scene_update(ev, 0)

    def entry(kind: str, size, pos, quat_wxyz, rgba) -> tuple:
        w, x, y, z = (float(v) for v in quat_wxyz)
        return (
            kind,
            *(float(v) for v in size),
            *(float(v) for v in pos),
            x,
            y,
            z,
            w,
            *(float(v) for v in rgba),
        )

    drawn: dict[str, list[tuple]] = {}
    for e in upd["entities"]:
        for kind in ("cubes", "spheres", "cylinders"):
            for p in e[kind]:
                s, pos, q, c = p["size"], p["pose"]["position"], p["pose"]["orientation"], p["color"]
                drawn.setdefault(e["frame_id"], []).append(
                    entry(kind, s.values(), pos.values(), (q["w"], q["x"], q["y"], q["z"]), c.values())
                )
        assert not (e["lines"] or e["triangles"] or e["arrows"] or e["models"])
    names = {int(b): info.name for b, info in zip(scene.pose_bodies, scene.bodies, strict=True)}
    want: dict[str, list[tuple]] = {}
    for g in range(m.ngeom):
        r, s1, s2 = (float(v) for v in m.geom_size[g])
        kind, size = {
            mujoco.mjtGeom.mjGEOM_BOX: ("cubes", (2 * r, 2 * s1, 2 * s2)),
            mujoco.mjtGeom.mjGEOM_SPHERE: ("spheres", (2 * r,) * 3),
            mujoco.mjtGeom.mjGEOM_ELLIPSOID: ("spheres", (2 * r, 2 * s1, 2 * s2)),
            mujoco.mjtGeom.mjGEOM_CYLINDER: ("cylinders", (2 * r, 2 * r, 2 * s1)),
            mujoco.mjtGeom.mjGEOM_CAPSULE: ("cylinders", (2 * r, 2 * r, 2 * s1)),
        }[int(m.geom_type[g])]
        body = int(m.geom_bodyid[g])
        if body in names:
            frame, pos, quat = names[body], m.geom_pos[g], m.geom_quat[g]
        else:
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, d.geom_xmat[g])
            frame, pos = WORLD_FRAME, d.geom_xpos[g]
        want.setdefault(frame, []).append(entry(kind, size, pos, quat, m.geom_rgba[g]))
    assert sum(map(len, drawn.values())) == m.ngeom
    assert drawn.keys() == want.keys()
    for frame, geoms in want.items():
        for got, exp in zip(sorted(drawn[frame]), sorted(geoms), strict=True):
            assert got[0] == exp[0], frame
            assert got[1:4] == pytest.approx(exp[1:4], abs=1e-9), (frame, "size")
            assert got[4:7] == pytest.approx(exp[4:7], abs=1e-6), (frame, "position")
            sign = 1.0 if np.dot(got[7:11], exp[7:11]) >= 0 else -1.0  # q and -q: the same rotation
            assert np.multiply(sign, got[7:11]) == pytest.approx(exp[7:11], abs=1e-6), (frame, "orientation")
            assert got[11:] == pytest.approx(exp[11:], abs=1e-9), (frame, "colour")


def test_scene_draws_a_body_only_while_it_is_out_of_the_parking_shelf(tmp_path: Path) -> None:
    """Objects not made yet (or cut) wait parked under the table; Foxglove must not draw them there.
    At every /tf sample, the last /scene message is the whole scene by itself (Foxglove redraws a
    seek from it): the static geoms and exactly the bodies whose centre is at or above ``park_z``."""
    import dataclasses

    from executor.events import PoseBatch, SceneBuilt

    events = make_events(seed=4, fail_index=2)
    batches = [k for k, e in enumerate(events) if isinstance(e, PoseBatch)]
    assert len(batches) >= 3
    for n, k in enumerate(batches):
        pos = events[k].positions.copy()
        if n == 0:
            pos[:, 1, 2] = -1.0  # body 1 is made in the second batch
        if n == len(batches) - 1:
            pos[len(pos) // 2 :, 3, 2] = -1.0  # body 3 is cut halfway through the last one
        events[k] = dataclasses.replace(events[k], positions=pos)
    events = [dataclasses.replace(e, park_z=-0.5) if isinstance(e, SceneBuilt) else e for e in events]
    path = write_mcap(tmp_path / "parked.mcap", events)
    msgs, *_ = read_all(path)
    names = [b.name for b in next(e for e in events if isinstance(e, SceneBuilt)).bodies]
    scenes = [(m.log_time, json.loads(m.data)) for t, _, _, m in msgs if t == L.TOPIC_SCENE3D]
    assert [e["id"] for e in scenes[0][1]["entities"]] == names  # the first one: every geom
    assert len(scenes) == 1 + 3  # body 1 hidden at t = 0, drawn, body 3 hidden
    validator = Draft202012Validator(load_schema("foxglove.SceneUpdate"))
    for t, s in scenes[1:]:
        validator.validate(s)
        assert s["deletions"] == [{"timestamp": {"sec": t // 10**9, "nsec": t % 10**9}, "type": 1, "id": ""}]
    in_order = [m.log_time for t, _, _, m in msgs if t in (L.TOPIC_SCENE3D, L.TOPIC_TF)]
    assert in_order == sorted(in_order)  # each /scene message before the /tf sample it goes with
    want = [
        [n for n, z in zip(names, p[:, 2], strict=True) if z >= -0.5]
        for k in batches
        for p in events[k].positions
    ]
    drawn, now = [], None
    for t, _, _, m in msgs:
        if t == L.TOPIC_SCENE3D:
            now = [e["id"] for e in json.loads(m.data)["entities"] if e["id"] != "static"]
        elif t == L.TOPIC_TF:
            drawn.append(now)
    assert drawn == want
