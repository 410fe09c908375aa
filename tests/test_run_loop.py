"""The run loop: bundled trees succeed, event order, preconditions, retries, replanning, determinism,
seeded success, the scene digest, unknown labels and the camera fallback."""

from __future__ import annotations

import hashlib
from collections import Counter

import numpy as np
import pytest

from executor import camera as camera_mod
from executor import run_loop as run_loop_mod
from executor.events import (
    CameraFrame,
    FUAttempt,
    FUFinished,
    FUStarted,
    ListSink,
    LogMessage,
    PoseBatch,
    Replanned,
    RunFinished,
    RunStarted,
    SceneBuilt,
    StateTransition,
    TaskTreeReady,
    deterministic_dict,
)
from executor.result import STATUSES
from executor.run_loop import RunConfig, execute
from executor.scene import build_scene
from executor.success import SuccessModel, draw
from foon import examples as ex
from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
from foon.loading import load_foon
from foon.model import FoonObject, FunctionalUnit, Motion
from foon.retrieval import retrieve
from foon.tasktree import TaskTree, check_units

FOON = load_foon()
KITCHEN = load_kitchen(ex.KITCHEN)
MOTIONS = load_motion_table(ex.MOTIONS)
UTENSILS = load_utensils(ex.UTENSILS)
GOALS = {g.label: g for g in load_goals(ex.GOALS)}


def tree_for(goal: str, method: str = "h1") -> TaskTree:
    t = retrieve(FOON, GOALS[goal], KITCHEN, method=method, motions=MOTIONS, utensils=UTENSILS)
    assert t.check.ok and t.units
    return t


def run(tree: TaskTree, motions=MOTIONS, **cfg) -> tuple[run_loop_mod.RunResult, list]:
    sink = ListSink()
    res = execute(
        tree,
        foon=FOON,
        kitchen=KITCHEN,
        motions=motions,
        utensils=UTENSILS,
        config=RunConfig(**cfg),
        sinks=[sink],
    )
    return res, sink.events


@pytest.mark.slow
@pytest.mark.parametrize("method", ["ids", "h1", "h2", "optimal"])
@pytest.mark.parametrize("goal", sorted(GOALS))
def test_bundled_trees_succeed_with_physics_only(goal: str, method: str) -> None:
    tree = tree_for(goal, method)
    res, events = run(tree, success="always")
    assert res.status == "succeeded", res.reason
    assert res.goal_made and GOALS[goal] in res.final_state
    assert res.fus_executed == len(tree.units) and res.replans == 0
    assert isinstance(events[-1], RunFinished) and events[-1].status == "succeeded"


def test_event_order() -> None:
    tree = tree_for("whipped cream", "h2")
    res, events = run(tree, success="always")
    kinds = [type(e) for e in events]
    assert kinds[:3] == [RunStarted, SceneBuilt, TaskTreeReady] and kinds[-1] is RunFinished
    assert events[2].revision == 0 and events[2].foon_text.strip()
    # per FU: started, (poses, attempt)+, transitions, finished
    body = [k for k in kinds[3:-1] if k is not LogMessage]
    i = 0
    for _ in range(res.fus_executed):
        assert body[i] is FUStarted
        i += 1
        while body[i] is PoseBatch or body[i] is FUAttempt:
            i += 1
        assert body[i - 1] is FUAttempt
        while body[i] is StateTransition:
            i += 1
        assert body[i] is FUFinished
        i += 1
    assert i == len(body)
    scene = events[1]
    n = len(scene.bodies)
    for pb in (e for e in events if isinstance(e, PoseBatch)):
        assert pb.positions.shape[1:] == (n, 3) and pb.quats_xyzw.shape[1:] == (n, 4)
        assert np.allclose(np.linalg.norm(pb.quats_xyzw, axis=2), 1.0)
        every = round(1 / (RunConfig().pose_hz * RunConfig().timestep))  # 50 Hz at 3 ms: every 7th step
        assert (np.diff(pb.steps) == every).all()
    seqs = [e.seq for e in events if isinstance(e, StateTransition)]
    assert seqs == list(range(1, len(seqs) + 1))


