"""Goal resolution: labels, full objects, JSON, goals files."""

from __future__ import annotations

import pytest

from foon import examples
from foon.companions import load_goals
from foon.errors import FoonError
from foon.goals import goals_from_file, parse_object_text, resolve_goal
from foon.loading import load_foon
from foon.model import FoonObject

FOON = load_foon()
SMOOTHIE = FoonObject.make("smoothie", ["blended"], ["banana", "milk", "strawberry"], "glass")


def test_full_object_text_is_the_describe_form() -> None:
    text = "Smoothie (blended; contains {strawberry,banana,milk}; in [glass])"
    assert parse_object_text(text) == SMOOTHIE
    assert parse_object_text(SMOOTHIE.describe()) == SMOOTHIE
    assert parse_object_text("plate (on [table]; clean)").plain_states == ("on [table]", "clean")
    (g,) = resolve_goal(text, FOON)
    assert g.obj == SMOOTHIE and g.how == "given as a full object"


@pytest.mark.parametrize("bad", ["smoothie (blended", "(blended)", "smoothie (blended;;)", "  "])
def test_bad_object_text(bad: str) -> None:
    with pytest.raises(FoonError):
        parse_object_text(bad)


def test_json_goal_one_or_many() -> None:
    (g,) = resolve_goal(
        '{"label": "smoothie", "states": ["blended"], "ingredients": '
        '["banana", "milk", "strawberry"], "container": "glass"}',
        FOON,
    )
    assert g.obj == SMOOTHIE
    assert len(resolve_goal('[{"label": "a"}, {"label": "b"}]', FOON)) == 2
    with pytest.raises(FoonError, match="malformed JSON"):
        resolve_goal('{"label": ', FOON)
    with pytest.raises(FoonError, match="label"):
        resolve_goal('{"states": []}', FOON)


def test_label_prefers_the_goals_list_then_final_products() -> None:
    (g,) = resolve_goal("smoothie", FOON, load_goals(examples.GOALS))
    assert g.obj == SMOOTHIE and "goals list" in g.how
    (g,) = resolve_goal(" SMOOTHIE ", FOON)
    assert g.obj == SMOOTHIE and "final product" in g.how
    (g,) = resolve_goal("blender", FOON)  # every blender state is used again: the fullest one made
    assert g.obj == FoonObject.make("blender", ["blended"], ["banana", "milk", "strawberry"])
    assert "4 other objects" in g.how


def test_unknown_label_names_the_nearest() -> None:
    with pytest.raises(FoonError, match="nearest known labels: smoothie"):
        resolve_goal("smoothy", FOON)
    with pytest.raises(FoonError, match="only appears as an input"):
        resolve_goal("heavy cream", FOON)  # poured from its carton, never made


def test_goals_file() -> None:
    goals = goals_from_file(examples.GOALS)
    assert [g.obj.label for g in goals] == ["smoothie", "salad", "whipped cream"]
