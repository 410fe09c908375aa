"""Shared fixtures. Dataset tests read FOON_DATA_DIR (default ../shared/foon-data) and skip without it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DATA_DIR = Path(os.environ.get("FOON_DATA_DIR", REPO.parent / "shared" / "foon-data"))


@pytest.fixture(scope="session")
def data_dir() -> Path:
    if not (DATA_DIR / "course" / "FOON.txt").is_file() or not (DATA_DIR / "official").is_dir():
        reason = f"FOON dataset not found at {DATA_DIR} (set FOON_DATA_DIR)"
        if os.environ.get("FOON_REQUIRE_DATA") == "1":
            pytest.fail(reason + "; FOON_REQUIRE_DATA=1 forbids skipping dataset tests")
        pytest.skip(reason)
    return DATA_DIR


@pytest.fixture(scope="session")
def course_dir(data_dir: Path) -> Path:
    return data_dir / "course"


@pytest.fixture(scope="session")
def official_dir(data_dir: Path) -> Path:
    return data_dir / "official"


@pytest.fixture(scope="session")
def greek_salad(course_dir: Path):
    """The course's greek salad, h1 strict (67 FUs): (task tree, kitchen, utensils)."""
    from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
    from foon.loading import load_foon
    from foon.retrieval import Planner

    kitchen = load_kitchen(course_dir / "kitchen.json")
    utensils = load_utensils(course_dir / "utensils.txt")
    planner = Planner(
        load_foon([course_dir / "FOON.txt"]), kitchen, load_motion_table(course_dir / "motion.txt"), utensils
    )
    goal = next(g for g in load_goals(course_dir / "goal_nodes.json") if g.label == "greek salad")
    return planner.retrieve(goal, "h1", "strict"), kitchen, utensils
