"""Small hand-made FOONs for retrieval tests, written as compact unit lists."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from foon.model import FoonObject, FunctionalUnit, Motion
from foon.universal import Foon


def obj(spec: str) -> FoonObject:
    """``"a"`` → object a (state ``s``); ``"a:cut"`` → a (cut); ``"knife!"`` → bare knife.

    ``"bowl{x}"`` → bowl containing x; ``"x@bowl"`` → x in [bowl]; both combine with ``:state``.
    """
    if spec.endswith("!"):
        return FoonObject.make(spec[:-1])
    name, _, state = spec.partition(":")
    container = None
    ingredients: tuple[str, ...] = ()
    if "@" in name:
        name, container = name.split("@")
    if "{" in name:
        name, rest = name.split("{")
        ingredients = tuple(rest.rstrip("}").split(","))
    states = [state] if state else ([] if (container or ingredients) else ["s"])
    return FoonObject.make(name, states, ingredients, container)


def fu(inputs: Sequence[str], motion: str, outputs: Sequence[str]) -> FunctionalUnit:
    return FunctionalUnit(tuple(obj(s) for s in inputs), Motion(motion), tuple(obj(s) for s in outputs))


def foon(*units: FunctionalUnit) -> Foon:
    return Foon.from_units(units)


def kitchen(*specs: str) -> list[FoonObject]:
    return [obj(s) for s in specs]


def order(f: Foon, units: Iterable[FunctionalUnit]) -> list[int]:
    """The tree as FU indexes into ``f.units``."""
    where = {u: i for i, u in enumerate(f.units)}
    return [where[u] for u in units]


def test_obj_spec_forms() -> None:
    assert obj("a").describe() == "a (s)"
    assert obj("a:cut").describe() == "a (cut)"
    assert obj("knife!").is_bare
    assert obj("bowl{x}").ingredients == ("x",)
    assert obj("x@bowl").container == "bowl"
    assert obj("x@bowl:cut").plain_states == ("cut",)


def test_the_index_cache_does_not_keep_every_foon_alive() -> None:
    """Indexes refer to their FOON: the cache holds only the last few, and a FOON dropped from it is
    freed (a process that loads many FOONs does not keep them all)."""
    import gc
    import weakref

    from foon.retrieval import index

    refs = []
    for i in range(index.CACHED_FOONS + 3):
        f = foon(fu([f"a{i}:raw"], "cut", [f"a{i}:sliced"]))
        index.search_index(f)
        refs.append(weakref.ref(f))
    del f
    gc.collect()
    alive = [r for r in refs if r() is not None]
    assert len(index._CACHE) <= index.CACHED_FOONS
    assert len(alive) == index.CACHED_FOONS, len(alive)
    assert refs[0]() is None
