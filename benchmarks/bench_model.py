"""Model construction: the same-layout drafts of ``foon.model`` against plain frozen dataclasses.

Rebuilds every object and unit the course FOON's parse makes (the arguments are taken from a parse
first, so only construction is timed), once through ``foon.model``'s builders and once through
plain frozen slotted dataclasses of the same fields whose ``__post_init__`` computes the same
identity with ``object.__setattr__``. Prints the best of N rounds of each, and their ratio.

    python benchmarks/bench_model.py [--repeat 15] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from foon.model import FoonObject, Motion, build_object, build_unit, state_identity
from foon.parser import parse_file

REPO = Path(__file__).resolve().parents[1]
DATA_DIR = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data"))


@dataclass(frozen=True, slots=True, eq=False)
class PlainObject:
    label: str
    states: tuple[Any, ...] = ()
    moving: bool = False
    id: int | None = None
    marker: int | None = None
    goal_mark: bool = False
    identity: Any = None
    key: Any = field(init=False, repr=False)
    hash_: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        others, ingredients, container = self.identity
        key = (self.label, others, ingredients, container)
        object.__setattr__(self, "key", key)
        object.__setattr__(self, "hash_", hash(key))


@dataclass(frozen=True, slots=True, eq=False)
class PlainUnit:
    inputs: tuple[Any, ...]
    motion: Motion
    outputs: tuple[Any, ...]
    source: Any = None
    hash_: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        sig = (
            self.motion.base,
            len(self.inputs),
            sum(hash(o) for o in self.inputs),
            len(self.outputs),
            sum(hash(o) for o in self.outputs),
        )
        object.__setattr__(self, "hash_", hash(sig))


def best(fn: Callable[[], object], repeat: int) -> float:
    out = []
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        out.append(time.process_time() - t0)
    return min(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    path = DATA_DIR / "course" / "FOON.txt"
    units = parse_file(path).units
    objs: list[FoonObject] = [o for u in units for o in (*u.inputs, *u.outputs)]
    obj_args = [
        (o.label, o.states, o.moving, o.id, o.marker, o.goal_mark, state_identity(o.states)) for o in objs
    ]
    unit_args = [(u.inputs, u.motion, u.outputs, u.source) for u in units]

    def drafts() -> None:
        for a in obj_args:
            build_object(*a)
        for a in unit_args:
            build_unit(*a)

    def plain() -> None:
        for a in obj_args:
            PlainObject(*a)
        for a in unit_args:
            PlainUnit(*a)

    t_draft, t_plain = best(drafts, args.repeat), best(plain, args.repeat)
    res = {
        "objects": len(obj_args),
        "units": len(unit_args),
        "drafts_ms": round(t_draft * 1e3, 2),
        "plain_ms": round(t_plain * 1e3, 2),
        "plain_over_drafts": round(t_plain / t_draft, 2),
    }
    if args.json:
        print(json.dumps(res))
        return
    n_o, n_u = res["objects"], res["units"]
    print(f"course FOON: {n_o:,} object and {n_u:,} unit constructions (best of {args.repeat})")
    print(f"  same-layout drafts (foon.model)   {res['drafts_ms']:8.2f} ms CPU")
    ratio = res["plain_over_drafts"]
    print(f"  plain frozen dataclasses          {res['plain_ms']:8.2f} ms CPU  ({ratio:.2f}x)")


if __name__ == "__main__":
    main()
