"""The sinks' bulk paths give what the straightforward computation gives: pose changes and values,
the MCAP writer's batch of messages, the /tf encoder's reused key-frame pieces, event bodies, and
the Rerun sink's pose columns built once for every body."""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import pytest
from mcap.writer import Writer

from executor import events as E
from executor.record.base import pose_changes, pose_values
from executor.record.mcap_batch import BatchWriter
from executor.record.mcap_sink import TfEncoder, frame_transforms


def _batches(seed: int, n: int = 5, t: int = 40, bodies: int = 6) -> list[tuple[np.ndarray, np.ndarray]]:
    """Pose batches where bodies rest, move, turn without moving, and flip 0.0 to -0.0."""
    rng = np.random.default_rng(seed)
    pos = rng.normal(size=(1, bodies, 3))
    quat = rng.normal(size=(1, bodies, 4))
    out = []
    for _ in range(n):
        p = np.repeat(pos[-1:], t, axis=0)
        q = np.repeat(quat[-1:], t, axis=0)
        for _ in range(8):  # a few bodies change from a sample on: position, one quaternion part, a sign
            k, b, what = int(rng.integers(t)), int(rng.integers(bodies)), int(rng.integers(3))
            if what == 0:
                p[k:, b] += rng.normal(size=3)
            elif what == 1:
                q[k:, b, int(rng.integers(4))] += rng.normal()
            else:
                p[k:, b, 1] = 0.0
                p[k + 1 :, b, 1] = -0.0
        out.append((p, q))
        pos, quat = p, q
    return out


