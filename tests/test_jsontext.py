"""The nesting bound of :mod:`foon.jsontext`: the C-level pre-check agrees with the token walk."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from foon import jsontext
from foon.errors import FoonError

_PIECES = st.text(alphabet='[]{}"\\a,é\n ', max_size=60)


@settings(max_examples=400, deadline=None)
@given(_PIECES, st.integers(0, 70), st.booleans())
def test_shallow_never_passes_what_the_walk_refuses(middle: str, depth: int, curly: bool) -> None:
    opener, closer = ('{"k": ', "}") if curly else ("[", "]")
    text = opener * depth + middle + closer * depth
    if jsontext._shallow(text):
        assert jsontext._depth_error(text) is None


@settings(max_examples=200, deadline=None)
@given(
    st.recursive(
        st.none() | st.text(alphabet='ab[]{}"\\é ', max_size=5),
        lambda kids: st.lists(kids, max_size=3) | st.dictionaries(st.text(max_size=3), kids, max_size=3),
        max_leaves=30,
    )
)
def test_shallow_passes_valid_json_within_the_bound(value: object) -> None:
    text = json.dumps(value, ensure_ascii=False, indent=1)
    assert jsontext._shallow(text) == (jsontext._depth_error(text) is None)


@pytest.mark.parametrize("n", [64, 65])
def test_the_bound_is_exact_and_names_the_line(n: int) -> None:
    text = '[\n"[[[",\n' + '{"a":' * (n - 1) + "1" + "}" * (n - 1) + "\n]"
    if n <= jsontext.MAX_DEPTH:
        assert jsontext._shallow(text)
        jsontext.check_depth(text, "k.json")
    else:
        with pytest.raises(FoonError, match="nested more than 64 deep") as e:
            jsontext.check_depth(text, "k.json")
        assert e.value.line == 3