def test_transitions_follow_the_check() -> None:
    """The world ends where the check's counted walk ends: the stock kitchen plus what is left."""
    from foon.tasktree import consumed_inputs, made_outputs

    tree = tree_for("salad", "h2")
    res, events = run(tree, success="always")
    left: dict[FoonObject, int] = {}
    for u in tree.units:
        for o in consumed_inputs(u):
            if o not in KITCHEN:
                left[o] -= 1
        for o in made_outputs(u):
            if o not in KITCHEN:
                left[o] = left.get(o, 0) + 1
    assert set(res.final_state) == set(KITCHEN) | {o for o, n in left.items() if n > 0}
    first = next(e for e in events if isinstance(e, StateTransition))
    assert first.before is not None or first.after is not None


def test_precondition_failure_names_the_fu() -> None:
    good = tree_for("whipped cream", "ids").units[0]
    ghost = FoonObject.make("unicorn", ["whole"])
    bad = FunctionalUnit((ghost,), Motion("slice"), (FoonObject.make("unicorn", ["sliced"]),))
    tree = TaskTree(goal=GOALS["whipped cream"], units=(good, bad), method="h1", semantics="strict")
    assert not check_units(tree.units, KITCHEN).ok
    res, events = run(tree, success="always")
    assert res.status == "aborted"
    assert "FU 1" in res.reason and "slice" in res.reason and "unicorn" in res.reason
    assert res.fus_executed == 1
    assert events[-1].status == "aborted" and events[-1].reason == res.reason


def test_retry_then_replan_to_success() -> None:
    tree = tree_for("salad", "h1")
    assert "tear" in [u.motion.base for u in tree.units]
    forced = {**MOTIONS, "tear": 0.0}
    res, events = run(tree, motions=forced, success="sampled", seed=1, max_retries=1)
    tear = [e for e in events if isinstance(e, FUAttempt) and e.motion == "tear"]
    assert len(tear) == 2 and all(not a.sampled_ok for a in tear)  # rate 0: every draw fails
    replans = [e for e in events if isinstance(e, Replanned)]
    assert len(replans) >= 1 and replans[0].succeeded and replans[0].failed_motion == "tear"
    revisions = [e.revision for e in events if isinstance(e, TaskTreeReady)]
    assert revisions == list(range(len(revisions))) and len(revisions) == 1 + sum(
        r.succeeded for r in replans
    )
    assert "tear" not in [u.motion.base for u in res.trees[1].units]
    if res.status != "succeeded":  # sampled chop/add may fail too: then the replans ran out
        assert res.replans == 2
    assert res.attempts == sum(1 for e in events if isinstance(e, FUAttempt))


def test_replans_run_out() -> None:
    tree = tree_for("whipped cream", "h1")
    forced = {m: 0.0 for m in MOTIONS}
    res, events = run(tree, motions=forced, success="sampled", max_retries=0, max_replans=2)
    assert res.status == "failed" and not res.goal_made
    replans = [e for e in events if isinstance(e, Replanned)]
    assert 1 <= len(replans) <= 2
    # every replan excludes one more FU
    assert [len(r.excluded) for r in replans] == list(range(1, len(replans) + 1))


def _digest(events: list) -> tuple[str, list]:
    h = hashlib.sha256()
    dicts = []
    for e in events:
        if isinstance(e, PoseBatch):
            for a in (e.sim_ns, e.steps, e.positions, e.quats_xyzw):
                h.update(np.ascontiguousarray(a).tobytes())
        else:
            d = deterministic_dict(e)
            if isinstance(e, RunStarted):
                d.pop("versions")
            dicts.append(d)
    return h.hexdigest(), dicts


@pytest.mark.slow
def test_determinism_two_runs() -> None:
    tree = tree_for("smoothie", "h2")
    r1, e1 = run(tree, seed=7)
    r2, e2 = run(tree, seed=7)
    h1, d1 = _digest(e1)
    h2, d2 = _digest(e2)
    assert h1 == h2
    assert d1 == d2
    assert r1.run_id == r2.run_id and r1.steps == r2.steps
    r3, _ = run(tree, seed=8)
    assert r3.run_id != r1.run_id


