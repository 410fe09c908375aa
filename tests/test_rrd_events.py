"""The .rrd carries every event as structured components and the reader uses them, not the text.

Labels with ": ", quotes and newlines broke the old reader (regular expressions over TextLog
lines): the state label was split at the first ": " and ``foon diff`` said "same".
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import ClassVar

import pytest
from record_events import make_events
from recording_helpers import feed

from executor.events import Event, FUAttempt, FUStarted, StateTransition
from executor.offline.diff import diff
from executor.read import read_mcap, read_rrd
from executor.record.mcap_sink import McapSink
from executor.record.rerun_sink import RerunSink

AWKWARD = 'bowl: "big"\nred: yes'


@dataclasses.dataclass(frozen=True)
class Measured(Event):
    """An event type the sinks have no handler for."""

    kind: ClassVar[str] = "measured"
    index: int
    quantity: str
    value: float
    limits: tuple[float, float] | None
    sim_ns: int


def write(directory: Path, events: list[Event]) -> tuple[Path, Path]:
    directory.mkdir(parents=True, exist_ok=True)
    rrd, mcap = directory / "run.rrd", directory / "run.mcap"
    feed(RerunSink(rrd), events)
    feed(McapSink(mcap), events)
    return rrd, mcap


def relabel(o: dict | None, old: str, new: str) -> dict | None:
    if o is None:
        return None
    return {**o, "label": new if o["label"] == old else o["label"]}


def awkward(events: list[Event], old: str = "banana", new: str = AWKWARD) -> list[Event]:
    """The stream with one object's label replaced everywhere, and reasons full of ": " and quotes."""
    out: list[Event] = []
    for e in events:
        if isinstance(e, StateTransition):
            e = dataclasses.replace(
                e,
                label=new if e.label == old else e.label,
                before=relabel(e.before, old, new),
                after=relabel(e.after, old, new),
            )
        elif isinstance(e, FUStarted):
            e = dataclasses.replace(
                e,
                inputs=tuple(relabel(o, old, new) for o in e.inputs),
                outputs=tuple(relabel(o, old, new) for o in e.outputs),
            )
        elif isinstance(e, FUAttempt):
            e = dataclasses.replace(e, why=f'{e.why}: "tilted"\n(then: {new})')
        out.append(e)
    return out


def test_rrd_events_are_the_mcap_events(tmp_path: Path) -> None:
    events = awkward(make_events(seed=5, fail_index=2, camera=True))
    rrd, mcap = write(tmp_path, events)
    a, b = read_rrd(rrd), read_mcap(mcap)
    assert a.complete and a.error is None
    assert list(a.events) == list(b.events)  # every field, every type, in order
    assert list(a.event_times) == list(b.event_times)
    labels = {t["label"] for t in a.transitions}
    assert AWKWARD in labels
    whys = [x["why"] for f in a.fus() for x in f.attempts]
    assert all('"tilted"\n(then: ' in w for w in whys)


@pytest.mark.slow
def test_a_label_with_colon_quotes_and_newline_makes_a_difference(tmp_path: Path) -> None:
    base = make_events(seed=5, fail_index=2)
    a, _ = write(tmp_path / "a", awkward(base, new='banana: "x"'))
    b, _ = write(tmp_path / "b", awkward(base, new='banana: "y"\n'))
    assert [t["label"] for t in read_rrd(a).transitions if t["label"].startswith("banana")] == ['banana: "x"']
    assert not diff(a, b).same
    assert diff(a, a).same


def test_the_reader_ignores_the_text_lines(tmp_path: Path) -> None:
    """A log message that looks like an FU line is not an event."""
    from executor.events import LogMessage

    events = make_events(seed=5)
    k = next(i for i, e in enumerate(events) if e.kind == "fu_finished")
    fake = LogMessage("info", "FU 7 slice: succeeded after 1 attempt (fake)", 0, 0)
    rrd, mcap = write(tmp_path, [*events[:k], fake, *events[k:]])
    assert list(read_rrd(rrd).events) == list(read_mcap(mcap).events)
    assert 7 not in {f.index for f in read_rrd(rrd).fus()}


def test_an_event_type_the_sink_does_not_know_is_recorded_and_read(tmp_path: Path, monkeypatch) -> None:
    """A newer executor's event (here a physical measure) lands at events/<kind>, fields and all."""
    from executor import events as E

    monkeypatch.setitem(E.EVENT_TYPES, Measured.kind, Measured)
    events = make_events(seed=5)
    k = next(i for i, e in enumerate(events) if e.kind == "fu_finished")
    m = Measured(0, 'tilt: "knob"', 0.25, (0.0, 1.5), events[k].sim_ns)
    rrd, _ = write(tmp_path, [*events[:k], m, *events[k:]])
    got = read_rrd(rrd)
    (rec,) = got.of_type("measured")
    assert rec == {
        "type": "measured",
        "index": 0,
        "quantity": 'tilt: "knob"',
        "value": 0.25,
        "limits": [0.0, 1.5],
        "sim_ns": m.sim_ns,
    }
    kinds = [e["type"] for e in got.events]
    assert kinds.index("measured") == kinds.index("fu_finished") - 1  # in recorded order
