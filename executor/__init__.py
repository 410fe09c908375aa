"""executor: run FOON task trees in a headless MuJoCo scene, record every step, read the files back.

The public API, flat::

    import foon, executor
    p = foon.load_problem(goal="salad")
    t = foon.retrieve(p, method="h2")
    r = executor.run(t, p, seed=3, out="runs/salad")   # run.rrd + run.mcap + summary.json
    executor.replay("runs/salad")                       # the timeline, from the files alone
    executor.diff("recordings/golden", "runs/salad")    # semantic differences
    executor.audit("runs/salad")                        # integrity, schemas, causality, agreement
    executor.resim("runs/salad/run.mcap")               # re-execute and compare bit for bit
    executor.run_sweep(...)                             # goals x methods x seeds (executor.sweep)

Names are imported on first use (PEP 562 ``__getattr__``), because the run loop loads MuJoCo and the
readers Rerun: ``foon replay`` should not pay for the simulator, nor ``foon run`` for the readers.
"""

from __future__ import annotations

import importlib
import os
from typing import TYPE_CHECKING, Any

# Headless rendering, never a window: the one place MUJOCO_GL is defaulted. A package's __init__ runs
# before any of its modules, so this precedes every ``import mujoco`` below executor/.
os.environ.setdefault("MUJOCO_GL", "egl")

# public name -> (module, attribute)
_API: dict[str, tuple[str, str]] = {
    "run": ("executor.run_api", "run"),
    "RunConfig": ("executor.result", "RunConfig"),
    "RunResult": ("executor.result", "RunResult"),
    "FUResult": ("executor.result", "FUResult"),
    "replay": ("executor.offline.replay", "replay"),
    "Timeline": ("executor.offline.replay", "Timeline"),
    "to_rrd": ("executor.offline.replay", "to_rrd"),
    "resim": ("executor.offline.resim", "resim"),
    "ResimResult": ("executor.offline.resim", "ResimResult"),
    "diff": ("executor.offline.diff", "diff"),
    "DiffResult": ("executor.offline.diff", "DiffResult"),
    "DiffChange": ("executor.offline.diff", "DiffChange"),
    "Tolerance": ("executor.offline.diff", "Tolerance"),
    "audit": ("executor.offline.audit", "audit"),
    "AuditReport": ("executor.offline.audit", "AuditReport"),
    "AuditCheck": ("executor.offline.audit", "AuditCheck"),
    "regress": ("executor.offline.regress", "regress"),
    "RegressReport": ("executor.offline.regress", "RegressReport"),
    "read_recording": ("executor.read", "read_recording"),
    "Recording": ("executor.read", "Recording"),
    "run_sweep": ("executor.sweep", "run_sweep"),
    "plan_sweep": ("executor.sweep", "plan_sweep"),
    "SweepResult": ("executor.sweep", "SweepResult"),
    "build_report": ("executor.sweep", "build_report"),
    "diff_sweeps": ("executor.sweep", "diff_sweeps"),
    "SweepDiff": ("executor.sweep", "SweepDiff"),
    "load_tables": ("executor.sweep", "load_tables"),
}

# the one list of public names: __all__ is derived from it, and the TYPE_CHECKING imports below (what
# type checkers read) are checked against it by tests/test_api.py
__all__ = sorted(_API)

if TYPE_CHECKING:  # for type checkers, which do not run __getattr__ (names as in _API)
    from executor.offline.audit import AuditCheck, AuditReport, audit  # noqa: F401
    from executor.offline.diff import DiffChange, DiffResult, Tolerance, diff  # noqa: F401
    from executor.offline.regress import RegressReport, regress  # noqa: F401
    from executor.offline.replay import Timeline, replay, to_rrd  # noqa: F401
    from executor.offline.resim import ResimResult, resim  # noqa: F401
    from executor.read import Recording, read_recording  # noqa: F401
    from executor.result import FUResult, RunConfig, RunResult  # noqa: F401
    from executor.run_api import run  # noqa: F401
    from executor.sweep import (  # noqa: F401
        SweepDiff,
        SweepResult,
        build_report,
        diff_sweeps,
        load_tables,
        plan_sweep,
        run_sweep,
    )


def __getattr__(name: str) -> Any:
    try:
        module, attr = _API[name]
    except KeyError:
        raise AttributeError(f"module 'executor' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API))