def test_success_draws_are_seeded() -> None:
    """Sampled draws are keyed on the unit's identity, its occurrence and the attempt (not the FU's
    position); physical mode draws nothing."""
    assert draw(3, 4, 0, 1) == draw(3, 4, 0, 1)
    assert draw(3, 4, 0, 1) != draw(3, 4, 0, 2) and draw(3, 4, 0, 1) != draw(4, 4, 0, 1)
    assert draw(3, 4, 0, 1) != draw(3, 4, 1, 1) and draw(3, 4, 0, 1) != draw(3, 5, 0, 1)
    m = SuccessModel("sampled", {"pour": 0.9}, 0.5, 3)
    d = m.decide("Pour*", 4, 0, 1, True, "ok")
    assert d.rate == 0.9 and d.draw == draw(3, 4, 0, 1) and d.ok == (d.draw < 0.9)
    assert not m.decide("pour", 4, 0, 1, False, "no").ok  # physics must pass too
    assert m.rate("levitate") == 0.5
    always = SuccessModel("always", {}, 0.5, 0).decide("x", 0, 0, 0, True, "ok")
    assert always.draw is None and always.ok
    phys = SuccessModel("physical", {"pour": 0.9}, 0.5, 0)
    assert phys.decide("pour", 4, 0, 0, False, "spilled").draw is None
    assert not phys.decide("pour", 4, 0, 0, False, "spilled").ok


@pytest.mark.slow
def test_the_same_fu_gets_the_same_draw_in_two_plans() -> None:
    """Paired comparisons: an FU's draws depend on the unit's identity and occurrence, not its position."""
    from executor.motion.perturb import unit_key

    tree = tree_for("salad", "h2")
    _, events = run(tree, success="sampled", seed=4)
    key = {e.index: unit_key(tree.units[e.plan_index]) for e in events if isinstance(e, FUStarted)}
    attempts = [a for a in events if isinstance(a, FUAttempt) and not a.symbolic]
    assert attempts
    for a in attempts:
        assert a.draw == draw(4, key[a.index], 0, a.attempt)


def test_physical_mode_records_no_draw_and_physical_reasons() -> None:
    tree = tree_for("salad", "h2")
    _, events = run(tree, seed=3, success="physical")
    attempts = [e for e in events if isinstance(e, FUAttempt)]
    assert attempts and all(a.draw is None for a in attempts)
    for a in attempts:
        if not a.symbolic:
            assert a.perturbation is not None and a.measure
        if a.outcome == "failed":
            assert a.why and "draw" not in a.why


def test_same_tree_same_model_digest() -> None:
    a = build_scene(tree_for("salad", "h1").units, KITCHEN, UTENSILS)
    b = build_scene(tree_for("salad", "h1").units, KITCHEN, UTENSILS)
    c = build_scene(tree_for("smoothie", "h1").units, KITCHEN, UTENSILS)
    assert a.model_sha256 == b.model_sha256 != c.model_sha256


def test_unknown_label_is_a_generic_box_reported_once() -> None:
    z = FoonObject.make("zorblax", ["whole"])
    u1 = FunctionalUnit((z,), Motion("rinse"), (z,))
    u2 = FunctionalUnit((z,), Motion("levitate"), (FoonObject.make("zorblax", ["floating"]),))
    tree = TaskTree(
        goal=FoonObject.make("zorblax", ["floating"]), units=(u1, u2), method="h1", semantics="strict"
    )
    sink = ListSink()
    res = execute(
        tree,
        foon=FOON,
        kitchen=(z,),
        motions=MOTIONS,
        config=RunConfig(success="always"),
        sinks=[sink],
    )
    assert res.status == "succeeded"
    scene = next(e for e in sink.events if isinstance(e, SceneBuilt))
    assert scene.unknown_labels == ("zorblax",)
    assert any(b.label == "zorblax" and b.kind == "generic" for b in scene.bodies)
    logs = [e.message for e in sink.events if isinstance(e, LogMessage)]
    assert sum("zorblax" in m for m in logs) == 1
    # unknown motion: default rate, said once (and the FU is symbolic: no primitive for it)
    assert sum("levitate" in m and "motion table" in m for m in logs) == 1
    assert any("levitate" in m and "symbolic" not in m and "no physical effect" in m for m in logs)


