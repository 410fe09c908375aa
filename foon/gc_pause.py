"""Pause the cyclic garbage collector while building many long-lived acyclic objects."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def paused_gc() -> Iterator[None]:
    """Pause the cyclic garbage collector while building many small acyclic objects.

    Parsing allocates tens of thousands of tuples and nodes and no cycles; generation scans
    triggered by those allocations would cost more than the parse itself. On leaving, the
    objects made meanwhile would still sit in the youngest generation, and the first allocation
    after re-enabling would scan them all (7 ms for the course FOON, a quarter of the load).
    They are long-lived, so they are handed to the oldest generation directly
    (``gc.freeze()`` + ``gc.unfreeze()``: two O(1) list moves, also resetting the allocation
    count), where the next full collection looks at them as it would after promotion. Skipped
    when the program keeps frozen objects of its own (``unfreeze`` would release them) or when
    the collector was already off (the caller manages it).
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            if not gc.get_freeze_count():
                gc.freeze()
                gc.unfreeze()
            gc.enable()
