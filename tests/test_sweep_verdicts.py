"""``foon sweep diff`` verdicts on simulated sweeps: the paired test's power, the false-alarm rate after
the correction, pairing and its fallback, where a drop comes from, exit codes, ``foon sweep plan``.

No simulator: the sweeps are journals written here (seeded numpy generators, never the clock)."""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from executor.sweep import diff_sweeps
from executor.sweep.compare import paired_stats, unpaired_stats
from executor.sweep.results import atomic_json
from executor.sweep.spec import FORMAT, FORMAT_VERSION, JOURNAL, MANIFEST
from executor.sweep.stats import mcnemar_exact
from executor.sweep.verdicts import decide
from foon_cli.cli import main as cli

PLAN = ("pour", "chop", "whisk")  # the motions of every simulated plan, in order


def rows(outcomes: list[bool]) -> dict[int, dict[str, Any]]:
    return {s: {"status": "succeeded" if ok else "failed"} for s, ok in enumerate(outcomes)}


def cell_p(a: np.ndarray, b: np.ndarray, paired: bool) -> dict[str, Any]:
    ra, rb = rows(list(a)), rows(list(b))
    cell = paired_stats(ra, rb, list(ra)) if paired else unpaired_stats(ra, rb, "fisher")
    return {**cell, "goal": "g", "method": "m", "semantics": "strict"}


@functools.cache
def mcnemar(a_only: int, b_only: int) -> float:
    return mcnemar_exact(a_only, b_only)


def coupled(rng: np.random.Generator, n: int, rate_a: float, rate_b: float, share: float) -> tuple[Any, Any]:
    """Seeds as common random numbers: B reuses A's uniform draw on a share of the seeds."""
    u = rng.random(n)
    ub = np.where(rng.random(n) < share, u, rng.random(n))
    return u < rate_a, ub < rate_b


@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(st.floats(0.4, 0.9), st.floats(0.12, 0.2), st.integers(30, 60))
def test_the_paired_test_has_more_power_than_the_unpaired_one(rate: float, drop: float, n: int) -> None:
    rng = np.random.default_rng([int(rate * 1e6), int(drop * 1e6), n])  # deterministic per example
    hits = {True: 0, False: 0}
    reps = 150
    for _ in range(reps):
        a, b = coupled(rng, n, rate, rate - drop, share=0.9)
        for paired in (True, False):
            hits[paired] += cell_p(a, b, paired)["p_value"] < 0.05
    assert hits[True] > hits[False], (hits, rate, drop, n)


def null_cell(a: np.ndarray, b: np.ndarray) -> dict[str, Any]:
    """What :func:`paired_stats` gives, computed in bulk (thousands of cells)."""
    n, ka, kb = len(a), int(a.sum()), int(b.sum())
    a_only, b_only = int((a & ~b).sum()), int((b & ~a).sum())
    return {"design": "paired", "n": n, "n_a": n, "n_b": n, "rate_a": ka / n, "change": (kb - ka) / n} | {
        "p_value": mcnemar(a_only, b_only)
    }


def false_alarms(correction: str, reps: int, cells: int = 80, n: int = 50) -> float:
    """The share of repetitions with a cell called regressed when no cell changed."""
    rng = np.random.default_rng(20261222)
    alarms = 0
    for _ in range(reps):
        family = []
        for r in rng.uniform(0.2, 0.95, cells):
            a, b = coupled(rng, n, r, r, share=0.7)  # the same rate: any difference is chance
            family.append(null_cell(a, b))
        decide(family, 0.05, correction, 0.10)
        alarms += any(c["verdict"] == "regressed" for c in family)
    return alarms / reps


@pytest.mark.slow
def test_the_corrected_false_alarm_rate_over_80_cells_stays_below_alpha() -> None:
    assert false_alarms("holm", reps=150) <= 0.05
    assert false_alarms("bh", reps=150) <= 0.05  # with no change at all, BH also bounds the family
    assert false_alarms("none", reps=50) > 0.05  # uncorrected, 80 cells give alarms far more often