def _changes_reference(last: Any, p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    bits = np.concatenate([p, q], axis=2).astype(np.float64).view(np.int64)
    changed = np.empty(bits.shape[:2], dtype=bool)
    changed[0] = True if last is None else (bits[0] != last).any(axis=1)
    changed[1:] = (bits[1:] != bits[:-1]).any(axis=2)
    return changed, bits[-1].copy()


@pytest.mark.parametrize("seed", range(5))
def test_pose_changes_and_values_are_the_concatenated_comparison(seed: int) -> None:
    last = ref_last = None
    for p, q in _batches(seed):
        changed, last = pose_changes(last, p, q)
        want, ref_last = _changes_reference(ref_last, p, q)
        assert np.array_equal(changed, want) and np.array_equal(last, ref_last)
        rows, bodies = np.nonzero(changed)
        values = np.concatenate([p, q], axis=2)
        assert np.array_equal(pose_values(p, q, rows, bodies), values[rows, bodies])
        assert np.array_equal(pose_values(p, q, rows[:3], 2), values[rows[:3], 2])
    assert changed[1:].any()  # the batches do move


def test_pose_changes_sees_a_quaternion_part_alone_and_a_sign_of_zero() -> None:
    p = np.zeros((3, 2, 3))
    q = np.tile([0.0, 0.0, 0.0, 1.0], (3, 2, 1))
    q[1:, 0, 3] = 0.5  # body 0 turns at sample 1 (its w only)
    p[2, 1, 0] = -0.0  # body 1's x goes from 0.0 to -0.0 at sample 2
    changed, _ = pose_changes(None, p, q)
    assert changed.tolist() == [[True, True], [True, False], [False, True]]


def _messages(n: int) -> list[tuple[int, int, bytes]]:
    rng = np.random.default_rng(n)
    return [
        (int(rng.integers(2)), int(rng.integers(0, 10**9)), b"x" * int(rng.integers(1, 90))) for _ in range(n)
    ]


@pytest.mark.parametrize("fast", [True, False])
def test_batch_writer_writes_the_bytes_of_add_message(fast: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    """Chunks of 256 bytes: many chunk boundaries fall inside a batch; two channels interleave."""
    monkeypatch.setattr(BatchWriter, "fast", fast)
    msgs = _messages(300)

    def write(cls: type[Writer], batched: bool) -> bytes:
        buf = io.BytesIO()
        w = cls(buf, chunk_size=256)
        w.start(profile="", library="t")
        sid = w.register_schema("s", "jsonschema", b"{}")
        cids = [w.register_channel(f"/c{i}", "json", sid) for i in range(2)]
        seq = [0, 0]
        for i in range(0, len(msgs), 37):
            group = msgs[i : i + 37]
            for c in range(2):  # channel by channel within a group: the order the sink writes in
                part = [(t, d) for ch, t, d in group if ch == c]
                if batched:
                    seq[c] = w.add_messages(cids[c], [t for t, _ in part], [d for _, d in part], seq[c])
                else:
                    for t, d in part:
                        w.add_message(cids[c], t, d, t, seq[c])
                        seq[c] += 1
        w.finish()
        return buf.getvalue()

    assert write(BatchWriter, True) == write(Writer, False)


def test_tf_encoder_reuses_resting_bodies_pieces_across_batches_and_key_frames() -> None:
    """Key frames every 0.3 s over batches of 0.8 s: a resting body's piece comes from its last move
    (this batch or an earlier one); every message is the reference JSON form."""
    names = ("table", "bowl", 'odd "name"', "cup", "spoon", "gripper")
    enc = TfEncoder(names, key_every_ns=300_000_000)
    last, due = None, None
    for n, (p, q) in enumerate(_batches(7)):
        if n == 3:
            enc.key_frame()
            last, due = None, None
        t = np.arange(len(p), dtype=np.int64) * 20_000_000 + n * 800_000_000
        got = enc.encode(t, p, q)
        for k in range(len(p)):
            bits = np.concatenate([p[k], q[k]], axis=1).view(np.int64)
            only = [True] * len(names) if last is None else list((bits != last).any(axis=1))
            if due is None or int(t[k]) >= due:
                only, due = [True] * len(names), int(t[k]) + 300_000_000
            last = bits
            assert got[k] == orjson.dumps(frame_transforms(names, int(t[k]), p[k], q[k], only))


def _plain_reference(v: Any) -> Any:
    """``executor.events._plain`` as it was: the checks in order, ``dataclasses.fields`` each time."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, (tuple, list)):
        return [_plain_reference(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain_reference(x) for k, x in v.items()}
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return {f.name: _plain_reference(getattr(v, f.name)) for f in dataclasses.fields(v)}
    return v


class _Str(str):
    pass


class _Tuple(tuple):
    pass


def test_plain_is_the_reference_on_every_kind_of_value() -> None:
    body = E.BodyInfo("b", "bowl", "container", "box", (0.1, 0.2), (1.0, 0.0, 0.0, 1.0))
    value = {
        "a": [1, 2.5, True, None, "s", _Str("t"), np.float32(1.5), np.int64(3)],
        "b": (body, _Tuple((1, (2, 3))), np.arange(4).reshape(2, 2)),
        "c": {"wall_s": 1.0, "d": [body, {"e": np.bool_(True)}]},
        "f": E.InputFile("foon", "p", "h"),
    }
    got, want = E._plain(value), _plain_reference(value)
    assert got == want and repr(got) == repr(want)
    assert [type(x) for x in got["a"]] == [type(x) for x in want["a"]]


def test_rerun_pose_columns_are_each_bodys_own_columns(tmp_path: Path) -> None:
    """The Transform3D columns built once for every body and sliced per body equal the columns built
    for each body alone (same descriptors, same Arrow data), with the body's times."""
    import rerun as rr

    from executor.record.rerun_sink import RerunSink

    sink = RerunSink(tmp_path / "r.rrd")
    sent: list[tuple[str, Any, list[Any]]] = []
    sink.rec.send_columns = lambda entity, indexes, columns: sent.append((entity, indexes, list(columns)))  # type: ignore[method-assign]
    sink._bodies = ("a", "b", "c")
    rng = np.random.default_rng(3)
    want = {}
    for i, rows in ((0, [4, 2]), (2, [3])):
        parts = [
            (np.arange(r, dtype=np.int64) + 10 * j, rng.normal(size=(r, 7)).astype(np.float32))
            for j, r in enumerate(rows)
        ]
        sink._poses[i] = parts
        want[sink._body_path(sink._bodies[i])] = tuple(np.concatenate(x) for x in zip(*parts, strict=True))
    sink._send_poses()
    assert [e for e, _, _ in sent] == list(want) and not sink._poses
    for entity, indexes, columns in sent:
        sim, vals = want[entity]
        assert (
            indexes[0]
            .as_arrow_array()
            .equals(rr.TimeColumn("sim_time", duration=sim.astype("timedelta64[ns]")).as_arrow_array())
        )
        alone = list(rr.Transform3D.columns(translation=vals[:, :3], quaternion=vals[:, 3:]))
        assert [c.component_descriptor() for c in columns] == [c.component_descriptor() for c in alone]
        for c, a in zip(columns, alone, strict=True):
            assert c.as_arrow_array().equals(a.as_arrow_array())
    sink.close()
