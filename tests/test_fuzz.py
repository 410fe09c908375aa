"""Fuzzing the loader: mutated real lines, random lines and random bytes.

The property: parsing only ever returns a result (units plus diagnostics) or raises ``FoonError``;
it never raises anything else. Along the way: the fast reader agrees with the line-by-line reader,
every diagnostic points at a line of the input, and what was parsed can be written and read back
(or the writer refuses with ``FoonError``).
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from profiles import examples

from foon.errors import FoonError
from foon.examples import FOON
from foon.lines import parse_state, parse_state_line
from foon.parser import ParseResult, parse_bytes, parse_text, parse_text_slow
from foon.writer import dumps_units

EXAMPLE_LINES = FOON.read_text().splitlines()
LAB_LINES = [
    "# Source:\thttp://foonets.com/foon_subgraphs/subgraphs/0001-whipped_cream.mp4",
    "//",
    "O278\tmixing bowl\t1",
    "S41\tempty",
    "O277\tmixer\t0",
    "S79\toff (ready)",
    "M1\tattach\tAssumed\tAssumed",
    "S142\twith\t[mixing bowl]",
    "S0\tattached to\t[mixer]",
    "M92\tturn on\t1:10\t1:11",
    "O297\tomelette\t1\t23",
    "S23\tcontains\t{garlic powder,salt,garlic powder,olive oil}",
    "S23\tcontains\t{jelly, peanut butter}",
    "M13\tcombine*\t0:42:50\t0:4:50",
    "M46\tmix\t2:57\t3:0s7",
    "O12\tbaking tray\t00",
    "S81\ton\t[]",
    "S\tunder [cooking pan]",
    "M\tpour\t<Assumed>\tRobot\t0.9",
    "M\tpour\t<0:01,0:02>",
    "O\tsalad\t0\t15\t!",
]
SEED_LINES = EXAMPLE_LINES + LAB_LINES

ALPHABET = "OSM/#!*<>,:{}[]\t\r\n 0123456789abcxyz.-éß\u00a0\ufeff"
FUZZ = settings(
    max_examples=examples(2000),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def check(text: str) -> ParseResult:
    """Parse ``text`` and check everything the module docstring promises."""
    result = parse_text(text, "fuzz.txt")
    slow = parse_text_slow(text, "fuzz.txt")
    assert list(result.units) == list(slow.units)
    assert [u.source for u in result.units] == [u.source for u in slow.units]
    assert result.diagnostics == slow.diagnostics and result.dialect == slow.dialect
    n_lines = text.replace("\r\n", "\n").replace("\r", "\n").count("\n") + 1
    for d in result.diagnostics:
        assert 1 <= d.line <= n_lines and d.path == "fuzz.txt"
        assert d.severity in ("warning", "error")
    for u in result.units:
        assert u.inputs and u.source is not None and 1 <= u.source.line <= n_lines
    for dialect in ("course", "seed", "lab"):
        try:
            written = dumps_units(result.units, dialect)
        except FoonError:
            continue
        back = parse_text(written, "back.txt")
        assert list(back.units) == list(result.units)
    return result


@st.composite
def mutated(draw: st.DrawFn) -> str:
    """Real lines with typos: characters inserted, deleted or replaced, lines dropped or repeated."""
    rows = draw(st.lists(st.sampled_from(SEED_LINES), min_size=1, max_size=30))
    for _ in range(draw(st.integers(0, 6))):
        i = draw(st.integers(0, len(rows) - 1))
        row = rows[i]
        op = draw(st.sampled_from(["insert", "delete", "replace", "drop", "repeat", "swap"]))
        pos = draw(st.integers(0, len(row)))
        ch = draw(st.sampled_from(ALPHABET))
        if op == "insert":
            rows[i] = row[:pos] + ch + row[pos:]
        elif op == "delete":
            rows[i] = row[:pos] + row[pos + 1 :]
        elif op == "replace":
            rows[i] = row[:pos] + ch + row[pos + 1 :]
        elif op == "drop" and len(rows) > 1:
            del rows[i]
        elif op == "repeat":
            rows.insert(i, row)
        elif op == "swap" and len(rows) > 1:
            j = draw(st.integers(0, len(rows) - 1))
            rows[i], rows[j] = rows[j], rows[i]
    sep = draw(st.sampled_from(["\n", "\r\n"]))
    return sep.join(rows) + draw(st.sampled_from(["", sep]))


@given(mutated())
@FUZZ
def test_mutated_real_lines(text: str) -> None:
    check(text)


random_line = st.one_of(
    st.text(alphabet=ALPHABET, max_size=40),
    st.builds(
        "\t".join,
        st.lists(
            st.one_of(
                st.sampled_from(["O", "S", "M", "O12", "S3", "M7", "//", "!", "0", "1", "Assumed"]),
                st.text(alphabet=ALPHABET, max_size=12),
            ),
            min_size=1,
            max_size=6,
        ),
    ),
)


@given(st.lists(random_line, max_size=40))
@FUZZ
def test_random_lines(rows: list[str]) -> None:
    check("\n".join(rows))


@given(st.binary(max_size=300) | st.builds(str.encode, mutated()))
@FUZZ
def test_random_bytes_only_foon_error(data: bytes) -> None:
    try:
        result = parse_bytes(data, "fuzz.bin")
    except FoonError as e:
        assert e.path == "fuzz.bin" and str(e).startswith("fuzz.bin")
        return
    assert result.units or result.diagnostics


state_line = st.builds(
    lambda head, parts: head + "\t".join(parts),
    st.sampled_from(["S\t", "S", "S7\t", " S\t"]),
    st.lists(
        st.one_of(
            st.sampled_from(
                ["contains", "in", "on", "chopped", "{a,b}", "{a, b ,}", "[x]", "[ x ]", "{}", "[]"]
            ),
            st.text(alphabet="ab ,{}[]\t!", max_size=8),
        ),
        min_size=0,
        max_size=3,
    ),
)


@given(state_line)
@FUZZ
def test_state_shortcut_matches_general_reader(line: str) -> None:
    st_fast, problems_fast, _ = parse_state(line)
    st_general, problems_general = parse_state_line(line.strip())
    assert st_fast == st_general and problems_fast == problems_general
    if st_fast is not None and st_general is not None:
        assert st_fast.key == st_general.key and st_fast.id == st_general.id