# -- sweep directories written by hand ---------------------------------------------------------------


def write_sweep(
    out: Path, cells: dict[tuple[str, str], list[tuple[bool, list[str]]]], keys: str = "k1"
) -> Path:
    """A sweep directory: per (goal, method) one (succeeded, FU outcomes) per seed; a failed FU is
    retried once, then the run fails there."""
    out.mkdir(parents=True)
    goals = sorted({g for g, _ in cells})
    methods = sorted({m for _, m in cells})
    manifest = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "inputs": [],
        "settings": {},
        "axes": {"goals": goals, "methods": methods, "semantics": ["strict"]},
        "plans": [],
    }
    atomic_json(out / MANIFEST, manifest)
    lines = []
    for (goal, method), seeds in cells.items():
        for seed, (ok, fus) in enumerate(seeds):
            key = {"goal": goal, "method": method, "semantics": "strict", "seed": seed}
            row = {**key, "status": "succeeded" if ok else "failed", "reason": "", "plan_digest": "d1"}
            row["keys_digest"] = keys
            attempts = []
            for i, outcome in enumerate(fus):
                tries = ["failed", "failed"] if outcome == "failed" else ["succeeded"]
                for t, o in enumerate(tries):
                    attempts.append(
                        {
                            "step": i,
                            "plan_index": i,
                            "attempt": t,
                            "motion": PLAN[i],
                            "outcome": o,
                            "rate": 0.9,
                        }
                    )
            lines.append(json.dumps({"row": row, "attempts": attempts}))
    (out / JOURNAL).write_text("".join(x + "\n" for x in lines))
    return out


def run_of(ok: bool, fail_at: int | None = None) -> tuple[bool, list[str]]:
    if ok:
        return True, ["succeeded"] * len(PLAN)
    at = 2 if fail_at is None else fail_at
    return False, ["succeeded"] * at + ["failed"]


@pytest.fixture()
def pair(tmp_path: Path) -> tuple[Path, Path]:
    """A: two cells, 40 seeds. B: the same, except that on 13 seeds where A's smoothie/h1 succeeded
    its chop (plan position 1) failed."""
    fails = {3, 17, 29}  # both fail these at the whisk
    a_cell = [run_of(s not in fails) for s in range(40)]
    b_cell = [run_of(False, 1) if s % 3 == 0 and s not in fails else a_cell[s] for s in range(40)]
    same = [run_of(s % 5 != 0) for s in range(40)]
    a = write_sweep(tmp_path / "a", {("smoothie", "h1"): a_cell, ("salad", "h1"): same})
    b = write_sweep(tmp_path / "b", {("smoothie", "h1"): b_cell, ("salad", "h1"): same})
    return a, b


def test_a_paired_drop_is_regressed_and_named(pair: tuple[Path, Path]) -> None:
    d = diff_sweeps(*pair)
    by = {c["goal"]: c for c in d.cells}
    smoothie, salad = by["smoothie"], by["salad"]
    cell = (smoothie["design"], smoothie["n"], smoothie["a_only"], smoothie["b_only"])
    assert cell == ("paired", 40, 13, 0)
    assert smoothie["p_value"] == pytest.approx(2 / 2**13)
    assert smoothie["verdict"] == "regressed" and smoothie["ci_high"] < 0
    assert smoothie["origin"]["first_changed"] == [{"plan_index": 1, "motion": "chop", "seeds": 13}]
    chop = next(m for m in smoothie["origin"]["motions"] if m["motion"] == "chop")
    assert (chop["attempts_a"], chop["rate_a"]) == (40, 1.0)  # 27 passes, 13 chops failed twice:
    assert (chop["attempts_b"], chop["rate_b"]) == (27 + 26, pytest.approx(27 / 53))
    assert smoothie["origin"]["motions"][0]["motion"] == "chop"  # the largest fall first
    assert salad["verdict"] in ("held", "underpowered") and salad["p_value"] == 1.0
    assert "origin" not in salad
    assert d.counts()["regressed"] == 1 and sum(d.counts().values()) == 2


