"""The fast reader splits a text into chunks at separator lines: any chunk size gives the same parse."""

from __future__ import annotations

from pathlib import Path

import pytest

from foon.examples import FOON
from foon.parser import Parser, ParseResult, parse_text, parse_text_slow

# chunk sizes from "cut at every separator" to "one chunk"
SIZES = (1, 7, 60, 400, 5_000)


def chunked(text: str, chunk: int, path: str = "t.txt") -> ParseResult:
    p = Parser(path)
    p.text(text, chunk)
    diags = sorted(p.diags, key=lambda d: d.line)
    return ParseResult(path, tuple(p.units), tuple(diags), ("course", "seed", "lab")[p.level])


def same(a: ParseResult, b: ParseResult) -> None:
    assert list(a.units) == list(b.units)
    assert [u.source for u in a.units] == [u.source for u in b.units]
    assert [(o.key, o.id, o.marker, o.moving) for u in a.units for o in u.inputs + u.outputs] == [
        (o.key, o.id, o.marker, o.moving) for u in b.units for o in u.inputs + u.outputs
    ]
    assert a.diagnostics == b.diagnostics
    assert a.dialect == b.dialect


DEFECTS = (
    "# header comment\n"
    "//\nO\tegg\nS\twhole\nM\tcrack\nO\tegg\nS\tcracked\n//\n"
    "O\tbowl\nS\tcontains\t{egg,}\nM\tpour\nO\tplate\nS\tcontains\t{egg}\n//\n"  # warning
    "O\tbowl\nQ\tbad line\nM\tpour\nO\tplate\n//\n"  # error: dropped
    "//x\n"  # a separator that is not one: the chunk goes line by line
    "O\tegg\nS\twhole\nM\tboil\nO\tegg\nS\tboiled\n//\n"
    "\nO\tpan\n  S\thot\nM\theat\nO\tpan\nS\tvery hot\n//\n"  # blank line, leading spaces
    "O\tegg\nM\tcrack\nM\tcrack\nO\tegg\n//\n"  # two motions: dropped
    "O\tsalt\nM\tadd\n//\n"  # no outputs: kept with a warning
    "S\torphan\n//\n"  # a state outside a block
    "O\tegg\nS\twhole\nM\tcrack\nO\tegg\nS\tcracked\n//\n\n\n"
)


@pytest.mark.parametrize("chunk", SIZES)
def test_chunk_size_does_not_change_a_text_with_defects(chunk: int) -> None:
    whole = parse_text(DEFECTS, "t.txt")
    assert whole.diagnostics and whole.units  # the text exercises both readers
    same(chunked(DEFECTS, chunk), whole)
    same(chunked(DEFECTS, chunk), parse_text_slow(DEFECTS, "t.txt"))


@pytest.mark.parametrize("chunk", SIZES)
def test_chunk_size_does_not_change_the_bundled_example(chunk: int) -> None:
    text = FOON.read_text()
    same(chunked(text, chunk), parse_text(text, "t.txt"))


def test_crlf_and_separator_as_last_line_with_small_chunks() -> None:
    text = "//\r\nO\tegg\r\nS\twhole\r\nM\tcrack\r\nO\tegg\r\nS\tcracked\r\n//\r\n" * 5
    for chunk in SIZES:
        r = chunked(text, chunk)
        assert [u.source.line for u in r.units if u.source] == [2, 9, 16, 23, 30]
        same(r, parse_text_slow(text, "t.txt"))


@pytest.mark.slow
@pytest.mark.dataset
def test_chunk_size_does_not_change_the_course_foon(course_dir: Path) -> None:
    text = (course_dir / "FOON.txt").read_text()
    whole = parse_text(text, "t.txt")
    for chunk in (50, 3_000, 100_000):
        same(chunked(text, chunk), whole)


@pytest.mark.dataset
def test_chunk_size_does_not_change_the_lab_files(official_dir: Path) -> None:
    for f in sorted(official_dir.iterdir())[:40]:
        text = f.read_bytes().decode("utf-8", "replace")
        same(chunked(text, 200, f.name), parse_text(text, f.name))
