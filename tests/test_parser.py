"""Parser: every line form, the three dialects, each defect class with its line, file errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from foon.errors import FoonError
from foon.examples import FOON
from foon.model import FoonObject, Motion, State
from foon.parser import ParseResult, parse_bytes, parse_file, parse_text, parse_text_slow


def parse(text: str) -> ParseResult:
    """Parse with both readers and insist they agree (the fast path is an optimisation only)."""
    fast = parse_text(text, "t.txt")
    slow = parse_text_slow(text, "t.txt")
    assert list(fast.units) == list(slow.units)
    assert [u.source for u in fast.units] == [u.source for u in slow.units]
    assert fast.diagnostics == slow.diagnostics
    assert fast.dialect == slow.dialect
    return fast


def lines(*rows: str) -> str:
    return "\n".join(rows) + "\n"


COURSE_UNIT = lines(
    "//",
    "O\tbowl",
    "S\tcontains\t{wheat flour}",
    "O\tbaking powder",
    "S\tin\t[cup]",
    "M\tpour",
    "O\tbowl",
    "S\tcontains\t{wheat flour,baking powder}",
    "//",
)

LAB_UNIT = lines(
    "# Source:\thttp://example.org/video.mp4",
    "//",
    "O278\tmixing bowl\t1",
    "S41\tempty",
    "O277\tmixer\t0",
    "S79\toff (ready)",
    "M1\tattach*\t1:10\t1:11:05",
    "O277\tmixer\t0",
    "S142\twith\t[mixing bowl]",
    "O278\tmixing bowl\t1\t8",
    "S0\tattached to\t[mixer]",
    "//",
)


# -- line forms --------------------------------------------------------------------------------
def test_course_unit() -> None:
    r = parse(COURSE_UNIT)
    assert r.dialect == "course" and r.diagnostics == ()
    (u,) = r.units
    assert u.motion.name == "pour"
    bowl, powder = u.inputs
    assert bowl.label == "bowl" and bowl.ingredients == ("wheat flour",) and bowl.container is None
    assert powder.container == "cup" and powder.ingredients == ()
    assert u.outputs[0].ingredients == ("baking powder", "wheat flour")
    assert u.source is not None and (u.source.path, u.source.line) == ("t.txt", 2)


def test_lab_ids_flags_marker_times_star() -> None:
    r = parse(LAB_UNIT)
    assert r.dialect == "lab" and r.diagnostics == ()
    (u,) = r.units
    bowl_in, mixer_in = u.inputs
    assert (bowl_in.id, bowl_in.moving, bowl_in.marker) == (278, True, None)
    assert (mixer_in.id, mixer_in.moving) == (277, False)
    assert [s.id for s in bowl_in.states] == [41]
    m = u.motion
    assert (m.id, m.name, m.base, m.start, m.end) == (1, "attach*", "attach", "1:10", "1:11:05")
    assert m == Motion("attach")  # the * is kept but is not a different motion
    assert u.outputs[1].marker == 8 and u.outputs[1].moving
    # relations other than in/contains keep their argument as a state
    assert u.outputs[0].plain_states == ("with [mixing bowl]",)
    assert u.outputs[1].container is None
    assert u.source is not None and u.source.line == 3  # comment and separator come first


def test_ids_and_flags_are_not_identity() -> None:
    lab = parse(LAB_UNIT).units[0]
    plain = parse(
        LAB_UNIT.replace("O278", "O").replace("\t1\n", "\t0\n").replace("M1\t", "M\t").replace("\t8\n", "\n")
    ).units[0]
    assert lab == plain and hash(lab) == hash(plain)


def test_seed_dialect_flags_and_timestamps() -> None:
    text = lines(
        "//",
        "O\tMixer\t0",
        "S\toff",
        "S\tcontains\t{chopped banana}",
        "O\tbowl\t1",
        "S\tcontains\t{yoghurt}",
        "M\tadd yoghurt\t1:46\t1:49",
        "O\tMixer\t00",
        "S\tcontains\t{chopped banana, yoghurt}",
        "//",
    )
    r = parse(text)
    assert r.dialect == "seed" and r.diagnostics == ()
    (u,) = r.units
    assert u.inputs[0].label == "mixer" and u.inputs[1].moving
    assert u.outputs[0].moving is False  # flag "00" is 0
    assert u.outputs[0].ingredients == ("chopped banana", "yoghurt")  # spaces after commas
    assert (u.motion.start, u.motion.end) == ("1:46", "1:49")


@pytest.mark.parametrize(
    ("field", "start", "end"),
    [
        ("Assumed\tAssumed", "Assumed", "Assumed"),
        ("assumed\tAssume", "Assumed", "Assumed"),
        ("<Assumed>", "Assumed", "Assumed"),
        ("<0:05,0:09>", "0:05", "0:09"),
        ("0:42:50\t1:02:03", "0:42:50", "1:02:03"),
    ],
)
def test_timestamp_forms(field: str, start: str, end: str) -> None:
    r = parse(COURSE_UNIT.replace("M\tpour\n", f"M\tpour\t{field}\n"))
    assert r.diagnostics == ()
    m = r.units[0].motion
    assert (m.start, m.end) == (start, end)
    assert r.dialect == "seed"


@pytest.mark.parametrize("bad", ["3:0s7", "1:116", "0:53:75"])
def test_ambiguous_timestamp_is_a_warning_and_kept(bad: str) -> None:
    r = parse(COURSE_UNIT.replace("M\tpour\n", f"M\tpour\t2:57\t{bad}\n"))
    assert len(r.units) == 1 and r.units[0].motion.end == bad
    (d,) = r.diagnostics
    assert d.severity == "warning" and d.line == 6 and bad in d.message


def test_weighted_motion_tail() -> None:
    r = parse(COURSE_UNIT.replace("M\tpour\n", "M\tpour\t<Assumed>\trobot\t0.75\n"))
    m = r.units[0].motion
    assert (m.agent, m.rate) == ("Robot", 0.75) and r.diagnostics == ()
    r = parse(COURSE_UNIT.replace("M\tpour\n", "M\tpour\t0:01\t0:02\tHuman\t1\n"))
    assert (r.units[0].motion.agent, r.units[0].motion.rate) == ("Human", 1.0)


def test_unknown_agent_is_a_warning() -> None:
    r = parse(COURSE_UNIT.replace("M\tpour\n", "M\tpour\tAssumed\tAssumed\tcat\t0.5\n"))
    assert len(r.units) == 1 and r.units[0].motion.agent == "cat"
    assert [(d.line, d.severity) for d in r.diagnostics] == [(6, "warning")]


def test_goal_mark() -> None:
    r = parse(
        COURSE_UNIT.replace(
            "O\tbowl\nS\tcontains\t{wheat flour,", "O\tbowl\t0\t!\nS\tcontains\t{wheat flour,"
        )
    )
    out = r.units[0].outputs[0]
    assert out.goal_mark and out.label == "bowl" and r.diagnostics == ()
    r2 = parse(
        COURSE_UNIT.replace("O\tbowl\nS\tcontains\t{wheat flour,", "O\t!bowl\nS\tcontains\t{wheat flour,")
    )
    assert r2.units[0].outputs[0].goal_mark and r2.units[0].outputs[0] == out


def test_comments_blank_lines_crlf_and_spaces() -> None:
    text = lines(
        "# a comment",
        "",
        "//",
        "O\t Bowl ",
        "# inside a block",
        "S\tcontains\t{ wheat  flour }",
        "",
        "O\tbaking powder",
        "  S\tin\t[cup]",
        "M\tpour",
        "O\tbowl",
        "S\tcontains\t{wheat flour,baking powder}",
        "//",
    )
    r = parse(text)
    assert r.diagnostics == ()
    assert list(r.units) == list(parse(COURSE_UNIT).units)
    assert r.units[0].source is not None and r.units[0].source.line == 4
    crlf = parse(text.replace("\n", "\r\n"))
    assert list(crlf.units) == list(r.units) and crlf.units[0].source == r.units[0].source


def test_multiset_ingredients_keep_repeats() -> None:
    r = parse(
        COURSE_UNIT.replace("{wheat flour,baking powder}", "{garlic powder,salt,garlic powder,olive oil,}")
    )
    assert r.units[0].outputs[0].ingredients == ("garlic powder", "garlic powder", "olive oil", "salt")
    assert r.diagnostics == ()  # a trailing comma is unambiguous


def test_argument_in_the_name_field_is_split() -> None:
    r = parse(COURSE_UNIT.replace("S\tin\t[cup]", "S\tunder [cooking pan]"))
    assert r.diagnostics == ()
    assert r.units[0].inputs[1].plain_states == ("under [cooking pan]",)
    assert (
        r.units[0].inputs[1].key == FoonObject("baking powder", (State("under", "[", ("cooking pan",)),)).key
    )


def test_unit_without_trailing_separator_and_several_units() -> None:
    body = COURSE_UNIT.strip().removeprefix("//").removesuffix("//").strip()
    r = parse(body + "\n//\n" + body)  # no leading or trailing separator
    assert len(r.units) == 2 and r.diagnostics == ()
    assert [u.source.line for u in r.units if u.source] == [1, 9]


def test_bundled_example_parses_clean() -> None:
    r = parse_file(FOON)
    assert len(r.units) == 28 and r.diagnostics == () and r.dialect == "course"


# -- defects: a diagnostic with the right line ----------------------------------------------------
def defect(text: str) -> ParseResult:
    r = parse(text)
    assert r.diagnostics, "expected a diagnostic"
    return r


def test_unit_without_outputs_is_kept_with_a_warning() -> None:
    text = lines("//", "O\tknife", "O\tonion", "S\twhole", "M\tchop", "//")
    r = defect(text)
    assert len(r.units) == 1 and r.units[0].outputs == ()
    assert [(d.line, d.severity) for d in r.diagnostics] == [(2, "warning")]


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        (lines("//", "O\tknife", "O\tonion", "S\twhole", "O\tonion", "S\tsliced", "//"), 2, "no motion"),
        (lines("//", "M\tchop", "O\tonion", "S\tsliced", "//"), 2, "no input"),
        (lines("//", "O\tonion", "M\tchop", "M\tslice", "O\tonion", "S\tsliced", "//"), 4, "second motion"),
        (
            lines("//", "S\twhole", "O\tonion", "M\tchop", "O\tonion", "S\tsliced", "//"),
            2,
            "outside an object",
        ),
        (lines("//", "O\tonion", "M\tchop", "S\tsliced", "O\tonion", "//"), 4, "outside an object"),
        (lines("//", "O\tonion", "X\twhat", "M\tchop", "O\tonion", "S\tsliced", "//"), 3, "unrecognised"),
        (lines("//", "O\tonion", "M\tchop", "O\tonion", "S\tsliced", "bogus line", "//"), 6, "unrecognised"),
        (lines("//", "Onion\tx", "M\tchop", "O\tonion", "S\tsliced", "//"), 2, "unrecognised"),
        (lines("//", "O\tonion\t2", "M\tchop", "O\tonion", "S\tsliced", "//"), 2, "bad motion flag"),
        (lines("//", "O\tonion\tx", "M\tchop", "O\tonion", "S\tsliced", "//"), 2, "bad motion flag"),
        (lines("//", "O\tonion\t0\tbig", "M\tchop", "O\tonion", "//"), 2, "category marker"),
        (lines("//", "O\tonion\t0\t1\t2\t3", "M\tchop", "O\tonion", "//"), 2, "too many fields"),
        (lines("//", "O\t", "M\tchop", "O\tonion", "S\tsliced", "//"), 2, "without a label"),
        (lines("//", "O\tonion", "M\t*", "O\tonion", "S\tsliced", "//"), 3, "without a motion name"),
        (lines("//", "O\tonion", "M\tchop\t1:00", "O\tonion", "S\tsliced", "//"), 3, "no end time"),
        (lines("//", "O\tonion", "M\tchop\t<1:00", "O\tonion", "S\tsliced", "//"), 3, "unclosed"),
        (lines("//", "O\tonion", "M\tchop\t<1,2,3>", "O\tonion", "S\tsliced", "//"), 3, "<start,end>"),
        (lines("//", "O\tonion", "M\tchop\t0:01\t0:02\tRobot", "O\tonion", "//"), 3, "agent TAB rate"),
        (lines("//", "O\tonion", "M\tchop\t0:01\t0:02\tRobot\t1.5", "O\tonion", "//"), 3, "bad success rate"),
        (lines("//", "O\tonion", "M\tchop\t0:01\t0:02\tRobot\tnan", "O\tonion", "//"), 3, "bad success rate"),
        (
            lines("//", "O\tonion", "M\tchop\t0:01\t0:02\tRobot\thigh", "O\tonion", "//"),
            3,
            "bad success rate",
        ),
        (lines("//", "O\tonion", "S\tin\tbowl", "M\tchop", "O\tonion", "//"), 3, "argument must be"),
        (lines("//", "O\tonion", "S\tin\t[bowl", "M\tchop", "O\tonion", "//"), 3, "argument must be"),
        (lines("//", "O\tonion", "S\tcontains\t{a,{b}}", "M\tchop", "O\tonion", "//"), 3, "ingredient list"),
        (lines("//", "O\tonion", "S\tin\t[[x]]", "M\tchop", "O\tonion", "//"), 3, "related object"),
        (lines("//", "O\tonion", "S\tin\t[x]\textra", "M\tchop", "O\tonion", "//"), 3, "too many fields"),
        (lines("//", "O\tonion", "S\t", "M\tchop", "O\tonion", "//"), 3, "without a state"),
        (lines("//", "O\tonion", "S\tbad{name", "M\tchop", "O\tonion", "//"), 3, "brackets in a state"),
        (lines("//", "O\tonion", "Sx\twhole", "M\tchop", "O\tonion", "//"), 3, "unrecognised"),
    ],
)
def test_defect_drops_the_unit_with_its_line(text: str, line: int, fragment: str) -> None:
    good = lines("O\tegg", "S\twhole", "M\tcrack", "O\tegg", "S\tcracked", "//")
    r = defect(text + good)  # a good unit after the defective one survives
    errors = [d for d in r.diagnostics if d.severity == "error"]
    assert errors, r.diagnostics
    assert errors[0].line == line and fragment in errors[0].message, errors[0]
    assert errors[0].path == "t.txt"
    assert [u.motion.name for u in r.units] == ["crack"]


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        (
            lines("//", "O\tonion", "S\ton\t[]", "M\tchop", "O\tonion", "S\tx", "//"),
            3,
            "empty related object",
        ),
        (
            lines("//", "O\tonion", "S\tcontains\t{a,,b}", "M\tchop", "O\tonion", "S\tx", "//"),
            3,
            "empty item",
        ),
        (
            lines("//", "O\tknife\t0", "O\tonion\t1\t4", "M\tchop", "O\tonion\t0\t4", "S\tx", "//"),
            3,
            "marker on an input",
        ),
    ],
)
def test_warnings_keep_the_unit(text: str, line: int, fragment: str) -> None:
    r = defect(text)
    (d,) = r.diagnostics
    assert (d.line, d.severity) == (line, "warning") and fragment in d.message
    assert len(r.units) == 1


def test_diagnostic_names_text() -> None:
    r = defect(lines("//", "O\tonion\t7", "M\tchop", "O\tonion", "S\tx", "//"))
    d = r.diagnostics[0]
    assert d.text == "O\tonion\t7"
    assert str(d).startswith("t.txt:2: bad motion flag")


def test_separator_with_junk_goes_line_by_line() -> None:
    text = COURSE_UNIT + "//x\n" + COURSE_UNIT.removeprefix("//\n")
    r = defect(text)
    assert [(d.line, d.message) for d in r.diagnostics] == [(10, "unrecognised line")]
    assert len(r.units) == 1  # the unit after the junk separator line is dropped with it


# -- files ---------------------------------------------------------------------------------------
def test_parse_file_errors(tmp_path: Path) -> None:
    with pytest.raises(FoonError, match="is a directory") as e:
        parse_file(tmp_path)
    assert e.value.path == str(tmp_path)
    with pytest.raises(FoonError, match="no such file"):
        parse_file(tmp_path / "missing.txt")
    empty = tmp_path / "empty.txt"
    empty.write_text("  \n\n")
    with pytest.raises(FoonError, match="empty file") as e:
        parse_file(empty)
    assert e.value.path == str(empty)
    binary = tmp_path / "bin.txt"
    binary.write_bytes(b"//\nO\tonion\n\x00\x01\x02")
    with pytest.raises(FoonError, match="binary") as e:
        parse_file(binary)
    assert e.value.line == 3
    latin = tmp_path / "latin1.txt"
    latin.write_bytes(b"//\nO\tonion\nS\tcr\xe8me\n")
    with pytest.raises(FoonError, match="UTF-8") as e:
        parse_file(latin)
    assert e.value.line == 3 and str(latin) in str(e.value)
    comments = tmp_path / "comments.txt"
    comments.write_text("# nothing here\n//\n")
    with pytest.raises(FoonError, match="no functional units"):
        parse_file(comments)


def test_parse_bytes_strips_bom() -> None:
    r = parse_bytes(b"\xef\xbb\xbf" + COURSE_UNIT.encode())
    assert len(r.units) == 1 and r.diagnostics == ()


# -- the real data -------------------------------------------------------------------------------
@pytest.mark.dataset
def test_official_files_as_written(official_dir: Path) -> None:
    files = sorted(official_dir.glob("*.txt"))
    assert len(files) == 111
    results = [parse_file(f) for f in files]
    assert sum(len(r.units) for r in results) == 2337
    assert {r.dialect for r in results} == {"lab"}
    errors = [d for r in results for d in r.diagnostics if d.severity == "error"]
    assert [(Path(d.path).name, d.line) for d in errors] == [("0083-pastel-fried_savory_pastry.txt", 517)]
    assert "no motion" in errors[0].message
    no_outputs = [u for r in results for u in r.units if not u.outputs]
    assert len(no_outputs) == 1 and no_outputs[0].source is not None
    assert Path(no_outputs[0].source.path).name.startswith("0018-")
    # the timestamp typos are diagnosed, not guessed
    warned = {d.text.split("\t")[-1] for r in results for d in r.diagnostics if "timestamp" in d.message}
    assert {"3:0s7", "1:116", "0:4:50"} <= warned


@pytest.mark.dataset
def test_official_fast_path_matches_line_reader(official_dir: Path) -> None:
    for f in sorted(official_dir.glob("*.txt")):
        text = f.read_bytes().decode()
        fast, slow = parse_text(text, f.name), parse_text_slow(text, f.name)
        assert list(fast.units) == list(slow.units), f
        assert [u.source for u in fast.units] == [u.source for u in slow.units], f
        assert fast.diagnostics == slow.diagnostics, f


@pytest.mark.dataset
def test_course_foon(course_dir: Path) -> None:
    r = parse_file(course_dir / "FOON.txt")
    assert len(r.units) == 2376 and r.dialect == "course"
    assert [(d.line, d.severity) for d in r.diagnostics] == [(25423, "warning")]  # no outputs, kept
    slow = parse_text_slow((course_dir / "FOON.txt").read_text(), str(course_dir / "FOON.txt"))
    assert list(slow.units) == list(r.units)