def test_camera_without_gl_warns_and_continues(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_gl(*a, **k):
        raise RuntimeError("no EGL here")

    monkeypatch.setattr(camera_mod, "Camera", no_gl)
    tree = tree_for("whipped cream", "optimal")
    res, events = run(tree, success="always", camera=True)
    assert res.status == "succeeded"
    assert not any(isinstance(e, CameraFrame) for e in events)
    warn = [e for e in events if isinstance(e, LogMessage) and e.level == "warning" and "camera" in e.message]
    assert len(warn) == 1 and "no EGL here" in warn[0].message


@pytest.mark.slow
def test_camera_frames_when_gl_is_available() -> None:
    scene = build_scene(tree_for("whipped cream", "optimal").units, KITCHEN, UTENSILS)
    cam, why = camera_mod.open_camera(scene, 160, 120)
    if cam is None:
        pytest.skip(why)
    cam.close()
    tree = tree_for("whipped cream", "optimal")
    _, events = run(tree, success="always", camera=True, camera_size=(160, 120), camera_hz=2.0)
    frames = [e for e in events if isinstance(e, CameraFrame)]
    assert frames and all(f.jpeg[:2] == b"\xff\xd8" for f in frames)
    assert (frames[0].width, frames[0].height) == (160, 120)
    steps = [f.step for f in frames]
    every = round(1 / (2.0 * RunConfig().timestep))  # 2 Hz at 3 ms: every 167th step
    assert Counter(np.diff(steps)) == Counter({every: len(steps) - 1})


@pytest.mark.dataset
@pytest.mark.slow
def test_course_goals_execute_to_a_clear_end(course_dir) -> None:
    from foon.retrieval import Planner

    foon = load_foon([course_dir / "FOON.txt"])
    kitchen = load_kitchen(course_dir / "kitchen.json")
    motions = load_motion_table(course_dir / "motion.txt")
    utensils = load_utensils(course_dir / "utensils.txt")
    planner = Planner(foon, kitchen, motions, utensils)
    ran = 0
    for goal in load_goals(course_dir / "goal_nodes.json"):
        tree = planner.retrieve(goal, "h1", "strict")
        if not tree.units or len(tree.units) > 40:  # plans of 50-150 steps: minutes of physics
            continue
        sink = ListSink()
        res = execute(  # no scene-builder exception any more (wrap's foil, nested containers…)
            tree,
            foon=foon,
            kitchen=kitchen,
            motions=motions,
            utensils=utensils,
            config=RunConfig(success="always", max_retries=1, max_replans=1),
            sinks=[sink],
        )
        ran += 1
        assert res.status in STATUSES and res.reason
        assert isinstance(sink.events[-1], RunFinished)
        if res.status == "succeeded":
            assert goal in res.final_state
    assert ran >= 5


def test_events_are_json_ready() -> None:
    import json

    tree = tree_for("whipped cream", "optimal")
    _, events = run(tree, seed=2)
    for e in events:
        d = e.to_dict()
        assert d["type"] == e.kind
        json.dumps(d)  # PoseBatch arrays become lists too


def test_bad_settings_are_foon_errors() -> None:
    from foon.errors import FoonError

    tree = tree_for("whipped cream", "optimal")
    for cfg in ({"success": "sometimes"}, {"seed": -1}, {"max_retries": -1}):
        with pytest.raises(FoonError):
            run(tree, **cfg)


_HASH_SCRIPT = """
import hashlib, sys
from executor.events import ListSink, PoseBatch
from executor.run_loop import RunConfig, execute
from foon import examples as ex
from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
from foon.loading import load_foon
from foon.retrieval import retrieve
foon = load_foon(); kitchen = load_kitchen(ex.KITCHEN); motions = load_motion_table(ex.MOTIONS)
utensils = load_utensils(ex.UTENSILS)
goal = next(g for g in load_goals(ex.GOALS) if g.label == "salad")
tree = retrieve(foon, goal, kitchen, method="h2", motions=motions, utensils=utensils)
sink = ListSink()
cfg = RunConfig(seed=5)
execute(tree, foon=foon, kitchen=kitchen, motions=motions, utensils=utensils, config=cfg, sinks=[sink])
h = hashlib.sha256()
for e in sink.events:
    if isinstance(e, PoseBatch):
        h.update(e.positions.tobytes()); h.update(e.quats_xyzw.tobytes())
print(h.hexdigest())
"""


@pytest.mark.slow
def test_poses_are_identical_across_processes() -> None:
    import subprocess
    import sys

    out = [
        subprocess.run(
            [sys.executable, "-c", _HASH_SCRIPT], capture_output=True, text=True, check=True
        ).stdout
        for _ in range(2)
    ]
    assert out[0].strip() and out[0] == out[1]
