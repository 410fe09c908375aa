"""The bundled example (written for this project): a smoothie, a green salad and whipped cream.

It is the embedded default of every command when no files are given.
"""

from __future__ import annotations

from pathlib import Path

EXAMPLE_DIR = Path(__file__).resolve().parent
FOON = EXAMPLE_DIR / "kitchen_foon.txt"
KITCHEN = EXAMPLE_DIR / "kitchen.json"
GOALS = EXAMPLE_DIR / "goals.json"
MOTIONS = EXAMPLE_DIR / "motions.txt"
UTENSILS = EXAMPLE_DIR / "utensils.txt"


def display_path(path: str | Path) -> str:
    """How a file is named in trees, recordings and messages: a bundled-example file as
    ``foon/examples/<name>`` (the same in every checkout, so recordings of the example are the same
    bytes everywhere), any other file as given."""
    p = Path(path)
    try:
        if p.resolve().parent == EXAMPLE_DIR:
            return f"foon/examples/{p.name}"
    except OSError:
        pass
    return str(path)
