"""Universal FOON: loading and merging files, indexes, the networkx view, and ``foon info``."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from foon.errors import FoonError
from foon.examples import FOON
from foon.graph import OBJECT, UNIT, to_networkx, unit_node
from foon.loading import file_digest, load_foon
from foon.model import FoonObject, FunctionalUnit, Motion, State
from foon.parser import parse_file, parse_text
from foon.universal import Foon
from foon_cli.cli import main

A = "//\nO\tbowl\nS\tempty\nO\tegg\nS\twhole\nM\tcrack\nO\tbowl\nS\tcontains\t{egg}\n//\n"
B = "//\nO\tbowl\nS\tcontains\t{egg}\nO\twhisk\nM\tbeat\nO\tbowl\nS\tcontains\t{beaten egg}\nO\twhisk\n//\n"
# A again in the lab dialect: IDs, flags and times differ, identity does not
A_LAB = (
    "//\nO46\tbowl\t0\nS41\tempty\nO157\tegg\t1\nS9\twhole\n"
    "M20\tcrack\t0:01\t0:03\nO46\tbowl\t0\nS23\tcontains\t{egg}\n//\n"
)


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_default_is_the_bundled_example() -> None:
    foon = load_foon()
    assert list(foon.units) == list(parse_file(FOON).units)
    assert foon.stats()["units"] == 28 and foon.sources == ("foon/examples/kitchen_foon.txt",)


def test_merge_removes_duplicates_in_order(tmp_path: Path) -> None:
    a, b, a_lab = (
        write(tmp_path, "a.txt", A),
        write(tmp_path, "b.txt", B + A),
        write(tmp_path, "c.txt", A_LAB),
    )
    foon = load_foon([a, b, a_lab])
    assert foon.units_read == 4 and foon.duplicates_removed == 2 and len(foon.units) == 2
    assert [u.motion.base for u in foon.units] == ["crack", "beat"]
    assert foon.units[0].source is not None and foon.units[0].source.path == str(a)  # first occurrence
    egg_bowl = FoonObject("bowl", (State("contains", "{", ("egg",)),))
    assert foon.producers[egg_bowl] == (0,) and foon.consumers[egg_bowl] == (1,)
    # a bare tool among the outputs produces nothing
    assert FoonObject("whisk") not in foon.producers and foon.consumers[FoonObject("whisk")] == (1,)
    assert foon.stats() == {
        "units": 2,
        "units_read": 4,
        "duplicates_removed": 2,
        "objects": 5,
        "labels": 3,
        "motions": 2,
        "diagnostics": 0,
    }


def test_object_listed_twice_is_indexed_once() -> None:
    egg = FoonObject("egg", (State("whole"),))
    u = FunctionalUnit((egg, egg), Motion("wash"), (egg, egg))
    foon = Foon.from_units([u, u])
    assert foon.producers[egg] == (0,) and foon.consumers[egg] == (0,) and foon.duplicates_removed == 1


def test_diagnostics_are_collected_and_strict_raises(tmp_path: Path) -> None:
    bad = write(tmp_path, "bad.txt", A + "O\tonion\t7\nM\tchop\nO\tonion\nS\tx\n//\n")
    foon = load_foon([write(tmp_path, "a.txt", B), bad])
    assert len(foon.units) == 2 and len(foon.diagnostics) == 1
    assert foon.diagnostics[0].path == str(bad) and foon.diagnostics[0].line == 10
    with pytest.raises(FoonError) as e:
        load_foon([bad], strict=True)
    assert e.value.path == str(bad) and e.value.line == 10


def test_load_errors_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(FoonError, match="directory"):
        load_foon([tmp_path])
    with pytest.raises(FoonError, match="empty file") as e:
        load_foon([write(tmp_path, "a.txt", A), write(tmp_path, "empty.txt", "")])
    assert e.value.path is not None and e.value.path.endswith("empty.txt")


def test_file_digest(tmp_path: Path) -> None:
    p = write(tmp_path, "a.txt", A)
    assert file_digest(p) == hashlib.sha256(A.encode()).hexdigest()
    with pytest.raises(FoonError, match="no such file"):
        file_digest(tmp_path / "nope.txt")


def test_networkx_view() -> None:
    foon = load_foon()
    g = to_networkx(foon)
    objects = [n for n, d in g.nodes(data=True) if d["bipartite"] == OBJECT]
    units = [n for n, d in g.nodes(data=True) if d["bipartite"] == UNIT]
    assert len(units) == len(foon.units) and set(objects) == foon.objects()
    for i, u in enumerate(foon.units):
        fu = unit_node(i)
        assert set(g.predecessors(fu)) == set(u.inputs) and set(g.successors(fu)) == set(u.outputs)
        assert g.nodes[fu]["motion"] == u.motion.name
    for a, b in g.edges():  # bipartite: every edge joins an object and an FU
        assert g.nodes[a]["bipartite"] != g.nodes[b]["bipartite"]


def test_networkx_counts_repeats() -> None:
    egg = FoonObject("egg", (State("whole"),))
    g = to_networkx(Foon.from_units([FunctionalUnit((egg, egg), Motion("wash"), (egg,))]))
    assert g.edges[egg, unit_node(0)]["count"] == 2 and g.edges[unit_node(0), egg]["count"] == 1


# -- foon info -----------------------------------------------------------------------------------
def test_info_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a, b = write(tmp_path, "a.txt", A), write(tmp_path, "b.txt", B + A_LAB)
    assert main(["info", str(a), str(b), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["units"], data["duplicates_removed"], data["diagnostics"]) == (2, 1, 0)
    assert data["dialects"] == ["course", "lab"]
    assert [f["units"] for f in data["files"]] == [1, 2]


def test_info_default_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "kitchen_foon.txt" in out and "duplicates removed" in out and "28" in out


def test_info_diagnostics_and_strict(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = write(tmp_path, "bad.txt", A + "S\tstray\n//\n")
    assert main(["info", str(bad), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["diagnostics"] == 1 and data["diagnostic_list"][0]["line"] == 10
    assert main(["info", str(bad)]) == 0
    assert "bad.txt:10" in capsys.readouterr().err
    assert main(["info", str(bad), "--strict"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("foon: error: ") and "bad.txt:10" in err and "Traceback" not in err


@pytest.mark.parametrize("make", ["dir", "missing", "empty", "binary"])
def test_info_bad_input_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str], make: str) -> None:
    target = {
        "dir": tmp_path,
        "missing": tmp_path / "missing.txt",
        "empty": write(tmp_path, "empty.txt", ""),
        "binary": tmp_path / "bin.txt",
    }[make]
    if make == "binary":
        target.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    assert main(["info", str(target)]) == 2
    err = capsys.readouterr().err
    assert str(target) in err and err.count("\n") == 1


@pytest.mark.dataset
def test_course_foon_merge(course_dir: Path) -> None:
    foon = load_foon([course_dir / "FOON.txt"])
    assert len(foon.units) == 2376 and foon.duplicates_removed == 0
    assert len(foon.diagnostics) == 1  # the unit without outputs (kept)
    # merging it with itself removes every unit of the second copy
    twice = load_foon([course_dir / "FOON.txt", course_dir / "FOON.txt"])
    assert len(twice.units) == 2376 and twice.duplicates_removed == 2376


@pytest.mark.dataset
def test_official_merge(official_dir: Path) -> None:
    files = sorted(official_dir.glob("*.txt"))
    foon = load_foon(files)
    assert foon.units_read == 2337
    assert len(foon.units) + foon.duplicates_removed == 2337 and foon.duplicates_removed > 0


def test_synthetic_generator() -> None:
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "synth", Path(__file__).parents[1] / "benchmarks" / "synth.py"
    )
    assert spec is not None and spec.loader is not None
    synth = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(synth)
    text, kitchen, goals = synth.generate(1500, seed=7)
    assert synth.generate(1500, seed=7) == (text, kitchen, goals) and synth.generate(1500, seed=8)[0] != text
    r = parse_text(text, "synth")
    assert len(r.units) == 1500 and r.diagnostics == ()
    foon = Foon.from_units(r.units)
    assert foon.duplicates_removed == 0
    kitchen_objs = [FoonObject.from_dict(d) for d in kitchen]
    goal_objs = [FoonObject.from_dict(d) for d in goals]
    assert goal_objs and all(g in foon.producers for g in goal_objs)
    assert not any(k in foon.producers for k in kitchen_objs)  # the kitchen holds only raw items and tools
    # alternative producers exist, so retrieval has choices to make
    assert sum(len(p) > 1 for p in foon.producers.values()) > 50
    assert set(foon.motions()) <= set(synth.motion_rates())


def _naive_index(units: tuple[FunctionalUnit, ...], outputs: bool) -> dict[FoonObject, tuple[int, ...]]:
    """The indexes by definition (one equality-hashed lookup per occurrence): the oracle."""
    out: dict[FoonObject, list[int]] = {}
    for i, u in enumerate(units):
        for o in u.outputs if outputs else u.inputs:
            if outputs and not o.states:
                continue
            lst = out.setdefault(o, [])
            if i not in lst:
                lst.append(i)
    return {k: tuple(v) for k, v in out.items()}


def test_indexes_merge_equal_objects_held_by_different_instances(tmp_path: Path) -> None:
    # the same objects in three spellings (IDs and flags, spaces, case): three instances each
    c = "//\nO\tBowl \nS\t contains\t{ egg }\nO\twhisk\nM\tbeat\nO\tbowl\nS\tcontains\t{beaten egg}\n//\n"
    foon = load_foon([write(tmp_path, "a.txt", A), write(tmp_path, "c.txt", A_LAB + B + c)])
    egg_bowl = FoonObject("bowl", (State("contains", "{", ("egg",)),))
    assert len({id(o) for u in foon.units for o in u.inputs + u.outputs if o == egg_bowl}) >= 2
    assert foon.producers == _naive_index(foon.units, outputs=True)
    assert foon.consumers == _naive_index(foon.units, outputs=False)
    assert list(foon.producers) == list(_naive_index(foon.units, outputs=True))  # first-seen order
    # a unit using an object made twice, from units far apart: indexes stay in unit order
    egg = FoonObject("egg", (State("whole"),))
    bowl = FoonObject("bowl", (State("empty"),))
    units = [
        FunctionalUnit((bowl,), Motion("fill"), (FoonObject("bowl", (State("contains", "{", ("egg",)),)),)),
        FunctionalUnit((egg,), Motion("wash"), (FoonObject("egg", (State("washed"),)),)),
        FunctionalUnit(
            (egg, bowl), Motion("crack"), (FoonObject("BOWL", (State("contains", "{", ("egg",)),)),)
        ),
    ]
    f = Foon.from_units(units)
    assert f.producers[egg_bowl] == (0, 2) and f.producers == _naive_index(f.units, outputs=True)


@pytest.mark.dataset
def test_course_indexes_match_the_definition(course_dir: Path) -> None:
    foon = load_foon([course_dir / "FOON.txt"])
    assert foon.producers == _naive_index(foon.units, outputs=True)
    assert foon.consumers == _naive_index(foon.units, outputs=False)
