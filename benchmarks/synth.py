"""Synthetic FOONs for scaling benchmarks: deterministic from a seed, shaped like a kitchen.

``generate(n_units, seed)`` returns ``(foon_text, kitchen, goals)``: course-format FOON text with
exactly ``n_units`` functional units, the kitchen (a JSON-ready list of objects available at the
start) and the goals (the finished dishes). The structure is what retrieval has to work with:

* **preparation** units turn a whole ingredient into a prepared one with a tool (``chop`` with a
  knife); about a third of the prepared ingredients have an **alternative producer** (another
  motion and tool making the same object);
* **combination** chains add prepared ingredients one by one into a container
  (``bowl contains {a}`` → ``bowl contains {a,b}`` → …); a third of the recipes are also written
  in a second ingredient order, so mixtures have alternative producers whose chains share
  prefixes; some recipes continue from an earlier recipe's mixture (deeper trees);
* a **finishing** unit turns the full mixture into the dish (a goal).

Kitchen and goals use the ``{label, states, ingredients, container}`` shape of the course data.
``motion_rates()`` gives a success-rate table covering every motion used.

CLI: ``python benchmarks/synth.py N [--seed S] --out DIR`` writes ``foon.txt``, ``kitchen.json``,
``goals.json``, ``motions.txt`` and ``utensils.txt`` into DIR.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from pathlib import Path
from typing import Any

PREP = [  # (motion, tool, state of the result)
    ("chop", "knife", "chopped"),
    ("slice", "knife", "sliced"),
    ("dice", "knife", "diced"),
    ("peel", "peeler", "peeled"),
    ("grate", "grater", "grated"),
    ("crush", "mortar", "crushed"),
    ("wash", "colander", "washed"),
    ("mince", "food processor", "minced"),
]
ALT_PREP = [("cut", "food processor"), ("pulse", "blender"), ("shred", "grater"), ("smash", "rolling pin")]
ADD = ["add", "pour", "sprinkle", "scoop", "pick-and-place", "drizzle"]
FINISH = [
    ("mix", "mixed"),
    ("stir", "stirred"),
    ("blend", "blended"),
    ("whisk", "whisked"),
    ("fry", "fried"),
    ("bake", "baked"),
    ("boil", "boiled"),
    ("toss", "tossed"),
]
FOODS = [
    "onion",
    "tomato",
    "carrot",
    "garlic",
    "potato",
    "apple",
    "lemon",
    "pepper",
    "cucumber",
    "celery",
    "banana",
    "mango",
    "basil",
]
FOODS += ["ginger", "cabbage", "spinach", "pear", "leek", "radish", "beet"]
CONTAINERS = ["bowl", "mixing bowl", "pot", "pan", "salad bowl", "blender jar", "tray", "jar"]
DISHES = ["salad", "soup", "stew", "smoothie", "sauce", "curry", "salsa", "puree"]


def motion_rates() -> dict[str, float]:
    """A success rate for every motion the generator uses (deterministic)."""
    names = [m for m, _, _ in PREP] + [m for m, _ in ALT_PREP] + ADD + [m for m, _ in FINISH]
    rng = random.Random("motion-rates")
    return {m: round(rng.uniform(0.2, 0.99), 2) for m in dict.fromkeys(names)}


def utensils() -> list[str]:
    return sorted({*CONTAINERS, *(t for _, t, _ in PREP), *(t for _, t in ALT_PREP)})


def _obj(
    label: str, states: list[str], ingredients: list[str] | None = None, container: str | None = None
) -> dict[str, Any]:
    return {
        "label": label,
        "states": states,
        "ingredients": sorted(ingredients or []),
        "container": container,
    }


def _block(o: dict[str, Any]) -> str:
    rows = [f"O\t{o['label']}"]
    rows += [f"S\t{s}" for s in o["states"]]
    if o["ingredients"]:
        rows.append(f"S\tcontains\t{{{','.join(o['ingredients'])}}}")
    if o["container"]:
        rows.append(f"S\tin\t[{o['container']}]")
    return "\n".join(rows)


class _Builder:
    def __init__(self, n_units: int, seed: int) -> None:
        self.rng = random.Random(seed)
        self.n_units = n_units
        self.units: list[str] = []
        self.seen: set[str] = set()  # unit texts already emitted (alternative chains share prefixes)
        self.kitchen: dict[str, dict[str, Any]] = {}
        self.goals: list[dict[str, Any]] = []
        self.prepared: dict[str, dict[str, Any]] = {}  # ingredient -> its prepared object
        self.mixtures: list[tuple[str, list[str]]] = []  # (container, ingredients) of finished mixtures
        n_ing = max(12, n_units // 12)
        self.ingredients = [
            f"{FOODS[i % len(FOODS)]}" + (f" {i // len(FOODS)}" if i >= len(FOODS) else "")
            for i in range(n_ing)
        ]
        n_cont = max(4, n_units // 150)
        self.containers = [
            f"{CONTAINERS[i % len(CONTAINERS)]}"
            + (f" {i // len(CONTAINERS)}" if i >= len(CONTAINERS) else "")
            for i in range(n_cont)
        ]
        for tool in utensils():
            if tool not in CONTAINERS:
                self.kitchen[tool] = _obj(tool, [])

    def full(self) -> bool:
        return len(self.units) >= self.n_units

    def unit(self, inputs: list[dict[str, Any]], motion: str, outputs: list[dict[str, Any]]) -> None:
        text = "\n".join([*map(_block, inputs), f"M\t{motion}", *map(_block, outputs)])
        if not self.full() and text not in self.seen:
            self.seen.add(text)
            self.units.append(text)

    def prepare(self, ing: str) -> dict[str, Any]:
        """The prepared form of ``ing``, emitting its producer(s) the first time."""
        done = self.prepared.get(ing)
        if done is not None:
            return done
        rng = self.rng
        motion, tool, state = rng.choice(PREP)
        whole = _obj(ing, ["whole"])
        self.kitchen.setdefault(ing, whole)
        out = _obj(ing, [state])
        self.unit([whole, _obj(tool, [])], motion, [out, _obj(tool, [])])
        if rng.random() < 0.33:  # an alternative producer of the same prepared object
            alt_motion, alt_tool = rng.choice(ALT_PREP)
            self.unit([whole, _obj(alt_tool, [])], alt_motion, [out, _obj(alt_tool, [])])
        self.prepared[ing] = out
        return out

    def chain(self, container: str, start: list[str], order: list[str]) -> None:
        """Add ``order`` one by one into ``container`` that already holds ``start``."""
        have = list(start)
        prev = _obj(container, [] if have else ["empty"], have)
        if not have:
            self.kitchen.setdefault(container, prev)
        for ing in order:
            item = self.prepare(ing)
            nxt = _obj(container, [], [*have, ing])
            self.unit([prev, item], self.rng.choice(ADD), [nxt])
            have.append(ing)
            prev = nxt

    def recipe(self) -> None:
        rng = self.rng
        if self.mixtures and rng.random() < 0.25:  # continue an earlier mixture: a deeper tree
            container, start = rng.choice(self.mixtures)
        else:
            container, start = rng.choice(self.containers), []
        extra = [i for i in rng.sample(self.ingredients, min(len(self.ingredients), 6)) if i not in start]
        order = extra[: rng.randint(2, 5)]
        self.chain(container, start, order)
        if rng.random() < 0.33 and len(order) > 1:  # the same mixture in another order
            other = order[:]
            while other == order:
                rng.shuffle(other)
            self.chain(container, start, other)
        mixture = sorted([*start, *order])
        motion, state = rng.choice(FINISH)
        dish = f"{rng.choice(DISHES)} {len(self.goals)}"
        goal = _obj(dish, [state], mixture, container)
        self.unit([_obj(container, [], mixture)], motion, [goal])
        if not self.full():
            self.goals.append(goal)
            self.mixtures.append((container, mixture))


def generate(n_units: int, seed: int = 0) -> tuple[str, list[dict[str, Any]], list[dict[str, Any]]]:
    """``(foon_text, kitchen, goals)`` with exactly ``n_units`` units; the same for the same seed."""
    if n_units < 1:
        raise ValueError("n_units must be at least 1")
    b = _Builder(n_units, seed)
    while not b.full():
        b.recipe()
    text = "//\n" + "\n//\n".join(b.units) + "\n//\n"
    return text, list(b.kitchen.values()), b.goals


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Write a synthetic FOON with kitchen, goals and motion table.")
    p.add_argument("n_units", type=int)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True, help="directory to write into")
    args = p.parse_args(argv)
    text, kitchen, goals = generate(args.n_units, args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "foon.txt").write_text(text)
    (args.out / "kitchen.json").write_text(json.dumps(kitchen, indent=1) + "\n")
    (args.out / "goals.json").write_text(json.dumps(goals, indent=1) + "\n")
    (args.out / "motions.txt").write_text("".join(f"{m}\t{r}\n" for m, r in motion_rates().items()))
    (args.out / "utensils.txt").write_text("".join(f"{u}\n" for u in utensils()))
    print(f"wrote {args.n_units} units, {len(kitchen)} kitchen objects, {len(goals)} goals to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
