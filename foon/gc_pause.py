"""Pause the cyclic garbage collector while building many long-lived acyclic objects."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

# A pause that leaves more tracked objects than this behind (a FOON of ~100k units or more; the
# course FOON leaves ~36k) keeps them frozen. Measured on a 1M-unit synthetic FOON (10M tracked
# objects): each full collection that scans them costs 4.5 s, and a ``foon retrieve`` ran two,
# one while reading the kitchen after the load and one at interpreter exit.
KEEP_FROZEN_OVER = 1_000_000
_kept_frozen = False  # a pause here has kept objects frozen (``gc.get_freeze_count()`` walks them all)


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

    When the pause left more than :data:`KEEP_FROZEN_OVER` objects (a large FOON), they stay
    frozen (``gc.freeze()`` alone, which never releases anything frozen before): no collection
    scans them again, not even the one at interpreter exit. They are still freed by reference
    counting when dropped; only a reference cycle would wait for a ``gc.unfreeze()``, and the
    graph data has none. (Objects the program held at that moment are frozen with them.)
    """
    global _kept_frozen
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            if gc.get_count()[0] > KEEP_FROZEN_OVER:  # net tracked objects made while paused
                gc.freeze()
                _kept_frozen = True
            elif not _kept_frozen and not gc.get_freeze_count():
                gc.freeze()
                gc.unfreeze()
            gc.enable()
