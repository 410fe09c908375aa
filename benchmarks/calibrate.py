"""Calibrate the physical success model: per family, the success rate of its primitive under seeded
perturbations of growing scale, written to ``executor/motion/calibration_table.py``; then the residuals
on the course goals (simulated attempt success per family against the motion table's mean rate).

Usage::

    python benchmarks/calibrate.py [--data ../shared/foon-data] [--units 6] [--seeds 4] [--write]
        [--scale pour=0.5 --scale heat=0.6]
    python benchmarks/calibrate.py --residuals-only [--goal-seeds 30] [--json]

The shipped table was made by ``python benchmarks/calibrate.py --units 6 --seeds 4 --write --json`` (no
second-stage factors: the fixed pours and the heating model's power and zone no longer need them;
45-73 s for the curves on a shared 2-core machine). Its residuals,
``python benchmarks/calibrate.py --residuals-only --goal-seeds 30`` (course goals of at most 40 FUs,
h2, seeds 0-29, physical mode; about 3 minutes):

    ======  =====  =====  ========  ===
    family  sim    table  residual  n
    ======  =====  =====  ========  ===
    carry   0.648  0.721  -0.073    477
    cut     0.209  0.140  +0.069    944
    heat    0.299  0.373  -0.074    117
    mix     0.852  0.785  +0.067     27
    pour    0.534  0.568  -0.033    859
    switch  0.357  0.300  +0.057     84
    ======  =====  =====  ========  ===

Per motion (the ``by_motion`` table) most are within 0.15 too; not: crack +0.19 (n 93), fill -0.19
(61), and motions with few attempts (insert -0.70 over 3, combine +0.40 over 2, brush +0.30 over 1,
bake, grind and scrape -0.20 over 5).

Over every strict-reachable course goal (``--residuals-only --goal-seeds 10 --max-steps 200``: 20 goals,
200 runs, about 5 minutes): carry -0.03 (n 220), cut +0.03 (622), heat -0.05 (56), mix +0.11 (35:
beat, blend, fold, mix, stir), pour -0.08 (717), switch -0.02 (99). (Re-measured on Dec 21, after the
scene and check fixes changed the pour and mix curves.)

Dec 22, after the primitive fixes of issue 19 (stir spiral, room on holders, settling, food that keeps
what lands on it): ``python benchmarks/calibrate.py --units 6 --seeds 4 --write --json --goal-seeds 4``
re-measured the curves (238 s on a loaded host): mix now holds 1.00/0.96/0.83/0.63 at sigma
1/1.5/2/3 cm (was 0.79/0.75/0.58/0.42: the spiral passes through all of the floor), carry 1.00 at
1.5 cm (0.96); cut, heat, pour and switch are unchanged. Residuals over 4 goal seeds only (the host was
shared by eight jobs): carry +0.015 (n 54), cut +0.017 (117), pour -0.09 (102), heat +0.26 (7), switch
+0.14 (9), mix +0.10 (2) -- heat, switch and mix have too few attempts at 4 seeds to judge; per motion
with n >= 30: pick-and-place +0.02 (44), slice +0.05 (30), pour -0.04 (36), sprinkle -0.24 (31: outside
0.15, not addressed: a perturbed sprinkle onto a piece of food misses it).

With 3 goal seeds heat had 5 attempts and mix 1 (they come late in the plans, and a run stops at its
first unrecoverable failure): their residuals were noise, hence 30 seeds by default. The mix attempts on
these goals are all of motions rated 0.9, whose sigma (8 mm) the tool's stirring absorbs.

Curve: for each physical family, ``--units`` course units whose roles resolve to that family and whose
primitive succeeds unperturbed on their own scene (every k-th such unit in file order, so the sample is
fixed) are run with the course kitchen, ``--seeds`` perturbation draws at each scale of :data:`SIGMAS`;
``P(sigma)`` is the success share, made non-increasing. Units that fail even unperturbed (a scene that
cannot hold what the unit says) are left out of the curve; they still count in the residuals.
Residuals: every strict-reachable course goal whose h2 plan has at most ``--max-steps`` FUs (40: longer
plans take minutes of physics each) run in ``physical`` mode for
``--goal-seeds`` seeds; per family, the share of attempts that succeeded physically against the mean
table rate of those attempts' motions (``n`` attempts).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from executor.events import FUAttempt, FUStarted, ListSink
from executor.motion.driver import Driver
from executor.motion.families import PHYSICAL, cut_labels, resolve_roles
from executor.motion.perturb import draw_noise, rng_for, unit_key
from executor.motion.primitives import run_primitive
from executor.run_loop import RunConfig, execute
from executor.scene import build_scene
from foon.companions import load_goals, load_kitchen, load_motion_table, load_utensils
from foon.loading import load_foon
from foon.model import motion_base
from foon.retrieval import retrieve

SIGMAS = (0.0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.045, 0.065, 0.09, 0.13)
TABLE = Path(__file__).resolve().parents[1] / "executor" / "motion" / "calibration_table.py"
CAL_SEED = 9001  # seeds of the curve draws (kept apart from run seeds)


def sample_units(units, kitchen, utensils, per_family: int) -> dict[str, list]:
    by: dict[str, list] = defaultdict(list)
    for u in units:
        try:
            scene = build_scene([u], kitchen, utensils, cut_labels=cut_labels([u]))
        except Exception:
            continue
        r = resolve_roles(u, scene)
        if r.family in PHYSICAL:
            by[r.family].append(u)
    out = {}
    for fam, us in by.items():
        step = max(1, len(us) // (3 * per_family))
        picked = []
        for u in us[::step]:  # units whose primitive works unperturbed: the curve measures the errors
            scene = build_scene([u], kitchen, utensils, cut_labels=cut_labels([u]))
            if run_primitive(Driver(scene), resolve_roles(u, scene)).ok:
                picked.append(u)
            if len(picked) == per_family:
                break
        out[fam] = picked
    return out


def curve_for(
    units, kitchen, utensils, seeds: int, progress: Progress, task: Any
) -> list[tuple[float, float]]:
    pts = []
    for sigma in SIGMAS:
        ok = n = 0
        for u in units:
            for s in range(seeds):
                scene = build_scene([u], kitchen, utensils, cut_labels=cut_labels([u]))
                drv = Driver(scene)
                roles = resolve_roles(u, scene)
                drv.noise = draw_noise(sigma, rng_for(CAL_SEED, unit_key(u), 0, s, 1))
                ok += run_primitive(drv, roles).ok
                n += 1
                progress.advance(task)
        pts.append((sigma, ok / n))
    mono, low = [], 1.0
    for s, p in pts:  # non-increasing
        low = min(low, p)
        mono.append((s, round(low, 4)))
    return mono


def write_table(
    curves: dict[str, list[tuple[float, float]]], meta: dict[str, Any], scale: dict[str, float]
) -> None:
    lines = [
        '"""Generated by ``benchmarks/calibrate.py``: do not edit by hand (re-run the script).',
        "",
        f"Sample: {meta['units']} course units per family, {meta['seeds']} perturbation draws",
        "per unit and scale. Made by::",
        "",
        f"    {meta['command']}",
        "",
        "Each curve: (sigma in m, measured success share), non-increasing.",
        '"""',
        "",
        "CURVES: dict[str, tuple[tuple[float, float], ...]] = {",
    ]
    for fam in sorted(curves):
        lines.append(f'    "{fam}": (')
        lines.extend(f"        ({s}, {p})," for s, p in curves[fam])
        lines.append("    ),")
    lines.append("}")
    lines.append("")
    lines.append(
        "#: second stage: per-family factor on sigma, fitted on the course goals' residuals (``--scale``)"
    )
    lines.append(f"SCALE: dict[str, float] = {dict(sorted(scale.items()))!r}")
    TABLE.write_text("\n".join(lines) + "\n", encoding="utf-8")


