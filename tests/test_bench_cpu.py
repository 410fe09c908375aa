"""benchmarks/bench_cpu.py: its attribution and table builder on tiny synthetic profiles and runs."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest


def _bench() -> ModuleType:
    path = Path(__file__).parents[1] / "benchmarks" / "bench_cpu.py"
    spec = importlib.util.spec_from_file_location("bench_cpu", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["bench_cpu"] = mod  # its dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


B = _bench()

RUNNER = ("/r/executor/run_loop.py", 176, "_execute")
ADVANCE = ("/r/executor/motion/driver.py", 55, "advance")
MOVE = ("/r/executor/motion/driver.py", 70, "move_to")
SAMPLE = ("/r/executor/sampling.py", 25, "__call__")
WATCH = ("/r/executor/motion/tooling.py", 198, "watch")
STEP = ("~", 0, "<built-in method mujoco._functions.mj_step>")
COMPILE = ("~", 0, "<method 'compile' of 'mujoco._specs.MjSpec' objects>")
NORM = ("/v/lib/python3.11/site-packages/numpy/linalg/_linalg.py", 2599, "norm")
LIB_A = ("/v/lib/python3.11/functools.py", 1, "a")
LIB_B = ("/v/lib/python3.11/functools.py", 2, "b")


def _stats() -> dict[Any, Any]:
    """pstats' shape: key -> (primitive calls, calls, self s, cumulative s, {caller: edge})."""
    return {
        RUNNER: (1, 1, 1.0, 20.0, {}),
        ADVANCE: (9, 9, 0.5, 6.0, {RUNNER: (9, 9, 0.5, 6.0)}),
        MOVE: (9, 9, 2.0, 9.0, {RUNNER: (9, 9, 2.0, 9.0)}),
        SAMPLE: (9, 9, 0.5, 1.0, {ADVANCE: (9, 9, 0.5, 1.0)}),
        WATCH: (9, 9, 0.3, 0.3, {MOVE: (9, 9, 0.3, 0.3)}),  # a per-step monitor: a check
        STEP: (90, 90, 5.0, 5.0, {ADVANCE: (90, 90, 5.0, 5.0)}),
        COMPILE: (1, 1, 0.4, 0.4, {RUNNER: (1, 1, 0.4, 0.4)}),
        # numpy's norm: 3/4 of its time through move_to, 1/4 through pose sampling
        NORM: (4, 4, 1.0, 1.0, {MOVE: (3, 3, 0.75, 0.75), SAMPLE: (1, 1, 0.25, 0.25)}),
        # two library functions calling each other, reached from nowhere else: "oth"
        LIB_A: (1, 1, 0.2, 0.3, {LIB_B: (1, 1, 0.2, 0.3)}),
        LIB_B: (1, 1, 0.1, 0.3, {LIB_A: (1, 1, 0.1, 0.3)}),
    }


def test_attribute_gives_library_time_to_the_callers_parts() -> None:
    parts = B.attribute(_stats())
    assert parts["mj"] == pytest.approx(5.0)
    assert parts["mjo"] == pytest.approx(0.4)  # compiling the scene is MuJoCo, but not its step
    assert parts["loop"] == pytest.approx(1.5)  # the run loop and the driver's advance
    assert parts["ctrl"] == pytest.approx(2.0 + 0.75)  # move_to and its share of norm
    assert parts["evt"] == pytest.approx(0.5 + 0.25)
    assert parts["chk"] == pytest.approx(0.3)
    assert parts["oth"] == pytest.approx(0.3)
    assert sum(parts.values()) == pytest.approx(sum(v[2] for v in _stats().values()))


def test_top_functions_leave_mujoco_out() -> None:
    top = B.top_functions(_stats(), 3)
    assert [name for name, _ in top] == [
        "executor/motion/driver.py:70(move_to)",
        "executor/run_loop.py:176(_execute)",
        "site-packages/numpy/linalg/_linalg.py:2599(norm)",
    ]


def _run(record: str, cpu_ns: float, case: str = "greek salad") -> dict[str, Any]:
    return {
        "case": case,
        "part": "course",
        "record": record,
        "status": "succeeded",
        "steps": 100_000,
        "sim_s": 300.0,
        "wall_ns": 2 * cpu_ns,
        "cpu_ns": cpu_ns,
        "thread_ns": cpu_ns - (1e9 if record == "on" else 0),
        "mj_step_ns": 5e9,
        "mj_forward_ns": 0.2e9,
        "mj_calls": 100_010,
        "sink_calls": 2_000 if record == "on" else 0,
        "sinks_ns": {"McapSink.handle": 0.5e9, "McapSink.close": 0.1e9} if record == "on" else {},
    }


def test_build_row_shares_sum_to_one_with_the_shims_cost_taken_out() -> None:
    shim = (1000.0, 400.0)
    row = B.build_row(_run("on", 12e9), B.attribute(_stats()), shim)
    cpu = 12e9 - 1000.0 * 102_010
    assert row["cpu_s"] == pytest.approx(cpu / 1e9, abs=1e-3)
    assert row["mj_share"] == pytest.approx((5.2e9 - 400.0 * 100_010) / cpu)
    assert row["sink_share"] == pytest.approx((0.6e9 - 400.0 * 2_000 + 1e9) / cpu)  # with Rerun's thread
    total = row["mj_share"] + row["sink_share"] + sum(row["parts"].values())
    assert total == pytest.approx(1.0)
    # the rest is split as the profile's time outside the step: ctrl 2.75 of 6.0 s
    assert row["parts"]["ctrl"] / row["rest_share"] == pytest.approx(2.75 / 6.0)
    assert row["steps_per_cpu_s"] == round(100_000 / (cpu / 1e9))


def test_table_fits_80_columns_and_marks_unprofiled_runs() -> None:
    shim = (1000.0, 400.0)
    rows = [
        B.build_row(_run("off", 8e9), B.attribute(_stats()), shim),
        B.build_row(_run("on", 12e9), B.attribute(_stats()), shim),
        B.build_row(_run("off", 8e9, "a very long goal label indeed"), {}, shim),
    ]
    lines = B.table_lines(rows) + B.summary_lines(rows)
    assert all(len(line) <= 80 for line in lines)
    assert lines[0].split()[:5] == ["case", "rec", "kst/s", "cpu", "s"]
    assert lines[4].split()[-8:] == ["-"] * 7 + ["0"]  # no profile: the parts are not guessed
    paired = (12e9 - 1000.0 * 102_010) / (8e9 - 1000.0 * 100_010) - 1  # 12 s vs 8 s, less the shims
    assert f"course   recording on vs off: CPU {paired:+.1%} (paired median)" in lines


def test_mujoco_shims_count_calls_and_put_mj_step_back() -> None:
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='.1'/></body></worldbody></mujoco>"
    )
    data = mujoco.MjData(model)
    original = mujoco.mj_step
    with B.mujoco_shims() as shims:
        for _ in range(3):
            mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)
    assert mujoco.mj_step is original
    assert (shims["mj_step"].calls, shims["mj_forward"].calls) == (3, 1)
    assert data.time > 0
