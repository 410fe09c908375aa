"""The fast reader's caches: a block read once serves later units; both readers still agree."""

from __future__ import annotations

from foon.parser import parse_text, parse_text_slow


def both(text: str) -> tuple[int, list[tuple[int, str, str]]]:
    fast, slow = parse_text(text, "t.txt"), parse_text_slow(text, "t.txt")
    assert list(fast.units) == list(slow.units)
    assert [u.source for u in fast.units] == [u.source for u in slow.units]
    assert fast.diagnostics == slow.diagnostics and fast.dialect == slow.dialect
    return len(fast.units), [(d.line, d.severity, d.message) for d in fast.diagnostics]


def test_marked_output_block_reused_as_an_input_is_diagnosed_there() -> None:
    marked = "O\tbowl\t0\t3\nS\tcontains\t{egg}"
    text = (
        f"//\nO\tegg\nS\twhole\nM\tcrack\n{marked}\n//\n"  # lines 2-6: a marker on an output: fine
        f"{marked}\nO\twhisk\nM\tbeat\nO\tbowl\nS\tcontains\t{{beaten egg}}\n//\n"  # 8: on an input
        f"{marked}\nM\tpour\nO\tplate\nS\tcontains\t{{egg}}\n//\n"  # 15: the same block again
    )
    n, diags = both(text)
    assert n == 3
    assert [(line, sev) for line, sev, _ in diags] == [(8, "warning"), (15, "warning")]
    assert all("marker on an input" in msg for _, _, msg in diags)


def test_unmarked_spelling_of_a_marked_object_stays_fast_and_equal() -> None:
    text = (
        "//\nO\tegg\nS\twhole\nM\tcrack\nO\tbowl\t0\t3\nS\tcontains\t{egg}\n//\n"
        "O\tbowl\nS\tcontains\t{egg}\nM\tpour\nO\tplate\nS\tcontains\t{egg}\n//\n"
    )
    n, diags = both(text)
    assert n == 2 and diags == []


def test_head_and_body_shared_by_blocks_with_and_without_problems() -> None:
    # the same S line under a clean head and under a bad one; the same head over a bad body
    text = (
        "//\nO\tonion\nS\tsliced\nM\tcut\nO\tonion\nS\tdiced\n//\n"
        "O\tonion\t7\nS\tsliced\nM\tcut\nO\tonion\nS\tdiced\n//\n"  # line 8: bad flag, dropped
        "O\tonion\nS\tin\t[bowl\nM\tcut\nO\tonion\nS\tdiced\n//\n"  # line 15: bad argument, dropped
        "O\tonion\nS\tsliced\nM\tcut\nO\tonion\nS\tdiced\n//\n"  # a duplicate of the first: kept
    )
    n, diags = both(text)
    assert n == 2
    assert [(line, sev) for line, sev, _ in diags] == [(8, "error"), (15, "error")]


def test_motion_line_and_outputs_split_once_agree_with_the_line_reader() -> None:
    ok = "O\tegg\nS\twhole\nM\tcrack\nO\tegg\nS\tcracked\n//\n"
    text = "//\n" + "".join(
        [
            ok,
            "O\tegg\nS\twhole\nM\tcrack\n//\n",  # no outputs: kept, with a warning
            "O\tegg\nS\twhole\nM\tcrack\nO\tegg\nM\tbeat\nO\tfoam\n//\n",  # a second M line
            "O\tegg\nS\twhole\nM\tcrack\nS\tcracked\nO\tegg\n//\n",  # an S line right after M
            "O\tegg\nS\twhole\nO\tbowl\n//\n",  # no M line
            "O\tegg\nS\twhole\nM\tcrack\nO\tegg\nS\tMcracked\nO\tshell\n//\n",  # "M" inside a line
            ok,
        ]
    )
    n, diags = both(text)
    assert n == 4  # ok, the unit without outputs, the "M" inside a line, and the duplicate of ok
    assert sorted(sev for _, sev, _ in diags) == ["error", "error", "error", "warning"]