def smoothie_of(pair: tuple[Path, Path], **kw: Any) -> dict[str, Any]:
    return next(c for c in diff_sweeps(*pair, **kw).cells if c["goal"] == "smoothie")


@pytest.mark.slow
def test_unpaired_needs_more_seeds_for_the_same_drop(pair: tuple[Path, Path]) -> None:
    unpaired = smoothie_of(pair, paired=False)
    assert unpaired["design"] == "unpaired" and unpaired["design_note"] == "unpaired: asked for (--unpaired)"
    assert unpaired["p_value"] > smoothie_of(pair)["p_value"]
    first = {
        paired: next(
            n
            for n in range(5, 41)
            if smoothie_of(pair, paired=paired, seeds=set(range(n)))["verdict"] == "regressed"
        )
        for paired in (True, False)
    }
    assert first[True] < first[False]


def test_pairing_falls_back_when_keys_or_seeds_differ(tmp_path: Path, pair: tuple[Path, Path]) -> None:
    a, _ = pair
    cells = {("smoothie", "h1"): [run_of(True)] * 40, ("salad", "h1"): [run_of(True)] * 40}
    other = write_sweep(tmp_path / "keys", cells, keys="k2")
    d = diff_sweeps(a, other)
    assert {c["design"] for c in d.cells} == {"unpaired"}
    assert "perturbation keys differ" in d.cells[0]["design_note"]
    d = diff_sweeps(a, a, seeds=set(range(10)))
    assert {c["n"] for c in d.cells} == {10}
    assert {c["verdict"] for c in d.cells} <= {"held", "underpowered"}


def test_cli_exit_codes_summary_and_json(pair: tuple[Path, Path], capsys: pytest.CaptureFixture[str]) -> None:
    a, b = pair
    assert cli(["sweep", "diff", str(a), str(a)]) == 0
    out = capsys.readouterr().out
    assert "regressed 0, suspect 0, improved 0" in out
    assert cli(["sweep", "diff", str(a), str(b)]) == 1
    out = capsys.readouterr().out
    assert "regressed 1," in out and "chop (plan position 1) on 13 of 13 lost seeds" in out
    assert cli(["sweep", "diff", str(b), str(a), "--json"]) == 0  # the other way is an improvement
    d = json.loads(capsys.readouterr().out)
    assert d["counts"]["improved"] == 1 and d["ok"] and d["correction"] == "holm"
    assert cli(["sweep", "diff", str(a), str(b), "--seeds", "0-8", "--correction", "none"]) == 0
    with pytest.raises(SystemExit) as e:
        cli(["sweep", "diff", str(a), str(b), "--correction", "bonferroni"])
    assert e.value.code == 2
    assert cli(["sweep", "diff", str(a), str(b), "--min-effect", "0"]) == 2


def test_sweep_plan(pair: tuple[Path, Path], capsys: pytest.CaptureFixture[str]) -> None:
    assert cli(["sweep", "plan", "--min-effect", "0.1", "--cells", "80", "--rate", "0.8", "--json"]) == 0
    p = json.loads(capsys.readouterr().out)
    assert p["cells"] == 80 and p["level"] == pytest.approx(0.05 / 80)
    (row,) = p["rows"]
    assert row["paired"] < row["unpaired"]
    assert cli(["sweep", "plan", str(pair[0]), "--min-effect", "0.2", "--json"]) == 0
    p = json.loads(capsys.readouterr().out)
    assert [r["goal"] for r in p["rows"]] == ["salad", "smoothie"] and p["cells"] == 2
    assert cli(["sweep", "plan", str(pair[0]), "--cells", "3"]) == 2
