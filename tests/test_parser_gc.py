"""``paused_gc``: the collector is off while loading, and the objects made stay collectable."""

from __future__ import annotations

import gc
import subprocess
import sys
import weakref

import pytest

from foon.gc_pause import paused_gc
from foon.loading import load_foon


class _Node:
    def __init__(self) -> None:
        self.me = self  # a reference cycle: only the cyclic collector frees it


def test_paused_gc_restores_state_and_resets_the_young_generation() -> None:
    assert gc.isenabled()
    collections: list[int] = []

    def record(phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            collections.append(info["generation"])

    gc.collect()
    gc.callbacks.append(record)
    try:
        with paused_gc():
            assert not gc.isenabled()
            keep = [(i,) * 2 for i in range(5000)]  # more allocations than a young-generation threshold
            with paused_gc():  # nested: the inner one leaves the collector to the outer
                assert not gc.isenabled()
            assert not gc.isenabled()
        assert gc.isenabled()
        few = [[i] for i in range(10)]  # well under a threshold: no collection unless one was due
    finally:
        gc.callbacks.remove(record)
    assert collections == []  # the 5000 objects were not left pending for a young-generation scan
    assert len(keep) == 5000 and len(few) == 10


def test_objects_made_while_paused_are_still_collected() -> None:
    with paused_gc():
        node = _Node()
        ref = weakref.ref(node)
        foon = load_foon()
    del node
    assert ref() is not None  # a cycle: refcounting alone does not free it
    gc.collect()
    assert ref() is None and len(foon.units) == 28


# In a fresh interpreter: in a test worker, threads left by earlier tests (a recorder's writer, a
# sink's close) can free frozen objects during the load and move the count by a few.
FROZEN_STAY_FROZEN = """
import gc
from foon.gc_pause import paused_gc
from foon.loading import load_foon
gc.freeze()
frozen = gc.get_freeze_count()
assert frozen > 0
with paused_gc():
    load_foon()
assert gc.get_freeze_count() == frozen and gc.isenabled(), (gc.get_freeze_count(), frozen)
"""


def test_program_frozen_objects_stay_frozen() -> None:
    r = subprocess.run(
        [sys.executable, "-c", FROZEN_STAY_FROZEN], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr


def test_collector_left_off_when_it_was_off() -> None:
    gc.disable()
    try:
        with paused_gc():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_a_large_pause_keeps_its_objects_frozen(monkeypatch: pytest.MonkeyPatch) -> None:
    from foon import gc_pause

    monkeypatch.setattr(gc_pause, "KEEP_FROZEN_OVER", 1000)
    monkeypatch.setattr(gc_pause, "_kept_frozen", False)
    gc.collect()
    assert gc.get_freeze_count() == 0
    try:
        with paused_gc():
            keep = [[i] for i in range(5000)]  # more tracked objects than the (lowered) bound
        frozen = gc.get_freeze_count()  # with every object the program held then
        assert gc.isenabled() and frozen >= 5000
        with paused_gc():  # a small pause after it leaves the frozen objects frozen
            few = [[i] for i in range(10)]
        assert gc.get_freeze_count() == frozen and gc.isenabled()
        del keep[:]  # frozen objects are still freed by reference counting
        assert gc.get_freeze_count() == frozen - 5000
    finally:
        gc.unfreeze()
    assert len(few) == 10