def residuals(
    data: Path, seeds: int, progress: Progress, max_steps: int = 40
) -> tuple[list[dict[str, Any]], list[dict[str, Any]], list[dict[str, Any]]]:
    c = data / "course"
    foon = load_foon([c / "FOON.txt"])
    kitchen, utensils = load_kitchen(c / "kitchen.json"), load_utensils(c / "utensils.txt")
    motions = load_motion_table(c / "motion.txt")
    trees = []
    for g in load_goals(c / "goal_nodes.json"):
        t = retrieve(foon, g, kitchen, method="h2", semantics="strict", motions=motions, utensils=utensils)
        if t.check.ok and t.units and len(t.units) <= max_steps:
            trees.append((g.label, t))
    fam_ok: dict[str, list[int]] = defaultdict(list)
    fam_rate: dict[str, list[float]] = defaultdict(list)
    mot_ok: dict[tuple[str, str], list[int]] = defaultdict(list)
    speeds = []
    task = progress.add_task("course goals", total=len(trees) * seeds)
    for label, t in trees:
        for seed in range(seeds):
            sink = ListSink()
            r = execute(
                t,
                foon=foon,
                kitchen=kitchen,
                motions=motions,
                utensils=utensils,
                config=RunConfig(seed=seed, success="physical"),
                sinks=[sink],
            )
            fam = {e.index: e.family for e in sink.events if isinstance(e, FUStarted)}
            for e in sink.events:
                if isinstance(e, FUAttempt) and not e.symbolic:
                    assert e.draw is None
                    fam_ok[fam[e.index]].append(int(e.physical_ok))
                    fam_rate[fam[e.index]].append(motions.get(motion_base(e.motion), 0.5))
                    mot_ok[(fam[e.index], motion_base(e.motion))].append(int(e.physical_ok))
            speeds.append(
                {
                    "goal": label,
                    "seed": seed,
                    "status": r.status,
                    "fus": r.fus_executed,
                    "sim_s": round(r.sim_s, 2),
                    "wall_s": round(r.wall_s, 2),
                    "x_realtime": round(r.realtime_factor, 1),
                }
            )
            progress.advance(task)
    rows = []
    for f in sorted(fam_ok):
        sim = sum(fam_ok[f]) / len(fam_ok[f])
        tab = sum(fam_rate[f]) / len(fam_rate[f])
        rows.append(
            {
                "family": f,
                "sim": round(sim, 3),
                "table": round(tab, 3),
                "n": len(fam_ok[f]),
                "residual": round(sim - tab, 3),
            }
        )
    by_motion = [
        {
            "family": f,
            "motion": mo,
            "sim": round(sum(oks) / len(oks), 3),
            "table": motions.get(mo, 0.5),
            "n": len(oks),
            "residual": round(sum(oks) / len(oks) - motions.get(mo, 0.5), 3),
        }
        for (f, mo), oks in sorted(mot_ok.items())
    ]
    return rows, by_motion, speeds


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=Path(__file__).resolve().parents[2] / "shared" / "foon-data")
    ap.add_argument("--units", type=int, default=8)
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument(
        "--goal-seeds",
        type=int,
        default=30,
        help="seeds per course goal (30: heat and mix, late in the plans, get n >= 20; 3 gave them 1-6)",
    )
    ap.add_argument("--write", action="store_true", help="write executor/motion/calibration_table.py")
    ap.add_argument(
        "--scale",
        action="append",
        default=[],
        metavar="FAMILY=X",
        help="second-stage factor on a family's sigma (fitted from the residuals; written with --write)",
    )
    ap.add_argument("--residuals-only", action="store_true")
    ap.add_argument("--max-steps", type=int, default=40, help="course goals whose h2 plan has at most N FUs")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    console = Console(stderr=True)
    out: dict[str, Any] = {}
    with Progress(console=console, transient=True) as progress:
        if not a.residuals_only:
            c = a.data / "course"
            units = load_foon([c / "FOON.txt"]).units
            kitchen, utensils = load_kitchen(c / "kitchen.json"), load_utensils(c / "utensils.txt")
            sample = sample_units(units, kitchen, utensils, a.units)
            total = sum(len(v) for v in sample.values()) * a.seeds * len(SIGMAS)
            task = progress.add_task("curves", total=total)
            t0 = time.perf_counter()
            curves = {
                f: curve_for(us, kitchen, utensils, a.seeds, progress, task)
                for f, us in sorted(sample.items())
            }
            out["curves"] = curves
            out["curve_wall_s"] = round(time.perf_counter() - t0, 1)
            if a.write:
                scale = {k: float(v) for k, v in (x.split("=", 1) for x in a.scale)}
                args = argv if argv is not None else sys.argv[1:]
                command = "python benchmarks/calibrate.py " + " ".join(args)
                write_table(curves, {"units": a.units, "seeds": a.seeds, "command": command}, scale)
                if "executor.motion.calibration_table" in sys.modules:
                    import importlib

                    import executor.motion.calibration as cal
                    import executor.motion.calibration_table as ct

                    importlib.reload(ct)
                    importlib.reload(cal)
        if a.write or a.residuals_only:
            rows, by_motion, speeds = residuals(a.data, a.goal_seeds, progress, a.max_steps)
            out["residuals"], out["by_motion"], out["speed"] = rows, by_motion, speeds
    if a.json:
        print(json.dumps(out, indent=2))
        return 0
    for fam, pts in out.get("curves", {}).items():
        print(f"{fam:8s} " + "  ".join(f"{100 * s:4.1f}cm:{p:.2f}" for s, p in pts))
    if "residuals" in out:
        t = Table(title="simulated attempt success vs motion table (course goals, physical mode)")
        for col in ("family", "sim", "table", "residual", "n"):
            t.add_column(col, justify="right")
        for r in out["residuals"]:
            t.add_row(
                r["family"], f"{r['sim']:.3f}", f"{r['table']:.3f}", f"{r['residual']:+.3f}", str(r["n"])
            )
        Console().print(t)
        m = Table(title="per motion (sigma is per motion: the family's curve inverted at its table rate)")
        for col in ("family", "motion", "sim", "table", "residual", "n"):
            m.add_column(col, justify="right")
        for r in out["by_motion"]:
            m.add_row(
                r["family"],
                r["motion"],
                f"{r['sim']:.3f}",
                f"{r['table']:.3f}",
                f"{r['residual']:+.3f}",
                str(r["n"]),
            )
        Console().print(m)
        s = Table(title="speed per course goal run")
        for col in ("goal", "seed", "status", "fus", "sim_s", "wall_s", "x_realtime"):
            s.add_column(col, justify="right")
        for r in out["speed"]:
            s.add_row(
                *(str(r[k]) for k in ("goal", "seed", "status", "fus", "sim_s", "wall_s", "x_realtime"))
            )
        Console().print(s)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
