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
